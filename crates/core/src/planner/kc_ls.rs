//! `kc+ls`: the KC schedule with the greedy route planner (or the fleet-wide greedy plan
//! where that is better), then the iterated local search, best of the budget's restarts.

use super::api::{Planner, PlannerInfo};
use super::context::{PlanContext, PlanError, Solution};
use super::kc::{self, KcParams};
use super::progress::{self, Progress};
use super::route::GreedyRouteWithin;
use super::{greedy, local_search};
use crate::problem::Problem;

/// The `kc+ls` planner.
#[derive(Debug, Clone, Copy, Default)]
pub struct KcLs;

/// What the planner is, for the registry.
pub const INFO: PlannerInfo = PlannerInfo {
    name: "kc+ls",
    description: "kc (or greedy where better), then iterated local search: 2-opt, or-opt, relocate, swap, re-insertion; circles re-divided by the area allocation",
    needs_model: false,
    searches: true,
};

/// The share of each `kc+ls` restart that its KC schedule stands for in the progress
/// reports; the local search has the rest.
const SCHEDULE_SHARE: f64 = 0.05;

/// The shares of each restart's time limit after which its starts stop planning: the
/// fleet-wide greedy plan, then the KC schedule.
const GREEDY_TIME: f64 = 0.2;
const SCHEDULE_TIME: f64 = 0.4;

impl Planner for KcLs {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        best_of_restarts(problem, ctx, |ctx| {
            // The search starts from the KC schedule, or from the fleet-wide greedy plan
            // where that is better (KC's partition can misfit, e.g. with a far landing site).
            // Under a time limit each start takes at most its share of it: on a large
            // field the greedy plan and KC's schedule are seconds, and the search is what
            // the limit is for. Cut short, either is a worse start; the greedy plan,
            // faster there, goes first.
            let greedy = greedy::construct_within(problem, ctx.deadline.until(GREEDY_TIME));
            let scheduling = ctx.deadline.until(SCHEDULE_TIME);
            let scheduled = kc::schedule_within(
                problem,
                &GreedyRouteWithin(scheduling),
                &KcParams::default(),
                ctx.seed,
                ctx.progress.span(0.0, SCHEDULE_SHARE),
                scheduling,
            )?;
            let start = if objective(problem, &greedy) > objective(problem, &scheduled) {
                greedy
            } else {
                scheduled
            };
            Ok(local_search::improve(
                problem,
                start,
                &ctx.with_progress(ctx.progress.span(SCHEDULE_SHARE, 1.0)),
            ))
        })
    }
}

/// The objective of a solution.
pub(crate) fn objective(problem: &Problem, solution: &Solution) -> f64 {
    solution.iter().map(|r| problem.route_objective(r)).sum()
}

/// Runs `plan` once per restart of the budget (seeds `seed`, `seed + 1`, ...) and keeps the
/// plan of highest objective (the first of equals). Each restart gets an equal part of the
/// progress and of the deadline, in the context `plan` is given.
pub fn best_of_restarts(
    problem: &Problem,
    ctx: &PlanContext<'_>,
    plan: impl Fn(&PlanContext<'_>) -> Result<Solution, PlanError>,
) -> Result<Solution, PlanError> {
    let restarts = ctx.budget.restarts.max(1) as usize;
    let restart = |r: usize| -> Result<Solution, PlanError> {
        let part: Progress<'_> = progress::part(ctx.progress, r, restarts);
        plan(&PlanContext {
            seed: ctx.seed.wrapping_add(r as u64),
            deadline: ctx.deadline.part(r, restarts),
            progress: part,
            ..*ctx
        })
    };
    let mut best = restart(0)?;
    let mut best_objective = objective(problem, &best);
    for r in 1..restarts {
        if ctx.reached(best_objective) {
            break;
        }
        let candidate = restart(r)?;
        let o = objective(problem, &candidate);
        if o > best_objective {
            best = candidate;
            best_objective = o;
        }
    }
    ctx.progress.report(1.0);
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{Budget, Deadline};
    use crate::scenario::Scenario;

    /// The evaluator accepts the plan: every route feasible, each region served at most
    /// once.
    fn assert_valid(problem: &Problem, solution: &Solution) {
        let plan = crate::planner::to_plan(problem, INFO.name, solution, 0.0);
        let evaluation = crate::eval::evaluate_on(problem, &plan);
        assert!(evaluation.feasible, "{:?}", evaluation.violations);
    }

    /// With its time spent before it starts, `kc+ls` still returns a feasible plan: its
    /// starts insert nothing and plan no baseline, and KC's execution alone gives the
    /// regions out.
    #[test]
    fn a_spent_deadline_still_gives_a_feasible_plan() {
        let instance = Scenario {
            uavs: 3,
            regions: 60,
        }
        .generate(Some(15), 2);
        let problem = Problem::new(&instance);
        let spent = || 1.0;
        let ctx = PlanContext {
            deadline: Deadline::new(&spent),
            ..PlanContext::seeded(1)
        };
        let solution = KcLs.solve(&problem, &ctx).unwrap_or_default();
        assert_valid(&problem, &solution);
        assert!(objective(&problem, &solution) > 0.0, "nothing planned");
    }

    /// On a field of more unserved regions than the repair offers everywhere
    /// (`local_search`'s `REPAIR_EVERYWHERE`), the repair offers the regions near the
    /// routes it touched, and the search still ends feasible and no worse than its start.
    #[test]
    fn a_large_field_is_searched_with_nearby_repairs() {
        // Routes of a few dozen stops (the fleet of a field of 100 regions), so that the
        // descents stay quick.
        let mut instance = Scenario {
            uavs: 2,
            regions: 2_500,
        }
        .generate(Some(10), 3);
        instance.fleet = Scenario {
            uavs: 2,
            regions: 100,
        }
        .generate(Some(10), 3)
        .fleet;
        let problem = Problem::new(&instance);
        let start = greedy::construct(&problem);
        let ctx = PlanContext {
            budget: Budget {
                iterations: 4,
                restarts: 1,
            },
            ..PlanContext::seeded(5)
        };
        let searched = local_search::improve(&problem, start.clone(), &ctx);
        assert_valid(&problem, &searched);
        let unserved = crate::planner::polish::unserved(&problem, &start).len();
        assert!(
            unserved > 2_000,
            "{unserved} unserved: the field is too small"
        );
        assert!(objective(&problem, &searched) >= objective(&problem, &start) * (1.0 - 1e-9));
    }
}
