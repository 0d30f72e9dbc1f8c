//! `sisr`: slack induction by string removals (Christiaens and Vanden Berghe, 2020), a
//! ruin-and-recreate search under simulated annealing, adapted to RAMP.
//!
//! Each round removes a few strings of consecutive stops from the routes nearest a random
//! eligible region (the ruin), re-inserts the removed regions and the unserved regions near
//! them, each at the place where it adds the most circles per joule with the most circles
//! that fit there (the recreate, with SISR's "blinks" that skip a place now and then), and
//! accepts the result by simulated annealing on the
//! objective, energy breaking ties (so that slack, room for more circles, is induced).
//!
//! Rounds are cheap, and grow slowly with the field (criterion's `sisr` group measures
//! them at 160, 640 and 1280 regions), which is what lets the search run many of them:
//! - **Granular places.** A region is offered only the places beside its nearest regions
//!   that a route serves, and each route's two ends.
//! - **Insertion in constant time.** A place's added energy is estimated from per-route
//!   prefix sums: the seed carried on the legs before it to first order (a lower bound,
//!   as the flight energy is convex in the load), the two new legs exactly. The chosen
//!   place is then costed exactly, and its circles lowered where the estimate was short.
//! - **Local candidates.** The recreate offers the removed regions and the unserved ones
//!   among their nearest, not every unserved region.
//!
//! The finish is the polish (`polish.rs`): the area allocation re-divides each route's
//! circles. The core reads no clock: the rounds come from the [`Budget`](super::Budget),
//! or end at the caller's [`Deadline`](super::Deadline).

use super::api::{Planner, PlannerInfo};
use super::context::{Budget, PlanContext, PlanError, Solution};
use super::insertion::most_circles_at;
use super::kc_ls::best_of_restarts;
use super::local_search::{better, Neighbours};
use super::polish::polish_within;
use crate::problem::{IndexedStop, Place, Problem};
use crate::rng::SeededRng;
use std::convert::Infallible;

/// The `sisr` planner.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sisr;

/// What the planner is, for the registry.
pub const INFO: PlannerInfo = PlannerInfo {
    name: "sisr",
    description: "ruin and recreate by string removals under simulated annealing, with granular insertion; circles re-divided by the area allocation",
    needs_model: false,
    searches: true,
};

impl Planner for Sisr {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    /// Each start of the budget anneals [`runs`] times from nothing, with its own seed
    /// and an equal part of the rounds and of the time; the best plan is polished.
    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        solve_with(problem, ctx, &Params::default())
    }
}

/// [`Sisr`]'s plan with other parameters (for tuning).
pub fn solve_with(
    problem: &Problem,
    ctx: &PlanContext<'_>,
    params: &Params,
) -> Result<Solution, PlanError> {
    let near = Neighbours::new(problem, params.near);
    let per_start = match params.runs {
        0 => runs(problem),
        n => n,
    };
    rounds_then_polish(problem, ctx, |rounds| {
        let runs = PlanContext {
            budget: Budget {
                iterations: rounds.budget.iterations.div_ceil(per_start),
                restarts: rounds.budget.restarts.max(1).saturating_mul(per_start),
            },
            ..*rounds
        };
        best_of_restarts(problem, &runs, |run| {
            let start = vec![Vec::new(); problem.uavs];
            Ok(anneal(problem, start, run, &near, params))
        })
    })
}

/// Independent annealing runs of one start, at most, on fields of one circle a region
/// (the team-orienteering ones): one run per [`REGIONS_PER_RUN`] eligible regions' worth,
/// rounded down, from 1 to `RUNS`; one run where regions hold several circles (why, as
/// measured: docs/SEARCH.md, "The constants of sisr").
pub const RUNS: u32 = 4;
/// See [`RUNS`].
pub const REGIONS_PER_RUN: usize = 400;

