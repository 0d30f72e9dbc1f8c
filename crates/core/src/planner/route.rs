//! The single-UAV planner interface: given one UAV's assigned regions (the fleet's battery,
//! hopper, depot and landing site come with the problem), return a feasible route with
//! circles per stop. The KC scheduler calls it; the learned policy implements it too.

use super::context::{Deadline, PlanError};
use super::insertion::{insert_greedily, insert_greedily_within};
use super::progress::Progress;
use super::route_moves::descend_route;
use crate::problem::{IndexedStop, Problem};

/// Plans one UAV's route over a subset of sites.
pub trait RoutePlanner {
    /// The name that planners built on it carry, e.g. `kc` with the greedy route planner.
    fn name(&self) -> &'static str;

    /// A feasible route visiting some of `sites` (each at most once, only eligible ones),
    /// with at least one circle per stop. `seed` is for planners that draw. It reports to
    /// `progress` how far along it is (the last report is 1); progress changes nothing in
    /// the route. An error (a learned model that fails) ends the plan around it: no
    /// scheduler plans around a route that silently came back empty.
    fn plan_route(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PlanError>;
}

/// Best-ratio insertion on one route, then 2-opt and or-opt with circle growth, then
/// insertion again into what the shorter order freed.
#[derive(Debug, Clone, Copy, Default)]
pub struct GreedyRoute;

impl RoutePlanner for GreedyRoute {
    fn name(&self) -> &'static str {
        "greedy"
    }

    fn plan_route(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PlanError> {
        GreedyRouteWithin(Deadline::NONE).plan_route(problem, sites, seed, progress)
    }
}

/// [`GreedyRoute`] whose insertions stop once the deadline is over (the route stays
/// feasible): for a search whose time limit includes its start.
#[derive(Debug, Clone, Copy)]
pub struct GreedyRouteWithin<'a>(pub Deadline<'a>);

impl RoutePlanner for GreedyRouteWithin<'_> {
    fn name(&self) -> &'static str {
        GreedyRoute.name()
    }

    fn plan_route(
        &self,
        problem: &Problem,
        sites: &[usize],
        _seed: u64,
        progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PlanError> {
        let mut routes = vec![Vec::new()];
        let mut open = eligible(problem, sites);
        insert_greedily_within(problem, &mut routes, &mut open, &|_, _| true, self.0);
        let mut route = routes.pop().unwrap_or_default();
        if !self.0.is_over() {
            route = improve_route(problem, route, sites);
        }
        progress.report(1.0);
        Ok(route)
    }
}

fn eligible(problem: &Problem, sites: &[usize]) -> Vec<usize> {
    sites
        .iter()
        .copied()
        .filter(|&j| problem.sites[j].eligible)
        .collect()
}

/// The single-route finish of [`GreedyRoute`], for any constructed route over `sites`:
/// 2-opt and or-opt with circle growth, then best-ratio insertion of the sites of `sites`
/// the route leaves out into what the shorter order freed. The result is feasible when
/// `route` is, and no worse.
pub fn improve_route(
    problem: &Problem,
    mut route: Vec<IndexedStop>,
    sites: &[usize],
) -> Vec<IndexedStop> {
    descend_route(problem, &mut route);
    let mut open = eligible(problem, sites);
    open.retain(|j| !route.iter().any(|s| s.region == *j));
    let mut routes = vec![route];
    insert_greedily(problem, &mut routes, &mut open, &|_, _| true);
    routes.pop().unwrap_or_default()
}
