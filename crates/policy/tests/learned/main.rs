//! The learned planners' integration tests with the shipped models, one binary, a module
//! per concern.

#[path = "../../../../tests/pinned.rs"]
mod pinned_plans;
#[path = "../../../../tests/shipped.rs"]
mod shipped;
#[path = "../../../../tests/strategies.rs"]
mod strategies;

mod pinned;
mod progress;
mod properties;
