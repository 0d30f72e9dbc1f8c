//! What every planner is given and what it gives back, at the bottom of the planner
//! modules so that each planner and the registry import it without looping back on
//! `planner/mod.rs`: the [`Solution`], the search [`Budget`], the caller's [`Deadline`],
//! the [`PlanContext`] that carries them with the seed, the progress sink and the learned
//! models, and the typed [`PlanError`].
//!
//! The core reads no clock: a time limit reaches a planner as a [`Deadline`], a callback
//! the caller ties to its own clock, asked between search rounds.

use std::any::Any;
use std::error::Error;
use std::fmt;
use std::sync::Arc;

use thiserror::Error;

use super::progress::Progress;
use crate::problem::IndexedStop;

/// One indexed route per UAV.
pub type Solution = Vec<Vec<IndexedStop>>;

/// How much searching planners may search: rounds and independent starts. With a
/// [`Deadline`] the search also stops when the caller's time runs out, whichever comes
/// first; without one, a plan is a function of instance, seed and budget on every target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    /// Perturb-repair-descend rounds of the iterated local search.
    pub iterations: u32,
    /// Independent starts (each from its own seed) of planners built on the search; the
    /// best plan is kept. The search's result varies a lot with its start on small,
    /// tight instances such as the team-orienteering ones.
    pub restarts: u32,
}

impl Budget {
    /// Rounds without end: the search runs until its [`Deadline`] (only with one).
    pub const UNTIL_DEADLINE: u32 = u32::MAX;
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            iterations: 150,
            restarts: 1,
        }
    }
}

/// The caller's time limit, as the share of it spent so far (0 at the start, 1 or more
/// once it is over), asked between search rounds. A span of it ([`Deadline::part`]) is a
/// share of the whole, as for [`Progress`].
#[derive(Clone, Copy)]
pub struct Deadline<'a> {
    spent: Option<&'a dyn Fn() -> f64>,
    from: f64,
    to: f64,
}

impl fmt::Debug for Deadline<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Deadline")
            .field("from", &self.from)
            .field("to", &self.to)
            .field("clock", &self.spent.is_some())
            .finish()
    }
}

impl Default for Deadline<'_> {
    fn default() -> Self {
        Deadline::NONE
    }
}

impl<'a> Deadline<'a> {
    /// No time limit: only the [`Budget`] ends a search.
    pub const NONE: Deadline<'static> = Deadline {
        spent: None,
        from: 0.0,
        to: 1.0,
    };

    /// A time limit whose spent share `spent` says (the caller's clock: elapsed time over
    /// the limit).
    pub fn new(spent: &'a dyn Fn() -> f64) -> Self {
        Deadline {
            spent: Some(spent),
            from: 0.0,
            to: 1.0,
        }
    }

    /// Whether there is a time limit at all.
    pub fn is_set(&self) -> bool {
        self.spent.is_some()
    }

    /// The share of this span spent, 0 without a time limit; NaN counts as over.
    pub fn spent(&self) -> f64 {
        match self.spent {
            None => 0.0,
            Some(clock) => {
                let share = (clock() - self.from) / (self.to - self.from).max(f64::MIN_POSITIVE);
                if share.is_nan() {
                    1.0
                } else {
                    share.max(0.0)
                }
            }
        }
    }

    /// Whether this span's time is over.
    pub fn is_over(&self) -> bool {
        self.spent() >= 1.0
    }

    /// The first `share` (0 to 1) of this span's time, for a phase that must leave the
    /// rest to the phase after it.
    pub fn until(&self, share: f64) -> Deadline<'a> {
        Deadline {
            to: self.from + (self.to - self.from) * share.clamp(0.0, 1.0),
            ..*self
        }
    }

    /// This span's time after its first `share` (0 to 1), for the phase after one that
    /// had [`Deadline::until`] the same share.
    pub fn after(&self, share: f64) -> Deadline<'a> {
        Deadline {
            from: self.from + (self.to - self.from) * share.clamp(0.0, 1.0),
            ..*self
        }
    }

    /// The `k`-th of `n` equal parts of this span's time (`k < n`), for one of `n`
    /// restarts.
    pub fn part(&self, k: usize, n: usize) -> Deadline<'a> {
        let n = n.max(1) as f64;
        let width = self.to - self.from;
        Deadline {
            spent: self.spent,
            from: self.from + width * k as f64 / n,
            to: self.from + width * (k + 1) as f64 / n,
        }
    }
}

/// Everything a planner is given besides the problem: a seed (the core draws no entropy),
/// a search budget and an optional deadline (it reads no clock either), a progress sink,
/// and the learned models for the planners that need one (a type the core does not know,
/// which such a planner asks for with [`PlanContext::model`]).
#[derive(Clone, Copy, Default)]
pub struct PlanContext<'a> {
    pub seed: u64,
    pub budget: Budget,
    pub deadline: Deadline<'a>,
    pub progress: Progress<'a>,
    pub models: Option<&'a dyn Any>,
    /// An objective that no plan can pass (a proven bound): a search whose plan meets it
    /// (`bound::meets`) has a proven optimum and stops there, however much of its budget
    /// or time is left.
    pub ceiling: Option<f64>,
}