/// How many independent runs a start of [`Sisr`] makes on `problem`.
pub fn runs(problem: &Problem) -> u32 {
    if problem.shares_circles() {
        return 1;
    }
    let eligible = problem.sites.iter().filter(|s| s.eligible).count().max(1);
    (REGIONS_PER_RUN / eligible).clamp(1, RUNS as usize) as u32
}

/// Ruin-and-recreate rounds per iteration of the [`Budget`](super::Budget) (why 20, as
/// measured: docs/SEARCH.md, "The constants of sisr").
pub const ROUNDS_PER_ITERATION: u64 = 20;
/// The search's parameters; [`Params::default`] is what the planner uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// SISR's mean number of stops removed by a ruin (`c̄`).
    pub mean_removed: f64,
    /// SISR's longest string removed from one route (`L_max`).
    pub max_string: f64,
    /// The share of places that a recreate skips (SISR's blink rate).
    pub blink: f64,
    /// Nearest regions whose places a region is offered, and whose unserved ones a ruin
    /// offers again.
    pub near: usize,
    /// The starting and final temperatures, in units of the start's mean objective a stop.
    pub t_start: f64,
    pub t_end: f64,
    /// Independent runs a start (0: [`runs`], by the field).
    pub runs: u32,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            mean_removed: 10.0,
            max_string: 10.0,
            blink: 0.01,
            near: 24,
            t_start: 0.3,
            t_end: 0.01,
            runs: 0,
        }
    }
}

/// Rounds between two looks at the caller's clock and two progress reports.
const CLOCK_EVERY: u64 = 16;
/// The share of the progress that the rounds stand for; the polish has the rest.
const ROUNDS_SHARE: f64 = 0.95;
/// The share of a time limit that the rounds may take; the polish has the rest (and
/// re-divides the circles of no more routes once the limit is reached).
const ROUNDS_TIME: f64 = 0.85;

/// One route with what a constant-time insertion estimate needs.
#[derive(Debug, Clone, Default)]
struct Legs {
    /// Seed on board on leg `k` (into stop `k`; leg `n` flies home empty).
    load: Vec<f64>,
    /// `slope[k]`: the sum over legs before `k` of length times `f'(load)`, the first-order
    /// energy of one more kilogram carried on them.
    slope: Vec<f64>,
    energy: f64,
    takeoff: f64,
}

impl Legs {
    fn of(problem: &Problem, route: &[IndexedStop]) -> Self {
        let n = route.len();
        let mut load = vec![0.0; n + 1];
        for k in (0..n).rev() {
            let IndexedStop {
                region: s,
                circles: c,
            } = route[k];
            load[k] = load[k + 1] + problem.sites[s].seed_kg * c as f64;
        }
        let mut slope = vec![0.0; n + 1];
        let mut at = Place::Depot;
        for k in 0..n {
            let here = Place::Site(route[k].region);
            // A stop's hover follows the load it arrives with: its dwell metres
            // (`Problem::dwell_m`, none in the paper's model) count with the leg into it.
            slope[k + 1] = slope[k]
                + (problem.leg_m(at, here) + problem.dwell_m(route[k]))
                    * problem.flight_slope(load[k]);
            at = here;
        }
        Legs {
            takeoff: load[0],
            load,
            slope,
            energy: problem.route_cost(route).energy_j,
        }
    }
}

/// A solution with its routes' insertion data and where each region is served.
#[derive(Debug, Clone)]
struct State {
    routes: Solution,
    legs: Vec<Legs>,
    /// The (route, stop) that serves each site.
    at: Vec<Option<(usize, usize)>>,
}

/// An insertion: route, place, circles and estimated added energy.
#[derive(Debug, Clone, Copy)]
struct Insertion {
    route: usize,
    place: usize,
    circles: u32,
    added_j: f64,
}

impl State {
    fn new(problem: &Problem, routes: Solution) -> Self {
        let mut state = State {
            legs: vec![Legs::default(); routes.len()],
            at: vec![None; problem.sites.len()],
            routes,
        };
        for r in 0..state.routes.len() {
            state.refresh(problem, r);
        }
        state
    }

