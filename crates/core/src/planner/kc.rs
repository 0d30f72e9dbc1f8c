//! The knowledge-guided multi-UAV scheduler (KC) of the paper's Algorithm 2, around any
//! single-UAV planner.
//!
//! 1. *Initial partition*: K-means over the eligible regions' positions, one cluster a UAV.
//! 2. *Baseline*: each UAV plans its cluster with the single-UAV planner; gain `A_u1`.
//! 3. *Global reallocation*: every region goes to the UAV of least matching cost
//!    `K(u, v) = alpha d(p_u, v) + beta / l_v + epsilon / a_v`, where `p_u` is the centroid
//!    of what UAV `u` serves (its cluster's centre while it serves nothing). A region its
//!    UAV left unserved goes to the UAV of least cost among those with energy to spare.
//! 4. *Candidate plans*: the UAVs whose subsets changed replan; gain `A_u2`.
//! 5. *Global decision*: the tentative partition is kept when `sum A_u2 >= sum A_u1`.
//!    Steps 3 to 5 repeat until a round is refused or `rounds` are spent.
//!
//! Then the *semaphore-driven execution*: each UAV flies its planned route; the UAV with
//! the least `T_u + SP_u`, its mission clock plus the semaphore
//! `SP_u = d(p_u, v_next) / v + rho a_next / r`, moves next. A UAV whose route is done
//! claims, from the regions no route serves, the one of least `K(u, v)` that it can still
//! serve with a safe return (appended before the landing leg, with the most circles that
//! fit), until none fits. The schedule ends when every region is served or no UAV can go on.
//!
//! `beta / l` and `epsilon / a` do not depend on the UAV: in step 3 only distance and spare
//! energy choose the UAV; in the execution they rank the regions a UAV claims (more
//! degraded and larger first, at equal distance).

use std::cmp::Reverse;

use nalgebra::Vector2;

use super::api::{Planner, PlannerInfo};
use super::context::{Deadline, PlanContext, PlanError, Solution};
use super::insertion::most_circles_at;
use super::order::Total;
use super::polish::polish;
use super::progress::{part, Progress};
use super::route::{GreedyRoute, RoutePlanner};
use crate::kmeans::kmeans;
use crate::model::Point;
use crate::problem::{IndexedStop, Place, Problem};

/// The scheduler's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KcParams {
    /// `alpha`: weight of distance in `K`, per metre.
    pub alpha: f64,
    /// `beta`: weight of `1 / l` (degradation) in `K`, in metres.
    pub beta: f64,
    /// `epsilon`: weight of `1 / a` (circles on offer) in `K`, in metres.
    pub epsilon: f64,
    /// `rho`: weight of the seeding time in the semaphore.
    pub rho: f64,
    /// `r`: restoration rate in circles per second; `None` is one circle per
    /// `seconds_per_circle` of the instance's physics.
    pub restoration_rate: Option<f64>,
    /// Reallocation rounds (steps 3 to 5) at most.
    pub rounds: usize,
}

impl Default for KcParams {
    fn default() -> Self {
        KcParams {
            alpha: 1.0,
            beta: 20.0,
            epsilon: 200.0,
            rho: 1.0,
            restoration_rate: None,
            rounds: 8,
        }
    }
}

fn matching_cost(params: &KcParams, problem: &Problem, at: Point, site: usize) -> f64 {
    let s = &problem.sites[site];
    let region = &problem.instance.regions[site];
    params.alpha * at.distance(s.pos)
        + params.beta / region.degradation.max(1e-6)
        + params.epsilon / (s.circles as f64).max(1.0)
}

fn centroid(problem: &Problem, sites: impl Iterator<Item = usize>) -> Option<Point> {
    let (mut x, mut y, mut n) = (0.0, 0.0, 0usize);
    for s in sites {
        let p = problem.pos(s);
        x += p.x;
        y += p.y;
        n += 1;
    }
    (n > 0).then(|| Point::new(x / n as f64, y / n as f64))
}

/// The `kc` planner: KC around the greedy route planner, then [`polish`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Kc;

