//! Area allocation for a fixed visiting order: the circles per stop that maximize the
//! objective under the payload and energy limits, with load-dependent flight energy.
//!
//! Exact method: a dynamic programme over the stops from the last to the first. A
//! partial decision for the suffix of the order is summarized by (the first stop it
//! visits, the seed it carries onto that stop `L`, the energy it spends `E`, the objective
//! it gains `C`). Prepending stop `j` with `sigma >= 1` circles flies the leg `j -> k` with
//! load `L`, so `E' = E + d(j, k) f(L) + sigma t_j`, `L' = L + sigma q_j`, `C' = C + sigma w_j`;
//! `sigma = 0` skips the stop (the UAV flies past it). What the earlier stops will cost
//! depends only on (first stop, `L`), and it grows with `L`, so among states with the same
//! first stop a state with no more load, no more energy and no less objective dominates:
//! keeping the Pareto set of (`L`, `E`, `C`) per first stop loses no optimum. States over
//! the payload, or whose energy plus the cheapest way home to the depot exceeds the
//! battery, are dropped. The flight leg from the depot closes each state at the end.
//!
//! Given the objective of an allocation already known for the order (an incumbent),
//! [`allocate_beating`] also drops every state that a fractional-knapsack bound on the
//! remaining stops shows cannot beat it; that keeps the result exact and the sets smaller.
//! A cap on the Pareto sets bounds the work on long routes, and the result says whether
//! it was reached (the planners use a small cap in their final polish: exact on short
//! routes, a bounded-time approximation on long ones).

use std::collections::BTreeMap;

use crate::problem::{IndexedStop, Problem};

/// Pareto states kept per first stop before the programme stops being exact.
pub const STATE_CAP: usize = 20_000;

/// What the allocation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Allocation {
    /// The stops with at least one circle, in the given order.
    pub stops: Vec<IndexedStop>,
    pub objective: f64,
    /// False when a Pareto set hit [`STATE_CAP`] and was thinned.
    pub exact: bool,
}

#[derive(Debug, Clone, Copy)]
struct State {
    load: f64,
    energy: f64,
    objective: f64,
    /// Index into the decision arena, to rebuild the circles.
    decision: usize,
}

/// A decision: at order position `pos`, `sigma` circles, continuing with `next`.
#[derive(Debug, Clone, Copy)]
struct Decision {
    pos: usize,
    sigma: u32,
    next: usize,
}

const NO_DECISION: usize = usize::MAX;

/// Keeps the Pareto set of states: no other state has load, energy <= and objective >=.
fn pareto(mut states: Vec<State>, cap: usize, exact: &mut bool) -> Vec<State> {
    states.sort_by(|a, b| {
        a.load
            .total_cmp(&b.load)
            .then(a.energy.total_cmp(&b.energy))
            .then(b.objective.total_cmp(&a.objective))
    });
    // Staircase over the kept states: energy -> best objective at that energy or less,
    // strictly increasing in both.
    let mut stair: BTreeMap<u64, f64> = BTreeMap::new();
    let key = |e: f64| e.to_bits(); // energies are non-negative: bit order is numeric order
    let mut kept = Vec::new();
    for s in states {
        let best_below = stair.range(..=key(s.energy)).next_back().map(|(_, &o)| o);
        if best_below.is_some_and(|o| o >= s.objective) {
            continue;
        }
        let dominated: Vec<u64> = stair
            .range(key(s.energy)..)
            .take_while(|(_, &o)| o <= s.objective)
            .map(|(&k, _)| k)
            .collect();
        for k in dominated {
            stair.remove(&k);
        }
        stair.insert(key(s.energy), s.objective);
        kept.push(s);
    }
    if kept.len() > cap {
        *exact = false;
        // Keep the states spread evenly over the load axis.
        let step = kept.len() as f64 / cap as f64;
        kept = (0..cap).map(|i| kept[(i as f64 * step) as usize]).collect();
    }
    kept
}

/// Whether a stop of the order may get no circle (the UAV then flies past it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Skips {
    /// Every stop gets at least one circle (an order that cannot gives the empty route).
    Never,
    /// Stops may be skipped: the programme also chooses which stops to visit.
    Allowed,
}

/// The best circles per stop for visiting `order` (site indices) in that order, each
/// stop limited to `caps[i]` circles (or the region's circles).
pub fn allocate(
    problem: &Problem,
    order: &[usize],
    caps: Option<&[u32]>,
    skips: Skips,
) -> Allocation {
    allocate_capped(problem, order, caps, skips, STATE_CAP)
}

