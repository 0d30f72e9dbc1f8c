//! The planning worker (`run`, with the `worker` feature: the learned policy's runtime)
//! and the messages between it and the page (`protocol`, which the page links too).

pub mod protocol;
#[cfg(feature = "worker")]
mod run;

#[cfg(feature = "worker")]
pub use run::run;

// The learned policy in headless Chromium, in the worker's own build.
#[cfg(all(test, feature = "worker", target_arch = "wasm32"))]
mod browser_tests;
