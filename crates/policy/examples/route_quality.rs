//! How good the learned route planner is on its own ground: single-UAV sub-instances of
//! the training distribution (12 each of 10, 20, 30, 40 and 50 regions, seeds apart from
//! training and validation), planned by the greedy route planner, the imitation teacher
//! (`kc+ls` with its 40 rounds, or a longer search when asked) and the shipped policy
//! decoded best-of-K for several K. Prints each one's total objective over the greedy
//! route planner's, and its time; and the proven upper bound's total over the same.
//!
//! `cargo run --release -p sward-policy --example route_quality [POLICY_DIR [ROUNDS STARTS]]`

use std::time::Instant;

use sward_core::bound::upper_bound;
use sward_core::env::generator::sub_instance_of_size;
use sward_core::planner::route::{GreedyRoute, RoutePlanner};
use sward_core::planner::{Budget, PlanContext, PlanError, Progress, Registry};
use sward_core::problem::IndexedStop;
use sward_core::Problem;
use sward_policy::decode::PolicyRoute;
use sward_policy::Policy;

/// Seeds of these instances start here, apart from training's and validation's.
const SEEDS: u64 = 1 << 41;
const SIZES: [usize; 5] = [10, 20, 30, 40, 50];
const PER_SIZE: usize = 12;
const SAMPLES: [usize; 4] = [0, 3, 7, 15];

/// A named single-UAV planner over a problem and its candidate sites.
type Planner<'a> = (
    String,
    Box<dyn Fn(&Problem, &[usize]) -> Result<Vec<IndexedStop>, PlanError> + 'a>,
);

fn main() -> Result<(), String> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "web/assets/policy".to_string());
    let count = |k: usize, default: u32| -> Result<u32, String> {
        std::env::args().nth(k).map_or(Ok(default), |v| {
            v.parse()
                .map_err(|_| format!("argument {k} must be a whole number, got {v:?}"))
        })
    };
    // The imitation teacher's own budget unless asked for a longer search.
    let teacher = (count(2, 40)?, count(3, 1)?);
    let read = |name: &str| {
        std::fs::read(format!("{dir}/{name}")).map_err(|e| format!("{dir}/{name}: {e}"))
    };
    let policy = Policy::from_onnx(&read("encoder.onnx")?, &read("decoder.onnx")?)
        .map_err(|e| e.to_string())?;
    let mut planners: Vec<Planner> = vec![
        (
            "greedy route planner".into(),
            Box::new(|p: &Problem, sites: &[usize]| {
                GreedyRoute.plan_route(p, sites, 0, Progress::NONE)
            }),
        ),
        (
            format!(
                "teacher (kc+ls, {} rounds, best of {})",
                teacher.0, teacher.1
            ),
            Box::new(|p: &Problem, _: &[usize]| {
                let options = PlanContext {
                    budget: Budget {
                        iterations: teacher.0,
                        restarts: teacher.1,
                    },
                    ..PlanContext::seeded(1)
                };
                Ok(Registry::core()
                    .solve("kc+ls", p, &options)?
                    .into_iter()
                    .next()
                    .unwrap_or_default())
            }),
        ),
    ];
    for k in SAMPLES {
        let policy = &policy;
        planners.push((
            format!("policy, best of greedy + {k} sampled"),
            Box::new(move |p: &Problem, sites: &[usize]| {
                PolicyRoute::new(policy, k).plan_route(p, sites, 1, Progress::NONE)
            }),
        ));
    }
    let mut totals = vec![(0.0f64, 0.0f64); planners.len()];
    let mut bound_total = 0.0;
    for (g, &regions) in SIZES.iter().enumerate() {
        for i in 0..PER_SIZE {
            let instance = sub_instance_of_size(SEEDS + (g * 1000 + i) as u64, regions);
            let problem = Problem::new(&instance);
            let sites: Vec<usize> = (0..problem.sites.len()).collect();
            bound_total += upper_bound(&problem).bound;
            for ((name, plan), total) in planners.iter().zip(totals.iter_mut()) {
                let started = Instant::now();
                let route = plan(&problem, &sites).map_err(|e| format!("{name}: {e}"))?;
                total.1 += started.elapsed().as_secs_f64() * 1e3;
                if !problem.route_feasible(&route) {
                    return Err(format!("{name} planned an infeasible route"));
                }
                total.0 += problem.route_objective(&route);
            }
        }
    }
    let routes = (SIZES.len() * PER_SIZE) as f64;
    println!("{} single-UAV sub-instances, policy {dir}", routes);
    println!("| planner | objective vs greedy route planner | mean ms a route |");
    println!("|---|---:|---:|");
    for ((name, _), (objective, ms)) in planners.iter().zip(&totals) {
        println!(
            "| {name} | {:.4} | {:.2} |",
            objective / totals[0].0,
            ms / routes
        );
    }
    println!(
        "| proven upper bound | {:.4} | |",
        bound_total / totals[0].0
    );
    Ok(())
}