/// [`allocate`] with an explicit state cap.
pub fn allocate_capped(
    problem: &Problem,
    order: &[usize],
    caps: Option<&[u32]>,
    skips: Skips,
    cap: usize,
) -> Allocation {
    allocate_beating(problem, order, caps, skips, cap, f64::NEG_INFINITY)
}

/// Fractional-knapsack upper bounds on what the stops before a position can still add.
///
/// Each circle of an earlier stop `j` costs at least `a_j = t_j + f'(0) q_j d(depot, j)` of
/// energy (its task, and its seed carried at least `d(depot, j)` at no less than `f'(0)`
/// per kilogram, `f` being convex) and `q_j` of payload; the legs before the current stop
/// carry at least the current load over at least `d(depot, stop)`, which the caller has
/// charged. Relaxing the circles to fractions gives, for each budget, a bound.
struct PrefixBounds {
    /// Per position `k`: items of positions `< k` sorted by weight per joule, as
    /// cumulative (energy, objective) of taking them whole.
    by_energy: Vec<Vec<(f64, f64, f64)>>,
    /// The same sorted by weight per kilogram: cumulative (seed, objective).
    by_seed: Vec<Vec<(f64, f64, f64)>>,
}

/// A stop as the bound sees it: (weight, energy per circle, seed per circle, circles).
type BoundItem = (f64, f64, f64, f64);

impl PrefixBounds {
    fn new(problem: &Problem, order: &[usize], caps: Option<&[u32]>) -> Self {
        let items: Vec<BoundItem> = order
            .iter()
            .enumerate()
            .map(|(j, &site)| {
                let s = &problem.sites[site];
                let cap = caps.map_or(s.circles, |c| c[j].min(s.circles)) as f64;
                let per_circle = problem.min_energy_per_circle(site);
                (
                    s.weight,
                    per_circle,
                    s.seed_kg,
                    if s.eligible { cap } else { 0.0 },
                )
            })
            .collect();
        let cumulative = |k: usize, cost: &dyn Fn(&BoundItem) -> f64| {
            let mut prefix: Vec<BoundItem> = items[..k].to_vec();
            prefix.sort_by(|a, b| {
                let ra = if cost(a) > 0.0 {
                    a.0 / cost(a)
                } else {
                    f64::INFINITY
                };
                let rb = if cost(b) > 0.0 {
                    b.0 / cost(b)
                } else {
                    f64::INFINITY
                };
                rb.total_cmp(&ra)
            });
            let (mut c, mut w) = (0.0, 0.0);
            prefix
                .iter()
                .map(|it| {
                    c += cost(it) * it.3;
                    w += it.0 * it.3;
                    (
                        c,
                        w,
                        if it.3 > 0.0 && cost(it) > 0.0 {
                            it.0 / cost(it)
                        } else {
                            f64::INFINITY
                        },
                    )
                })
                .collect::<Vec<_>>()
        };
        let n = order.len();
        PrefixBounds {
            by_energy: (0..=n).map(|k| cumulative(k, &|it| it.1)).collect(),
            by_seed: (0..=n).map(|k| cumulative(k, &|it| it.2)).collect(),
        }
    }

    /// The most objective a fractional knapsack of `budget` takes from `table`.
    fn knapsack(table: &[(f64, f64, f64)], budget: f64) -> f64 {
        if budget <= 0.0 {
            // Items of zero cost still fit.
            return table
                .iter()
                .take_while(|e| e.0 <= 0.0)
                .last()
                .map_or(0.0, |e| e.1);
        }
        match table.iter().position(|e| e.0 > budget) {
            None => table.last().map_or(0.0, |e| e.1),
            Some(i) => {
                let (c0, w0) = if i == 0 {
                    (0.0, 0.0)
                } else {
                    (table[i - 1].0, table[i - 1].1)
                };
                w0 + (budget - c0) * table[i].2
            }
        }
    }

    /// A bound on the objective the stops before position `k` can add.
    fn bound(&self, k: usize, energy_budget: f64, seed_budget: f64) -> f64 {
        Self::knapsack(&self.by_energy[k], energy_budget)
            .min(Self::knapsack(&self.by_seed[k], seed_budget))
    }
}

