//! The core's integration tests, one binary (one link, one compile of what they share),
//! a module per concern. Only `tests/wasm.rs`, the browser's, is a binary of its own.

// The core's disallowed methods (`clippy.toml`) bind the library, not its tests: they
// read files and the environment, and compute expected values with the platform's libm.
#![allow(clippy::disallowed_methods)]
// Tests may be long: `too_many_lines` (clippy.toml) binds the crates' own code.
#![allow(clippy::too_many_lines)]

#[path = "../common/mod.rs"]
mod common;
#[path = "../../../../tests/pinned.rs"]
mod pinned_plans;
#[path = "../../../../tests/strategies.rs"]
mod strategies;

mod airspace;
mod allocation;
mod bound;
mod env;
mod evaluator;
mod geodesy;
mod geojson_import;
mod golden;
mod physical;
mod pinned;
mod progress;
mod properties;
mod shape;
mod timeline;
