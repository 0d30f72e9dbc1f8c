//! Tunes `sisr`: runs the search with the given parameter sets at a time limit on the
//! team-orienteering files of a directory (mean gap to their best-known scores) and on
//! paper scenarios (mean objective), and prints one line a set.
//!
//! `cargo run --release -p sward-core --example sisr_tune -- SECONDS TOP_DIR [SCENARIOS] [SET...]`
//!
//! `SCENARIOS` is a comma-separated list such as `U8-R160:20:1` (scenario, workload or
//! `mix`, seed), or `-` for none; a `SET` is `key=value,...` over the fields of
//! `sward_core::planner::sisr::Params` (`mean_removed`, `max_string`, `blink`, `near`,
//! `t_start`, `t_end`) `seeds` (runs a case, seeds 1..=seeds, averaged) and `restarts` (each run the
//! best of that many, splitting the time); none runs the defaults.

// A lab tool, not the core: the core's disallowed clocks, arguments and IO
// (`clippy.toml`) do not bind it.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::time::Instant;

use sward_core::planner::sisr::{improve_with, Params};
use sward_core::planner::{Budget, Deadline, PlanContext};
use sward_core::{Instance, Problem, Scenario};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let dir = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/top").into());
    let scenarios = args.get(2).cloned().unwrap_or_else(|| "-".into());
    let sets: Vec<String> = if args.len() > 3 {
        args[3..].to_vec()
    } else {
        vec![String::new()]
    };
    let mut cases: Vec<(String, Instance, Option<f64>)> = Vec::new();
    let bks = std::fs::read_to_string(format!("{dir}/bks.csv")).unwrap_or_default();
    for line in bks.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        let (Some(name), Some(score)) = (fields.first(), fields.get(3)) else {
            continue;
        };
        let Ok(text) = std::fs::read_to_string(format!("{dir}/{name}.txt")) else {
            continue;
        };
        let instance = sward_core::top::import_top(name, &text).expect("a TOP file");
        cases.push((name.to_string(), instance, score.parse().ok()));
    }
    for spec in scenarios.split(',').filter(|s| *s != "-" && !s.is_empty()) {
        let parts: Vec<&str> = spec.split(':').collect();
        let scenario: Scenario = parts[0].parse().expect("a scenario such as U8-R160");
        let workload = parts.get(1).and_then(|w| w.parse().ok());
        let seed = parts.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
        cases.push((spec.to_string(), scenario.generate(workload, seed), None));
    }
    for set in &sets {
        let mut params = Params::default();
        let mut seeds = 1u64;
        let mut restarts = 1u64;
        for kv in set.split(',').filter(|s| !s.is_empty()) {
            let (k, v) = kv.split_once('=').expect("key=value");
            let x: f64 = v.parse().expect("a number");
            match k {
                "mean_removed" => params.mean_removed = x,
                "max_string" => params.max_string = x,
                "blink" => params.blink = x,
                "near" => params.near = x as usize,
                "t_start" => params.t_start = x,
                "t_end" => params.t_end = x,
                "seeds" => seeds = x as u64,
                "restarts" => restarts = x as u64,
                _ => panic!("unknown parameter {k}"),
            }
        }
        let (mut gaps, mut objectives) = (Vec::new(), Vec::new());
        let mut line = String::new();
        for (name, instance, best_known) in &cases {
            let problem = Problem::new(instance);
            let mut sum = 0.0;
            for seed in 1..=seeds {
                let mut kept = 0.0f64;
                for r in 0..restarts {
                    let started = Instant::now();
                    let limit = seconds / restarts as f64;
                    let clock = || started.elapsed().as_secs_f64() / limit;
                    let ctx = PlanContext {
                        budget: Budget {
                            iterations: Budget::UNTIL_DEADLINE,
                            restarts: 1,
                        },
                        deadline: Deadline::new(&clock),
                        ..PlanContext::seeded(seed * 1000 + r)
                    };
                    let start = vec![Vec::new(); problem.uavs];
                    let solution = improve_with(&problem, start, &ctx, &params);
                    assert!(solution.iter().all(|r| problem.route_feasible(r)));
                    let o: f64 = solution.iter().map(|r| problem.route_objective(r)).sum();
                    kept = kept.max(o);
                }
                sum += kept;
            }
            let objective = sum / seeds as f64;
            match best_known {
                Some(b) => {
                    let gap = 100.0 * (b - objective) / b;
                    gaps.push(gap);
                    line += &format!(" {name}:{gap:.2}");
                }
                None => {
                    objectives.push(objective);
                    line += &format!(" {name}:{objective:.1}");
                }
            }
        }
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        println!(
            "[{set}] gap {:.3} % objective {:.2} |{line}",
            mean(&gaps),
            mean(&objectives)
        );
    }
}
