//! Nothing but feature pins (Cargo.toml): the page and the worker depend on this crate on
//! wasm32 so that their shared dependencies resolve alike.

#![no_std]
