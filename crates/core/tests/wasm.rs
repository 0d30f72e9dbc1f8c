//! The core in a browser (wasm-bindgen-test, headless Chromium): the generator matches the
//! golden files written natively, bit for bit, and the evaluator agrees with the planner.
#![cfg(target_arch = "wasm32")]

use sward_core::planner::{self, PlanOptions};
use sward_core::{evaluate, Problem, Scenario};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn generator_is_bit_identical_to_native_golden() {
    let inst = Scenario {
        uavs: 4,
        regions: 60,
    }
    .generate(Some(20), 7);
    assert_eq!(
        inst.to_json().trim(),
        include_str!("data/golden/U4-R60-w20-s7.json").trim()
    );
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

#[wasm_bindgen_test]
fn greedy_plan_passes_the_evaluator_in_the_browser() {
    let inst = Scenario {
        uavs: 8,
        regions: 160,
    }
    .generate(None, 3);
    let problem = Problem::new(&inst);
    let solution = planner::solve("greedy", &problem, PlanOptions::default()).expect("greedy");
    let plan = planner::to_plan(&problem, "greedy", &solution, 0.0);
    let e = evaluate(&inst, &plan);
    assert!(e.feasible, "{:?}", e.violations);
    assert!(e.metrics.objective > 0.0);
    assert_eq!(
        plan.metrics.expect("metrics").objective,
        e.metrics.objective
    );
}

#[wasm_bindgen_test]
fn instance_round_trips_through_json() {
    let inst = Scenario {
        uavs: 4,
        regions: 60,
    }
    .generate(Some(20), 7);
    let back = sward_core::Instance::from_json(&inst.to_json())
        .expect("valid")
        .instance;
    assert_eq!(back, inst);
}

#[wasm_bindgen_test]
fn every_planner_plans_feasibly_in_the_browser() {
    let inst = Scenario {
        uavs: 4,
        regions: 60,
    }
    .generate(Some(20), 7);
    let problem = Problem::new(&inst);
    for (name, _) in planner::PLANNERS {
        let solution =
            planner::solve(name, &problem, PlanOptions::default()).expect("known planner");
        let plan = planner::to_plan(&problem, name, &solution, 0.0);
        let e = evaluate(&inst, &plan);
        assert!(e.feasible, "{name}: {:?}", e.violations);
        assert!(e.metrics.objective > 0.0, "{name} planned nothing");
    }
}
