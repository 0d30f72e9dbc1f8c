//! Best-ratio insertion, the move that the greedy planner, the repair step of local
//! search and the single-UAV heuristics share: put an unserved region into a route at its
//! cheapest detour with the most circles that fit, choosing the insertion with the highest
//! objective gained per joule added.

use std::cmp::Reverse;

use super::context::Deadline;
use super::order::Total;
use crate::problem::{IndexedStop, Place, Problem, ENERGY_RTOL};

/// The insertion position of site `j` in `route` with the shortest added distance.
pub fn cheapest_detour(problem: &Problem, route: &[IndexedStop], j: usize) -> (usize, f64) {
    let p = Place::Site(j);
    let leg = |a: Place, b: Place| problem.leg_m(a, b);
    let mut best = (0, f64::INFINITY);
    let mut prev = Place::Depot;
    for pos in 0..=route.len() {
        let next = route
            .get(pos)
            .map_or(Place::Landing, |&IndexedStop { region: s, .. }| {
                Place::Site(s)
            });
        let detour = if route.is_empty() {
            // An empty route starts to fly only now: it pays the whole trip.
            leg(prev, p) + leg(p, next)
        } else {
            leg(prev, p) + leg(p, next) - leg(prev, next)
        };
        if detour < best.1 {
            best = (pos, detour);
        }
        prev = next;
    }
    best
}

/// The most circles of site `j` (at most `max`) that fit when inserted at `pos`, with
/// the route's new energy; found by bisection since energy and load grow with circles.
pub fn most_circles(
    problem: &Problem,
    route: &[IndexedStop],
    pos: usize,
    j: usize,
    max: u32,
    scratch: &mut Vec<IndexedStop>,
) -> Option<(u32, f64)> {
    scratch.clear();
    scratch.extend_from_slice(route);
    scratch.insert(pos, IndexedStop::new(j, 1));
    most_circles_at(problem, scratch, pos, max)
}

/// The most circles (at most `max`, at least 1) for the stop at `pos` of `route` that keep
/// it feasible, with the energy; `route[pos].1` is left at the answer.
pub fn most_circles_at(
    problem: &Problem,
    route: &mut [IndexedStop],
    pos: usize,
    max: u32,
) -> Option<(u32, f64)> {
    let cost_with = |sigma: u32, route: &mut [IndexedStop]| {
        route[pos].circles = sigma;
        let c = problem.route_cost(route);
        (problem.payload_fits(c.load_kg) && problem.energy_fits(c.energy_j)).then_some(c.energy_j)
    };
    if max == 0 {
        return None;
    }
    let mut lo_energy = cost_with(1, route)?;
    let (mut lo, mut hi) = (1u32, max);
    if let Some(e) = cost_with(hi, route) {
        return Some((hi, e));
    }
    // Invariant: lo fits, hi does not.
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        match cost_with(mid, route) {
            Some(e) => {
                lo = mid;
                lo_energy = e;
            }
            None => hi = mid,
        }
    }
    route[pos].circles = lo;
    Some((lo, lo_energy))
}

/// A cached insertion: (score, position, circles, new energy).
type Candidate = (f64, usize, u32, f64);

/// The best insertion of site `j` into a route of energy `energy`: (score, position,
/// circles, new energy), or `None` when not even one circle fits.
fn best_insertion(
    problem: &Problem,
    route: &[IndexedStop],
    energy: f64,
    j: usize,
    scratch: &mut Vec<IndexedStop>,
) -> Option<Candidate> {
    let (pos, detour) = cheapest_detour(problem, route, j);
    best_insertion_at(problem, route, energy, j, pos, detour, scratch)
}

/// [`best_insertion`] at the cheapest detour `(pos, detour)`, known.
fn best_insertion_at(
    problem: &Problem,
    route: &[IndexedStop],
    energy: f64,
    j: usize,
    pos: usize,
    detour: f64,
    scratch: &mut Vec<IndexedStop>,
) -> Option<Candidate> {
    let site = &problem.sites[j];
    // A lower bound on the added energy: the detour flown empty and one circle.
    if !problem.energy_fits(energy + detour * problem.flight_j_per_m(0.0) + site.least_j_per_circle)
    {
        return None;
    }
    let (sigma, new_energy) = most_circles(problem, route, pos, j, site.circles, scratch)?;
    let score = site.weight * sigma as f64 / (new_energy - energy).max(1e-9);
    Some((score, pos, sigma, new_energy))
}

