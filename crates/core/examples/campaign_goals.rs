//! Measures the campaign planner's designs on paper scenarios that one sortie cannot
//! finish, with their fleets and with a quarter of them: for each sortie goal alone, with
//! and without the makespan balancing, for every goal (the best kept), and for the
//! default, which also folds the last sortie into the others where they hold it, the
//! mean sorties and makespan, how often the
//! campaign meets the fewest-sorties bound, the mean gap of the makespan to its bound
//! (`campaign::makespan_bound_s`), and the planning time, over all instances and then
//! per fleet. Then, on a few quarter fleets, what tells the planner's share of a missing
//! sortie from the bound's: the whole campaign planned as one plan with the bound's
//! sorties times the fleet, the fewest sorties that the column generation proves
//! (`campaign::fewest_sorties_proven`, `PROOF_S` a field at most), and the payload,
//! range and hopper figures of the bound.
//! Sorties are planned by `kc+ls` at its default budget (deterministic, seed 1).
//!
//! `cargo run --release -p sward-core --example campaign_goals` (`-- why`: that look alone)

// A lab tool, not the core: the core's disallowed clocks, arguments and IO
// (`clippy.toml`) do not bind it.
#![allow(clippy::disallowed_methods, clippy::disallowed_types)]

use std::time::Instant;

use sward_core::bound::cg;
use sward_core::campaign::{
    eligible_circles, evaluate_campaign, fewest_sorties_bound, fewest_sorties_proven,
    makespan_bound_s, plan_campaign, CampaignOptions, SortieGoal,
};
use sward_core::planner::{self, Deadline, PlanContext, PlanError, Registry};
use sward_core::problem::IndexedStop;
use sward_core::{Instance, Plan, Problem, Scenario};

/// The time the column generation may take to prove a campaign's fewest sorties, s.
const PROOF_S: f64 = 120.0;

fn kc_ls(left: &Instance, _done: f64) -> Result<Plan, PlanError> {
    let problem = Problem::new(left);
    let solution = Registry::core().solve("kc+ls", &problem, &PlanContext::seeded(1))?;
    Ok(planner::to_plan(&problem, "kc+ls", &solution, 0.0))
}

fn main() {
    // `-- why`: only the closing look at the quarter fleets' missing sortie.
    if std::env::args().nth(1).as_deref() == Some("why") {
        why_one_more();
        return;
    }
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
                    fold: false,
                    ..CampaignOptions::default()
                },
            ));
        }
    }
    designs.push((
        "all goals+balance".to_string(),
        CampaignOptions {
            fold: false,
            ..CampaignOptions::default()
        },
    ));
    designs.push((
        "all goals+balance+fold (default)".to_string(),
        CampaignOptions::default(),
    ));
    let bounds: Vec<usize> = cases.iter().map(fewest_sorties_bound).collect();
    println!(
        "{} instances (U4-R60, U6-R100, U8-R160; workloads 20, 35, 60 and 100; seeds 1-3; the scenario's fleet and a quarter of it); fewest-sorties bound: mean {:.2}",
        cases.len(),
        bounds.iter().sum::<usize>() as f64 / cases.len() as f64
    );
    let full: Vec<bool> = (0..cases.len()).map(|i| i % 2 == 0).collect();
    for (label, keep) in [("full fleets", true), ("quarter fleets", false)] {
        let group: Vec<usize> = (0..cases.len()).filter(|&i| full[i] == keep).collect();
        let mean = group.iter().map(|&i| bounds[i]).sum::<usize>() as f64 / group.len() as f64;
        println!("fewest-sorties bound over the {label}: mean {mean:.2}");
    }
    println!("| design | fleets | mean sorties | at the bound | mean makespan (min) | gap to its bound | all restored | ms |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, options) in &designs {
        let start = Instant::now();
        let outcomes: Vec<(usize, f64, f64, bool)> = cases
            .iter()
            .map(|instance| {
                let planned = plan_campaign(instance, "kc+ls", options, kc_ls).expect("plans");
                let m = planned.campaign.metrics.expect("metrics");
                let floor = makespan_bound_s(instance, options.turnaround_s);
                (
                    m.sorties,
                    m.makespan_s,
                    (m.makespan_s - floor) / floor,
                    m.circles == m.eligible_circles,
                )
            })
            .collect();
        let ms = start.elapsed().as_secs_f64() * 1e3;
        for (label, pick) in [
            ("all", None),
            ("full", Some(true)),
            ("quarter", Some(false)),
        ] {
            let group: Vec<usize> = (0..cases.len())
                .filter(|&i| pick.is_none_or(|keep| full[i] == keep))
                .collect();
            let n = group.len() as f64;
            let sum = |f: &dyn Fn(usize) -> f64| group.iter().map(|&i| f(i)).sum::<f64>();
            println!(
                "| {name} | {label} | {:.2} | {}/{} | {:.1} | {:.1} % | {}/{} | {} |",
                sum(&|i| outcomes[i].0 as f64) / n,
                group
                    .iter()
                    .filter(|&&i| outcomes[i].0 == bounds[i])
                    .count(),
                group.len(),
                sum(&|i| outcomes[i].1) / n / 60.0,
                sum(&|i| outcomes[i].2) / n * 100.0,
                group.iter().filter(|&&i| outcomes[i].3).count(),
                group.len(),
                if pick.is_none() {
                    format!("{ms:.0}")
                } else {
                    String::new()
                }
            );
        }
    }
    why_one_more();
}

