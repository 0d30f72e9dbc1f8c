//! Decoding the learned policy over `sward_core::env`: the autoregressive loop, greedy
//! and best-of-K sampling (one greedy episode and `K` sampled ones, batched over one
//! encoder run, each finished like the greedy route planner's route, the best kept), as a
//! [`RoutePlanner`]; the ways a learned planner plans (`crate::learned::Method`): the
//! policy plans the fleet one UAV after another (`bfprl`), inside the KC scheduler
//! (`kc-bfprl-raw`), then with local search (`kc-bfprl`), and a fleet model's plans
//! (`crate::fleet_decode`); and [`registry`], the core's planners with every learned one.

use sward_core::env::{dynamic_columns, static_columns, Action, EnvConfig, SingleUavEnv};
use sward_core::planner::allocation::{allocate, Search};
use sward_core::planner::kc::{self, KcParams};
use sward_core::planner::local_search;
use sward_core::planner::route::{improve_route, RoutePlanner};
use sward_core::planner::{
    PlanContext, PlanError, Planner, PlannerInfo, Progress, Registry, Solution,
};
use sward_core::problem::{IndexedStop, Problem};
use sward_core::rng::SeededRng;

use crate::fleet_decode;
use crate::learned::{self, LearnedPlanner, Method};
use crate::models::Models;
use crate::runtime::{Policy, PolicyError};
use crate::sampling::{argmax, sample};

/// The learned single-UAV planner.
#[derive(Debug, Clone, Copy)]
pub struct PolicyRoute<'m> {
    pub policy: &'m Policy,
    /// Sampled episodes besides the greedy one (0: greedy decoding only).
    pub samples: usize,
}

impl<'m> PolicyRoute<'m> {
    pub fn new(policy: &'m Policy, samples: usize) -> Self {
        PolicyRoute { policy, samples }
    }

