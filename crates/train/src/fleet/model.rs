//! What the two fleet networks share, in burn: the decoder head of
//! `sward_policy::fleet_contract` (precomputed node keys, each agent's dynamic features
//! added per step, a masked multi-head glimpse, the tanh-clipped pointer and the amount
//! head), RMS normalization, and [`FleetNet`], the interface that rollouts, training and
//! export use whichever model it is.

use burn::module::Module;
use burn::nn::{Linear, RmsNorm, RmsNormConfig};
use burn::tensor::activation::{log_softmax, relu};
use burn::tensor::{Bool, Device, Tensor};
use sward_policy::fleet_contract::{
    FleetModel, Shape, CLIP, DYNAMIC_FEATURES, MASKED_LOGIT, RMS_EPS,
};

use crate::export::policy::Weights;
use crate::model::{attention, linear, put, put_linear, values};

/// The node keys of an episode, computed once by the encoder.
#[derive(Debug, Clone)]
pub struct Keys {
    /// `[B, N, d]`.
    pub node_embeddings: Tensor<3>,
    /// `[B, N, d]` each.
    pub glimpse_keys: Tensor<3>,
    pub glimpse_values: Tensor<3>,
    pub pointer_keys: Tensor<3>,
    /// `[B, N, A]`.
    pub amount_keys: Tensor<3>,
    /// `[B, M, d]` (CAMP only).
    pub agent_embeddings: Option<Tensor<3>>,
    /// `[B, d]`: the mean node embedding (MAPDP's critic reads it; not exported).
    pub graph: Tensor<2>,
}

/// One decoder step's scores.
#[derive(Debug, Clone)]
pub struct FleetStep {
    /// `[B, M, N]`.
    pub node_log_probs: Tensor<3>,
    /// `[B, M, N, K]`.
    pub level_log_probs: Tensor<4>,
}

/// A fleet network: encoder and decoder step, and its weights under the exporter's names.
pub trait FleetNet: Module + Sized {
    /// Which model it is.
    fn model(&self) -> FleetModel;
    fn shape(&self) -> Shape;
    /// Encodes static features `[B, N, 4]` for `agents` agents.
    fn encode(&self, static_features: Tensor<3>, agents: usize) -> Keys;
    /// The agents' queries `[B, M, d]` from the context `[B, M, 9]` and `last` `[B, M, N]`.
    fn query(&self, keys: &Keys, context: Tensor<3>, last: Tensor<3>) -> Tensor<3>;
    /// The shared head.
    fn head(&self) -> &Head;
    /// The weights, named as the exporter reads them.
    fn to_weights(&self) -> Weights;

    /// One decoder step (the contract's equations).
    fn step(
        &self,
        keys: &Keys,
        dynamic: Tensor<4>,
        context: Tensor<3>,
        last: Tensor<3>,
        allowed: Tensor<3, Bool>,
    ) -> FleetStep {
        let q = self.query(keys, context, last);
        self.head().scores(keys, q, dynamic, allowed)
    }
}

/// The decoder head shared by both models.
#[derive(Module, Debug)]
pub struct Head {
    glimpse_k: Linear,
    glimpse_v: Linear,
    pointer_k: Linear,
    amount_n: Linear,
    dynamic_gk: Linear,
    dynamic_gv: Linear,
    dynamic_pk: Linear,
    dynamic_a: Linear,
    glimpse_q: Linear,
    glimpse_o: Linear,
    pointer_q: Linear,
    amount_g: Linear,
    amount_o: Linear,
    width: usize,
    heads: usize,
}

/// Adds `[B, N, c]` (broadcast over agents) to `[B, M, N, c]`.
fn plus_agents(per_node: Tensor<3>, per_agent: Tensor<4>) -> Tensor<4> {
    per_agent + per_node.unsqueeze_dim::<4>(1)
}

impl Head {
    pub fn new(shape: &Shape, device: &Device) -> Self {
        let (d, a) = (shape.width, shape.amount_hidden);
        Head {
            glimpse_k: linear(d, d, false, device),
            glimpse_v: linear(d, d, false, device),
            pointer_k: linear(d, d, false, device),
            amount_n: linear(d, a, false, device),
            dynamic_gk: linear(DYNAMIC_FEATURES, d, false, device),
            dynamic_gv: linear(DYNAMIC_FEATURES, d, false, device),
            dynamic_pk: linear(DYNAMIC_FEATURES, d, false, device),
            dynamic_a: linear(DYNAMIC_FEATURES, a, false, device),
            glimpse_q: linear(d, d, false, device),
            glimpse_o: linear(d, d, false, device),
            pointer_q: linear(d, d, false, device),
            amount_g: linear(d, a, true, device),
            amount_o: linear(a, shape.levels, true, device),
            width: d,
            heads: shape.heads,
        }
    }

