//! The learned planners against their pinned plans with the shipped policy
//! (`tests/pinned.rs` says why and how to re-pin after a deliberate change).
#![cfg(not(target_arch = "wasm32"))]

use crate::pinned_plans as pinned;

use sward_policy::decode::registry;
use sward_policy::planners;

use crate::shipped;
use shipped::shipped;

#[test]
fn every_learned_planner_plans_each_pinned_instance_as_pinned() {
    let policy = shipped();
    let planners: Vec<&str> = planners::learned().map(|i| i.name).collect();
    let (differences, made) = pinned::compare(&registry(), &planners, Some(&policy));
    pinned::assert_pinned_or_bless(&planners, &differences, &made);
}
