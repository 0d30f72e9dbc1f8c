//! `sward-train`: native tooling for Sward's learned single-UAV policy. So far the ONNX
//! export, written with the protobuf types of `tract_onnx::pb`; the burn model, the data,
//! the training loop (imitation warm start, then actor-critic) and the inference checks
//! follow with issue 4, in the layout of burn's examples (model, data, training,
//! inference, export).

pub mod export;
