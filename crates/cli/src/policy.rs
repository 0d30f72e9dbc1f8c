//! The learned planners' policy for `sward solve` and `sward bench`: the shipped one,
//! embedded in the binary from `web/assets/policy/`, or the pair of ONNX files in a
//! directory given with `--policy`.

use std::path::Path;

use anyhow::{Context, Result};
use sward_policy::Policy;

/// The shipped policy's encoder graph.
const SHIPPED_ENCODER: &[u8] = include_bytes!("../../../web/assets/policy/encoder.onnx");
/// The shipped policy's decoder-step graph.
const SHIPPED_DECODER: &[u8] = include_bytes!("../../../web/assets/policy/decoder.onnx");

/// The policy in `dir` (its `encoder.onnx` and `decoder.onnx`), or the shipped one.
pub fn load(dir: Option<&Path>) -> Result<Policy> {
    match dir {
        None => Policy::from_onnx(SHIPPED_ENCODER, SHIPPED_DECODER)
            .context("the shipped policy (web/assets/policy)"),
        Some(dir) => {
            let read = |name: &str| {
                let path = dir.join(name);
                std::fs::read(&path).with_context(|| format!("--policy: {}", path.display()))
            };
            let (encoder, decoder) = (read("encoder.onnx")?, read("decoder.onnx")?);
            Policy::from_onnx(&encoder, &decoder)
                .with_context(|| format!("--policy {}", dir.display()))
        }
    }
}
