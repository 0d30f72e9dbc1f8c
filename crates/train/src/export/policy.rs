//! The policy's two ONNX graphs, the encoder and the decoder step, built from a set of
//! [`Weights`] exactly as `sward_policy::contract` writes them down.

use std::collections::BTreeMap;

use sward_policy::contract::{
    decoder, encoder, weights as names, Shape, CLIP, CONTEXT_FEATURES, DYNAMIC_FEATURES,
    MASKED_LOGIT, STATIC_FEATURES,
};
use tract_onnx::pb;

use super::onnx::{f32_tensor, int_attribute, ints_attribute, model_bytes, value_info};
use super::onnx::{DataType, GraphBuilder};

/// A policy network's weights by initializer name: `name -> (dims, row-major data)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights {
    pub shape: Shape,
    pub tensors: BTreeMap<String, (Vec<usize>, Vec<f32>)>,
}

/// The encoder's initializers with their dims, in the contract's order.
fn encoder_expected(shape: Shape) -> Vec<(String, Vec<usize>)> {
    let Shape {
        width: d,
        layers,
        feed_forward: f,
        ..
    } = shape;
    let mut out = vec![
        (names::EMBED_W.to_string(), vec![STATIC_FEATURES, d]),
        (names::EMBED_B.to_string(), vec![d]),
    ];
    for l in 0..layers {
        for name in names::LAYER {
            // The dims as `weights::LAYER` documents them; the rest are per-channel `[d]`.
            let dims = match name {
                "wq" | "wk" | "wv" | "wo" => vec![d, d],
                "ff1.weight" => vec![d, f],
                "ff1.bias" => vec![f],
                "ff2.weight" => vec![f, d],
                _ => vec![d],
            };
            out.push((names::layer(l, name), dims));
        }
    }
    out
}

/// The decoder step's initializers with their dims, in the contract's order.
fn decoder_expected(shape: Shape) -> Vec<(String, Vec<usize>)> {
    let Shape {
        width: d,
        amount_hidden: a,
        levels: k,
        ..
    } = shape;
    let mut out = vec![
        (names::CONTEXT_W, vec![CONTEXT_FEATURES, d]),
        (names::CONTEXT_B, vec![d]),
    ];
    out.extend(names::GRU_W_I.iter().map(|&n| (n, vec![d, d])));
    out.extend(names::GRU_W_H.iter().map(|&n| (n, vec![d, d])));
    out.extend(names::GRU_B_I.iter().map(|&n| (n, vec![d])));
    out.extend(names::GRU_B_H.iter().map(|&n| (n, vec![d])));
    out.extend([
        (names::DYNAMIC_W, vec![DYNAMIC_FEATURES, d]),
        (names::DYNAMIC_B, vec![d]),
        (names::GLIMPSE_Q, vec![d, d]),
        (names::GLIMPSE_K, vec![d, d]),
        (names::GLIMPSE_V, vec![d, d]),
        (names::GLIMPSE_O, vec![d, d]),
        (names::POINTER_Q, vec![d, d]),
        (names::POINTER_K, vec![d, d]),
        (names::AMOUNT_G, vec![d, a]),
        (names::AMOUNT_N, vec![d, a]),
        (names::AMOUNT_B, vec![a]),
        (names::AMOUNT_O, vec![a, k]),
        (names::AMOUNT_OB, vec![k]),
    ]);
    out.into_iter().map(|(n, d)| (n.to_string(), d)).collect()
}

impl Weights {
    /// Every initializer of the contract with its dims: the encoder's, then the decoder's.
    pub fn expected(shape: Shape) -> Vec<(String, Vec<usize>)> {
        let mut out = encoder_expected(shape);
        out.extend(decoder_expected(shape));
        out
    }

