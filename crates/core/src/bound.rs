//! A proven upper bound on the objective (`sward bound`): the Lagrangian dual of a linear
//! relaxation with valid lower bounds on the energy every circle and every served region
//! costs.
//!
//! **The argument.** Take any feasible plan; let `sigma_i` be the circles it seeds in
//! region `i` (0 when unserved). For a route, flight energy is `sum_k d_k f(L_k)`. As `f` is
//! convex, `f(L) >= f(0) + f'(0) L`, so the flight energy is at least
//! `f(0) * length + f'(0) * sum_k d_k L_k`. The seed dropped at stop `i` is on board on
//! every leg from the depot to `i`, which together are at least `d(depot, i)` long, so
//! `sum_k d_k L_k >= sum_i q_i sigma_i d(depot, i)`. The route's length is at least
//! `sum_i (e1_i + e2_i) / 2` over its stops, where `e1_i <= e2_i` are the two shortest
//! distances from `i` to another servable region, the depot or the landing site (each
//! stop has two incident legs; a leg between two stops is shared, half to each). Hence
//! each circle of `i` costs at least `a_i = t_i + f'(0) q_i d(depot, i)` and serving `i`
//! at all costs at least `F_i = f(0) (e1_i + e2_i) / 2`. One UAV serves `i`, so
//! `sigma_i <= u_i = min(c_i, floor(Q / q_i), floor((E_max - F_i) / a_i))`; a region with
//! `u_i < 1` is unservable. With `y_i = sigma_i / u_i <= 1` standing for "served", the
//! fleet's plan satisfies `sum_i (a_i + F_i / u_i) sigma_i <= m E_max` and
//! `sum_i q_i sigma_i <= m Q`, so its objective `sum_i w_i sigma_i` is at most the
//! optimum of that linear programme over `0 <= sigma_i <= u_i`. By weak duality, for every
//! `mu, lambda >= 0`, that optimum is at most
//! `mu m E_max + lambda m Q + sum_i u_i max(0, w_i - mu b_i - lambda q_i)` with
//! `b_i = a_i + F_i / u_i`. Every value this module reports is such a dual value, the
//! least of those it evaluated (exact minimization over `mu` for each `lambda`, a
//! ternary search over `lambda`), so it is a bound whatever the search's accuracy.
//!
//! **The physical model** (docs/PHYSICS.md) keeps the argument: `f(L)` is then the cruise
//! power over the speed, `P_c(L) / v`, convex in the load since `(m / M)^alpha` is for
//! `alpha >= 1`; a stop's hover at its arrival load costs at least the empty hover
//! `P_h(0) t_c` per circle, and the climb and the path over the circles cost at least
//! nothing. So with `t_i` read as the least energy a circle adds
//! ([`crate::problem::Site::least_j_per_circle`]: the task and the empty hover) and the
//! battery as what the reserve leaves, every inequality above still holds; the column
//! generation's pricing rests on the same under-costing. The property tests compare both
//! bounds with an exact solver on tiny physical instances.

pub mod cg;
pub(crate) mod common;

use crate::model::Point;
use crate::problem::{Place, Problem};
use crate::sum::exact_sum;
pub use common::meets;
use common::{servable, two_nearest, ROUND_UP};

/// The share of `reference` (a bound, or the best plan's objective) that `objective`
/// falls short of: `(reference - objective) / reference`, 0 for a reference of 0 or
/// less. The page and `sward bench` report the gap to the bound with it.
pub fn gap(reference: f64, objective: f64) -> f64 {
    if reference > 0.0 {
        (reference - objective) / reference
    } else {
        0.0
    }
}

/// The method of the Lagrangian bound ([`upper_bound`]), as a [`Bound`] names it.
pub const LAGRANGIAN_METHOD: &str = "lagrangian-lp";

/// A proven upper bound and how it was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    pub bound: f64,
    pub method: &'static str,
}

impl Bound {
    /// Whether a plan scoring `objective` meets the bound: [`meets`].
    pub fn is_met_by(&self, objective: f64) -> bool {
        meets(self.bound, objective)
    }

    /// What the bound says of a plan scoring `objective`, as one clause for the command
    /// line and the page: "proven optimal: it meets the bound 38.00 (lagrangian-lp)", or
    /// "7.85 % below the bound 204.05 (lagrangian-lp)".
    pub fn verdict(&self, objective: f64) -> String {
        if self.is_met_by(objective) {
            format!(
                "proven optimal: it meets the bound {:.2} ({})",
                self.bound, self.method
            )
        } else {
            format!(
                "{:.2} % below the bound {:.2} ({})",
                100.0 * gap(self.bound, objective),
                self.bound,
                self.method
            )
        }
    }
}