impl fmt::Debug for PlanContext<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("PlanContext")
            .field("seed", &self.seed)
            .field("budget", &self.budget)
            .field("deadline", &self.deadline)
            .field("progress", &self.progress)
            .field("models", &self.models.is_some())
            .field("ceiling", &self.ceiling)
            .finish()
    }
}

impl<'a> PlanContext<'a> {
    /// The default budget, no deadline, no progress, no models, and this seed.
    pub fn seeded(seed: u64) -> Self {
        PlanContext {
            seed,
            ..PlanContext::default()
        }
    }

    /// The same context reporting to `progress`.
    pub fn with_progress(self, progress: Progress<'a>) -> Self {
        PlanContext { progress, ..self }
    }

    /// The same context stopping its searches at `bound` ([`PlanContext::ceiling`]).
    pub fn with_ceiling(self, bound: f64) -> Self {
        PlanContext {
            ceiling: Some(bound),
            ..self
        }
    }

    /// Whether a plan scoring `objective` meets the ceiling, so that no search can do
    /// better.
    pub fn reached(&self, objective: f64) -> bool {
        self.ceiling
            .is_some_and(|bound| crate::bound::common::meets(bound, objective))
    }

    /// The same context with another seed.
    pub fn with_seed(self, seed: u64) -> Self {
        PlanContext { seed, ..self }
    }

    /// The same context with the learned models `models` (e.g. `sward_policy::Models`).
    pub fn with_models(self, models: &'a dyn Any) -> Self {
        PlanContext {
            models: Some(models),
            ..self
        }
    }

    /// The learned models of type `T` for `planner`, or the error that it needs them.
    pub fn model<T: Any>(&self, planner: &'static str) -> Result<&'a T, PlanError> {
        self.models
            .and_then(|m| m.downcast_ref::<T>())
            .ok_or(PlanError::NeedsModel { planner })
    }
}

/// Why a planner gave no plan. Each renders as one line.
#[derive(Debug, Clone, Error)]
pub enum PlanError {
    #[error("unknown planner {name:?}; known: {known}")]
    UnknownPlanner { name: String, known: String },
    #[error("planner {planner} needs the learned policy, and none is loaded")]
    NeedsModel { planner: &'static str },
    /// A field larger than the planner's memory allows, refused before it allocates.
    #[error("planner {planner} plans fields of at most {most} regions (it weighs every pair of regions, which would not fit in memory beyond), and this one has {regions}: plan it with best, sisr or kc+ls")]
    TooLarge {
        planner: &'static str,
        regions: usize,
        most: usize,
    },
    /// A UAV's part of the field larger than the route planner takes, refused before it
    /// allocates.
    #[error("planner {planner} routes at most {most} regions a UAV (it weighs every pair of them), and a UAV's part of this field has {regions}: give the fleet more UAVs, or plan it with best, sisr or kc+ls")]
    PartTooLarge {
        planner: &'static str,
        regions: usize,
        most: usize,
    },
    /// A learned model failed while planning (it was checked when loaded, so this is a
    /// bug or a model file that lies about itself): never a silent empty route.
    #[error("planner {planner}: the learned model failed: {source}")]
    Model {
        planner: &'static str,
        #[source]
        source: Arc<dyn Error + Send + Sync>,
    },
}

impl PlanError {
    /// A model failure of `planner`.
    pub fn model(planner: &'static str, source: impl Error + Send + Sync + 'static) -> Self {
        PlanError::Model {
            planner,
            source: Arc::new(source),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn a_deadline_without_a_clock_is_never_over() {
        assert!(!Deadline::NONE.is_over());
        assert_eq!(Deadline::NONE.part(3, 4).spent(), 0.0);
    }

    #[test]
    fn parts_of_a_deadline_split_the_time_equally() {
        let now = Cell::new(0.0);
        let clock = || now.get();
        let whole = Deadline::new(&clock);
        let second = whole.part(1, 4);
        now.set(0.30);
        assert!(!second.is_over());
        assert!((second.spent() - 0.2).abs() < 1e-12);
        now.set(0.5);
        assert!(second.is_over());
        assert!(!whole.is_over());
        let first_half = whole.until(0.5);
        now.set(0.25);
        assert!((first_half.spent() - 0.5).abs() < 1e-12);
        assert_eq!(whole.after(0.5).spent(), 0.0);
        now.set(0.75);
        assert!((whole.after(0.5).spent() - 0.5).abs() < 1e-12);
        now.set(f64::NAN);
        assert!(whole.is_over(), "a clock that says NaN ends the search");
    }

    #[test]
    fn a_missing_model_is_a_typed_error() {
        let ctx = PlanContext::seeded(1);
        let err = ctx.model::<String>("bfprl").unwrap_err();
        assert!(matches!(err, PlanError::NeedsModel { planner: "bfprl" }));
        let wrong = 5u8;
        let ctx = ctx.with_models(&wrong);
        assert!(ctx.model::<String>("bfprl").is_err());
        assert_eq!(*ctx.model::<u8>("bfprl").unwrap(), 5);
    }
}
