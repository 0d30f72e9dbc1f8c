//! How much any single-UAV planner can give inside KC: the KC scheduler around the greedy
//! route planner (`kc`) against KC around a long local search on each UAV's sub-problem
//! (`kc+ls` on a one-UAV instance of the UAV's regions, `--iterations` rounds, best of
//! `--restarts` starts), a route planner far slower than any the project ships. Prints the
//! mean objective of both per fleet size and overall, and the ratio.
//!
//! `cargo run --release -p sward-core --example route_ceiling [ITERATIONS RESTARTS]`

use sward_core::planner::kc::{self, KcParams};
use sward_core::planner::local_search::Budget;
use sward_core::planner::route::{GreedyRoute, RoutePlanner};
use sward_core::planner::{self, PlanOptions};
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

    fn plan_route(&self, problem: &Problem, sites: &[usize], seed: u64) -> Vec<IndexedStop> {
        let sites: Vec<usize> = sites
            .iter()
            .copied()
            .filter(|&s| problem.sites[s].eligible)
            .collect();
        if sites.is_empty() {
            return Vec::new();
        }
        let mut one = problem.instance.clone();
        one.regions = sites
            .iter()
            .map(|&s| problem.instance.regions[s].clone())
            .collect();
        one.fleet.uavs = 1;
        let sub = Problem::new(&one);
        let options = PlanOptions {
            seed,
            budget: self.budget,
        };
        let route = planner::solve("kc+ls", &sub, options)
            .ok()
            .and_then(|s| s.into_iter().next())
            .unwrap_or_default();
        let route: Vec<IndexedStop> = route.into_iter().map(|(k, n)| (sites[k], n)).collect();
        // The sub-problem is the fleet's own physics over fewer regions, so its route fits
        // here too; the check keeps the measurement honest should that ever change.
        if problem.route_feasible(&route) {
            route
        } else {
            GreedyRoute.plan_route(problem, &sites, seed)
        }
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
    println!("| fleet | configurations | kc | kc around the search | ratio |");
    println!("|---|---:|---:|---:|---:|");
    let (mut all_greedy, mut all_search, mut all_n) = (0.0, 0.0, 0usize);
    for uavs in PAPER_UAVS {
        let (mut greedy_total, mut search_total, mut n) = (0.0, 0.0, 0usize);
        for regions in PAPER_REGIONS {
            for workload in WORKLOADS {
                let instance = Scenario { uavs, regions }.generate(Some(workload), SEED);
                let problem = Problem::new(&instance);
                for (planner, total) in [
                    (&GreedyRoute as &dyn RoutePlanner, &mut greedy_total),
                    (&search, &mut search_total),
                ] {
                    let plan = kc::plan(&problem, planner, &params, SEED);
                    if !plan.iter().all(|r| problem.route_feasible(r)) {
                        return Err(format!("{} planned an infeasible plan", planner.name()));
                    }
                    *total += plan.iter().map(|r| problem.route_objective(r)).sum::<f64>();
                }
                n += 1;
            }
        }
        println!(
            "| U{uavs} | {n} | {:.2} | {:.2} | {:.4} |",
            greedy_total / n as f64,
            search_total / n as f64,
            search_total / greedy_total
        );
        all_greedy += greedy_total;
        all_search += search_total;
        all_n += n;
    }
    println!(
        "| all | {all_n} | {:.2} | {:.2} | {:.4} |",
        all_greedy / all_n as f64,
        all_search / all_n as f64,
        all_search / all_greedy
    );
    Ok(())
}
