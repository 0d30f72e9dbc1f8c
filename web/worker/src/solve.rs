//! One planning run, as the worker makes it (and the page's thread where the worker could
//! not start): which planner runs for a choice given where the learned models stand, the
//! run timed on the caller's clock, and what comes back; a campaign of sorties planned
//! the same way (`sward campaign`'s planning); and the column-generation bound that the
//! page asks of the worker for the plan it shows. Pure logic, natively tested;
//! the planners, the clock and the models' state are passed in.

use serde::{Deserialize, Serialize};
use sward_core::bound::{cg, column_generation_bound};
use sward_core::campaign::{plan_campaign, Campaign, CampaignOptions};
use sward_core::eval::evaluate_on;
use sward_core::planner::{self, kc_ls, Deadline, PlanContext, Registry, Solution};
use sward_core::problem::IndexedStop;
use sward_core::{Instance, Problem};
use sward_policy::planners::is_learned;

/// The planner that runs instead of a learned one when its model could not be loaded:
/// the strongest of the core's.
pub const FALLBACK_PLANNER: &str = kc_ls::INFO.name;

/// Where a learned planner's model stands, as the worker reports it and the page shows it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolicyPhase {
    Loading,
    Loaded,
    Failed,
}

impl PolicyPhase {
    /// The value of the page's `data-policy` attribute that tests wait on.
    pub fn data_value(self) -> &'static str {
        match self {
            PolicyPhase::Loading => "loading",
            PolicyPhase::Loaded => "loaded",
            PolicyPhase::Failed => "failed",
        }
    }

    /// The planner select's label for `name`, with a hint where a learned planner cannot
    /// run as itself.
    pub fn planner_label(self, name: &str, learned: bool) -> String {
        match self {
            _ if !learned => name.to_string(),
            PolicyPhase::Loaded => name.to_string(),
            PolicyPhase::Loading => format!("{name} (loading…)"),
            // Short, so the select keeps its width; the paragraph under it says more.
            PolicyPhase::Failed => format!("{name} (unavailable)"),
        }
    }
}

/// The planner that runs when `requested` is chosen: itself, or [`FALLBACK_PLANNER`] for
/// a learned one whose policy failed to load. A learned one whose policy is still loading
/// is refused, with a sentence for the status line.
pub fn effective_planner(requested: &str, policy: PolicyPhase) -> Result<&str, String> {
    match policy {
        _ if !is_learned(requested) => Ok(requested),
        PolicyPhase::Loaded => Ok(requested),
        PolicyPhase::Failed => Ok(FALLBACK_PLANNER),
        PolicyPhase::Loading => Err(format!(
            "The learned policy is still loading: plan with {requested} once it has loaded, or choose another planner"
        )),
    }
}

/// What one planning run produced: what the planning worker sends back to the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Solved {
    /// The planner that ran.
    pub planner: String,
    /// The learned planner that was chosen, where [`FALLBACK_PLANNER`] ran instead.
    pub fell_back_from: Option<String>,
    /// One route of (region index, circles) per UAV.
    pub solution: Solution,
    pub planning_ms: f64,
}

/// The planners of the core, as [`solve_instance`] takes them: what the page's thread
/// can run without the planning worker.
pub fn core_planners(name: &str, problem: &Problem) -> Result<Solution, String> {
    Registry::core()
        .solve(name, problem, &PlanContext::default())
        .map_err(|error| error.to_string())
}

/// Plans `instance` with the `requested` planner (or the one that stands in for it, see
/// [`effective_planner`]) by `solve` (the planners where this runs), timing it with
/// `now_ms` (a millisecond clock, e.g. `performance.now()`).
pub fn solve_instance(
    instance: &Instance,
    requested: &str,
    policy: PolicyPhase,
    solve: &dyn Fn(&str, &Problem) -> Result<Solution, String>,
    now_ms: &dyn Fn() -> f64,
) -> Result<Solved, String> {
    let planner_name = effective_planner(requested, policy)?;
    let problem = Problem::new(instance);
    let started_ms = now_ms();
    let solution = solve(planner_name, &problem).map_err(|e| format!("Planning failed: {e}"))?;
    let planning_ms = (now_ms() - started_ms).max(0.0);
    Ok(Solved {
        planner: planner_name.to_string(),
        fell_back_from: (planner_name != requested).then(|| requested.to_string()),
        solution,
        planning_ms,
    })
}

