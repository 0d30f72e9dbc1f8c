//! The trainer's integration tests, one binary (burn and tract linked once), a module per
//! concern.

// Tests may be long: `too_many_lines` (clippy.toml) binds the crates' own code.
#![allow(clippy::too_many_lines)]

mod common;
mod export;
mod fleet_export;
mod fleet_resume;
mod parity;
