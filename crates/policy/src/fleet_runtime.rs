//! A fleet model's three ONNX graphs (`crate::fleet_contract`) on the graph core of
//! [`crate::graph`]: the encoder run once per episode batch, the decoder step once per
//! fleet decision and the levels step after it, through a [`FleetSession`] that keeps
//! tract's states between steps. A file that breaks the contract or inputs of the wrong
//! length are a one-line [`PolicyError`], as for the BFPRL policy.

use tract_onnx::prelude::*;

use crate::fleet_contract::{
    agent_codes, decoder, encoder, levels, FleetModel, DYNAMIC_FEATURES, FLEET_CONTEXT_FEATURES,
    STATIC_FEATURES,
};
use crate::graph::{
    checked_output, input, output, positive, run, same_width, Dim, Graph, Plan, PolicyError, Runner,
};

/// A fleet model, loaded.
#[derive(Debug)]
pub struct FleetPolicy {
    model: FleetModel,
    encoder: Plan,
    decoder: Plan,
    level_step: Plan,
    width: usize,
    amount_hidden: usize,
    levels: usize,
}

/// An episode batch's encoding: the encoder's outputs, kept as tract's values.
#[derive(Debug, Clone)]
pub struct FleetEncoded {
    batch: usize,
    agents: usize,
    nodes: usize,
    values: TVec<TValue>,
}

impl FleetEncoded {
    pub fn batch(&self) -> usize {
        self.batch
    }
    pub fn agents(&self) -> usize {
        self.agents
    }
    pub fn nodes(&self) -> usize {
        self.nodes
    }
}

/// One decoder step's outputs: the node scores row-major, and what the levels step
/// after it takes (kept as tract's values).
#[derive(Debug, Clone)]
pub struct FleetStepOutput {
    /// `[B x M x N]`.
    pub node_log_probs: Vec<f32>,
    amount_query: TValue,
    dynamic: TValue,
}

impl FleetPolicy {
    /// Loads `model`'s encoder, decoder step and levels step from their ONNX bytes,
    /// checked against the contract (names and order, element types, feature dims, one
    /// width `d`, one amount width `A`).
    pub fn from_onnx(
        model: FleetModel,
        encoder: &[u8],
        decoder: &[u8],
        level_step: &[u8],
    ) -> Result<FleetPolicy, PolicyError> {
        use Dim::{Fixed, Symbolic};
        let enc = Graph::load(
            "encoder",
            encoder,
            &model.encoder_inputs(),
            &model.encoder_outputs(),
        )?;
        let static_dims = [Symbolic, Symbolic, Fixed(STATIC_FEATURES)];
        enc.input(0, encoder::STATIC, &static_dims)?;
        let width = enc.width(true, 0, encoder::NODE_EMBEDDINGS)?;
        let per_node = [Symbolic, Symbolic, Fixed(width)];
        for (ix, name) in encoder::OUTPUTS.iter().enumerate().skip(1).take(3) {
            enc.output(ix, name, &per_node)?;
        }
        let amount_hidden = enc.width(true, 4, encoder::AMOUNT_KEYS)?;
        if model.agent_tokens {
            enc.input(1, encoder::AGENT_CODES, &per_node)?;
            enc.output(5, encoder::AGENT_EMBEDDINGS, &per_node)?;
        }
        let dec = Graph::load(
            "decoder",
            decoder,
            &model.decoder_inputs(),
            &decoder::OUTPUTS,
        )?;
        let first = model.encoder_outputs().len();
        let (f32_, bool_) = (f32::datum_type(), bool::datum_type());
        let per_agent_node = [Symbolic, Symbolic, Symbolic];
        let step_inputs: [(&str, DatumType, &[Dim]); 4] = [
            (
                decoder::DYNAMIC,
                f32_,
                &[Symbolic, Symbolic, Symbolic, Fixed(DYNAMIC_FEATURES)],
            ),
            (
                decoder::CONTEXT,
                f32_,
                &[Symbolic, Symbolic, Fixed(FLEET_CONTEXT_FEATURES)],
            ),
            (decoder::LAST, f32_, &per_agent_node),
            (decoder::MASK, bool_, &per_agent_node),
        ];
        for (ix, (name, datum, dims)) in step_inputs.into_iter().enumerate() {
            dec.check(false, first + ix, name, datum, dims)?;
        }
        same_width(
            "decoder",
            dec.width(false, 0, encoder::NODE_EMBEDDINGS)?,
            width,
        )?;
        dec.output(0, decoder::NODE_LOG_PROBS, &per_agent_node)?;
        let per_agent_amount = [Symbolic, Symbolic, Fixed(amount_hidden)];
        dec.output(1, decoder::AMOUNT_QUERY, &per_agent_amount)?;
        let lev = Graph::load("levels", level_step, &levels::INPUTS, &levels::OUTPUTS)?;
        let level_inputs: [&[Dim]; 4] = [
            &per_agent_amount,
            &per_agent_amount,
            &[Symbolic, Symbolic, Symbolic, Fixed(DYNAMIC_FEATURES)],
            &per_agent_node,
        ];
        for (ix, (name, dims)) in levels::INPUTS.iter().zip(level_inputs).enumerate() {
            lev.input(ix, name, dims)?;
        }
        let levels = lev.width(true, 0, levels::LEVEL_LOG_PROBS)?;
        Ok(FleetPolicy {
            model,
            encoder: enc.into_plan()?,
            decoder: dec.into_plan()?,
            level_step: lev.into_plan()?,
            width,
            amount_hidden,
            levels,
        })
    }

