//! What every fuzz target checks once a reader accepts its input: an accepted instance
//! passes its own checks and survives the index, the bound, the evaluation of an empty
//! plan and the GeoJSON export; a plan that reads evaluates against every seed instance
//! to a finite objective. The targets (`fuzz_targets/`) only feed the readers.
//!
//! Built and run by `cargo xtask fuzz` (coverage-guided libFuzzer on stable Rust, the
//! seed corpus and `hostile.dict` from the repository). The layout is cargo-fuzz's, for
//! `cargo fuzz run -s none NAME` from `crates/core` (not tried: no cargo-fuzz here).

use sward_core::{evaluate, geojson_export, GeoOrigin, Instance, Plan, Problem};

/// Instances that the plan target evaluates every plan it reads against, and the base
/// that GeoJSON imports take their fleet from.
const SEED_INSTANCES: [&str; 3] = [
    include_str!("../../tests/data/tiny.sward.json"),
    include_str!("../../../../tests/data/pinned/two-uavs-six-regions.sward.json"),
    include_str!("../../../../tests/data/pinned/far-landing.sward.json"),
];

/// The seed instances, loaded; a seed that fails to load is a broken repository, not a
/// finding, so it panics with its index.
pub fn seed_instances() -> Vec<Instance> {
    SEED_INSTANCES
        .iter()
        .enumerate()
        .map(|(k, text)| match Instance::from_json(text) {
            Ok(loaded) => loaded.instance,
            Err(e) => panic!("seed instance {k} does not load: {e}"),
        })
        .collect()
}

/// The fuzzer's bytes as the `&str` the readers take; invalid UTF-8 is mended lossily so
/// that every input reaches a reader.
pub fn text_of(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

/// What an accepted instance must survive.
pub fn exercise(instance: &Instance) {
    if let Err(e) = instance.check() {
        panic!("an accepted instance fails its checks: {e}");
    }
    let problem = Problem::new(instance);
    let bound = sward_core::bound::upper_bound(&problem);
    assert!(bound.bound.is_finite(), "bound {}", bound.bound);
    let empty = Plan {
        format: sward_core::plan::PLAN_FORMAT.to_string(),
        instance: instance.name.clone(),
        planner: "none".to_string(),
        routes: Vec::new(),
        metrics: None,
    };
    let evaluation = evaluate(instance, &empty);
    assert!(evaluation.metrics.objective.is_finite());
    let origin = GeoOrigin {
        lon: 103.85,
        lat: 36.05,
    };
    let _ = geojson_export::export_string(instance, &empty, Some(origin));
}

/// What a plan that reads must survive: evaluation against every seed instance.
pub fn evaluate_everywhere(plan: &Plan, instances: &[Instance]) {
    for instance in instances {
        let e = evaluate(instance, plan);
        assert!(
            e.metrics.objective.is_finite(),
            "objective {} on {}",
            e.metrics.objective,
            instance.name
        );
    }
}
