//! Property tests of the learned planners: on random instances, degenerate ones included
//! (`tests/strategies.rs`, the core's property tests' instances), every learned planner's
//! plan with the shipped models passes the validator, its metrics are the evaluator's,
//! and it never beats the proven upper bound.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use sward_core::planner::{self, PlanContext};
use sward_core::{evaluate, Instance, Problem};
use sward_policy::decode::registry;
use sward_policy::planners::{self, fleet_model_of};
use sward_policy::Models;

use crate::strategies;
use strategies::instance;

use crate::shipped;
use shipped::shipped;

/// Checks every learned planner that `fleet` picks (the fleet models' or the route
/// policy's) on `inst`: a plan per UAV, feasible, its metrics the evaluator's, never
/// above the bound.
fn check(inst: &Instance, seed: u64, fleet: bool) -> Result<(), TestCaseError> {
    thread_local!(static MODELS: Models = shipped());
    let problem = Problem::new(inst);
    let bound = sward_core::bound::upper_bound(&problem).bound;
    let registry = registry();
    MODELS.with(|models| -> Result<(), TestCaseError> {
        for info in planners::learned().filter(|i| fleet_model_of(i.name).is_some() == fleet) {
            let ctx = PlanContext::seeded(seed).with_models(models);
            let solution = registry
                .solve(info.name, &problem, &ctx)
                .expect("the shipped models run");
            prop_assert_eq!(solution.len(), inst.fleet.uavs);
            let plan = planner::to_plan(&problem, info.name, &solution, 0.0);
            let e = evaluate(inst, &plan);
            prop_assert!(e.feasible, "{} violated {:?}", info.name, e.violations);
            prop_assert_eq!(
                plan.metrics.as_ref().map(|m| m.objective),
                Some(e.metrics.objective)
            );
            prop_assert!(
                e.metrics.objective <= bound * (1.0 + 1e-9) + 1e-9,
                "{} beat the bound",
                info.name
            );
        }
        Ok(())
    })
}

// Two tests, so that the two families run side by side.
proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_route_policy_planner_returns_feasible_plans(inst in instance(), seed in 0u64..1000) {
        check(&inst, seed, false)?;
    }

    #[test]
    fn every_fleet_model_planner_returns_feasible_plans(inst in instance(), seed in 0u64..1000) {
        check(&inst, seed, true)?;
    }
}