/// Inserts regions of `open` into `routes` by best ratio until none fits; `allowed(u, j)`
/// says whether route `u` may take site `j`. Inserted sites leave `open` (the others keep
/// their order). The insertions are exactly those of re-pricing every open region in the
/// changed route after each insertion (ties to the lower route, then the earlier open
/// site), found lazily ([`Lazy`]): in time quadratic in the regions where the re-pricing
/// was cubic (27 s at 3,000 regions with a battery that holds them all).
pub fn insert_greedily(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    allowed: &dyn Fn(usize, usize) -> bool,
) {
    insert_greedily_within(problem, routes, open, allowed, Deadline::NONE);
}

/// [`insert_greedily`] that stops inserting once `deadline` is over: the routes stay
/// feasible, with the insertions made so far (on a large field one insertion takes
/// milliseconds and the whole of them seconds).
pub fn insert_greedily_within(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    allowed: &dyn Fn(usize, usize) -> bool,
    deadline: Deadline<'_>,
) {
    if deadline.is_over() {
        return;
    }
    let mut lazy = Lazy::new(problem, routes, open, allowed);
    while !deadline.is_over() {
        let Some((u, k, candidate)) = lazy.best(routes) else {
            break;
        };
        lazy.insert(routes, u, k, candidate);
    }
    let alive = &lazy.alive;
    let mut k = 0;
    open.retain(|_| {
        k += 1;
        alive[k - 1]
    });
}

/// One entry of [`Lazy`]'s queue, in the queue's order: the highest score; then the lower
/// route, the earlier open site (the lower `pair`, `u * n + k`: route `u`, open site `k`);
/// then a bound before an exact price, so that an equal bound is priced first. The score
/// is an upper bound on the pair's insertion score, or (`bound` false) the exact one that
/// the pair's candidate holds, valid while `stamp` is the pair's. Small, since the queue
/// holds millions on a large field and its pops were most of the time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Entry {
    score: Total,
    pair: Reverse<usize>,
    bound: bool,
    stamp: u32,
}

/// The best-ratio insertion priced lazily. Each pair (route `u`, open site `k`) keeps its
/// cheapest detour, updated in constant time when the route changes away from it, and an
/// upper bound on its score: the added energy is at least the detour flown at the seed
/// aboard on the leg it replaces plus a task per circle (the flight energy grows with the
/// load), the circles at most those that this leaves room for in the battery and the
/// hopper. The queue pops the highest entry; a bound is priced exactly when it reaches the
/// top, so only the insertions that could win are priced, and an exact price at the top
/// is the best of all. A route's change makes its exact prices stale; the pairs it priced
/// get their bounds back, and so do the pairs whose detour fell or moved to another leg.
///
/// A pair priced as not fitting stays out of the queue (dormant) until its cheapest leg
/// changes: on the same leg of a route that only gained stops, it flies at least as far
/// with at least as much seed aboard (every stop's load grows, and by the triangle
/// inequality no leg shortens), so it fits no better, and the full re-pricing would
/// find it not fitting again. On a large field where the batteries hold a few hundred
/// of the regions, re-pricing those pairs after each insertion was nearly all the work.
struct Lazy<'p, 'a> {
    problem: &'p Problem<'a>,
    sites: Vec<usize>,
    alive: Vec<bool>,
    /// Per route: its energy and the seed aboard on each leg (`[q]` on the leg into
    /// position `q`, the last, home, empty; `[0]` the take-off load).
    energy: Vec<f64>,
    leg_load: Vec<Vec<f64>>,
    /// Per pair `u * n + k`: whether the route may take the site, the cheapest detour
    /// `(pos, detour)`, the stamp of its live entry, its exact candidate (while its live
    /// entry is exact), and whether it is dormant (priced as not fitting on its current
    /// leg, and out of the queue).
    allowed: Vec<bool>,
    detour: Vec<(usize, f64)>,
    stamp: Vec<u32>,
    exact: Vec<Candidate>,
    dormant: Vec<bool>,
    /// Per route: the open sites priced as fitting since the route last changed.
    priced: Vec<Vec<usize>>,
    queue: std::collections::BinaryHeap<Entry>,
    /// Pairs with a live entry in the queue, for its compaction.
    live: usize,
    scratch: Vec<IndexedStop>,
}

