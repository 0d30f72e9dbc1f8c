//! ONNX export: graph-building helpers over `tract_onnx::pb`, the policy's two graphs
//! (encoder and decoder step) following the I/O contract of `sward_policy::contract`,
//! and a plain-Rust reference of the same computations to check them against.

pub mod onnx;
pub mod policy;
pub mod reference;