    /// Recomputes route `r`'s legs and the places of its stops.
    fn refresh(&mut self, problem: &Problem, r: usize) {
        self.legs[r] = Legs::of(problem, &self.routes[r]);
        for (i, &IndexedStop { region: s, .. }) in self.routes[r].iter().enumerate() {
            self.at[s] = Some((r, i));
        }
    }

    fn score(&self, problem: &Problem) -> (f64, f64) {
        self.routes
            .iter()
            .zip(&self.legs)
            .fold((0.0, 0.0), |(o, e), (r, l)| {
                (o + problem.route_objective(r), e + l.energy)
            })
    }

    fn stops(&self) -> usize {
        self.routes.iter().map(Vec::len).sum()
    }

    /// Removes the stops `from..to` of route `r` into `removed`.
    fn remove(
        &mut self,
        problem: &Problem,
        r: usize,
        from: usize,
        to: usize,
        removed: &mut Vec<usize>,
    ) {
        for IndexedStop { region: s, .. } in self.routes[r].drain(from..to) {
            self.at[s] = None;
            removed.push(s);
        }
        self.refresh(problem, r);
    }

    /// The estimated added energy of `circles` of site `j` at place `p` of route `r`.
    fn added_energy(&self, problem: &Problem, r: usize, p: usize, j: usize, circles: u32) -> f64 {
        let route = &self.routes[r];
        let legs = &self.legs[r];
        let site = &problem.sites[j];
        let (prev, next) = ends(route, p);
        let load = legs.load[p];
        let extra = site.seed_kg * circles as f64;
        let old = if route.is_empty() {
            0.0
        } else {
            problem.leg_m(prev, next) * problem.flight_j_per_m(load)
        };
        // The physical model's hover and path at the new stop and its climb (nothing in
        // the paper's).
        let stop = IndexedStop::new(j, circles);
        let climb = if route.is_empty() {
            problem.climb_j(extra)
        } else {
            problem.climb_j(legs.takeoff + extra) - problem.climb_j(legs.takeoff)
        };
        extra * legs.slope[p]
            + problem.leg_m(prev, Place::Site(j)) * problem.flight_j_per_m(load + extra)
            + problem.leg_m(Place::Site(j), next) * problem.flight_j_per_m(load)
            - old
            + site.task_j * circles as f64
            + (problem.stop_extra_j(stop, load + extra) + climb)
    }

    /// The most circles of site `j` that the estimate fits at place `p` of route `r`,
    /// with their added energy.
    fn fit(&self, problem: &Problem, r: usize, p: usize, j: usize) -> Option<(u32, f64)> {
        let site = &problem.sites[j];
        let legs = &self.legs[r];
        let room_kg = problem.payload_kg - legs.takeoff;
        let by_payload = if site.seed_kg > 0.0 {
            (room_kg / site.seed_kg)
                .floor()
                .clamp(0.0, f64::from(site.circles)) as u32
        } else {
            site.circles
        };
        let fits = |c: u32| {
            let added = self.added_energy(problem, r, p, j, c);
            problem.energy_fits(legs.energy + added).then_some(added)
        };
        if by_payload == 0 {
            return None;
        }
        if let Some(e) = fits(by_payload) {
            return Some((by_payload, e));
        }
        let mut best = (1, fits(1)?);
        let (mut lo, mut hi) = (1u32, by_payload);
        while hi - lo > 1 {
            let mid = lo + (hi - lo) / 2;
            match fits(mid) {
                Some(e) => {
                    lo = mid;
                    best = (mid, e);
                }
                None => hi = mid,
            }
        }
        Some(best)
    }

