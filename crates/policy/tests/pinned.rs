//! The learned planners against their pinned plans with the shipped policy
//! (`tests/pinned.rs` says why and how to re-pin after a deliberate change).
#![cfg(not(target_arch = "wasm32"))]

#[path = "../../../tests/pinned.rs"]
mod pinned;

use sward_policy::decode::registry;
use sward_policy::fleet_contract::{CAMP, MAPDP};
use sward_policy::planners::LEARNED;
use sward_policy::{FleetPolicy, Models, Policy};

/// The shipped models: the BFPRL policy and both fleet models.
fn shipped() -> Models {
    let fleet = |model, encoder: &[u8], decoder: &[u8]| {
        FleetPolicy::from_onnx(model, encoder, decoder).expect("the shipped fleet model loads")
    };
    Models {
        policy: Some(
            Policy::from_onnx(
                include_bytes!("../../../web/assets/policy/encoder.onnx"),
                include_bytes!("../../../web/assets/policy/decoder.onnx"),
            )
            .expect("the shipped policy loads"),
        ),
        fleet: vec![
            fleet(
                MAPDP,
                include_bytes!("../../../web/assets/policy/mapdp/encoder.onnx"),
                include_bytes!("../../../web/assets/policy/mapdp/decoder.onnx"),
            ),
            fleet(
                CAMP,
                include_bytes!("../../../web/assets/policy/camp/encoder.onnx"),
                include_bytes!("../../../web/assets/policy/camp/decoder.onnx"),
            ),
        ],
    }
}

#[test]
fn every_learned_planner_plans_each_pinned_instance_as_pinned() {
    let policy = shipped();
    let planners: Vec<&str> = LEARNED.iter().map(|i| i.name).collect();
    let (differences, made) = pinned::compare(&registry(), &planners, Some(&policy));
    pinned::assert_pinned_or_bless(&planners, &differences, &made);
}
