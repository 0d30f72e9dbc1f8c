//! Local search that improves any plan, deterministic for a seed, within an iteration
//! budget passed in, or until the caller's deadline (the core reads no clock).
//!
//! A descent applies, until none helps: intra-route 2-opt and or-opt (segments of 1 to 3
//! stops) that cut a route's energy with the same circles; growing the circles of stops
//! that were cut short; inserting unserved regions by best ratio; inter-route relocate and
//! swap of stops. Around the descent an iterated local search drops a few random stops
//! (and so their circles), repairs by insertion and descends again, keeping the result when
//! it is no worse. A plan is better when its objective is higher, or equal with less energy.
//! Finally the polish (`polish.rs`): the area allocation re-divides each route's circles for its final
//! order, and what that freed is filled. The single-route moves are in `route_moves`.

use super::context::{Deadline, PlanContext, Solution};
use super::insertion::{insert_greedily_within, most_circles};
use super::polish::{polish_within, unserved};
use super::route_moves::{descend_route_within, energy, grow, EPS};
use crate::model::Point;
use crate::near::Grid;
use crate::problem::{IndexedStop, Problem};
use crate::rng::SeededRng;

/// Relative noise on insertion scores in the ILS repair.
const REPAIR_NOISE: f64 = 0.3;
/// Record-to-record acceptance: a candidate within this share of the best objective is
/// accepted, the threshold shrinking linearly to 0 over the budget.
const ACCEPT_THRESHOLD: f64 = 0.02;
/// At most this many stops are removed by one perturbation.
const MAX_REMOVED: usize = 10;
/// Share of perturbations that empty a whole route instead of removing nearby stops.
const ROUTE_REMOVAL: f64 = 0.1;
/// Rounds without a new best after which the search restarts from the best.
const RESTART_AFTER: u32 = 60;

/// (objective, energy) of a solution: higher objective first, then lower energy.
fn score(problem: &Problem, routes: &[Vec<IndexedStop>]) -> (f64, f64) {
    routes.iter().fold((0.0, 0.0), |(o, e), r| {
        (
            o + problem.route_objective(r),
            e + problem.route_cost(r).energy_j,
        )
    })
}

/// Whether score `a` beats `b`: a higher objective (beyond rounding), or the same with
/// less energy.
pub(crate) fn better(a: (f64, f64), b: (f64, f64)) -> bool {
    let tol = 1e-9 * b.0.abs().max(1.0);
    a.0 > b.0 + tol || (a.0 >= b.0 - tol && a.1 < b.1 * (1.0 - EPS))
}

/// Score of a pair of routes.
fn pair_score(problem: &Problem, a: &[IndexedStop], b: &[IndexedStop]) -> (f64, f64) {
    score(problem, &[a.to_vec(), b.to_vec()])
}

/// Moves one stop to another route, or swaps two stops between routes, when the two
/// routes together get better (after growing the circles of the route that lost a stop).
/// Swaps are tried with the `SWAP_NEIGHBOURS` stops nearest to the moved one.
/// Only routes that serve one of a stop's nearest regions are tried as its new route.
fn inter_route(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    near: &Neighbours,
    deadline: Deadline<'_>,
) -> bool {
    const SWAP_NEIGHBOURS: usize = 6;
    let m = routes.len();
    let mut improved = false;
    let mut scratch = Vec::new();
    let mut route_of = vec![usize::MAX; problem.sites.len()];
    for (u, r) in routes.iter().enumerate() {
        for &IndexedStop { region: s, .. } in r {
            route_of[s] = u;
        }
    }
    for a in 0..m {
        let mut i = 0;
        while i < routes[a].len() {
            if deadline.is_over() {
                return improved;
            }
            let IndexedStop {
                region: site,
                circles: sigma,
            } = routes[a][i];
            let p = problem.pos(site);
            let mut moved = false;
            let mut targets: Vec<usize> = near
                .of(site)
                .iter()
                .map(|&j| route_of[j])
                .filter(|&b| b != usize::MAX && b != a)
                .collect();
            // An idle UAV is always worth a try.
            targets.extend((0..m).filter(|&b| routes[b].is_empty() && b != a).take(1));
            targets.sort_unstable();
            targets.dedup();
            for b in targets {
                let base = pair_score(problem, &routes[a], &routes[b]);
                // Relocate: out of a, into b at the cheapest detour with the most circles.
                let (pos, _) = super::insertion::cheapest_detour(problem, &routes[b], site);
                let cap = problem.sites[site].circles;
                if let Some((n, _)) =
                    most_circles(problem, &routes[b], pos, site, cap, &mut scratch)
                {
                    let mut ra = routes[a].clone();
                    ra.remove(i);
                    grow(problem, &mut ra);
                    let mut rb = routes[b].clone();
                    rb.insert(pos, IndexedStop::new(site, n));
                    if better(pair_score(problem, &ra, &rb), base) {
                        routes[a] = ra;
                        routes[b] = rb;
                        route_of[site] = b;
                        moved = true;
                        improved = true;
                        break;
                    }
                }
                // Swap with the nearest stops of b, in place, circles re-fitted.
                let mut near: Vec<usize> = (0..routes[b].len()).collect();
                near.sort_by(|&x, &y| {
                    p.distance(problem.pos(routes[b][x].region))
                        .total_cmp(&p.distance(problem.pos(routes[b][y].region)))
                });
                for &k in near.iter().take(SWAP_NEIGHBOURS) {
                    let IndexedStop { region: other, .. } = routes[b][k];
                    let mut ra = routes[a].clone();
                    let mut rb = routes[b].clone();
                    ra[i] = IndexedStop::new(other, 1);
                    rb[k] = IndexedStop::new(site, 1);
                    let fa = super::insertion::most_circles_at(
                        problem,
                        &mut ra,
                        i,
                        problem.sites[other].circles,
                    );
                    let fb = super::insertion::most_circles_at(
                        problem,
                        &mut rb,
                        k,
                        problem.sites[site].circles.max(sigma),
                    );
                    if fa.is_some() && fb.is_some() && better(pair_score(problem, &ra, &rb), base) {
                        routes[a] = ra;
                        routes[b] = rb;
                        (route_of[site], route_of[other]) = (b, a);
                        moved = true;
                        improved = true;
                        break;
                    }
                }
                if moved {
                    break;
                }
            }
            if !moved {
                i += 1;
            }
        }
    }
    improved
}