    /// The best route of the greedy and sampled episodes over `sites`, each finished by
    /// [`improve_route`], circles re-divided for the best one's order by the area
    /// allocation; reporting to `progress` after each decoding step (the decoding stands
    /// for most of the span, the finish of the episodes for the rest) and 1 when done.
    pub fn try_plan(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PolicyError> {
        let candidates: Vec<usize> = sites
            .iter()
            .copied()
            .filter(|&s| problem.sites[s].eligible && problem.sites[s].circles > 0)
            .collect();
        if candidates.is_empty() {
            progress.report(1.0);
            return Ok(Vec::new());
        }
        let config = EnvConfig {
            amount_levels: self.policy.levels(),
            ..EnvConfig::default()
        };
        let b = 1 + self.samples;
        let mut envs: Vec<SingleUavEnv> = (0..b)
            .map(|_| SingleUavEnv::new(problem, &candidates, config))
            .collect();
        let n = candidates.len() + 1;
        let first = envs[0].observe();
        let encoded = self
            .policy
            .encode(1, n, &static_columns(&first.nodes))?
            .tiled(b)?;
        let mut session = self.policy.session()?;
        let mut hidden = encoded.graph_embedding.clone();
        let mut at = vec![0usize; b];
        let mut rng = SeededRng::new(seed ^ 0xbf_9e1);
        let levels = self.policy.levels();
        let decoding = progress.span(0.0, DECODING_SHARE);
        for step in 0..n {
            if envs.iter().all(SingleUavEnv::is_done) {
                break;
            }
            let mut dynamic = Vec::with_capacity(b * n * sward_core::env::DYNAMIC_FEATURES);
            let mut context = Vec::with_capacity(b * 7);
            let mut mask = Vec::with_capacity(b * n);
            for env in &envs {
                let o = env.observe();
                dynamic.extend(dynamic_columns(&o.nodes));
                context.extend_from_slice(&o.context);
                let done = env.is_done();
                mask.extend(
                    o.mask
                        .iter()
                        .enumerate()
                        .map(|(j, &m)| m || (done && j == 0)),
                );
            }
            let last: Vec<f32> = (0..b * n)
                .map(|i| f32::from(u8::from(at[i / n] == i % n)))
                .collect();
            let out = session.step(&encoded, &dynamic, &context, &last, &hidden, &mask)?;
            for (row, env) in envs.iter_mut().enumerate() {
                if env.is_done() {
                    continue;
                }
                let nodes = &out.node_log_probs[row * n..(row + 1) * n];
                let allowed = &mask[row * n..(row + 1) * n];
                let node = if row == 0 {
                    argmax(nodes, allowed)
                } else {
                    sample(nodes, allowed, &mut rng)
                };
                let from = (row * n + node) * levels;
                let lv = &out.level_log_probs[from..from + levels];
                let all = vec![true; levels];
                let level = if row == 0 {
                    argmax(lv, &all)
                } else {
                    sample(lv, &all, &mut rng)
                };
                if env.step(Action { node, level }).is_err() {
                    // Only a masked node can be refused; the policy never picks one, but
                    // should it, the episode ends there.
                    let _ = env.step(Action { node: 0, level: 0 });
                }
                at[row] = node;
            }
            hidden = out.hidden;
            decoding.report((step + 1) as f64 / n as f64);
        }
        decoding.report(1.0);
        // Each episode gets the greedy route planner's own finish (2-opt, or-opt, circle
        // growth, insertion of what the shorter order frees), so that the comparison with
        // it is of constructions alone; then the best one's circles are re-divided.
        let best = envs
            .iter()
            .map(|e| improve_route(problem, e.route().to_vec(), &candidates))
            .max_by(|a, b| {
                let (oa, ob) = (problem.route_objective(a), problem.route_objective(b));
                oa.total_cmp(&ob).then_with(|| {
                    problem
                        .route_cost(b)
                        .energy_j
                        .total_cmp(&problem.route_cost(a).energy_j)
                })
            })
            .unwrap_or_default();
        let order: Vec<usize> = best.iter().map(|s| s.region).collect();
        let polished = allocate(problem, &order, &best, Search::POLISH);
        progress.report(1.0);
        Ok(
            if polished.objective > problem.route_objective(&best)
                && problem.route_feasible(&polished.stops)
            {
                polished.stops
            } else {
                best
            },
        )
    }
}

/// The share of [`PolicyRoute::try_plan`]'s span that the decoding steps
/// stand for; finishing the episodes has the rest.
const DECODING_SHARE: f64 = 0.9;

impl RoutePlanner for PolicyRoute<'_> {
    fn name(&self) -> &'static str {
        "bfprl"
    }

    /// [`PolicyRoute::try_plan`]; a policy that fails to run (it was checked when loaded,
    /// so this means a bug) is the plan's error, never an empty route planned around.
    fn plan_route(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PlanError> {
        let candidates = sites
            .iter()
            .filter(|&&s| problem.sites[s].eligible && problem.sites[s].circles > 0)
            .count();
        if candidates > MAX_ROUTE_REGIONS {
            return Err(PlanError::PartTooLarge {
                planner: self.name(),
                regions: candidates,
                most: MAX_ROUTE_REGIONS,
            });
        }
        self.try_plan(problem, sites, seed, progress)
            .map_err(|e| PlanError::model(self.name(), e))
    }
}

/// The most candidate regions the single-UAV policy routes at once (each UAV's part in
/// KC, every open region in `bfprl`): its encoder attends over every pair of them, and
/// `sward scale` measured 3.1 GB for parts of about 1,250 regions (`kc-bfprl` at 10,000
/// regions, 8 UAVs).
pub const MAX_ROUTE_REGIONS: usize = 1_500;

/// The share of `kc-bfprl`'s progress that its KC schedule stands for; the local search
/// has the rest.
const KC_SHARE: f64 = 0.5;

