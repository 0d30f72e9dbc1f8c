//! The policy network of the paper in burn, computing exactly what
//! `sward_policy::contract` writes down (so that the exported ONNX graphs are this
//! network): a linear embedding, Transformer blocks with batch normalization, a GRU-cell
//! decoder with a multi-head glimpse over the node embeddings and the dynamic state, a
//! tanh-clipped pointer, and the amount head over `K` levels; plus the critic.

use burn::module::Module;
use burn::nn::{BatchNorm, BatchNormConfig, Linear, LinearConfig};
use burn::tensor::activation::{log_softmax, relu, sigmoid, softmax};
use burn::tensor::{Bool, Device, Tensor};
use sward_policy::contract::{
    weights as names, Shape, CLIP, CONTEXT_FEATURES, DYNAMIC_FEATURES, MASKED_LOGIT,
    STATIC_FEATURES,
};

use crate::export::policy::Weights;

/// One Transformer block: multi-head self-attention and a feed-forward layer, each with a
/// skip connection and batch normalization.
#[derive(Module, Debug)]
pub struct EncoderLayer {
    wq: Linear,
    wk: Linear,
    wv: Linear,
    wo: Linear,
    bn1: BatchNorm,
    ff1: Linear,
    ff2: Linear,
    bn2: BatchNorm,
}

/// The actor: encoder and decoder step.
#[derive(Module, Debug)]
pub struct PolicyNet {
    embed: Linear,
    layers: Vec<EncoderLayer>,
    context: Linear,
    gru_ir: Linear,
    gru_iz: Linear,
    gru_in: Linear,
    gru_hr: Linear,
    gru_hz: Linear,
    gru_hn: Linear,
    dynamic: Linear,
    glimpse_q: Linear,
    glimpse_k: Linear,
    glimpse_v: Linear,
    glimpse_o: Linear,
    pointer_q: Linear,
    pointer_k: Linear,
    amount_g: Linear,
    amount_n: Linear,
    amount_o: Linear,
    width: usize,
    heads: usize,
    feed_forward: usize,
    amount_hidden: usize,
    levels: usize,
}

/// The critic: the expected return of an episode from its graph embedding and its first
/// context.
#[derive(Module, Debug)]
pub struct Critic {
    graph: Linear,
    context: Linear,
    out: Linear,
}

/// What one decoder step gives.
#[derive(Debug, Clone)]
pub struct StepOut {
    /// `[B, N]`.
    pub node_log_probs: Tensor<2>,
    /// `[B, N, K]`.
    pub level_log_probs: Tensor<3>,
    /// `[B, d]`.
    pub hidden: Tensor<2>,
}

pub(crate) fn linear(input: usize, output: usize, bias: bool, device: &Device) -> Linear {
    LinearConfig::new(input, output)
        .with_bias(bias)
        .init(device)
}

/// Multi-head attention of queries `[B, Q, d]` over keys and values `[B, N, d]`; where
/// `allowed` (`[B, N]`) is false a key gets [`MASKED_LOGIT`].
pub(crate) fn attention(
    q: Tensor<3>,
    k: Tensor<3>,
    v: Tensor<3>,
    heads: usize,
    allowed: Option<Tensor<2, Bool>>,
) -> Tensor<3> {
    let [b, nq, d] = q.dims();
    let [_, n, _] = k.dims();
    let dh = d / heads;
    let split = |t: Tensor<3>, len: usize| t.reshape([b, len, heads, dh]).swap_dims(1, 2);
    let (q, k, v) = (split(q, nq), split(k, n), split(v, n));
    let mut scores = q.matmul(k.transpose()).div_scalar((dh as f32).sqrt());
    if let Some(allowed) = allowed {
        let blocked = allowed
            .bool_not()
            .unsqueeze_dims::<4>(&[1, 2])
            .expand([b, heads, nq, n]);
        scores = scores.mask_fill(blocked, MASKED_LOGIT);
    }
    softmax(scores, 3)
        .matmul(v)
        .swap_dims(1, 2)
        .reshape([b, nq, d])
}

/// Batch normalization of `[B, N, d]` per channel.
fn normalize(bn: &BatchNorm, x: Tensor<3>) -> Tensor<3> {
    let [b, n, d] = x.dims();
    bn.forward(x.reshape([b * n, d])).reshape([b, n, d])
}

impl EncoderLayer {
    pub(crate) fn new(shape: &Shape, device: &Device) -> Self {
        let d = shape.width;
        EncoderLayer {
            wq: linear(d, d, false, device),
            wk: linear(d, d, false, device),
            wv: linear(d, d, false, device),
            wo: linear(d, d, true, device),
            bn1: BatchNormConfig::new(d).init(device),
            ff1: linear(d, shape.feed_forward, true, device),
            ff2: linear(shape.feed_forward, d, true, device),
            bn2: BatchNormConfig::new(d).init(device),
        }
    }

