//! The generator's output is pinned by golden files (the browser test checks the same
//! files on wasm32). Regenerate with `sward generate` only when the generator is meant to change.

use crate::common;

/// U4-R60 workload 20 seed 7 and U6-R100 mixed seed 11 are bit-identical to their files.
#[test]
fn generator_matches_golden_files() {
    common::check_golden();
}

/// Writing and reading an instance returns the same numbers, bit for bit (serde_json's
/// default float parser is off by an ulp at times; the workspace enables `float_roundtrip`).
#[test]
fn instance_json_round_trip_is_exact() {
    common::check_round_trip();
}
