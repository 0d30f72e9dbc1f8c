//! Progress reports of the learned planners with the shipped policy, and of a core planner
//! run by name: within [0, 1], never going back, the last one 1, and the plan the same as
//! without progress.
#![cfg(not(target_arch = "wasm32"))]

use std::cell::RefCell;

use sward_core::planner::{Budget, PlanContext, Progress};
use sward_core::{Problem, Scenario};
use sward_policy::decode::registry;
use sward_policy::planners::{self, fleet_model_of};

use crate::shipped;
use shipped::shipped;

#[test]
fn the_learned_planners_report_monotone_progress_to_1_without_changing_their_plans() {
    let policy = shipped();
    let inst = Scenario {
        uavs: 3,
        regions: 24,
    }
    .generate(Some(15), 5);
    let problem = Problem::new(&inst);
    let options = PlanContext {
        budget: Budget {
            iterations: 30,
            restarts: 1,
        },
        ..PlanContext::seeded(3)
    }
    .with_models(&policy);
    let names = planners::learned().map(|i| i.name).chain(["kc+ls"]);
    let registry = registry();
    for name in names {
        let seen = RefCell::new(Vec::new());
        let sink = |p: f64| seen.borrow_mut().push(p);
        let with = registry
            .solve(name, &problem, &options.with_progress(Progress::new(&sink)))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let without = registry
            .solve(name, &problem, &options)
            .unwrap_or_else(|e| panic!("{e}"));
        let seen = seen.into_inner();
        assert_eq!(with, without, "{name}: progress changed the plan");
        assert!(with.iter().any(|r| !r.is_empty()), "{name} planned nothing");
        assert!(
            seen.iter().all(|p| (0.0..=1.0).contains(p)),
            "{name}: {seen:?}"
        );
        assert!(
            seen.windows(2).all(|w| w[0] <= w[1]),
            "{name}: went back: {seen:?}"
        );
        assert_eq!(seen.last(), Some(&1.0), "{name}: {seen:?}");
        // The decoding steps report too: more than two reports per UAV where each UAV is
        // decoded in turn, more than one where a fleet model decides for all at once
        // (one report per fleet step).
        let per_uav = if fleet_model_of(name).is_some() { 1 } else { 2 };
        assert!(seen.len() > per_uav * inst.fleet.uavs, "{name}: {seen:?}");
    }
}

#[test]
fn a_learned_planner_without_a_policy_reports_nothing() {
    let inst = Scenario {
        uavs: 2,
        regions: 10,
    }
    .generate(Some(20), 7);
    let seen = RefCell::new(Vec::new());
    let sink = |p: f64| seen.borrow_mut().push(p);
    let r = registry().solve(
        "bfprl",
        &Problem::new(&inst),
        &PlanContext::default().with_progress(Progress::new(&sink)),
    );
    assert!(r.is_err());
    assert!(seen.into_inner().is_empty());
}
