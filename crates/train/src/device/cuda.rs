//! The first CUDA device.

use burn::tensor::Device;

pub fn cuda() -> Result<Device, String> {
    Ok(Device::cuda(0))
}
