//! The I/O contract of the fleet-level learned planners, MAPDP and CAMP (`docs/BASELINES.md`):
//! three ONNX graphs per model, an encoder run once per episode, a decoder step run once
//! per fleet decision, in which every UAV (agent) scores every node at once (parallel
//! decoding), and a levels step after the decision, which scores the amount levels at
//! the node each agent goes to. Names, shapes with the symbolic `B` (batch), `M` (agents) and `N` (nodes),
//! and the math, written down once for the trainer's network, the exporter and the
//! runtime.
//!
//! **Observation** (`sward_core::env::fleet`): node 0 is the landing site ("go home"),
//! nodes `1..=n` the regions. Static node features `[B, N, 4]` (x, y over the scale,
//! degradation, circles over 35); per agent the dynamic node features `[B, M, N, 4]`
//! (remaining share, taken flag, feasible share for this UAV, distance from this UAV),
//! the context `[B, M, 9]` (energy left, payload left, own x and y, landing x and y, step
//! share, landed flag, the fleet's share of the prize collected), `last` `[B, M, N]` (one-hot
//! of the node the agent is at, node 0 before its first region) and the mask `[B, M, N]`
//! (all false for an agent that has landed).
//!
//! **The shared decoder head** (both models; `q` is the model's agent query `[B, M, d]`):
//! ```text
//! K_g = glimpse_keys + dyn D_gk,  V_g = glimpse_values + dyn D_gv,
//! K_p = pointer_keys + dyn D_pk,  A_n = amount_keys + dyn D_a            [B, M, N, ·]
//!   (the encoder's keys [B, N, ·] broadcast over the agents)
//! glimpse: per head i, a = softmax(masked((q W_gq)_i · (K_g)_i / sqrt(d/h)));
//!          g = concat_i(Σ_j a_j (V_g)_ij) W_go                               [B, M, d]
//! pointer: u_j = C tanh((g W_pq) · (K_p)_j / sqrt(d)); masked u_j = MASKED_LOGIT
//! node_log_probs  = log_softmax_j(u)                                        [B, M, N]
//! amount_query    = g W_ag + b_a                                            [B, M, A]
//! ```
//! then, once the decision has picked node `j` for each agent (`chosen`, one-hot
//! `[B, M, N]`, all zero for an agent that waits, lands or has landed), the levels step:
//! ```text
//! level_log_probs = log_softmax_k(relu(amount_query + (A_n)_j) W_ao + b_ao)  [B, M, K]
//! ```
//! which is the amount head of the trainer (`[B, M, N, K]`, every node) at the chosen
//! node only: a step's work no longer grows with `N x A x K` for the levels that are
//! never read.
//! The keys are the rl4co attention model's "precomputed" keys: the encoder projects the
//! node embeddings once (`glimpse_keys = E W_gk`, `glimpse_values = E W_gv`,
//! `pointer_keys = E W_pk`, `amount_keys = E W_an`), and each step adds the agent's own
//! dynamic features, projected by `D_*` (`[4, ·]`), so a step costs `O(B M N d)`.
//!
//! **MAPDP** ([`MAPDP`], `crate::learned::mapdp`): encoder
//! ```text
//! h = S W_e + b_e                                                     [B, N, d]
//! x_0 = h_0 W_land + b_land;  x_j = h_j W_pair + h_0 W_pair_land + b_pair  (j ≥ 1)
//!   (the paired context embedding: every region paired with the landing site)
//! L layers as the BFPRL policy's encoder (attention, batch norm, feed-forward, batch norm)
//! ```
//! query: `q = cur W_cur + ctx W_own + mean_M(ctx W_fleet) + b_q`, with `cur = last · E`
//! (the communication embedding: the fleet's pooled state beside the agent's own).
//!
//! **CAMP** ([`CAMP`], `crate::learned::camp`): encoder over `M` agent tokens and `N` node tokens, pre-norm with
//! RMS normalization (gain only, `eps` [`RMS_EPS`]):
//! ```text
//! a = agent_codes W_ag + b_ag  [B, M, d];   h = S W_e  [B, N, d]
//! per layer l, for both streams s in (a, h):  t = [a; h] (tokens, M + N)
//!   s = s + MHA_l(RMS_l1(s) as queries over RMS_l1(t)) ;  s = s + FF_l(RMS_l2(s))
//! agent_embeddings = RMS_out(a);  node_embeddings = RMS_out(h)
//! ```
//! (without agent profiles every agent's view of the nodes is the same, so CAMP's
//! per-agent views and its bipartite agent-node passes are one attention over all tokens);
//! query: `q0 = cur W_cur + agent_embeddings W_agent + ctx W_own + b_q`, then the
//! communication layer across the `M` agents: `q1 = q0 + MHA_c(RMS_c1(q0))`,
//! `q = q1 + FF_c(RMS_c2(q1))`.
//!
//! MHA without a mask; `Wq, Wk, Wv` `[d, d]` without bias, `Wo` `[d, d]` with bias `bo`;
//! FF `relu(x W1 + b1) W2 + b2`. `RMS(x) = x / sqrt(mean_channels(x²) + eps) * gain`.

