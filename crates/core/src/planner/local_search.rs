//! Local search that improves any plan, deterministic for a seed, within an iteration
//! budget passed in, or until the caller's deadline (the core reads no clock).
//!
//! A descent applies, until none helps: intra-route 2-opt and or-opt (segments of 1 to 3
//! stops) that cut a route's energy with the same circles; growing the circles of stops
//! that were cut short; inserting unserved regions by best ratio; inter-route relocate and
//! swap of stops. Around the descent an iterated local search drops a few random stops
//! (and so their circles), repairs by insertion and descends again, keeping the result when
//! it is no worse. A plan is better when its objective is higher, or equal with less energy.
//! Finally [`polish`]: the area allocation re-divides each route's circles for its final
//! order, and what that freed is filled.

use super::allocation::{allocate, Search};
use super::context::{PlanContext, Solution};
use super::insertion::{insert_greedily, most_circles};
use super::progress::{part, Progress};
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

/// Relative margin below which a change of energy does not count as a gain.
const EPS: f64 = 1e-12;

/// (objective, energy) of a solution: higher objective first, then lower energy.
fn score(problem: &Problem, routes: &[Vec<IndexedStop>]) -> (f64, f64) {
    routes.iter().fold((0.0, 0.0), |(o, e), r| {
        (
            o + problem.route_objective(r),
            e + problem.route_cost(r).energy_j,
        )
    })
}

fn better(a: (f64, f64), b: (f64, f64)) -> bool {
    let tol = 1e-9 * b.0.abs().max(1.0);
    a.0 > b.0 + tol || (a.0 >= b.0 - tol && a.1 < b.1 * (1.0 - EPS))
}

fn energy(problem: &Problem, route: &[IndexedStop]) -> f64 {
    problem.route_cost(route).energy_j
}

