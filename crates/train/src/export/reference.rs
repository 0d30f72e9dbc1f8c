//! The policy's two computations in plain Rust (f64 inside), written straight from
//! `sward_policy::contract` so the exported graphs, and any network that claims to follow
//! the contract, can be checked against them. Row-major throughout, like the graphs.
//!
//! Both functions expect a weight set that passes [`Weights::check`] and inputs of the
//! contract's lengths; they panic otherwise (this is test tooling).

use sward_policy::contract::{
    weights as names, Shape, CLIP, CONTEXT_FEATURES, DYNAMIC_FEATURES, MASKED_LOGIT,
    STATIC_FEATURES,
};

use super::policy::Weights;

/// A `[rows, cols]` matrix of f64, row-major.
#[derive(Debug, Clone)]
struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    fn from_f32(rows: usize, cols: usize, data: &[f32]) -> Matrix {
        assert_eq!(data.len(), rows * cols, "a {rows} x {cols} input");
        Matrix {
            rows,
            cols,
            data: data.iter().map(|&v| f64::from(v)).collect(),
        }
    }

    fn row(&self, r: usize) -> &[f64] {
        &self.data[r * self.cols..(r + 1) * self.cols]
    }

    fn to_f32(&self) -> Vec<f32> {
        self.data.iter().map(|&v| v as f32).collect()
    }

    /// Element-wise `f(self, other)`.
    fn zip(&self, other: &Matrix, f: impl Fn(f64, f64) -> f64) -> Matrix {
        assert_eq!((self.rows, self.cols), (other.rows, other.cols));
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self
                .data
                .iter()
                .zip(&other.data)
                .map(|(&a, &b)| f(a, b))
                .collect(),
        }
    }

    fn map(&self, f: impl Fn(f64) -> f64) -> Matrix {
        Matrix {
            rows: self.rows,
            cols: self.cols,
            data: self.data.iter().map(|&v| f(v)).collect(),
        }
    }
}

/// Weight lookups and the dense steps, over a checked weight set.
struct Net<'w>(&'w Weights);

impl Net<'_> {
    fn tensor(&self, name: &str) -> (&[usize], &[f32]) {
        let (dims, data) = &self.0.tensors[name];
        (dims, data)
    }

    /// `x W` for `W` the weight `w` (`[in, out]`).
    fn matmul(&self, x: &Matrix, w: &str) -> Matrix {
        let (dims, data) = self.tensor(w);
        let (inputs, outputs) = (dims[0], dims[1]);
        assert_eq!(x.cols, inputs, "{w} takes {inputs} inputs");
        let mut out = vec![0.0; x.rows * outputs];
        for r in 0..x.rows {
            let row = x.row(r);
            let out_row = &mut out[r * outputs..(r + 1) * outputs];
            for (i, &xi) in row.iter().enumerate() {
                let w_row = &data[i * outputs..(i + 1) * outputs];
                for (o, &wv) in out_row.iter_mut().zip(w_row) {
                    *o += xi * f64::from(wv);
                }
            }
        }
        Matrix {
            rows: x.rows,
            cols: outputs,
            data: out,
        }
    }

    /// `x` plus the vector `b` on every row.
    fn add_row(&self, x: &Matrix, b: &str) -> Matrix {
        let (_, b) = self.tensor(b);
        let mut out = x.clone();
        for (i, v) in out.data.iter_mut().enumerate() {
            *v += f64::from(b[i % x.cols]);
        }
        out
    }

    /// `x W + b`.
    fn linear(&self, x: &Matrix, w: &str, b: &str) -> Matrix {
        self.add_row(&self.matmul(x, w), b)
    }

    /// `x * s + t` per channel.
    fn scale_shift(&self, x: &Matrix, s: &str, t: &str) -> Matrix {
        let (_, s) = self.tensor(s);
        let (_, t) = self.tensor(t);
        let mut out = x.clone();
        for (i, v) in out.data.iter_mut().enumerate() {
            let c = i % x.cols;
            *v = *v * f64::from(s[c]) + f64::from(t[c]);
        }
        out
    }
}

/// `log_softmax` of `logits`.
fn log_softmax(logits: &[f64]) -> Vec<f64> {
    let max = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let lse = max + logits.iter().map(|l| (l - max).exp()).sum::<f64>().ln();
    logits.iter().map(|l| l - lse).collect()
}