    /// Deterministic small weights for tests: uniform in `±1/sqrt(fan_in)` for matrices,
    /// `±0.1` for biases and shifts, `1 ± 0.1` for batch-norm scales.
    pub fn random(shape: Shape, seed: u64) -> Weights {
        // SplitMix64: a few lines, good enough spread, no dependency.
        let mut state = seed;
        let mut uniform = move || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let tensors = Weights::expected(shape)
            .into_iter()
            .map(|(name, dims)| {
                let (centre, bound) = match dims.as_slice() {
                    [fan_in, _] => (0.0, 1.0 / (*fan_in as f64).sqrt()),
                    _ if name.ends_with(".scale") => (1.0, 0.1),
                    _ => (0.0, 0.1),
                };
                let len = dims.iter().product();
                let data = (0..len)
                    .map(|_| (centre + bound * uniform()) as f32)
                    .collect();
                (name, (dims, data))
            })
            .collect();
        Weights { shape, tensors }
    }

    /// Whether the set is exactly the contract's for its shape: every name present with
    /// the right dims and data length, no other name, and `heads` dividing `width`.
    pub fn check(&self) -> Result<(), String> {
        let s = self.shape;
        if s.width == 0 || s.heads == 0 || s.width % s.heads != 0 {
            return Err(format!(
                "width {} must be a positive multiple of heads {}",
                s.width, s.heads
            ));
        }
        if s.levels == 0 {
            return Err("there must be at least one amount level".to_string());
        }
        let expected = Weights::expected(s);
        for (name, dims) in &expected {
            let Some((got, data)) = self.tensors.get(name) else {
                return Err(format!("weight {name} is missing"));
            };
            if got != dims {
                return Err(format!("weight {name} has dims {got:?}, expected {dims:?}"));
            }
            let len: usize = dims.iter().product();
            if data.len() != len {
                return Err(format!(
                    "weight {name} has {} values, expected {len}",
                    data.len()
                ));
            }
        }
        if let Some(extra) = self
            .tensors
            .keys()
            .find(|k| !expected.iter().any(|(n, _)| n == *k))
        {
            return Err(format!("weight {extra} is not in the contract"));
        }
        Ok(())
    }
}

/// A graph builder over a checked weight set, with the few compound steps both graphs use.
pub(crate) struct Builder<'w> {
    pub(crate) g: GraphBuilder,
    pub(crate) w: &'w Weights,
    /// Weights the graph asked for that the set lacks (the graph is refused then).
    pub(crate) missing: Vec<String>,
}

impl<'w> Builder<'w> {
    pub(crate) fn new(w: &'w Weights) -> Self {
        Builder {
            g: GraphBuilder::default(),
            w,
            missing: Vec::new(),
        }
    }

    /// The initializer of weight `name`; a missing one is recorded (see `missing`).
    pub(crate) fn weight(&mut self, name: &str) -> String {
        match self.w.tensors.get(name) {
            Some((dims, data)) => self.g.initializer(f32_tensor(name, dims, data)),
            None => {
                self.missing.push(name.to_string());
                name.to_string()
            }
        }
    }

    /// The graph, unless a weight was missing.
    pub(crate) fn finish(
        self,
        name: &str,
        input: Vec<pb::ValueInfoProto>,
        output: Vec<pb::ValueInfoProto>,
    ) -> Result<pb::GraphProto, String> {
        match self.missing.first() {
            Some(m) => Err(format!("weight {m} is missing")),
            None => Ok(self.g.finish(name, input, output)),
        }
    }

    /// `x W`.
    pub(crate) fn matmul(&mut self, x: &str, w: &str, out: &str) -> String {
        let w = self.weight(w);
        self.g.op("MatMul", &[x, &w], out, vec![])
    }

    /// `x W + b`.
    pub(crate) fn linear(&mut self, x: &str, w: &str, b: &str, out: &str) -> String {
        let xw = self.matmul(x, w, &format!("{out}/matmul"));
        let b = self.weight(b);
        self.g.op("Add", &[&xw, &b], out, vec![])
    }

    /// `x * s + t`, a batch norm folded for inference.
    pub(crate) fn scale_shift(&mut self, x: &str, s: &str, t: &str, out: &str) -> String {
        let s = self.weight(s);
        let t = self.weight(t);
        let xs = self.g.op("Mul", &[x, &s], &format!("{out}/scale"), vec![]);
        self.g.op("Add", &[&xs, &t], out, vec![])
    }

