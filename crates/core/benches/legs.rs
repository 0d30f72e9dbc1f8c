//! Criterion benchmarks of the legs around no-fly zones (docs/AIRSPACE.md), against the
//! targets of issue 27: the leg table of U8-R160 with 10 zones of up to 8 vertices in at
//! most 50 ms, of U8-R1280 with 100 zones in at most 2 s (both built by `Problem::new`,
//! which tables them), and `kc` on U8-R160 with 10 zones at most 1.5 times its time on
//! the open field (the two are measured side by side). Seeds are fixed: successive runs
//! measure the same work.

use std::hint::black_box;
use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use sward_core::planner::{self, PlanContext};
use sward_core::{scenario, Instance, Problem, Scenario};

/// `U{uavs}-R{regions}`, seed 1, with `zones` no-fly zones of `sward generate --no-fly`.
fn field(uavs: usize, regions: usize, zones: usize) -> Instance {
    let mut inst = Scenario { uavs, regions }.generate(None, 1);
    scenario::add_no_fly(&mut inst, zones, 1);
    if let Err(e) = inst.check() {
        panic!("the generated field is refused: {e}");
    }
    inst
}

fn leg_table(c: &mut Criterion) {
    let mut group = c.benchmark_group("legs");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    let small = field(8, 160, 10);
    group.bench_function("table/U8-R160-10-zones", |b| {
        b.iter(|| Problem::new(black_box(&small)))
    });
    let large = field(8, 1280, 100);
    group
        .sample_size(10)
        .sampling_mode(SamplingMode::Flat)
        .measurement_time(Duration::from_secs(20));
    group.bench_function("table/U8-R1280-100-zones", |b| {
        b.iter(|| Problem::new(black_box(&large)))
    });
    group.finish();
}

fn kc_with_zones(c: &mut Criterion) {
    let mut group = c.benchmark_group("legs/kc");
    group
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for zones in [0, 10] {
        let inst = field(8, 160, zones);
        let problem = Problem::new(&inst);
        let registry = planner::Registry::core();
        group.bench_function(format!("U8-R160-{zones}-zones"), |b| {
            b.iter(|| registry.solve("kc", black_box(&problem), &PlanContext::seeded(1)))
        });
    }
    group.finish();
}

criterion_group!(benches, leg_table, kc_with_zones);
criterion_main!(benches);
