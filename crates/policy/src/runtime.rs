//! Loading the policy's two ONNX graphs with tract and running them: the encoder once per
//! episode, the decoder step once per decision. A malformed file, one that breaks the
//! I/O contract of [`crate::contract`], or inputs of the wrong length are a one-line
//! [`PolicyError`], never a panic. No threads or files: this runs in wasm32 too.

use thiserror::Error;
use tract_onnx::prelude::*;

use crate::contract::{decoder, encoder, CONTEXT_FEATURES, DYNAMIC_FEATURES, STATIC_FEATURES};

/// Why a policy file could not be used, or a step not run.
#[derive(Debug, Error)]
pub enum PolicyError {
    #[error("the policy file is not a usable ONNX model: {0}")]
    Load(String),
    #[error("the policy file does not follow the I/O contract: {0}")]
    Contract(String),
    #[error("running the policy failed: {0}")]
    Run(String),
}

/// tract's error with its causes, on one line (the error type's promise).
pub(crate) fn one_line(e: &TractError) -> String {
    format!("{e:#}").replace('\n', " ")
}

pub(crate) fn load_error(graph: &str) -> impl Fn(TractError) -> PolicyError + '_ {
    move |e| PolicyError::Load(format!("{graph}: {}", one_line(&e)))
}

pub(crate) fn run_error(e: TractError) -> PolicyError {
    PolicyError::Run(one_line(&e))
}

pub(crate) type Plan = std::sync::Arc<TypedRunnableModel>;

/// A dimension the contract expects of a graph input or output.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Dim {
    /// `B` or `N`: must stay symbolic on inputs, so one loaded file serves every size.
    Symbolic,
    /// A fixed size the contract names.
    Fixed(usize),
    /// A fixed size the file chooses (`d`, `K`), read back.
    Chosen,
}

/// One graph, typed, with its inputs' and outputs' names checked against the contract.
pub(crate) struct Graph<'a> {
    what: &'a str,
    model: TypedModel,
}

impl<'a> Graph<'a> {
    pub(crate) fn load(
        what: &'a str,
        bytes: &[u8],
        inputs: &[&str],
        outputs: &[&str],
    ) -> Result<Self, PolicyError> {
        let model = tract_onnx::onnx()
            .model_for_read(&mut &bytes[..])
            .and_then(|m| m.into_typed())
            .map_err(load_error(what))?;
        let graph = Graph { what, model };
        let (got_inputs, got_outputs) = graph.io_names()?;
        if got_inputs != inputs || got_outputs != outputs {
            return Err(PolicyError::Contract(format!(
                "{what}: inputs {got_inputs:?} and outputs {got_outputs:?}, expected {inputs:?} and {outputs:?}"
            )));
        }
        Ok(graph)
    }

    /// The names of the inputs and outputs, in order: the ONNX value names, which tract
    /// keeps as outlet labels (node names differ between exporters).
    fn io_names(&self) -> Result<(Vec<String>, Vec<String>), PolicyError> {
        let m = &self.model;
        let name = |o: &OutletId| {
            m.outlet_label(*o)
                .map_or_else(|| m.node(o.node).name.clone(), str::to_string)
        };
        let inputs = m.input_outlets().map_err(load_error(self.what))?;
        let outputs = m.output_outlets().map_err(load_error(self.what))?;
        Ok((
            inputs.iter().map(name).collect(),
            outputs.iter().map(name).collect(),
        ))
    }

    /// Checks input (`output` false) or output `ix`, named `name`, for element type
    /// `datum` and the dims `want`; returns the sizes of the `Chosen` dims.
    pub(crate) fn check(
        &self,
        output: bool,
        ix: usize,
        name: &str,
        datum: DatumType,
        want: &[Dim],
    ) -> Result<Vec<usize>, PolicyError> {
        let fact = if output {
            self.model.output_fact(ix)
        } else {
            self.model.input_fact(ix)
        }
        .map_err(load_error(self.what))?;
        let dims = fact.shape.dims();
        let bad = |why: String| PolicyError::Contract(format!("{}: {name} {why}", self.what));
        if fact.datum_type != datum {
            return Err(bad(format!(
                "has element type {:?}, expected {datum:?}",
                fact.datum_type
            )));
        }
        if dims.len() != want.len() {
            return Err(bad(format!(
                "has shape {:?}, expected rank {}",
                fact.shape,
                want.len()
            )));
        }
        let mut chosen = Vec::new();
        for (axis, (got, want)) in dims.iter().zip(want).enumerate() {
            let fixed = got.as_i64().and_then(|v| usize::try_from(v).ok());
            match (want, fixed) {
                (Dim::Symbolic, Some(v)) if !output => {
                    return Err(bad(format!(
                        "has dim {axis} fixed to {v}, expected a symbolic size (B or N)"
                    )))
                }
                (Dim::Symbolic, _) => {}
                (Dim::Fixed(n), Some(v)) if v == *n => {}
                (Dim::Fixed(n), _) => {
                    return Err(bad(format!("has dim {axis} {got}, expected {n}")))
                }
                (Dim::Chosen, Some(v)) if v > 0 => chosen.push(v),
                (Dim::Chosen, _) => {
                    return Err(bad(format!(
                        "has dim {axis} {got}, expected a fixed positive size"
                    )))
                }
            }
        }
        Ok(chosen)
    }

