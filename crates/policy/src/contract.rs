//! The I/O contract of the policy's ONNX graphs: names, shapes (with the symbolic
//! dimensions `B`, batch, and `N`, nodes), element types, the opset, and the computation
//! each graph performs, written down once. The exporter, the trainer's network and the
//! runtime all read these constants, so they cannot disagree; a policy trained elsewhere
//! (e.g. PyTorch) can be dropped in if it follows them.
//!
//! # The policy
//!
//! Two graphs: the **encoder**, run once per episode, and the **decoder step**, run once
//! per decision. The autoregressive loop, the sampling and the environment (masking,
//! transitions) are Rust (`sward_core::env`, `crate::decode`).
//!
//! **Observation.** Node 0 is "go home" (the landing site), nodes `1..=n` the candidate
//! regions, `N = n + 1`. The features are `sward_core::env::Observation`'s, unchanged: of
//! each node row's [`NODE_FEATURES`] values the first [`STATIC_FEATURES`] are static
//! (`x`, `y` over the observation scale, degradation, circles over 35) and go to the
//! encoder; the last [`DYNAMIC_FEATURES`] (remaining share, visited flag, feasible share,
//! distance from the UAV over the scale) go to the decoder step each decision, with the
//! [`CONTEXT_FEATURES`] context (energy left, payload left, UAV x and y, landing x and y,
//! step share). The mask is the environment's node mask (node 0 always allowed while the
//! episode runs). A batch holds episodes of one size and no padding: the encoder has no
//! mask, so a padded node would take part in its attention and its mean (the trainer
//! batches instances of one region count; inference batches copies of one episode).
//! Head `i` of the attention is channels `i d/h .. (i + 1) d/h`, heads concatenated in
//! order (PyTorch's and burn's convention).
//!
//! **Encoder** (`d` the width, `h` heads, `L` layers, `F` the feed-forward width):
//! ```text
//! x = S W_embed + b_embed                                  S: [B, N, 4] -> [B, N, d]
//! for each layer l:
//!   a = MHA_l(x)                 h heads of width d/h, softmax(Q K^T / sqrt(d/h)) V,
//!                                Q = x Wq, K = x Wk, V = x Wv (no bias), out = heads Wo + bo
//!   x = BN1_l(x + a)             batch norm per channel, folded for inference: x * s + t
//!   x = BN2_l(x + relu(x W1 + b1) W2 + b2)
//! embeddings = x                                            [B, N, d]
//! graph_embedding = mean over the N nodes of x              [B, d]
//! ```
//! **Decoder step** (`K` amount levels, `A` the amount head's hidden width):
//! ```text
//! inputs: embeddings [B,N,d], dynamic [B,N,4], context [B,7], last [B,N] (one-hot of the
//!         node the UAV is at, node 0 at the start), hidden [B,d] (graph_embedding at
//!         the start), mask [B,N]
//! x      = last·embeddings + context W_ctx + b_ctx                        [B, d]
//! hidden_next = GRU cell(x, hidden), PyTorch's gate order and equations:
//!   r = σ(x W_ir + b_ir + h W_hr + b_hr),  z = σ(x W_iz + b_iz + h W_hz + b_hz)
//!   n = tanh(x W_in + b_in + r ⊙ (h W_hn + b_hn)),  h' = (1 − z) ⊙ n + z ⊙ h
//! G      = embeddings + dynamic W_dyn + b_dyn                              [B, N, d]
//! glimpse: q = h' W_gq; per head, a = softmax(masked(q_h · (G W_gk)_h / sqrt(d/h)));
//!          g = concat_h(Σ_j a_j (G W_gv)_hj) W_go                           [B, d]
//! pointer: u_j = C tanh((g W_pq) · (G_j W_pk) / sqrt(d)); masked u_j = MASKED_LOGIT
//! node_log_probs  = log_softmax_j(u)                                       [B, N]
//! level_log_probs = log_softmax_k(relu(g W_ag + G_j W_an + b_a) W_ao + b_ao)  [B, N, K]
//! ```
//! "masked" sets the logits of nodes whose mask is false to [`MASKED_LOGIT`]. Level `k`
//! of node `j` seeds `ceil((k + 1) / K · sigma_max(j))` circles (`sward_core::env`).
//! Matrices multiply from the right (`x W`, `W` of shape `[in, out]`), as ONNX `MatMul`.

/// ONNX opset the graphs use (the default domain).
pub const OPSET: i64 = 17;
/// ONNX IR version of the files.
pub const IR_VERSION: i64 = 8;

pub use sward_core::env::{CONTEXT_FEATURES, DYNAMIC_FEATURES, NODE_FEATURES, STATIC_FEATURES};

/// The tanh clipping `C` of the pointer (the paper's zeta, 10).
pub const CLIP: f32 = 10.0;
/// The logit given to masked nodes.
pub const MASKED_LOGIT: f32 = -1e9;

/// The file names of the policy's two graphs, in its folder
/// (`crate::learned::LearnedModel::folder`): encoder, decoder step.
pub const FILES: [&str; 2] = ["encoder.onnx", "decoder.onnx"];

/// The encoder graph's names.
pub mod encoder {
    /// Input `static_features`: f32 `[B, N, STATIC_FEATURES]`.
    pub const STATIC: &str = "static_features";
    /// Output `embeddings`: f32 `[B, N, d]`.
    pub const EMBEDDINGS: &str = "embeddings";
    /// Output `graph_embedding`: f32 `[B, d]`.
    pub const GRAPH_EMBEDDING: &str = "graph_embedding";
}