    /// The best place for site `j` among the granular ones: the most circles per joule
    /// added (with the most circles that fit there); each place is skipped with
    /// probability `blink`.
    fn best_insertion(
        &self,
        problem: &Problem,
        near: &Neighbours,
        j: usize,
        blink: f64,
        rng: &mut SeededRng,
    ) -> Option<Insertion> {
        let mut best: Option<Insertion> = None;
        let mut consider = |r: usize, p: usize, rng: &mut SeededRng| {
            if rng.unit() < blink {
                return;
            }
            if let Some((circles, added_j)) = self.fit(problem, r, p, j) {
                let wins = best.is_none_or(|b| {
                    f64::from(circles) * b.added_j > f64::from(b.circles) * added_j
                });
                if wins {
                    best = Some(Insertion {
                        route: r,
                        place: p,
                        circles,
                        added_j,
                    });
                }
            }
        };
        let mut idle_tried = false;
        for r in 0..self.routes.len() {
            let n = self.routes[r].len();
            if n == 0 {
                // Idle UAVs are all alike: one is offered.
                if !idle_tried {
                    idle_tried = true;
                    consider(r, 0, rng);
                }
                continue;
            }
            consider(r, 0, rng);
            consider(r, n, rng);
        }
        for &k in near.of(j) {
            if let Some((r, i)) = self.at[k] {
                consider(r, i, rng);
                consider(r, i + 1, rng);
            }
        }
        best
    }

    /// Inserts `j` as `ins` says, with the circles lowered to what the exact cost fits
    /// (the estimate is a lower bound on the energy); not at all when not even one fits.
    fn insert(&mut self, problem: &Problem, j: usize, ins: Insertion) {
        let route = &mut self.routes[ins.route];
        route.insert(ins.place, IndexedStop::new(j, ins.circles));
        if !problem.route_feasible(route)
            && most_circles_at(problem, route, ins.place, ins.circles).is_none()
        {
            route.remove(ins.place);
            return;
        }
        self.refresh(problem, ins.route);
    }

    /// Offers each site of `candidates`, in order, its best insertion.
    fn recreate(
        &mut self,
        problem: &Problem,
        near: &Neighbours,
        candidates: &[usize],
        blink: f64,
        rng: &mut SeededRng,
    ) {
        for &j in candidates {
            if self.at[j].is_some() {
                continue;
            }
            if let Some(ins) = self.best_insertion(problem, near, j, blink, rng) {
                self.insert(problem, j, ins);
            }
        }
    }

    /// SISR's ruin: strings of stops removed from up to `k_s` routes, visited in the order
    /// of the regions nearest a random eligible region (served or not, so that the search
    /// reaches regions far from every route); where those serve too few routes, the rest
    /// lose the string at their stop nearest it.
    fn ruin(
        &mut self,
        problem: &Problem,
        eligible: &[usize],
        near: &Neighbours,
        params: &Params,
        rng: &mut SeededRng,
    ) -> Ruin {
        let mut removed = Vec::new();
        let seed = eligible[rng.index(eligible.len())];
        let stops = self.stops();
        if stops == 0 {
            return Ruin { seed, removed };
        }
        let flying = self.routes.iter().filter(|r| !r.is_empty()).count().max(1);
        let mean_stops = stops as f64 / flying as f64;
        let longest = params.max_string.min(mean_stops);
        let most_strings = 4.0 * params.mean_removed / (1.0 + longest) - 1.0;
        let strings = (rng.uniform(1.0, most_strings.max(1.0) + 1.0) as usize).clamp(1, flying);
        let mut ruined = Vec::with_capacity(strings);
        let mut cut = |state: &mut State, r: usize, i: usize, rng: &mut SeededRng| {
            let n = state.routes[r].len();
            let most = longest.min(n as f64);
            let len = (rng.uniform(1.0, most + 1.0) as usize).clamp(1, n);
            // A string of `len` stops that holds stop `i`, at a random offset.
            let first = i.saturating_sub(rng.index(len)).min(n - len);
            state.remove(problem, r, first, first + len, &mut removed);
        };
        for c in std::iter::once(seed).chain(near.of(seed).iter().copied()) {
            if ruined.len() >= strings {
                break;
            }
            let Some((r, i)) = self.at[c] else { continue };
            if ruined.contains(&r) {
                continue;
            }
            cut(self, r, i, rng);
            ruined.push(r);
        }
        let centre = problem.pos(seed);
        while ruined.len() < strings {
            let open: Vec<usize> = (0..self.routes.len())
                .filter(|r| !ruined.contains(r) && !self.routes[*r].is_empty())
                .collect();
            if open.is_empty() {
                break;
            }
            let r = open[rng.index(open.len())];
            let i = (0..self.routes[r].len())
                .min_by(|&a, &b| {
                    let d = |k: usize| centre.distance(problem.pos(self.routes[r][k].region));
                    d(a).total_cmp(&d(b))
                })
                .unwrap_or(0);
            cut(self, r, i, rng);
            ruined.push(r);
        }
        Ruin { seed, removed }
    }
}

