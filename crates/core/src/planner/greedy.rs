//! The greedy constructive multi-UAV planner.
//!
//! Rule: repeatedly, over every UAV and every unserved eligible region, insert the region
//! at the position of its cheapest detour in that UAV's route with the most circles that
//! keep the route within payload and energy (found by bisection, since energy grows with
//! circles), and commit the one insertion with the highest objective gained per joule
//! added, `w_j sigma / delta E`. Stop when no insertion fits. Ties go to the lower UAV,
//! then the earlier region, so the plan is a function of the instance alone. The orders
//! found, each route's circles are re-divided by the area allocation ([`polish`]).

use super::api::{Planner, PlannerInfo};
use super::context::{Deadline, PlanContext, PlanError, Solution};
use super::insertion::insert_greedily_within;
use super::polish::polish;
use crate::problem::Problem;

/// The `greedy` planner: the fleet-wide insertion, then [`polish`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Greedy;

/// What the planner is, for the registry.
pub const INFO: PlannerInfo = PlannerInfo {
    name: "greedy",
    description: "best-ratio insertion: objective gained per joule, fleet-wide, until nothing fits; circles re-divided per route by the area allocation",
    needs_model: false,
    searches: false,
};

impl Planner for Greedy {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    /// Reports when the insertion is done and as the polish goes; the last report is 1.
    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        let mut routes = construct(problem);
        ctx.progress.report(CONSTRUCT_SHARE);
        polish(
            problem,
            &mut routes,
            ctx.progress.span(CONSTRUCT_SHARE, 1.0),
        );
        Ok(routes)
    }
}

/// The share of [`Greedy::solve`]'s span that the insertion stands for.
const CONSTRUCT_SHARE: f64 = 0.5;

/// The insertion alone, for planners that finish the plan their own way.
pub(crate) fn construct(problem: &Problem) -> Solution {
    construct_within(problem, Deadline::NONE)
}

/// [`construct`] that stops inserting once `deadline` is over, with the feasible plan of
/// the insertions made so far.
pub(crate) fn construct_within(problem: &Problem, deadline: Deadline<'_>) -> Solution {
    let mut routes: Solution = vec![Vec::new(); problem.uavs];
    let mut open: Vec<usize> = (0..problem.sites.len())
        .filter(|&j| problem.sites[j].eligible)
        .collect();
    insert_greedily_within(problem, &mut routes, &mut open, &|_, _| true, deadline);
    routes
}