    pub(crate) fn transpose(&mut self, x: &str, perm: &[i64], out: &str) -> String {
        self.g
            .op("Transpose", &[x], out, vec![ints_attribute("perm", perm)])
    }

    /// `[B, N, d] -> [B, h, N, d/h]`, head `i` the channels `i*d/h .. (i+1)*d/h`; with
    /// `keys`, `[B, h, d/h, N]` instead, ready to multiply queries by. The 0s of the
    /// shape copy `B` and `N`, which stay symbolic.
    pub(crate) fn split_heads(&mut self, x: &str, keys: bool, out: &str) -> String {
        let Shape { width, heads, .. } = self.w.shape;
        let shape = self.g.ints(
            "shape.split_heads",
            &[0, 0, heads as i64, (width / heads) as i64],
        );
        let split = self
            .g
            .op("Reshape", &[x, &shape], &format!("{out}/split"), vec![]);
        let perm: &[i64] = if keys { &[0, 2, 3, 1] } else { &[0, 2, 1, 3] };
        self.transpose(&split, perm, out)
    }

    /// `[B, h, N, d/h] -> [B, N, d]`, the heads concatenated.
    pub(crate) fn merge_heads(&mut self, x: &str, out: &str) -> String {
        let shape = self
            .g
            .ints("shape.merge_heads", &[0, 0, self.w.shape.width as i64]);
        let t = self.transpose(x, &[0, 2, 1, 3], &format!("{out}/transpose"));
        self.g.op("Reshape", &[&t, &shape], out, vec![])
    }

    /// `Where(mask, logits, MASKED_LOGIT)`, `mask` broadcasting against `logits`.
    pub(crate) fn masked(&mut self, mask: &str, logits: &str, out: &str) -> String {
        let masked = self.g.scalar("masked_logit", MASKED_LOGIT);
        self.g.op("Where", &[mask, logits, &masked], out, vec![])
    }

    pub(crate) fn unsqueeze(&mut self, x: &str, axes: &[i64], out: &str) -> String {
        let axes = self.axes(axes);
        self.g.op("Unsqueeze", &[x, &axes], out, vec![])
    }

    pub(crate) fn squeeze(&mut self, x: &str, axes: &[i64], out: &str) -> String {
        let axes = self.axes(axes);
        self.g.op("Squeeze", &[x, &axes], out, vec![])
    }

    /// An axes constant, one per distinct list.
    pub(crate) fn axes(&mut self, axes: &[i64]) -> String {
        let name = format!(
            "axes.{}",
            axes.iter()
                .map(i64::to_string)
                .collect::<Vec<_>>()
                .join("_")
        );
        self.g.ints(&name, axes)
    }

    /// Encoder layer `l` (the contract's: attention, batch norm, feed-forward, batch
    /// norm), over `x` `[B, N, d]`.
    pub(crate) fn encoder_layer(&mut self, x: &str, l: usize) -> String {
        let p = |s: &str| format!("layers.{l}/{s}");
        let n = |s: &str| names::layer(l, s);
        let a = self.self_attention(x, l);
        let sum = self.g.op("Add", &[x, &a], &p("residual1"), vec![]);
        let x = self.scale_shift(&sum, &n("bn1.scale"), &n("bn1.shift"), &p("bn1"));
        let f = self.linear(&x, &n("ff1.weight"), &n("ff1.bias"), &p("ff1"));
        let f = self.g.op("Relu", &[&f], &p("ff1/relu"), vec![]);
        let f = self.linear(&f, &n("ff2.weight"), &n("ff2.bias"), &p("ff2"));
        let sum = self.g.op("Add", &[&x, &f], &p("residual2"), vec![]);
        self.scale_shift(&sum, &n("bn2.scale"), &n("bn2.shift"), &p("bn2"))
    }

