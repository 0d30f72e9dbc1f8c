//! The `sward` command line's integration tests, one binary, a module per concern: every
//! subcommand (`cli`), the benchmark (`bench`) and the exports read by real clients
//! (`field`: pymavlink, GDAL).

// Tests may be long: `too_many_lines` (clippy.toml) binds the crates' own code.
#![allow(clippy::too_many_lines)]

mod bench;
mod cli;
mod field;
