//! The pointer head as an ONNX graph (contract: `sward_policy::contract::pointer`), and
//! its reference computation in plain Rust, against which the exported graph is checked.

use sward_policy::contract::pointer::{CLIP, KEYS, LOG_PROBS, MASK, MASKED_LOGIT, QUERY, W_Q};
use tract_onnx::pb;

use super::onnx::{f32_tensor, i64_tensor, int_attribute, model_bytes, node, value_info, DataType};

/// The pointer head's ONNX bytes for a query projection `w_q` (`[d x d]`, row-major).
pub fn export(w_q: &[f32], d: usize) -> Vec<u8> {
    assert_eq!(w_q.len(), d * d, "W_q must be d x d");
    let width = d.to_string();
    let graph = pb::GraphProto {
        name: "sward-pointer-head".to_string(),
        node: vec![
            node("MatMul", &[QUERY, W_Q], &["q"], vec![]),
            node("Unsqueeze", &["q", "last_axis"], &["q_col"], vec![]),
            node("MatMul", &[KEYS, "q_col"], &["dots_col"], vec![]),
            node("Squeeze", &["dots_col", "last_axis"], &["dots"], vec![]),
            node("Mul", &["dots", "inv_sqrt_d"], &["scaled"], vec![]),
            node("Tanh", &["scaled"], &["squashed"], vec![]),
            node("Mul", &["squashed", "clip"], &["logits"], vec![]),
            node(
                "Where",
                &[MASK, "logits", "masked_logit"],
                &["allowed"],
                vec![],
            ),
            node(
                "LogSoftmax",
                &["allowed"],
                &[LOG_PROBS],
                vec![int_attribute("axis", -1)],
            ),
        ],
        initializer: vec![
            f32_tensor(W_Q, &[d, d], w_q),
            i64_tensor("last_axis", &[1], &[-1]),
            f32_tensor("inv_sqrt_d", &[], &[1.0 / (d as f32).sqrt()]),
            f32_tensor("clip", &[], &[CLIP]),
            f32_tensor("masked_logit", &[], &[MASKED_LOGIT]),
        ],
        input: vec![
            value_info(QUERY, DataType::Float, &["B", &width]),
            value_info(KEYS, DataType::Float, &["B", "N", &width]),
            value_info(MASK, DataType::Bool, &["B", "N"]),
        ],
        output: vec![value_info(LOG_PROBS, DataType::Float, &["B", "N"])],
        ..Default::default()
    };
    model_bytes(graph)
}

/// The same computation in plain Rust (f64 inside), row-major like the graph.
pub fn reference(
    w_q: &[f32],
    d: usize,
    batch: usize,
    nodes: usize,
    query: &[f32],
    keys: &[f32],
    mask: &[bool],
) -> Vec<f32> {
    let mut out = Vec::with_capacity(batch * nodes);
    for b in 0..batch {
        let q: Vec<f64> = (0..d)
            .map(|j| {
                (0..d)
                    .map(|k| query[b * d + k] as f64 * w_q[k * d + j] as f64)
                    .sum()
            })
            .collect();
        let logits: Vec<f64> = (0..nodes)
            .map(|n| {
                if mask[b * nodes + n] {
                    let dot: f64 = (0..d)
                        .map(|k| keys[(b * nodes + n) * d + k] as f64 * q[k])
                        .sum();
                    (dot / (d as f64).sqrt()).tanh() * CLIP as f64
                } else {
                    MASKED_LOGIT as f64
                }
            })
            .collect();
        let max = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lse = max + logits.iter().map(|l| (l - max).exp()).sum::<f64>().ln();
        out.extend(logits.iter().map(|l| (l - lse) as f32));
    }
    out
}
