//! What the Lagrangian bound (the parent module) and the column generation (`cg`) share:
//! the rounding margin and when a plan meets a bound, the servable sites and each site's
//! two nearest neighbours. In a module below both, so that neither names the other both
//! ways (and so that the planners' ceiling, `planner::context`, asks [`meets`] here).

use crate::model::Point;
use crate::near::Grid;
use crate::problem::{Place, Problem};

/// The relative margin every reported bound is raised by, so that the rounding of its
/// sums (a few units in the last place) can never put it below a plan's objective.
pub(super) const ROUND_UP: f64 = 1e-12;

/// How far below a bound a plan may score and still meet it, relative to the bound: the
/// margin every bound is raised by ([`ROUND_UP`]) and a few units in the last place for
/// the rounding of the objective's compensated sum and of this comparison. A plan farther
/// below is not called optimal, however small the gap looks (this was 1e-9 once, a
/// thousand times the margin: at 1e21 it let a gap of 1e12 pass). Where every weight is
/// whole, the column generation's bound is rounded down to a whole number first
/// (`integral` in `bound.rs`), so a plan at a whole-number optimum meets it exactly.
const MEETS_BOUND_TOLERANCE: f64 = ROUND_UP + 2.0 * f64::EPSILON;

/// Whether a plan scoring `objective` meets the proven `bound` (to its rounding margin),
/// which proves the plan optimal.
pub fn meets(bound: f64, objective: f64) -> bool {
    objective >= bound - MEETS_BOUND_TOLERANCE * bound.abs()
}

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
                    problem.leg_m(Place::Depot, Place::Site(i)) * problem.flight_j_per_m(s.seed_kg)
                        + s.least_j_per_circle
                        + problem.leg_m(Place::Site(i), Place::Landing) * f0,
                )
        })
        .collect()
}
