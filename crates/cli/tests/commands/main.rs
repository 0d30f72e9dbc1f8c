//! The `sward` command line's integration tests, one binary, a module per concern: every
//! subcommand (`cli`), the benchmark (`bench`) and the exports read by real clients
//! (`field`: pymavlink, GDAL).

mod bench;
mod cli;
mod field;