/// On four quarter fleets: the whole campaign as one plan with the bound's sorties times
/// the fleet (a UAV per UAV and sortie, each region flown once), and with one sortie
/// more, and what each restores; the default campaign's sorties and the fewest that the
/// column generation proves in `PROOF_S`; then, on two of them, the bound's payload share, how far a battery flies empty, and how full
/// each sortie's hoppers leave the depot.
fn why_one_more() {
    for (uavs, regions, workload) in [(4, 60, 20), (8, 160, 35), (4, 60, 100), (6, 100, 60)] {
        let mut instance = Scenario { uavs, regions }.generate(Some(workload), 1);
        instance.fleet.uavs = uavs / 4;
        let bound = fewest_sorties_bound(&instance);
        let restored_share = |sorties: usize| {
            let mut joint = instance.clone();
            joint.fleet.uavs = instance.fleet.uavs * sorties;
            let problem = Problem::new(&joint);
            let solution = Registry::core()
                .solve("kc+ls", &problem, &PlanContext::seeded(1))
                .expect("plans");
            let restored: u64 = solution
                .iter()
                .flatten()
                .map(|&IndexedStop { circles: n, .. }| u64::from(n))
                .sum();
            100.0 * restored as f64 / eligible_circles(&instance) as f64
        };
        println!(
            "U{uavs}-R{regions}-w{workload}-s1, {} UAV(s): bound {bound} sorties; one plan of {bound} x the fleet restores {:.1} % of the circles, of {} x the fleet {:.1} %",
            instance.fleet.uavs,
            restored_share(bound),
            bound + 1,
            restored_share(bound + 1)
        );
        let planned =
            plan_campaign(&instance, "kc+ls", &CampaignOptions::default(), kc_ls).expect("plans");
        let start = Instant::now();
        let spent = || start.elapsed().as_secs_f64() / PROOF_S;
        let proven = fewest_sorties_proven(
            &instance,
            &planned.campaign,
            &cg::Options::default(),
            &Deadline::new(&spent),
        );
        let short = proven.most_circles.map_or(String::new(), |most| {
            format!(
                " ({} sorties restore at most {most:.1} of the {} circles, it proved)",
                proven.at_least,
                eligible_circles(&instance)
            )
        });
        println!(
            "  flown in {} sorties; the column generation proves at least {} in {:.1} s{short}",
            planned.campaign.sorties.len(),
            proven.at_least,
            start.elapsed().as_secs_f64()
        );
        if workload > 35 {
            continue;
        }
        let problem = Problem::new(&instance);
        let m = instance.fleet.uavs as f64;
        let seed_kg: f64 = instance
            .regions
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_eligible())
            .map(|(i, r)| f64::from(r.circles) * problem.sites[i].seed_kg)
            .sum();
        let checked = evaluate_campaign(&instance, &planned.campaign);
        let hoppers: Vec<String> = checked
            .sorties
            .iter()
            .map(|e| {
                let load: f64 = e.metrics.uavs.iter().map(|u| u.payload_kg).sum();
                format!("{:.0} %", 100.0 * load / (m * instance.fleet.payload_kg))
            })
            .collect();
        println!(
            "  seed {:.2} sorties' payload; a battery flies {:.0} km empty; flown in {} sorties, the hoppers {} full",
            seed_kg / (m * instance.fleet.payload_kg),
            instance.fleet.energy_j / problem.flight_j_per_m(0.0) / 1e3,
            checked.metrics.sorties,
            hoppers.join(", ")
        );
    }
}
