//! A mutation fuzzer for every parser of the core, on stable Rust and deterministic: each
//! round takes a seed file (the test data of the repository), mutates it (bit flips,
//! cut and repeated ranges, hostile tokens such as `1e308`, `NaN`, `-1`,
//! `18446744073709551615`, a byte order mark, splices of another seed) and feeds it to the
//! instance, plan, GeoJSON and TOP readers. Nothing may panic; what a reader accepts must
//! pass the instance checks, index, bound, evaluate and export without panicking, and any
//! plan read must evaluate against an instance without panicking.
//!
//! Bounded for CI (`FUZZ_ROUNDS` rounds per reader); `SWARD_FUZZ_ROUNDS=200000 cargo test
//! --release -p sward-core --test fuzz` runs longer, `SWARD_FUZZ_SEED` another stream.
#![cfg(not(target_arch = "wasm32"))]

use std::panic::{catch_unwind, AssertUnwindSafe};

use sward_core::rng::SeededRng;
use sward_core::{
    evaluate, geojson_export, geojson_import, top, GeoOrigin, Instance, Plan, Problem,
};

/// Rounds per reader in a default test run.
const FUZZ_ROUNDS: usize = 20_000;

const INSTANCES: [&str; 5] = [
    include_str!("data/tiny.sward.json"),
    include_str!("../../../tests/data/pinned/two-uavs-six-regions.sward.json"),
    include_str!("../../../tests/data/pinned/far-landing.sward.json"),
    include_str!("../../cli/tests/data/small.sward.json"),
    include_str!("../../cli/tests/data/bow-tie.json"),
];
const PLANS: [&str; 2] = [
    include_str!("../../cli/tests/data/infeasible.plan.json"),
    include_str!("../../cli/tests/data/unknown-region.plan.json"),
];
const GEOJSON: [&str; 3] = [
    include_str!("data/geojson/good.geojson"),
    include_str!("data/geojson/tiny.geojson"),
    include_str!("data/geojson/bow_tie.geojson"),
];
const TOP: [&str; 2] = [
    include_str!("../../cli/tests/data/tiny.top.txt"),
    include_str!("../../cli/tests/data/bad.top.txt"),
];

/// Tokens that have broken readers elsewhere.
const HOSTILE: [&str; 18] = [
    "1e308",
    "-1e308",
    "NaN",
    "Infinity",
    "-1",
    "0",
    "18446744073709551615",
    "1e30",
    "null",
    "[]",
    "{}",
    "\"\"",
    "\u{feff}",
    "[[0,0],[0,0],[0,0]]",
    "[0,0,0]",
    "\"polygon\":[[0,0],[1,1],[1,0],[0,1]],",
    "\"circles\":1000000,",
    "\n",
];

fn rounds() -> usize {
    std::env::var("SWARD_FUZZ_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(FUZZ_ROUNDS)
}

fn stream_seed() -> u64 {
    std::env::var("SWARD_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x5eed_f022)
}

/// One mutation of `seed`, splicing from `other` now and then; always valid UTF-8 (the
/// readers take `&str`), so byte edits that break it are mended lossily.
fn mutate(seed: &str, other: &str, rng: &mut SeededRng) -> String {
    let mut bytes = seed.as_bytes().to_vec();
    for _ in 0..1 + rng.index(4) {
        let n = bytes.len().max(1);
        match rng.index(6) {
            0 if !bytes.is_empty() => {
                let at = rng.index(bytes.len());
                bytes[at] ^= 1 << rng.index(8);
            }
            1 if !bytes.is_empty() => {
                let from = rng.index(bytes.len());
                let to = (from + 1 + rng.index(16)).min(bytes.len());
                bytes.drain(from..to);
            }
            2 if !bytes.is_empty() => {
                let from = rng.index(bytes.len());
                let to = (from + 1 + rng.index(32)).min(bytes.len());
                let copy = bytes[from..to].to_vec();
                let at = rng.index(bytes.len());
                bytes.splice(at..at, copy);
            }
            3 | 4 => {
                let token = HOSTILE[rng.index(HOSTILE.len())].as_bytes();
                let at = rng.index(n);
                // Replace a number where one starts nearby, else insert.
                let end = bytes[at.min(bytes.len())..]
                    .iter()
                    .position(|b| !(b.is_ascii_digit() || b"+-.eE".contains(b)))
                    .map_or(bytes.len(), |k| at.min(bytes.len()) + k);
                bytes.splice(at.min(bytes.len())..end, token.iter().copied());
            }
            _ => {
                let o = other.as_bytes();
                if !o.is_empty() {
                    let from = rng.index(o.len());
                    let to = (from + 1 + rng.index(64)).min(o.len());
                    let at = rng.index(n).min(bytes.len());
                    bytes.splice(at..at, o[from..to].iter().copied());
                }
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// Runs `read` on `rounds()` mutations of `seeds`; a panic fails with the input that
/// caused it, cut to a readable length.
fn fuzz(what: &str, seeds: &[&str], read: impl Fn(&str)) {
    let mut rng = SeededRng::new(stream_seed() ^ what.len() as u64);
    for round in 0..rounds() {
        let seed = seeds[rng.index(seeds.len())];
        let other = seeds[rng.index(seeds.len())];
        let input = mutate(seed, other, &mut rng);
        if catch_unwind(AssertUnwindSafe(|| read(&input))).is_err() {
            let shown: String = input.chars().take(2000).collect();
            panic!("{what}: round {round} panicked on input:\n{shown}");
        }
    }
}

/// What an accepted instance must survive: its checks, the index, the bound, the
/// evaluation of an empty plan and the GeoJSON export.
fn exercise(instance: &Instance) {
    assert!(
        instance.check().is_ok(),
        "an accepted instance fails its checks"
    );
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
    let _ = evaluate(instance, &empty);
    let origin = GeoOrigin {
        lon: 103.85,
        lat: 36.05,
    };
    let _ = geojson_export::export_string(instance, &empty, Some(origin));
}

#[test]
fn the_instance_reader_never_panics_and_what_it_accepts_is_sound() {
    fuzz("instance", &INSTANCES, |text| {
        if let Ok(loaded) = Instance::from_json(text) {
            exercise(&loaded.instance);
        }
    });
}

#[test]
fn the_plan_reader_never_panics_and_any_plan_it_reads_evaluates() {
    let instances: Vec<Instance> = INSTANCES
        .iter()
        .filter_map(|t| Instance::from_json(t).ok().map(|l| l.instance))
        .collect();
    assert!(instances.len() >= 3, "the seed instances must load");
    fuzz("plan", &PLANS, |text| {
        if let Ok(plan) = Plan::from_json(text) {
            for instance in &instances {
                let e = evaluate(instance, &plan);
                assert!(e.metrics.objective.is_finite());
            }
        }
    });
}

#[test]
fn the_geojson_reader_never_panics_and_what_it_imports_is_sound() {
    let base = Instance::from_json(INSTANCES[1]).expect("seed").instance;
    fuzz("geojson", &GEOJSON, |text| {
        if let Ok(imported) = geojson_import::import(text, &base) {
            exercise(&imported.instance);
        }
    });
}

#[test]
fn the_top_reader_never_panics_and_what_it_imports_is_sound() {
    fuzz("top", &TOP, |text| {
        if let Ok(instance) = top::import_top("fuzz", text) {
            exercise(&instance);
        }
    });
}
