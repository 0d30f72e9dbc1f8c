//! ONNX export: graph-building helpers over `tract_onnx::pb` and the exported graphs,
//! each following the I/O contract of `sward_policy::contract`.

pub mod onnx;
pub mod pointer;
