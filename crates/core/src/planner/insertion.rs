//! Best-ratio insertion, the move that the greedy planner, the repair step of local
//! search and the single-UAV heuristics share: put an unserved region into a route at its
//! cheapest detour with the most circles that fit, choosing the insertion with the highest
//! objective gained per joule added.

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
    let site = &problem.sites[j];
    let (pos, detour) = cheapest_detour(problem, route, j);
    // A lower bound on the added energy: the detour flown empty and one circle.
    if !problem.energy_fits(energy + detour * problem.flight_j_per_m(0.0) + site.task_j) {
        return None;
    }
    let (sigma, new_energy) = most_circles(problem, route, pos, j, site.circles, scratch)?;
    let score = site.weight * sigma as f64 / (new_energy - energy).max(1e-9);
    Some((score, pos, sigma, new_energy))
}

/// Inserts regions of `open` into `routes` by best ratio until none fits; `allowed(u, j)`
/// says whether route `u` may take site `j`. Inserted sites leave `open`. Candidate
/// insertions are cached per route, and only the route that changed is re-scanned.
pub fn insert_greedily(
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
