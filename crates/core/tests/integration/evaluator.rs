//! The evaluator against hand computations and against an independent recomputation of
//! docs/MODEL.md written here from the raw JSON, as an outside checker would.

use serde_json::Value;
use sward_core::planner::{self, PlanContext};
use sward_core::{evaluate, Instance, Plan, Problem, Scenario, Violation};

fn tiny() -> Instance {
    Instance::from_json(include_str!("../data/tiny.sward.json"))
        .expect("tiny instance is valid")
        .instance
}

fn plan_of(routes: &[&[(&str, u32)]]) -> Plan {
    let json = serde_json::json!({
        "format": "sward-plan/1", "instance": "tiny", "planner": "hand",
        "routes": routes.iter().enumerate().map(|(u, stops)| serde_json::json!({
            "uav": u,
            "stops": stops.iter().map(|(r, n)| serde_json::json!({"region": r, "circles": n})).collect::<Vec<_>>()
        })).collect::<Vec<_>>()
    });
    Plan::from_json(&json.to_string()).expect("plan parses")
}

/// Recomputes objective, circles, length and per-UAV energy and load straight from
/// docs/MODEL.md: loads as suffix sums, `pow(., 1.5)`, no code shared with the core.
fn reference(instance: &Value, plan: &Value) -> (f64, u64, f64, Vec<(f64, f64)>) {
    let ph = &instance["physics"];
    let g = |k: &str| ph[k].as_f64().expect("physics field");
    let factor =
        (g("gravity").powi(3) / (2.0 * g("air_density") * g("rotor_area_m2") * g("rotors"))).sqrt();
    let f = |load: f64| (g("tare_kg") + load).powf(1.5) * factor;
    let regions = instance["regions"].as_array().expect("regions");
    let find = |id: &str| {
        regions
            .iter()
            .find(|r| r["id"] == id)
            .expect("known region")
    };
    let landing = instance.get("landing").map_or((0.0, 0.0), |l| {
        (
            l["x"].as_f64().unwrap_or(0.0),
            l["y"].as_f64().unwrap_or(0.0),
        )
    });
    let (mut objective, mut circles, mut length) = (0.0, 0u64, 0.0);
    let mut per_uav = Vec::new();
    for route in plan["routes"].as_array().expect("routes") {
        let stops: Vec<(f64, f64, f64, f64, f64)> = route["stops"]
            .as_array()
            .expect("stops")
            .iter()
            .map(|s| {
                let r = find(s["region"].as_str().expect("id"));
                let l = r["degradation"].as_f64().expect("l");
                let n = s["circles"].as_f64().expect("n");
                let q = g("seed_kg_per_circle") * (1.0 + l).powf(g("gamma"));
                let t = g("seeding_j_per_kg") * q + g("photo_j_per_circle");
                let w = r
                    .get("priority")
                    .and_then(Value::as_f64)
                    .unwrap_or(1.0 + (l - 0.3));
                (
                    r["x"].as_f64().expect("x"),
                    r["y"].as_f64().expect("y"),
                    n * q,
                    n * t,
                    w * n,
                )
            })
            .collect();
        if stops.is_empty() {
            per_uav.push((0.0, 0.0));
            continue;
        }
        let mut energy = 0.0;
        let mut at = (0.0, 0.0);
        for k in 0..=stops.len() {
            let next = stops.get(k).map_or(landing, |s| (s.0, s.1));
            let load: f64 = stops[k..].iter().map(|s| s.2).sum();
            let d = ((next.0 - at.0).powi(2) + (next.1 - at.1).powi(2)).sqrt();
            energy += d * f(load);
            length += d;
            if let Some(s) = stops.get(k) {
                energy += s.3;
                objective += s.4;
            }
            at = next;
        }
        circles += route["stops"]
            .as_array()
            .expect("stops")
            .iter()
            .map(|s| s["circles"].as_u64().expect("n"))
            .sum::<u64>();
        per_uav.push((energy, stops.iter().map(|s| s.2).sum()));
    }
    (objective, circles, length, per_uav)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-12)
}

