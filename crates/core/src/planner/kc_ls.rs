//! `kc+ls`: the KC schedule with the greedy route planner (or the fleet-wide greedy plan
//! where that is better), then the iterated local search, best of the budget's restarts.

use super::api::{Planner, PlannerInfo};
use super::context::{PlanContext, PlanError, Solution};
use super::kc::{self, KcParams};
use super::progress::{self, Progress};
use super::route::GreedyRoute;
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

/// The share of each restart's time limit after which the fleet-wide greedy start stops
/// inserting (cut short, it is a worse start, and the KC schedule starts the search).
const GREEDY_SHARE: f64 = 0.25;

impl Planner for KcLs {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        best_of_restarts(problem, ctx, |ctx| {
            // The search starts from the KC schedule, or from the fleet-wide greedy plan
            // where that is better (KC's partition can misfit, e.g. with a far landing site).
            let scheduled = kc::schedule(
                problem,
                &GreedyRoute,
                &KcParams::default(),
                ctx.seed,
                ctx.progress.span(0.0, SCHEDULE_SHARE),
            )?;
            // Under a time limit the greedy plan may take only its share: on a large
            // field it is seconds, and the search is what the limit is for.
            let greedy = greedy::construct_within(problem, ctx.deadline.until(GREEDY_SHARE));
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
