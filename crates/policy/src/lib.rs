//! `sward-policy`: the runtime of the learned single-UAV policy. It loads the ONNX graphs
//! that `sward-train` exports (or that any trainer writes to the I/O contract in
//! [`contract`]) with tract and evaluates them; it is meant for native and wasm32 use
//! (the wasm32 build is checked once the web page uses it).
//!
//! So far: the pointer head (the decoder's node-selection step). The encoder, the
//! decoder step with its GRU and glimpse, the amount head and the decoding loop over
//! `sward_core::env` follow with issue 4.

pub mod contract;
pub mod runtime;

pub use runtime::{PointerHead, PolicyError};
