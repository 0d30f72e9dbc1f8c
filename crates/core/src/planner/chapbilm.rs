//! CHAPBILM, the paper's heuristic reference (Jiao et al. 2024, arXiv 2204.04666: a
//! coupled heuristic of population-based incremental learning, PBIL, with a
//! maximum-residual-energy local search), as a single-UAV [`RoutePlanner`] that the KC
//! scheduler runs per UAV on its partition, as the paper compares it ("applied per UAV on
//! the KC partition"). The fleet planner is [`plan`], registered as `chapbilm`.
//!
//! **Upper level (PBIL, region selection and visiting order).** For the UAV's subset of
//! `n` eligible regions PBIL keeps a probability vector `p_i` ("include region `i`") and
//! an edge-probability matrix `P[a][b]` ("`b` follows `a`"; row `a` = depot for the first
//! stop). An individual samples each region with probability `p_i`, then builds the order
//! from the depot by roulette over the remaining selected regions with weight
//! `(P[a][b] + edge_floor) / (1 + d(a, b))^distance_exponent`. Each generation samples
//! `population` individuals; the best decoded route of the generation (most objective,
//! then least energy) is the learning target: `p <- (1 - lr) p + lr x` with `x_i = 1` for
//! the regions that route serves, and the same for `P` with the route's edges. Then each
//! entry mutates with probability `mutation_probability`: `v <- (1 - shift) v + shift b`,
//! `b` a fair coin in {0, 1}. The best route over all generations is returned.
//!
//! **Lower level (maximum-residual-energy local search, area allocation).** The selected
//! regions in the sampled order start at their full circles. While the payload is over
//! `Q`, one circle goes from the stop that frees the most seed per unit of objective lost
//! (`q_j / w_j`); then, while the energy is over `E_max`, one circle goes from the stop
//! whose removal leaves the most residual energy per unit of objective lost
//! (`dE_j / w_j`); a stop at 0 circles is dropped. Then, while energy remains, circles
//! come back one at a time to the stop of best objective per joule (`w_j / dE_j`) among
//! those where one more circle keeps the route feasible. Fitness is
//! [`Problem::route_objective`] of that feasible route.
//!
//! **What the original leaves open and we chose.** The original's encoding, parameters and
//! the exact removal rule are not known to us; the choices here:
//! - PBIL over *edges* (a permutation EDA) rather than random keys, with an ACO-like
//!   nearest-neighbour bias `1 / (1 + d)^2` in the sampling: 800 unbiased samples of orders
//!   of ~20 regions stay close to random tours (with `distance_exponent = 0` the fleet
//!   objective on U8-R160, workload 20, seed 7 drops from 2571 to 2488).
//! - The learning target is the generation's best *decoded* route (regions the local search
//!   dropped count as not included), no negative learning from the worst, no elitist
//!   re-injection; the initial include probability is 0.5 and the edge matrix starts
//!   uniform at `1 / n`.
//! - "Residual energy per unit of objective lost": `dE_j` is the energy one circle fewer at
//!   stop `j` saves, to first order: its task energy `t_j` plus `q_j` times the slope of
//!   the flight energy summed over the legs that carry that seed,
//!   `sum_{legs up to j} d f'(L)` with `f'(L) = 1.5 f(L) / (M + L)`; for the last circle of
//!   a stop it adds the detour saved, flown at the load after the stop. A payload excess
//!   is removed by `q_j / w_j` first (energy would rank seed mass only indirectly).
//!   Feasibility itself is always exact ([`Problem::route_cost`] semantics).
//! - Regions of weight 0 (a `priority` of 0) are never selected: they gain nothing.
//! - No route-improvement step (2-opt and the like) beyond what PBIL learns: the order is
//!   PBIL's. KC's execution phase still appends unserved regions to finished routes.
//!
//! Deterministic for the seed ([`SeededRng`]), no clock, no threads.

use super::api::{Planner, PlannerInfo};
use super::context::{PlanContext, PlanError, Solution};
use super::kc::{self, KcParams};
use super::progress::Progress;
use super::route::RoutePlanner;
use crate::problem::{IndexedStop, Place, Problem};
use crate::rng::SeededRng;