/// `softmax` of `logits`.
fn softmax(logits: &[f64]) -> Vec<f64> {
    log_softmax(logits).into_iter().map(f64::exp).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn sigmoid(v: f64) -> f64 {
    1.0 / (1.0 + (-v).exp())
}

/// The encoder: `(embeddings [B*N*d], graph_embedding [B*d])` of `static_features`
/// (`[B, N, STATIC_FEATURES]`).
pub fn encode(
    w: &Weights,
    batch: usize,
    nodes: usize,
    static_features: &[f32],
) -> (Vec<f32>, Vec<f32>) {
    let Shape {
        width: d,
        heads: h,
        layers,
        ..
    } = w.shape;
    let net = Net(w);
    let head_width = d / h;
    let scale = 1.0 / (head_width as f64).sqrt();
    // All B*N nodes as rows; attention stays within each row's own N nodes.
    let s = Matrix::from_f32(batch * nodes, STATIC_FEATURES, static_features);
    let mut x = net.linear(&s, names::EMBED_W, names::EMBED_B);
    for l in 0..layers {
        let n = |s: &str| names::layer(l, s);
        let q = net.matmul(&x, &n("wq"));
        let k = net.matmul(&x, &n("wk"));
        let v = net.matmul(&x, &n("wv"));
        let mut heads = Matrix {
            rows: x.rows,
            cols: d,
            data: vec![0.0; x.rows * d],
        };
        for b in 0..batch {
            for head in 0..h {
                let cols = head * head_width..(head + 1) * head_width;
                for i in 0..nodes {
                    let qi = &q.row(b * nodes + i)[cols.clone()];
                    let scores: Vec<f64> = (0..nodes)
                        .map(|j| dot(qi, &k.row(b * nodes + j)[cols.clone()]) * scale)
                        .collect();
                    let a = softmax(&scores);
                    let out = &mut heads.data[(b * nodes + i) * d..][cols.clone()];
                    for (j, aj) in a.iter().enumerate() {
                        let vj = &v.row(b * nodes + j)[cols.clone()];
                        for (o, vv) in out.iter_mut().zip(vj) {
                            *o += aj * vv;
                        }
                    }
                }
            }
        }
        let a = net.linear(&heads, &n("wo"), &n("bo"));
        x = net.scale_shift(&x.zip(&a, |p, q| p + q), &n("bn1.scale"), &n("bn1.shift"));
        let f = net
            .linear(&x, &n("ff1.weight"), &n("ff1.bias"))
            .map(|v| v.max(0.0));
        let f = net.linear(&f, &n("ff2.weight"), &n("ff2.bias"));
        x = net.scale_shift(&x.zip(&f, |p, q| p + q), &n("bn2.scale"), &n("bn2.shift"));
    }
    let mut graph = vec![0.0f64; batch * d];
    for b in 0..batch {
        for i in 0..nodes {
            for (g, v) in graph[b * d..(b + 1) * d]
                .iter_mut()
                .zip(x.row(b * nodes + i))
            {
                *g += v / nodes as f64;
            }
        }
    }
    (x.to_f32(), graph.iter().map(|&v| v as f32).collect())
}

/// One decoder step: `(node_log_probs [B*N], level_log_probs [B*N*K], hidden_next
/// [B*d])`. Masked nodes get the log-softmax of [`MASKED_LOGIT`] (about `-1e9`).
#[allow(clippy::too_many_arguments)] // the contract's six inputs plus the two sizes
pub fn decode_step(
    w: &Weights,
    batch: usize,
    nodes: usize,
    embeddings: &[f32],
    dynamic: &[f32],
    context: &[f32],
    last: &[f32],
    hidden: &[f32],
    mask: &[bool],
) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
    let Shape {
        width: d,
        heads: h,
        levels,
        ..
    } = w.shape;
    let net = Net(w);
    assert_eq!(mask.len(), batch * nodes, "mask is [B, N]");
    let embeddings = Matrix::from_f32(batch * nodes, d, embeddings);
    let dynamic = Matrix::from_f32(batch * nodes, DYNAMIC_FEATURES, dynamic);
    let context = Matrix::from_f32(batch, CONTEXT_FEATURES, context);
    let last = Matrix::from_f32(batch, nodes, last);
    let hidden = Matrix::from_f32(batch, d, hidden);

    // x = last·embeddings + context W_ctx + b_ctx.
    let mut x = net.linear(&context, names::CONTEXT_W, names::CONTEXT_B);
    for b in 0..batch {
        for (j, &one_hot) in last.row(b).iter().enumerate() {
            for (xv, e) in x.data[b * d..(b + 1) * d]
                .iter_mut()
                .zip(embeddings.row(b * nodes + j))
            {
                *xv += one_hot * e;
            }
        }
    }

    // GRU cell.
    let gate = |g: usize| {
        (
            net.linear(&x, names::GRU_W_I[g], names::GRU_B_I[g]),
            net.linear(&hidden, names::GRU_W_H[g], names::GRU_B_H[g]),
        )
    };
    let (ir, hr) = gate(0);
    let r = ir.zip(&hr, |a, b| sigmoid(a + b));
    let (iz, hz) = gate(1);
    let z = iz.zip(&hz, |a, b| sigmoid(a + b));
    let (in_, hn) = gate(2);
    let n = in_.zip(&r.zip(&hn, |r, hn| r * hn), |a, b| (a + b).tanh());
    let fresh = z.zip(&n, |z, n| (1.0 - z) * n);
    let h_next = fresh.zip(&z.zip(&hidden, |z, h| z * h), |a, b| a + b);

    // G = embeddings + dynamic W_dyn + b_dyn.
    let nodes_g = embeddings.zip(
        &net.linear(&dynamic, names::DYNAMIC_W, names::DYNAMIC_B),
        |e, dv| e + dv,
    );

    // Glimpse.
    let head_width = d / h;
    let head_scale = 1.0 / (head_width as f64).sqrt();
    let q = net.matmul(&h_next, names::GLIMPSE_Q);
    let k = net.matmul(&nodes_g, names::GLIMPSE_K);
    let v = net.matmul(&nodes_g, names::GLIMPSE_V);
    let mut concat = Matrix {
        rows: batch,
        cols: d,
        data: vec![0.0; batch * d],
    };
    for b in 0..batch {
        for head in 0..h {
            let cols = head * head_width..(head + 1) * head_width;
            let qb = &q.row(b)[cols.clone()];
            let scores: Vec<f64> = (0..nodes)
                .map(|j| {
                    if mask[b * nodes + j] {
                        dot(qb, &k.row(b * nodes + j)[cols.clone()]) * head_scale
                    } else {
                        f64::from(MASKED_LOGIT)
                    }
                })
                .collect();
            let a = softmax(&scores);
            let out = &mut concat.data[b * d..][cols.clone()];
            for (j, aj) in a.iter().enumerate() {
                for (o, vv) in out.iter_mut().zip(&v.row(b * nodes + j)[cols.clone()]) {
                    *o += aj * vv;
                }
            }
        }
    }
    let g = net.matmul(&concat, names::GLIMPSE_O);

    // Pointer.
    let pq = net.matmul(&g, names::POINTER_Q);
    let pk = net.matmul(&nodes_g, names::POINTER_K);
    let mut node_log_probs = Vec::with_capacity(batch * nodes);
    for b in 0..batch {
        let logits: Vec<f64> = (0..nodes)
            .map(|j| {
                if mask[b * nodes + j] {
                    let u = dot(pq.row(b), pk.row(b * nodes + j)) / (d as f64).sqrt();
                    f64::from(CLIP) * u.tanh()
                } else {
                    f64::from(MASKED_LOGIT)
                }
            })
            .collect();
        node_log_probs.extend(log_softmax(&logits).into_iter().map(|v| v as f32));
    }

    // Amount head, for every node (masked ones too).
    let ag = net.matmul(&g, names::AMOUNT_G);
    let an = net.matmul(&nodes_g, names::AMOUNT_N);
    let mut pre = an.clone();
    for (i, p) in pre.data.iter_mut().enumerate() {
        let (row, c) = (i / an.cols, i % an.cols);
        *p += ag.data[(row / nodes) * ag.cols + c];
    }
    let hidden_amount = net.add_row(&pre, names::AMOUNT_B).map(|v| v.max(0.0));
    let logits = net.linear(&hidden_amount, names::AMOUNT_O, names::AMOUNT_OB);
    let mut level_log_probs = Vec::with_capacity(batch * nodes * levels);
    for r in 0..logits.rows {
        level_log_probs.extend(log_softmax(logits.row(r)).into_iter().map(|v| v as f32));
    }

    (node_log_probs, level_log_probs, h_next.to_f32())
}
