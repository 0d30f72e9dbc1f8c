//! The learned planners' integration tests with the shipped models, one binary, a module
//! per concern.

// Tests may be long: `too_many_lines` (clippy.toml) binds the crates' own code.
#![allow(clippy::too_many_lines)]

#[path = "../../../../tests/pinned.rs"]
mod pinned_plans;
#[path = "../../../../tests/shipped.rs"]
mod shipped;
#[path = "../../../../tests/strategies.rs"]
mod strategies;

mod limits;
mod pinned;
mod progress;
mod properties;
