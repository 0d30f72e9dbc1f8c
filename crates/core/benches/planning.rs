//! Criterion benchmarks of the core's hot paths: the evaluator, the exact area allocation
//! of one route, the proven upper bound, and every registered planner on a small and the
//! largest paper scenario. Sample sizes and measurement times are small so that
//! `cargo bench -p sward-core` stays within a few minutes on a 2-core machine; pass
//! `-- --quick` for a faster, rougher pass, or a name filter (`-- planner/kc`).
//!
//! The planners and the instances are deterministic (fixed seeds), so successive runs
//! measure the same work.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode};
use sward_core::planner::allocation::{allocate_capped, Skips, STATE_CAP};
use sward_core::planner::{self, PlanOptions, Solution, PLANNERS};
use sward_core::{evaluate, Instance, Problem, Scenario};

/// The scenario instance `U{uavs}-R{regions}`, workload drawn per region, seed 1.
fn instance(uavs: usize, regions: usize) -> Instance {
    Scenario { uavs, regions }.generate(None, 1)
}

fn options() -> PlanOptions {
    PlanOptions {
        seed: 1,
        ..PlanOptions::default()
    }
}

fn solve(name: &str, problem: &Problem) -> Solution {
    match planner::solve(name, problem, options()) {
        Ok(solution) => solution,
        Err(e) => panic!("planner {name}: {e}"),
    }
}

/// The route of `solution` whose number of stops is closest to `stops`.
fn route_near(solution: &Solution, stops: usize) -> Vec<usize> {
    solution
        .iter()
        .min_by_key(|r| r.len().abs_diff(stops))
        .map(|r| r.iter().map(|&(site, _)| site).collect())
        .unwrap_or_default()
}

fn evaluator(c: &mut Criterion) {
    let inst = instance(8, 160);
    let problem = Problem::new(&inst);
    let plan = planner::to_plan(&problem, "greedy", &solve("greedy", &problem), 0.0);
    assert!(
        evaluate(&inst, &plan).feasible,
        "the greedy plan is feasible"
    );
    let mut group = c.benchmark_group("evaluate");
    group
        .sample_size(50)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    group.bench_function("U8-R160-greedy", |b| {
        b.iter(|| evaluate(black_box(&inst), black_box(&plan)))
    });
    group.finish();
}

fn allocation(c: &mut Criterion) {
    let inst = instance(8, 160);
    let problem = Problem::new(&inst);
    // A route of a strong plan, so the order is a realistic one.
    let solution = solve("kc+ls", &problem);
    let order = route_near(&solution, 15);
    let mut group = c.benchmark_group("allocate_capped");
    // Runs of 0.1 s to 2 s: one iteration per sample, not criterion's growing batches.
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    // The local search's final polish (cap 1000, every stop kept), the same with skips
    // allowed, and the exact programme (the default cap). The exact programme with skips
    // allowed takes about 10 s on this route and is left out.
    let cases = [
        ("polish-cap-1000-skips-never", 1000, Skips::Never),
        ("polish-cap-1000-skips-allowed", 1000, Skips::Allowed),
        ("state-cap-skips-never", STATE_CAP, Skips::Never),
    ];
    for (label, cap, skips) in cases {
        let id = BenchmarkId::new(format!("{}-stops-{label}", order.len()), "U8-R160");
        group.bench_with_input(id, &order, |b, order| {
            b.iter(|| allocate_capped(&problem, black_box(order), None, skips, cap))
        });
    }
    group.finish();
}

fn bound(c: &mut Criterion) {
    let inst = instance(8, 160);
    let problem = Problem::new(&inst);
    let mut group = c.benchmark_group("upper_bound");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    group.bench_function("U8-R160", |b| {
        b.iter(|| sward_core::bound::upper_bound(black_box(&problem)))
    });
    group.finish();
}

fn planners(c: &mut Criterion) {
    let mut group = c.benchmark_group("planner");
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(3));
    for (uavs, regions) in [(4, 60), (8, 160)] {
        let inst = instance(uavs, regions);
        let problem = Problem::new(&inst);
        let scenario = format!("U{uavs}-R{regions}");
        for &(name, _) in PLANNERS {
            group.bench_with_input(BenchmarkId::new(name, &scenario), &problem, |b, p| {
                b.iter(|| solve(name, black_box(p)))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, evaluator, allocation, bound, planners);
criterion_main!(benches);