/// What the planner is, for the registry.
pub const INFO: PlannerInfo = PlannerInfo {
    name: "kc",
    description: "knowledge-guided scheduler: K-means partition, K(u,v) reallocation, semaphore execution; greedy route planner; circles re-divided by the area allocation",
    needs_model: false,
    searches: false,
};

impl Planner for Kc {
    fn info(&self) -> &'static PlannerInfo {
        &INFO
    }

    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        plan_in_shares(
            problem,
            &GreedyRoute,
            &KcParams::default(),
            ctx.seed,
            GREEDY_ROUTE_SCHEDULE_SHARE,
            ctx.progress,
        )
    }
}

/// Plans the fleet with KC around `route_planner`, then gives the final orders the area
/// allocation ([`polish`]), reporting to `progress`: the schedule (Algorithm 2 as it
/// flies) stands for most of the run, the area allocation for the rest, as suits a route
/// planner that costs more than the area allocation (CHAPBILM, the learned policy); the
/// last report is 1. A route planner's error ends the plan.
pub fn plan(
    problem: &Problem,
    route_planner: &dyn RoutePlanner,
    params: &KcParams,
    seed: u64,
    progress: Progress<'_>,
) -> Result<Solution, PlanError> {
    plan_in_shares(
        problem,
        route_planner,
        params,
        seed,
        SCHEDULE_SHARE,
        progress,
    )
}

/// [`plan`] with the schedule standing for `schedule_share` of `progress`.
fn plan_in_shares(
    problem: &Problem,
    route_planner: &dyn RoutePlanner,
    params: &KcParams,
    seed: u64,
    schedule_share: f64,
    progress: Progress<'_>,
) -> Result<Solution, PlanError> {
    let mut routes = schedule(
        problem,
        route_planner,
        params,
        seed,
        progress.span(0.0, schedule_share),
    )?;
    polish(problem, &mut routes, progress.span(schedule_share, 1.0));
    Ok(routes)
}

/// The share of [`plan`]'s span that the schedule stands for.
const SCHEDULE_SHARE: f64 = 0.9;
/// The same with the greedy route planner, which costs less than the area allocation.
const GREEDY_ROUTE_SCHEDULE_SHARE: f64 = 0.4;
/// The share of [`schedule`]'s span that the baseline and the reallocation
/// rounds stand for; the semaphore-driven execution has the rest.
const PLANNING_SHARE: f64 = 0.95;

/// Where the planning phase `k` of [`schedule`] starts, as a share of the
/// planning: the baseline (`k = 0`) has the first half, each reallocation round half of
/// what is left and the last round all of it. Most runs stop the rounds early, so the
/// early rounds weigh more.
fn phase_start(k: usize, phases: usize) -> f64 {
    if k >= phases {
        1.0
    } else {
        1.0 - 0.5f64.powi(k.min(1100) as i32)
    }
}

/// The schedule of Algorithm 2 as it flies, for planners that finish it their own way,
/// reporting to `progress`: the baseline and the reallocation rounds share most of the span
/// ([`phase_start`]), each UAV's route plan an equal part of its phase
/// ([`RoutePlanner::plan_route`]); a round that ends the reallocation early skips the
/// parts of the rounds not run. The last report is 1.
pub fn schedule(
    problem: &Problem,
    route_planner: &dyn RoutePlanner,
    params: &KcParams,
    seed: u64,
    progress: Progress<'_>,
) -> Result<Solution, PlanError> {
    schedule_within(
        problem,
        route_planner,
        params,
        seed,
        progress,
        Deadline::NONE,
    )
}

