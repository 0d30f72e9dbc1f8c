//! `sward`: the command line of docs/FORMATS.md. Every failure ends in one line on standard
//! error and a non-zero exit, never a panic or a backtrace.

mod bench;
mod calibrate;
mod export;
mod io;
mod policy;

use std::process::ExitCode;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand, ValueEnum};
use sward_core::eval::evaluate_on;
use sward_core::export::{ExportOptions, Flight};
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
        #[command(flatten)]
        planning: PlanArgs,
        #[arg(short, long, default_value = "-")]
        output: String,
    },
    /// Plan sorties until every eligible circle is restored (docs/FIELD.md's campaign, a
    /// sward-campaign/1): each sortie plans what earlier ones left, after a turnaround.
    /// The planner options are each sortie's (--time-limit included), and every --goal
    /// tried plans a whole campaign.
    Campaign {
        instance: String,
        #[command(flatten)]
        planning: PlanArgs,
        /// Stop after this many sorties, done or not.
        #[arg(long, default_value_t = sward_core::campaign::DEFAULT_MAX_SORTIES)]
        max_sorties: usize,
        /// Seconds between two sorties (batteries swapped, hoppers refilled).
        #[arg(long, value_name = "SECONDS", default_value_t = sward_core::campaign::DEFAULT_TURNAROUND_S, allow_hyphen_values = true)]
        turnaround: f64,
        /// What each sortie maximises while it cannot finish the field: objective (the
        /// ecological weights), circles, seed, or all (each tried as a whole campaign, the
        /// one with the fewest sorties, then the shortest makespan, kept).
        #[arg(long, default_value = "all")]
        goal: String,
        /// Where the payload and batteries allow fewer sorties than the campaign takes,
        /// prove for at most SECONDS by column generation over the sorties' routes how
        /// many no campaign can do without.
        #[arg(long, value_name = "SECONDS", default_value_t = 30.0, value_parser = parse_time_limit, allow_hyphen_values = true)]
        bound_time_limit: f64,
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
    /// Export a plan for the tools that map and fly it: GeoJSON (RFC 7946), KML 2.2, and
    /// flight missions (QGroundControl plans, MAVLink waypoint files), docs/FIELD.md's items.
    Export {
        instance: String,
        plan: String,
        /// geojson or kml (one file), qgc or wpl (one mission file per flying UAV, into
        /// the directory -o names).
        #[arg(long, default_value = "geojson")]
        format: String,
        /// The depot's LON,LAT when the instance has no origin (or to override it).
        #[arg(long, value_parser = parse_origin, allow_hyphen_values = true)]
        origin: Option<GeoOrigin>,
        /// Flight altitude above the take-off point, metres [default: 10].
        #[arg(long, value_name = "M", allow_hyphen_values = true)]
        altitude: Option<f64>,
        /// Added per UAV, so that crossing routes are apart in height (UAV k flies at
        /// ALTITUDE + k * STEP), metres [default: 2].
        #[arg(long, value_name = "M", allow_hyphen_values = true)]
        altitude_step: Option<f64>,
        /// The seeder's servo output (DO_SET_SERVO) [default: 9].
        #[arg(long, value_name = "N")]
        servo_channel: Option<u32>,
        /// The servo PWM that opens the seeder, microseconds [default: 1900].
        #[arg(long, value_name = "US")]
        pwm_open: Option<u32>,
        /// The servo PWM that closes it, microseconds [default: 1100].
        #[arg(long, value_name = "US")]
        pwm_closed: Option<u32>,
        /// The autopilot a .plan is for: px4 or ardupilot [default: px4].
        #[arg(long)]
        firmware: Option<String>,
        /// With a campaign file for PLAN: the sortie (from 1) to export, on the instance
        /// of what the sorties before it left.
        #[arg(long, value_name = "K")]
        sortie: Option<usize>,
        /// GeoJSON: only regions (polygons), region-points, routes or stops, one geometry
        /// type with field names of at most ten characters, as a Shapefile holds them
        /// (`ogr2ogr -f "ESRI Shapefile" regions.shp FILE`); without it one collection of
        /// everything (for a GeoPackage: `ogr2ogr -f GPKG plan.gpkg FILE`).
        #[arg(long)]
        layer: Option<String>,
        /// A file (or - for standard output) for the one-file formats; for the mission
        /// formats a directory, made if missing. An existing directory takes the file
        /// under its own name.
        #[arg(short, long, default_value = "-")]
        output: String,
    },
    /// Read regions drawn in a GIS or on a web map (GeoJSON, WGS84) into a
    /// sward-instance/1, saying what was skipped and why.
    ImportGeojson {
        file: String,
        /// The instance whose fleet, physics, name and origin the regions get [default:
        /// the page's empty field: 4 UAVs, docs/MODEL.md's physics].
        #[arg(long, value_name = "INSTANCE")]
        base: Option<String>,
        /// Instance name [default: the base's, or the file's stem].
        #[arg(long)]
        name: Option<String>,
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
    /// Measure the calibration criteria of docs/MODEL.md over the paper grid.
    Calibrate(calibrate::Args),
    /// The paper's tables: planners side by side over the scenario grid (and TOP files).
    Bench(bench::Args),
}

/// How a plan is made: `sward solve`'s and `sward campaign`'s planner options.
#[derive(clap::Args, Debug, Clone)]
struct PlanArgs {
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
}

/// A planner of the registry with its models loaded, ready to plan instances.
struct Planning {
    args: PlanArgs,
    planner: &'static dyn planner::Planner,
    models: Option<sward_policy::Models>,
}

impl Planning {
    fn new(args: PlanArgs) -> Result<Self> {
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

    /// Plans `instance`, checked by the evaluator, with its planning time.
    fn plan(&self, instance: &sward_core::Instance) -> Result<(Plan, sward_core::Evaluation)> {
        let name = &self.args.planner;
        let problem = Problem::new(instance);
        let default = Budget::default();
        let time_limit = self.args.time_limit;
        let budget = Budget {
            iterations: self.args.iterations.unwrap_or(if time_limit.is_some() {
                Budget::UNTIL_DEADLINE
            } else {
                default.iterations
            }),
            restarts: self.args.restarts.unwrap_or(default.restarts).max(1),
        };
        let start = Instant::now();
        // The core reads no clock: the deadline is the share of the limit spent,
        // measured here.
        let spent = |limit: f64| move || start.elapsed().as_secs_f64() / limit;
        let clock = time_limit.map(spent);
        let mut ctx = PlanContext {
            budget,
            ..PlanContext::seeded(self.args.seed)
        };
        if let Some(clock) = &clock {
            ctx.deadline = Deadline::new(clock);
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
    GeoOrigin { lon, lat }.check()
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
            planning,
            output,
        } => {
            let planning = Planning::new(planning)?;
            let name = planning.args.planner.clone();
            let instance = read_instance(&instance)?;
            let problem = Problem::new(&instance);
            let (plan, evaluation) = planning.plan(&instance)?;
            let ms = plan.metrics.as_ref().map_or(0.0, |m| m.planning_ms);
            write_text(&output, &plan.to_json())?;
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
        }
        Command::Campaign {
            instance,
            planning,
            max_sorties,
            turnaround,
            goal,
            bound_time_limit,
            output,
        } => {
            use sward_core::campaign::{
                fewest_sorties_bound, fewest_sorties_proven, makespan_bound_given_s, plan_campaign,
                CampaignOptions, SortieGoal,
            };
            use sward_core::units;
            if !(turnaround.is_finite() && turnaround >= 0.0) {
                bail!("--turnaround {turnaround} is not a time of 0 s or more");
            }
            if max_sorties == 0 {
                bail!("--max-sorties 0 plans nothing: give at least 1");
            }
            let goals = match goal.as_str() {
                "all" => SortieGoal::ALL.to_vec(),
                one => vec![SortieGoal::from_name(one).map_err(|_| {
                    anyhow::anyhow!(
                        "--goal {one:?} is not a goal: choose objective, circles, seed or all"
                    )
                })?],
            };
            let planning = Planning::new(planning)?;
            let instance = read_instance(&instance)?;
            let options = CampaignOptions {
                max_sorties,
                turnaround_s: turnaround,
                goals,
                ..CampaignOptions::default()
            };
            let planned = plan_campaign(&instance, &planning.args.planner, &options, |left, _| {
                planning.plan(left).map(|(plan, _)| plan)
            })?;
            write_text(&output, &planned.campaign.to_json())?;
            for (tried, m) in planned.tried.iter().filter(|_| planned.tried.len() > 1) {
                eprintln!(
                    "sward: goal {}: {} sorties, {} of {} circles, makespan {}{}",
                    tried.name(),
                    m.sorties,
                    units::grouped(m.circles as f64, 0),
                    units::grouped(m.eligible_circles as f64, 0),
                    units::duration(m.makespan_s),
                    if *tried == planned.goal {
                        " (kept)"
                    } else {
                        ""
                    }
                );
            }
            if let Some(m) = &planned.campaign.metrics {
                eprintln!(
                    "sward: campaign of {} sorties with {}: {}, objective {:.2}, makespan {}",
                    m.sorties,
                    planning.args.planner,
                    m.restored(),
                    m.objective,
                    units::duration(m.makespan_s)
                );
                let simple = fewest_sorties_bound(&instance);
                if (1..usize::MAX).contains(&simple) {
                    if simple < m.sorties || m.circles < m.eligible_circles {
                        eprintln!(
                            "sward: proving how few sorties any campaign takes, by column generation for up to {bound_time_limit} s (--bound-time-limit)"
                        );
                    }
                    let start = Instant::now();
                    let clock = move || start.elapsed().as_secs_f64() / bound_time_limit;
                    let proven = fewest_sorties_proven(
                        &instance,
                        &planned.campaign,
                        &sward_core::bound::cg::Options::default(),
                        &Deadline::new(&clock),
                    );
                    let fewest = proven.at_least;
                    let seconds = start.elapsed().as_secs_f64();
                    let complete = m.circles >= m.eligible_circles;
                    let how = if fewest > simple {
                        format!("column generation over the sorties' routes, {seconds:.1} s")
                    } else if fewest < m.sorties || !complete {
                        format!("payload and batteries; column generation proved no more in {seconds:.1} s")
                    } else {
                        "payload and batteries".to_string()
                    };
                    let verdict = if fewest == m.sorties && complete {
                        ": this campaign takes the fewest"
                    } else {
                        ""
                    };
                    eprintln!(
                        "sward: no campaign takes fewer than {fewest} sorties ({how}) or less than {} (hover shared by the fleet){verdict}",
                        units::duration(makespan_bound_given_s(&instance, turnaround, fewest))
                    );
                }
            }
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
            if sward_core::campaign::is_campaign(&plan_text) {
                let campaign = sward_core::campaign::Campaign::from_json(&plan_text)
                    .with_context(|| format!("campaign {plan}"))?;
                return io::report_campaign(&instance, &campaign, json);
            }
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
            format,
            origin,
            altitude,
            altitude_step,
            servo_channel,
            pwm_open,
            pwm_closed,
            firmware,
            sortie,
            layer,
            output,
        } => {
            if instance == "-" && plan == "-" {
                bail!("only one of INSTANCE and PLAN can be read from standard input");
            }
            let format = sward_core::export::format(&format)?;
            if layer.is_some() && format.info() != &sward_core::export::geojson::INFO {
                bail!("--layer picks a layer of the GeoJSON export: use it with --format geojson");
            }
            let defaults = ExportOptions::default();
            let options = ExportOptions {
                origin,
                layer: layer.map(|l| l.parse()).transpose()?,
                altitude_m: altitude.unwrap_or(defaults.altitude_m),
                altitude_step_m: altitude_step.unwrap_or(defaults.altitude_step_m),
                servo_channel: servo_channel.unwrap_or(defaults.servo_channel),
                pwm_open_us: pwm_open.unwrap_or(defaults.pwm_open_us),
                pwm_closed_us: pwm_closed.unwrap_or(defaults.pwm_closed_us),
                firmware: match firmware {
                    Some(name) => name.parse()?,
                    None => defaults.firmware,
                },
            };
            let instance = read_instance(&instance)?;
            let plan_text = read_text(&plan)?;
            let (instance, plan) = if sward_core::campaign::is_campaign(&plan_text) {
                let campaign = sward_core::campaign::Campaign::from_json(&plan_text)
                    .with_context(|| format!("campaign {plan}"))?;
                let n = campaign.sorties.len();
                let Some(k) = sortie else {
                    bail!(
                        "{plan} is a campaign of {n} sorties: pick one with --sortie K (1 to {n})"
                    );
                };
                let (left, sortie) = sward_core::campaign::sortie(&instance, &campaign, k)?;
                (left, sortie.clone())
            } else {
                if sortie.is_some() {
                    bail!("--sortie picks a sortie of a campaign, and {plan} is a plan");
                }
                let plan = Plan::from_json(&plan_text).with_context(|| format!("plan {plan}"))?;
                (instance, plan)
            };
            let flight = Flight::new(&instance, &plan, options)?;
            let files = format.export(&flight)?;
            export::write_files(format.info(), &flight, &files, &output)?;
        }
        Command::ImportGeojson {
            file,
            base,
            name,
            output,
        } => {
            let text = read_text(&file)?;
            let mut base = match base {
                Some(path) => read_instance(&path)?,
                None => export::empty_field(&file),
            };
            if let Some(name) = name {
                base.name = name;
            }
            // The import checks the instance it makes.
            let imported = sward_core::geojson_import::import(&text, &base)
                .with_context(|| format!("GeoJSON {file}"))?;
            eprintln!("sward: {}", imported.report.summary());
            for note in &imported.report.notes {
                eprintln!("sward: {note}");
            }
            write_text(&output, &imported.instance.to_json())?;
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
