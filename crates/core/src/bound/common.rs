//! What the Lagrangian bound (the parent module) and the column generation (`cg`) share:
//! the rounding margin, the servable sites and each site's two nearest neighbours. In a
//! module below both, so that neither names the other both ways.

use crate::model::Point;
use crate::near::Grid;
use crate::problem::Problem;

/// The relative margin every reported bound is raised by, so that the rounding of its
/// sums (a few units in the last place) can never put it below a plan's objective.
pub(super) const ROUND_UP: f64 = 1e-12;

/// The two shortest distances from each of `points` to another of them (infinite where
/// there is none), by the grid of [`crate::near`]: near-linear in the number of points
/// for any spread, and exact.
pub(super) fn two_nearest(points: &[Point]) -> Vec<(f64, f64)> {
    let grid = Grid::new(points);
    (0..points.len())
        .map(|k| {
            let two = grid.nearest(points[k], 2, |j| j != k);
            let at = |i: usize| two.get(i).map_or(f64::INFINITY, |&(d, _)| d);
            (at(0), at(1))
        })
        .collect()
}

/// The servable sites: eligible, and reachable with one circle on an otherwise empty
/// flight. No plan serves any other.
pub(super) fn servable(problem: &Problem) -> Vec<usize> {
    let f0 = problem.flight_j_per_m(0.0);
    (0..problem.sites.len())
        .filter(|&i| {
            let s = &problem.sites[i];
            s.eligible
                && s.circles >= 1
                && problem.payload_fits(s.seed_kg)
                && problem.energy_fits(
                    problem.depot.distance(s.pos) * problem.flight_j_per_m(s.seed_kg)
                        + s.task_j
                        + s.pos.distance(problem.landing) * f0,
                )
        })
        .collect()
}