/// CHAPBILM's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChapbilmParams {
    /// Individuals sampled per generation. Default 20.
    pub population: usize,
    /// Generations. Default 40.
    pub generations: usize,
    /// PBIL learning rate toward the generation's best. Default 0.1.
    pub learning_rate: f64,
    /// Probability that an entry of the probability vector or matrix mutates, per
    /// generation. Default 0.02.
    pub mutation_probability: f64,
    /// Shift of a mutation toward 0 or 1. Default 0.05.
    pub mutation_shift: f64,
    /// Initial probability of including each region. Default 0.5.
    pub initial_include: f64,
    /// Added to every edge probability when sampling, so that no edge becomes impossible.
    /// Default 0.01.
    pub edge_floor: f64,
    /// Exponent `beta` of the distance bias `1 / (1 + d)^beta` in order sampling.
    /// Default 2.
    pub distance_exponent: u32,
}

impl Default for ChapbilmParams {
    fn default() -> Self {
        ChapbilmParams {
            population: 20,
            generations: 40,
            learning_rate: 0.1,
            mutation_probability: 0.02,
            mutation_shift: 0.05,
            initial_include: 0.5,
            edge_floor: 0.01,
            distance_exponent: 2,
        }
    }
}

/// The CHAPBILM single-UAV planner.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Chapbilm {
    pub params: ChapbilmParams,
}

/// The `chapbilm` planner: CHAPBILM per UAV on the KC partition, reporting KC's phases
/// and, within each UAV's route plan, one report per PBIL generation; the last report is 1.
#[derive(Debug, Clone, Copy, Default)]
pub struct ChapbilmPlanner;

/// What the planner is, for the registry.
pub const INFO: PlannerInfo = PlannerInfo {
    name: "chapbilm",
    description: "CHAPBILM baseline per UAV on the KC partition: PBIL over region selection and order, maximum-residual-energy area allocation",
    needs_model: false,
    searches: false,
};

impl Planner for ChapbilmPlanner {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        kc::plan(
            problem,
            &Chapbilm::default(),
            &KcParams::default(),
            ctx.seed,
            ctx.progress,
        )
    }
}

impl RoutePlanner for Chapbilm {
    fn name(&self) -> &'static str {
        "chapbilm"
    }

    /// One report per PBIL generation, and 1 when done.
    fn plan_route(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PlanError> {
        let mut candidates: Vec<usize> = sites
            .iter()
            .copied()
            .filter(|&j| {
                let s = &problem.sites[j];
                s.eligible && s.circles > 0 && s.weight > 0.0
            })
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        if candidates.is_empty() {
            progress.report(1.0);
            return Ok(Vec::new());
        }
        if candidates.len() > MAX_REGIONS_PER_UAV {
            return Err(PlanError::PartTooLarge {
                planner: INFO.name,
                regions: candidates.len(),
                most: MAX_REGIONS_PER_UAV,
            });
        }
        let local = Local::new(problem, candidates, self.params.distance_exponent);
        let route = local.pbil(&self.params, seed, progress);
        progress.report(1.0);
        // The decoding keeps every route within energy and payload; should rounding ever
        // break that, the UAV stays home rather than fly an infeasible route.
        Ok(if problem.route_feasible(&route) {
            route
        } else {
            Vec::new()
        })
    }
}

/// The most candidate regions a UAV's route takes: PBIL keeps a distance, an attraction
/// and an edge probability for every pair (24 bytes each: 216 MB at 3,000), and each
/// individual's order is sampled in time quadratic in its regions (`sward scale`
/// measures it; KC's largest part of the 10,000-region field has 2,249).
pub const MAX_REGIONS_PER_UAV: usize = 3_000;

/// A stop in local indices: (candidate index, circles).
type LocalStop = (usize, u32);

/// The UAV's candidate regions with their distances, indexed `0..n`; `n` is the depot and
/// `n + 1` the landing site.
struct Local<'p, 'a> {
    problem: &'p Problem<'a>,
    sites: Vec<usize>,
    n: usize,
    dist: Vec<f64>,
    /// `1 / (1 + d(a, b))^beta`, rows `0..=n` (row `n` the depot), columns `0..n`.
    attraction: Vec<f64>,
    tare_kg: f64,
}