/// [`schedule`] that plans no more UAVs' baseline routes (they start empty, and the
/// execution gives them regions) and runs no more reallocation rounds once `deadline` is
/// over: for a search whose time limit includes its start.
pub fn schedule_within(
    problem: &Problem,
    route_planner: &dyn RoutePlanner,
    params: &KcParams,
    seed: u64,
    progress: Progress<'_>,
    deadline: Deadline<'_>,
) -> Result<Solution, PlanError> {
    let m = problem.uavs;
    let eligible: Vec<usize> = (0..problem.sites.len())
        .filter(|&j| problem.sites[j].eligible)
        .collect();
    // Step 1: K-means partition.
    let points: Vec<Vector2<f64>> = eligible
        .iter()
        .map(|&j| {
            let p = problem.pos(j);
            Vector2::new(p.x, p.y)
        })
        .collect();
    let clusters = kmeans(&points, m, seed);
    let mut subsets: Vec<Vec<usize>> = vec![Vec::new(); m];
    for (k, &j) in eligible.iter().enumerate() {
        subsets[clusters[k]].push(j);
    }
    let centres: Vec<Point> = subsets
        .iter()
        .map(|s| centroid(problem, s.iter().copied()).unwrap_or(problem.depot))
        .collect();
    // The planning phases: the baseline, then each round ([`phase_start`]).
    let planning = progress.span(0.0, PLANNING_SHARE);
    let phases = params.rounds + 1;
    let phase = |k: usize| planning.span(phase_start(k, phases), phase_start(k + 1, phases));
    // Step 2: baseline plans.
    let baseline = phase(0);
    let mut routes: Vec<Vec<IndexedStop>> = subsets
        .iter()
        .enumerate()
        .map(|(u, s)| {
            if deadline.is_over() {
                return Ok(Vec::new());
            }
            route_planner.plan_route(
                problem,
                s,
                seed.wrapping_add(u as u64),
                part(baseline, u, m),
            )
        })
        .collect::<Result<_, _>>()?;
    baseline.report(1.0);
    let gain =
        |rs: &[Vec<IndexedStop>]| -> f64 { rs.iter().map(|r| problem.route_objective(r)).sum() };
    for round in 0..params.rounds {
        if deadline.is_over() {
            break;
        }
        // Step 3: tentative reallocation.
        let anchors: Vec<Point> = (0..m)
            .map(|u| {
                centroid(
                    problem,
                    routes[u].iter().map(|&IndexedStop { region: s, .. }| s),
                )
                .unwrap_or(centres[u])
            })
            .collect();
        let spare: Vec<f64> = routes
            .iter()
            .map(|r| problem.energy_j - problem.route_cost(r).energy_j)
            .collect();
        let mut owner = vec![usize::MAX; problem.sites.len()];
        let mut served = vec![false; problem.sites.len()];
        for (u, s) in subsets.iter().enumerate() {
            for &j in s {
                owner[j] = u;
            }
        }
        for r in &routes {
            for &IndexedStop { region: s, .. } in r {
                served[s] = true;
            }
        }
        let f0 = problem.flight_j_per_m(0.0);
        let mut tentative: Vec<Vec<usize>> = vec![Vec::new(); m];
        for &j in &eligible {
            let best = if served[j] {
                (0..m).min_by(|&a, &b| {
                    matching_cost(params, problem, anchors[a], j)
                        .total_cmp(&matching_cost(params, problem, anchors[b], j))
                })
            } else {
                // Only UAVs with energy for a round trip to it and one circle may take it.
                let site = &problem.sites[j];
                (0..m)
                    .filter(|&u| {
                        spare[u]
                            >= 2.0 * anchors[u].distance(site.pos) * f0 + site.least_j_per_circle
                    })
                    .min_by(|&a, &b| {
                        matching_cost(params, problem, anchors[a], j)
                            .total_cmp(&matching_cost(params, problem, anchors[b], j))
                    })
            };
            tentative[best.unwrap_or(owner[j])].push(j);
        }
        // Step 4: candidate plans for the changed subsets.
        let this_round = phase(round + 1);
        let mut candidate = routes.clone();
        let mut changed = false;
        for u in 0..m {
            let mut a = tentative[u].clone();
            let mut b = subsets[u].clone();
            a.sort_unstable();
            b.sort_unstable();
            if a != b {
                changed = true;
                candidate[u] = route_planner.plan_route(
                    problem,
                    &tentative[u],
                    seed.wrapping_add((round * m + u) as u64),
                    part(this_round, u, m),
                )?;
            }
        }
        this_round.report(1.0);
        // Step 5: keep it when the fleet gains (the paper accepts ties too).
        if !changed || gain(&candidate) < gain(&routes) {
            break;
        }
        subsets = tentative;
        routes = candidate;
    }
    planning.report(1.0);
    let flown = execute(problem, params, routes);
    progress.report(1.0);
    Ok(flown)
}

