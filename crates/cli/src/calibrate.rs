//! `sward calibrate`: measures docs/MODEL.md's calibration criteria (share of circles restored,
//! UAVs on which energy or payload binds, energy efficiency) over the paper grid, for the
//! calibrated constants or for trial ones given as flags.

use anyhow::Result;
use sward_core::calibration::{FleetRule, FLEET_RULE, SEED_KG_PER_CIRCLE};
use sward_core::planner::{PlanContext, Registry};
use sward_core::scenario::{PAPER_REGIONS, PAPER_UAVS, WORKLOADS};
use sward_core::{eval::metrics_of, Problem, Scenario};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Instances per configuration (seeds 1..=K).
    #[arg(long, default_value_t = 2)]
    seeds: u64,
    #[arg(long, default_value = "greedy")]
    planner: String,
    /// Trial kappa (kg per circle).
    #[arg(long)]
    kappa: Option<f64>,
    /// Trial share of the offered circles each UAV is sized for.
    #[arg(long)]
    share: Option<f64>,
    /// Trial hopper margin over the sized seed load.
    #[arg(long)]
    hopper_margin: Option<f64>,
    /// Trial route-length factor.
    #[arg(long)]
    route_factor: Option<f64>,
    /// Print every configuration, not only the summary.
    #[arg(long)]
    table: bool,
}

#[derive(Debug, Clone, Default)]
struct Row {
    uavs: usize,
    regions: usize,
    workload: u32,
    energy_j: f64,
    payload_kg: f64,
    restored: f64,
    energy_bound: f64,
    payload_bound: f64,
    efficiency: f64,
}

pub fn run(args: Args) -> Result<()> {
    let rule = FleetRule {
        share: args.share.unwrap_or(FLEET_RULE.share),
        hopper_margin: args.hopper_margin.unwrap_or(FLEET_RULE.hopper_margin),
        route_factor: args.route_factor.unwrap_or(FLEET_RULE.route_factor),
    };
    let kappa = args.kappa.unwrap_or(SEED_KG_PER_CIRCLE);
    let mut configs = Vec::new();
    for &m in &PAPER_UAVS {
        for &n in &PAPER_REGIONS {
            for &w in &WORKLOADS {
                configs.push((m, n, w));
            }
        }
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunks: Vec<Vec<(usize, usize, u32)>> = (0..threads)
        .map(|t| configs.iter().skip(t).step_by(threads).copied().collect())
        .collect();
    let mut rows: Vec<Row> = std::thread::scope(|scope| {
        let handles: Vec<_> = chunks
            .iter()
            .map(|chunk| {
                let planner = args.planner.as_str();
                scope.spawn(move || -> Result<Vec<Row>> {
                    chunk
                        .iter()
                        .map(|&(m, n, w)| measure(m, n, w, args.seeds, planner, rule, kappa))
                        .collect()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(anyhow::anyhow!("a worker panicked")))
            })
            .collect::<Result<Vec<Vec<Row>>>>()
            .map(|v| v.into_iter().flatten().collect())
    })?;
    rows.sort_by_key(|r| (r.uavs, r.regions, r.workload));
    println!(
        "calibration: kappa {kappa} kg/circle; share {}, hopper margin {}, route factor {}; planner {}, {} seeds per configuration",
        rule.share, rule.hopper_margin, rule.route_factor, args.planner, args.seeds
    );
    if args.table {
        println!("| config | E_max (J) | Q (kg) | restored | energy binds | payload binds | efficiency |");
        println!("|---|---|---|---|---|---|---|");
        for r in &rows {
            println!(
                "| U{}-R{}-w{} | {:.3e} | {:.1} | {:.3} | {:.2} | {:.2} | {:.3} |",
                r.uavs,
                r.regions,
                r.workload,
                r.energy_j,
                r.payload_kg,
                r.restored,
                r.energy_bound,
                r.payload_bound,
                r.efficiency
            );
        }
    }
    let min = |f: fn(&Row) -> f64| rows.iter().map(f).fold(f64::INFINITY, f64::min);
    let max = |f: fn(&Row) -> f64| rows.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let mean = |f: fn(&Row) -> f64| rows.iter().map(f).sum::<f64>() / rows.len() as f64;
    let in_range = rows
        .iter()
        .filter(|r| (1.0e7..=7.59e7).contains(&r.energy_j))
        .count();
    println!(
        "restored share of circles: min {:.3}, max {:.3} (target 0.30 to 0.90)",
        min(|r| r.restored),
        max(|r| r.restored)
    );
    println!(
        "UAVs with energy binding (<3% left): mean {:.3}, min over configurations {:.3} (target >= 0.5)",
        mean(|r| r.energy_bound),
        min(|r| r.energy_bound)
    );
    println!(
        "UAVs with payload binding (<3% left): mean {:.3}, configurations with some {} of {}",
        mean(|r| r.payload_bound),
        rows.iter().filter(|r| r.payload_bound > 0.0).count(),
        rows.len()
    );
    println!(
        "energy efficiency per configuration: min {:.3}, max {:.3}, mean {:.3} (target mean 0.45 to 0.65)",
        min(|r| r.efficiency),
        max(|r| r.efficiency),
        mean(|r| r.efficiency)
    );
    println!(
        "E_max: {:.3e} to {:.3e} J; within the paper's 1.0e7 to 7.59e7 J in {} of {} configurations",
        min(|r| r.energy_j),
        max(|r| r.energy_j),
        in_range,
        rows.len()
    );
    Ok(())
}

fn measure(
    m: usize,
    n: usize,
    w: u32,
    seeds: u64,
    planner_name: &str,
    rule: FleetRule,
    kappa: f64,
) -> Result<Row> {
    let mut row = Row {
        uavs: m,
        regions: n,
        workload: w,
        ..Row::default()
    };
    for seed in 1..=seeds {
        let mut instance = Scenario {
            uavs: m,
            regions: n,
        }
        .generate(Some(w), seed);
        instance.physics.seed_kg_per_circle = kappa;
        let offered: u64 = instance.regions.iter().map(|r| r.circles as u64).sum();
        let side = sward_core::scenario::field_side_m(n);
        instance.fleet = rule.fleet(m, n, offered, side, &instance.physics);
        let problem = Problem::new(&instance);
        let solution =
            Registry::core().solve(planner_name, &problem, &PlanContext::seeded(seed))?;
        let metrics = metrics_of(&problem, &solution, 0.0);
        let e = instance.fleet.energy_j;
        let q = instance.fleet.payload_kg;
        row.energy_j = e;
        row.payload_kg = q;
        row.restored += metrics.circles as f64 / offered as f64;
        let uavs = metrics.uavs.len() as f64;
        row.energy_bound += metrics
            .uavs
            .iter()
            .filter(|u| u.energy_left_j < 0.03 * e)
            .count() as f64
            / uavs;
        row.payload_bound += metrics
            .uavs
            .iter()
            .filter(|u| u.payload_kg > 0.97 * q)
            .count() as f64
            / uavs;
        row.efficiency += metrics.energy_efficiency;
    }
    let k = seeds as f64;
    row.restored /= k;
    row.energy_bound /= k;
    row.payload_bound /= k;
    row.efficiency /= k;
    Ok(row)
}