/// Per-region coefficients of the relaxation.
#[derive(Debug, Clone, Copy)]
struct Item {
    weight: f64,
    /// Energy per circle including the share of the fixed flight cost, `b_i`.
    energy: f64,
    seed: f64,
    cap: f64,
}

fn items(problem: &Problem) -> Vec<Item> {
    let f0 = problem.flight_j_per_m(0.0);
    let servable = servable(problem);
    let positions: Vec<Point> = servable.iter().map(|&i| problem.sites[i].pos).collect();
    let nearest = two_nearest(&positions);
    servable
        .iter()
        .zip(nearest)
        .filter_map(|(&i, (n1, n2))| {
            let s = &problem.sites[i];
            let (mut e1, mut e2) = (n1, n2);
            let mut push = |d: f64| {
                if d < e1 {
                    e2 = e1;
                    e1 = d;
                } else if d < e2 {
                    e2 = d;
                }
            };
            push(problem.leg_m(Place::Depot, Place::Site(i)));
            push(problem.leg_m(Place::Site(i), Place::Landing));
            let fixed = f0 * (e1 + e2) / 2.0;
            let per_circle = problem.min_energy_per_circle(i);
            let mut cap = s.circles as f64;
            if s.seed_kg > 0.0 {
                cap = cap.min((problem.payload_kg / s.seed_kg).floor());
            }
            if per_circle > 0.0 {
                cap = cap.min(
                    ((problem.energy_j * (1.0 + crate::problem::ENERGY_RTOL) - fixed) / per_circle)
                        .floor(),
                );
            }
            (cap >= 1.0).then(|| Item {
                weight: s.weight,
                energy: per_circle + fixed / cap,
                seed: s.seed_kg,
                cap,
            })
        })
        .collect()
}

/// The dual value for `lambda`, minimized exactly over `mu` (a fractional knapsack).
fn dual_for_lambda(items: &[Item], energy_budget: f64, seed_budget: f64, lambda: f64) -> f64 {
    // Reduced weights; items with none left never count.
    let mut live: Vec<(f64, f64, f64)> = items
        .iter()
        .map(|it| (it.weight - lambda * it.seed, it.energy, it.cap))
        .filter(|&(w, _, _)| w > 0.0)
        .collect();
    let base = lambda * seed_budget;
    // Items with no energy cost count in full whatever mu is.
    // Compensated sums: a plain one of 100,000 terms may err by more than the margin
    // the bound is raised by (`ROUND_UP`).
    let free = exact_sum(
        live.iter()
            .filter(|&&(_, e, _)| e <= 0.0)
            .map(|&(w, _, c)| w * c),
    );
    live.retain(|&(_, e, _)| e > 0.0);
    // g(mu) = mu B + sum c max(0, w - mu e): convex, breakpoints at mu = w / e. Its
    // minimum is at the breakpoint where the capacity of the items still above it
    // first falls to the budget B, as in the fractional knapsack.
    live.sort_by(|a, b| (b.0 / b.1).total_cmp(&(a.0 / a.1)));
    let mut used = 0.0;
    let mut mu = 0.0;
    for &(w, e, c) in &live {
        used += e * c;
        if used >= energy_budget {
            mu = w / e;
            break;
        }
    }
    let value = exact_sum(live.iter().map(|&(w, e, c)| c * (w - mu * e).max(0.0)));
    exact_sum([base, free, mu * energy_budget, value])
}

/// A proven upper bound on the objective of any feasible plan.
pub fn upper_bound(problem: &Problem) -> Bound {
    let items = items(problem);
    let m = problem.uavs as f64;
    let energy_budget = m * problem.energy_j * (1.0 + crate::problem::ENERGY_RTOL);
    let seed_budget = m * problem.payload_kg;
    let trivial = exact_sum(items.iter().map(|it| it.weight * it.cap));
    let g = |lambda: f64| dual_for_lambda(&items, energy_budget, seed_budget, lambda);
    let mut best = g(0.0).min(trivial);
    let lambda_max = items
        .iter()
        .filter(|it| it.seed > 0.0)
        .map(|it| it.weight / it.seed)
        .fold(0.0, f64::max);
    if lambda_max > 0.0 {
        let (mut lo, mut hi) = (0.0, lambda_max);
        for _ in 0..100 {
            let a = lo + (hi - lo) / 3.0;
            let b = hi - (hi - lo) / 3.0;
            let (ga, gb) = (g(a), g(b));
            best = best.min(ga).min(gb);
            if ga <= gb {
                hi = b;
            } else {
                lo = a;
            }
        }
        best = best.min(g(lo)).min(g(hi));
    }
    Bound {
        bound: (best * (1.0 + ROUND_UP)).max(0.0),
        method: LAGRANGIAN_METHOD,
    }
}

