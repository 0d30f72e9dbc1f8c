//! The trainer's integration tests, one binary (burn and tract linked once), a module per
//! concern.

mod common;
mod export;
mod fleet_export;
mod fleet_resume;
mod parity;