/// (objective, energy) of a decoded route.
type Fitness = (f64, f64);

fn better(a: Fitness, b: Fitness) -> bool {
    a.0 > b.0 || (a.0 == b.0 && a.1 < b.1)
}

impl<'p, 'a> Local<'p, 'a> {
    fn new(problem: &'p Problem<'a>, sites: Vec<usize>, beta: u32) -> Self {
        let n = sites.len();
        let place = |k: usize| {
            if k < n {
                Place::Site(sites[k])
            } else if k == n {
                Place::Depot
            } else {
                Place::Landing
            }
        };
        let mut dist = vec![0.0; (n + 2) * (n + 2)];
        for a in 0..n + 2 {
            for b in 0..n + 2 {
                dist[a * (n + 2) + b] = problem.leg_m(place(a), place(b));
            }
        }
        let mut attraction = vec![0.0; (n + 1) * n];
        for a in 0..=n {
            for b in 0..n {
                let base = 1.0 / (1.0 + dist[a * (n + 2) + b]);
                // Integer power by multiplication: the same bits on every target.
                let mut v = 1.0;
                for _ in 0..beta {
                    v *= base;
                }
                attraction[a * n + b] = v;
            }
        }
        Local {
            problem,
            sites,
            n,
            dist,
            attraction,
            tare_kg: problem.instance.physics.tare_kg,
        }
    }

    #[inline]
    fn d(&self, a: usize, b: usize) -> f64 {
        self.dist[a * (self.n + 2) + b]
    }

    fn to_indexed(&self, route: &[LocalStop]) -> Vec<IndexedStop> {
        route
            .iter()
            .map(|&(k, s)| IndexedStop::new(self.sites[k], s))
            .collect()
    }

    /// The PBIL loop, reporting each generation done to `progress`; returns the best route
    /// found, in site indices.
    fn pbil(&self, params: &ChapbilmParams, seed: u64, progress: Progress<'_>) -> Vec<IndexedStop> {
        let n = self.n;
        let mut rng = SeededRng::new(seed ^ 0xc4ab_b11a_9b11_e5ed);
        let mut include = vec![params.initial_include.clamp(0.0, 1.0); n];
        let mut edge = vec![1.0 / n as f64; (n + 1) * n];
        let mut best: Option<(Fitness, Vec<LocalStop>)> = None;
        let mut selected: Vec<usize> = Vec::with_capacity(n);
        let mut order: Vec<usize> = Vec::with_capacity(n);
        let mut scratch = Scratch::default();
        let lr = params.learning_rate.clamp(0.0, 1.0);
        for generation in 0..params.generations {
            let mut generation_best: Option<(Fitness, Vec<LocalStop>)> = None;
            for _ in 0..params.population.max(1) {
                selected.clear();
                selected.extend((0..n).filter(|&i| rng.unit() < include[i]));
                self.sample_order(
                    &edge,
                    params.edge_floor,
                    &mut selected,
                    &mut order,
                    &mut rng,
                );
                let route = self.decode(&order, &mut scratch);
                let fitness = (
                    self.problem.route_objective(&self.to_indexed(&route)),
                    self.energy(&route, &mut scratch),
                );
                if generation_best
                    .as_ref()
                    .is_none_or(|(f, _)| better(fitness, *f))
                {
                    generation_best = Some((fitness, route));
                }
            }
            let Some((fitness, route)) = generation_best else {
                break;
            };
            // Learn toward the generation's best (not toward a route that serves nothing).
            if !route.is_empty() {
                let mut served = vec![false; n];
                for &(k, _) in &route {
                    served[k] = true;
                }
                for (p, &s) in include.iter_mut().zip(&served) {
                    *p = (1.0 - lr) * *p + if s { lr } else { 0.0 };
                }
                for p in edge.iter_mut() {
                    *p *= 1.0 - lr;
                }
                let mut prev = n;
                for &(k, _) in &route {
                    edge[prev * n + k] += lr;
                    prev = k;
                }
            }
            // Mutation.
            let pm = params.mutation_probability;
            let shift = params.mutation_shift.clamp(0.0, 1.0);
            for p in include.iter_mut().chain(edge.iter_mut()) {
                if rng.unit() < pm {
                    let target = if rng.unit() < 0.5 { 1.0 } else { 0.0 };
                    *p = (1.0 - shift) * *p + shift * target;
                }
            }
            if best.as_ref().is_none_or(|(f, _)| better(fitness, *f)) {
                best = Some((fitness, route));
            }
            progress.report((generation + 1) as f64 / params.generations as f64);
        }
        best.map(|(_, r)| self.to_indexed(&r)).unwrap_or_default()
    }