/// A campaign planned for the page: what the worker sends back for a campaign request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSolved {
    /// The campaign (`sward-campaign/1`), its planner the one that ran.
    pub campaign: Campaign,
    /// The sortie goal of the campaign kept (`campaign::SortieGoal::name`).
    pub goal: String,
    /// The learned planner that was chosen, where [`FALLBACK_PLANNER`] ran instead.
    pub fell_back_from: Option<String>,
    /// The whole planning, every goal's campaign included.
    pub planning_ms: f64,
    /// No campaign of the instance takes fewer sorties: the payload and batteries' count,
    /// raised by column generation where it proved more in its time
    /// ([`sward_core::campaign::fewest_sorties_proven`]).
    pub fewest_sorties: usize,
}

/// Plans a campaign of `instance` (fleet included) with the `requested` planner, or the
/// one that stands in for it ([`effective_planner`]), sortie after sortie by `solve`,
/// with `turnaround_s` between sorties and every goal tried, as `sward campaign` does.
/// `progress` is told how far the whole planning is, 0 to 1, before each sortie; the
/// sorties are timed with `now_ms`. Then the fewest sorties any campaign takes is proven
/// until `proof`.
#[allow(clippy::too_many_arguments)]
pub fn solve_campaign(
    instance: &Instance,
    requested: &str,
    policy: PolicyPhase,
    turnaround_s: f64,
    solve: &dyn Fn(&str, &Problem) -> Result<Solution, String>,
    now_ms: &dyn Fn() -> f64,
    progress: &dyn Fn(f64),
    proof: &Deadline<'_>,
) -> Result<CampaignSolved, String> {
    let planner_name = effective_planner(requested, policy)?;
    let options = CampaignOptions {
        turnaround_s,
        ..CampaignOptions::default()
    };
    let started_ms = now_ms();
    let planned = plan_campaign(instance, planner_name, &options, |left, done| {
        progress(done);
        let problem = Problem::new(left);
        let sortie_ms = now_ms();
        let solution =
            solve(planner_name, &problem).map_err(|e| format!("Planning a sortie failed: {e}"))?;
        Ok::<_, String>(planner::to_plan(
            &problem,
            planner_name,
            &solution,
            (now_ms() - sortie_ms).max(0.0),
        ))
    })?;
    let fewest_sorties = sward_core::campaign::fewest_sorties_proven(
        instance,
        &planned.campaign,
        &sward_core::bound::cg::Options::default(),
        proof,
    )
    .at_least;
    Ok(CampaignSolved {
        fewest_sorties,
        campaign: planned.campaign,
        goal: planned.goal.name().to_string(),
        fell_back_from: (planner_name != requested).then(|| requested.to_string()),
        planning_ms: (now_ms() - started_ms).max(0.0),
    })
}

/// How long a campaign proves its fewest sorties where no time limit says, s: the page's
/// own thread, and a worker's campaign without one.
pub const CAMPAIGN_PROOF_S: f64 = 1.0;

/// The share of `limit_s` spent since the clock's first reading, on `now_ms`: the clock
/// of a phase that starts when it first asks (a campaign's proof, after its sorties).
pub fn clock_from_first_reading<'a>(
    now_ms: &'a dyn Fn() -> f64,
    limit_s: f64,
) -> impl Fn() -> f64 + 'a {
    let started_ms = std::cell::Cell::new(f64::NAN);
    move || {
        if started_ms.get().is_nan() {
            started_ms.set(now_ms());
        }
        (now_ms() - started_ms.get()) / (limit_s * 1e3)
    }
}