/// The nearest eligible regions of each region, nearest first (ties to the lower index):
/// the local search's inter-route moves and `sisr`'s granular places use them.
pub(crate) struct Neighbours {
    lists: Vec<Vec<usize>>,
}

impl Neighbours {
    /// The local search's list length.
    const SIZE: usize = 10;

    /// Each region's `size` nearest eligible regions.
    pub(crate) fn new(problem: &Problem, size: usize) -> Self {
        let eligible: Vec<usize> = (0..problem.sites.len())
            .filter(|&j| problem.sites[j].eligible)
            .collect();
        // By the grid (exact, ties by the lower index as the pairwise scan broke them):
        // the scan was quadratic, ten billion distances at 100,000 regions.
        let positions: Vec<Point> = eligible.iter().map(|&j| problem.pos(j)).collect();
        let grid = Grid::new(&positions);
        let lists = (0..problem.sites.len())
            .map(|i| {
                grid.nearest(problem.pos(i), size, |e| eligible[e] != i)
                    .into_iter()
                    .map(|(_, e)| eligible[e])
                    .collect()
            })
            .collect();
        Neighbours { lists }
    }

    pub(crate) fn of(&self, site: usize) -> &[usize] {
        &self.lists[site]
    }

    /// The regions of the field (each has a list).
    fn regions(&self) -> usize {
        self.lists.len()
    }
}

/// The full descent over the fleet: every route, insertion, inter-route moves.
/// It ends early once `deadline` is over, between its steps (a step, on a large field,
/// takes seconds).
fn descend(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    near: &Neighbours,
    deadline: Deadline<'_>,
) {
    for _ in 0..5 {
        let before = score(problem, routes);
        for r in routes.iter_mut() {
            if deadline.is_over() {
                return;
            }
            descend_route_within(problem, r, deadline);
        }
        if deadline.is_over() {
            return;
        }
        let mut open = unserved(problem, routes);
        insert_greedily_within(problem, routes, &mut open, &|_, _| true, deadline);
        if deadline.is_over() {
            return;
        }
        inter_route(problem, routes, near, deadline);
        if !better(score(problem, routes), before) {
            break;
        }
    }
}

/// The cheap descent of one ILS round: randomized insertion, the changed routes, then
/// insertion into what they freed (only when the descent shortened a route). The
/// insertions stop once `deadline` is over (the round's plan is then only less good).
fn repair(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    touched: &[bool],
    near: &Neighbours,
    rng: &mut SeededRng,
    deadline: Deadline<'_>,
) {
    let mut open = unserved(problem, routes);
    if open.len() > REPAIR_EVERYWHERE {
        open = offered(routes, touched, near, open);
    }
    let before: Vec<usize> = routes.iter().map(Vec::len).collect();
    super::insertion::insert_noisily(problem, routes, &mut open, rng, REPAIR_NOISE, deadline);
    let mut freed = false;
    for ((r, &t), &n) in routes.iter_mut().zip(touched).zip(&before) {
        // Routes that lost stops, and routes that took new ones, are re-ordered.
        if t || r.len() != n {
            let before = energy(problem, r);
            descend_route_within(problem, r, deadline);
            freed |= energy(problem, r) < before * (1.0 - EPS);
        }
    }
    if freed {
        insert_greedily_within(problem, routes, &mut open, &|_, _| true, deadline);
    }
}

/// Unserved regions above which a repair offers only those near the routes it touched:
/// each of its insertions prices every region it offers in every route, which on a field
/// of 100,000 regions took seconds a round. The paper's fields and the benchmark sets
/// stay below it, so their plans are those of the repair that offers everything.
const REPAIR_EVERYWHERE: usize = 2_000;

