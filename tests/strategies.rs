//! Random instances for property tests, degenerate ones included (no eligible region, a
//! battery too small to fly, one UAV, a landing site far away, zero seed mass): shared by
//! the core's and the learned planners' property tests (`#[path]` includes it).

use proptest::prelude::*;
use sward_core::{Fleet, Instance, Physics, Point, Region};

pub fn region() -> impl Strategy<Value = (f64, f64, f64, u32, Option<f64>)> {
    (
        -800.0..1500.0f64,
        -800.0..1500.0f64,
        prop_oneof![0.0..1.0f64, 0.3..0.8f64, Just(0.3), Just(0.8)],
        1u32..40,
        prop::option::weighted(0.2, 0.0..5.0f64),
    )
}

pub fn instance() -> impl Strategy<Value = Instance> {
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
