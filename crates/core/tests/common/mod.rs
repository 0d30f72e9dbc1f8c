//! Helpers shared by the core's test files: the golden generator checks (run natively and
//! in the browser), instance building for small hand-made cases.
#![allow(dead_code)]

use sward_core::planner::{self, PlanContext};
use sward_core::{evaluate, Fleet, Instance, Physics, Point, Problem, Region, Scenario};

/// The pinned generator outputs: (uavs, regions, workload, seed, file text).
pub const GOLDEN: [(usize, usize, Option<u32>, u64, &str); 2] = [
    (
        4,
        60,
        Some(20),
        7,
        include_str!("../data/golden/U4-R60-w20-s7.json"),
    ),
    (
        6,
        100,
        None,
        11,
        include_str!("../data/golden/U6-R100-wmix-s11.json"),
    ),
];

/// The generator reproduces every golden file bit for bit.
pub fn check_golden() {
    for (uavs, regions, workload, seed, text) in GOLDEN {
        let inst = Scenario { uavs, regions }.generate(workload, seed);
        assert_eq!(
            inst.to_json().trim(),
            text.trim(),
            "U{uavs}-R{regions} seed {seed}"
        );
    }
}

/// Writing and reading an instance returns the same numbers, bit for bit.
pub fn check_round_trip() {
    for (m, n, w, seed) in [(4, 60, Some(20), 7), (8, 160, None, 3)] {
        let inst = Scenario {
            uavs: m,
            regions: n,
        }
        .generate(w, seed);
        let back = Instance::from_json(&inst.to_json())
            .expect("valid")
            .instance;
        assert_eq!(back, inst);
    }
}

/// Every registered planner plans `inst` feasibly, with the evaluator's metrics.
pub fn check_planners_feasible(inst: &Instance) {
    let problem = Problem::new(inst);
    for planner in planner::Registry::core().iter() {
        let name = planner.info().name;
        let solution = planner
            .solve(&problem, &PlanContext::default())
            .expect("a core planner never fails");
        let plan = planner::to_plan(&problem, name, &solution, 0.0);
        let e = evaluate(inst, &plan);
        assert!(e.feasible, "{name}: {:?}", e.violations);
        assert!(e.metrics.objective > 0.0, "{name} planned nothing");
        assert_eq!(
            plan.metrics.expect("metrics").objective,
            e.metrics.objective
        );
    }
}

/// A small instance: regions as (x, y, degradation, circles), default physics.
pub fn instance(
    uavs: usize,
    regions: &[(f64, f64, f64, u32)],
    energy_j: f64,
    payload_kg: f64,
    landing: Option<Point>,
) -> Instance {
    Instance {
        airspace: Default::default(),
        format: "sward-instance/1".into(),
        name: "test".into(),
        origin: None,
        landing,
        fleet: Fleet {
            uavs,
            energy_j,
            payload_kg,
            reserve: 0.0,
            airframe: None,
        },
        physics: Physics::default(),
        regions: regions
            .iter()
            .enumerate()
            .map(|(i, &(x, y, degradation, circles))| Region {
                id: format!("r{i}"),
                x,
                y,
                degradation,
                circles,
                priority: None,
                polygon: None,
            })
            .collect(),
    }
}