    /// The encoder's projections of the node embeddings.
    pub fn keys(&self, node_embeddings: Tensor<3>, agent_embeddings: Option<Tensor<3>>) -> Keys {
        let graph = node_embeddings.clone().mean_dim(1).squeeze_dim::<2>(1);
        Keys {
            glimpse_keys: self.glimpse_k.forward(node_embeddings.clone()),
            glimpse_values: self.glimpse_v.forward(node_embeddings.clone()),
            pointer_keys: self.pointer_k.forward(node_embeddings.clone()),
            amount_keys: self.amount_n.forward(node_embeddings.clone()),
            node_embeddings,
            agent_embeddings,
            graph,
        }
    }

    /// The node and level log-probabilities of queries `q` `[B, M, d]`.
    pub fn scores(
        &self,
        keys: &Keys,
        q: Tensor<3>,
        dynamic: Tensor<4>,
        allowed: Tensor<3, Bool>,
    ) -> FleetStep {
        let [b, m, n, _] = dynamic.dims();
        let d = self.width;
        let flat = |t: Tensor<4>| {
            let c = t.dims()[3];
            t.reshape([b * m, n, c])
        };
        let kg = flat(plus_agents(
            keys.glimpse_keys.clone(),
            self.dynamic_gk.forward(dynamic.clone()),
        ));
        let vg = flat(plus_agents(
            keys.glimpse_values.clone(),
            self.dynamic_gv.forward(dynamic.clone()),
        ));
        let kp = flat(plus_agents(
            keys.pointer_keys.clone(),
            self.dynamic_pk.forward(dynamic.clone()),
        ));
        let an = plus_agents(keys.amount_keys.clone(), self.dynamic_a.forward(dynamic));
        let allowed_flat = allowed.clone().reshape([b * m, n]);
        let gq = self.glimpse_q.forward(q).reshape([b * m, 1, d]);
        let g = self
            .glimpse_o
            .forward(attention(gq, kg, vg, self.heads, Some(allowed_flat)));
        let logits = self
            .pointer_q
            .forward(g.clone())
            .matmul(kp.transpose())
            .div_scalar((d as f32).sqrt())
            .tanh()
            .mul_scalar(CLIP)
            .reshape([b, m, n])
            .mask_fill(allowed.bool_not(), MASKED_LOGIT);
        let g = g.reshape([b, m, 1, d]);
        let amount = self.amount_o.forward(relu(self.amount_g.forward(g) + an));
        FleetStep {
            node_log_probs: log_softmax(logits, 2),
            level_log_probs: log_softmax(amount, 3),
        }
    }

    pub fn put_weights(&self, w: &mut Weights) {
        for (l, name) in [
            (&self.glimpse_k, "head.glimpse_k"),
            (&self.glimpse_v, "head.glimpse_v"),
            (&self.pointer_k, "head.pointer_k"),
            (&self.amount_n, "head.amount_n"),
            (&self.dynamic_gk, "head.dynamic_gk"),
            (&self.dynamic_gv, "head.dynamic_gv"),
            (&self.dynamic_pk, "head.dynamic_pk"),
            (&self.dynamic_a, "head.dynamic_a"),
            (&self.glimpse_q, "head.glimpse_q"),
            (&self.glimpse_o, "head.glimpse_o"),
            (&self.pointer_q, "head.pointer_q"),
            (&self.amount_g, "head.amount_g"),
            (&self.amount_o, "head.amount_o"),
        ] {
            put_named(w, l, name);
        }
    }
}

/// `name.weight` and, if the layer has one, `name.bias`.
pub fn put_named(w: &mut Weights, l: &Linear, name: &str) {
    put_linear(
        w,
        l,
        &format!("{name}.weight"),
        Some(&format!("{name}.bias")),
    );
}

/// RMS normalization with the contract's `eps`.
pub fn rms(d: usize, device: &Device) -> RmsNorm {
    RmsNormConfig::new(d)
        .with_epsilon(RMS_EPS as f64)
        .init(device)
}

/// `name.gain`.
pub fn put_rms(w: &mut Weights, norm: &RmsNorm, name: &str) {
    let g = values(norm.gamma.val());
    put(w, &format!("{name}.gain"), vec![g.len()], g);
}