impl<'p, 'a> Lazy<'p, 'a> {
    fn new(
        problem: &'p Problem<'a>,
        routes: &[Vec<IndexedStop>],
        open: &[usize],
        allowed: &dyn Fn(usize, usize) -> bool,
    ) -> Self {
        let (m, n) = (routes.len(), open.len());
        let mut lazy = Lazy {
            problem,
            sites: open.to_vec(),
            alive: vec![true; n],
            energy: routes
                .iter()
                .map(|r| problem.route_cost(r).energy_j)
                .collect(),
            leg_load: routes.iter().map(|r| leg_loads(problem, r)).collect(),
            allowed: vec![false; m * n],
            detour: vec![(0, f64::INFINITY); m * n],
            stamp: vec![0; m * n],
            exact: vec![(0.0, 0, 0, 0.0); m * n],
            dormant: vec![false; m * n],
            priced: vec![Vec::new(); m],
            queue: std::collections::BinaryHeap::new(),
            live: 0,
            scratch: Vec::new(),
        };
        for (u, route) in routes.iter().enumerate() {
            for (k, &j) in open.iter().enumerate() {
                if allowed(u, j) {
                    lazy.allowed[u * n + k] = true;
                    lazy.detour[u * n + k] = cheapest_detour(problem, route, j);
                    lazy.push_bound(u, k);
                    lazy.live += 1;
                }
            }
        }
        lazy
    }

    /// Queues `score` for `pair` as its one live entry (an earlier one goes stale).
    fn push(&mut self, pair: usize, score: f64, bound: bool) {
        self.stamp[pair] = self.stamp[pair].wrapping_add(1);
        self.queue.push(Entry {
            score: Total(score),
            pair: Reverse(pair),
            bound,
            stamp: self.stamp[pair],
        });
    }

    /// Queues the bound of pair `(u, k)` from its detour as its live entry.
    fn push_bound(&mut self, u: usize, k: usize) {
        let n = self.sites.len();
        let problem = self.problem;
        let site = &problem.sites[self.sites[k]];
        let (pos, detour) = self.detour[u * n + k];
        // The detour's legs carry at least the seed aboard on the leg they replace.
        let flown = detour.max(0.0) * problem.flight_j_per_m(self.leg_load[u][pos]);
        // The circles that could fit: the added energy is at least the detour flown at
        // that load and a task per circle, the added seed a circle's seed per circle; one
        // more than the division says, for its rounding. (While the detour keeps its leg,
        // the leg's load and the route's energy only grow, so a bound queued earlier stays
        // above the exact score.)
        let room = |spare: f64, per_circle: f64| -> f64 {
            if per_circle > 0.0 {
                (spare / per_circle).floor() + 1.0
            } else {
                f64::INFINITY
            }
        };
        let spare_energy = problem.energy_j * (1.0 + ENERGY_RTOL) - self.energy[u] - flown;
        let fitting = f64::from(site.circles)
            .min(room(spare_energy, site.least_j_per_circle))
            .min(room(problem.payload_kg - self.leg_load[u][0], site.seed_kg))
            .max(1.0);
        // The score `w sigma / (flown + sigma t)` grows with sigma: at most that of the
        // circles that could fit, above the exact score by more than its rounding.
        let least = (flown + fitting * site.least_j_per_circle).max(1e-9);
        let score = site.weight * fitting / least * (1.0 + 1e-9);
        let pair = u * n + k;
        if self.dormant[pair] {
            self.dormant[pair] = false;
            self.live += 1;
        }
        self.push(pair, score, true);
    }

    /// The best insertion now: route, open site and candidate; `None` when none fits.
    fn best(&mut self, routes: &[Vec<IndexedStop>]) -> Option<(usize, usize, Candidate)> {
        let n = self.sites.len();
        while let Some(entry) = self.queue.pop() {
            let pair = entry.pair.0;
            let (u, k) = (pair / n, pair % n);
            if !self.alive[k] || entry.stamp != self.stamp[pair] {
                continue;
            }
            if !entry.bound {
                return Some((u, k, self.exact[pair]));
            }
            let (pos, detour) = self.detour[pair];
            let priced = best_insertion_at(
                self.problem,
                &routes[u],
                self.energy[u],
                self.sites[k],
                pos,
                detour,
                &mut self.scratch,
            );
            if let Some(candidate) = priced {
                self.priced[u].push(k);
                self.exact[pair] = candidate;
                self.push(pair, candidate.0, false);
            } else {
                self.dormant[pair] = true;
                self.live -= 1;
            }
        }
        None
    }

