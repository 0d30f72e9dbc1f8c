//! The fleet models' plans: greedy parallel decoding of the fleet model over the core's
//! fleet environment (every agent proposes each step, the model's conflict rule resolves,
//! `sward_core::env::fleet::decide` as in training), under each of the model's symmetric
//! augmentations (CAMP: the square's eight, as its source evaluates; MAPDP: one), the best
//! plan kept ([`plan`], the planners `mapdp` and `camp`). Those plans are the decoding's as
//! they come, no local search or allocation finish, as the baselines of the paper;
//! [`plan_searched`] (`mapdp+ls`) hands one to the local search.

use sward_core::env::fleet::{
    chosen_one_hot, decide_nodes, pick_levels, stack, AgentDecision, FleetEnv, Move, NodeDecision,
};
use sward_core::env::EnvConfig;
use sward_core::planner::kc_ls::best_of_restarts;
use sward_core::planner::local_search;
use sward_core::planner::{PlanContext, PlanError, Progress, Solution};
use sward_core::Problem;

use crate::fleet_runtime::FleetPolicy;
use crate::runtime::PolicyError;
use crate::sampling::argmax;

/// Plans `problem` with `policy`: greedy decoding under each augmentation, the best kept
/// (ties to the lower augmentation). Progress is the share of regions settled.
pub fn plan(
    policy: &FleetPolicy,
    problem: &Problem,
    progress: Progress<'_>,
) -> Result<Solution, PolicyError> {
    plan_timed(policy, problem, progress, &|| 0.0).map(|(solution, _)| solution)
}

/// Where a decoding's time went, by the clock [`plan_timed`] was given (milliseconds).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    pub encoder_ms: f64,
    pub observations_ms: f64,
    pub decoder_steps_ms: f64,
    pub levels_steps_ms: f64,
    /// The decisions and the environment's steps.
    pub environment_ms: f64,
    pub steps: usize,
}

/// [`plan`], timing its phases on `now_ms` (a millisecond clock the caller owns: this
/// crate reads none, as it runs in the browser too).
pub fn plan_timed(
    policy: &FleetPolicy,
    problem: &Problem,
    progress: Progress<'_>,
    now_ms: &dyn Fn() -> f64,
) -> Result<(Solution, PhaseTimes), PolicyError> {
    let mut times = PhaseTimes::default();
    let mut lap = {
        let mut last = now_ms();
        move || {
            let now = now_ms();
            let spent = now - last;
            last = now;
            spent
        }
    };
    let model = policy.model();
    let config = EnvConfig {
        amount_levels: policy.levels(),
        ..EnvConfig::default()
    };
    let m = problem.uavs;
    if m == 0 || problem.sites.is_empty() {
        progress.report(1.0);
        return Ok((vec![Vec::new(); m], times));
    }
    let mut envs: Vec<FleetEnv> = (0..model.augmentations.max(1))
        .map(|s| {
            let mut env = FleetEnv::new(problem, config);
            env.set_symmetry(s);
            env
        })
        .collect();
    let (b, n) = (envs.len(), envs[0].nodes());
    // The first observation feeds both the encoder and the first step.
    let mut observed = Some(stack(
        &envs.iter().map(FleetEnv::observe).collect::<Vec<_>>(),
    ));
    let static_features = observed.as_ref().map_or(&[][..], |s| &s.static_features);
    times.observations_ms += lap();
    let encoded = policy.encode(b, m, n, static_features)?;
    times.encoder_ms += lap();
    let mut session = policy.session()?;
    let levels = policy.levels();
    // Each step at least one agent lands or claims a region (`fleet`'s module doc).
    let most_steps = n + m;
    for step in 0..most_steps {
        if envs.iter().all(FleetEnv::is_done) {
            break;
        }
        let s = observed
            .take()
            .unwrap_or_else(|| stack(&envs.iter().map(FleetEnv::observe).collect::<Vec<_>>()));
        times.observations_ms += lap();
        let out = session.step(&encoded, &s.dynamic, &s.context, &s.last, &s.mask)?;
        times.decoder_steps_ms += lap();
        // The nodes first, every augmentation's; then their levels, in one levels step.
        let nodes: Vec<Vec<NodeDecision>> = envs
            .iter()
            .enumerate()
            .map(|(e, env)| {
                if env.is_done() {
                    return Vec::new();
                }
                let rows = e * m * n..(e + 1) * m * n;
                decide_nodes(
                    model.conflicts,
                    &out.node_log_probs[rows.clone()],
                    &s.mask[rows],
                    m,
                    &mut argmax,
                )
            })
            .collect();
        // A finished augmentation's rows stay zero: its agents go nowhere.
        let chosen: Vec<f32> = nodes
            .iter()
            .flat_map(|agents| {
                if agents.is_empty() {
                    vec![0.0; m * n]
                } else {
                    chosen_one_hot(agents, n)
                }
            })
            .collect();
        times.environment_ms += lap();
        let level_rows = session.levels(&encoded, &out, &chosen)?;
        times.levels_steps_ms += lap();
        for (e, (env, agents)) in envs.iter_mut().zip(nodes).enumerate() {
            if env.is_done() {
                continue;
            }
            let rows = &level_rows[e * m * levels..(e + 1) * m * levels];
            let decisions = pick_levels(agents, rows, levels, &mut argmax);
            let moves: Vec<Move> = decisions.iter().map(AgentDecision::to_move).collect();
            env.step(&moves).map_err(|e| {
                PolicyError::Run(format!("the fleet environment refused a step: {e:?}"))
            })?;
        }
        times.environment_ms += lap();
        times.steps += 1;
        progress.report((step + 1) as f64 / most_steps as f64);
    }
    progress.report(1.0);
    let best = envs
        .iter()
        .enumerate()
        .max_by(|a, b| {
            a.1.collected()
                .total_cmp(&b.1.collected())
                .then(b.0.cmp(&a.0))
        })
        .map(|(_, env)| env.solution())
        .unwrap_or_default();
    Ok((best, times))
}

/// The share of each searched restart that the fleet model's decoding stands for in the
/// progress reports; the local search has the rest.
const DECODE_SHARE: f64 = 0.2;

/// `policy`'s plan as the start of the iterated local search of `kc+ls` (in place of
/// KC's schedule), best of the budget's restarts, for planner `name` (`mapdp+ls`).
pub fn plan_searched(
    policy: &FleetPolicy,
    name: &'static str,
    problem: &Problem,
    ctx: &PlanContext<'_>,
) -> Result<Solution, PlanError> {
    // The decoding is greedy, so one start serves every restart; each restart's
    // search draws its own seed.
    let start = plan(policy, problem, ctx.progress.span(0.0, DECODE_SHARE))
        .map_err(|e| PlanError::model(name, e))?;
    let searched = ctx.with_progress(ctx.progress.span(DECODE_SHARE, 1.0));
    best_of_restarts(problem, &searched, |ctx| {
        Ok(local_search::improve(problem, start.clone(), ctx))
    })
}
