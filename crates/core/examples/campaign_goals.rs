//! Measures the campaign planner's designs on paper scenarios that one sortie cannot
//! finish, with their fleets and with a quarter of them: for each sortie goal alone, with and without the makespan balancing, and for
//! the default (every goal, the best kept), the mean sorties and makespan, how often the
//! campaign meets the fewest-sorties bound, the mean gap of the makespan to its bound
//! (`campaign::makespan_bound_s`), and the planning time. Sorties are planned
//! by `kc+ls` at its default budget (deterministic, seed 1).
//!
//! `cargo run --release -p sward-core --example campaign_goals`

use std::time::Instant;

use sward_core::campaign::{
    fewest_sorties_bound, makespan_bound_s, plan_campaign, CampaignOptions, SortieGoal,
};
use sward_core::planner::{self, PlanContext, PlanError, Registry};
use sward_core::{Instance, Plan, Problem, Scenario};

fn kc_ls(left: &Instance, _done: f64) -> Result<Plan, PlanError> {
    let problem = Problem::new(left);
    let solution = Registry::core().solve("kc+ls", &problem, &PlanContext::seeded(1))?;
    Ok(planner::to_plan(&problem, "kc+ls", &solution, 0.0))
}

fn main() {
    let mut cases = Vec::new();
    for (uavs, regions) in [(4, 60), (6, 100), (8, 160)] {
        for workload in [20, 35, 60, 100] {
            for seed in 1..=3 {
                let instance = Scenario { uavs, regions }.generate(Some(workload), seed);
                // The same field with a quarter of the fleet: more sorties to pack.
                let mut few = instance.clone();
                few.fleet.uavs = uavs / 4;
                cases.push(instance);
                cases.push(few);
            }
        }
    }
    let mut designs: Vec<(String, CampaignOptions)> = Vec::new();
    for goal in SortieGoal::ALL {
        for balance in [false, true] {
            designs.push((
                format!("{}{}", goal.name(), if balance { "+balance" } else { "" }),
                CampaignOptions {
                    goals: vec![goal],
                    balance,
                    ..CampaignOptions::default()
                },
            ));
        }
    }
    designs.push((
        "all goals+balance (default)".to_string(),
        CampaignOptions::default(),
    ));
    let bounds: Vec<usize> = cases.iter().map(fewest_sorties_bound).collect();
    println!(
        "{} instances (U4-R60, U6-R100, U8-R160; workloads 20, 35, 60 and 100; seeds 1-3; the scenario's fleet and a quarter of it); fewest-sorties bound: mean {:.2}",
        cases.len(),
        bounds.iter().sum::<usize>() as f64 / cases.len() as f64
    );
    println!("| design | mean sorties | at the bound | mean makespan (min) | gap to its bound | all restored | ms |");
    println!("|---|---|---|---|---|---|---|");
    for (name, options) in &designs {
        let (mut sorties, mut at_bound, mut makespan, mut gap, mut complete) = (0, 0, 0.0, 0.0, 0);
        let start = Instant::now();
        for (instance, &bound) in cases.iter().zip(&bounds) {
            let planned = plan_campaign(instance, "kc+ls", options, kc_ls).expect("plans");
            let m = planned.campaign.metrics.expect("metrics");
            sorties += m.sorties;
            at_bound += usize::from(m.sorties == bound);
            makespan += m.makespan_s;
            let floor = makespan_bound_s(instance, options.turnaround_s);
            gap += (m.makespan_s - floor) / floor;
            complete += usize::from(m.circles == m.eligible_circles);
        }
        let n = cases.len() as f64;
        println!(
            "| {name} | {:.2} | {at_bound}/{} | {:.1} | {:.1} % | {complete}/{} | {:.0} |",
            sorties as f64 / n,
            cases.len(),
            makespan / n / 60.0,
            gap / n * 100.0,
            cases.len(),
            start.elapsed().as_secs_f64() * 1e3
        );
    }
}