pub use crate::contract::{Shape, CLIP, MASKED_LOGIT};
use sward_core::env::fleet::ConflictRule;
pub use sward_core::env::fleet::FLEET_CONTEXT_FEATURES;
pub use sward_core::env::{DYNAMIC_FEATURES, STATIC_FEATURES};

/// The `eps` of RMS normalization.
pub const RMS_EPS: f32 = 1e-6;

/// A fleet model's identity: its name, where its files live and how it decodes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FleetModel {
    /// The planner's and the model's name (`mapdp`, `camp`).
    pub name: &'static str,
    /// How conflicts between agents are resolved, in training and inference alike.
    pub conflicts: ConflictRule,
    /// Symmetric augmentations decoded greedily at inference; the best plan is kept.
    pub augmentations: usize,
    /// Whether the encoder takes `agent_codes` and gives `agent_embeddings`.
    pub agent_tokens: bool,
}

pub use crate::learned::camp::FLEET as CAMP;
pub use crate::learned::mapdp::FLEET as MAPDP;

/// The sinusoidal code of agent `k` (CAMP's agent position code), width `d`: channel `2i`
/// is `sin(k / 10000^(2i/d))`, channel `2i + 1` its cosine.
pub fn agent_code(k: usize, d: usize) -> Vec<f32> {
    (0..d)
        .map(|c| {
            let i = (c / 2) as f64;
            let angle = k as f64 / libm::pow(10_000.0, 2.0 * i / d as f64);
            (if c % 2 == 0 {
                libm::sin(angle)
            } else {
                libm::cos(angle)
            }) as f32
        })
        .collect()
}

/// `agent_codes` for a batch: `[B, M, d]`, row-major.
pub fn agent_codes(batch: usize, agents: usize, d: usize) -> Vec<f32> {
    let one: Vec<f32> = (0..agents).flat_map(|k| agent_code(k, d)).collect();
    (0..batch).flat_map(|_| one.iter().copied()).collect()
}

/// The file names of a fleet model's three graphs, in its folder
/// (`crate::learned::LearnedModel::folder`): encoder, decoder step, levels step.
pub const FILES: [&str; 3] = ["encoder.onnx", "decoder.onnx", "levels.onnx"];

/// The encoder graph's names.
pub mod encoder {
    /// Input `static_features`: f32 `[B, N, STATIC_FEATURES]`.
    pub const STATIC: &str = "static_features";
    /// Input `agent_codes`: f32 `[B, M, d]` (CAMP only, [`super::agent_codes`]).
    pub const AGENT_CODES: &str = "agent_codes";
    /// Output `node_embeddings`: f32 `[B, N, d]`.
    pub const NODE_EMBEDDINGS: &str = "node_embeddings";
    /// Output `glimpse_keys`, `glimpse_values`, `pointer_keys`: f32 `[B, N, d]`.
    pub const GLIMPSE_KEYS: &str = "glimpse_keys";
    pub const GLIMPSE_VALUES: &str = "glimpse_values";
    pub const POINTER_KEYS: &str = "pointer_keys";
    /// Output `amount_keys`: f32 `[B, N, A]`.
    pub const AMOUNT_KEYS: &str = "amount_keys";
    /// Output `agent_embeddings`: f32 `[B, M, d]` (CAMP only).
    pub const AGENT_EMBEDDINGS: &str = "agent_embeddings";
    /// The outputs every fleet encoder gives, in order (CAMP appends `agent_embeddings`).
    pub const OUTPUTS: [&str; 5] = [
        NODE_EMBEDDINGS,
        GLIMPSE_KEYS,
        GLIMPSE_VALUES,
        POINTER_KEYS,
        AMOUNT_KEYS,
    ];
}