/// The regions of `unserved` (in its order) that are among the nearest of a stop of a
/// route that `touched` marks, or whose own nearest include one (a removed stop is near
/// the stops it was removed among).
fn offered(
    routes: &[Vec<IndexedStop>],
    touched: &[bool],
    near: &Neighbours,
    unserved: Vec<usize>,
) -> Vec<usize> {
    let mut close = vec![false; near.regions()];
    for (r, _) in routes.iter().zip(touched).filter(|(_, &t)| t) {
        for stop in r {
            close[stop.region] = true;
            for &k in near.of(stop.region) {
                close[k] = true;
            }
        }
    }
    unserved
        .into_iter()
        .filter(|&j| close[j] || near.of(j).iter().any(|&k| close[k]))
        .collect()
}

/// Removes a random stop and the `k - 1` stops nearest to it (ILS perturbation);
/// returns which routes lost stops.
fn perturb(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    k: usize,
    rng: &mut SeededRng,
) -> Vec<bool> {
    let mut touched = vec![false; routes.len()];
    let all: Vec<(usize, usize)> = routes
        .iter()
        .enumerate()
        .flat_map(|(u, r)| (0..r.len()).map(move |i| (u, i)))
        .collect();
    if all.is_empty() {
        return touched;
    }
    let (u0, i0) = all[rng.index(all.len())];
    if rng.unit() < ROUTE_REMOVAL {
        // Now and then the whole route is rebuilt: a bigger jump between basins.
        routes[u0].clear();
        touched[u0] = true;
        return touched;
    }
    let centre = problem.pos(routes[u0][i0].region);
    let mut by_distance = all;
    by_distance.sort_by(|&(ua, ia), &(ub, ib)| {
        centre
            .distance(problem.pos(routes[ua][ia].region))
            .total_cmp(&centre.distance(problem.pos(routes[ub][ib].region)))
    });
    let mut doomed: Vec<(usize, usize)> = by_distance.into_iter().take(k).collect();
    // Remove from the back of each route so that earlier indices stay valid.
    doomed.sort_by(|a, b| b.cmp(a));
    for (u, i) in doomed {
        routes[u].remove(i);
        touched[u] = true;
    }
    touched
}

/// Where in [`improve`]'s span the first descent ends, the iterations end
/// and the final descent ends; the polish has the rest.
const DESCENT_SHARE: f64 = 0.05;
const ITERATIONS_SHARE: f64 = 0.95;
const FINAL_DESCENT_SHARE: f64 = 0.97;

/// Improves `solution` with `ctx`'s seed, for its budget's iterations or until its
/// deadline, whichever comes first; the result is feasible and no worse. It reports to
/// `ctx.progress` after the first descent, after each round of the iterated local search
/// (the larger of the rounds' and the deadline's share) and, last, 1 when done. The
/// acceptance threshold shrinks with the same share, so a search cut by its deadline
/// still ends greedy.
pub fn improve(problem: &Problem, solution: Solution, ctx: &PlanContext<'_>) -> Solution {
    let (budget, deadline, progress) = (ctx.budget, ctx.deadline, ctx.progress);
    let iterations = progress.span(DESCENT_SHARE, ITERATIONS_SHARE);
    let mut rng = SeededRng::new(ctx.seed ^ 0x5eed_10ca_15ea_4c11);
    let near = Neighbours::new(problem, Neighbours::SIZE);
    let mut current = solution;
    descend(problem, &mut current, &near, deadline);
    iterations.report(0.0);
    let mut best = current.clone();
    let mut best_score = score(problem, &best);
    let mut current_score = best_score;
    let mut since_best = 0u32;
    // Without a deadline the rounds alone decide, so the plan is the same on every target.
    let share_done = |it: u32| -> f64 {
        (f64::from(it) / f64::from(budget.iterations.max(1))).max(deadline.spent())
    };
    for it in 0..budget.iterations {
        let stops: usize = current.iter().map(Vec::len).sum();
        if stops == 0 || deadline.is_over() || ctx.reached(best_score.0) {
            break;
        }
        let mut cand = current.clone();
        let k = 1 + rng.index((stops * 3 / 10).clamp(1, MAX_REMOVED));
        let touched = perturb(problem, &mut cand, k, &mut rng);
        repair(problem, &mut cand, &touched, &near, &mut rng, deadline);
        let s = score(problem, &cand);
        let threshold = ACCEPT_THRESHOLD * (1.0 - share_done(it).min(1.0));
        if better(s, best_score) {
            best = cand.clone();
            best_score = s;
            since_best = 0;
        } else {
            since_best += 1;
        }
        if s.0 >= best_score.0 * (1.0 - threshold) || !better(current_score, s) {
            current = cand;
            current_score = s;
        }
        if since_best >= RESTART_AFTER {
            current = best.clone();
            current_score = best_score;
            since_best = 0;
        }
        iterations.report(share_done(it + 1));
    }
    iterations.report(1.0);
    descend(problem, &mut best, &near, deadline);
    progress.report(FINAL_DESCENT_SHARE);
    polish_within(
        problem,
        &mut best,
        progress.span(FINAL_DESCENT_SHARE, 1.0),
        deadline,
    );
    best
}
