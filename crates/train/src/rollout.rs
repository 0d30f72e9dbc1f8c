//! Episodes of the burn network over a batch of environments (`sward_core::env`): the
//! observations become tensors, the network picks a node and a level per decision
//! (greedily, by sampling, or as a teacher's demonstration dictates), and the episode's
//! log-probability and return come back. The same loop serves imitation, actor-critic
//! training and validation.

use burn::tensor::{Bool, Device, Int, Tensor, TensorData};
use sward_core::env::batch::BatchEnv;
use sward_core::env::{
    dynamic_columns, static_columns, Action, CONTEXT_FEATURES, DYNAMIC_FEATURES, STATIC_FEATURES,
};
use sward_core::rng::SeededRng;
use sward_policy::sampling::{argmax, sample};

use crate::model::PolicyNet;

/// How actions are chosen.
#[derive(Debug)]
pub enum Decode<'a> {
    /// The most probable node, then the most probable level.
    Greedy,
    /// Sampled from the policy.
    Sample(&'a mut SeededRng),
    /// A demonstration per episode (actions in order; "go home" once they run out).
    Teacher(&'a [Vec<Action>]),
}

/// What a batch of episodes gave.
#[derive(Debug)]
pub struct Episodes {
    /// `[B]`: the sum over decisions of the log-probability of the actions taken.
    pub log_prob: Tensor<1>,
    /// `[B]`: decisions taken per episode.
    pub decisions: Vec<usize>,
    /// `[B, d]`: the graph embeddings (the critic's input).
    pub graph: Tensor<2>,
    /// `[B, CONTEXT_FEATURES]`: the first context (the critic's other input).
    pub first_context: Tensor<2>,
}

fn float2(data: Vec<f32>, dims: [usize; 2], device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(data, dims), device)
}

fn float3(data: Vec<f32>, dims: [usize; 3], device: &Device) -> Tensor<3> {
    Tensor::from_data(TensorData::new(data, dims), device)
}

/// Runs every episode of `envs` (all of one size) to its end.
pub fn run(net: &PolicyNet, envs: &mut BatchEnv, mut decode: Decode, device: &Device) -> Episodes {
    let b = envs.len();
    let obs = envs.observe();
    let n = obs.nodes;
    let levels = net.shape().levels;
    let static_features = float3(
        static_columns(&obs.node_features),
        [b, n, STATIC_FEATURES],
        device,
    );
    let (embeddings, graph) = net.encode(static_features);
    let first_context = float2(obs.context.clone(), [b, CONTEXT_FEATURES], device);
    let mut hidden = graph.clone();
    let mut at = vec![0usize; b];
    let mut log_prob: Tensor<1> = Tensor::zeros([b], device);
    let mut decisions = vec![0usize; b];
    for t in 0..=n {
        if envs.all_done() {
            break;
        }
        let obs = if t == 0 { obs.clone() } else { envs.observe() };
        let active: Vec<bool> = envs.envs().iter().map(|e| !e.is_done()).collect();
        let mut mask = obs.mask.clone();
        for (row, &a) in active.iter().enumerate() {
            if !a {
                mask[row * n] = true; // a finished episode idles on "go home"
            }
        }
        let last: Vec<f32> = (0..b * n)
            .map(|i| if at[i / n] == i % n { 1.0 } else { 0.0 })
            .collect();
        let out = net.step(
            embeddings.clone(),
            float3(
                dynamic_columns(&obs.node_features),
                [b, n, DYNAMIC_FEATURES],
                device,
            ),
            float2(obs.context.clone(), [b, CONTEXT_FEATURES], device),
            float2(last, [b, n], device),
            hidden,
            Tensor::<2, Bool>::from_data(TensorData::new(mask.clone(), [b, n]), device),
        );
        let actions: Vec<Action> = match &mut decode {
            Decode::Teacher(demos) => (0..b)
                .map(|row| {
                    demos[row]
                        .get(decisions[row])
                        .copied()
                        .unwrap_or(Action { node: 0, level: 0 })
                })
                .collect(),
            Decode::Greedy | Decode::Sample(_) => {
                let node_lp = out
                    .node_log_probs
                    .clone()
                    .into_data()
                    .try_to_vec::<f32>()
                    .unwrap_or_default();
                let level_lp = out
                    .level_log_probs
                    .clone()
                    .into_data()
                    .try_to_vec::<f32>()
                    .unwrap_or_default();
                (0..b)
                    .map(|row| {
                        let nodes = &node_lp[row * n..(row + 1) * n];
                        let allowed = &mask[row * n..(row + 1) * n];
                        let node = match &mut decode {
                            Decode::Sample(rng) => sample(nodes, allowed, rng),
                            _ => argmax(nodes, allowed),
                        };
                        let at = (row * n + node) * levels;
                        let lv = &level_lp[at..at + levels];
                        let any = vec![true; levels];
                        let level = match &mut decode {
                            Decode::Sample(rng) => sample(lv, &any, rng),
                            _ => argmax(lv, &any),
                        };
                        Action { node, level }
                    })
                    .collect()
            }
        };
        // Log-probability of the actions taken, counted where the episode still runs;
        // the level counts only where a region was chosen.
        let nodes: Vec<i64> = actions.iter().map(|a| a.node as i64).collect();
        let lvls: Vec<i64> = actions.iter().map(|a| a.level as i64).collect();
        let node_index = Tensor::<2, Int>::from_data(TensorData::new(nodes, [b, 1]), device);
        let node_term = out
            .node_log_probs
            .gather(1, node_index.clone())
            .squeeze_dim::<1>(1);
        let level_rows = out
            .level_log_probs
            .gather(1, node_index.unsqueeze_dim::<3>(2).expand([b, 1, levels]))
            .squeeze_dim::<2>(1);
        let level_term = level_rows
            .gather(
                1,
                Tensor::<2, Int>::from_data(TensorData::new(lvls, [b, 1]), device),
            )
            .squeeze_dim::<1>(1);
        let node_weight: Vec<f32> = active.iter().map(|&a| f32::from(u8::from(a))).collect();
        let level_weight: Vec<f32> = active
            .iter()
            .zip(&actions)
            .map(|(&a, act)| f32::from(u8::from(a && act.node != 0)))
            .collect();
        log_prob = log_prob
            + node_term * Tensor::from_data(TensorData::new(node_weight, [b]), device)
            + level_term * Tensor::from_data(TensorData::new(level_weight, [b]), device);
        for (row, a) in active.iter().enumerate() {
            if *a {
                decisions[row] += 1;
                at[row] = actions[row].node;
            }
        }
        hidden = out.hidden;
        // Masked actions cannot come from the policy (their probability is ~0) and
        // demonstrations are replayed from the same states; should one be refused all
        // the same, that episode goes home.
        let refused: Vec<usize> = envs
            .step(&actions)
            .iter()
            .enumerate()
            .filter(|(row, r)| active[*row] && r.is_err())
            .map(|(row, _)| row)
            .collect();
        for row in refused {
            let _ = envs.envs_mut()[row].step(Action { node: 0, level: 0 });
        }
    }
    Episodes {
        log_prob,
        decisions,
        graph,
        first_context,
    }
}
