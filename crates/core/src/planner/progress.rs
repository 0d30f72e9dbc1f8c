//! Progress of a planning run, as a share of the whole run in [0, 1], reported to a callback
//! the caller passes in (the web page's planning worker draws a progress bar from it): the
//! core reads no clock, does no IO and spawns no threads, so it can only say how far along
//! its own steps it is.
//!
//! A [`Progress`] is a span of the whole run. A planner splits its span between its phases
//! with [`Progress::span`] and reports, between its steps, which share of its span is done
//! with [`Progress::report`]. Shares are mapped so that spans which meet at a boundary
//! report the same number there, and a report of 1 is exactly the span's end: a run whose
//! shares never go back reports non-decreasing numbers, the last of them 1.

use std::fmt;

/// Where a planning run is: a share of the whole run, reported between its steps.
#[derive(Clone, Copy)]
pub struct Progress<'a> {
    sink: Option<&'a dyn Fn(f64)>,
    from: f64,
    to: f64,
}

impl fmt::Debug for Progress<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Progress")
            .field("from", &self.from)
            .field("to", &self.to)
            .field("sink", &self.sink.is_some())
            .finish()
    }
}

impl Default for Progress<'_> {
    fn default() -> Self {
        Progress::NONE
    }
}

impl<'a> Progress<'a> {
    /// Reports nothing.
    pub const NONE: Progress<'static> = Progress {
        sink: None,
        from: 0.0,
        to: 1.0,
    };

    /// Reports to `sink` the share of the whole run, from 0 to 1.
    pub fn new(sink: &'a dyn Fn(f64)) -> Self {
        Progress {
            sink: Some(sink),
            from: 0.0,
            to: 1.0,
        }
    }

    /// The point of the whole run at `share` of this span: `from` at 0 or below (or NaN),
    /// `to` exactly at 1 or above, and between them monotone in `share`.
    fn at(&self, share: f64) -> f64 {
        if share >= 1.0 {
            self.to
        } else if share > 0.0 {
            (self.from + share * (self.to - self.from))
                .max(self.from)
                .min(self.to)
        } else {
            self.from
        }
    }

    /// Reports that `share` (clamped to \[0, 1\]) of this span is done:
    /// `sink(from + share * (to - from))`.
    #[inline]
    pub fn report(&self, share: f64) {
        if let Some(sink) = self.sink {
            sink(self.at(share));
        }
    }

    /// The part of this span from `from` to `to` (shares of this span,
    /// 0 <= from <= to <= 1), for a phase of the run. Shares outside [0, 1] are clamped,
    /// and a `to` below `from` is taken as `from`.
    pub fn span(&self, from: f64, to: f64) -> Progress<'a> {
        let start = self.at(from);
        Progress {
            sink: self.sink,
            from: start,
            to: self.at(to).max(start),
        }
    }
}

/// The `k`-th of `n` equal parts of `progress` (`k < n`), for a phase that repeats a step
/// `n` times. The end of part `n - 1` is exactly the end of `progress`.
pub(crate) fn part(progress: Progress<'_>, k: usize, n: usize) -> Progress<'_> {
    let n = n.max(1) as f64;
    progress.span(k as f64 / n, (k + 1) as f64 / n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;

    fn recorded(run: impl FnOnce(Progress<'_>)) -> Vec<f64> {
        let seen = RefCell::new(Vec::new());
        let sink = |p: f64| seen.borrow_mut().push(p);
        run(Progress::new(&sink));
        seen.into_inner()
    }

    #[test]
    fn the_whole_run_reports_its_shares() {
        let seen = recorded(|p| {
            p.report(0.0);
            p.report(0.25);
            p.report(1.0);
        });
        assert_eq!(seen, [0.0, 0.25, 1.0]);
    }

    #[test]
    fn nested_spans_map_to_the_whole_run() {
        let seen = recorded(|p| {
            let phase = p.span(0.5, 1.0);
            phase.report(0.5);
            let inner = phase.span(0.5, 1.0).span(0.0, 0.5);
            inner.report(0.0);
            inner.report(0.5);
            inner.report(1.0);
            p.span(0.2, 0.4).report(1.0);
        });
        assert_eq!(seen, [0.75, 0.75, 0.8125, 0.875, 0.4]);
    }

    #[test]
    fn shares_are_clamped() {
        let seen = recorded(|p| {
            let phase = p.span(0.2, 0.6);
            phase.report(-1.0);
            phase.report(f64::NAN);
            phase.report(2.0);
            phase.report(f64::INFINITY);
            let odd = p.span(-3.0, 7.0);
            odd.report(0.5);
            let backwards = p.span(0.8, 0.3);
            backwards.report(0.0);
            backwards.report(1.0);
        });
        assert_eq!(seen, [0.2, 0.2, 0.6, 0.6, 0.5, 0.8, 0.8]);
    }

    #[test]
    fn none_is_silent() {
        let p = Progress::NONE;
        p.report(0.5);
        p.span(0.1, 0.9).report(1.0);
        assert!(format!("{p:?}").contains("sink: false"));
        let sink = |_: f64| {};
        assert!(format!("{:?}", Progress::new(&sink)).contains("sink: true"));
    }

    #[test]
    fn reports_are_monotone_when_the_shares_are() {
        // Phases split at awkward boundaries (thirds, sevenths), each reporting its
        // steps and its end: the whole run never goes back, and ends at exactly 1.
        let seen = recorded(|p| {
            let restarts = 3;
            for r in 0..restarts {
                let restart = p.span(r as f64 / restarts as f64, (r + 1) as f64 / restarts as f64);
                let (first, second) = (restart.span(0.0, 0.3), restart.span(0.3, 1.0));
                for k in 0..7 {
                    first.span(k as f64 / 7.0, (k + 1) as f64 / 7.0).report(1.0);
                }
                for it in 0..11 {
                    second.report((it + 1) as f64 / 11.0);
                }
                restart.report(1.0);
            }
            p.report(1.0);
        });
        assert_eq!(seen.len(), 3 * (7 + 11 + 1) + 1);
        assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
        assert!(seen.iter().all(|&x| (0.0..=1.0).contains(&x)));
        assert_eq!(seen.last(), Some(&1.0));
    }
}