    pub fn model(&self) -> FleetModel {
        self.model
    }

    /// The embedding width `d`.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The amount levels `K`.
    pub fn levels(&self) -> usize {
        self.levels
    }

    /// Runs the encoder on `static_features` (`[batch x nodes x STATIC_FEATURES]`) for a
    /// fleet of `agents`.
    pub fn encode(
        &self,
        batch: usize,
        agents: usize,
        nodes: usize,
        static_features: &[f32],
    ) -> Result<FleetEncoded, PolicyError> {
        positive(&[("batch", batch), ("agents", agents), ("nodes", nodes)])?;
        let mut inputs = tvec!(input(
            encoder::STATIC,
            &[batch, nodes, STATIC_FEATURES],
            static_features,
        )?);
        if self.model.agent_tokens {
            inputs.push(input(
                encoder::AGENT_CODES,
                &[batch, agents, self.width],
                &agent_codes(batch, agents, self.width),
            )?);
        }
        let values = run(&self.encoder, inputs)?;
        let d = self.width;
        let mut lens = vec![batch * nodes * d; 4];
        lens.push(batch * nodes * self.amount_hidden);
        if self.model.agent_tokens {
            lens.push(batch * agents * d);
        }
        for (ix, (name, len)) in self.model.encoder_outputs().iter().zip(lens).enumerate() {
            output(&values, ix, name, len)?;
        }
        Ok(FleetEncoded {
            batch,
            agents,
            nodes,
            values,
        })
    }

    /// A session of decoder and levels steps over one encoding's size.
    pub fn session(&self) -> Result<FleetSession<'_>, PolicyError> {
        Ok(FleetSession {
            policy: self,
            state: Runner::new(&self.decoder)?,
            level_state: Runner::new(&self.level_step)?,
        })
    }
}

/// Decoder and levels steps sharing tract's run states.
#[derive(Debug)]
pub struct FleetSession<'p> {
    policy: &'p FleetPolicy,
    state: Runner,
    level_state: Runner,
}

impl FleetSession<'_> {
    /// One decoder step: `dynamic` `[B x M x N x 4]`, `context` `[B x M x 9]`, `last` the
    /// one-hot `[B x M x N]`, `mask` `[B x M x N]`.
    pub fn step(
        &mut self,
        encoded: &FleetEncoded,
        dynamic: &[f32],
        context: &[f32],
        last: &[f32],
        mask: &[bool],
    ) -> Result<FleetStepOutput, PolicyError> {
        let (b, m, n) = (encoded.batch, encoded.agents, encoded.nodes);
        if encoded.values.len() != self.policy.model.encoder_outputs().len() {
            return Err(PolicyError::Run(format!(
                "the encoding is not {}'s",
                self.policy.model.name
            )));
        }
        let dynamic = input(decoder::DYNAMIC, &[b, m, n, DYNAMIC_FEATURES], dynamic)?;
        let mut inputs: TVec<TValue> = encoded.values.iter().cloned().collect();
        inputs.extend([
            dynamic.clone(),
            input(decoder::CONTEXT, &[b, m, FLEET_CONTEXT_FEATURES], context)?,
            input(decoder::LAST, &[b, m, n], last)?,
            input(decoder::MASK, &[b, m, n], mask)?,
        ]);
        let out = self.state.run(inputs)?;
        // Checked in place: the levels step takes it as it is.
        checked_output(
            &out,
            1,
            decoder::AMOUNT_QUERY,
            b * m * self.policy.amount_hidden,
        )?;
        Ok(FleetStepOutput {
            node_log_probs: output(&out, 0, decoder::NODE_LOG_PROBS, b * m * n)?,
            amount_query: out[1].clone(),
            dynamic,
        })
    }

    /// The levels step after `step`'s decision: the amount levels' log-probabilities
    /// `[B x M x K]` at the nodes of `chosen` (one-hot `[B x M x N]`).
    pub fn levels(
        &mut self,
        encoded: &FleetEncoded,
        step: &FleetStepOutput,
        chosen: &[f32],
    ) -> Result<Vec<f32>, PolicyError> {
        let (b, m, n) = (encoded.batch, encoded.agents, encoded.nodes);
        let amount_keys = encoder::OUTPUTS
            .iter()
            .position(|&name| name == encoder::AMOUNT_KEYS)
            .and_then(|ix| encoded.values.get(ix))
            .ok_or_else(|| PolicyError::Run("the encoding has no amount_keys".to_string()))?;
        let inputs = tvec!(
            step.amount_query.clone(),
            amount_keys.clone(),
            step.dynamic.clone(),
            input(levels::CHOSEN, &[b, m, n], chosen)?,
        );
        let out = self.level_state.run(inputs)?;
        output(&out, 0, levels::LEVEL_LOG_PROBS, b * m * self.policy.levels)
    }
}
