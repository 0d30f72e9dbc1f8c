//! CAMP in burn (Hua, Berto et al., AAMAS 2025, as `docs/BASELINES.md` adapts it to RAMP):
//! agent tokens with sinusoidal agent codes beside the node tokens, a pre-norm RMS
//! Transformer over both, agent queries from the agent's embedding, its current node and
//! its state, one communication layer of attention across the agents at every step, and
//! the shared pointer head.

use burn::module::Module;
use burn::nn::{Linear, RmsNorm};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor, TensorData};
use sward_policy::fleet_contract::{
    agent_codes, FleetModel, Shape, CAMP, FLEET_CONTEXT_FEATURES, STATIC_FEATURES,
};

use super::mapdp::current;
use super::model::{put_named, put_rms, rms, FleetNet, Head, Keys};
use crate::export::policy::Weights;
use crate::model::{attention, linear};

/// A pre-norm Transformer block over one or two token streams.
#[derive(Module, Debug)]
pub struct CampLayer {
    norm1: RmsNorm,
    wq: Linear,
    wk: Linear,
    wv: Linear,
    wo: Linear,
    norm2: RmsNorm,
    ff1: Linear,
    ff2: Linear,
}

impl CampLayer {
    fn new(shape: &Shape, device: &Device) -> Self {
        let d = shape.width;
        CampLayer {
            norm1: rms(d, device),
            wq: linear(d, d, false, device),
            wk: linear(d, d, false, device),
            wv: linear(d, d, false, device),
            wo: linear(d, d, true, device),
            norm2: rms(d, device),
            ff1: linear(d, shape.feed_forward, true, device),
            ff2: linear(shape.feed_forward, d, true, device),
        }
    }

    fn feed_forward(&self, x: Tensor<3>) -> Tensor<3> {
        let f = self
            .ff2
            .forward(relu(self.ff1.forward(self.norm2.forward(x.clone()))));
        x + f
    }

    /// Both streams attend to the tokens of both.
    fn forward_pair(&self, a: Tensor<3>, h: Tensor<3>, heads: usize) -> (Tensor<3>, Tensor<3>) {
        let (na, nh) = (self.norm1.forward(a.clone()), self.norm1.forward(h.clone()));
        let tokens = Tensor::cat(vec![na.clone(), nh.clone()], 1);
        let k = self.wk.forward(tokens.clone());
        let v = self.wv.forward(tokens);
        let a = a + self.wo.forward(attention(
            self.wq.forward(na),
            k.clone(),
            v.clone(),
            heads,
            None,
        ));
        let h = h + self
            .wo
            .forward(attention(self.wq.forward(nh), k, v, heads, None));
        (self.feed_forward(a), self.feed_forward(h))
    }

    /// One stream attends to itself.
    fn forward_self(&self, x: Tensor<3>, heads: usize) -> Tensor<3> {
        let n = self.norm1.forward(x.clone());
        let a = attention(
            self.wq.forward(n.clone()),
            self.wk.forward(n.clone()),
            self.wv.forward(n),
            heads,
            None,
        );
        self.feed_forward(x + self.wo.forward(a))
    }

    fn put_weights(&self, w: &mut Weights, prefix: &str) {
        put_rms(w, &self.norm1, &format!("{prefix}.norm1"));
        put_rms(w, &self.norm2, &format!("{prefix}.norm2"));
        for (l, name) in [
            (&self.wq, "wq"),
            (&self.wk, "wk"),
            (&self.wv, "wv"),
            (&self.wo, "wo"),
            (&self.ff1, "ff1"),
            (&self.ff2, "ff2"),
        ] {
            put_named(w, l, &format!("{prefix}.{name}"));
        }
    }
}

#[derive(Module, Debug)]
pub struct CampNet {
    agent: Linear,
    embed: Linear,
    layers: Vec<CampLayer>,
    out_norm: RmsNorm,
    q_cur: Linear,
    q_agent: Linear,
    q_own: Linear,
    communication: CampLayer,
    head: Head,
    /// The sizes it was made with (not a parameter: no record holds it).
    #[module(skip)]
    shape: Shape,
}

impl CampNet {
    pub fn new(shape: &Shape, device: &Device) -> Self {
        let d = shape.width;
        CampNet {
            agent: linear(d, d, true, device),
            embed: linear(STATIC_FEATURES, d, false, device),
            layers: (0..shape.layers)
                .map(|_| CampLayer::new(shape, device))
                .collect(),
            out_norm: rms(d, device),
            q_cur: linear(d, d, false, device),
            q_agent: linear(d, d, false, device),
            q_own: linear(FLEET_CONTEXT_FEATURES, d, true, device),
            communication: CampLayer::new(shape, device),
            head: Head::new(shape, device),
            shape: *shape,
        }
    }
}

impl FleetNet for CampNet {
    fn model(&self) -> FleetModel {
        CAMP
    }

    fn shape(&self) -> Shape {
        self.shape
    }

    fn encode(&self, static_features: Tensor<3>, agents: usize) -> Keys {
        let [b, _, _] = static_features.dims();
        let d = self.shape.width;
        let device = static_features.device();
        let codes = Tensor::<3>::from_data(
            TensorData::new(agent_codes(b, agents, d), [b, agents, d]),
            &device,
        );
        let mut a = self.agent.forward(codes);
        let mut h = self.embed.forward(static_features);
        for layer in &self.layers {
            (a, h) = layer.forward_pair(a, h, self.shape.heads);
        }
        let (a, h) = (self.out_norm.forward(a), self.out_norm.forward(h));
        self.head.keys(h, Some(a))
    }

    fn query(&self, keys: &Keys, context: Tensor<3>, last: Tensor<3>) -> Tensor<3> {
        let agents = keys
            .agent_embeddings
            .clone()
            .expect("CAMP's encoder gives agent embeddings");
        let q = self.q_cur.forward(current(keys, last))
            + self.q_agent.forward(agents)
            + self.q_own.forward(context);
        self.communication.forward_self(q, self.shape.heads)
    }

    fn head(&self) -> &Head {
        &self.head
    }

    fn to_weights(&self) -> Weights {
        let mut w = Weights {
            shape: self.shape(),
            tensors: Default::default(),
        };
        for (l, name) in [
            (&self.agent, "agent"),
            (&self.embed, "embed"),
            (&self.q_cur, "query.cur"),
            (&self.q_agent, "query.agent"),
            (&self.q_own, "query.own"),
        ] {
            put_named(&mut w, l, name);
        }
        for (i, layer) in self.layers.iter().enumerate() {
            layer.put_weights(&mut w, &format!("layers.{i}"));
        }
        put_rms(&mut w, &self.out_norm, "out_norm");
        self.communication.put_weights(&mut w, "communication");
        self.head.put_weights(&mut w);
        w
    }
}
