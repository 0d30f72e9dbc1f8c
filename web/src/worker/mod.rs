//! The planning worker (`run`, with the `worker` feature: the learned policy's runtime)
//! and the messages between it and the page (`protocol`, which the page links too).

pub mod protocol;
#[cfg(feature = "worker")]
mod run;

#[cfg(feature = "worker")]
pub use run::run;
