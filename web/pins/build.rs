//! Empty: cargo resolves a crate's `[build-dependencies]` (the host pins of Cargo.toml)
//! only where it has a build script.

fn main() {}