/// The tighter of the Lagrangian bound and the column-generation bound seeded with the
/// routes of `plans` (any feasible plans), with what the column generation did. The column
/// generation stops at `deadline` (or its iteration cap) with the least bound it proved.
pub fn column_generation_bound(
    problem: &Problem,
    plans: &[Vec<Vec<crate::problem::IndexedStop>>],
    options: &cg::Options,
    deadline: &crate::planner::Deadline,
) -> (Bound, cg::Outcome) {
    let lagrangian = upper_bound(problem);
    let outcome = cg::column_generation(problem, plans, options, deadline);
    let bound = match outcome.bound {
        Some(b) if b < lagrangian.bound => Bound {
            bound: integral(problem, b).max(0.0),
            method: cg::METHOD,
        },
        _ => lagrangian,
    };
    (bound, outcome)
}

/// `bound` rounded down to a whole number when every weight is one (as in the TOP files'
/// scores): every plan's objective is then whole, so none exceeds the rounded bound. The
/// column generation's last digits (an interior-point solver's tolerance) would otherwise
/// keep a plan at a whole-number optimum from meeting it.
fn integral(problem: &Problem, bound: f64) -> f64 {
    let whole = problem
        .sites
        .iter()
        .filter(|s| s.eligible)
        .all(|s| s.weight.fract() == 0.0 && s.weight.abs() < 1e15);
    if whole && bound.is_finite() {
        bound.floor()
    } else {
        bound
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SeededRng;

    /// A plan at the bound, or below it by the bound's rounding only, is proven optimal;
    /// one a real step below is not, and says by how much.
    #[test]
    fn a_plan_that_meets_the_bound_is_proven_optimal() {
        let bound = Bound {
            bound: 38.000_000_000_000_01,
            method: LAGRANGIAN_METHOD,
        };
        assert!(bound.is_met_by(38.0));
        assert_eq!(
            bound.verdict(38.0),
            "proven optimal: it meets the bound 38.00 (lagrangian-lp)"
        );
        assert!(!bound.is_met_by(37.99));
        assert_eq!(
            bound.verdict(36.1),
            "5.00 % below the bound 38.00 (lagrangian-lp)"
        );
        let zero = Bound {
            bound: 0.0,
            method: "empty",
        };
        assert!(zero.is_met_by(0.0));
        // At 1e21 a plan at the raw bound (the bound less its margin) meets it; one 1e-11
        // below it (1e10 in weight) does not, which the tolerance of 1e-9 once let pass.
        let huge = Bound {
            bound: 1.000_000_000_002_966_2e21,
            method: LAGRANGIAN_METHOD,
        };
        let raw = huge.bound / (1.0 + ROUND_UP);
        assert!(huge.is_met_by(raw));
        assert!(!huge.is_met_by(raw * (1.0 - 1e-10)));
        assert!(!huge.is_met_by(raw * (1.0 - 1e-11)));
    }

    /// The grid's two nearest distances are the pairwise scan's, for clustered, spread,
    /// collinear and coincident points.
    #[test]
    fn the_grid_finds_the_two_nearest_exactly() {
        let mut rng = SeededRng::new(7);
        let mut sets: Vec<Vec<Point>> = Vec::new();
        for n in [0usize, 1, 2, 3, 10, 200, 1000] {
            sets.push(
                (0..n)
                    .map(|_| Point::new(rng.unit() * 1000.0, rng.unit() * 50.0))
                    .collect(),
            );
        }
        sets.push((0..300).map(|k| Point::new(k as f64, 0.0)).collect());
        sets.push(vec![Point::new(5.0, 5.0); 4]);
        let mut clustered: Vec<Point> = (0..500)
            .map(|_| Point::new(rng.unit(), rng.unit()))
            .collect();
        clustered.push(Point::new(1e6, 1e6));
        sets.push(clustered);
        for points in sets {
            let grid = two_nearest(&points);
            for (k, p) in points.iter().enumerate() {
                let mut d: Vec<f64> = points
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != k)
                    .map(|(_, q)| q.distance(*p))
                    .collect();
                d.sort_by(f64::total_cmp);
                let want = (
                    d.first().copied().unwrap_or(f64::INFINITY),
                    d.get(1).copied().unwrap_or(f64::INFINITY),
                );
                assert_eq!(grid[k], want, "point {k} of {}", points.len());
            }
        }
    }
}
