//! The learned planners at the edge of what they take: a field larger than a fleet
//! model's memory allows is a one-line refusal before anything is allocated.
#![cfg(not(target_arch = "wasm32"))]

use sward_core::planner::PlanContext;
use sward_core::{Problem, Scenario};
use sward_policy::decode::{registry, MAX_FLEET_REGIONS};

use crate::shipped::shipped;

/// MAPDP and CAMP (and their searched forms) refuse a field of more regions than
/// [`MAX_FLEET_REGIONS`] with the limit and a planner that takes it; CAMP asked 1.28 TB
/// at 100,000 regions and ended in an internal error.
#[test]
fn the_fleet_models_refuse_a_field_beyond_their_memory() {
    let policy = shipped();
    let instance = Scenario {
        uavs: 4,
        regions: MAX_FLEET_REGIONS + 1,
    }
    .generate(Some(15), 1);
    let problem = Problem::new(&instance);
    let ctx = PlanContext::seeded(1).with_models(&policy);
    let registry = registry();
    for name in ["mapdp", "mapdp+ls", "camp"] {
        let error = registry
            .solve(name, &problem, &ctx)
            .expect_err(name)
            .to_string();
        assert!(
            error.contains(&format!(
                "plans fields of at most {MAX_FLEET_REGIONS} regions"
            )) && error.contains(&format!("this one has {}", MAX_FLEET_REGIONS + 1))
                && !error.contains('\n'),
            "{name}: {error}"
        );
    }
}