/// What a ruin did: the region it centred on and the regions it removed.
struct Ruin {
    seed: usize,
    removed: Vec<usize>,
}

/// The nodes before and after place `p` of `route`.
fn ends(route: &[IndexedStop], p: usize) -> (Place, Place) {
    let prev = if p == 0 {
        Place::Depot
    } else {
        Place::Site(route[p - 1].region)
    };
    let next = route
        .get(p)
        .map_or(Place::Landing, |&IndexedStop { region: s, .. }| {
            Place::Site(s)
        });
    (prev, next)
}

/// Orders the recreate's candidates as SISR does: at random, by prize, far from the depot
/// first, or near first (weights 4, 4, 2, 1).
fn order(problem: &Problem, candidates: &mut [usize], rng: &mut SeededRng) {
    let prize = |j: usize| problem.sites[j].weight * problem.sites[j].circles as f64;
    let depot = |j: usize| problem.leg_m(Place::Depot, Place::Site(j));
    match rng.index(11) {
        0..=3 => {
            for i in (1..candidates.len()).rev() {
                candidates.swap(i, rng.index(i + 1));
            }
        }
        4..=7 => candidates.sort_by(|&a, &b| prize(b).total_cmp(&prize(a)).then(a.cmp(&b))),
        8..=9 => candidates.sort_by(|&a, &b| depot(b).total_cmp(&depot(a)).then(a.cmp(&b))),
        _ => candidates.sort_by(|&a, &b| depot(a).total_cmp(&depot(b)).then(a.cmp(&b))),
    }
}

/// Improves `start` (feasible, one route per UAV; empty routes are a start from nothing)
/// by ruin and recreate, with `ctx`'s seed, for the budget's rounds or until its deadline,
/// then [`polish`]es the best; the result is feasible and no worse than `start`.
pub fn improve(problem: &Problem, start: Solution, ctx: &PlanContext<'_>) -> Solution {
    improve_with(problem, start, ctx, &Params::default())
}

/// [`improve`] with other parameters (for tuning).
pub fn improve_with(
    problem: &Problem,
    start: Solution,
    ctx: &PlanContext<'_>,
    params: &Params,
) -> Solution {
    let near = Neighbours::new(problem, params.near);
    let polished = rounds_then_polish(problem, ctx, |rounds| {
        Ok::<_, Infallible>(anneal(problem, start, rounds, &near, params))
    });
    let Ok(best) = polished;
    best
}

