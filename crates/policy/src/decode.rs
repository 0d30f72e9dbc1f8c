//! Decoding the learned policy over `sward_core::env`: the autoregressive loop, greedy
//! and best-of-K sampling (one greedy episode and `K` sampled ones, batched over one
//! encoder run, each finished like the greedy route planner's route, the best kept), as a
//! [`RoutePlanner`]; and the planners built on it, `bfprl` (the policy
//! plans the fleet one UAV after another) and `kc-bfprl` (the policy inside the KC
//! scheduler, then local search).

use sward_core::env::{dynamic_columns, static_columns, Action, EnvConfig, SingleUavEnv};
use sward_core::planner::allocation::{allocate, Search};
use sward_core::planner::kc::{self, KcParams};
use sward_core::planner::local_search::{self, Budget};
use sward_core::planner::progress::Progress;
use sward_core::planner::route::{improve_route, RoutePlanner};
use sward_core::planner::{self, PlanOptions, Solution};
use sward_core::problem::{IndexedStop, Problem};
use sward_core::rng::SeededRng;

pub use crate::planners::{all_planner_names, is_learned, LEARNED_PLANNERS};
use crate::runtime::{Policy, PolicyError};

/// Sampled episodes per route besides the greedy one, when the policy plans the fleet on
/// its own (`bfprl`).
pub const DEFAULT_SAMPLES: usize = 7;
/// Sampled episodes per route inside KC, which replans each UAV several times while it
/// reallocates regions: fewer samples keep `kc-bfprl` within its time target. On U8-R160
/// (18 instances, one thread) 1 sample against 2 took 246 to 250 ms against 278 ms on
/// average, at most 297 to 304 ms against 370 ms, for 0.05 % less objective (0.03 % on
/// the full grid); 0 samples lose more (0.11 % on the grid) and were no faster at worst.
/// (Measured before or-opt costed its moves incrementally, which took about 45 ms off the
/// mean: `docs/BENCHMARKS.md` has today's times.)
pub const KC_SAMPLES: usize = 1;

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
    /// allocation.
    pub fn try_plan(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
    ) -> Result<Vec<IndexedStop>, PolicyError> {
        self.try_plan_with_progress(problem, sites, seed, Progress::NONE)
    }

    /// [`PolicyRoute::try_plan`], reporting to `progress` after each decoding step (the
    /// decoding stands for most of the span, the finish of the episodes for the rest) and
    /// 1 when done.
    pub fn try_plan_with_progress(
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
        let order: Vec<usize> = best.iter().map(|s| s.0).collect();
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

/// The share of [`PolicyRoute::try_plan_with_progress`]'s span that the decoding steps
/// stand for; finishing the episodes has the rest.
const DECODING_SHARE: f64 = 0.9;

impl RoutePlanner for PolicyRoute<'_> {
    fn name(&self) -> &'static str {
        "bfprl"
    }

    /// [`PolicyRoute::try_plan`]; a policy that fails to run (it was checked when loaded,
    /// so this means a bug) plans nothing rather than panic.
    fn plan_route(&self, problem: &Problem, sites: &[usize], seed: u64) -> Vec<IndexedStop> {
        self.try_plan(problem, sites, seed).unwrap_or_default()
    }

    /// [`PolicyRoute::try_plan_with_progress`], as [`RoutePlanner::plan_route`] is
    /// [`PolicyRoute::try_plan`]; the last report is 1.
    fn plan_route_with_progress(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        progress: Progress<'_>,
    ) -> Vec<IndexedStop> {
        let route = self
            .try_plan_with_progress(problem, sites, seed, progress)
            .unwrap_or_default();
        progress.report(1.0);
        route
    }
}

/// The most probable allowed entry.
pub fn argmax(log_probs: &[f32], allowed: &[bool]) -> usize {
    log_probs
        .iter()
        .zip(allowed)
        .enumerate()
        .filter(|(_, (_, &a))| a)
        .max_by(|a, b| a.1 .0.total_cmp(b.1 .0))
        .map_or(0, |(i, _)| i)
}