    /// The weights of encoder layer `l` under the contract's names (`weights::layer`),
    /// batch norm folded for inference.
    pub(crate) fn put_weights(&self, w: &mut Weights, l: usize) {
        let n = |s: &str| names::layer(l, s);
        put_linear(w, &self.wq, &n("wq"), None);
        put_linear(w, &self.wk, &n("wk"), None);
        put_linear(w, &self.wv, &n("wv"), None);
        put_linear(w, &self.wo, &n("wo"), Some(&n("bo")));
        put_batch_norm(w, &self.bn1, &n("bn1.scale"), &n("bn1.shift"));
        put_linear(w, &self.ff1, &n("ff1.weight"), Some(&n("ff1.bias")));
        put_linear(w, &self.ff2, &n("ff2.weight"), Some(&n("ff2.bias")));
        put_batch_norm(w, &self.bn2, &n("bn2.scale"), &n("bn2.shift"));
    }

    pub(crate) fn forward(&self, x: Tensor<3>, heads: usize) -> Tensor<3> {
        let a = self.wo.forward(attention(
            self.wq.forward(x.clone()),
            self.wk.forward(x.clone()),
            self.wv.forward(x.clone()),
            heads,
            None,
        ));
        let x = normalize(&self.bn1, x + a);
        let f = self.ff2.forward(relu(self.ff1.forward(x.clone())));
        normalize(&self.bn2, x + f)
    }
}

impl PolicyNet {
    pub fn new(shape: &Shape, device: &Device) -> Self {
        let d = shape.width;
        let a = shape.amount_hidden;
        PolicyNet {
            embed: linear(STATIC_FEATURES, d, true, device),
            layers: (0..shape.layers)
                .map(|_| EncoderLayer::new(shape, device))
                .collect(),
            context: linear(CONTEXT_FEATURES, d, true, device),
            gru_ir: linear(d, d, true, device),
            gru_iz: linear(d, d, true, device),
            gru_in: linear(d, d, true, device),
            gru_hr: linear(d, d, true, device),
            gru_hz: linear(d, d, true, device),
            gru_hn: linear(d, d, true, device),
            dynamic: linear(DYNAMIC_FEATURES, d, true, device),
            glimpse_q: linear(d, d, false, device),
            glimpse_k: linear(d, d, false, device),
            glimpse_v: linear(d, d, false, device),
            glimpse_o: linear(d, d, false, device),
            pointer_q: linear(d, d, false, device),
            pointer_k: linear(d, d, false, device),
            amount_g: linear(d, a, false, device),
            amount_n: linear(d, a, true, device),
            amount_o: linear(a, shape.levels, true, device),
            width: d,
            heads: shape.heads,
            feed_forward: shape.feed_forward,
            amount_hidden: a,
            levels: shape.levels,
        }
    }

    pub fn shape(&self) -> Shape {
        Shape {
            width: self.width,
            heads: self.heads,
            layers: self.layers.len(),
            feed_forward: self.feed_forward,
            amount_hidden: self.amount_hidden,
            levels: self.levels,
        }
    }

    /// The encoder: static features `[B, N, 4]` to embeddings `[B, N, d]` and the graph
    /// embedding `[B, d]`.
    pub fn encode(&self, static_features: Tensor<3>) -> (Tensor<3>, Tensor<2>) {
        let mut x = self.embed.forward(static_features);
        for layer in &self.layers {
            x = layer.forward(x, self.heads);
        }
        let graph = x.clone().mean_dim(1).squeeze_dim::<2>(1);
        (x, graph)
    }

    /// One decoder step (see the contract for the equations).
    pub fn step(
        &self,
        embeddings: Tensor<3>,
        dynamic: Tensor<3>,
        context: Tensor<2>,
        last: Tensor<2>,
        hidden: Tensor<2>,
        allowed: Tensor<2, Bool>,
    ) -> StepOut {
        let x = last
            .unsqueeze_dim::<3>(1)
            .matmul(embeddings.clone())
            .squeeze_dim::<2>(1)
            + self.context.forward(context);
        let r = sigmoid(self.gru_ir.forward(x.clone()) + self.gru_hr.forward(hidden.clone()));
        let z = sigmoid(self.gru_iz.forward(x.clone()) + self.gru_hz.forward(hidden.clone()));
        let n = (self.gru_in.forward(x) + r * self.gru_hn.forward(hidden.clone())).tanh();
        let hidden = z.clone().neg().add_scalar(1.0) * n + z * hidden;
        let g_nodes = embeddings + self.dynamic.forward(dynamic);
        let q = self.glimpse_q.forward(hidden.clone()).unsqueeze_dim::<3>(1);
        let glimpse = self
            .glimpse_o
            .forward(attention(
                q,
                self.glimpse_k.forward(g_nodes.clone()),
                self.glimpse_v.forward(g_nodes.clone()),
                self.heads,
                Some(allowed.clone()),
            ))
            .squeeze_dim::<2>(1);
        let qp = self
            .pointer_q
            .forward(glimpse.clone())
            .unsqueeze_dim::<3>(1);
        let kp = self.pointer_k.forward(g_nodes.clone());
        let logits = qp
            .matmul(kp.transpose())
            .squeeze_dim::<2>(1)
            .div_scalar((self.width as f32).sqrt())
            .tanh()
            .mul_scalar(CLIP)
            .mask_fill(allowed.bool_not(), MASKED_LOGIT);
        let amount = self.amount_o.forward(relu(
            self.amount_g.forward(glimpse).unsqueeze_dim::<3>(1) + self.amount_n.forward(g_nodes),
        ));
        StepOut {
            node_log_probs: log_softmax(logits, 1),
            level_log_probs: log_softmax(amount, 2),
            hidden,
        }
    }

