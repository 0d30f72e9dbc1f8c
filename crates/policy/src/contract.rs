//! The I/O contract of the policy's ONNX graphs: names, shapes (with the symbolic
//! dimensions `B`, batch, and `N`, nodes), element types and the opset. Exporter and
//! runtime both read these constants, so they cannot disagree; a policy trained elsewhere
//! can be dropped in if it follows them.

/// ONNX opset the graphs use (the default domain).
pub const OPSET: i64 = 17;
/// ONNX IR version of the files.
pub const IR_VERSION: i64 = 8;

/// The pointer head: `log_probs = log_softmax(where(mask, C tanh(q . k / sqrt(d)), -1e9))`
/// with `q = query W_q`.
pub mod pointer {
    /// Input `query`: f32 `[B, d]`, the decoder's context vector.
    pub const QUERY: &str = "query";
    /// Input `keys`: f32 `[B, N, d]`, the projected node embeddings.
    pub const KEYS: &str = "keys";
    /// Input `mask`: bool `[B, N]`, true where the node may be chosen.
    pub const MASK: &str = "mask";
    /// Output `log_probs`: f32 `[B, N]`, masked nodes at about -1e9 before normalization.
    pub const LOG_PROBS: &str = "log_probs";
    /// Initializer `W_q`: f32 `[d, d]`.
    pub const W_Q: &str = "W_q";
    /// The tanh clipping `C` (the paper's zeta, 10).
    pub const CLIP: f32 = 10.0;
    /// The logit given to masked nodes.
    pub const MASKED_LOGIT: f32 = -1e9;
}
