//! The greedy constructive multi-UAV planner.
//!
//! Rule: repeatedly, over every UAV and every unserved eligible region, insert the region
//! at the position of its cheapest detour in that UAV's route with the most circles that
//! keep the route within payload and energy (found by bisection, since energy grows with
//! circles), and commit the one insertion with the highest objective gained per joule
//! added, `w_j sigma / delta E`. Stop when no insertion fits. Ties go to the lower UAV,
//! then the lower region index, so the plan is a function of the instance alone.

use super::{PlanOptions, Solution};
use crate::problem::{IndexedStop, Problem};

/// Plans the whole fleet greedily.
pub fn plan(problem: &Problem, _options: PlanOptions) -> Solution {
    let m = problem.uavs;
    let n = problem.sites.len();
    let mut routes: Solution = vec![Vec::new(); m];
    let mut energy: Vec<f64> = vec![0.0; m];
    let mut open: Vec<usize> = (0..n).filter(|&j| problem.sites[j].eligible).collect();
    let mut scratch: Vec<IndexedStop> = Vec::new();
    let f0 = problem.flight_j_per_m(0.0);
    loop {
        // (score, uav, position, open index, circles, new energy)
        let mut best: Option<(f64, usize, usize, usize, u32, f64)> = None;
        for (u, route) in routes.iter().enumerate() {
            for (k, &j) in open.iter().enumerate() {
                let site = &problem.sites[j];
                let (pos, detour) = cheapest_detour(problem, route, j);
                // A lower bound on the added energy: the detour flown empty and one circle.
                if !problem.energy_fits(energy[u] + detour * f0 + site.task_j) {
                    continue;
                }
                let Some((sigma, new_energy)) = most_circles(problem, route, pos, j, &mut scratch)
                else {
                    continue;
                };
                let gain = site.weight * sigma as f64;
                let score = gain / (new_energy - energy[u]).max(1e-9);
                if best.is_none_or(|b| score > b.0) {
                    best = Some((score, u, pos, k, sigma, new_energy));
                }
            }
        }
        let Some((_, u, pos, k, sigma, new_energy)) = best else {
            break;
        };
        let j = open.remove(k);
        routes[u].insert(pos, (j, sigma));
        energy[u] = new_energy;
    }
    routes
}

/// The insertion position of site `j` in `route` with the shortest added distance.
fn cheapest_detour(problem: &Problem, route: &[IndexedStop], j: usize) -> (usize, f64) {
    let p = problem.pos(j);
    let mut best = (0, f64::INFINITY);
    let mut prev = problem.depot;
    for pos in 0..=route.len() {
        let next = route
            .get(pos)
            .map_or(problem.landing, |&(s, _)| problem.pos(s));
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

/// The most circles of site `j` that fit when inserted at `pos`, with the route's new energy.
fn most_circles(
    problem: &Problem,
    route: &[IndexedStop],
    pos: usize,
    j: usize,
    scratch: &mut Vec<IndexedStop>,
) -> Option<(u32, f64)> {
    scratch.clear();
    scratch.extend_from_slice(route);
    scratch.insert(pos, (j, 1));
    let cost_with = |sigma: u32, scratch: &mut Vec<IndexedStop>| {
        scratch[pos].1 = sigma;
        let c = problem.route_cost(scratch);
        (problem.payload_fits(c.load_kg) && problem.energy_fits(c.energy_j)).then_some(c.energy_j)
    };
    let mut lo_energy = cost_with(1, scratch)?;
    let (mut lo, mut hi) = (1u32, problem.sites[j].circles);
    if let Some(e) = cost_with(hi, scratch) {
        return Some((hi, e));
    }
    // Invariant: lo fits, hi does not.
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        match cost_with(mid, scratch) {
            Some(e) => {
                lo = mid;
                lo_energy = e;
            }
            None => hi = mid,
        }
    }
    Some((lo, lo_energy))
}
