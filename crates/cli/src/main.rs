//! `sward`: the command line of FORMATS.md. Every failure ends in one line on standard
//! error and a non-zero exit, never a panic or a backtrace.

mod bench;
mod calibrate;
mod io;
mod policy;

use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use sward_core::eval::evaluate_on;
use sward_core::planner::{self, Budget, Deadline, PlanContext};
use sward_core::{GeoOrigin, Plan, Point, Problem, Scenario};

use crate::io::{read_instance, read_text, write_text};

#[derive(Parser, Debug)]
#[command(
    name = "sward",
    version,
    about = "Plan aerial seeding of degraded grassland with a drone fleet"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// How `sward bound` proves its bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum BoundMethod {
    Cg,
    Lagrangian,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generate a paper scenario (U{m}-R{N}, workload, seed) as a sward-instance/1.
    Generate {
        #[arg(long)]
        scenario: String,
        /// Circles per region (10, 15, 20, 25, 30 or 35); without it drawn per region.
        #[arg(long)]
        workload: Option<u32>,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Georeference the depot at LON,LAT.
        #[arg(long, value_parser = parse_origin, allow_hyphen_values = true)]
        origin: Option<GeoOrigin>,
        /// End every route at X,Y (metres) instead of the depot.
        #[arg(long, value_parser = parse_point, allow_hyphen_values = true)]
        landing: Option<Point>,
        /// Add this many regions outside the restorable band (not counted in N).
        #[arg(long, default_value_t = 0)]
        ineligible: usize,
        /// Give every region a square polygon of its circles' area.
        #[arg(long)]
        polygons: bool,
        #[arg(short, long, default_value = "-")]
        output: String,
    },
    /// Plan an instance and print the sward-plan/1.
    Solve {
        instance: String,
        #[arg(long, default_value = "greedy")]
        planner: String,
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
        #[arg(short, long, default_value = "-")]
        output: String,
    },
    /// Check a plan against its instance and print its metrics; exit 1 if infeasible.
    Eval {
        instance: String,
        plan: String,
        #[arg(long)]
        json: bool,
    },
    /// A proven upper bound on the objective of any feasible plan.
    Bound {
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
    },
    /// Export a plan as GeoJSON (RFC 7946, WGS84).
    Export {
        instance: String,
        plan: String,
        /// The depot's LON,LAT when the instance has no origin (or to override it).
        #[arg(long, value_parser = parse_origin, allow_hyphen_values = true)]
        origin: Option<GeoOrigin>,
        #[arg(short, long, default_value = "-")]
        output: String,
    },
    /// Convert a Chao team-orienteering file into a sward-instance/1.
    ImportTop {
        file: String,
        /// Instance name (default: the file's stem).
        #[arg(long)]
        name: Option<String>,
        #[arg(short, long, default_value = "-")]
        output: String,
    },
    /// List the planners.
    Planners,
    /// Measure the calibration criteria of MODEL.md over the paper grid.
    Calibrate(calibrate::Args),
    /// The paper's tables: planners side by side over the scenario grid (and TOP files).
    Bench(bench::Args),
}

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected two numbers A,B, got {s:?}"))?;
    let a: f64 = a
        .trim()
        .parse()
        .map_err(|_| format!("{a:?} is not a number"))?;
    let b: f64 = b
        .trim()
        .parse()
        .map_err(|_| format!("{b:?} is not a number"))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(format!("{s:?} has a number that is not finite"));
    }
    Ok((a, b))
}

fn parse_origin(s: &str) -> Result<GeoOrigin, String> {
    let (lon, lat) = parse_pair(s)?;
    if !(-180.0..=180.0).contains(&lon) || !(-89.0..=89.0).contains(&lat) {
        return Err(format!(
            "origin {s:?} is not LON,LAT with |lon| <= 180 and |lat| <= 89"
        ));
    }
    Ok(GeoOrigin { lon, lat })
}

/// The longest time limit taken: a day.
const MAX_TIME_LIMIT_S: f64 = 86_400.0;

pub(crate) fn parse_time_limit(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of seconds"))?;
    if !(t > 0.0 && t <= MAX_TIME_LIMIT_S) {
        return Err(format!(
            "{s:?} is not a time limit between 0 and {MAX_TIME_LIMIT_S} seconds"
        ));
    }
    Ok(t)
}

fn parse_point(s: &str) -> Result<Point, String> {
    parse_pair(s).map(|(x, y)| Point::new(x, y))
}