/// The decoder-step graph's names.
pub mod decoder {
    /// Input `embeddings`: f32 `[B, N, d]`, the encoder's output.
    pub const EMBEDDINGS: &str = "embeddings";
    /// Input `dynamic_features`: f32 `[B, N, DYNAMIC_FEATURES]`.
    pub const DYNAMIC: &str = "dynamic_features";
    /// Input `context`: f32 `[B, CONTEXT_FEATURES]`.
    pub const CONTEXT: &str = "context";
    /// Input `last`: f32 `[B, N]`, one-hot of the node the UAV is at.
    pub const LAST: &str = "last";
    /// Input `hidden`: f32 `[B, d]`, the GRU state.
    pub const HIDDEN: &str = "hidden";
    /// Input `mask`: bool `[B, N]`, true where the node may be chosen.
    pub const MASK: &str = "mask";
    /// Output `node_log_probs`: f32 `[B, N]`.
    pub const NODE_LOG_PROBS: &str = "node_log_probs";
    /// Output `level_log_probs`: f32 `[B, N, K]`.
    pub const LEVEL_LOG_PROBS: &str = "level_log_probs";
    /// Output `hidden_next`: f32 `[B, d]`.
    pub const HIDDEN_NEXT: &str = "hidden_next";
    /// The inputs in order.
    pub const INPUTS: [&str; 6] = [EMBEDDINGS, DYNAMIC, CONTEXT, LAST, HIDDEN, MASK];
    /// The outputs in order.
    pub const OUTPUTS: [&str; 3] = [NODE_LOG_PROBS, LEVEL_LOG_PROBS, HIDDEN_NEXT];
}

/// The sizes of a policy network.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape {
    /// Embedding width `d`.
    pub width: usize,
    /// Attention heads `h` (divides `d`).
    pub heads: usize,
    /// Encoder layers `L`.
    pub layers: usize,
    /// Feed-forward width `F`.
    pub feed_forward: usize,
    /// The amount head's hidden width `A`.
    pub amount_hidden: usize,
    /// Amount levels `K`.
    pub levels: usize,
}

impl Default for Shape {
    fn default() -> Self {
        Shape {
            width: 64,
            heads: 4,
            layers: 2,
            feed_forward: 128,
            amount_hidden: 64,
            levels: sward_core::env::DEFAULT_AMOUNT_LEVELS,
        }
    }
}

/// Initializer names of the weights, shared by the trainer's export and any checker.
/// Shapes: `d` = width, `F` = feed-forward, `A` = amount hidden, `K` = levels.
pub mod weights {
    /// `[STATIC_FEATURES, d]`, `[d]`.
    pub const EMBED_W: &str = "embed.weight";
    pub const EMBED_B: &str = "embed.bias";
    /// Per encoder layer `l`: `layers.{l}.{name}` for these names. `wq`, `wk`, `wv`, `wo`
    /// `[d, d]`; `bo` `[d]`; `bn1.scale`, `bn1.shift`, `bn2.scale`, `bn2.shift` `[d]`;
    /// `ff1.weight` `[d, F]`, `ff1.bias` `[F]`, `ff2.weight` `[F, d]`, `ff2.bias` `[d]`.
    pub const LAYER: [&str; 13] = [
        "wq",
        "wk",
        "wv",
        "wo",
        "bo",
        "bn1.scale",
        "bn1.shift",
        "ff1.weight",
        "ff1.bias",
        "ff2.weight",
        "ff2.bias",
        "bn2.scale",
        "bn2.shift",
    ];
    /// The name of weight `name` of encoder layer `l`.
    pub fn layer(l: usize, name: &str) -> String {
        format!("layers.{l}.{name}")
    }
    /// `[CONTEXT_FEATURES, d]`, `[d]`.
    pub const CONTEXT_W: &str = "context.weight";
    pub const CONTEXT_B: &str = "context.bias";
    /// GRU input and hidden matrices `[d, d]` and biases `[d]`, gates r, z, n.
    pub const GRU_W_I: [&str; 3] = ["gru.w_ir", "gru.w_iz", "gru.w_in"];
    pub const GRU_W_H: [&str; 3] = ["gru.w_hr", "gru.w_hz", "gru.w_hn"];
    pub const GRU_B_I: [&str; 3] = ["gru.b_ir", "gru.b_iz", "gru.b_in"];
    pub const GRU_B_H: [&str; 3] = ["gru.b_hr", "gru.b_hz", "gru.b_hn"];
    /// `[DYNAMIC_FEATURES, d]`, `[d]`.
    pub const DYNAMIC_W: &str = "dynamic.weight";
    pub const DYNAMIC_B: &str = "dynamic.bias";
    /// Glimpse projections `[d, d]`.
    pub const GLIMPSE_Q: &str = "glimpse.wq";
    pub const GLIMPSE_K: &str = "glimpse.wk";
    pub const GLIMPSE_V: &str = "glimpse.wv";
    pub const GLIMPSE_O: &str = "glimpse.wo";
    /// Pointer projections `[d, d]`.
    pub const POINTER_Q: &str = "pointer.wq";
    pub const POINTER_K: &str = "pointer.wk";
    /// Amount head: `[d, A]`, `[d, A]`, `[A]`, `[A, K]`, `[K]`.
    pub const AMOUNT_G: &str = "amount.w_glimpse";
    pub const AMOUNT_N: &str = "amount.w_node";
    pub const AMOUNT_B: &str = "amount.bias";
    pub const AMOUNT_O: &str = "amount.w_out";
    pub const AMOUNT_OB: &str = "amount.bias_out";
}
