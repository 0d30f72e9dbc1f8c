//! Property tests: on random instances, degenerate ones included (no eligible region, a
//! battery too small to fly, one UAV, a landing site far away), every planner's plan
//! passes the validator and its reported metrics are the evaluator's.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use sward_core::planner::{self, PlanContext, Registry};
use sward_core::{evaluate, Fleet, Instance, Physics, Point, Problem, Region};

fn region() -> impl Strategy<Value = (f64, f64, f64, u32, Option<f64>)> {
    (
        -800.0..1500.0f64,
        -800.0..1500.0f64,
        prop_oneof![0.0..1.0f64, 0.3..0.8f64, Just(0.3), Just(0.8)],
        1u32..40,
        prop::option::weighted(0.2, 0.0..5.0f64),
    )
}

fn instance() -> impl Strategy<Value = Instance> {
    (
        1usize..6,
        prop::collection::vec(region(), 0..25),
        prop_oneof![1.0e3..1.0e5f64, 1.0e5..1.0e7f64, 1.0e7..1.0e8f64],
        prop_oneof![Just(0.0), 0.0..5.0f64, 5.0..200.0f64],
        prop::option::of(prop_oneof![
            (-2000.0..2000.0f64, -2000.0..2000.0f64),
            (5.0e4..1.0e5f64, -1.0e5..1.0e5f64)
        ]),
        0.0..0.5f64,
    )
        .prop_map(
            |(uavs, regions, energy_j, payload_kg, landing, kappa)| Instance {
                format: "sward-instance/1".into(),
                name: "prop".into(),
                origin: None,
                landing: landing.map(|(x, y)| Point::new(x, y)),
                fleet: Fleet {
                    uavs,
                    energy_j,
                    payload_kg,
                },
                physics: Physics {
                    seed_kg_per_circle: kappa,
                    ..Physics::default()
                },
                regions: regions
                    .into_iter()
                    .enumerate()
                    .map(|(i, (x, y, degradation, circles, priority))| Region {
                        id: format!("r{i}"),
                        x,
                        y,
                        degradation,
                        circles,
                        priority,
                        polygon: None,
                    })
                    .collect(),
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Every planner's plan is feasible, its metrics are the evaluator's, and it never
    /// beats the proven upper bound.
    #[test]
    fn every_planner_returns_feasible_plans(inst in instance(), seed in 0u64..1000) {
        let problem = Problem::new(&inst);
        let bound = sward_core::bound::upper_bound(&problem).bound;
        for planner in Registry::core().iter() {
            let name = planner.info().name;
            let solution = planner.solve(&problem, &PlanContext::seeded(seed)).expect("a core planner never fails");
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
        format: "sward-instance/1".into(),
        name: "tiny-battery".into(),
        origin: None,
        landing: None,
        fleet: Fleet {
            uavs: 3,
            energy_j: 10.0,
            payload_kg: 100.0,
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
