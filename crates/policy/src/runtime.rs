//! The route policy's two ONNX graphs (`crate::contract`) on the graph core of
//! [`crate::graph`]: the encoder run once per episode, the decoder step once per decision.
//! A malformed file, one that breaks the I/O contract, or inputs of the wrong length are
//! a one-line [`PolicyError`], never a panic.

use tract_onnx::prelude::*;

use crate::contract::{decoder, encoder, CONTEXT_FEATURES, DYNAMIC_FEATURES, STATIC_FEATURES};
pub use crate::graph::PolicyError;
use crate::graph::{input, output, plain_f32, positive, run, same_width, Dim, Graph, Plan, Runner};

/// The learned policy: the encoder and the decoder step, run by tract.
#[derive(Debug)]
pub struct Policy {
    encoder: Plan,
    decoder: Plan,
    width: usize,
    levels: usize,
}

/// An episode's encoding: the node embeddings, kept as tract's value so each step hands
/// them to the decoder without a copy, and the graph embedding (the GRU's first state).
#[derive(Debug, Clone)]
pub struct Encoded {
    batch: usize,
    nodes: usize,
    embeddings: TValue,
    /// `[batch x d]`, row-major.
    pub graph_embedding: Vec<f32>,
}

impl Encoded {
    /// Episodes in the batch, `B`.
    pub fn batch(&self) -> usize {
        self.batch
    }

    /// Nodes per episode, `N` (go home plus the regions, padded).
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// This encoding repeated `copies` times along the batch: the encoder treats episodes
    /// independently, so `B` episodes of one instance need only one encoder run.
    pub fn tiled(&self, copies: usize) -> Result<Encoded, PolicyError> {
        let embeddings = self.embeddings();
        let per = embeddings.len();
        let mut data = Vec::with_capacity(per * copies);
        for _ in 0..copies {
            data.extend_from_slice(embeddings);
        }
        let mut shape: Vec<usize> = self.embeddings.shape().to_vec();
        if let Some(b) = shape.first_mut() {
            *b *= copies;
        }
        Ok(Encoded {
            batch: self.batch * copies,
            nodes: self.nodes,
            embeddings: input(encoder::EMBEDDINGS, &shape, &data)?,
            graph_embedding: self.graph_embedding.repeat(copies),
        })
    }

    /// The node embeddings `[batch x nodes x d]`, row-major.
    pub fn embeddings(&self) -> &[f32] {
        // `Policy::encode` made sure this is a plain f32 tensor of the right length.
        plain_f32(&self.embeddings).unwrap_or(&[])
    }
}

/// One decoder step's outputs, row-major.
#[derive(Debug, Clone, PartialEq)]
pub struct StepOutput {
    /// `[batch x nodes]`; masked nodes near [`crate::contract::MASKED_LOGIT`].
    pub node_log_probs: Vec<f32>,
    /// `[batch x nodes x levels]`.
    pub level_log_probs: Vec<f32>,
    /// `[batch x d]`, the GRU state for the next step.
    pub hidden: Vec<f32>,
}

impl Policy {
    /// Loads the encoder and decoder step from their ONNX bytes, checking both against
    /// the contract (names and order, element types, feature dims, one width `d`, fixed
    /// `K`) and optimizing them for any `B` and `N`.
    pub fn from_onnx(encoder: &[u8], decoder: &[u8]) -> Result<Policy, PolicyError> {
        use Dim::{Fixed, Symbolic};
        let enc = Graph::load(
            "encoder",
            encoder,
            &[encoder::STATIC],
            &[encoder::EMBEDDINGS, encoder::GRAPH_EMBEDDING],
        )?;
        let static_dims = [Symbolic, Symbolic, Fixed(STATIC_FEATURES)];
        enc.input(0, encoder::STATIC, &static_dims)?;
        let width = enc.width(true, 0, encoder::EMBEDDINGS)?;
        let d = Fixed(width);
        enc.output(1, encoder::GRAPH_EMBEDDING, &[Symbolic, d])?;

        let dec = Graph::load("decoder", decoder, &decoder::INPUTS, &decoder::OUTPUTS)?;
        same_width("decoder", dec.width(false, 0, decoder::EMBEDDINGS)?, width)?;
        let (f32_, bool_) = (f32::datum_type(), bool::datum_type());
        let inputs: [(&str, DatumType, &[Dim]); 5] = [
            (
                decoder::DYNAMIC,
                f32_,
                &[Symbolic, Symbolic, Fixed(DYNAMIC_FEATURES)],
            ),
            (decoder::CONTEXT, f32_, &[Symbolic, Fixed(CONTEXT_FEATURES)]),
            (decoder::LAST, f32_, &[Symbolic, Symbolic]),
            (decoder::HIDDEN, f32_, &[Symbolic, d]),
            (decoder::MASK, bool_, &[Symbolic, Symbolic]),
        ];
        for (ix, (name, datum, dims)) in inputs.into_iter().enumerate() {
            dec.check(false, ix + 1, name, datum, dims)?;
        }
        dec.output(0, decoder::NODE_LOG_PROBS, &[Symbolic, Symbolic])?;
        let levels = dec.width(true, 1, decoder::LEVEL_LOG_PROBS)?;
        dec.output(2, decoder::HIDDEN_NEXT, &[Symbolic, d])?;

        Ok(Policy {
            encoder: enc.into_plan()?,
            decoder: dec.into_plan()?,
            width,
            levels,
        })
    }

