//! One ONNX graph with tract, the core that both runtimes (`crate::runtime`, the route
//! policy, and `crate::fleet_runtime`, the fleet models) are built on: loading a graph
//! with its inputs' and outputs' names, element types and dims checked against a
//! contract, optimizing it for symbolic sizes, and running it on row-major inputs whose
//! lengths are checked, its outputs checked in turn. Anything wrong is a one-line
//! [`PolicyError`], never a panic. No threads or files: this runs in wasm32 too.

use thiserror::Error;
use tract_onnx::prelude::*;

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
fn one_line(e: &TractError) -> String {
    format!("{e:#}").replace('\n', " ")
}

fn load_error(graph: &str) -> impl Fn(TractError) -> PolicyError + '_ {
    move |e| PolicyError::Load(format!("{graph}: {}", one_line(&e)))
}

pub(crate) fn run_error(e: TractError) -> PolicyError {
    PolicyError::Run(one_line(&e))
}

/// A graph, optimized and runnable.
pub(crate) type Plan = std::sync::Arc<TypedRunnableModel>;

/// A dimension the contract expects of a graph input or output.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Dim {
    /// `B`, `M` or `N`: must stay symbolic on inputs, so one loaded file serves every size.
    Symbolic,
    /// A fixed size the contract names.
    Fixed(usize),
    /// A fixed size the file chooses (`d`, `A`, `K`), read back.
    Chosen,
}

use Dim::{Chosen, Symbolic};

/// `[B, N, Chosen]` (or `[B, M, Chosen]`): a width the file chooses.
const CHOSEN_WIDTH: [Dim; 3] = [Symbolic, Symbolic, Chosen];

/// One graph, typed, with its inputs' and outputs' names checked against the contract.
pub(crate) struct Graph<'a> {
    what: &'a str,
    model: TypedModel,
}

impl<'a> Graph<'a> {
    /// Graph `what` from its ONNX bytes, refused unless its inputs and outputs are named
    /// `inputs` and `outputs`, in order.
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

    /// Checks f32 input `ix` (`name`) for the dims `want`.
    pub(crate) fn input(&self, ix: usize, name: &str, want: &[Dim]) -> Result<(), PolicyError> {
        self.check(false, ix, name, f32::datum_type(), want)
            .map(drop)
    }

    /// Checks f32 output `ix` (`name`) for the dims `want`.
    pub(crate) fn output(&self, ix: usize, name: &str, want: &[Dim]) -> Result<(), PolicyError> {
        self.check(true, ix, name, f32::datum_type(), want)
            .map(drop)
    }

    /// The width the file chose for f32 input or output `ix` (`name`), `[B, N, width]`.
    pub(crate) fn width(&self, output: bool, ix: usize, name: &str) -> Result<usize, PolicyError> {
        let chosen = self.check(output, ix, name, f32::datum_type(), &CHOSEN_WIDTH)?;
        Ok(chosen[0])
    }

    /// The optimized, runnable graph; `B` and `N` stay symbolic and are bound per run.
    pub(crate) fn into_plan(self) -> Result<Plan, PolicyError> {
        self.model
            .into_optimized()
            .and_then(|m| m.into_runnable())
            .map_err(load_error(self.what))
    }
}

/// Refused unless a later graph's embedding width `got` is the encoder's `width`: said
/// plainly rather than as a dim mismatch of one input.
pub(crate) fn same_width(graph: &str, got: usize, width: usize) -> Result<(), PolicyError> {
    if got != width {
        return Err(PolicyError::Contract(format!(
            "the {graph} takes embeddings of width {got}, the encoder gives {width}"
        )));
    }
    Ok(())
}

/// Refused unless every size is positive: `sizes` named, as `batch 0 and nodes 3 must
/// both be positive`.
pub(crate) fn positive(sizes: &[(&str, usize)]) -> Result<(), PolicyError> {
    if sizes.iter().all(|&(_, n)| n > 0) {
        return Ok(());
    }
    let named: Vec<String> = sizes
        .iter()
        .map(|(name, n)| format!("{name} {n}"))
        .collect();
    let (all, last) = named.split_at(named.len().saturating_sub(1));
    let (list, quantifier) = match all.len() {
        0 => (String::new(), "must be"),
        1 => (format!("{} and ", all[0]), "must both be"),
        _ => (format!("{} and ", all.join(", ")), "must all be"),
    };
    Err(PolicyError::Run(format!(
        "{list}{} {quantifier} positive",
        last.join("")
    )))
}

/// The run state of one graph, kept between runs of one size (which halves a step's
/// cost: tract plans the run once).
#[derive(Debug)]
pub(crate) struct Runner(TypedSimpleState);

impl Runner {
    pub(crate) fn new(plan: &Plan) -> Result<Runner, PolicyError> {
        plan.spawn().map(Runner).map_err(run_error)
    }

    pub(crate) fn run(&mut self, inputs: TVec<TValue>) -> Result<TVec<TValue>, PolicyError> {
        self.0.run(inputs).map_err(run_error)
    }
}

/// Runs `plan` once on `inputs`.
pub(crate) fn run(plan: &Plan, inputs: TVec<TValue>) -> Result<TVec<TValue>, PolicyError> {
    plan.run(inputs).map_err(run_error)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The sizes' refusal reads as the runtimes have always said it.
    #[test]
    fn a_zero_size_is_refused_by_name() {
        let said = |sizes: &[(&str, usize)]| positive(sizes).map_err(|e| e.to_string());
        assert_eq!(
            said(&[("batch", 0), ("nodes", 3)]),
            Err("running the policy failed: batch 0 and nodes 3 must both be positive".into())
        );
        assert_eq!(
            said(&[("batch", 2), ("agents", 0), ("nodes", 3)]),
            Err(
                "running the policy failed: batch 2, agents 0 and nodes 3 must all be positive"
                    .into()
            )
        );
        assert!(said(&[("batch", 1), ("nodes", 1)]).is_ok());
    }
}
