//! The training device: burn's flex CPU backend, or CUDA when built with `--features cuda`.

use burn::tensor::Device;

#[cfg(feature = "cuda")]
#[path = "device/cuda.rs"]
mod backend;
#[cfg(not(feature = "cuda"))]
#[path = "device/no_cuda.rs"]
mod backend;

/// The device named `name` (`cpu` or `cuda`).
pub fn by_name(name: &str) -> Result<Device, String> {
    match name {
        "cpu" => Ok(Device::flex()),
        "cuda" => backend::cuda(),
        other => Err(format!("unknown device {other:?}; known: cpu, cuda")),
    }
}
