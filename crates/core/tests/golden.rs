//! The generator's output is pinned by golden files (the browser test checks the same
//! files on wasm32). Regenerate with `sward generate` only when the generator is meant to change.

use sward_core::Scenario;

/// U4-R60, workload 20, seed 7 is bit-identical to the golden file.
#[test]
fn u4_r60_w20_s7_matches_golden() {
    let inst = Scenario {
        uavs: 4,
        regions: 60,
    }
    .generate(Some(20), 7);
    assert_eq!(
        inst.to_json().trim(),
        include_str!("data/golden/U4-R60-w20-s7.json").trim()
    );
}

/// U6-R100 with mixed workloads, seed 11, is bit-identical to the golden file.
#[test]
fn u6_r100_mixed_s11_matches_golden() {
    let inst = Scenario {
        uavs: 6,
        regions: 100,
    }
    .generate(None, 11);
    assert_eq!(
        inst.to_json().trim(),
        include_str!("data/golden/U6-R100-wmix-s11.json").trim()
    );
}

/// Writing and reading an instance returns the same numbers, bit for bit (serde_json's
/// default float parser is off by an ulp at times; the workspace enables `float_roundtrip`).
#[test]
fn instance_json_round_trip_is_exact() {
    for (m, n, w, seed) in [(4, 60, Some(20), 7), (8, 160, None, 3)] {
        let inst = Scenario {
            uavs: m,
            regions: n,
        }
        .generate(w, seed);
        let back = sward_core::Instance::from_json(&inst.to_json())
            .expect("valid")
            .instance;
        assert_eq!(back, inst);
    }
}
