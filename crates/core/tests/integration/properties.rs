//! Property tests: on random instances, degenerate ones included (no eligible region, a
//! battery too small to fly, one UAV, a landing site far away), every planner's plan
//! passes the validator and its reported metrics are the evaluator's.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use sward_core::planner::{self, Budget, PlanContext, Registry};
use sward_core::{evaluate, Fleet, Instance, Physics, Problem, Region};

use crate::strategies;
use strategies::instance;

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Every planner's plan is feasible, its metrics are the evaluator's, and it never
    /// beats the proven upper bound. The searches get a short budget (the default's
    /// rounds add time, not other moves): 256 cases of `sisr`'s 3000 rounds took a minute.
    #[test]
    fn every_planner_returns_feasible_plans(inst in instance(), seed in 0u64..1000) {
        let problem = Problem::new(&inst);
        let bound = sward_core::bound::upper_bound(&problem).bound;
        for planner in Registry::core().iter() {
            let name = planner.info().name;
            let ctx = PlanContext { budget: Budget { iterations: 10, restarts: 1 }, ..PlanContext::seeded(seed) };
            let solution = planner.solve(&problem, &ctx).expect("a core planner never fails");
            prop_assert_eq!(solution.len(), inst.fleet.uavs);
            let plan = planner::to_plan(&problem, name, &solution, 0.0);
            let e = evaluate(&inst, &plan);
            prop_assert!(e.feasible, "{} violated {:?}", name, e.violations);
            prop_assert_eq!(plan.metrics.as_ref().map(|m| m.objective), Some(e.metrics.objective));
            prop_assert!(e.metrics.objective <= bound * (1.0 + 1e-9) + 1e-9, "{} beat the bound: {} > {}", name, e.metrics.objective, bound);
            if inst.regions.iter().all(|r| !r.is_eligible()) {
                prop_assert_eq!(e.metrics.circles, 0);
            }
        }
    }
}

/// A fleet whose battery cannot reach any region stays on the ground.
#[test]
fn tiny_battery_plans_nothing() {
    let inst = Instance {
        airspace: Default::default(),
        format: "sward-instance/1".into(),
        name: "tiny-battery".into(),
        origin: None,
        landing: None,
        fleet: Fleet {
            uavs: 3,
            energy_j: 10.0,
            payload_kg: 100.0,
            reserve: 0.0,
            airframe: None,
        },
        physics: Physics::default(),
        regions: vec![Region {
            id: "a".into(),
            x: 50.0,
            y: 0.0,
            degradation: 0.5,
            circles: 5,
            priority: None,
            polygon: None,
        }],
    };
    let problem = Problem::new(&inst);
    let solution = planner::Registry::core()
        .solve("greedy", &problem, &PlanContext::default())
        .expect("greedy");
    assert!(solution.iter().all(Vec::is_empty));
}