/// A bound proved for the page: what the worker sends back for a bound request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Proved {
    /// The proven upper bound on the objective of any plan of the instance.
    pub bound: f64,
    /// How: `column-generation`, or `lagrangian-lp` where the column generation proved
    /// no less in its time ([`sward_core::bound::Bound::method`]).
    pub method: String,
    /// Whether the column generation converged (its LP optimum over ng-routes).
    pub converged: bool,
    /// Whether the field has more regions in reach than the column generation takes
    /// ([`cg::MAX_REGIONS`]), so that it did not run.
    #[serde(default)]
    pub too_large: bool,
    pub ms: f64,
}

/// Proves a bound on `instance` by column generation until `deadline`, seeded with the
/// routes of `solution` where it is a feasible plan of the instance (an edit can have
/// outdated it; the bound does not need a seed). Timed with `now_ms`.
pub fn prove_bound(
    instance: &Instance,
    solution: &Solution,
    deadline: &Deadline<'_>,
    now_ms: &dyn Fn() -> f64,
) -> Proved {
    let started_ms = now_ms();
    let problem = Problem::new(instance);
    let fits = solution.len() <= problem.uavs
        && solution
            .iter()
            .flatten()
            .all(|&IndexedStop { region: site, .. }| site < problem.sites.len());
    let feasible =
        fits && evaluate_on(&problem, &planner::to_plan(&problem, "", solution, 0.0)).feasible;
    let seeds = if feasible {
        std::slice::from_ref(solution)
    } else {
        &[]
    };
    let (bound, outcome) =
        column_generation_bound(&problem, seeds, &cg::Options::default(), deadline);
    Proved {
        bound: bound.bound,
        method: bound.method.to_string(),
        converged: outcome.converged,
        too_large: outcome.too_large,
        ms: (now_ms() - started_ms).max(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEMO: &str = include_str!("../../assets/demo.sward.json");

    #[test]
    fn a_learned_choice_waits_for_the_policy_or_falls_back_without_it() {
        assert_eq!(effective_planner("kc", PolicyPhase::Loading), Ok("kc"));
        assert_eq!(effective_planner("kc", PolicyPhase::Failed), Ok("kc"));
        assert_eq!(
            effective_planner("kc-bfprl", PolicyPhase::Failed),
            Ok(FALLBACK_PLANNER)
        );
        assert_eq!(
            effective_planner("kc-bfprl", PolicyPhase::Loaded),
            Ok("kc-bfprl")
        );
        let waiting = effective_planner("bfprl", PolicyPhase::Loading).expect_err("waits");
        assert!(waiting.contains("still loading"), "{waiting}");
        assert!(!is_learned(FALLBACK_PLANNER));
    }

    /// A run is timed on the caller's clock and says which planner stood in.
    #[test]
    fn a_run_is_timed_on_the_callers_clock_and_names_its_stand_in() {
        let instance = Instance::from_json(DEMO).expect("demo loads").instance;
        let ticks = std::cell::Cell::new(10.0);
        let clock = || {
            let now = ticks.get();
            ticks.set(now + 2.5);
            now
        };
        let solved = solve_instance(
            &instance,
            "kc-bfprl",
            PolicyPhase::Failed,
            &core_planners,
            &clock,
        )
        .expect("falls back");
        assert_eq!(solved.planner, FALLBACK_PLANNER);
        assert_eq!(solved.fell_back_from.as_deref(), Some("kc-bfprl"));
        assert_eq!(solved.planning_ms, 2.5);
        assert_eq!(solved.solution.len(), instance.fleet.uavs);
        let unknown = solve_instance(
            &instance,
            "nonesuch",
            PolicyPhase::Loaded,
            &core_planners,
            &clock,
        )
        .expect_err("refused");
        assert!(unknown.starts_with("Planning failed: "), "{unknown}");
    }

    /// A campaign of the demo restores every eligible circle in sorties that each pass
    /// the check on what the earlier ones left; progress rises from 0 and stays below 1;
    /// a learned choice without its policy falls back and says so.
    #[test]
    fn a_campaign_is_planned_sortie_by_sortie_and_checks() {
        let instance = Instance::from_json(DEMO).expect("demo loads").instance;
        let progress = std::cell::RefCell::new(Vec::new());
        // The proof's time ends after a thousand readings, whatever the machine.
        let readings = std::cell::Cell::new(0.0);
        let proof_spent = || {
            readings.set(readings.get() + 1.0);
            readings.get() / 1000.0
        };
        let solved = solve_campaign(
            &instance,
            "kc-bfprl",
            PolicyPhase::Failed,
            300.0,
            &core_planners,
            &|| 0.0,
            &|done| progress.borrow_mut().push(done),
            &Deadline::new(&proof_spent),
        )
        .expect("plans");
        assert_eq!(solved.fell_back_from.as_deref(), Some("kc-bfprl"));
        assert_eq!(solved.campaign.planner, FALLBACK_PLANNER);
        let checked = sward_core::campaign::evaluate_campaign(&instance, &solved.campaign);
        assert!(checked.feasible);
        assert!(checked.metrics.sorties >= 2, "{:?}", checked.metrics);
        let simple = sward_core::campaign::fewest_sorties_bound(&instance);
        assert!((simple..=checked.metrics.sorties).contains(&solved.fewest_sorties));
        assert_eq!(checked.metrics.circles, checked.metrics.eligible_circles);
        assert_eq!(solved.campaign.turnaround_s, 300.0);
        let progress = progress.into_inner();
        assert_eq!(progress.first(), Some(&0.0));
        assert!(progress.windows(2).all(|w| w[0] <= w[1]) && progress.iter().all(|&d| d < 1.0));
        assert!(["objective", "circles", "seed"].contains(&solved.goal.as_str()));
        let waiting = solve_campaign(
            &instance,
            "bfprl",
            PolicyPhase::Loading,
            0.0,
            &core_planners,
            &|| 0.0,
            &|_| {},
            &Deadline::NONE,
        )
        .expect_err("waits");
        assert!(waiting.contains("still loading"), "{waiting}");
    }

    /// The worker's bound on the demo, cut short after a few iterations: proven (no less
    /// than the plan it is seeded with) and never above the Lagrangian bound; a seed that
    /// no longer fits the instance (an edit outdated it) is dropped, not a panic.
    #[test]
    fn a_bound_is_proved_above_the_plan_and_a_stale_seed_is_dropped() {
        let instance = Instance::from_json(DEMO).expect("demo loads").instance;
        let solution = core_planners("kc", &Problem::new(&instance)).expect("plans");
        let problem = Problem::new(&instance);
        let objective = evaluate_on(&problem, &planner::to_plan(&problem, "kc", &solution, 0.0))
            .metrics
            .objective;
        let lagrangian = sward_core::bound::upper_bound(&problem).bound;
        // A clock that says the time is up after three pricings' worth of checks.
        let checks = std::cell::Cell::new(0u32);
        let spent = || {
            checks.set(checks.get() + 1);
            f64::from(checks.get()) / 3.0
        };
        let proved = prove_bound(&instance, &solution, &Deadline::new(&spent), &|| 0.0);
        assert!(proved.bound >= objective, "{proved:?} below {objective}");
        assert!(proved.bound <= lagrangian, "{proved:?} above {lagrangian}");
        let stale = vec![vec![IndexedStop::new(instance.regions.len() + 3, 1)]];
        checks.set(0);
        let unseeded = prove_bound(&instance, &stale, &Deadline::new(&spent), &|| 0.0);
        assert!(unseeded.bound >= objective && unseeded.bound <= lagrangian);
    }
}