/// A one-stop route's energy and objective equal the hand computation of docs/MODEL.md.
#[test]
fn one_stop_route_matches_hand_computation() {
    let inst = tiny();
    let e = evaluate(&inst, &plan_of(&[&[("a", 4)], &[]]));
    assert!(e.feasible, "{:?}", e.violations);
    let q = 0.15 * 1.5f64.powf(1.5);
    let t = 5e4 * q + 2e4;
    let factor = (9.8f64.powi(3) / (2.0 * 1.024 * 0.2 * 6.0)).sqrt();
    let f = |l: f64| (1.5 + l).powf(1.5) * factor;
    let expected = 100.0 * f(4.0 * q) + 4.0 * t + 100.0 * f(0.0);
    assert!(close(e.metrics.uavs[0].energy_j, expected));
    assert!(close(e.metrics.objective, 4.0 * 1.2));
    assert_eq!(
        e.metrics.uavs[1].energy_j, 0.0,
        "an idle UAV uses no energy"
    );
    assert!(close(e.metrics.length_m, 200.0));
    assert!(close(
        e.metrics.uavs[0].mission_s,
        200.0 / 10.0 + 4.0 * 10.0
    ));
}

/// Every kind of violation is listed, all of them, not only the first.
#[test]
fn validator_lists_every_violation() {
    let mut inst = tiny();
    inst.fleet.energy_j = 5e5;
    let plan = plan_of(&[&[("a", 11), ("zz", 1), ("c", 1)], &[("a", 2), ("b", 20)]]);
    let e = evaluate(&inst, &plan);
    assert!(!e.feasible);
    let has = |f: &dyn Fn(&Violation) -> bool| e.violations.iter().any(f);
    assert!(has(
        &|v| matches!(v, Violation::CirclesOutOfRange { region, .. } if region == "a")
    ));
    assert!(has(
        &|v| matches!(v, Violation::UnknownRegion { region, .. } if region == "zz")
    ));
    assert!(has(
        &|v| matches!(v, Violation::IneligibleRegion { region, .. } if region == "c")
    ));
    assert!(has(
        &|v| matches!(v, Violation::RepeatedRegion { region, .. } if region == "a")
    ));
    // uav 1 carries 2 q(0.5) + 20 q(0.7) = 7.2 kg (fits 10 kg) but needs about 0.9 MJ of 0.5 MJ.
    assert!(has(&|v| matches!(v, Violation::Energy { uav: 1, .. })));
}

/// Payload is checked exactly, and routes must cover each UAV once.
#[test]
fn payload_and_route_count_are_checked() {
    let mut inst = tiny();
    inst.fleet.payload_kg = 1.0;
    inst.fleet.energy_j = 1e9;
    let e = evaluate(&inst, &plan_of(&[&[("b", 20)], &[]]));
    assert!(e
        .violations
        .iter()
        .any(|v| matches!(v, Violation::Payload { uav: 0, .. })));
    let e = evaluate(&inst, &plan_of(&[&[]]));
    assert!(e.violations.iter().any(|v| matches!(
        v,
        Violation::RouteCount {
            expected: 2,
            found: 1
        }
    )));
}

/// The greedy plan of the example is reproduced to 1e-6 by the outside recomputation.
#[test]
fn greedy_plan_metrics_match_independent_recomputation() {
    for (scenario, workload, seed) in [("U4-R60", Some(20), 7), ("U8-R160", None, 3)] {
        let scenario: Scenario = scenario.parse().expect("scenario");
        let instance = scenario.generate(workload, seed);
        let problem = Problem::new(&instance);
        let solution = planner::Registry::core()
            .solve("greedy", &problem, &PlanContext::default())
            .expect("greedy");
        let plan = planner::to_plan(&problem, "greedy", &solution, 0.0);
        let metrics = plan.metrics.clone().expect("metrics");
        let inst_json: Value = serde_json::from_str(&instance.to_json()).expect("json");
        let plan_json: Value = serde_json::from_str(&plan.to_json()).expect("json");
        let (objective, circles, length, per_uav) = reference(&inst_json, &plan_json);
        assert!(
            close(metrics.objective, objective),
            "{} vs {objective}",
            metrics.objective
        );
        assert_eq!(metrics.circles, circles);
        assert!(close(metrics.length_m, length));
        for (um, (energy, load)) in metrics.uavs.iter().zip(per_uav) {
            assert!(close(um.energy_j, energy), "{} vs {energy}", um.energy_j);
            assert!(close(um.payload_kg, load));
            assert!(energy <= instance.fleet.energy_j * (1.0 + 1e-9));
            assert!(load <= instance.fleet.payload_kg);
        }
        assert!(evaluate(&instance, &plan).feasible);
    }
}
