//! What the Lagrangian bound (the parent module) and the column generation (`cg`) share:
//! the rounding margin, the servable sites and each site's two nearest neighbours. In a
//! module below both, so that neither names the other both ways.

use crate::model::Point;
use crate::problem::Problem;

/// The relative margin every reported bound is raised by, so that the rounding of its
/// sums (a few units in the last place) can never put it below a plan's objective.
pub(super) const ROUND_UP: f64 = 1e-12;

/// The two shortest distances from each of `points` to another of them, by a uniform grid
/// of about one point a cell searched in growing rings: near-linear in the number of
/// points for any spread, where the pairwise scan was quadratic. Exact (the same two
/// distances the pairwise scan finds).
pub(super) fn two_nearest(points: &[Point]) -> Vec<(f64, f64)> {
    let n = points.len();
    if n < 2 {
        return vec![(f64::INFINITY, f64::INFINITY); n];
    }
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let side = ((hi.x - lo.x).max(hi.y - lo.y)).max(f64::MIN_POSITIVE);
    let per_axis = ((n as f64).sqrt().ceil() as usize).clamp(1, 4096);
    let cell = side / per_axis as f64;
    let index = |v: f64, from: f64| (((v - from) / cell) as usize).min(per_axis - 1);
    let mut cells: Vec<Vec<usize>> = vec![Vec::new(); per_axis * per_axis];
    for (k, p) in points.iter().enumerate() {
        cells[index(p.y, lo.y) * per_axis + index(p.x, lo.x)].push(k);
    }
    points
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let (cx, cy) = (index(p.x, lo.x), index(p.y, lo.y));
            let (mut e1, mut e2) = (f64::INFINITY, f64::INFINITY);
            for ring in 0..per_axis {
                // Every point outside this ring's square is at least `ring * cell` away
                // (less the point's offset within its own cell, hence `ring - 1`).
                if ring >= 1 && e2 <= (ring - 1) as f64 * cell {
                    break;
                }
                // The cells at Chebyshev distance `ring` from the point's cell.
                let (r, side) = (ring as i64, per_axis as i64);
                let (cx, cy) = (cx as i64, cy as i64);
                let mut visit = |x: i64, y: i64| {
                    if !(0..side).contains(&x) || !(0..side).contains(&y) {
                        return;
                    }
                    for &j in &cells[(y * side + x) as usize] {
                        if j != k {
                            let d = points[j].distance(*p);
                            if d < e1 {
                                e2 = e1;
                                e1 = d;
                            } else if d < e2 {
                                e2 = d;
                            }
                        }
                    }
                };
                if r == 0 {
                    visit(cx, cy);
                    continue;
                }
                for x in cx - r..=cx + r {
                    visit(x, cy - r);
                    visit(x, cy + r);
                }
                for y in cy - r + 1..cy + r {
                    visit(cx - r, y);
                    visit(cx + r, y);
                }
            }
            (e1, e2)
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
