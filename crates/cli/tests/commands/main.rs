//! The `sward` command line's integration tests, one binary, a module per concern: every
//! subcommand (`cli`) and the benchmark (`bench`).

mod bench;
mod cli;