/// Runs `rounds` with the first [`ROUNDS_TIME`] of `ctx`'s time limit and
/// [`ROUNDS_SHARE`] of its progress, then polishes their plan within the rest of the time.
fn rounds_then_polish<E>(
    problem: &Problem,
    ctx: &PlanContext<'_>,
    rounds: impl FnOnce(&PlanContext<'_>) -> Result<Solution, E>,
) -> Result<Solution, E> {
    let rounds_ctx = PlanContext {
        deadline: ctx.deadline.until(ROUNDS_TIME),
        progress: ctx.progress.span(0.0, ROUNDS_SHARE),
        ..*ctx
    };
    let mut best = rounds(&rounds_ctx)?;
    let finish = ctx.progress.span(ROUNDS_SHARE, 1.0);
    polish_within(problem, &mut best, finish, ctx.deadline);
    Ok(best)
}

/// The rounds of [`improve`] without its polish: the best plan they found.
fn anneal(
    problem: &Problem,
    start: Solution,
    ctx: &PlanContext<'_>,
    near: &Neighbours,
    params: &Params,
) -> Solution {
    let (budget, deadline, rounds_span) = (ctx.budget, ctx.deadline, ctx.progress);
    let mut rng = SeededRng::new(ctx.seed ^ 0x5151_2020_c0de_5eed);
    let mut current = State::new(problem, start);
    let mut everything: Vec<usize> = (0..problem.sites.len())
        .filter(|&j| problem.sites[j].eligible)
        .collect();
    order(problem, &mut everything, &mut rng);
    current.recreate(problem, near, &everything, params.blink, &mut rng);
    let mut current_score = current.score(problem);
    let mut best = current.routes.clone();
    let mut best_score = current_score;
    // The temperatures scale with what a stop is worth.
    let unit = current_score.0 / current.stops().max(1) as f64;
    let (t_start, t_end) = (
        params.t_start * unit.max(1e-9),
        params.t_end * unit.max(1e-9),
    );
    // Energy breaks ties: a full battery's worth is a thousandth of the lightest circle.
    let lightest = problem
        .sites
        .iter()
        .filter(|s| s.eligible)
        .map(|s| s.weight)
        .fold(f64::INFINITY, f64::min);
    let energy_price = 1e-3 * lightest.min(1.0) / problem.energy_j.max(1.0);
    let value = |s: (f64, f64)| s.0 - energy_price * s.1;
    let rounds = u64::from(budget.iterations).saturating_mul(ROUNDS_PER_ITERATION);
    let mut share = 0.0;
    let mut round = 0u64;
    while round < rounds && !everything.is_empty() && !ctx.reached(best_score.0) {
        if round % CLOCK_EVERY == 0 {
            share = (round as f64 / rounds as f64).max(deadline.spent());
            if share >= 1.0 {
                break;
            }
            rounds_span.report(share);
        }
        round += 1;
        let mut candidate = current.clone();
        let Ruin { seed, removed } = candidate.ruin(problem, &everything, near, params, &mut rng);
        let mut offered = removed.clone();
        offered.push(seed);
        for &k in removed.iter().chain([&seed]) {
            offered.extend(
                near.of(k)
                    .iter()
                    .copied()
                    .filter(|&j| candidate.at[j].is_none()),
            );
        }
        offered.sort_unstable();
        offered.dedup();
        order(problem, &mut offered, &mut rng);
        candidate.recreate(problem, near, &offered, params.blink, &mut rng);
        let score = candidate.score(problem);
        let temperature = t_start * libm::pow(t_end / t_start, share.min(1.0));
        // Accepted when better than the current less the annealing's random allowance.
        let allowance = -temperature * libm::log(rng.unit().max(1e-300));
        if value(score) > value(current_score) - allowance {
            if better(score, best_score) {
                best = candidate.routes.clone();
                best_score = score;
            }
            current = candidate;
            current_score = score;
        }
    }
    rounds_span.report(1.0);
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Deadline;
    use crate::scenario::Scenario;

    fn instance() -> crate::Instance {
        Scenario {
            uavs: 3,
            regions: 60,
        }
        .generate(None, 4)
    }

    /// With a battery and hopper that hold the whole field, the plan that serves every
    /// circle meets the bound, and `best` and `sisr` searching until a deadline stop there:
    /// the deadline, asked every few rounds, fails the test if it is asked on and on.
    #[test]
    fn a_search_stops_once_its_plan_meets_the_ceiling() {
        let mut ample = instance();
        ample.fleet.energy_j *= 1e3;
        ample.fleet.payload_kg *= 1e3;
        let problem = Problem::new(&ample);
        let bound = crate::bound::upper_bound(&problem).bound;
        let asked = std::cell::Cell::new(0u32);
        let clock = || {
            asked.set(asked.get() + 1);
            assert!(asked.get() < 10_000, "the search went on past the ceiling");
            0.0
        };
        for planner in [&Sisr as &dyn Planner, &super::super::best::Best] {
            asked.set(0);
            let ctx = PlanContext {
                budget: Budget {
                    iterations: Budget::UNTIL_DEADLINE,
                    restarts: 4,
                },
                deadline: Deadline::new(&clock),
                ..PlanContext::seeded(3)
            }
            .with_ceiling(bound);
            let routes = planner.solve(&problem, &ctx).expect("plans");
            let objective = crate::planner::kc_ls::objective(&problem, &routes);
            assert!(
                crate::bound::meets(bound, objective),
                "{objective} against {bound}"
            );
        }
    }

    /// At every place of real routes and for several circle counts, the constant-time
    /// estimate of the added energy is at most the exact one (the flight energy is convex
    /// in the load) and equal to it at the first place, where no leg carries the seed
    /// longer.
    #[test]
    fn the_insertion_estimate_is_a_lower_bound_exact_at_the_first_place() {
        let instance = instance();
        let problem = Problem::new(&instance);
        let routes = improve(&problem, vec![Vec::new(); 3], &PlanContext::seeded(1));
        let state = State::new(&problem, routes);
        let unserved: Vec<usize> = (0..problem.sites.len())
            .filter(|&j| state.at[j].is_none())
            .collect();
        assert!(!unserved.is_empty());
        let mut checked = 0;
        for r in 0..state.routes.len() {
            for p in 0..=state.routes[r].len() {
                for &j in unserved.iter().take(5) {
                    for circles in [1, 5, problem.sites[j].circles] {
                        let estimate = state.added_energy(&problem, r, p, j, circles);
                        let mut route = state.routes[r].clone();
                        route.insert(p, IndexedStop::new(j, circles));
                        let exact = problem.route_cost(&route).energy_j - state.legs[r].energy;
                        assert!(
                            estimate <= exact * (1.0 + 1e-12) + 1e-6,
                            "{estimate} > {exact}"
                        );
                        if p == 0 {
                            assert!((estimate - exact).abs() <= 1e-9 * exact.abs().max(1.0));
                        }
                        checked += 1;
                    }
                }
            }
        }
        assert!(checked > 100);
    }

    /// A seed and a budget give one feasible plan, the same each time.
    #[test]
    fn a_seed_and_a_budget_give_one_plan() {
        let instance = instance();
        let problem = Problem::new(&instance);
        let plan = |seed| Sisr.solve(&problem, &PlanContext::seeded(seed)).ok();
        assert_eq!(plan(3), plan(3));
        assert!(plan(3).is_some_and(|s| s.iter().all(|r| problem.route_feasible(r))));
    }

    /// With its time already spent, the search still returns the feasible plan that its
    /// first recreate builds, every region served at most once.
    #[test]
    fn a_spent_deadline_still_gives_a_feasible_plan() {
        let instance = instance();
        let problem = Problem::new(&instance);
        let spent = || 1.0;
        let ctx = PlanContext {
            deadline: Deadline::new(&spent),
            ..PlanContext::seeded(1)
        };
        let solution = Sisr.solve(&problem, &ctx).unwrap_or_default();
        assert!(solution.iter().all(|r| problem.route_feasible(r)));
        let mut seen: Vec<usize> = solution
            .iter()
            .flatten()
            .map(|&IndexedStop { region: s, .. }| s)
            .collect();
        let stops = seen.len();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), stops);
        assert!(stops > 10, "{stops} stops");
    }
}
