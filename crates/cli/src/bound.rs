//! `sward bound`: a proven upper bound on the objective of any feasible plan, by column
//! generation (seeded by a `best` plan, within `--time-limit`) or the instant Lagrangian
//! bound alone.

use std::time::Instant;

use anyhow::Result;
use clap::ValueEnum;
use sward_core::bound::cg::Outcome;
use sward_core::bound::{column_generation_bound, upper_bound, Bound};
use sward_core::planner::{self, Deadline, PlanContext};
use sward_core::Problem;

use crate::args::parse_time_limit;
use crate::io::{read_instance, write_text};

/// How `sward bound` proves its bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum BoundMethod {
    Cg,
    Lagrangian,
}

#[derive(clap::Args, Debug)]
pub struct Args {
    instance: String,
    /// cg: column generation over ng-routes, seeded by a `best` plan, the Lagrangian
    /// bound where it proves less in the time; lagrangian: the Lagrangian bound of a
    /// linear relaxation alone (instant).
    #[arg(long, value_enum, default_value_t = BoundMethod::Cg)]
    method: BoundMethod,
    /// Stop the column generation after SECONDS, with the least bound it proved.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0, value_parser = parse_time_limit, allow_hyphen_values = true)]
    time_limit: f64,
    #[arg(long)]
    json: bool,
}

/// The share of `--time-limit` that the `best` plan seeding the column generation may
/// take, at most (it usually ends far sooner).
const SEED_SHARE: f64 = 0.2;

pub fn run(args: Args) -> Result<()> {
    let instance = read_instance(&args.instance)?;
    let problem = Problem::new(&instance);
    let start = Instant::now();
    let (b, outcome) = match args.method {
        BoundMethod::Lagrangian => (upper_bound(&problem), None),
        BoundMethod::Cg => {
            let time_limit = args.time_limit;
            let clock = move || start.elapsed().as_secs_f64() / time_limit;
            let deadline = Deadline::new(&clock);
            // The seed plan gets the first part of the time limit, so that `--time-limit`
            // holds for the whole command; the column generation has what is left.
            let seeding = PlanContext {
                deadline: deadline.until(SEED_SHARE),
                ..PlanContext::seeded(1)
            };
            // Where the column generation will not start, no seed plan is made for it.
            let seeds = if sward_core::bound::cg::too_large(&problem) {
                Vec::new()
            } else {
                vec![planner::Planner::solve(
                    &planner::best::Best,
                    &problem,
                    &seeding,
                )?]
            };
            let (b, o) = column_generation_bound(
                &problem,
                &seeds,
                &sward_core::bound::cg::Options::default(),
                &deadline,
            );
            (b, Some(o))
        }
    };
    let ms = start.elapsed().as_secs_f64() * 1e3;
    if args.json {
        write_text("-", &as_json(&b, outcome.as_ref(), ms).to_string())
    } else {
        write_text("-", &format!("{:.6} ({})", b.bound, b.method))?;
        if let Some(o) = outcome.as_ref().filter(|o| o.too_large) {
            eprintln!(
                "sward: column generation takes at most {} regions in reach (its distance table grows with their square), and this field has more: the Lagrangian bound stands ({} iterations, {ms:.0} ms)",
                sward_core::bound::cg::MAX_REGIONS,
                o.iterations
            );
        } else if let Some(o) = &outcome {
            eprintln!(
                "sward: column generation: {} iterations, {} columns, master {:.4}, {}, {:.0} ms",
                o.iterations,
                o.columns,
                o.master,
                if o.converged {
                    "converged (the LP optimum over ng-routes)"
                } else {
                    "stopped before converging"
                },
                ms
            );
        }
        Ok(())
    }
}

/// `sward bound --json`: the bound, its method and time, and the column generation's
/// figures where it ran.
/// The JSON report: numbers only where they are numbers. Where the column generation
/// proved nothing (no pricing finished in the time) its `bound` is left out, and so is a
/// master value that no master problem gave, never written as `null`.
fn as_json(b: &Bound, outcome: Option<&Outcome>, ms: f64) -> serde_json::Value {
    let mut value = serde_json::json!({"bound": b.bound, "method": b.method, "ms": ms});
    if let Some(o) = outcome {
        let mut cg = serde_json::json!({
            "iterations": o.iterations,
            "columns": o.columns,
            "converged": o.converged,
            "too_large": o.too_large,
        });
        if let Some(bound) = o.bound.filter(|v| v.is_finite()) {
            cg["bound"] = bound.into();
        }
        if o.master.is_finite() {
            cg["master"] = o.master.into();
        }
        value["column_generation"] = cg;
    }
    value
}
