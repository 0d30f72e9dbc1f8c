//! Best-ratio insertion, the move that the greedy planner, the repair step of local
//! search and the single-UAV heuristics share: put an unserved region into a route at its
//! cheapest detour with the most circles that fit, choosing the insertion with the highest
//! objective gained per joule added.

use crate::model::Point;
use crate::problem::{IndexedStop, Problem};

/// The insertion position of site `j` in `route` with the shortest added distance.
pub fn cheapest_detour(problem: &Problem, route: &[IndexedStop], j: usize) -> (usize, f64) {
    let p = problem.pos(j);
    let mut best = (0, f64::INFINITY);
    let mut prev = problem.depot;
    for pos in 0..=route.len() {
        let next = route
            .get(pos)
            .map_or(problem.landing, |&IndexedStop { region: s, .. }| {
                problem.pos(s)
            });
        let detour = if route.is_empty() {
            // An empty route starts to fly only now: it pays the whole trip.
            prev.distance(p) + p.distance(next)
        } else {
            prev.distance(p) + p.distance(next) - prev.distance(next)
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
    if !problem.energy_fits(energy + detour * problem.flight_j_per_m(0.0) + site.task_j) {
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
    let mut lazy = Lazy::new(problem, routes, open, allowed);
    while let Some((u, k, candidate)) = lazy.best(routes) {
        lazy.insert(routes, u, k, candidate);
    }
    let alive = &lazy.alive;
    let mut k = 0;
    open.retain(|_| {
        k += 1;
        alive[k - 1]
    });
}

/// What one entry of [`Lazy`]'s queue holds of the insertion of open site `k` into route
/// `u`: an upper bound on its score (a valid one while `stamp` is the pair's), or its
/// exact candidate as priced while the route was at `version`.
#[derive(Debug, Clone, Copy)]
enum Priced {
    Bound { stamp: u32 },
    Exact { version: u32, candidate: Candidate },
}

#[derive(Debug, Clone, Copy)]
struct Entry {
    score: f64,
    u: usize,
    k: usize,
    priced: Priced,
}

impl Entry {
    /// The queue's order: the highest score; then the lower route, the earlier open site;
    /// then a bound before an exact price, so that an equal bound is priced first.
    fn key(
        &self,
    ) -> (
        f64,
        std::cmp::Reverse<usize>,
        std::cmp::Reverse<usize>,
        bool,
    ) {
        let bound = matches!(self.priced, Priced::Bound { .. });
        (
            self.score,
            std::cmp::Reverse(self.u),
            std::cmp::Reverse(self.k),
            bound,
        )
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == std::cmp::Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        let (a, b) = (self.key(), other.key());
        a.0.total_cmp(&b.0)
            .then(a.1.cmp(&b.1))
            .then(a.2.cmp(&b.2))
            .then(a.3.cmp(&b.3))
    }
}

/// The best-ratio insertion priced lazily. Each pair (route `u`, open site `k`) keeps its
/// cheapest detour, updated in constant time when the route changes away from it, and an
/// upper bound on its score from the detour alone: the added energy is at least the
/// detour flown empty and one circle's task (the flight energy grows with the load), and
/// the score at most all the site's circles over that. The queue pops the highest
/// entry; a bound is priced exactly when it reaches the top, so only the insertions that
/// could win are priced, and an exact price at the top is the best of all. A route's
/// change makes its exact prices stale; the pairs it priced get their bounds back.
struct Lazy<'p, 'a> {
    problem: &'p Problem<'a>,
    sites: Vec<usize>,
    alive: Vec<bool>,
    energy: Vec<f64>,
    version: Vec<u32>,
    /// Per pair `u * n + k`: whether the route may take the site, the cheapest detour
    /// `(pos, detour)`, and the stamp of its bound's entry.
    allowed: Vec<bool>,
    detour: Vec<(usize, f64)>,
    stamp: Vec<u32>,
    /// Per route: the open sites priced exactly since the route last changed.
    priced: Vec<Vec<usize>>,
    queue: std::collections::BinaryHeap<Entry>,
    scratch: Vec<IndexedStop>,
    f0: f64,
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
            version: vec![0; m],
            allowed: vec![false; m * n],
            detour: vec![(0, f64::INFINITY); m * n],
            stamp: vec![0; m * n],
            priced: vec![Vec::new(); m],
            queue: std::collections::BinaryHeap::new(),
            scratch: Vec::new(),
            f0: problem.flight_j_per_m(0.0),
        };
        for (u, route) in routes.iter().enumerate() {
            for (k, &j) in open.iter().enumerate() {
                if allowed(u, j) {
                    lazy.allowed[u * n + k] = true;
                    lazy.detour[u * n + k] = cheapest_detour(problem, route, j);
                    lazy.push_bound(u, k);
                }
            }
        }
        lazy
    }

    /// Queues the bound of pair `(u, k)` from its detour, replacing any earlier one.
    fn push_bound(&mut self, u: usize, k: usize) {
        let n = self.sites.len();
        let site = &self.problem.sites[self.sites[k]];
        let (_, detour) = self.detour[u * n + k];
        let least = (detour.max(0.0) * self.f0 + site.task_j).max(1e-9);
        // Above the exact score by more than its rounding (the energies' difference).
        let score = site.weight * f64::from(site.circles) / least * (1.0 + 1e-9);
        self.stamp[u * n + k] = self.stamp[u * n + k].wrapping_add(1);
        self.queue.push(Entry {
            score,
            u,
            k,
            priced: Priced::Bound {
                stamp: self.stamp[u * n + k],
            },
        });
    }

    /// The best insertion now: route, open site and candidate; `None` when none fits.
    fn best(&mut self, routes: &[Vec<IndexedStop>]) -> Option<(usize, usize, Candidate)> {
        let n = self.sites.len();
        while let Some(entry) = self.queue.pop() {
            let (u, k) = (entry.u, entry.k);
            if !self.alive[k] {
                continue;
            }
            match entry.priced {
                Priced::Exact { version, candidate } => {
                    if version == self.version[u] {
                        return Some((u, k, candidate));
                    }
                }
                Priced::Bound { stamp } => {
                    if stamp != self.stamp[u * n + k] {
                        continue;
                    }
                    let (pos, detour) = self.detour[u * n + k];
                    let j = self.sites[k];
                    let priced = best_insertion_at(
                        self.problem,
                        &routes[u],
                        self.energy[u],
                        j,
                        pos,
                        detour,
                        &mut self.scratch,
                    );
                    self.priced[u].push(k);
                    if let Some(candidate) = priced {
                        self.queue.push(Entry {
                            score: candidate.0,
                            u,
                            k,
                            priced: Priced::Exact {
                                version: self.version[u],
                                candidate,
                            },
                        });
                    }
                }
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
        self.version[u] = self.version[u].wrapping_add(1);
        self.alive[k] = false;
        let route = &routes[u];
        let n = self.sites.len();
        let problem = self.problem;
        let at = |q: usize| {
            if q == 0 {
                problem.depot
            } else {
                problem.pos(route[q - 1].region)
            }
        };
        let after = |q: usize| {
            route
                .get(q)
                .map_or(problem.landing, |s| problem.pos(s.region))
        };
        // The legs that replace the one the insertion split: `pos` (before the new stop)
        // and `pos + 1` (after it), as `cheapest_detour` computes them.
        let (before, new, next) = (at(pos), problem.pos(route[pos].region), after(pos + 1));
        let mut changed = Vec::new();
        for kk in 0..n {
            if !self.alive[kk] || !self.allowed[u * n + kk] {
                continue;
            }
            let j = self.sites[kk];
            let old = self.detour[u * n + kk];
            let updated = if was_empty || old.0 == pos {
                cheapest_detour(problem, route, j)
            } else {
                let p = problem.pos(j);
                let leg = |a: Point, b: Point| a.distance(p) + p.distance(b) - a.distance(b);
                let shifted = if old.0 > pos { (old.0 + 1, old.1) } else { old };
                // The first strict minimum in position order, as the full scan keeps.
                let mut ranked = [(pos, leg(before, new)), (pos + 1, leg(new, next)), shifted];
                ranked.sort_by_key(|&(q, _)| q);
                ranked.into_iter().fold(
                    (0, f64::INFINITY),
                    |best, c| if c.1 < best.1 { c } else { best },
                )
            };
            self.detour[u * n + kk] = updated;
            if updated.1 < old.1 {
                changed.push(kk);
            }
        }
        // A pair whose detour fell has a higher bound; one priced since the route last
        // changed has a stale price, and its bound back.
        changed.extend(std::mem::take(&mut self.priced[u]));
        changed.sort_unstable();
        changed.dedup();
        for kk in changed {
            if self.alive[kk] {
                self.push_bound(u, kk);
            }
        }
    }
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
    insert_by_ratio(problem, routes, open, allowed, None);
}

/// [`insert_greedily`] with each candidate's score multiplied by a random factor in
/// `[1 - noise, 1 + noise]`, drawn once per candidate: a randomized repair for local search.
pub fn insert_noisily(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    rng: &mut crate::rng::SeededRng,
    noise: f64,
) {
    // The gain's exponent is drawn too: at 2 the repair prefers big gains over cheap ones.
    let exponent = [1.0, 1.0, 1.5, 2.0][rng.index(4)];
    insert_by_ratio(
        problem,
        routes,
        open,
        &|_, _| true,
        Some((rng, noise, exponent)),
    );
}

fn insert_by_ratio(
    problem: &Problem,
    routes: &mut [Vec<IndexedStop>],
    open: &mut Vec<usize>,
    allowed: &dyn Fn(usize, usize) -> bool,
    mut noise: Option<(&mut crate::rng::SeededRng, f64, f64)>,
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
    loop {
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
