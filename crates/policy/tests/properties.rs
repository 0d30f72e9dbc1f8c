//! Property tests of the learned planners: on random instances, degenerate ones included
//! (`tests/strategies.rs`, the core's property tests' instances), every learned planner's
//! plan with the shipped models passes the validator, its metrics are the evaluator's,
//! and it never beats the proven upper bound.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use sward_core::planner::{self, PlanContext};
use sward_core::{evaluate, Problem};
use sward_policy::decode::registry;
use sward_policy::planners::LEARNED;
use sward_policy::Models;

#[path = "../../../tests/strategies.rs"]
mod strategies;
use strategies::instance;

#[path = "../../../tests/shipped.rs"]
mod shipped;
use shipped::shipped;

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn every_learned_planner_returns_feasible_plans(inst in instance(), seed in 0u64..1000) {
        thread_local!(static MODELS: Models = shipped());
        let problem = Problem::new(&inst);
        let bound = sward_core::bound::upper_bound(&problem).bound;
        let registry = registry();
        MODELS.with(|models| -> Result<(), TestCaseError> {
            for info in LEARNED {
                let ctx = PlanContext::seeded(seed).with_models(models);
                let solution = registry.solve(info.name, &problem, &ctx).expect("the shipped models run");
                prop_assert_eq!(solution.len(), inst.fleet.uavs);
                let plan = planner::to_plan(&problem, info.name, &solution, 0.0);
                let e = evaluate(&inst, &plan);
                prop_assert!(e.feasible, "{} violated {:?}", info.name, e.violations);
                prop_assert_eq!(plan.metrics.as_ref().map(|m| m.objective), Some(e.metrics.objective));
                prop_assert!(e.metrics.objective <= bound * (1.0 + 1e-9) + 1e-9, "{} beat the bound", info.name);
            }
            Ok(())
        })?;
    }
}
