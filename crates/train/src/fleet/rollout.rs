//! Episodes of a fleet network over a batch of the core's fleet environments
//! (`sward_core::env::fleet`): each step every agent proposes a node (greedily or by
//! sampling), the model's conflict rule resolves the proposals, each agent that moves to
//! a region picks its amount level, and the log-probabilities of what was chosen are
//! kept per step (for A2C's per-step advantages) and per episode.

use burn::tensor::{Bool, Device, Int, Tensor, TensorData};
use sward_core::env::fleet::{decide, stack, AgentDecision, ConflictRule, FleetEnv, Move};
use sward_core::env::{DYNAMIC_FEATURES, STATIC_FEATURES};
use sward_core::rng::SeededRng;
use sward_policy::fleet_contract::{FLEET_CONTEXT_FEATURES, MASKED_LOGIT};
use sward_policy::sampling::{argmax, sample};

use super::model::FleetNet;

/// How agents choose.
#[derive(Debug)]
pub enum Decode<'a> {
    Greedy,
    Sample(&'a mut SeededRng),
}

impl Decode<'_> {
    fn pick(&mut self, log_probs: &[f32], allowed: &[bool]) -> usize {
        match self {
            Decode::Greedy => argmax(log_probs, allowed),
            Decode::Sample(rng) => sample(log_probs, allowed, rng),
        }
    }
}

/// What a batch of episodes gave.
#[derive(Debug)]
pub struct FleetEpisodes {
    /// `[B]`: the log-probability of every choice of the episode.
    pub log_prob: Tensor<1>,
    /// Per step, `[B]`: that step's log-probability (all agents).
    pub step_log_probs: Vec<Tensor<1>>,
    /// Per step, `[B, M, 9]`: the agents' contexts (the critic's input).
    pub step_contexts: Vec<Tensor<3>>,
    /// Per step, `[B]`: the objective gained.
    pub step_rewards: Vec<Vec<f32>>,
    /// `[B, d]`: the graph embeddings.
    pub graph: Tensor<2>,
}

fn tensor<const D: usize>(data: Vec<f32>, dims: [usize; D], device: &Device) -> Tensor<D> {
    Tensor::from_data(TensorData::new(data, dims), device)
}

fn to_vec<const D: usize>(t: &Tensor<D>) -> Vec<f32> {
    t.clone()
        .into_data()
        .try_to_vec::<f32>()
        .unwrap_or_default()
}

/// Runs every episode of `envs` (all with the same agents and nodes) to its end.
pub fn run<N: FleetNet>(
    net: &N,
    envs: &mut [FleetEnv],
    mut decode: Decode,
    device: &Device,
) -> FleetEpisodes {
    let b = envs.len();
    let (m, n) = (envs[0].uavs(), envs[0].nodes());
    let levels = net.shape().levels;
    let rule = net.model().conflicts;
    // The first observation feeds both the encoder and the first step.
    let first = stack(&envs.iter().map(FleetEnv::observe).collect::<Vec<_>>());
    let keys = net.encode(
        tensor(
            first.static_features.clone(),
            [b, n, STATIC_FEATURES],
            device,
        ),
        m,
    );
    let mut observed = Some(first);
    let mut episodes = FleetEpisodes {
        log_prob: Tensor::zeros([b], device),
        step_log_probs: Vec::new(),
        step_contexts: Vec::new(),
        step_rewards: Vec::new(),
        graph: keys.graph.clone(),
    };
    while !envs.iter().all(FleetEnv::is_done) {
        let s = observed
            .take()
            .unwrap_or_else(|| stack(&envs.iter().map(FleetEnv::observe).collect::<Vec<_>>()));
        let context = tensor(s.context, [b, m, FLEET_CONTEXT_FEATURES], device);
        let out = net.step(
            &keys,
            tensor(s.dynamic, [b, m, n, DYNAMIC_FEATURES], device),
            context.clone(),
            tensor(s.last, [b, m, n], device),
            Tensor::<3, Bool>::from_data(TensorData::new(s.mask.clone(), [b, m, n]), device),
        );
        let node_lp = to_vec(&out.node_log_probs);
        let level_lp = to_vec(&out.level_log_probs);
        // Per agent: the node whose log-probability counts, the mask it was chosen from,
        // whether it counts, and the level chosen where it moves to a region.
        let mut chosen = vec![0i64; b * m];
        let mut chosen_from = s.mask.clone();
        let mut counts = vec![0f32; b * m];
        let mut level_of = vec![0i64; b * m];
        let mut level_counts = vec![0f32; b * m];
        let mut rewards = vec![0f32; b];
        for (e, env) in envs.iter_mut().enumerate() {
            if env.is_done() {
                continue;
            }
            let rows = e * m * n..(e + 1) * m * n;
            let levels_at = e * m * n * levels..(e + 1) * m * n * levels;
            let decisions = decide(
                rule,
                &node_lp[rows.clone()],
                &level_lp[levels_at],
                &s.mask[rows],
                m,
                levels,
                &mut |row, allowed| decode.pick(row, allowed),
            );
            for (u, d) in decisions.iter().enumerate() {
                let a = e * m + u;
                if let Some(p) = d.proposal {
                    counts[a] = 1.0;
                    // CAMP's loss takes the pre-conflict choice; a re-chosen node counts
                    // under the mask it was chosen from.
                    chosen[a] = match (rule, d.resolved.node) {
                        (ConflictRule::Rechoose, Some(node)) => node as i64,
                        _ => p as i64,
                    };
                    if let Some(from) = &d.resolved.rechosen_from {
                        chosen_from[a * n..(a + 1) * n].copy_from_slice(from);
                    }
                }
                if let Some(level) = d.level {
                    level_of[a] = level as i64;
                    level_counts[a] = 1.0;
                }
            }
            let moves: Vec<Move> = decisions.iter().map(AgentDecision::to_move).collect();
            // The moves were resolved against this very observation's masks.
            rewards[e] = env.step(&moves).map_or(0.0, |r| r as f32);
        }
        // log pi = log_softmax over the mask chosen from (equal to the step's own
        // log-probabilities where that is the original mask).
        let from = Tensor::<3, Bool>::from_data(TensorData::new(chosen_from, [b, m, n]), device);
        let renormalized = burn::tensor::activation::log_softmax(
            out.node_log_probs.mask_fill(from.bool_not(), MASKED_LOGIT),
            2,
        );
        let node_index = Tensor::<3, Int>::from_data(TensorData::new(chosen, [b, m, 1]), device);
        let node_term = renormalized
            .gather(2, node_index.clone())
            .squeeze_dim::<2>(2);
        let level_rows = out
            .level_log_probs
            .gather(
                2,
                node_index.unsqueeze_dim::<4>(3).expand([b, m, 1, levels]),
            )
            .squeeze_dim::<3>(2);
        let level_term = level_rows
            .gather(
                2,
                Tensor::<3, Int>::from_data(TensorData::new(level_of, [b, m, 1]), device),
            )
            .squeeze_dim::<2>(2);
        let step_lp = (node_term * tensor(counts, [b, m], device)
            + level_term * tensor(level_counts, [b, m], device))
        .sum_dim(1)
        .squeeze_dim::<1>(1);
        episodes.log_prob = episodes.log_prob + step_lp.clone();
        episodes.step_log_probs.push(step_lp);
        episodes.step_contexts.push(context);
        episodes.step_rewards.push(rewards);
    }
    episodes
}