    /// Builds `order` from the depot by roulette over `selected` (which it empties).
    fn sample_order(
        &self,
        edge: &[f64],
        floor: f64,
        selected: &mut Vec<usize>,
        order: &mut Vec<usize>,
        rng: &mut SeededRng,
    ) {
        let n = self.n;
        order.clear();
        let mut prev = n;
        let mut weights: Vec<f64> = Vec::with_capacity(selected.len());
        while !selected.is_empty() {
            weights.clear();
            let mut total = 0.0;
            for &b in selected.iter() {
                let w = (edge[prev * n + b] + floor).max(0.0) * self.attraction[prev * n + b];
                total += w;
                weights.push(total);
            }
            let pick = if total > 0.0 && total.is_finite() {
                let r = rng.unit() * total;
                weights
                    .iter()
                    .position(|&c| r < c)
                    .unwrap_or(selected.len() - 1)
            } else {
                rng.index(selected.len())
            };
            let next = selected.remove(pick);
            order.push(next);
            prev = next;
        }
    }

    /// `f'(L) = 1.5 f(L) / (M + L)`, the slope of the flight energy per metre in the load.
    #[inline]
    fn slope(&self, f: f64, load: f64) -> f64 {
        if self.problem.is_physical() {
            return self.problem.flight_slope(load);
        }
        let mass = self.tare_kg + load;
        if mass > 0.0 {
            1.5 * f / mass
        } else {
            0.0
        }
    }

    /// One pass over the route through [`Problem::walk_route`] (so the energy is the
    /// route cost's own), filling per stop the load flown into it and the prefix sums of
    /// `d f'(L)` over the legs up to it. Returns (energy, take-off load).
    fn pass(&self, route: &[LocalStop], s: &mut Scratch) -> (f64, f64) {
        s.load_in.clear();
        s.slope_sum.clear();
        let mut slope_sum = 0.0;
        let stops = route
            .iter()
            .map(|&(k, c)| IndexedStop::new(self.sites[k], c));
        let cost = self.problem.walk_route(stops, |step| {
            if step.stop.is_some() {
                let load = step.load_on_leg_kg;
                slope_sum += step.leg_m * self.slope(step.flight_j_per_m, load);
                s.load_in.push(load);
                s.slope_sum.push(slope_sum);
            }
        });
        (cost.energy_j, cost.load_kg)
    }

    fn energy(&self, route: &[LocalStop], s: &mut Scratch) -> f64 {
        self.pass(route, s).0
    }

    /// The energy one circle fewer at stop `i` saves, to first order (see the module doc).
    /// Needs `pass` on `route` first.
    fn saving(&self, route: &[LocalStop], i: usize, energy: f64, s: &Scratch) -> f64 {
        let (k, c) = route[i];
        let site = &self.problem.sites[self.sites[k]];
        let mut de = site.least_j_per_circle + site.seed_kg * s.slope_sum[i];
        if c == 1 {
            if route.len() == 1 {
                return energy; // the route becomes empty and flies nowhere
            }
            let prev = if i == 0 { self.n } else { route[i - 1].0 };
            let next = if i + 1 == route.len() {
                self.n + 1
            } else {
                route[i + 1].0
            };
            let detour = self.d(prev, k) + self.d(k, next) - self.d(prev, next);
            let after = (s.load_in[i] - site.seed_kg).max(0.0);
            de += detour.max(0.0) * self.problem.flight_j_per_m(after);
        }
        de
    }

    fn remove_one(route: &mut Vec<LocalStop>, i: usize) {
        route[i].1 -= 1;
        if route[i].1 == 0 {
            route.remove(i);
        }
    }

