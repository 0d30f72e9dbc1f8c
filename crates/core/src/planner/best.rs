//! `best`: the core's searches combined, for a time limit or a budget. It anneals with
//! [`sisr`](super::sisr) (the strongest on the team-orienteering instances and on large
//! fields), then hands the plan to `kc+ls`'s iterated local search, whose 2-opt, or-opt,
//! inter-route moves and circle growth help on the paper's fields of up to 160 regions
//! (ahead of both at 0.1 s there; `docs/SEARCH.md` compares the three at equal time). On
//! fields larger than [`LOCAL_SEARCH_REGIONS`] the local search is left out: its descents
//! and polish around the rounds take 0.69 s at 1280 regions (criterion's `local_search`
//! group, rounds-0), a third of a 2 s limit, and the annealing has all the time. Where no
//! eligible region holds more than one circle (the team-orienteering case) there is no
//! circle to grow or re-divide, which is what the local search adds, so the annealing
//! has all the time there too: `docs/SEARCH.md` measures `sisr` alone ahead on p4.3.

use super::api::{Planner, PlannerInfo};
use super::context::{Budget, PlanContext, PlanError, Solution};
use super::kc_ls::objective;
use super::local_search;
use super::sisr::Sisr;
use crate::problem::Problem;

/// The `best` planner.
#[derive(Debug, Clone, Copy, Default)]
pub struct Best;

/// What the planner is, for the registry.
pub const INFO: PlannerInfo = PlannerInfo {
    name: "best",
    description: "sisr's annealing, then kc+ls's local search on fields of up to 400 regions with circles to share (sisr alone elsewhere)",
    needs_model: false,
    searches: true,
};

/// Eligible regions above which the local search phase is left out.
pub const LOCAL_SEARCH_REGIONS: usize = 400;
/// The share of the time (or of the budget's rounds) that the annealing has when the
/// local search follows it; the local search has the rest.
const ANNEAL_SHARE: f64 = 0.6;

/// Whether the local search phase follows the annealing: on fields of at most
/// [`LOCAL_SEARCH_REGIONS`] eligible regions with circles to share among a route's stops.
fn local_search_helps(problem: &Problem) -> bool {
    let eligible = problem.sites.iter().filter(|s| s.eligible).count();
    eligible <= LOCAL_SEARCH_REGIONS && problem.shares_circles()
}

impl Planner for Best {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        if !local_search_helps(problem) {
            return Sisr.solve(problem, ctx);
        }
        let annealing = PlanContext {
            deadline: ctx.deadline.until(ANNEAL_SHARE),
            progress: ctx.progress.span(0.0, ANNEAL_SHARE),
            ..*ctx
        };
        let start = Sisr.solve(problem, &annealing)?;
        // A plan that meets the ceiling is optimal: nothing is left to search for.
        if ctx.reached(objective(problem, &start)) {
            ctx.progress.report(1.0);
            return Ok(start);
        }
        // The local search has the rest of the time, or the budget's own rounds.
        let searching = PlanContext {
            budget: Budget {
                restarts: 1,
                ..ctx.budget
            },
            deadline: ctx.deadline.after(ANNEAL_SHARE),
            progress: ctx.progress.span(ANNEAL_SHARE, 1.0),
            ..*ctx
        };
        Ok(local_search::improve(problem, start, &searching))
    }
}