/// 2-opt: reverses a segment when that lowers the route's energy. A reversal changes
/// only the legs in and around the segment (the loads before and after it stay), so each
/// candidate is costed in time proportional to the segment.
fn two_opt(problem: &Problem, route: &mut [IndexedStop]) -> bool {
    let n = route.len();
    if n < 2 {
        return false;
    }
    let mut improved = false;
    let total = energy(problem, route);
    // drop[k]: seed dropped at stop k; load[k]: seed on the leg into stop k.
    let mut drop: Vec<f64> = Vec::with_capacity(n);
    let mut load: Vec<f64> = vec![0.0; n + 1];
    let mut pos: Vec<crate::model::Point> = Vec::with_capacity(n);
    let refresh = |route: &[IndexedStop],
                   drop: &mut Vec<f64>,
                   load: &mut Vec<f64>,
                   pos: &mut Vec<crate::model::Point>| {
        drop.clear();
        pos.clear();
        for &(s, c) in route.iter() {
            drop.push(problem.sites[s].seed_kg * c as f64);
            pos.push(problem.pos(s));
        }
        load[n] = 0.0;
        for k in (0..n).rev() {
            load[k] = load[k + 1] + drop[k];
        }
    };
    refresh(route, &mut drop, &mut load, &mut pos);
    let before =
        |k: usize, pos: &[crate::model::Point]| if k == 0 { problem.depot } else { pos[k - 1] };
    let after = |k: usize, pos: &[crate::model::Point]| {
        if k + 1 >= n {
            problem.landing
        } else {
            pos[k + 1]
        }
    };
    for i in 0..n {
        for j in i + 1..n {
            // Old legs: before(i) -> i -> ... -> j -> after(j).
            let mut old = before(i, &pos).distance(pos[i]) * problem.flight_j_per_m(load[i]);
            for k in i..j {
                old += pos[k].distance(pos[k + 1]) * problem.flight_j_per_m(load[k + 1]);
            }
            old += pos[j].distance(after(j, &pos)) * problem.flight_j_per_m(load[j + 1]);
            // New legs: before(i) -> j -> j-1 -> ... -> i -> after(j).
            let mut carried = load[i];
            let mut new = before(i, &pos).distance(pos[j]) * problem.flight_j_per_m(carried);
            for k in (i + 1..=j).rev() {
                carried -= drop[k];
                new += pos[k].distance(pos[k - 1]) * problem.flight_j_per_m(carried);
            }
            new += pos[i].distance(after(j, &pos)) * problem.flight_j_per_m(load[j + 1]);
            if new < old - total * EPS {
                route[i..=j].reverse();
                refresh(route, &mut drop, &mut load, &mut pos);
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
/// alone, with the energy of the legs before and after them ([`LegEnergies`]).
fn or_opt(problem: &Problem, route: &mut Vec<IndexedStop>) -> bool {
    let mut improved = false;
    let mut legs = LegEnergies::of(problem, route);
    let mut buffer = Vec::with_capacity(route.len());
    for len in 1..=3usize {
        let mut i = 0;
        while i + len <= route.len() {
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
                legs = LegEnergies::of(problem, route);
                improved = true;
            } else {
                i += 1;
            }
        }
    }
    improved
}

/// A route's flight energy summed leg by leg, to cost a rearranged route by its changed
/// legs alone. Leg `k` flies into stop `k`; leg `n` flies home.
struct LegEnergies {
    /// `prefix[k]`: flight energy of the legs before leg `k` (`prefix[n + 1]`: all of it).
    prefix: Vec<f64>,
    /// Seed on board on leg `k` (0 on leg `n`).
    load: Vec<f64>,
    /// Task energy of the stops, which no reordering changes.
    task: f64,
}

impl LegEnergies {
    fn of(problem: &Problem, route: &[IndexedStop]) -> Self {
        let n = route.len();
        let mut load = vec![0.0; n + 1];
        for k in (0..n).rev() {
            let (s, c) = route[k];
            load[k] = load[k + 1] + problem.sites[s].seed_kg * c as f64;
        }
        let mut prefix = vec![0.0; n + 2];
        let mut at = problem.depot;
        for k in 0..=n {
            let to = route
                .get(k)
                .map_or(problem.landing, |&(s, _)| problem.pos(s));
            prefix[k + 1] = prefix[k] + at.distance(to) * problem.flight_j_per_m(load[k]);
            at = to;
        }
        let task = route
            .iter()
            .map(|&(s, c)| problem.sites[s].task_j * c as f64)
            .sum();
        LegEnergies { prefix, load, task }
    }

    /// Flight energy of legs `from` to `n`.
    fn legs_from(&self, from: usize) -> f64 {
        self.prefix[self.prefix.len() - 1] - self.prefix[from]
    }

    /// The route's energy.
    fn total(&self) -> f64 {
        self.legs_from(0) + self.task
    }

    /// The energy of `route` (the one these were taken of) with its segment `[i, i + len)`
    /// moved to position `pos` of the rest, as [`moved_into`] builds it.
    fn moved(
        &self,
        problem: &Problem,
        route: &[IndexedStop],
        i: usize,
        len: usize,
        pos: usize,
    ) -> f64 {
        let n = route.len();
        // Stops before `a` and from `b` on keep their places.
        let (a, b) = (i.min(pos), i.max(pos) + len);
        let stop = |t: usize| -> IndexedStop {
            if pos < i {
                if t < pos + len {
                    route[i + t - pos]
                } else {
                    route[t - len]
                }
            } else if t < pos {
                route[t + len]
            } else {
                route[i + t - pos]
            }
        };
        let mut carried = self.load[b];
        let mut to = if b == n {
            problem.landing
        } else {
            problem.pos(route[b].0)
        };
        let mut flight = 0.0;
        for t in (a..b).rev() {
            let (s, c) = stop(t);
            let here = problem.pos(s);
            flight += here.distance(to) * problem.flight_j_per_m(carried);
            carried += problem.sites[s].seed_kg * c as f64;
            to = here;
        }
        let from = if a == 0 {
            problem.depot
        } else {
            problem.pos(route[a - 1].0)
        };
        flight += from.distance(to) * problem.flight_j_per_m(carried);
        self.prefix[a] + flight + self.legs_from(b + 1) + self.task
    }
}

/// Raises the circles of stops below their region's circles while the route stays
/// feasible, best weight per kilogram of seed first.
fn grow(problem: &Problem, route: &mut [IndexedStop]) -> bool {
    let mut order: Vec<usize> = (0..route.len())
        .filter(|&k| route[k].1 < problem.sites[route[k].0].circles)
        .collect();
    order.sort_by(|&a, &b| {
        let ra = problem.sites[route[a].0].weight / (problem.sites[route[a].0].task_j + 1.0);
        let rb = problem.sites[route[b].0].weight / (problem.sites[route[b].0].task_j + 1.0);
        rb.total_cmp(&ra)
    });
    let mut improved = false;
    for k in order {
        let before = route[k].1;
        let max = problem.sites[route[k].0].circles;
        match super::insertion::most_circles_at(problem, route, k, max) {
            Some((sigma, _)) if sigma >= before => {
                improved |= sigma > before;
            }
            _ => route[k].1 = before,
        }
    }
    improved
}

/// Descends one route: shorter orders, then more circles.
pub(crate) fn descend_route(problem: &Problem, route: &mut Vec<IndexedStop>) {
    let mut rounds = 0;
    while rounds < 20 && (two_opt(problem, route) | or_opt(problem, route)) {
        rounds += 1;
    }
    grow(problem, route);
}

/// Score of a pair of routes.
fn pair_score(problem: &Problem, a: &[IndexedStop], b: &[IndexedStop]) -> (f64, f64) {
    score(problem, &[a.to_vec(), b.to_vec()])
}

/// Moves one stop to another route, or swaps two stops between routes, when the two
/// routes together get better (after growing the circles of the route that lost a stop).
/// Swaps are tried with the `SWAP_NEIGHBOURS` stops nearest to the moved one.
/// Only routes that serve one of a stop's nearest regions are tried as its new route.
fn inter_route(problem: &Problem, routes: &mut [Vec<IndexedStop>], near: &Neighbours) -> bool {
    const SWAP_NEIGHBOURS: usize = 6;
    let m = routes.len();
    let mut improved = false;
    let mut scratch = Vec::new();
    let mut route_of = vec![usize::MAX; problem.sites.len()];
    for a in 0..m {
        let mut i = 0;
        while i < routes[a].len() {
            for (u, r) in routes.iter().enumerate() {
                for &(s, _) in r {
                    route_of[s] = u;
                }
            }
            let (site, sigma) = routes[a][i];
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
                    rb.insert(pos, (site, n));
                    if better(pair_score(problem, &ra, &rb), base) {
                        routes[a] = ra;
                        routes[b] = rb;
                        moved = true;
                        improved = true;
                        break;
                    }
                }
                // Swap with the nearest stops of b, in place, circles re-fitted.
                let mut near: Vec<usize> = (0..routes[b].len()).collect();
                near.sort_by(|&x, &y| {
                    p.distance(problem.pos(routes[b][x].0))
                        .total_cmp(&p.distance(problem.pos(routes[b][y].0)))
                });
                for &k in near.iter().take(SWAP_NEIGHBOURS) {
                    let (other, _) = routes[b][k];
                    let mut ra = routes[a].clone();
                    let mut rb = routes[b].clone();
                    ra[i] = (other, 1);
                    rb[k] = (site, 1);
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

fn unserved(problem: &Problem, routes: &[Vec<IndexedStop>]) -> Vec<usize> {
    let mut served = vec![false; problem.sites.len()];
    for r in routes {
        for &(s, _) in r {
            served[s] = true;
        }
    }
    (0..problem.sites.len())
        .filter(|&j| problem.sites[j].eligible && !served[j])
        .collect()
}

/// The nearest eligible regions of each region.
pub(crate) struct Neighbours {
    lists: Vec<Vec<usize>>,
}

impl Neighbours {
    const SIZE: usize = 10;

    pub(crate) fn new(problem: &Problem) -> Self {
        let eligible: Vec<usize> = (0..problem.sites.len())
            .filter(|&j| problem.sites[j].eligible)
            .collect();
        let lists = (0..problem.sites.len())
            .map(|i| {
                let p = problem.pos(i);
                let mut others: Vec<usize> = eligible.iter().copied().filter(|&j| j != i).collect();
                others.sort_by(|&a, &b| {
                    p.distance(problem.pos(a))
                        .total_cmp(&p.distance(problem.pos(b)))
                });
                others.truncate(Self::SIZE);
                others
            })
            .collect();
        Neighbours { lists }
    }

    fn of(&self, site: usize) -> &[usize] {
        &self.lists[site]
    }
}

/// The full descent over the fleet: every route, insertion, inter-route moves.
fn descend(problem: &Problem, routes: &mut [Vec<IndexedStop>], near: &Neighbours) {
    for _ in 0..5 {
        let before = score(problem, routes);
        for r in routes.iter_mut() {
            descend_route(problem, r);
        }
        let mut open = unserved(problem, routes);
        insert_greedily(problem, routes, &mut open, &|_, _| true);
        inter_route(problem, routes, near);
        if !better(score(problem, routes), before) {
            break;
        }
    }
}

/// The cheap descent of one ILS round: randomized insertion, the changed routes, then
/// insertion into what they freed (only when the descent shortened a route).
fn repair(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    touched: &[bool],
    rng: &mut SeededRng,
) {
    let mut open = unserved(problem, routes);
    let before: Vec<usize> = routes.iter().map(Vec::len).collect();
    super::insertion::insert_noisily(problem, routes, &mut open, rng, REPAIR_NOISE);
    let mut freed = false;
    for ((r, &t), &n) in routes.iter_mut().zip(touched).zip(&before) {
        // Routes that lost stops, and routes that took new ones, are re-ordered.
        if t || r.len() != n {
            let before = energy(problem, r);
            descend_route(problem, r);
            freed |= energy(problem, r) < before * (1.0 - EPS);
        }
    }
    if freed {
        insert_greedily(problem, routes, &mut open, &|_, _| true);
    }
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
    let centre = problem.pos(routes[u0][i0].0);
    let mut by_distance = all;
    by_distance.sort_by(|&(ua, ia), &(ub, ib)| {
        centre
            .distance(problem.pos(routes[ua][ia].0))
            .total_cmp(&centre.distance(problem.pos(routes[ub][ib].0)))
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

/// Re-divides each route's circles for its order by the area allocation, when that gains;
/// each route done is an equal part of `progress`.
fn reallocate(problem: &Problem, routes: &mut [Vec<IndexedStop>], progress: Progress<'_>) {
    let n = routes.len();
    for (u, r) in routes.iter_mut().enumerate() {
        let order: Vec<usize> = r.iter().map(|&(s, _)| s).collect();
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
    reallocate(problem, routes, progress.span(0.0, REALLOCATE_SHARE));
    let mut open = unserved(problem, routes);
    insert_greedily(problem, routes, &mut open, &|_, _| true);
    for r in routes.iter_mut() {
        grow(problem, r);
    }
    progress.report(1.0);
}

/// The share of [`polish`]'s span that the area allocation stands for.
const REALLOCATE_SHARE: f64 = 0.9;

/// Where in [`improve`]'s span the first descent ends, the iterations end
/// and the final descent ends; [`polish`] has the rest.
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
    let near = Neighbours::new(problem);
    let mut current = solution;
    descend(problem, &mut current, &near);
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
        if stops == 0 || deadline.is_over() {
            break;
        }
        let mut cand = current.clone();
        let k = 1 + rng.index((stops * 3 / 10).clamp(1, MAX_REMOVED));
        let touched = perturb(problem, &mut cand, k, &mut rng);
        repair(problem, &mut cand, &touched, &mut rng);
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
    descend(problem, &mut best, &near);
    progress.report(FINAL_DESCENT_SHARE);
    polish(problem, &mut best, progress.span(FINAL_DESCENT_SHARE, 1.0));
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::insertion::insert_greedily;
    use crate::scenario::Scenario;

    /// Or-opt's costing of a moved segment by its changed legs agrees with the evaluator's
    /// cost of the rebuilt route, for every segment, length and place of a real route.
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
        let legs = LegEnergies::of(&problem, &route);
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
    }
}
