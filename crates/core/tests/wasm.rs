//! The core in a browser (wasm-bindgen-test, headless Chromium): the generator matches the
//! golden files written natively, bit for bit, JSON round-trips exactly, and every planner's
//! plan passes the evaluator.
#![cfg(target_arch = "wasm32")]
// The core's disallowed methods (`clippy.toml`) bind the library, not its tests (the
// pinned plans' file is shared with the native tests, which bless it from disk).
#![allow(clippy::disallowed_methods)]
// Tests may be long: `too_many_lines` (clippy.toml) binds the crates' own code.
#![allow(clippy::too_many_lines)]

mod common;

use sward_core::Scenario;
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn generator_is_bit_identical_to_native_golden() {
    common::check_golden();
}

#[wasm_bindgen_test]
fn instance_round_trips_through_json() {
    common::check_round_trip();
}

#[wasm_bindgen_test]
fn every_planner_plans_feasibly_in_the_browser() {
    common::check_planners_feasible(
        &Scenario {
            uavs: 4,
            regions: 60,
        }
        .generate(Some(20), 7),
    );
}

#[wasm_bindgen_test]
fn greedy_plans_u8_r160_feasibly_in_the_browser() {
    let inst = Scenario {
        uavs: 8,
        regions: 160,
    }
    .generate(None, 3);
    let problem = sward_core::Problem::new(&inst);
    let solution = sward_core::planner::Registry::core()
        .solve("greedy", &problem, &Default::default())
        .expect("greedy");
    let plan = sward_core::planner::to_plan(&problem, "greedy", &solution, 0.0);
    let e = sward_core::evaluate(&inst, &plan);
    assert!(e.feasible, "{:?}", e.violations);
    assert!(e.metrics.objective > 0.0);
}

#[path = "../../../tests/pinned.rs"]
mod pinned;

/// The core's planners plan in the browser exactly as natively: the pinned plans, written
/// by the native test, to the last bit of every metric.
#[wasm_bindgen_test]
fn every_core_planner_plans_as_natively() {
    let registry = sward_core::planner::Registry::core();
    let planners: Vec<&str> = registry.names().collect();
    let (differences, _) = pinned::compare(&registry, &planners, None);
    assert!(differences.is_empty(), "{}", differences.join("\n"));
}