    /// Inserts open site `k` into route `u` as `candidate` says, and brings the route's
    /// pairs up to date.
    fn insert(
        &mut self,
        routes: &mut [Vec<IndexedStop>],
        u: usize,
        k: usize,
        candidate: Candidate,
    ) {
        let (_, pos, sigma, new_energy) = candidate;
        let was_empty = routes[u].is_empty();
        routes[u].insert(pos, IndexedStop::new(self.sites[k], sigma));
        self.energy[u] = new_energy;
        self.leg_load[u] = leg_loads(self.problem, &routes[u]);
        self.alive[k] = false;
        let n = self.sites.len();
        // The inserted site's pairs leave the queue's live count (their entries go stale).
        self.live -= (0..routes.len())
            .filter(|&v| self.allowed[v * n + k] && !self.dormant[v * n + k])
            .count();
        let route = &routes[u];
        let problem = self.problem;
        let at = |q: usize| {
            if q == 0 {
                Place::Depot
            } else {
                Place::Site(route[q - 1].region)
            }
        };
        let after = |q: usize| {
            route
                .get(q)
                .map_or(Place::Landing, |s| Place::Site(s.region))
        };
        // The legs that replace the one the insertion split: `pos` (before the new stop)
        // and `pos + 1` (after it), as `cheapest_detour` computes them.
        let (before, new, next) = (at(pos), Place::Site(route[pos].region), after(pos + 1));
        let mut changed = Vec::new();
        for kk in 0..n {
            if !self.alive[kk] || !self.allowed[u * n + kk] {
                continue;
            }
            let j = self.sites[kk];
            let old = self.detour[u * n + kk];
            // The leg the detour was on is gone: the pair (a dormant one too) is bounded
            // anew on its new leg.
            let releg = was_empty || old.0 == pos;
            let updated = if releg {
                cheapest_detour(problem, route, j)
            } else {
                let p = Place::Site(j);
                let d = |a: Place, b: Place| problem.leg_m(a, b);
                let leg = |a: Place, b: Place| d(a, p) + d(p, b) - d(a, b);
                let (split, after_new) = ((pos, leg(before, new)), (pos + 1, leg(new, next)));
                // The first strict minimum in position order, as the full scan keeps: the
                // old leg lies before the split one, or (shifted by the new stop) after both.
                let ranked = if old.0 < pos {
                    [old, split, after_new]
                } else {
                    [split, after_new, (old.0 + 1, old.1)]
                };
                ranked.into_iter().fold(
                    (0, f64::INFINITY),
                    |best, c| if c.1 < best.1 { c } else { best },
                )
            };
            self.detour[u * n + kk] = updated;
            if releg || updated.1 < old.1 {
                changed.push(kk);
            }
        }
        // A pair whose detour fell, or moved to another leg (whose load may be lower), has
        // a new bound; one priced as fitting since the route last changed has a stale
        // price, and its bound back.
        changed.extend(std::mem::take(&mut self.priced[u]));
        changed.sort_unstable();
        changed.dedup();
        for kk in changed {
            if self.alive[kk] {
                self.push_bound(u, kk);
            }
        }
        self.compact();
    }

    /// Drops the stale entries once they outnumber the live ones threefold, so that the
    /// queue stays within a few times the pairs (each insertion re-queues thousands).
    fn compact(&mut self) {
        if self.queue.len() <= 4 * self.live + 1024 {
            return;
        }
        let n = self.sites.len();
        let mut entries = std::mem::take(&mut self.queue).into_vec();
        entries.retain(|e| self.alive[e.pair.0 % n] && e.stamp == self.stamp[e.pair.0]);
        self.queue = entries.into();
    }
}

/// The seed aboard on each leg of `route` as the route cost's walk flies it: `[q]` on
/// the leg into its position `q`, the last (home) empty.
fn leg_loads(problem: &Problem, route: &[IndexedStop]) -> Vec<f64> {
    let mut loads = Vec::with_capacity(route.len() + 1);
    problem.walk_route(route.iter().copied(), |step| {
        loads.push(step.load_on_leg_kg.max(0.0));
    });
    // An empty route flies nothing: only its (empty) leg home.
    if loads.is_empty() {
        loads.push(0.0);
    }
    loads
}

