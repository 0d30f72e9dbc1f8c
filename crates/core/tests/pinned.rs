//! The core's planners against their pinned plans (`tests/pinned.rs` says why and how to
//! re-pin after a deliberate change).
#![cfg(not(target_arch = "wasm32"))]

#[path = "../../../tests/pinned.rs"]
mod pinned;

use sward_core::planner::Registry;

#[test]
fn every_core_planner_plans_each_pinned_instance_as_pinned() {
    let registry = Registry::core();
    let planners: Vec<&str> = registry.names().collect();
    let (differences, made) = pinned::compare(&registry, &planners, None);
    if std::env::var_os("SWARD_BLESS").is_some() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../tests/data/pinned/expected.jsonl"
        );
        std::fs::write(path, pinned::blessed(&planners, &made)).expect("write the pinned plans");
        return;
    }
    assert!(
        differences.is_empty(),
        "plans moved (SWARD_BLESS=1 re-pins them, if that is meant):\n{}",
        differences.join("\n")
    );
}
