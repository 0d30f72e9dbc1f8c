//! [`polish`], the finish of every planner that fixes its orders: the area allocation
//! re-divides each route's circles for its final order, what that freed is filled by
//! insertion, and the circles of each stop grow while they fit.

use super::allocation::{allocate, Search};
use super::context::{Deadline, Solution};
use super::insertion::insert_greedily_within;
use super::progress::{part, Progress};
use super::route_moves::grow;
use crate::problem::{IndexedStop, Problem};

/// The eligible sites no route serves.
pub(crate) fn unserved(problem: &Problem, routes: &[Vec<IndexedStop>]) -> Vec<usize> {
    let mut served = vec![false; problem.sites.len()];
    for r in routes {
        for &IndexedStop { region: s, .. } in r {
            served[s] = true;
        }
    }
    (0..problem.sites.len())
        .filter(|&j| problem.sites[j].eligible && !served[j])
        .collect()
}

/// Re-divides each route's circles for its order by the area allocation, when that gains;
/// each route done is an equal part of `progress`.
/// Once `deadline` is over, the routes left keep their circles.
fn reallocate(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    progress: Progress<'_>,
    deadline: Deadline<'_>,
) {
    let n = routes.len();
    for (u, r) in routes.iter_mut().enumerate() {
        if deadline.is_over() {
            break;
        }
        let order: Vec<usize> = r.iter().map(|&IndexedStop { region: s, .. }| s).collect();
        let current = problem.route_objective(r);
        // The route's own circles are the incumbent: the bound prunes what cannot beat them.
        let a = allocate(problem, &order, r, Search::POLISH);
        if a.objective > current && problem.route_feasible(&a.stops) {
            *r = a.stops;
        }
        part(progress, u, n).report(1.0);
    }
}

/// The finish every planner that fixes its orders gets: the area allocation on each
/// route's final order, then unserved regions inserted into what that freed, then each
/// stop's circles grown while they fit. The area allocation stands for most of `progress`;
/// the last report is 1.
pub(crate) fn polish(problem: &Problem, routes: &mut Solution, progress: Progress<'_>) {
    polish_within(problem, routes, progress, Deadline::NONE);
}

/// [`polish`] that re-divides the circles of no more routes, and inserts no more
/// regions, once `deadline` is over (the growth after them is cheap, and always runs).
pub(crate) fn polish_within(
    problem: &Problem,
    routes: &mut Solution,
    progress: Progress<'_>,
    deadline: Deadline<'_>,
) {
    reallocate(
        problem,
        routes,
        progress.span(0.0, REALLOCATE_SHARE),
        deadline,
    );
    let mut open = unserved(problem, routes);
    insert_greedily_within(problem, routes, &mut open, &|_, _| true, deadline);
    for r in routes.iter_mut() {
        grow(problem, r);
    }
    progress.report(1.0);
}

/// The share of [`polish`]'s span that the area allocation stands for.
const REALLOCATE_SHARE: f64 = 0.9;
