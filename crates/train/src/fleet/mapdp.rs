//! MAPDP in burn (Zong et al., AAAI 2022, as `docs/BASELINES.md` adapts it to RAMP): the
//! paired context embedding (every region paired with the landing site), a shared
//! Transformer encoder, agent queries with the communication embedding (the fleet's
//! pooled state beside each agent's own), the shared pointer head, and the centralised
//! critic of its cooperative A2C.

use burn::module::Module;
use burn::nn::Linear;
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor};
use sward_policy::fleet_contract::{
    FleetModel, Shape, FLEET_CONTEXT_FEATURES, MAPDP, STATIC_FEATURES,
};

use super::model::{put_named, FleetNet, Head, Keys};
use crate::export::policy::Weights;
use crate::model::{linear, EncoderLayer};

#[derive(Module, Debug)]
pub struct MapdpNet {
    embed: Linear,
    land: Linear,
    pair: Linear,
    pair_land: Linear,
    layers: Vec<EncoderLayer>,
    q_cur: Linear,
    q_own: Linear,
    q_fleet: Linear,
    head: Head,
    /// The sizes it was made with (not a parameter: no record holds it).
    #[module(skip)]
    shape: Shape,
}

impl MapdpNet {
    pub fn new(shape: &Shape, device: &Device) -> Self {
        let d = shape.width;
        MapdpNet {
            embed: linear(STATIC_FEATURES, d, true, device),
            land: linear(d, d, true, device),
            pair: linear(d, d, true, device),
            pair_land: linear(d, d, false, device),
            layers: (0..shape.layers)
                .map(|_| EncoderLayer::new(shape, device))
                .collect(),
            q_cur: linear(d, d, false, device),
            q_own: linear(FLEET_CONTEXT_FEATURES, d, true, device),
            q_fleet: linear(FLEET_CONTEXT_FEATURES, d, false, device),
            head: Head::new(shape, device),
            shape: *shape,
        }
    }
}

/// The agent's current node embedding, `last · E`: `[B, M, N] x [B, N, d]`.
pub fn current(keys: &Keys, last: Tensor<3>) -> Tensor<3> {
    last.matmul(keys.node_embeddings.clone())
}

impl FleetNet for MapdpNet {
    fn model(&self) -> FleetModel {
        MAPDP
    }

    fn shape(&self) -> Shape {
        self.shape
    }

    fn encode(&self, static_features: Tensor<3>, _agents: usize) -> Keys {
        let [b, n, _] = static_features.dims();
        let h = self.embed.forward(static_features);
        let h0 = h.clone().slice([0..b, 0..1]);
        let regions = h.slice([0..b, 1..n]);
        let paired = self.pair.forward(regions) + self.pair_land.forward(h0.clone());
        let mut x = Tensor::cat(vec![self.land.forward(h0), paired], 1);
        for layer in &self.layers {
            x = layer.forward(x, self.shape.heads);
        }
        self.head.keys(x, None)
    }

    fn query(&self, keys: &Keys, context: Tensor<3>, last: Tensor<3>) -> Tensor<3> {
        let fleet = self.q_fleet.forward(context.clone()).mean_dim(1);
        self.q_cur.forward(current(keys, last)) + self.q_own.forward(context) + fleet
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
            (&self.embed, "embed"),
            (&self.land, "land"),
            (&self.pair, "pair"),
            (&self.pair_land, "pair_land"),
            (&self.q_cur, "query.cur"),
            (&self.q_own, "query.own"),
            (&self.q_fleet, "query.fleet"),
        ] {
            put_named(&mut w, l, name);
        }
        for (i, layer) in self.layers.iter().enumerate() {
            layer.put_weights(&mut w, i);
        }
        self.head.put_weights(&mut w);
        w
    }
}

/// The centralised critic of cooperative A2C: the value of the fleet's state at a step
/// from the episode's graph embedding and the agents' contexts pooled by mean and max.
#[derive(Module, Debug)]
pub struct FleetCritic {
    graph: Linear,
    mean: Linear,
    max: Linear,
    out: Linear,
}

impl FleetCritic {
    pub fn new(width: usize, hidden: usize, device: &Device) -> Self {
        FleetCritic {
            graph: linear(width, hidden, true, device),
            mean: linear(FLEET_CONTEXT_FEATURES, hidden, false, device),
            max: linear(FLEET_CONTEXT_FEATURES, hidden, false, device),
            out: linear(hidden, 1, true, device),
        }
    }

    /// `[B]` values of graph embeddings `[B, d]` and contexts `[B, M, 9]`.
    pub fn forward(&self, graph: Tensor<2>, context: Tensor<3>) -> Tensor<1> {
        let mean = context.clone().mean_dim(1).squeeze_dim::<2>(1);
        let max = context.max_dim(1).squeeze_dim::<2>(1);
        self.out
            .forward(relu(
                self.graph.forward(graph) + self.mean.forward(mean) + self.max.forward(max),
            ))
            .squeeze_dim::<1>(1)
    }
}
