//! How a plan is made for `sward solve` and `sward campaign`: the planner options, the
//! planner looked up once with its models loaded, and the wall clock the core does not
//! read.

use std::time::Instant;

use anyhow::{bail, Result};
use sward_core::eval::evaluate_on;
use sward_core::planner::{self, Budget, Deadline, PlanContext};
use sward_core::{Plan, Problem};

use crate::args::parse_time_limit;
use crate::policy;

/// How a plan is made: `sward solve`'s and `sward campaign`'s planner options.
#[derive(clap::Args, Debug, Clone)]
pub struct PlanArgs {
    #[arg(long, default_value = "greedy")]
    pub planner: String,
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Local-search rounds of the +ls planners (sisr and best: 20 ruin-and-recreate
    /// rounds each) [default: 150].
    #[arg(long)]
    iterations: Option<u32>,
    /// Independent starts of the +ls planners, the best kept [default: 1].
    #[arg(long)]
    restarts: Option<u32>,
    /// Stop searching after SECONDS of planning (the searching planners: kc+ls, sisr,
    /// best, kc-bfprl, mapdp+ls); without --iterations the search runs until then.
    #[arg(long, value_name = "SECONDS", value_parser = parse_time_limit, allow_hyphen_values = true)]
    time_limit: Option<f64>,
    /// The learned planners' models: a directory laid out as web/assets/policy
    /// (encoder.onnx and decoder.onnx of the BFPRL policy; mapdp/ and camp/ with
    /// theirs) [default: the shipped models].
    #[arg(long, value_name = "DIR")]
    policy: Option<std::path::PathBuf>,
}

/// A planner of the registry with its models loaded, ready to plan instances.
pub struct Planning {
    pub args: PlanArgs,
    planner: &'static dyn planner::Planner,
    models: Option<sward_policy::Models>,
}

impl Planning {
    pub fn new(args: PlanArgs) -> Result<Self> {
        let planner = sward_policy::decode::registry().get(&args.planner)?;
        let models = if planner.info().needs_model {
            let (models, errors) = policy::load(args.policy.as_deref(), &[args.planner.as_str()]);
            if let Some(e) = errors.into_iter().next() {
                return Err(e);
            }
            Some(models)
        } else {
            None
        };
        if args.time_limit.is_some() && !planner.info().searches {
            eprintln!(
                "sward: note: {} does not search, so --time-limit changes nothing",
                args.planner
            );
        }
        Ok(Planning {
            args,
            planner,
            models,
        })
    }

    /// The search budget the options ask for: rounds until the deadline where a time
    /// limit is given without `--iterations`.
    fn budget(&self) -> Budget {
        let default = Budget::default();
        Budget {
            iterations: self
                .args
                .iterations
                .unwrap_or(if self.args.time_limit.is_some() {
                    Budget::UNTIL_DEADLINE
                } else {
                    default.iterations
                }),
            restarts: self.args.restarts.unwrap_or(default.restarts).max(1),
        }
    }

    /// Plans `instance`, checked by the evaluator, with its planning time.
    pub fn plan(&self, instance: &sward_core::Instance) -> Result<(Plan, sward_core::Evaluation)> {
        let name = &self.args.planner;
        let problem = Problem::new(instance);
        let start = Instant::now();
        // The core reads no clock: the deadline is the share of the limit spent,
        // measured here.
        let spent = |limit: f64| move || start.elapsed().as_secs_f64() / limit;
        let clock = self.args.time_limit.map(spent);
        let mut ctx = PlanContext {
            budget: self.budget(),
            ..PlanContext::seeded(self.args.seed)
        };
        if let Some(clock) = &clock {
            ctx.deadline = Deadline::new(clock);
            // Searching until the time limit, a plan that meets the proven bound is
            // optimal and ends the search (the budget's rounds alone keep the plan the
            // same on every target, so they search on).
            ctx = ctx.with_ceiling(sward_core::bound::upper_bound(&problem).bound);
        }
        if let Some(models) = &self.models {
            ctx = ctx.with_models(models);
        }
        let solution = self.planner.solve(&problem, &ctx)?;
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let plan = planner::to_plan(&problem, name, &solution, ms);
        let evaluation = evaluate_on(&problem, &plan);
        if !evaluation.feasible {
            bail!(
                "planner {name} produced an infeasible plan ({}); please report this",
                evaluation.violations[0]
            );
        }
        if let Some(field) = plan.metrics.as_ref().and_then(|m| m.non_finite()) {
            bail!("the plan's {field} is not a finite number, so it is not written; please report this");
        }
        Ok((plan, evaluation))
    }
}