    /// The encoder's self-attention of layer `l`: `heads Wo + bo` with unmasked
    /// `softmax(Q K^T / sqrt(d/h)) V` per head.
    pub(crate) fn self_attention(&mut self, x: &str, l: usize) -> String {
        let p = |s: &str| format!("layers.{l}/attention/{s}");
        let w = |s: &str| names::layer(l, s);
        let head_width = (self.w.shape.width / self.w.shape.heads) as f32;
        let q = self.matmul(x, &w("wq"), &p("q"));
        let q = self.split_heads(&q, false, &p("q_heads"));
        let k = self.matmul(x, &w("wk"), &p("k"));
        let k = self.split_heads(&k, true, &p("k_heads"));
        let v = self.matmul(x, &w("wv"), &p("v"));
        let v = self.split_heads(&v, false, &p("v_heads"));
        let scores = self.g.op("MatMul", &[&q, &k], &p("dots"), vec![]);
        let scale = self
            .g
            .scalar("inv_sqrt_head_width", 1.0 / head_width.sqrt());
        let scores = self.g.op("Mul", &[&scores, &scale], &p("scores"), vec![]);
        let attn = self.g.op(
            "Softmax",
            &[&scores],
            &p("weights"),
            vec![int_attribute("axis", -1)],
        );
        let heads = self.g.op("MatMul", &[&attn, &v], &p("heads"), vec![]);
        let heads = self.merge_heads(&heads, &p("concat"));
        self.linear(&heads, &w("wo"), &w("bo"), &p("out"))
    }
}

/// The encoder graph's ONNX bytes (`static_features -> embeddings, graph_embedding`).
pub fn encoder_bytes(w: &Weights) -> Result<Vec<u8>, String> {
    w.check()?;
    let d = w.shape.width.to_string();
    let mut b = Builder::new(w);
    let mut x = b.linear(encoder::STATIC, names::EMBED_W, names::EMBED_B, "embed");
    for l in 0..w.shape.layers {
        x = b.encoder_layer(&x, l);
    }
    // Identity names the output whatever the layer count.
    b.g.op("Identity", &[&x], encoder::EMBEDDINGS, vec![]);
    b.g.op(
        "ReduceMean",
        &[&x],
        encoder::GRAPH_EMBEDDING,
        vec![ints_attribute("axes", &[1]), int_attribute("keepdims", 0)],
    );
    let graph = b.finish(
        "sward-policy-encoder",
        vec![value_info(
            encoder::STATIC,
            DataType::Float,
            &["B", "N", &STATIC_FEATURES.to_string()],
        )],
        vec![
            value_info(encoder::EMBEDDINGS, DataType::Float, &["B", "N", &d]),
            value_info(encoder::GRAPH_EMBEDDING, DataType::Float, &["B", &d]),
        ],
    )?;
    Ok(model_bytes(graph))
}

/// The decoder step graph's ONNX bytes (`embeddings, dynamic_features, context, last,
/// hidden, mask -> node_log_probs, level_log_probs, hidden_next`).
pub fn decoder_bytes(w: &Weights) -> Result<Vec<u8>, String> {
    w.check()?;
    let mut b = Builder::new(w);
    let x = b.gru_input();
    let h_next = b.gru(&x);
    // G = embeddings + dynamic W_dyn + b_dyn.
    let dynamic = b.linear(
        decoder::DYNAMIC,
        names::DYNAMIC_W,
        names::DYNAMIC_B,
        "dynamic/projection",
    );
    let nodes =
        b.g.op("Add", &[decoder::EMBEDDINGS, &dynamic], "nodes", vec![]);
    let g = b.glimpse(&h_next, &nodes);
    b.pointer(&g, &nodes);
    b.amount(&g, &nodes);
    let (inputs, outputs) = decoder_io(w.shape);
    let graph = b.finish("sward-policy-decoder-step", inputs, outputs)?;
    Ok(model_bytes(graph))
}

