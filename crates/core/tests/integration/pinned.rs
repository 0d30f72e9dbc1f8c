//! The core's planners against their pinned plans (`tests/pinned.rs` says why and how to
//! re-pin after a deliberate change).
#![cfg(not(target_arch = "wasm32"))]

use crate::pinned_plans as pinned;

use sward_core::planner::Registry;

#[test]
fn every_core_planner_plans_each_pinned_instance_as_pinned() {
    let registry = Registry::core();
    let planners: Vec<&str> = registry.names().collect();
    let (differences, made) = pinned::compare(&registry, &planners, None);
    pinned::assert_pinned_or_bless(&planners, &differences, &made);
}