/// The decoder-step graph's names. Its inputs are the encoder's outputs under the same
/// names, then these.
pub mod decoder {
    /// Input `dynamic_features`: f32 `[B, M, N, DYNAMIC_FEATURES]`.
    pub const DYNAMIC: &str = "dynamic_features";
    /// Input `context`: f32 `[B, M, FLEET_CONTEXT_FEATURES]`.
    pub const CONTEXT: &str = "context";
    /// Input `last`: f32 `[B, M, N]`.
    pub const LAST: &str = "last";
    /// Input `mask`: bool `[B, M, N]`.
    pub const MASK: &str = "mask";
    /// The per-step inputs, after the encoder's outputs.
    pub const STEP_INPUTS: [&str; 4] = [DYNAMIC, CONTEXT, LAST, MASK];
    /// Output `node_log_probs`: f32 `[B, M, N]`.
    pub const NODE_LOG_PROBS: &str = "node_log_probs";
    /// Output `amount_query`: f32 `[B, M, A]`, the levels step's input.
    pub const AMOUNT_QUERY: &str = "amount_query";
    pub const OUTPUTS: [&str; 2] = [NODE_LOG_PROBS, AMOUNT_QUERY];
}

/// The levels-step graph's names: its inputs are the decoder step's `amount_query`, the
/// encoder's `amount_keys`, the step's `dynamic_features`, then `chosen`.
pub mod levels {
    /// Input `chosen`: f32 `[B, M, N]`, one-hot of the node each agent goes to.
    pub const CHOSEN: &str = "chosen";
    /// The inputs, in order.
    pub const INPUTS: [&str; 4] = [
        super::decoder::AMOUNT_QUERY,
        super::encoder::AMOUNT_KEYS,
        super::decoder::DYNAMIC,
        CHOSEN,
    ];
    /// Output `level_log_probs`: f32 `[B, M, K]`, at the chosen node.
    pub const LEVEL_LOG_PROBS: &str = "level_log_probs";
    pub const OUTPUTS: [&str; 1] = [LEVEL_LOG_PROBS];
}

impl FleetModel {
    /// The encoder's inputs, in order.
    pub fn encoder_inputs(&self) -> Vec<&'static str> {
        let mut v = vec![encoder::STATIC];
        if self.agent_tokens {
            v.push(encoder::AGENT_CODES);
        }
        v
    }

    /// The encoder's outputs, in order: the decoder step's first inputs.
    pub fn encoder_outputs(&self) -> Vec<&'static str> {
        let mut v = encoder::OUTPUTS.to_vec();
        if self.agent_tokens {
            v.push(encoder::AGENT_EMBEDDINGS);
        }
        v
    }

    /// The decoder step's inputs, in order.
    pub fn decoder_inputs(&self) -> Vec<&'static str> {
        let mut v = self.encoder_outputs();
        v.extend(decoder::STEP_INPUTS);
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Agent codes differ between agents and lie in [-1, 1]; agent 0 is (0, 1, 0, 1, ...).
    #[test]
    fn agent_codes_tell_agents_apart() {
        let d = 16;
        assert_eq!(agent_code(0, 4), vec![0.0, 1.0, 0.0, 1.0]);
        let codes: Vec<Vec<f32>> = (0..8).map(|k| agent_code(k, d)).collect();
        for (i, a) in codes.iter().enumerate() {
            assert!(a.iter().all(|v| v.abs() <= 1.0));
            assert!(codes[..i].iter().all(|b| b != a));
        }
        assert_eq!(agent_codes(2, 3, d).len(), 2 * 3 * d);
    }
}
