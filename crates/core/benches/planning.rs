//! Criterion benchmarks of the core's hot paths: the evaluator, the exact area allocation
//! of one route, the proven upper bound, every registered planner on a small and the
//! largest paper scenario, and the iterated local search's rounds as the field grows
//! (160, 640 and 1280 regions). Sample sizes and measurement times are small so that
//! `cargo bench -p sward-core` stays within a few minutes on a 2-core machine; pass
//! `-- --quick` for a faster, rougher pass, or a name filter (`-- planner/kc`).
//!
//! The planners and the instances are deterministic (fixed seeds), so successive runs
//! measure the same work.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode};
use sward_core::planner::allocation::{allocate, Search};
use sward_core::planner::{self, local_search, sisr, Budget, PlanContext, Solution};
use sward_core::problem::IndexedStop;
use sward_core::{evaluate, Instance, Problem, Scenario};

/// The scenario instance `U{uavs}-R{regions}`, workload drawn per region, seed 1.
fn instance(uavs: usize, regions: usize) -> Instance {
    Scenario { uavs, regions }.generate(None, 1)
}

fn options() -> PlanContext<'static> {
    PlanContext::seeded(1)
}

fn solve(name: &str, problem: &Problem) -> Solution {
    match planner::Registry::core().solve(name, problem, &options()) {
        Ok(solution) => solution,
        Err(e) => panic!("planner {name}: {e}"),
    }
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
    // The route closest to 15 stops.
    let route: Vec<IndexedStop> = solution
        .iter()
        .min_by_key(|r| r.len().abs_diff(15))
        .cloned()
        .unwrap_or_default();
    let order: Vec<usize> = route.iter().map(|stop| stop.region).collect();
    let mut group = c.benchmark_group("allocate");
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    // The planners' budget from the route's own circles (what a polished plan costs to
    // re-check) and from nothing, and a search with no gap allowed, from nothing.
    let exact = Search {
        gap: 0.0,
        nodes: 20_000,
    };
    let cases: [(&str, Search, &[IndexedStop]); 3] = [
        ("polish-from-its-circles", Search::POLISH, &route),
        ("polish-from-nothing", Search::POLISH, &[]),
        ("gap-0-from-nothing", exact, &[]),
    ];
    for (label, search, incumbent) in cases {
        let id = BenchmarkId::new(format!("{}-stops-{label}", order.len()), "U8-R160");
        group.bench_with_input(id, &order, |b, order| {
            b.iter(|| allocate(&problem, black_box(order), incumbent, search))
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
        for name in planner::Registry::core().names() {
            group.bench_with_input(BenchmarkId::new(name, &scenario), &problem, |b, p| {
                b.iter(|| solve(name, black_box(p)))
            });
        }
    }
    group.finish();
}

/// A search from KC's plan with no rounds and with some, at 160, 640 and 1280 regions (8
/// UAVs): the difference over the rounds is one round's cost, the rest what the search
/// does around its rounds, so the growth with the field shows. `improve` runs the search
/// for `iterations` budget iterations, `rounds_per_iteration` rounds each.
fn rounds_growth(
    c: &mut Criterion,
    group: &str,
    iterations: u32,
    rounds_per_iteration: u64,
    improve: fn(&Problem, Solution, &PlanContext<'_>) -> Solution,
) {
    let mut group = c.benchmark_group(group);
    group
        .sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_secs(3));
    // `cargo test` (no `--bench` argument) only checks that the benchmark runs: the
    // smallest field; `cargo bench` measures all three.
    // The harness, not the core: it may read its own arguments.
    #[allow(clippy::disallowed_methods)]
    let measuring = std::env::args().any(|a| a == "--bench");
    let sizes: &[usize] = if measuring { &[160, 640, 1280] } else { &[160] };
    for &regions in sizes {
        let inst = instance(8, regions);
        let problem = Problem::new(&inst);
        let start = solve("kc", &problem);
        for iterations in [0, iterations] {
            let ctx = PlanContext {
                budget: Budget {
                    iterations,
                    restarts: 1,
                },
                ..options()
            };
            let rounds = u64::from(iterations) * rounds_per_iteration;
            let id = BenchmarkId::new(format!("rounds-{rounds}"), format!("U8-R{regions}"));
            group.bench_with_input(id, &problem, |b, p| {
                b.iter(|| improve(black_box(p), start.clone(), &ctx))
            });
        }
    }
    group.finish();
}

/// The local search of `kc+ls` with 0 and 16 rounds (a round: perturb, repair, score;
/// around them the descents and the polish), `-- local_search`.
fn search_rounds(c: &mut Criterion) {
    rounds_growth(c, "local_search", 16, 1, local_search::improve);
}

/// `sisr`'s search with 0 and 200 ruin-and-recreate rounds (around them the first
/// recreate and the polish), `-- sisr`.
fn sisr_rounds(c: &mut Criterion) {
    rounds_growth(c, "sisr", 10, sisr::ROUNDS_PER_ITERATION, sisr::improve);
}

criterion_group!(
    benches,
    evaluator,
    allocation,
    bound,
    planners,
    search_rounds,
    sisr_rounds
);
criterion_main!(benches);