fn main() -> ExitCode {
    // A last guard: should anything panic, say so in one line instead of a backtrace.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown".to_string());
        eprintln!("sward: internal error: {msg}");
    }));
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return argument_error(&e),
    };
    match run(cli.command) {
        Ok(code) => code,
        Err(e) => {
            if io::is_broken_pipe(&e) {
                return ExitCode::SUCCESS;
            }
            eprintln!("sward: error: {}", one_line(&format!("{e:#}")));
            ExitCode::from(2)
        }
    }
}

/// Help and version go to standard output as clap writes them; an argument error is one
/// line on standard error (clap's own message, without its usage block), exit 2.
fn argument_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        let _ = e.print();
        return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
            ExitCode::from(2)
        } else {
            ExitCode::SUCCESS
        };
    }
    // clap's message is its first paragraph (the usage and the hint follow blank lines).
    let text = e.render().to_string();
    let message = one_line(
        &text
            .lines()
            .skip_while(|l| l.trim().is_empty())
            .take_while(|l| !l.trim().is_empty())
            .collect::<Vec<_>>()
            .join(" "),
    );
    let message = message.trim_start_matches("error: ");
    eprintln!("sward: error: {} (see sward --help)", quote_short(message));
    ExitCode::from(2)
}

/// At most `MAX_QUOTE` characters of `s`, cut with an ellipsis: a one-line error never
/// echoes a whole line of a hostile file.
fn quote_short(s: &str) -> String {
    const MAX_QUOTE: usize = 200;
    if s.chars().count() <= MAX_QUOTE {
        s.to_string()
    } else {
        let cut: String = s.chars().take(MAX_QUOTE).collect();
        format!("{cut}…")
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

fn run(command: Command) -> Result<ExitCode> {
    match command {
        Command::Generate {
            scenario,
            workload,
            seed,
            origin,
            landing,
            ineligible,
            polygons,
            output,
        } => {
            let scenario: Scenario = scenario.parse()?;
            if let Some(w) = workload {
                sward_core::scenario::check_workload(w)?;
            }
            let mut instance = scenario.generate(workload, seed);
            instance.origin = origin;
            instance.landing = landing;
            let room = sward_core::model::limits::MAX_REGIONS - instance.regions.len();
            if ineligible > room {
                bail!("--ineligible must be at most {room} (an instance holds at most {} regions), got {ineligible}", sward_core::model::limits::MAX_REGIONS);
            }
            sward_core::scenario::add_ineligible(&mut instance, ineligible, seed);
            if polygons {
                sward_core::scenario::add_square_polygons(&mut instance);
            }
            write_text(&output, &instance.to_json())?;
        }
        Command::Solve {
            instance,
            planner: name,
            seed,
            iterations,
            restarts,
            time_limit,
            policy,
            output,
        } => {
            let registry = sward_policy::decode::registry();
            let planner = registry.get(&name)?;
            let instance = read_instance(&instance)?;
            let models = if planner.info().needs_model {
                let (models, errors) = policy::load(policy.as_deref(), &[name.as_str()]);
                if let Some(e) = errors.into_iter().next() {
                    return Err(e);
                }
                Some(models)
            } else {
                None
            };
            if time_limit.is_some() && !planner.info().searches {
                eprintln!("sward: note: {name} does not search, so --time-limit changes nothing");
            }
            let problem = Problem::new(&instance);
            let default = Budget::default();
            let budget = Budget {
                iterations: iterations.unwrap_or(if time_limit.is_some() {
                    Budget::UNTIL_DEADLINE
                } else {
                    default.iterations
                }),
                restarts: restarts.unwrap_or(default.restarts).max(1),
            };
            let start = Instant::now();
            // The core reads no clock: the deadline is the share of the limit spent,
            // measured here.
            let spent = |limit: f64| move || start.elapsed().as_secs_f64() / limit;
            let clock = time_limit.map(spent);
            let mut ctx = PlanContext {
                budget,
                ..PlanContext::seeded(seed)
            };
            if let Some(clock) = &clock {
                ctx.deadline = Deadline::new(clock);
            }
            if let Some(models) = &models {
                ctx = ctx.with_models(models);
            }
            let solution = planner.solve(&problem, &ctx)?;
            let ms = start.elapsed().as_secs_f64() * 1e3;
            let plan = planner::to_plan(&problem, &name, &solution, ms);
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
            write_text(&output, &plan.to_json())?;
            let m = &evaluation.metrics;
            let bound = sward_core::bound::upper_bound(&problem);
            eprintln!(
                "sward: {name}: objective {:.2}, {} circles in {} regions, {:.1} ms; {}",
                m.objective,
                m.circles,
                m.regions_served,
                ms,
                bound.verdict(m.objective)
            );
        }
        Command::Eval {
            instance,
            plan,
            json,
        } => {
            if instance == "-" && plan == "-" {
                bail!("only one of INSTANCE and PLAN can be read from standard input");
            }
            let instance = read_instance(&instance)?;
            let plan_text = read_text(&plan)?;
            let plan = Plan::from_json(&plan_text).with_context(|| format!("plan {plan}"))?;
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
                let rel = (stored.objective - recomputed.objective).abs()
                    / recomputed.objective.abs().max(1e-12);
                if rel > 1e-6 || stored.circles != recomputed.circles {
                    eprintln!(
                        "sward: note: the plan's stored metrics (objective {}) disagree with the recomputation ({})",
                        stored.objective, recomputed.objective
                    );
                }
            }
            if json {
                let text = serde_json::to_string_pretty(&evaluation)?;
                write_text("-", &text)?;
            } else {
                let bound = sward_core::bound::upper_bound(&problem);
                write_text("-", &io::describe(&instance, &evaluation, &bound))?;
            }
            if !evaluation.feasible {
                return Ok(ExitCode::from(1));
            }
        }
        Command::Bound {
            instance,
            method,
            time_limit,
            json,
        } => {
            let instance = read_instance(&instance)?;
            let problem = Problem::new(&instance);
            let start = Instant::now();
            let (b, outcome) = match method {
                BoundMethod::Lagrangian => (sward_core::bound::upper_bound(&problem), None),
                BoundMethod::Cg => {
                    let seed = planner::Planner::solve(
                        &planner::best::Best,
                        &problem,
                        &PlanContext::seeded(1),
                    )?;
                    let clock = move || start.elapsed().as_secs_f64() / time_limit;
                    let (b, o) = sward_core::bound::column_generation_bound(
                        &problem,
                        &[seed],
                        &sward_core::bound::cg::Options::default(),
                        &Deadline::new(&clock),
                    );
                    (b, Some(o))
                }
            };
            let ms = start.elapsed().as_secs_f64() * 1e3;
            if json {
                let mut value = serde_json::json!({"bound": b.bound, "method": b.method, "ms": ms});
                if let Some(o) = &outcome {
                    value["column_generation"] = serde_json::json!({
                        "bound": o.bound,
                        "master": o.master,
                        "iterations": o.iterations,
                        "columns": o.columns,
                        "converged": o.converged,
                    });
                }
                write_text("-", &value.to_string())?;
            } else {
                write_text("-", &format!("{:.6} ({})", b.bound, b.method))?;
                if let Some(o) = &outcome {
                    eprintln!(
                        "sward: column generation: {} iterations, {} columns, master {:.4}, {}, {:.0} ms",
                        o.iterations,
                        o.columns,
                        o.master,
                        if o.converged { "converged (the LP optimum over ng-routes)" } else { "stopped before converging" },
                        ms
                    );
                }
            }
        }
        Command::Export {
            instance,
            plan,
            origin,
            output,
        } => {
            if instance == "-" && plan == "-" {
                bail!("only one of INSTANCE and PLAN can be read from standard input");
            }
            let instance = read_instance(&instance)?;
            let plan_text = read_text(&plan)?;
            let plan = Plan::from_json(&plan_text).with_context(|| format!("plan {plan}"))?;
            let text = sward_core::geojson_export::export_string(&instance, &plan, origin)?;
            write_text(&output, &text)?;
        }
        Command::ImportTop { file, name, output } => {
            let text = read_text(&file)?;
            let name = name.unwrap_or_else(|| {
                std::path::Path::new(&file)
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .map(|s| s.trim_end_matches(".txt").to_string())
                    .unwrap_or_else(|| "top".to_string())
            });
            let instance = sward_core::top::import_top(&name, &text)
                .with_context(|| format!("TOP file {file}"))?;
            write_text(&output, &instance.to_json())?;
        }
        Command::Planners => {
            let mut text = String::new();
            for info in sward_policy::decode::registry().infos() {
                text.push_str(&format!("{:<13} {}\n", info.name, info.description));
            }
            write_text("-", &text)?;
        }
        Command::Calibrate(args) => calibrate::run(args)?,
        Command::Bench(args) => bench::run(args)?,
    }
    Ok(ExitCode::SUCCESS)
}