    /// The weights as the exporter names them, batch normalization folded for inference.
    pub fn to_weights(&self) -> Weights {
        let mut w = Weights {
            shape: self.shape(),
            tensors: Default::default(),
        };
        put_linear(&mut w, &self.embed, names::EMBED_W, Some(names::EMBED_B));
        for (l, layer) in self.layers.iter().enumerate() {
            layer.put_weights(&mut w, l);
        }
        put_linear(
            &mut w,
            &self.context,
            names::CONTEXT_W,
            Some(names::CONTEXT_B),
        );
        let gates_i = [&self.gru_ir, &self.gru_iz, &self.gru_in];
        let gates_h = [&self.gru_hr, &self.gru_hz, &self.gru_hn];
        for g in 0..3 {
            put_linear(
                &mut w,
                gates_i[g],
                names::GRU_W_I[g],
                Some(names::GRU_B_I[g]),
            );
            put_linear(
                &mut w,
                gates_h[g],
                names::GRU_W_H[g],
                Some(names::GRU_B_H[g]),
            );
        }
        put_linear(
            &mut w,
            &self.dynamic,
            names::DYNAMIC_W,
            Some(names::DYNAMIC_B),
        );
        put_linear(&mut w, &self.glimpse_q, names::GLIMPSE_Q, None);
        put_linear(&mut w, &self.glimpse_k, names::GLIMPSE_K, None);
        put_linear(&mut w, &self.glimpse_v, names::GLIMPSE_V, None);
        put_linear(&mut w, &self.glimpse_o, names::GLIMPSE_O, None);
        put_linear(&mut w, &self.pointer_q, names::POINTER_Q, None);
        put_linear(&mut w, &self.pointer_k, names::POINTER_K, None);
        put_linear(&mut w, &self.amount_g, names::AMOUNT_G, None);
        put_linear(
            &mut w,
            &self.amount_n,
            names::AMOUNT_N,
            Some(names::AMOUNT_B),
        );
        put_linear(
            &mut w,
            &self.amount_o,
            names::AMOUNT_O,
            Some(names::AMOUNT_OB),
        );
        w
    }
}

impl Critic {
    pub fn new(width: usize, hidden: usize, device: &Device) -> Self {
        Critic {
            graph: linear(width, hidden, true, device),
            context: linear(CONTEXT_FEATURES, hidden, false, device),
            out: linear(hidden, 1, true, device),
        }
    }

    /// The value `[B]` of episodes with graph embeddings `[B, d]` and first contexts `[B, 7]`.
    pub fn forward(&self, graph: Tensor<2>, context: Tensor<2>) -> Tensor<1> {
        self.out
            .forward(relu(
                self.graph.forward(graph) + self.context.forward(context),
            ))
            .squeeze_dim::<1>(1)
    }
}

pub(crate) fn values(t: Tensor<1>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().unwrap_or_default()
}

pub(crate) fn put(w: &mut Weights, name: &str, dims: Vec<usize>, data: Vec<f32>) {
    w.tensors.insert(name.to_string(), (dims, data));
}

pub(crate) fn put_linear(w: &mut Weights, l: &Linear, weight: &str, bias: Option<&str>) {
    let t = l.weight.val();
    let dims = t.dims().to_vec();
    put(
        w,
        weight,
        dims,
        t.into_data().try_to_vec::<f32>().unwrap_or_default(),
    );
    if let (Some(name), Some(b)) = (bias, &l.bias) {
        let t = b.val();
        put(w, name, t.dims().to_vec(), values(t));
    }
}

pub(crate) fn put_batch_norm(w: &mut Weights, bn: &BatchNorm, scale: &str, shift: &str) {
    let gamma = values(bn.gamma.val());
    let beta = values(bn.beta.val());
    let mean = values(bn.running_mean.value());
    let var = values(bn.running_var.value());
    let eps = bn.epsilon;
    let s: Vec<f32> = gamma
        .iter()
        .zip(&var)
        .map(|(&g, &v)| (g as f64 / (v as f64 + eps).sqrt()) as f32)
        .collect();
    let t: Vec<f32> = beta
        .iter()
        .zip(&mean)
        .zip(&s)
        .map(|((&b, &m), &s)| b - m * s)
        .collect();
    put(w, scale, vec![s.len()], s);
    put(w, shift, vec![t.len()], t);
}
