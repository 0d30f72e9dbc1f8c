//! Loading ONNX graphs with tract and running them; a malformed or mismatched file is a
//! one-line [`PolicyError`], never a panic.

use thiserror::Error;
use tract_onnx::prelude::*;

use crate::contract::pointer;

/// Why a policy file could not be used.
#[derive(Debug, Error)]
pub enum PolicyError {
    #[error("the policy file is not a usable ONNX model: {0}")]
    Load(String),
    #[error("the policy file does not follow the I/O contract: {0}")]
    Contract(String),
    #[error("running the policy failed: {0}")]
    Run(String),
}

fn load(bytes: &[u8]) -> Result<TypedModel, PolicyError> {
    let model = tract_onnx::onnx()
        .model_for_read(&mut &bytes[..])
        .map_err(|e| PolicyError::Load(format!("{e}")))?;
    model
        .into_typed()
        .map_err(|e| PolicyError::Load(format!("{e}")))
}

/// The names of a model's inputs and outputs, in order.
fn io_names(model: &TypedModel) -> Result<(Vec<String>, Vec<String>), PolicyError> {
    let name = |o: &OutletId| model.node(o.node).name.clone();
    let inputs = model
        .input_outlets()
        .map_err(|e| PolicyError::Load(e.to_string()))?;
    let outputs = model
        .output_outlets()
        .map_err(|e| PolicyError::Load(e.to_string()))?;
    Ok((
        inputs.iter().map(name).collect(),
        outputs.iter().map(name).collect(),
    ))
}

/// The pointer head of the decoder, run by tract.
#[derive(Debug)]
pub struct PointerHead {
    plan: std::sync::Arc<TypedRunnableModel>,
    dim: usize,
}

impl PointerHead {
    /// Loads a pointer head from its ONNX bytes, checking the contract's names.
    pub fn from_onnx(bytes: &[u8]) -> Result<Self, PolicyError> {
        let model = load(bytes)?;
        let (inputs, outputs) = io_names(&model)?;
        let expected = [pointer::QUERY, pointer::KEYS, pointer::MASK];
        if inputs != expected {
            return Err(PolicyError::Contract(format!(
                "inputs are {inputs:?}, expected {expected:?}"
            )));
        }
        if !outputs.iter().any(|o| o.starts_with(pointer::LOG_PROBS)) {
            return Err(PolicyError::Contract(format!(
                "outputs are {outputs:?}, expected {:?}",
                pointer::LOG_PROBS
            )));
        }
        let fact = model
            .input_fact(0)
            .map_err(|e| PolicyError::Contract(e.to_string()))?;
        let dim = fact
            .shape
            .dims()
            .get(1)
            .and_then(|d| d.as_i64())
            .map(|d| d as usize)
            .ok_or_else(|| PolicyError::Contract("query is not [B, d] with a fixed d".into()))?;
        let plan = model
            .into_optimized()
            .and_then(|m| m.into_runnable())
            .map_err(|e| PolicyError::Load(format!("{e}")))?;
        Ok(PointerHead { plan, dim })
    }

    /// The embedding width `d`.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Log-probabilities `[batch x nodes]` for queries `[batch x d]`, keys
    /// `[batch x nodes x d]` and the mask `[batch x nodes]`, all row-major.
    pub fn log_probs(
        &self,
        batch: usize,
        nodes: usize,
        query: &[f32],
        keys: &[f32],
        mask: &[bool],
    ) -> Result<Vec<f32>, PolicyError> {
        let d = self.dim;
        let bad = |what: &str, len: usize, want: usize| {
            PolicyError::Run(format!("{what} has {len} values, expected {want}"))
        };
        if query.len() != batch * d {
            return Err(bad("query", query.len(), batch * d));
        }
        if keys.len() != batch * nodes * d {
            return Err(bad("keys", keys.len(), batch * nodes * d));
        }
        if mask.len() != batch * nodes {
            return Err(bad("mask", mask.len(), batch * nodes));
        }
        let run = |e: TractError| PolicyError::Run(format!("{e}"));
        let query = Tensor::from_shape(&[batch, d], query).map_err(run)?;
        let keys = Tensor::from_shape(&[batch, nodes, d], keys).map_err(run)?;
        let mask = Tensor::from_shape(&[batch, nodes], mask).map_err(run)?;
        let out = self
            .plan
            .run(tvec!(query.into(), keys.into(), mask.into()))
            .map_err(run)?;
        let view = out[0].to_plain_array_view::<f32>().map_err(run)?;
        Ok(view.iter().copied().collect())
    }
}