/// The full re-pricing that [`insert_greedily`] finds lazily, kept as the reference of
/// its test.
#[cfg(test)]
fn insert_greedily_eagerly(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    allowed: &dyn Fn(usize, usize) -> bool,
) {
    insert_by_ratio(problem, routes, open, allowed, None, Deadline::NONE);
}

/// [`insert_greedily`] with each candidate's score multiplied by a random factor in
/// `[1 - noise, 1 + noise]`, drawn once per candidate: a randomized repair for local search.
/// It stops inserting once `deadline` is over.
pub fn insert_noisily(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    rng: &mut crate::rng::SeededRng,
    noise: f64,
    deadline: Deadline<'_>,
) {
    // The gain's exponent is drawn too: at 2 the repair prefers big gains over cheap ones.
    let exponent = [1.0, 1.0, 1.5, 2.0][rng.index(4)];
    insert_by_ratio(
        problem,
        routes,
        open,
        &|_, _| true,
        Some((rng, noise, exponent)),
        deadline,
    );
}

fn insert_by_ratio(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    allowed: &dyn Fn(usize, usize) -> bool,
    mut noise: Option<(&mut crate::rng::SeededRng, f64, f64)>,
    deadline: Deadline<'_>,
) {
    let mut energy: Vec<f64> = routes
        .iter()
        .map(|r| problem.route_cost(r).energy_j)
        .collect();
    let mut scratch: Vec<IndexedStop> = Vec::new();
    let mut scan =
        |u: usize, route: &[IndexedStop], energy: f64, open: &[usize]| -> Vec<Option<Candidate>> {
            open.iter()
                .map(|&j| {
                    if !allowed(u, j) {
                        return None;
                    }
                    let mut cell = best_insertion(problem, route, energy, j, &mut scratch);
                    if let (Some(c), Some((rng, amount, exponent))) =
                        (cell.as_mut(), noise.as_mut())
                    {
                        let gain = problem.sites[j].weight * c.2 as f64;
                        c.0 *= libm::pow(gain.max(1e-12), *exponent - 1.0);
                        c.0 *= 1.0 + *amount * (2.0 * rng.unit() - 1.0);
                    }
                    cell
                })
                .collect()
        };
    let mut table: Vec<Vec<Option<Candidate>>> = routes
        .iter()
        .enumerate()
        .map(|(u, r)| scan(u, r, energy[u], open))
        .collect();
    while !deadline.is_over() {
        // Highest score; ties to the lower route, then the earlier open site.
        let mut best: Option<(f64, usize, usize)> = None;
        for (u, row) in table.iter().enumerate() {
            for (k, cell) in row.iter().enumerate() {
                if let Some(c) = cell {
                    if best.is_none_or(|b| c.0 > b.0) {
                        best = Some((c.0, u, k));
                    }
                }
            }
        }
        let Some((_, u, k)) = best else {
            break;
        };
        let Some((_, pos, sigma, new_energy)) = table[u][k] else {
            break;
        };
        let j = open.remove(k);
        for row in &mut table {
            row.remove(k);
        }
        routes[u].insert(pos, IndexedStop::new(j, sigma));
        energy[u] = new_energy;
        table[u] = scan(u, &routes[u], energy[u], open);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    /// The lazy insertion makes exactly the insertions of the full re-pricing, route for
    /// route and stop for stop: on generated fields with tight and with ample batteries
    /// (every region fits), from empty routes and from partial ones, with a filter, and on
    /// a lattice of equal distances where ties decide.
    #[test]
    fn the_lazy_insertion_is_the_full_re_pricing() {
        let mut cases = Vec::new();
        for (uavs, regions, workload, seed) in [(2, 60, 10, 1), (3, 90, 35, 2), (1, 40, 20, 3)] {
            let instance = Scenario { uavs, regions }.generate(Some(workload), seed);
            let mut ample = instance.clone();
            ample.fleet.energy_j *= 1e3;
            ample.fleet.payload_kg *= 1e3;
            cases.push(instance);
            cases.push(ample);
        }
        let mut lattice = cases[0].clone();
        for (k, region) in lattice.regions.iter_mut().enumerate() {
            region.x = 100.0 * (k % 8) as f64;
            region.y = 100.0 * (k / 8) as f64;
        }
        cases.push(lattice);
        for (c, instance) in cases.iter().enumerate() {
            let problem = Problem::new(instance);
            let m = problem.uavs;
            let everything: Vec<usize> = (0..problem.sites.len()).collect();
            let filters: [&dyn Fn(usize, usize) -> bool; 2] =
                [&|_, _| true, &|u, j| (u + j) % 3 != 0];
            for (f, allowed) in filters.into_iter().enumerate() {
                // From nothing, then from the first half inserted.
                let mut start = vec![Vec::new(); m];
                let mut half: Vec<usize> = everything.iter().copied().step_by(2).collect();
                insert_greedily_eagerly(&problem, &mut start, &mut half, allowed);
                for from in [vec![Vec::new(); m], start] {
                    let (mut lazy, mut eager) = (from.clone(), from);
                    let (mut open_lazy, mut open_eager) = (everything.clone(), everything.clone());
                    for r in &lazy {
                        open_lazy.retain(|j| !r.iter().any(|s| s.region == *j));
                        open_eager.retain(|j| !r.iter().any(|s| s.region == *j));
                    }
                    insert_greedily(&problem, &mut lazy, &mut open_lazy, allowed);
                    insert_greedily_eagerly(&problem, &mut eager, &mut open_eager, allowed);
                    assert_eq!(lazy, eager, "case {c}, filter {f}");
                    assert_eq!(open_lazy, open_eager, "case {c}, filter {f}");
                }
            }
        }
    }

    /// A deadline stops the insertion between two insertions: spent before it starts,
    /// nothing is inserted; spent at the fourth clock reading (one before the queue is
    /// built, one before each insertion), two stops are, feasibly, of the many without
    /// one.
    #[test]
    fn the_insertion_stops_at_its_deadline() {
        let instance = Scenario {
            uavs: 2,
            regions: 60,
        }
        .generate(Some(10), 4);
        let problem = Problem::new(&instance);
        let everything: Vec<usize> = (0..problem.sites.len()).collect();
        let insert = |deadline: Deadline<'_>| {
            let (mut routes, mut open) = (vec![Vec::new(); 2], everything.clone());
            insert_greedily_within(&problem, &mut routes, &mut open, &|_, _| true, deadline);
            (routes, open)
        };
        let spent = || 1.0;
        let (routes, open) = insert(Deadline::new(&spent));
        assert!(routes.iter().all(Vec::is_empty));
        assert_eq!(open, everything);
        let readings = std::cell::Cell::new(0.0);
        let clock = || {
            readings.set(readings.get() + 1.0);
            readings.get() / 4.0
        };
        let (cut, _) = insert(Deadline::new(&clock));
        let (full, _) = insert(Deadline::NONE);
        let stops = |routes: &[Vec<IndexedStop>]| routes.iter().map(Vec::len).sum::<usize>();
        assert_eq!(stops(&cut), 2);
        assert!(stops(&full) > 10);
        assert!(cut.iter().all(|r| problem.route_feasible(r)));
    }

    /// At every stop of real routes, the bisection finds the most circles that the
    /// evaluator accepts there, and leaves the route at them with their energy.
    #[test]
    fn the_most_circles_at_a_stop_are_those_the_evaluator_accepts() {
        for (workload, seed) in [(10, 1), (35, 2)] {
            let instance = Scenario {
                uavs: 2,
                regions: 60,
            }
            .generate(Some(workload), seed);
            let problem = Problem::new(&instance);
            let mut routes = vec![Vec::new(), Vec::new()];
            let mut open: Vec<usize> = (0..problem.sites.len()).collect();
            insert_greedily(&problem, &mut routes, &mut open, &|_, _| true);
            for route in &routes {
                assert!(route.len() >= 5, "a route has {} stops", route.len());
                for pos in 0..route.len() {
                    let max = problem.sites[route[pos].region].circles;
                    let fits = |sigma: u32| {
                        let mut r = route.clone();
                        r[pos].circles = sigma;
                        problem.route_feasible(&r)
                    };
                    let want = (1..=max).rev().find(|&s| fits(s));
                    let mut r = route.clone();
                    let got = most_circles_at(&problem, &mut r, pos, max);
                    assert_eq!(got.map(|g| g.0), want, "stop {pos} of {route:?}");
                    if let Some((sigma, energy)) = got {
                        assert_eq!(r[pos].circles, sigma);
                        assert_eq!(energy, problem.route_cost(&r).energy_j);
                    }
                }
            }
        }
    }
}
