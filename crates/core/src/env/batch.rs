//! The environment batched for training: episodes stepped together, observations packed
//! into padded row-major arrays (`[batch x nodes x features]`), padding masked out.

use super::{
    Action, Observation, SingleUavEnv, StepError, StepOutcome, CONTEXT_FEATURES, NODE_FEATURES,
};

/// Observations of a batch, padded to the largest episode.
#[derive(Debug, Clone, PartialEq)]
pub struct BatchObservation {
    pub batch: usize,
    /// Nodes per row after padding (the largest `n + 1`).
    pub nodes: usize,
    /// `[batch x nodes x NODE_FEATURES]`, zeros where padded.
    pub node_features: Vec<f32>,
    /// `[batch x CONTEXT_FEATURES]`.
    pub context: Vec<f32>,
    /// `[batch x nodes]`, false where padded or not allowed.
    pub mask: Vec<bool>,
}

/// Many episodes at once.
#[derive(Debug, Clone)]
pub struct BatchEnv<'p> {
    envs: Vec<SingleUavEnv<'p>>,
}

impl<'p> BatchEnv<'p> {
    pub fn new(envs: Vec<SingleUavEnv<'p>>) -> Self {
        BatchEnv { envs }
    }

    pub fn envs(&self) -> &[SingleUavEnv<'p>] {
        &self.envs
    }

    pub fn envs_mut(&mut self) -> &mut [SingleUavEnv<'p>] {
        &mut self.envs
    }

    pub fn len(&self) -> usize {
        self.envs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.envs.is_empty()
    }

    pub fn all_done(&self) -> bool {
        self.envs.iter().all(SingleUavEnv::is_done)
    }

    pub fn reset(&mut self) {
        self.envs.iter_mut().for_each(SingleUavEnv::reset);
    }

    /// Packs every episode's observation.
    pub fn observe(&self) -> BatchObservation {
        let observations: Vec<Observation> = self.envs.iter().map(SingleUavEnv::observe).collect();
        let nodes = observations.iter().map(|o| o.mask.len()).max().unwrap_or(1);
        let batch = observations.len();
        let mut node_features = vec![0.0f32; batch * nodes * NODE_FEATURES];
        let mut context = Vec::with_capacity(batch * CONTEXT_FEATURES);
        let mut mask = vec![false; batch * nodes];
        for (b, o) in observations.iter().enumerate() {
            let row = b * nodes * NODE_FEATURES;
            node_features[row..row + o.nodes.len()].copy_from_slice(&o.nodes);
            context.extend_from_slice(&o.context);
            mask[b * nodes..b * nodes + o.mask.len()].copy_from_slice(&o.mask);
        }
        BatchObservation {
            batch,
            nodes,
            node_features,
            context,
            mask,
        }
    }

    /// Steps every episode; a finished episode ignores its action (reward 0).
    pub fn step(&mut self, actions: &[Action]) -> Vec<Result<StepOutcome, StepError>> {
        self.envs
            .iter_mut()
            .zip(actions)
            .map(|(env, &a)| {
                if env.is_done() {
                    Ok(StepOutcome {
                        reward: 0.0,
                        circles: 0,
                        done: true,
                    })
                } else {
                    env.step(a)
                }
            })
            .collect()
    }

    /// Each episode's return.
    pub fn returns(&self) -> Vec<f64> {
        self.envs.iter().map(SingleUavEnv::episode_return).collect()
    }
}
