//! The core's integration tests, one binary (one link, one compile of what they share),
//! a module per concern. Only `tests/wasm.rs`, the browser's, is a binary of its own.

#[path = "../common/mod.rs"]
mod common;
#[path = "../../../../tests/pinned.rs"]
mod pinned_plans;
#[path = "../../../../tests/strategies.rs"]
mod strategies;

mod allocation;
mod bound;
mod env;
mod evaluator;
mod geodesy;
mod geojson_import;
mod golden;
mod pinned;
mod progress;
mod properties;
mod shape;
mod timeline;