/// [`allocate_capped`] that only looks for allocations better than `incumbent`, the
/// objective of one already known for this order: states that a valid bound shows cannot
/// beat it are dropped, which keeps the programme small. When nothing beats the
/// incumbent the result is the best found (possibly empty), and the incumbent is optimal.
pub fn allocate_beating(
    problem: &Problem,
    order: &[usize],
    caps: Option<&[u32]>,
    skips: Skips,
    cap: usize,
    incumbent: f64,
) -> Allocation {
    let bounds = incumbent
        .is_finite()
        .then(|| PrefixBounds::new(problem, order, caps));
    let n = order.len();
    let f0 = problem.flight_j_per_m(0.0);
    let mut exact = true;
    let mut arena: Vec<Decision> = Vec::new();
    // groups[k]: states whose first visited stop is order position k; groups[n]: nothing
    // visited yet (the route goes straight to the landing site).
    let mut groups: Vec<Vec<State>> = vec![Vec::new(); n + 1];
    groups[n].push(State {
        load: 0.0,
        energy: 0.0,
        objective: 0.0,
        decision: NO_DECISION,
    });
    // Cheapest energy from each stop back to the depot through the order's start, empty:
    // a valid lower bound on what the prefix still costs.
    let depot = problem.depot;
    for j in (0..n).rev() {
        let site = &problem.sites[order[j]];
        let max_sigma = caps.map_or(site.circles, |c| c[j].min(site.circles));
        if !site.eligible || max_sigma == 0 {
            continue;
        }
        let pj = site.pos;
        let to_depot = depot.distance(pj) * f0;
        let mut candidates = Vec::new();
        // Without skips the next visited stop is the next of the order.
        let last_next = if skips == Skips::Allowed { n } else { j + 1 };
        for k in j + 1..=last_next {
            let next_pos = if k == n {
                problem.landing
            } else {
                problem.pos(order[k])
            };
            let d = pj.distance(next_pos);
            for s in &groups[k] {
                let leg = d * problem.flight_j_per_m(s.load);
                for sigma in 1..=max_sigma {
                    let load = s.load + site.seed_kg * sigma as f64;
                    if !problem.payload_fits(load) {
                        break;
                    }
                    let energy = s.energy + leg + site.task_j * sigma as f64;
                    // The depot leg carries at least this load: prune on its exact cost.
                    let closing = depot.distance(pj) * problem.flight_j_per_m(load);
                    if !problem.energy_fits(energy + closing.max(to_depot)) {
                        break;
                    }
                    let objective = s.objective + site.weight * sigma as f64;
                    if let Some(b) = &bounds {
                        let energy_left = problem.energy_j * (1.0 + crate::problem::ENERGY_RTOL)
                            - energy
                            - closing;
                        let reach = objective + b.bound(j, energy_left, problem.payload_kg - load);
                        if reach < incumbent - 1e-9 * incumbent.abs().max(1.0) {
                            continue;
                        }
                    }
                    arena.push(Decision {
                        pos: j,
                        sigma,
                        next: s.decision,
                    });
                    candidates.push(State {
                        load,
                        energy,
                        objective,
                        decision: arena.len() - 1,
                    });
                }
            }
        }
        groups[j] = pareto(candidates, cap, &mut exact);
    }
    // Close each state with the leg from the depot and keep the best feasible one.
    let mut best: Option<(f64, f64, usize)> = None;
    for (k, group) in groups.iter().enumerate() {
        if skips == Skips::Never && k != 0 && k != n {
            continue; // a suffix that does not start at the first stop skipped it
        }
        for s in group {
            let (objective, energy) = if k == n {
                (0.0, 0.0) // the empty route flies nowhere
            } else {
                let d = depot.distance(problem.pos(order[k]));
                (s.objective, s.energy + d * problem.flight_j_per_m(s.load))
            };
            if problem.energy_fits(energy)
                && best.is_none_or(|(o, e, _)| objective > o || (objective == o && energy < e))
            {
                best = Some((objective, energy, s.decision));
            }
        }
    }
    let mut stops = Vec::new();
    let (objective, _, mut decision) = best.unwrap_or((0.0, 0.0, NO_DECISION));
    while decision != NO_DECISION {
        let d = arena[decision];
        stops.push((order[d.pos], d.sigma));
        decision = d.next;
    }
    // Guard the exactness of the reasoning with the evaluator's own route cost: the DP
    // sums legs in another order than `route_cost`, which can differ in the last bits.
    while !stops.is_empty() && !problem.route_feasible(&stops) {
        if let Some(last) = stops.iter_mut().max_by_key(|s| s.1) {
            last.1 -= 1;
        }
        stops.retain(|s| s.1 > 0);
    }
    debug_assert!(problem.route_objective(&stops) <= objective + 1e-9 * objective.abs().max(1.0));
    Allocation {
        objective: problem.route_objective(&stops),
        stops,
        exact,
    }
}