    /// The embedding width `d`.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The amount levels `K`.
    pub fn levels(&self) -> usize {
        self.levels
    }

    /// Runs the encoder on `static_features` (`[batch x nodes x STATIC_FEATURES]`).
    pub fn encode(
        &self,
        batch: usize,
        nodes: usize,
        static_features: &[f32],
    ) -> Result<Encoded, PolicyError> {
        positive(&[("batch", batch), ("nodes", nodes)])?;
        let s = input(
            encoder::STATIC,
            &[batch, nodes, STATIC_FEATURES],
            static_features,
        )?;
        let mut out = run(&self.encoder, tvec!(s))?;
        let graph_embedding = output(&out, 1, encoder::GRAPH_EMBEDDING, batch * self.width)?;
        // Checked once here so that `Encoded::embeddings` can borrow without failing.
        output(&out, 0, encoder::EMBEDDINGS, batch * nodes * self.width)?;
        let embeddings = out.swap_remove(0);
        Ok(Encoded {
            batch,
            nodes,
            embeddings,
            graph_embedding,
        })
    }

    /// Runs one decoder step for `encoded`'s episodes: `dynamic` `[batch x nodes x
    /// DYNAMIC_FEATURES]`, `context` `[batch x CONTEXT_FEATURES]`, `last` the one-hot
    /// `[batch x nodes]`, `hidden` `[batch x d]` (the graph embedding at the start),
    /// `mask` `[batch x nodes]`, true where a node may be chosen. An episode's many steps
    /// are quicker through a [`Session`].
    pub fn step(
        &self,
        encoded: &Encoded,
        dynamic: &[f32],
        context: &[f32],
        last: &[f32],
        hidden: &[f32],
        mask: &[bool],
    ) -> Result<StepOutput, PolicyError> {
        self.session()?
            .step(encoded, dynamic, context, last, hidden, mask)
    }

    /// A session of decoder steps: tract's run state is kept from step to step, which
    /// halves the cost of a step of an episode's fixed size.
    pub fn session(&self) -> Result<Session<'_>, PolicyError> {
        Ok(Session {
            policy: self,
            state: Runner::new(&self.decoder)?,
        })
    }
}

/// Decoder steps sharing tract's run state (one episode batch, one size).
#[derive(Debug)]
pub struct Session<'p> {
    policy: &'p Policy,
    state: Runner,
}

impl Session<'_> {
    /// [`Policy::step`] through this session's state.
    pub fn step(
        &mut self,
        encoded: &Encoded,
        dynamic: &[f32],
        context: &[f32],
        last: &[f32],
        hidden: &[f32],
        mask: &[bool],
    ) -> Result<StepOutput, PolicyError> {
        let (b, n, d) = (encoded.batch, encoded.nodes, self.policy.width);
        // An encoding of another policy would otherwise fail deep inside tract.
        if encoded.embeddings.shape() != [b, n, d] {
            return Err(PolicyError::Run(format!(
                "the embeddings have shape {:?}, this policy takes [{b}, {n}, {d}]",
                encoded.embeddings.shape()
            )));
        }
        let inputs = tvec!(
            encoded.embeddings.clone(),
            input(decoder::DYNAMIC, &[b, n, DYNAMIC_FEATURES], dynamic)?,
            input(decoder::CONTEXT, &[b, CONTEXT_FEATURES], context)?,
            input(decoder::LAST, &[b, n], last)?,
            input(decoder::HIDDEN, &[b, d], hidden)?,
            input(decoder::MASK, &[b, n], mask)?,
        );
        let out = self.state.run(inputs)?;
        Ok(StepOutput {
            node_log_probs: output(&out, 0, decoder::NODE_LOG_PROBS, b * n)?,
            level_log_probs: output(
                &out,
                1,
                decoder::LEVEL_LOG_PROBS,
                b * n * self.policy.levels,
            )?,
            hidden: output(&out, 2, decoder::HIDDEN_NEXT, b * d)?,
        })
    }
}
