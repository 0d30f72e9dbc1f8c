//! `sward-core`: the restoration planning model (RAMP) of `docs/MODEL.md`, its evaluator,
//! the paper's scenario generator, the GeoJSON export, and the planners.
//!
//! The core does no IO, spawns no threads, reads no clock and draws no entropy: files
//! arrive as text, seeds and budgets as arguments. It builds for native and wasm32.
//! `clippy.toml` beside this crate's manifest turns that into lints (disallowed clocks,
//! threads, files, processes and hash maps), and so do the print lints below.

#![warn(clippy::print_stdout, clippy::print_stderr)]
// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]

pub mod airframe;
pub mod airspace;
pub mod bound;
pub mod calibration;
pub mod campaign;
pub mod energy;
pub mod env;
pub mod error;
pub mod eval;
pub mod export;
pub mod geo;
pub mod geojson_export;
pub mod geojson_import;
pub mod kmeans;
pub mod legs;
pub mod makespan;
pub mod metrics;
pub mod model;
pub mod near;
pub mod pattern;
pub mod plan;
pub mod planner;
pub mod point;
pub mod problem;
pub mod rng;
pub mod scenario;
pub mod shape;
pub mod stop_points;
pub mod style;
pub mod sum;
pub mod timeline;
pub mod top;
pub mod units;

pub use error::InputError;
pub use eval::{evaluate, Evaluation, Metrics, Violation};
pub use model::{
    AirframeName, Fleet, GeoOrigin, Instance, Physics, Point, Region, Rotorcraft,
    ENERGY_MODEL_PAPER, ENERGY_MODEL_PHYSICAL,
};
pub use plan::{Plan, Route, Stop};
pub use problem::Problem;
pub use scenario::Scenario;
