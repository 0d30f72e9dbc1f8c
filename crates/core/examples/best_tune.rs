//! Tunes `best` on the paper's grid: runs its design with the given settings at a time
//! limit on every configuration of the default bench (4, 6 and 8 UAVs; 60 to 160
//! regions; mixed workloads; seeds 1 and 2), one instance after another on one thread,
//! and prints the mean objective of each setting.
//!
//! `cargo run --release -p sward-core --example best_tune -- SECONDS [SET...]`
//!
//! A `SET` is `key=value,...` over `share` (the annealing's share of the time, the local
//! search has the rest; 1: `sisr` alone) and `runs` (`sisr`'s independent runs a start,
//! 0: `sisr::runs`); none runs the defaults. Timed runs vary with the machine's speed:
//! compare settings within one run of the command.

// A lab tool, not the core: the core's disallowed clocks, arguments and IO
// (`clippy.toml`) do not bind it.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::time::Instant;

use sward_core::planner::{local_search, sisr, Budget, Deadline, PlanContext};
use sward_core::{Problem, Scenario};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds: f64 = args.first().and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let sets: Vec<String> = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        vec![String::new()]
    };
    let mut cases = Vec::new();
    for uavs in [4, 6, 8] {
        for regions in [60, 80, 100, 120, 140, 160] {
            for seed in 1..=2 {
                cases.push((seed, Scenario { uavs, regions }.generate(None, seed)));
            }
        }
    }
    for set in &sets {
        let (mut share, mut params) = (0.6, sisr::Params::default());
        for kv in set.split(',').filter(|s| !s.is_empty()) {
            let (k, v) = kv.split_once('=').expect("key=value");
            let x: f64 = v.parse().expect("a number");
            match k {
                "share" => share = x,
                "runs" => params.runs = x as u32,
                _ => panic!("unknown setting {k}"),
            }
        }
        let mut sum = 0.0;
        for (seed, instance) in &cases {
            let problem = Problem::new(instance);
            let started = Instant::now();
            let clock = || started.elapsed().as_secs_f64() / seconds;
            let ctx = PlanContext {
                budget: Budget {
                    iterations: Budget::UNTIL_DEADLINE,
                    restarts: 1,
                },
                deadline: Deadline::new(&clock),
                ..PlanContext::seeded(*seed)
            };
            let annealing = PlanContext {
                deadline: ctx.deadline.until(share),
                ..ctx
            };
            let mut solution = sisr::solve_with(&problem, &annealing, &params).expect("plans");
            if share < 1.0 {
                let searching = PlanContext {
                    deadline: ctx.deadline.after(share),
                    ..ctx
                };
                solution = local_search::improve(&problem, solution, &searching);
            }
            assert!(solution.iter().all(|r| problem.route_feasible(r)));
            sum += solution
                .iter()
                .map(|r| problem.route_objective(r))
                .sum::<f64>();
        }
        println!("[{set}] mean objective {:.2}", sum / cases.len() as f64);
    }
}