/// The decoder step's inputs and outputs, as the contract names and shapes them.
fn decoder_io(shape: Shape) -> (Vec<pb::ValueInfoProto>, Vec<pb::ValueInfoProto>) {
    let d = shape.width.to_string();
    let f = |name: &str, dims: &[&str]| value_info(name, DataType::Float, dims);
    let inputs: Vec<pb::ValueInfoProto> = vec![
        f(decoder::EMBEDDINGS, &["B", "N", &d]),
        f(decoder::DYNAMIC, &["B", "N", &DYNAMIC_FEATURES.to_string()]),
        f(decoder::CONTEXT, &["B", &CONTEXT_FEATURES.to_string()]),
        f(decoder::LAST, &["B", "N"]),
        f(decoder::HIDDEN, &["B", &d]),
        value_info(decoder::MASK, DataType::Bool, &["B", "N"]),
    ];
    let outputs = vec![
        f(decoder::NODE_LOG_PROBS, &["B", "N"]),
        f(
            decoder::LEVEL_LOG_PROBS,
            &["B", "N", &shape.levels.to_string()],
        ),
        f(decoder::HIDDEN_NEXT, &["B", &d]),
    ];
    (inputs, outputs)
}

/// The decoder step's parts, in the order the graph adds them (which the bytes of the
/// file follow).
impl Builder<'_> {
    /// x = last·embeddings + context W_ctx + b_ctx: the one-hot picks the current node.
    fn gru_input(&mut self) -> String {
        let last = self.unsqueeze(decoder::LAST, &[1], "current/last_row");
        let current = self.g.op(
            "MatMul",
            &[&last, decoder::EMBEDDINGS],
            "current/row",
            vec![],
        );
        let current = self.squeeze(&current, &[1], "current/embedding");
        let context = self.linear(
            decoder::CONTEXT,
            names::CONTEXT_W,
            names::CONTEXT_B,
            "context/projection",
        );
        self.g.op("Add", &[&current, &context], "gru/x", vec![])
    }

    /// The GRU cell over `x` and the `hidden` input, PyTorch's equations: `hidden_next`.
    fn gru(&mut self, x: &str) -> String {
        let h = decoder::HIDDEN;
        let gate_sum = |b: &mut Builder, gate: usize, tag: &str| {
            let i = b.linear(
                x,
                names::GRU_W_I[gate],
                names::GRU_B_I[gate],
                &format!("gru/{tag}/input"),
            );
            let hh = b.linear(
                h,
                names::GRU_W_H[gate],
                names::GRU_B_H[gate],
                &format!("gru/{tag}/hidden"),
            );
            (i, hh)
        };
        let (ir, hr) = gate_sum(self, 0, "r");
        let r = self.g.op("Add", &[&ir, &hr], "gru/r/sum", vec![]);
        let r = self.g.op("Sigmoid", &[&r], "gru/r", vec![]);
        let (iz, hz) = gate_sum(self, 1, "z");
        let z = self.g.op("Add", &[&iz, &hz], "gru/z/sum", vec![]);
        let z = self.g.op("Sigmoid", &[&z], "gru/z", vec![]);
        let (in_, hn) = gate_sum(self, 2, "n");
        let rhn = self.g.op("Mul", &[&r, &hn], "gru/n/reset", vec![]);
        let n = self.g.op("Add", &[&in_, &rhn], "gru/n/sum", vec![]);
        let n = self.g.op("Tanh", &[&n], "gru/n", vec![]);
        let one = self.g.scalar("one", 1.0);
        let keep = self.g.op("Sub", &[&one, &z], "gru/one_minus_z", vec![]);
        let fresh = self.g.op("Mul", &[&keep, &n], "gru/fresh", vec![]);
        let old = self.g.op("Mul", &[&z, h], "gru/old", vec![]);
        self.g
            .op("Add", &[&fresh, &old], decoder::HIDDEN_NEXT, vec![])
    }

    /// Glimpse: one query per row, [B, h, 1, d/h], against the masked `nodes`.
    fn glimpse(&mut self, h_next: &str, nodes: &str) -> String {
        let Shape { width, heads, .. } = self.w.shape;
        let mask = decoder::MASK;
        let head_width = width / heads;
        let q = self.matmul(h_next, names::GLIMPSE_Q, "glimpse/q");
        let q_shape = self.g.ints(
            "shape.query_heads",
            &[0, heads as i64, 1, head_width as i64],
        );
        let q = self
            .g
            .op("Reshape", &[&q, &q_shape], "glimpse/q_heads", vec![]);
        let k = self.matmul(nodes, names::GLIMPSE_K, "glimpse/k");
        let k = self.split_heads(&k, true, "glimpse/k_heads");
        let v = self.matmul(nodes, names::GLIMPSE_V, "glimpse/v");
        let v = self.split_heads(&v, false, "glimpse/v_heads");
        let dots = self.g.op("MatMul", &[&q, &k], "glimpse/dots", vec![]);
        let scale = self
            .g
            .scalar("inv_sqrt_head_width", 1.0 / (head_width as f32).sqrt());
        let scores = self.g.op("Mul", &[&dots, &scale], "glimpse/scores", vec![]);
        let head_mask = self.unsqueeze(mask, &[1, 2], "glimpse/mask");
        let scores = self.masked(&head_mask, &scores, "glimpse/masked");
        let attn = self.g.op(
            "Softmax",
            &[&scores],
            "glimpse/weights",
            vec![int_attribute("axis", -1)],
        );
        let heads_out = self.g.op("MatMul", &[&attn, &v], "glimpse/heads", vec![]);
        let concat_shape = self.g.ints("shape.rows", &[0, width as i64]);
        let concat = self.g.op(
            "Reshape",
            &[&heads_out, &concat_shape],
            "glimpse/concat",
            vec![],
        );
        self.matmul(&concat, names::GLIMPSE_O, "glimpse")
    }

    /// Pointer: u_j = C tanh((g W_pq) · (G_j W_pk) / sqrt(d)), masked, log-softmaxed into
    /// `node_log_probs`.
    fn pointer(&mut self, g: &str, nodes: &str) {
        let width = self.w.shape.width;
        let pq = self.matmul(g, names::POINTER_Q, "pointer/q");
        let pq = self.unsqueeze(&pq, &[-1], "pointer/q_column");
        let pk = self.matmul(nodes, names::POINTER_K, "pointer/k");
        let dots = self
            .g
            .op("MatMul", &[&pk, &pq], "pointer/dots_column", vec![]);
        let dots = self.squeeze(&dots, &[-1], "pointer/dots");
        let scale = self.g.scalar("inv_sqrt_width", 1.0 / (width as f32).sqrt());
        let scaled = self.g.op("Mul", &[&dots, &scale], "pointer/scaled", vec![]);
        let squashed = self.g.op("Tanh", &[&scaled], "pointer/tanh", vec![]);
        let clip = self.g.scalar("clip", CLIP);
        let logits = self
            .g
            .op("Mul", &[&squashed, &clip], "pointer/logits", vec![]);
        let logits = self.masked(decoder::MASK, &logits, "pointer/masked");
        self.g.op(
            "LogSoftmax",
            &[&logits],
            decoder::NODE_LOG_PROBS,
            vec![int_attribute("axis", -1)],
        );
    }

    /// Amount head: relu(g W_ag + G_j W_an + b_a) W_ao + b_ao per node, log-softmaxed
    /// into `level_log_probs`.
    fn amount(&mut self, g: &str, nodes: &str) {
        let ag = self.matmul(g, names::AMOUNT_G, "amount/glimpse");
        let ag = self.unsqueeze(&ag, &[1], "amount/glimpse_row");
        let an = self.matmul(nodes, names::AMOUNT_N, "amount/node");
        let sum = self.g.op("Add", &[&ag, &an], "amount/sum", vec![]);
        let bias = self.weight(names::AMOUNT_B);
        let pre = self.g.op("Add", &[&sum, &bias], "amount/pre", vec![]);
        let hidden = self.g.op("Relu", &[&pre], "amount/hidden", vec![]);
        let level_logits = self.linear(&hidden, names::AMOUNT_O, names::AMOUNT_OB, "amount/logits");
        self.g.op(
            "LogSoftmax",
            &[&level_logits],
            decoder::LEVEL_LOG_PROBS,
            vec![int_attribute("axis", -1)],
        );
    }
}
