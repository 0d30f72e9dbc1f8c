//! `sward eval`: a plan or a campaign checked against its instance, its metrics printed
//! for people or as JSON; exit 1 where it is infeasible.

use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use sward_core::campaign::{evaluate_campaign, is_campaign, Campaign};
use sward_core::eval::evaluate_on;
use sward_core::{units, Instance, Plan, Problem};

use crate::io::{describe, for_people, read_instance, read_text, write_text};

#[derive(clap::Args, Debug)]
pub struct Args {
    instance: String,
    plan: String,
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<ExitCode> {
    if args.instance == "-" && args.plan == "-" {
        bail!("only one of INSTANCE and PLAN can be read from standard input");
    }
    let instance = read_instance(&args.instance)?;
    let plan_text = read_text(&args.plan)?;
    if is_campaign(&plan_text) {
        let campaign =
            Campaign::from_json(&plan_text).with_context(|| format!("campaign {}", args.plan))?;
        return report_campaign(&instance, &campaign, args.json);
    }
    let plan = Plan::from_json(&plan_text).with_context(|| format!("plan {}", args.plan))?;
    if plan.instance != instance.name {
        eprintln!(
            "sward: note: the plan names instance {:?}, the instance is {:?}",
            plan.instance, instance.name
        );
    }
    // One indexed problem for the evaluation and the bound.
    let problem = Problem::new(&instance);
    let evaluation = evaluate_on(&problem, &plan);
    if let Some(stored) = &plan.metrics {
        let recomputed = &evaluation.metrics;
        let rel =
            (stored.objective - recomputed.objective).abs() / recomputed.objective.abs().max(1e-12);
        if rel > 1e-6 || stored.circles != recomputed.circles {
            eprintln!(
                "sward: note: the plan's stored metrics (objective {}) disagree with the recomputation ({})",
                stored.objective, recomputed.objective
            );
        }
    }
    if args.json {
        let text = serde_json::to_string_pretty(&evaluation)?;
        write_text("-", &text)?;
    } else {
        let bound = sward_core::bound::upper_bound(&problem);
        write_text("-", &describe(&instance, &evaluation, &bound))?;
    }
    Ok(if evaluation.feasible {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// `sward eval` of a campaign: each sortie against what the sorties before it left, the
/// totals, and whether every sortie is feasible (exit 1 if not).
fn report_campaign(instance: &Instance, campaign: &Campaign, json: bool) -> Result<ExitCode> {
    let checked = evaluate_campaign(instance, campaign);
    let m = &checked.metrics;
    if let Some(stored) = &campaign.metrics {
        let rel = (stored.objective - m.objective).abs() / m.objective.abs().max(1e-12);
        if rel > 1e-6 || stored.circles != m.circles || stored.sorties != m.sorties {
            eprintln!(
                "sward: note: the campaign's stored metrics (objective {}, {} sorties) disagree with the recomputation ({}, {})",
                stored.objective, stored.sorties, m.objective, m.sorties
            );
        }
    }
    if json {
        let value = serde_json::json!({
            "feasible": checked.feasible,
            "metrics": m,
            "sorties": checked.sorties,
        });
        write_text("-", &serde_json::to_string_pretty(&value)?)?;
    } else {
        let mut s = format!(
            "campaign of instance {} with {}: {} sorties, {}\n",
            instance.name,
            campaign.planner,
            m.sorties,
            if checked.feasible {
                "every sortie feasible"
            } else {
                "INFEASIBLE"
            }
        );
        s.push_str(&format!(
            "objective {:.4}  circles {} of {} eligible ({})  makespan {:.1} s ({})\n",
            m.objective,
            m.circles,
            m.eligible_circles,
            units::percent(m.circles as f64 / m.eligible_circles.max(1) as f64),
            m.makespan_s,
            units::duration(m.makespan_s)
        ));
        for (k, e) in checked.sorties.iter().enumerate() {
            s.push_str(&format!(
                "sortie {}: {}  objective {:.4}  circles {}  {}\n",
                k + 1,
                if e.feasible { "feasible" } else { "INFEASIBLE" },
                e.metrics.objective,
                e.metrics.circles,
                for_people(instance, e)
            ));
            for v in &e.violations {
                s.push_str(&format!("sortie {} violation: {v}\n", k + 1));
            }
        }
        write_text("-", &s)?;
    }
    Ok(if checked.feasible {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