    /// The maximum-residual-energy local search on the selected regions in `order`.
    fn decode(&self, order: &[usize], s: &mut Scratch) -> Vec<LocalStop> {
        let p = self.problem;
        let sites = &p.sites;
        let site = |k: usize| &sites[self.sites[k]];
        let mut route: Vec<LocalStop> = order.iter().map(|&k| (k, site(k).circles)).collect();
        // Payload: most seed freed per objective lost, one circle at a time. The stop chosen
        // stays the choice while it keeps a circle (its ratio does not depend on its
        // circles), so the circles it keeps are found by bisection: the result of removing
        // them one by one, in time logarithmic rather than linear in the circles.
        let load_of = |route: &[LocalStop]| -> f64 {
            route.iter().map(|&(k, c)| site(k).seed_kg * c as f64).sum()
        };
        loop {
            if route.is_empty() || p.payload_fits(load_of(&route)) {
                break;
            }
            let i = argmax(route.len(), |i| {
                let st = site(route[i].0);
                st.seed_kg / st.weight
            });
            let circles = route[i].1;
            let fits_keeping = |route: &mut Vec<LocalStop>, keep: u32| -> bool {
                route[i].1 = keep;
                let fits = p.payload_fits(load_of(route));
                route[i].1 = circles;
                fits
            };
            // The most circles below `circles` (at least 1) with which the hopper holds.
            let (mut lo, mut hi) = (0u32, circles);
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if fits_keeping(&mut route, mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            if lo >= 1 {
                route[i].1 = lo;
            } else {
                route.remove(i);
            }
        }
        // Energy: most residual energy per objective lost.
        loop {
            let (energy, load) = self.pass(&route, s);
            if route.is_empty()
                || (p.energy_fits(energy) && p.payload_fits(load) && {
                    // Exact confirmation with the evaluator's own function.
                    p.route_feasible(&self.to_indexed(&route))
                })
            {
                break;
            }
            let i = argmax(route.len(), |i| {
                self.saving(&route, i, energy, s) / site(route[i].0).weight
            });
            Self::remove_one(&mut route, i);
        }
        // Add back: best objective per joule among the circles that still fit.
        let mut full: Vec<bool> = route.iter().map(|&(k, c)| c >= site(k).circles).collect();
        loop {
            let (_, load) = self.pass(&route, s);
            let mut ranked: Vec<(f64, usize)> = (0..route.len())
                .filter(|&i| !full[i] && p.payload_fits(load + site(route[i].0).seed_kg))
                .map(|i| {
                    let st = site(route[i].0);
                    let de = st.least_j_per_circle + st.seed_kg * s.slope_sum[i];
                    (st.weight / de.max(1e-12), i)
                })
                .collect();
            ranked.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            let mut added = false;
            for &(_, i) in &ranked {
                route[i].1 += 1;
                if p.route_feasible(&self.to_indexed(&route)) {
                    added = true;
                    full[i] = route[i].1 >= site(route[i].0).circles;
                    break;
                }
                route[i].1 -= 1;
                full[i] = true; // more energy only ever goes elsewhere: it will not fit later
            }
            if !added {
                break;
            }
        }
        route
    }
}

/// The first index of the largest score (NaN scores lose).
fn argmax(len: usize, score: impl Fn(usize) -> f64) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for i in 0..len {
        let v = score(i);
        if v > best.1 {
            best = (i, v);
        }
    }
    best.0
}

/// Buffers reused across decodes.
#[derive(Debug, Default)]
struct Scratch {
    load_in: Vec<f64>,
    slope_sum: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::evaluate;
    use crate::planner::to_plan;
    use crate::scenario::Scenario;

    fn route(problem: &Problem, sites: &[usize], seed: u64) -> Vec<IndexedStop> {
        Chapbilm::default()
            .plan_route(problem, sites, seed, Progress::NONE)
            .expect("CHAPBILM never fails")
    }

    fn plan(problem: &Problem, seed: u64) -> Solution {
        ChapbilmPlanner
            .solve(problem, &PlanContext::seeded(seed))
            .expect("CHAPBILM never fails")
    }

