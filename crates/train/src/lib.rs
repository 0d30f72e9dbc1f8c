//! `sward-train`: native tooling for Sward's learned single-UAV policy, in the layout of
//! burn's examples: the network ([`model`]), the data ([`data`]), episodes over the core's
//! environment ([`rollout`]), training ([`training`], [`curve`]) and the ONNX export
//! ([`export`], written with the protobuf types of `tract_onnx::pb`).

pub mod curve;
pub mod data;
pub mod device;
pub mod export;
pub mod model;
pub mod rollout;
pub mod training;
