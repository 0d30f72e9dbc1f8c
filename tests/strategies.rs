//! Random instances for property tests, degenerate ones included (no eligible region, a
//! battery too small to fly, one UAV, a landing site far away, zero seed mass), under the
//! paper's energy model and the physical one with a reserve: shared by the core's and the
//! learned planners' property tests (`#[path]` includes it).

use proptest::prelude::*;
use sward_core::{Fleet, Instance, Physics, Point, Region, Rotorcraft};

pub fn region() -> impl Strategy<Value = (f64, f64, f64, u32, Option<f64>)> {
    (
        -800.0..1500.0f64,
        -800.0..1500.0f64,
        prop_oneof![0.0..1.0f64, 0.3..0.8f64, Just(0.3), Just(0.8)],
        1u32..40,
        prop::option::weighted(0.2, 0.0..5.0f64),
    )
}

/// An instance of either energy model: a quarter of them physical.
pub fn instance() -> impl Strategy<Value = Instance> {
    prop_oneof![3 => paper_instance(), 1 => physical_instance()]
}

/// An instance under the physical model (docs/PHYSICS.md): an airframe of 2 to 60 kg on a
/// battery of 0.03 to 3 kWh, a reserve, and some regions drawn as squares, so that the
/// stops' circle patterns are charged.
pub fn physical_instance() -> impl Strategy<Value = Instance> {
    (
        paper_instance(),
        (
            2.0..60.0f64,
            0.1..0.8f64,
            4u32..9,
            0.5..0.85f64,
            1.0..2.5f64,
        ),
        (0.0..1.0f64, 0.0..300.0f64, 1.0..5.0f64, 0.0..30.0f64),
        (1.0e5..1.0e7f64, 0.0..0.35f64, 3.0..12.0f64),
        prop::collection::vec(any::<bool>(), 25),
    )
        .prop_map(
            |(
                mut instance,
                (tare_kg, prop_m, rotors, fom, alpha),
                (drag, avionics, vz, climb),
                (energy_j, reserve, speed),
                squares,
            )| {
                instance.physics.tare_kg = tare_kg;
                instance.physics.rotors = rotors;
                instance.physics.rotor_area_m2 = std::f64::consts::PI * prop_m * prop_m;
                instance.physics.speed_mps = speed;
                instance.physics.physical = Some(Rotorcraft {
                    figure_of_merit: fom,
                    mass_exponent: alpha,
                    drag_area_m2: drag,
                    avionics_w: avionics,
                    vertical_speed_mps: vz,
                    climb_m: climb,
                });
                instance.fleet.energy_j = energy_j;
                instance.fleet.reserve = reserve;
                let r = instance.physics.circle_radius_m;
                for (region, square) in instance.regions.iter_mut().zip(squares) {
                    if square {
                        // A square just large enough for the region's circles.
                        let half =
                            (f64::from(region.circles) * std::f64::consts::PI).sqrt() * r / 2.0 + r;
                        let (x, y) = (region.x, region.y);
                        region.polygon = Some(vec![
                            [x - half, y - half],
                            [x + half, y - half],
                            [x + half, y + half],
                            [x - half, y + half],
                        ]);
                    }
                }
                instance
            },
        )
}

/// An instance under the paper's model (docs/MODEL.md).
pub fn paper_instance() -> impl Strategy<Value = Instance> {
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
                airspace: Default::default(),
                format: "sward-instance/1".into(),
                name: "prop".into(),
                origin: None,
                landing: landing.map(|(x, y)| Point::new(x, y)),
                fleet: Fleet {
                    uavs,
                    energy_j,
                    payload_kg,
                    reserve: 0.0,
                    airframe: None,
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
