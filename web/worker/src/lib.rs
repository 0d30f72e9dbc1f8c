//! Sward's planning worker and what the page shares with it. The worker (`sward-worker`,
//! [`run`], with the `runtime` feature) loads the learned models and runs every planner
//! in a Web Worker beside the page, so the page's thread stays free while a plan is made.
//! The page links this library without `runtime`, for the messages between the two
//! (`protocol`), the rules of a planning run (`solve`) and the browser's clock
//! (`browser`).
//!
//! Architecture invariant: this crate links no Leptos, and the page links it without
//! `runtime`, so the page links no tract and Trunk's build of the worker compiles none of
//! the page's dependencies again under the worker's features.

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]
// Tests sum what they check; the page itself computes no metric (web/clippy.toml).
#![cfg_attr(test, allow(clippy::disallowed_methods))]

// The shared edge: the clock and JavaScript errors, for the page and the worker.
pub mod browser;
// The messages between the page and the worker.
pub mod protocol;
// The worker program.
#[cfg(feature = "runtime")]
mod run;
// One planning run: which planner runs for a choice, timed, and what comes back.
pub mod solve;

#[cfg(feature = "runtime")]
pub use run::run;
