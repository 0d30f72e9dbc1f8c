//! Without the `cuda` feature there is no CUDA device.

use burn::tensor::Device;

pub fn cuda() -> Result<Device, String> {
    Err("this sward-train was built without CUDA; build it with `--features cuda`".into())
}