/// A draw among the allowed entries, in proportion to their probabilities.
pub fn sample(log_probs: &[f32], allowed: &[bool], rng: &mut SeededRng) -> usize {
    let weights: Vec<f64> = log_probs
        .iter()
        .zip(allowed)
        .map(|(&lp, &a)| if a { (lp as f64).exp() } else { 0.0 })
        .collect();
    let total: f64 = weights.iter().sum();
    if total <= 0.0 || !total.is_finite() {
        return argmax(log_probs, allowed);
    }
    let mut u = rng.unit() * total;
    for (i, w) in weights.iter().enumerate() {
        u -= w;
        if u <= 0.0 && *w > 0.0 {
            return i;
        }
    }
    argmax(log_probs, allowed)
}

/// Runs a learned planner with `policy`; `None` when `name` is not one.
pub fn solve(
    name: &str,
    problem: &Problem,
    policy: &Policy,
    seed: u64,
    budget: Budget,
) -> Option<Solution> {
    solve_with_progress(name, problem, policy, seed, budget, Progress::NONE)
}

/// The share of `kc-bfprl`'s progress that its KC schedule stands for; the local search
/// has the rest.
const KC_SHARE: f64 = 0.5;

/// [`solve`], reporting to `progress` how far along it is (`bfprl`: an equal part per UAV;
/// `kc-bfprl`: the KC schedule, then the local search); the last report of a run is 1.
/// The solution is [`solve`]'s.
pub fn solve_with_progress(
    name: &str,
    problem: &Problem,
    policy: &Policy,
    seed: u64,
    budget: Budget,
    progress: Progress<'_>,
) -> Option<Solution> {
    let route = PolicyRoute::new(policy, DEFAULT_SAMPLES);
    let in_kc = PolicyRoute::new(policy, KC_SAMPLES);
    match name {
        "bfprl" => {
            let mut open: Vec<usize> = (0..problem.sites.len())
                .filter(|&s| problem.sites[s].eligible)
                .collect();
            let m = problem.uavs;
            let mut routes = Vec::with_capacity(m);
            for u in 0..m {
                let r = route.plan_route_with_progress(
                    problem,
                    &open,
                    seed.wrapping_add(u as u64),
                    progress.span(u as f64 / m as f64, (u + 1) as f64 / m as f64),
                );
                open.retain(|s| !r.iter().any(|stop| stop.0 == *s));
                routes.push(r);
            }
            progress.report(1.0);
            Some(routes)
        }
        "kc-bfprl-raw" => Some(kc::plan_with_progress(
            problem,
            &in_kc,
            &KcParams::default(),
            seed,
            progress,
        )),
        "kc-bfprl" => {
            let scheduled = kc::plan_with_progress(
                problem,
                &in_kc,
                &KcParams::default(),
                seed,
                progress.span(0.0, KC_SHARE),
            );
            Some(local_search::improve_with_progress(
                problem,
                scheduled,
                budget,
                seed,
                progress.span(KC_SHARE, 1.0),
            ))
        }
        _ => None,
    }
}

/// Runs any planner by name: the core's, or a learned one with `policy`. A learned
/// planner without a policy, or an unknown name, is a one-line error.
pub fn solve_any(
    name: &str,
    problem: &Problem,
    options: PlanOptions,
    policy: Option<&Policy>,
) -> Result<Solution, String> {
    solve_any_with_progress(name, problem, options, policy, Progress::NONE)
}

/// [`solve_any`], reporting to `progress` how far along the planner is, a share of the
/// whole run in [0, 1] (the last report of a run is 1; an error reports nothing). The
/// solution is [`solve_any`]'s.
pub fn solve_any_with_progress(
    name: &str,
    problem: &Problem,
    options: PlanOptions,
    policy: Option<&Policy>,
    progress: Progress<'_>,
) -> Result<Solution, String> {
    if is_learned(name) {
        let policy = policy.ok_or_else(|| {
            format!("planner {name} needs the learned policy, and none is loaded")
        })?;
        return solve_with_progress(
            name,
            problem,
            policy,
            options.seed,
            options.budget,
            progress,
        )
        .ok_or_else(|| format!("unknown planner {name:?}"));
    }
    planner::solve_with_progress(name, problem, options, progress)
        .map_err(|_| format!("unknown planner {name:?}; known: {}", all_planner_names()))
}
