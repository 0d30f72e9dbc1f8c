//! How much any single-UAV planner can give inside KC: the KC scheduler around the greedy
//! route planner (`kc`) against KC around a long local search on each UAV's sub-problem
//! (`kc+ls` on a one-UAV instance of the UAV's regions, `ITERATIONS` rounds, best of
//! `RESTARTS` starts; 200 and 2 unless given), a route planner far slower than any the
//! project ships. Prints the mean objective and planning time of both per fleet size and
//! overall, and the ratio of the objectives.
//!
//! `cargo run --release -p sward-core --example route_ceiling [ITERATIONS RESTARTS]`

// A lab tool, not the core: the core's disallowed clocks, arguments and IO
// (`clippy.toml`) do not bind it.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::time::Instant;

use sward_core::planner::kc::{self, KcParams};
use sward_core::planner::route::{GreedyRoute, RoutePlanner};
use sward_core::planner::{Budget, PlanContext, PlanError, Progress, Registry};
use sward_core::problem::IndexedStop;
use sward_core::scenario::{Scenario, PAPER_REGIONS, PAPER_UAVS};
use sward_core::Problem;

/// Workload levels measured: the lightest, a middle one and the heaviest.
const WORKLOADS: [u32; 3] = [10, 20, 35];
/// The instance seed of every configuration, as the bench's first instance.
const SEED: u64 = 1;

/// A route planner that solves the UAV's regions as a one-UAV instance with `kc+ls`.
struct SearchRoute {
    budget: Budget,
}

impl RoutePlanner for SearchRoute {
    fn name(&self) -> &'static str {
        "search"
    }

    fn plan_route(
        &self,
        problem: &Problem,
        sites: &[usize],
        seed: u64,
        _progress: Progress<'_>,
    ) -> Result<Vec<IndexedStop>, PlanError> {
        let sites: Vec<usize> = sites
            .iter()
            .copied()
            .filter(|&s| problem.sites[s].eligible)
            .collect();
        if sites.is_empty() {
            return Ok(Vec::new());
        }
        let mut one = problem.instance.clone();
        one.regions = sites
            .iter()
            .map(|&s| problem.instance.regions[s].clone())
            .collect();
        one.fleet.uavs = 1;
        let sub = Problem::new(&one);
        let options = PlanContext {
            budget: self.budget,
            ..PlanContext::seeded(seed)
        };
        let route = Registry::core()
            .solve("kc+ls", &sub, &options)?
            .into_iter()
            .next()
            .unwrap_or_default();
        // The sub-problem is the fleet's own physics over fewer regions, so its route fits
        // here too (`main` checks every plan).
        Ok(route
            .into_iter()
            .map(|stop| IndexedStop::new(sites[stop.region], stop.circles))
            .collect())
    }
}

fn main() -> Result<(), String> {
    let arg = |k: usize, default: u32| -> Result<u32, String> {
        std::env::args().nth(k).map_or(Ok(default), |v| {
            v.parse()
                .map_err(|_| format!("argument {k} must be a whole number, got {v:?}"))
        })
    };
    let budget = Budget {
        iterations: arg(1, 200)?,
        restarts: arg(2, 2)?,
    };
    let search = SearchRoute { budget };
    let params = KcParams::default();
    println!(
        "KC around the greedy route planner and around kc+ls per UAV ({} rounds, best of {}), workloads {WORKLOADS:?}, seed {SEED}",
        budget.iterations, budget.restarts
    );
    println!("| fleet | configurations | kc | kc around the search | ratio | kc ms | search ms |");
    println!("|---|---:|---:|---:|---:|---:|---:|");
    // (objective, milliseconds) summed, for kc and for KC around the search.
    type Totals = [(f64, f64); 2];
    let row = |name: String, n: usize, [greedy, search]: Totals| {
        let n = n as f64;
        println!(
            "| {name} | {n} | {:.2} | {:.2} | {:.4} | {:.1} | {:.1} |",
            greedy.0 / n,
            search.0 / n,
            search.0 / greedy.0,
            greedy.1 / n,
            search.1 / n
        );
    };
    let (mut all, mut all_n): (Totals, usize) = ([(0.0, 0.0); 2], 0);
    for uavs in PAPER_UAVS {
        let (mut fleet, mut n): (Totals, usize) = ([(0.0, 0.0); 2], 0);
        for regions in PAPER_REGIONS {
            for workload in WORKLOADS {
                let instance = Scenario { uavs, regions }.generate(Some(workload), SEED);
                let problem = Problem::new(&instance);
                let planners: [&dyn RoutePlanner; 2] = [&GreedyRoute, &search];
                for (planner, total) in planners.into_iter().zip(fleet.iter_mut()) {
                    let started = Instant::now();
                    let plan = kc::plan(&problem, planner, &params, SEED, Progress::NONE)
                        .map_err(|e| e.to_string())?;
                    total.1 += started.elapsed().as_secs_f64() * 1e3;
                    if !plan.iter().all(|r| problem.route_feasible(r)) {
                        return Err(format!("{} planned an infeasible plan", planner.name()));
                    }
                    total.0 += plan.iter().map(|r| problem.route_objective(r)).sum::<f64>();
                }
                n += 1;
            }
        }
        row(format!("U{uavs}"), n, fleet);
        for (a, f) in all.iter_mut().zip(fleet) {
            a.0 += f.0;
            a.1 += f.1;
        }
        all_n += n;
    }
    row("all".to_string(), all_n, all);
    Ok(())
}