    /// The optimized, runnable graph; `B` and `N` stay symbolic and are bound per run.
    pub(crate) fn into_plan(self) -> Result<Plan, PolicyError> {
        self.model
            .into_optimized()
            .and_then(|m| m.into_runnable())
            .map_err(load_error(self.what))
    }
}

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

pub(crate) fn plain_f32(t: &Tensor) -> TractResult<&[f32]> {
    t.try_as_plain_ram()?.as_slice::<f32>()
}

/// A row-major input tensor of `shape`, refused unless `data` has its length.
pub(crate) fn input<T: Datum + Copy>(
    name: &str,
    shape: &[usize],
    data: &[T],
) -> Result<TValue, PolicyError> {
    let want: usize = shape.iter().product();
    if data.len() != want {
        return Err(PolicyError::Run(format!(
            "{name} has {} values, expected {want} ({})",
            data.len(),
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(" x ")
        )));
    }
    Ok(Tensor::from_shape(shape, data)
        .map_err(run_error)?
        .into_tvalue())
}

/// Output `ix` as a vector, checked to hold `len` values.
pub(crate) fn output(
    out: &TVec<TValue>,
    ix: usize,
    name: &str,
    len: usize,
) -> Result<Vec<f32>, PolicyError> {
    checked_output(out, ix, name, len).map(<[f32]>::to_vec)
}

/// Output `ix` (`name`), refused unless it is `len` f32 values, borrowed in place.
pub(crate) fn checked_output<'o>(
    out: &'o TVec<TValue>,
    ix: usize,
    name: &str,
    len: usize,
) -> Result<&'o [f32], PolicyError> {
    let values = out
        .get(ix)
        .ok_or_else(|| PolicyError::Run(format!("{name} is missing from the outputs")))?;
    let data = plain_f32(values).map_err(run_error)?;
    if data.len() != len {
        return Err(PolicyError::Run(format!(
            "{name} has {} values, expected {len}",
            data.len()
        )));
    }
    Ok(data)
}

impl Policy {
    /// Loads the encoder and decoder step from their ONNX bytes, checking both against
    /// the contract (names and order, element types, feature dims, one width `d`, fixed
    /// `K`) and optimizing them for any `B` and `N`.
    pub fn from_onnx(encoder: &[u8], decoder: &[u8]) -> Result<Policy, PolicyError> {
        use Dim::{Chosen, Fixed, Symbolic};
        let (f32_, bool_) = (f32::datum_type(), bool::datum_type());

        let enc = Graph::load(
            "encoder",
            encoder,
            &[encoder::STATIC],
            &[encoder::EMBEDDINGS, encoder::GRAPH_EMBEDDING],
        )?;
        let static_dims = [Symbolic, Symbolic, Fixed(STATIC_FEATURES)];
        enc.check(false, 0, encoder::STATIC, f32_, &static_dims)?;
        let width = enc.check(
            true,
            0,
            encoder::EMBEDDINGS,
            f32_,
            &[Symbolic, Symbolic, Chosen],
        )?[0];
        let d = Fixed(width);
        enc.check(true, 1, encoder::GRAPH_EMBEDDING, f32_, &[Symbolic, d])?;

        let dec = Graph::load("decoder", decoder, &decoder::INPUTS, &decoder::OUTPUTS)?;
        // The decoder's width must be the encoder's; say so plainly rather than as a
        // dim mismatch of one input.
        let dec_width = dec.check(
            false,
            0,
            decoder::EMBEDDINGS,
            f32_,
            &[Symbolic, Symbolic, Chosen],
        )?[0];
        if dec_width != width {
            return Err(PolicyError::Contract(format!(
                "the decoder takes embeddings of width {dec_width}, the encoder gives {width}"
            )));
        }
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
        dec.check(
            true,
            0,
            decoder::NODE_LOG_PROBS,
            f32_,
            &[Symbolic, Symbolic],
        )?;
        let levels = dec.check(
            true,
            1,
            decoder::LEVEL_LOG_PROBS,
            f32_,
            &[Symbolic, Symbolic, Chosen],
        )?[0];
        dec.check(true, 2, decoder::HIDDEN_NEXT, f32_, &[Symbolic, d])?;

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
        if batch == 0 || nodes == 0 {
            return Err(PolicyError::Run(format!(
                "batch {batch} and nodes {nodes} must both be positive"
            )));
        }
        let s = input(
            encoder::STATIC,
            &[batch, nodes, STATIC_FEATURES],
            static_features,
        )?;
        let mut out = self.encoder.run(tvec!(s)).map_err(run_error)?;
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
            state: self.decoder.spawn().map_err(run_error)?,
        })
    }
}

/// Decoder steps sharing tract's run state (one episode batch, one size).
#[derive(Debug)]
pub struct Session<'p> {
    policy: &'p Policy,
    state: TypedSimpleState,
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
        let out = self.state.run(inputs).map_err(run_error)?;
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
