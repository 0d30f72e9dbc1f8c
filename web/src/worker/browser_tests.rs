//! The learned policy in a browser as the planning worker builds it (wasm-bindgen-test,
//! headless Chromium; a module of the library, so that its test build links no binary): the shipped
//! ONNX graphs load with tract in wasm32, the learned planners plan feasibly with them
//! (timed with `performance.now()` and printed, as the page would see it), and files that
//! are not the policy are an error, not a panic.

use sward_core::planner::{self, PlanContext};
use sward_core::{evaluate, Instance, Problem, Scenario};
use sward_policy::decode::registry;
use sward_policy::{Policy, PolicyError};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

const ENCODER: &[u8] = include_bytes!("../../assets/policy/encoder.onnx");
const DECODER: &[u8] = include_bytes!("../../assets/policy/decoder.onnx");

/// Milliseconds since `started`, from the page's `performance.now()`.
fn ms_since(started: Instant) -> f64 {
    started.elapsed().as_secs_f64() * 1e3
}

fn shipped_policy() -> Policy {
    let started = Instant::now();
    let policy = Policy::from_onnx(ENCODER, DECODER).expect("the shipped policy loads");
    console_log!(
        "policy: loaded the shipped policy (d {}, K {}) in {:.0} ms",
        policy.width(),
        policy.levels(),
        ms_since(started)
    );
    policy
}

/// Plans `inst` with the learned planner `name`, checks the plan with the evaluator and
/// prints how long planning took.
fn plan_feasibly(inst: &Instance, name: &str, policy: &Policy) {
    let problem = Problem::new(inst);
    let started = Instant::now();
    let solution = registry()
        .solve(name, &problem, &PlanContext::default().with_models(policy))
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let planning_ms = ms_since(started);
    let plan = planner::to_plan(&problem, name, &solution, planning_ms);
    let e = evaluate(inst, &plan);
    console_log!(
        "policy: {name} planned {} in {planning_ms:.0} ms, objective {:.2}, feasible {}",
        inst.name,
        e.metrics.objective,
        e.feasible
    );
    assert!(e.feasible, "{name} on {}: {:?}", inst.name, e.violations);
    assert!(e.metrics.objective > 0.0, "{name} planned nothing");
}

#[wasm_bindgen_test]
fn the_learned_planners_plan_u4_r60_feasibly() {
    let policy = shipped_policy();
    let inst = Scenario {
        uavs: 4,
        regions: 60,
    }
    .generate(Some(20), 7);
    for name in ["kc-bfprl", "bfprl"] {
        plan_feasibly(&inst, name, &policy);
    }
}

#[wasm_bindgen_test]
fn kc_bfprl_plans_u8_r160_feasibly() {
    let policy = shipped_policy();
    let inst = Scenario {
        uavs: 8,
        regions: 160,
    }
    .generate(None, 1);
    plan_feasibly(&inst, "kc-bfprl", &policy);
}

#[wasm_bindgen_test]
fn files_that_are_not_the_policy_are_errors() {
    let not_onnx = Policy::from_onnx(b"not an ONNX file", DECODER);
    assert!(
        matches!(not_onnx, Err(PolicyError::Load(_))),
        "{not_onnx:?}"
    );
    let truncated = Policy::from_onnx(ENCODER, &DECODER[..DECODER.len() / 2]);
    assert!(truncated.is_err(), "a truncated decoder loaded");
    // Both graphs are valid ONNX, but in each other's places they break the contract.
    let swapped = Policy::from_onnx(DECODER, ENCODER);
    assert!(
        matches!(swapped, Err(PolicyError::Contract(_))),
        "{swapped:?}"
    );
    let inst = Scenario {
        uavs: 2,
        regions: 10,
    }
    .generate(Some(20), 7);
    let without = registry().solve("kc-bfprl", &Problem::new(&inst), &PlanContext::default());
    assert!(
        without.is_err(),
        "a learned planner planned without a policy"
    );
}

#[path = "../../../tests/pinned.rs"]
mod pinned;

/// The learned planners plan in the browser, in the worker's build, exactly as natively:
/// the pinned plans, to the last bit of every metric.
#[wasm_bindgen_test]
fn the_learned_planners_plan_as_natively() {
    let policy = shipped_policy();
    let planners: Vec<&str> = sward_policy::planners::LEARNED
        .iter()
        .map(|i| i.name)
        .collect();
    let (differences, _) = pinned::compare(&registry(), &planners, Some(&policy));
    assert!(differences.is_empty(), "{}", differences.join("\n"));
}
