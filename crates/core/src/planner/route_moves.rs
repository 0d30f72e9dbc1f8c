//! Moves within one route: 2-opt, or-opt (segments of 1 to 3 stops) and circle growth,
//! each costed by the legs it changes ([`RouteLegs`]), and the single-route descent that
//! chains them. The fleet-wide search (`local_search`) and the route finish of the route
//! planners (`route::improve_route`) both descend routes with these.

use super::context::Deadline;
use crate::problem::{IndexedStop, Problem, RouteLegs};

/// Relative margin below which a change of energy does not count as a gain.
pub(crate) const EPS: f64 = 1e-12;

pub(crate) fn energy(problem: &Problem, route: &[IndexedStop]) -> f64 {
    problem.route_cost(route).energy_j
}

/// 2-opt: reverses a segment when that lowers the route's energy. A reversal changes
/// only the legs in and around the segment (the loads before and after it stay), so each
/// candidate is costed in time proportional to the segment ([`RouteLegs::reversal`]).
fn two_opt(problem: &Problem, route: &mut [IndexedStop], deadline: Deadline<'_>) -> bool {
    let n = route.len();
    if n < 2 {
        return false;
    }
    let mut improved = false;
    let total = energy(problem, route);
    let mut legs = RouteLegs::of(problem, route);
    for i in 0..n {
        if deadline.is_over() {
            break;
        }
        for j in i + 1..n {
            let (old, new) = legs.reversal(problem, i, j);
            if new < old - total * EPS {
                route[i..=j].reverse();
                legs = RouteLegs::of(problem, route);
                improved = true;
            }
        }
    }
    improved
}

/// Writes into `out` the route with its segment `[i, i + len)` moved to position `pos`
/// of the rest.
fn moved_into(route: &[IndexedStop], i: usize, len: usize, pos: usize, out: &mut Vec<IndexedStop>) {
    out.clear();
    let rest = route.len() - len;
    for p in 0..=rest {
        if p == pos {
            out.extend_from_slice(&route[i..i + len]);
        }
        if p < rest {
            out.push(route[if p < i { p } else { p + len }]);
        }
    }
}

/// Or-opt: moves a segment of 1 to 3 stops elsewhere in the route when that lowers energy.
/// A move changes only the legs between the segment's old and new places (the loads on
/// the legs before both and after both stay), so each candidate is costed over those legs
/// alone, with the energy of the legs before and after them ([`RouteLegs::moved`]).
fn or_opt(problem: &Problem, route: &mut Vec<IndexedStop>, deadline: Deadline<'_>) -> bool {
    let mut improved = false;
    let mut legs = RouteLegs::of(problem, route);
    let mut buffer = Vec::with_capacity(route.len());
    for len in 1..=3usize {
        let mut i = 0;
        while i + len <= route.len() && !deadline.is_over() {
            let rest = route.len() - len;
            let current = legs.total();
            let mut best: Option<(f64, usize)> = None;
            for pos in 0..=rest {
                if pos == i {
                    continue;
                }
                let e = legs.moved(problem, route, i, len, pos);
                if e < current * (1.0 - EPS) && best.is_none_or(|b| e < b.0) {
                    best = Some((e, pos));
                }
            }
            if let Some((_, pos)) = best {
                moved_into(route, i, len, pos, &mut buffer);
                std::mem::swap(route, &mut buffer);
                legs = RouteLegs::of(problem, route);
                improved = true;
            } else {
                i += 1;
            }
        }
    }
    improved
}

/// Raises the circles of stops below their region's circles while the route stays
/// feasible, best weight per kilogram of seed first.
pub(crate) fn grow(problem: &Problem, route: &mut [IndexedStop]) -> bool {
    let mut order: Vec<usize> = (0..route.len())
        .filter(|&k| route[k].circles < problem.sites[route[k].region].circles)
        .collect();
    order.sort_by(|&a, &b| {
        let ra =
            problem.sites[route[a].region].weight / (problem.sites[route[a].region].task_j + 1.0);
        let rb =
            problem.sites[route[b].region].weight / (problem.sites[route[b].region].task_j + 1.0);
        rb.total_cmp(&ra)
    });
    let mut improved = false;
    for k in order {
        let before = route[k].circles;
        let max = problem.sites[route[k].region].circles;
        match super::insertion::most_circles_at(problem, route, k, max) {
            Some((sigma, _)) if sigma >= before => {
                improved |= sigma > before;
            }
            _ => route[k].circles = before,
        }
    }
    improved
}

/// Descends one route: shorter orders, then more circles.
pub(crate) fn descend_route(problem: &Problem, route: &mut Vec<IndexedStop>) {
    descend_route_within(problem, route, Deadline::NONE);
}

/// [`descend_route`] that tries no more orders once `deadline` is over (a pass of 2-opt
/// over a route of hundreds of stops takes seconds: each reversal is costed along it).
pub(crate) fn descend_route_within(
    problem: &Problem,
    route: &mut Vec<IndexedStop>,
    deadline: Deadline<'_>,
) {
    let mut rounds = 0;
    while rounds < 20 && (two_opt(problem, route, deadline) | or_opt(problem, route, deadline)) {
        rounds += 1;
    }
    grow(problem, route);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::insertion::insert_greedily;
    use crate::scenario::Scenario;

    /// The leg costing agrees with the evaluator's cost of the rebuilt route: or-opt's
    /// moved segments for every segment, length and place, and 2-opt's reversals for
    /// every pair of ends, of a real route.
    #[test]
    fn a_moved_segment_costs_what_the_rebuilt_route_costs() {
        let instance = Scenario {
            uavs: 1,
            regions: 60,
        }
        .generate(Some(15), 5);
        let problem = Problem::new(&instance);
        // Built by insertion alone, so that the test does not run or-opt itself.
        let mut open: Vec<usize> = (0..problem.sites.len()).collect();
        let mut routes = vec![Vec::new()];
        insert_greedily(&problem, &mut routes, &mut open, &|_, _| true);
        let route = routes.pop().unwrap_or_default();
        assert!(route.len() >= 8, "the route has {} stops", route.len());
        let legs = RouteLegs::of(&problem, &route);
        let exact = energy(&problem, &route);
        assert!((legs.total() - exact).abs() <= 1e-12 * exact);
        let mut rebuilt = Vec::new();
        for len in 1..=3 {
            for i in 0..=route.len() - len {
                for pos in 0..=route.len() - len {
                    moved_into(&route, i, len, pos, &mut rebuilt);
                    let want = energy(&problem, &rebuilt);
                    let got = legs.moved(&problem, &route, i, len, pos);
                    assert!(
                        (got - want).abs() <= 1e-12 * want,
                        "segment {i}+{len} to {pos}: {got} against {want}"
                    );
                }
            }
        }
        for i in 0..route.len() {
            for j in i + 1..route.len() {
                let (old, new) = legs.reversal(&problem, i, j);
                let mut reversed = route.clone();
                reversed[i..=j].reverse();
                let want = energy(&problem, &reversed);
                let got = exact - old + new;
                assert!(
                    (got - want).abs() <= 1e-9 * want,
                    "reversal {i}..={j}: {got} against {want}"
                );
            }
        }
    }
}