/// Each UAV in turn plans over the regions still open, an equal part of the progress
/// each (`bfprl`).
fn plan_each_uav(
    route: &PolicyRoute<'_>,
    problem: &Problem,
    ctx: &PlanContext<'_>,
) -> Result<Solution, PlanError> {
    let mut open: Vec<usize> = (0..problem.sites.len())
        .filter(|&s| problem.sites[s].eligible)
        .collect();
    let m = problem.uavs;
    let mut routes = Vec::with_capacity(m);
    for u in 0..m {
        let r = route.plan_route(
            problem,
            &open,
            ctx.seed.wrapping_add(u as u64),
            ctx.progress
                .span(u as f64 / m as f64, (u + 1) as f64 / m as f64),
        )?;
        open.retain(|s| !r.iter().any(|stop| stop.region == *s));
        routes.push(r);
    }
    ctx.progress.report(1.0);
    Ok(routes)
}

/// The policy inside KC (`kc-bfprl-raw`), then, if `searched`, the local search
/// (`kc-bfprl`: half the progress each).
fn plan_in_kc(
    in_kc: &PolicyRoute<'_>,
    searched: bool,
    problem: &Problem,
    ctx: &PlanContext<'_>,
) -> Result<Solution, PlanError> {
    if !searched {
        return kc::plan(problem, in_kc, &KcParams::default(), ctx.seed, ctx.progress);
    }
    let scheduled = kc::plan(
        problem,
        in_kc,
        &KcParams::default(),
        ctx.seed,
        ctx.progress.span(0.0, KC_SHARE),
    )?;
    Ok(local_search::improve(
        problem,
        scheduled,
        &ctx.with_progress(ctx.progress.span(KC_SHARE, 1.0)),
    ))
}

/// The most regions a fleet model (MAPDP, CAMP) plans: its encoder attends over every
/// pair of regions, so its memory grows with their square (CAMP asked 12.8 GB at
/// 10,000 regions and 1.28 TB at 100,000); at this size it stays near half a gigabyte.
pub const MAX_FLEET_REGIONS: usize = 2_000;

/// A learned planner runs as its [`Method`] says, with its model from
/// [`PlanContext::models`] ([`Models`]).
impl Planner for LearnedPlanner {
    fn info(&self) -> &'static PlannerInfo {
        self.info
    }

    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError> {
        let name = self.info.name;
        let fleet = matches!(self.method, Method::Fleet | Method::FleetSearched);
        if fleet && problem.sites.len() > MAX_FLEET_REGIONS {
            return Err(PlanError::TooLarge {
                planner: name,
                regions: problem.sites.len(),
                most: MAX_FLEET_REGIONS,
            });
        }
        let models = ctx.model::<Models>(name)?;
        match self.method {
            Method::RouteEachUav { samples } => plan_each_uav(
                &PolicyRoute::new(models.route(name)?, samples),
                problem,
                ctx,
            ),
            Method::RouteInKc { samples, searched } => plan_in_kc(
                &PolicyRoute::new(models.route(name)?, samples),
                searched,
                problem,
                ctx,
            ),
            Method::Fleet => fleet_decode::plan(models.fleet(name)?, problem, ctx.progress)
                .map_err(|e| PlanError::model(name, e)),
            Method::FleetSearched => {
                fleet_decode::plan_searched(models.fleet(name)?, name, problem, ctx)
            }
        }
    }
}

/// Every planner this build runs: the core's, then the learned ones (which need their
/// models in [`PlanContext::models`] as [`Models`]), as `planners::catalog` lists them.
pub fn registry() -> Registry {
    learned::planners().fold(Registry::core(), |registry, planner| registry.with(planner))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_registry_runs_what_the_catalog_lists() {
        let run: Vec<_> = registry().infos().collect();
        assert_eq!(run, crate::planners::catalog());
    }

    #[test]
    fn a_learned_planner_without_its_policy_is_a_typed_error() {
        let instance = sward_core::Scenario {
            uavs: 1,
            regions: 5,
        }
        .generate(Some(10), 1);
        let problem = Problem::new(&instance);
        for name in crate::planners::learned().map(|i| i.name) {
            let err = registry()
                .solve(name, &problem, &PlanContext::default())
                .expect_err("no policy");
            assert!(
                matches!(err, PlanError::NeedsModel { planner } if planner == name),
                "{err}"
            );
        }
    }
}