    fn instance() -> crate::model::Instance {
        Scenario {
            uavs: 2,
            regions: 24,
        }
        .generate(Some(15), 5)
    }

    #[test]
    fn route_is_feasible_and_serves_something() {
        let inst = instance();
        let problem = Problem::new(&inst);
        let sites: Vec<usize> = (0..problem.sites.len()).collect();
        let route = route(&problem, &sites, 3);
        assert!(problem.route_feasible(&route));
        assert!(!route.is_empty());
        let mut seen: Vec<usize> = route
            .iter()
            .map(|&IndexedStop { region: s, .. }| s)
            .collect();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), route.len());
        for &IndexedStop {
            region: s,
            circles: c,
        } in &route
        {
            assert!(c >= 1 && c <= problem.sites[s].circles);
        }
    }

    #[test]
    fn same_seed_same_route() {
        let inst = instance();
        let problem = Problem::new(&inst);
        let sites: Vec<usize> = (0..problem.sites.len()).step_by(2).collect();
        let a = route(&problem, &sites, 11);
        let b = route(&problem, &sites, 11);
        assert_eq!(a, b);
        let fleet_a = plan(&problem, 4);
        let fleet_b = plan(&problem, 4);
        assert_eq!(fleet_a, fleet_b);
    }

    #[test]
    fn fleet_plan_passes_the_validator() {
        let inst = instance();
        let problem = Problem::new(&inst);
        let solution = plan(&problem, 1);
        assert_eq!(solution.len(), inst.fleet.uavs);
        let e = evaluate(&inst, &to_plan(&problem, "chapbilm", &solution, 0.0));
        assert!(e.feasible, "{:?}", e.violations);
        assert!(e.metrics.objective > 0.0);
    }

    #[test]
    fn nothing_fits_gives_the_empty_route() {
        let mut inst = instance();
        inst.fleet.energy_j = 10.0;
        let problem = Problem::new(&inst);
        let sites: Vec<usize> = (0..problem.sites.len()).collect();
        assert!(route(&problem, &sites, 0).is_empty());
    }

    /// A region of 100,000 circles, far more than the hopper holds, is cut to what fits
    /// by bisection (one circle at a time took 30 s here): the route is feasible and
    /// keeps as many of its circles as the hopper holds.
    #[test]
    fn a_huge_region_is_cut_to_the_hopper_at_once() {
        let mut inst = instance();
        inst.regions.truncate(1);
        inst.regions[0].circles = 100_000;
        inst.fleet.energy_j = 1e12;
        let problem = Problem::new(&inst);
        let r = route(&problem, &[0], 1);
        assert!(problem.route_feasible(&r));
        let site = &problem.sites[0];
        let most = (problem.payload_kg / site.seed_kg).floor() as u32;
        assert_eq!(r.len(), 1);
        assert!(
            r[0].circles + 1 >= most && r[0].circles <= most,
            "{} of at most {most}",
            r[0].circles
        );
    }

    /// CHAPBILM's pass over a route (its local stops through `Problem::walk_route`) costs
    /// it as `Problem::route_cost` does, to the last bit, for random orders and circles.
    #[test]
    fn its_energy_pass_is_the_route_cost() {
        let inst = instance();
        let problem = Problem::new(&inst);
        let sites: Vec<usize> = (0..problem.sites.len()).collect();
        let local = Local::new(&problem, sites.clone(), 2);
        let mut rng = SeededRng::new(9);
        let mut scratch = Scratch::default();
        for _ in 0..200 {
            let mut order: Vec<usize> = (0..sites.len()).collect();
            for k in (1..order.len()).rev() {
                order.swap(k, rng.index(k + 1));
            }
            order.truncate(1 + rng.index(order.len()));
            let route: Vec<LocalStop> = order
                .iter()
                .map(|&k| {
                    (
                        k,
                        1 + rng.index(problem.sites[sites[k]].circles as usize) as u32,
                    )
                })
                .collect();
            let (energy, load) = local.pass(&route, &mut scratch);
            let cost = problem.route_cost(&local.to_indexed(&route));
            assert_eq!(energy, cost.energy_j);
            assert_eq!(load, cost.load_kg);
        }
    }
}
