//! `sward-policy`: the runtime of the learned single-UAV policy. It loads the two ONNX
//! graphs that `sward-train` exports (or that any trainer writes to the I/O contract in
//! [`contract`]) with tract and evaluates them, natively and in wasm32.
//!
//! - [`contract`]: names, shapes and the math of the encoder and the decoder step.
//! - [`runtime`]: [`Policy`] loads both graphs, [`Policy::encode`] runs the encoder once
//!   per episode into an [`Encoded`], [`Policy::step`] one decoder step per decision into
//!   a [`StepOutput`]; anything wrong is a one-line [`PolicyError`].
//!
//! - [`decode`]: the decoding loop over `sward_core::env` (greedy and best-of-K sampling)
//!   as a single-UAV `RoutePlanner`, and the learned planners `bfprl`, `kc-bfprl` and
//!   `kc-bfprl-raw`, each a `Planner`, with [`decode::registry`] adding them to the
//!   core's.
//! - [`fleet_contract`], [`fleet_runtime`], [`fleet_decode`]: the same three for the
//!   fleet-level baselines MAPDP and CAMP (parallel decoding of every UAV at once).
//! - [`sampling`]: the argmax and the proportional draw both decoders (and the trainer)
//!   choose with.
//! - [`models`]: [`Models`], every loaded model in one value for `PlanContext::with_models`.
//! - [`planners`]: what the learned planners are (`PlannerInfo`), and the catalog of
//!   every planner, known without the runtime.
//!
//! The runtime and the decoding come with the `runtime` feature (on by default); without
//! it the crate is the contracts, the models' descriptions and the planners' names only,
//! with no tract, for a page that lists the learned planners while another program (its
//! worker) runs them.

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]

pub mod contract;
#[cfg(feature = "runtime")]
pub mod decode;
pub mod fleet_contract;
#[cfg(feature = "runtime")]
pub mod fleet_decode;
#[cfg(feature = "runtime")]
pub mod fleet_runtime;
#[cfg(feature = "runtime")]
pub mod graph;
pub mod learned;
#[cfg(feature = "runtime")]
pub mod models;
pub mod planners;
#[cfg(feature = "runtime")]
pub mod runtime;
pub mod sampling;

#[cfg(feature = "runtime")]
pub use fleet_runtime::{FleetEncoded, FleetPolicy, FleetSession, FleetStepOutput};
#[cfg(feature = "runtime")]
pub use graph::PolicyError;
#[cfg(feature = "runtime")]
pub use models::{Loaded, Models};
#[cfg(feature = "runtime")]
pub use runtime::{Encoded, Policy, Session, StepOutput};
