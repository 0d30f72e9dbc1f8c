//! `sward-train`: native tooling for Sward's learned single-UAV policy, in the layout of
//! burn's examples: the network ([`model`]), the data ([`data`]), episodes over the core's
//! environment ([`rollout`]), training ([`training`], in the loop every model shares,
//! [`trainer`]; its log [`log`], [`curve`], the paper's U4-R60 curve [`field`]) and the
//! ONNX export ([`export`], written with the protobuf types of `tract_onnx::pb`); and the
//! fleet-level baselines MAPDP and CAMP in the same layout ([`fleet`]).

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]

pub mod curve;
pub mod data;
pub mod device;
pub mod export;
pub mod field;
pub mod fleet;
pub mod log;
pub mod model;
pub mod rollout;
pub mod trainer;
pub mod training;
