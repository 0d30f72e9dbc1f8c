//! The plan reader never panics, and any plan it reads evaluates against every seed
//! instance.
#![no_main]
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use sward_core::Instance;

static INSTANCES: OnceLock<Vec<Instance>> = OnceLock::new();

fuzz_target!(|data: &[u8]| {
    let instances = INSTANCES.get_or_init(sward_core_fuzz::seed_instances);
    if let Ok(plan) = sward_core::Plan::from_json(&sward_core_fuzz::text_of(data)) {
        sward_core_fuzz::evaluate_everywhere(&plan, instances);
    }
});