/// The semaphore-driven execution: planned routes flown in semaphore order, and UAVs that
/// finish claim unserved regions by least matching cost while they can return safely.
fn execute(problem: &Problem, params: &KcParams, planned: Vec<Vec<IndexedStop>>) -> Solution {
    let m = planned.len();
    let physics = &problem.instance.physics;
    let rate = params
        .restoration_rate
        .unwrap_or(1.0 / physics.seconds_per_circle.max(1e-9));
    let mut served = vec![false; problem.sites.len()];
    for r in &planned {
        for &IndexedStop { region: s, .. } in r {
            served[s] = true;
        }
    }
    let mut pool: Vec<usize> = (0..problem.sites.len())
        .filter(|&j| problem.sites[j].eligible && !served[j])
        .collect();
    let mut flown: Vec<Vec<IndexedStop>> = vec![Vec::new(); m];
    let mut next = vec![0usize; m];
    let mut clock = vec![0.0f64; m];
    let mut at: Vec<Place> = vec![Place::Depot; m];
    let mut done = vec![false; m];
    let semaphore = |from: Place, stop: IndexedStop| {
        problem.leg_m(from, Place::Site(stop.region)) / physics.speed_mps
            + params.rho * stop.circles as f64 / rate
    };
    loop {
        // The next task of each active UAV: its next planned stop, else the best claim.
        let mut choice: Option<(f64, usize, IndexedStop, bool)> = None;
        for u in 0..m {
            if done[u] {
                continue;
            }
            let task = if next[u] < planned[u].len() {
                Some((planned[u][next[u]], true))
            } else {
                claim(problem, params, &flown[u], problem.at(at[u]), &pool).map(|s| (s, false))
            };
            match task {
                Some((stop, planned_stop)) => {
                    let t = clock[u] + semaphore(at[u], stop);
                    if choice.is_none_or(|c| t < c.0) {
                        choice = Some((t, u, stop, planned_stop));
                    }
                }
                None => done[u] = true,
            }
        }
        let Some((t, u, stop, planned_stop)) = choice else {
            break;
        };
        if planned_stop {
            next[u] += 1;
        } else {
            pool.retain(|&j| j != stop.region);
        }
        flown[u].push(stop);
        clock[u] = t;
        at[u] = Place::Site(stop.region);
        if pool.is_empty() && (0..m).all(|v| next[v] >= planned[v].len()) {
            break;
        }
    }
    flown
}

/// The unserved region of least matching cost that `route` can still take at its end,
/// with the most circles that keep it feasible.
fn claim(
    problem: &Problem,
    params: &KcParams,
    route: &[IndexedStop],
    at: Point,
    pool: &[usize],
) -> Option<IndexedStop> {
    // The pool in order of matching cost (ties in pool order), taken from a heap as far
    // as the first that fits: sorting the whole pool for each claim was most of KC's
    // time on a field of 100,000 regions.
    let mut ranked: std::collections::BinaryHeap<Reverse<(Total, usize)>> = pool
        .iter()
        .enumerate()
        .map(|(i, &j)| Reverse((Total(matching_cost(params, problem, at, j)), i)))
        .collect();
    let mut scratch: Vec<IndexedStop> = route.to_vec();
    while let Some(Reverse((_, i))) = ranked.pop() {
        let j = pool[i];
        scratch.push(IndexedStop::new(j, 1));
        let pos = scratch.len() - 1;
        if let Some((sigma, _)) =
            most_circles_at(problem, &mut scratch, pos, problem.sites[j].circles)
        {
            return Some(IndexedStop::new(j, sigma));
        }
        scratch.pop();
    }
    None
}
