//! `sward solve`: plans an instance, writes the `sward-plan/1`, and says on standard
//! error what the plan restores and how near the proven bound it is.

use anyhow::Result;
use sward_core::Problem;

use crate::io::{read_instance, write_text};
use crate::planning::{PlanArgs, Planning};

#[derive(clap::Args, Debug)]
pub struct Args {
    instance: String,
    #[command(flatten)]
    planning: PlanArgs,
    #[arg(short, long, default_value = "-")]
    output: String,
}

pub fn run(args: Args) -> Result<()> {
    let planning = Planning::new(args.planning)?;
    let name = &planning.args.planner;
    let instance = read_instance(&args.instance)?;
    let problem = Problem::new(&instance);
    let (plan, evaluation) = planning.plan(&instance)?;
    let ms = plan.metrics.as_ref().map_or(0.0, |m| m.planning_ms);
    write_text(&args.output, &plan.to_json())?;
    let m = &evaluation.metrics;
    let bound = sward_core::bound::upper_bound(&problem);
    eprintln!(
        "sward: {name}: objective {:.2}, {} circles in {} regions, {}, {:.1} ms; {}",
        m.objective,
        m.circles,
        m.regions_served,
        sward_core::units::area(m.area_m2),
        ms,
        bound.verdict(m.objective)
    );
    Ok(())
}
