//! `sward bench`: the paper's tables, planners side by side. For every configuration
//! `U{m}-R{N}` (and workload level) of the grid and every seed, it generates the instance,
//! computes the proven upper bound once, runs each planner (timed with the wall clock),
//! checks the plan with the evaluator and records its metrics; it then prints per
//! configuration the mean objective, areas, time, the gap to the best planner (the paper's
//! definition, on the configuration means) and to the bound, energy efficiency and
//! trajectory length, a summary per planner, and optionally the gap to the best known
//! scores on Chao's team-orienteering instances. Instances run on worker threads (the core
//! spawns none).

use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use sward_core::planner::Budget;
use sward_core::scenario::{check_workload, PAPER_REGIONS, PAPER_UAVS, WORKLOADS};
use sward_core::Scenario;
use sward_policy::decode::registry;
use sward_policy::planners::is_learned;
use sward_policy::Models;

use crate::io::write_text;

mod grid;
mod paper;
mod parallel;
mod report;
pub mod scale;
mod setup;
mod top;

use grid::{aggregate, run_instance, summarize, Config, ConfigResult, InstanceResult};
use parallel::parallel;
use report::{command_line, cpu_model, markdown, to_json};
use setup::Setup;
use top::{run_top, top_inputs};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Planners to compare, comma-separated [default: every registered planner, as
    /// `sward planners` lists them, skipping the learned ones when no policy loads].
    #[arg(long)]
    planners: Option<String>,
    /// The learned planners' models: a directory laid out as web/assets/policy
    /// (encoder.onnx and decoder.onnx of the BFPRL policy; mapdp/ and camp/ with theirs)
    /// [default: the shipped models].
    #[arg(long, value_name = "DIR")]
    policy: Option<PathBuf>,
    /// Fleet sizes, comma-separated [default: 4,6,8].
    #[arg(long)]
    uavs: Option<String>,
    /// Region counts, comma-separated [default: 60,80,100,120,140,160].
    #[arg(long)]
    regions: Option<String>,
    /// Workload levels (circles per region), comma-separated [default: none, circles drawn
    /// per region from the six levels].
    #[arg(long)]
    workloads: Option<String>,
    /// Every workload level: with the default fleets and scales, the paper's 108
    /// configurations.
    #[arg(long)]
    full: bool,
    /// Instances per configuration (seeds 1..=K; the planners get the same seed).
    #[arg(long, default_value_t = 2)]
    instances: u64,
    /// Local-search budget (iterations) of the +ls planners [default: the planners' own].
    #[arg(long)]
    iterations: Option<u32>,
    /// Independent starts of the +ls planners, best kept [default: the planners' own, 1].
    #[arg(long)]
    restarts: Option<u32>,
    /// Time limits in seconds, comma-separated: every searching planner runs once per
    /// limit, searching until it (columns `NAME@SECONDSs`), the others once as they are.
    /// Give `--threads 1` for timings that do not share the cores.
    #[arg(long, value_name = "SECONDS[,SECONDS...]")]
    time_limit: Option<String>,
    /// Worker threads [default: the available parallelism].
    #[arg(long)]
    threads: Option<usize>,
    /// Write the Markdown report here (`-`: standard output, the default).
    #[arg(long)]
    markdown: Option<String>,
    /// Write the raw aggregates and per-instance numbers as JSON here (`-`: standard output).
    #[arg(long)]
    json: Option<String>,
    /// Write the paper's comparison here (Markdown; e.g. docs/PAPER.md), with its box plot
    /// beside it (`FILE` with `-boxplot.svg` for `.md`): the paper's four algorithms
    /// (camp, chapbilm, mapdp, kc-bfprl, the default planners then) on the grid, beside
    /// the figures the paper reports, and which of its claims hold here.
    #[arg(long, value_name = "FILE")]
    paper: Option<PathBuf>,
    /// Also run the planners on every `*.txt` team-orienteering file of DIR and report the
    /// gap to `DIR/bks.csv`. With --top the scenario grid runs only when one of --uavs,
    /// --regions, --workloads or --full is given.
    #[arg(long, value_name = "DIR")]
    top: Option<String>,
    /// Prove each instance's bound by column generation for up to SECONDS (`sward bound`'s
    /// default method, seeded with the plans of the run), where it proves less than the
    /// Lagrangian bound [default: the Lagrangian bound alone, `sward bound --method
    /// lagrangian`].
    #[arg(long, value_name = "SECONDS", value_parser = crate::args::parse_time_limit)]
    bound_time_limit: Option<f64>,
    /// Fly the grid with a real airframe (`sward airframes`): the paper's fleets and
    /// scales with the preset's physics, battery, hopper and reserve.
    #[arg(long, value_name = "NAME")]
    airframe: Option<String>,
    /// Scatter K no-fly zones over every generated field (`sward generate --no-fly`,
    /// docs/AIRSPACE.md): legs go round them, the regions under them are barred.
    #[arg(long, value_name = "K", default_value_t = 0)]
    no_fly: usize,
}

pub fn run(args: Args) -> Result<()> {
    let chosen = Chosen::load(&args)?;
    if args.full && args.workloads.is_some() {
        bail!("--full already runs every workload level; give either --full or --workloads");
    }
    if !(1..=10_000).contains(&args.instances) {
        bail!("--instances must be 1 to 10000, got {}", args.instances);
    }
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    let threads = args.threads.unwrap_or(available);
    if threads == 0 {
        bail!("--threads must be at least 1");
    }
    let scales = Scales::from_args(&args)?;
    let time_limits = time_limits(args.time_limit.as_deref())?;
    if args.paper.is_some() && !time_limits.is_empty() {
        bail!("--paper compares the paper's planners at their own budgets; give it without --time-limit");
    }
    let entries = grid::entries(&chosen.planners, &time_limits)?;
    let (markdown_out, json_out) = outputs(args.markdown.as_deref(), args.json.as_deref())?;
    if let Some(path) = &args.paper {
        check_output("--paper", &path.to_string_lossy())?;
        // Before any work: the paper's report needs its four algorithms.
        paper::columns(&chosen.planners)?;
    }
    let top_files = match &args.top {
        Some(dir) => Some(top_inputs(dir)?),
        None => None,
    };
    // Every input is checked: say what is skipped, then run.
    for name in &chosen.skipped {
        eprintln!("sward: note: bench: default planner {name} is not registered; skipped");
    }

    let configs = scales.configs();
    let iterations = args.iterations.unwrap_or(Budget::default().iterations);
    let restarts = args.restarts.unwrap_or(Budget::default().restarts).max(1);
    let budget = Budget {
        iterations,
        restarts,
    };
    if args.no_fly > sward_core::scenario::MAX_GENERATED_ZONES {
        bail!(
            "--no-fly must be at most {}, got {}",
            sward_core::scenario::MAX_GENERATED_ZONES,
            args.no_fly
        );
    }
    let airframe = match &args.airframe {
        Some(name) => Some(sward_core::airframe::airframe(name).map_err(anyhow::Error::msg)?),
        None => None,
    };
    let run = Run {
        entries: &entries,
        budget,
        bound_time_limit: args.bound_time_limit,
        policy: Some(&chosen.models),
        threads,
        airframe,
        no_fly: args.no_fly,
    };
    let grid_runs = configs.len() as u64 * args.instances * entries.len() as u64;
    let top_runs = top_files
        .as_ref()
        .map_or(0, |t| t.files.len() as u64 * entries.len() as u64);
    let progress = progress_bar(grid_runs + top_runs);
    let started = Instant::now();
    let outcome = run_grid(&run, &configs, args.instances, &progress).and_then(|grid| {
        let top = match &top_files {
            Some(inputs) => Some(run_top(
                inputs,
                run.entries,
                run.budget,
                run.bound_time_limit,
                threads,
                run.policy,
                &progress,
            )?),
            None => None,
        };
        Ok((grid, top))
    });
    progress.finish_and_clear();
    let (config_results, top) = outcome?;
    let summary = summarize(&config_results, entries.len());
    let plural = |n: u64| if n == 1 { "" } else { "s" };
    let runs = grid_runs + top_runs;
    let instances = configs.len() as u64 * args.instances
        + top.as_ref().map_or(0, |t| t.instances.len()) as u64;
    eprintln!(
        "sward: bench: {runs} planner run{} on {instances} instance{} in {:.1} s with {threads} thread{}",
        plural(runs),
        plural(instances),
        started.elapsed().as_secs_f64(),
        plural(threads as u64)
    );

    let setup = Setup {
        command: command_line(),
        threads,
        available,
        cpu: cpu_model(),
        planners: entries.iter().map(grid::Entry::label).collect(),
        skipped: chosen.skipped,
        uavs: scales.uavs,
        regions: scales.regions,
        workloads: scales.workloads,
        instances: args.instances,
        iterations,
        restarts,
        time_limits,
        bound_time_limit: args.bound_time_limit,
        grid: scales.grid,
        airframe: airframe.map(|a| a.name),
        no_fly: args.no_fly,
    };
    if let Some(path) = json_out {
        let value = to_json(&setup, &config_results, &summary, top.as_ref());
        write_text(&path, &serde_json::to_string_pretty(&value)?)?;
    }
    if let Some(path) = &args.paper {
        write_paper(path, &setup, &config_results, args.instances)?;
    }
    if let Some(path) = markdown_out {
        write_text(
            &path,
            &markdown(&setup, &config_results, &summary, top.as_ref()),
        )?;
    }
    Ok(())
}

/// The planners to run, with the models of the learned ones among them loaded, and the
/// default ones skipped.
struct Chosen {
    models: Models,
    planners: Vec<String>,
    skipped: Vec<String>,
}

impl Chosen {
    fn load(args: &Args) -> Result<Chosen> {
        // Models take a while to optimize: only those of planners that may run.
        let default_list = args
            .paper
            .is_some()
            .then(|| paper::PAPER_PLANNERS.join(","));
        let list = args.planners.clone().or(default_list);
        let asked: Vec<String> = match list.as_deref() {
            Some(list) => list.split(',').map(|n| n.trim().to_string()).collect(),
            None => registry().names().map(str::to_string).collect(),
        };
        let asked: Vec<&str> = asked.iter().map(String::as_str).collect();
        let (models, errors) = crate::policy::load(args.policy.as_deref(), &asked);
        let (planners, skipped) = choose_planners(list.as_deref(), &models)?;
        if let Some(e) = errors.into_iter().next() {
            if planners.iter().any(|p| is_learned(p) && !models.serves(p)) {
                bail!("{e:#}");
            }
        }
        Ok(Chosen {
            models,
            planners,
            skipped,
        })
    }
}

/// The fleets, scales and workloads of the scenario grid, and whether it runs at all.
struct Scales {
    uavs: Vec<usize>,
    regions: Vec<usize>,
    workloads: Option<Vec<u32>>,
    grid: bool,
}

impl Scales {
    fn from_args(args: &Args) -> Result<Scales> {
        let uavs: Vec<usize> = match &args.uavs {
            Some(s) => parse_list("--uavs", s)?,
            None => PAPER_UAVS.to_vec(),
        };
        let regions: Vec<usize> = match &args.regions {
            Some(s) => parse_list("--regions", s)?,
            None => PAPER_REGIONS.to_vec(),
        };
        for &m in &uavs {
            check_scenario("--uavs", m, PAPER_REGIONS[0])?;
        }
        for &n in &regions {
            check_scenario("--regions", PAPER_UAVS[0], n)?;
        }
        let workloads: Option<Vec<u32>> = match (&args.workloads, args.full) {
            (Some(s), _) => {
                let list: Vec<u32> = parse_list("--workloads", s)?;
                for &w in &list {
                    check_workload(w).map_err(|e| anyhow!("--workloads: {e}"))?;
                }
                Some(list)
            }
            (None, true) => Some(WORKLOADS.to_vec()),
            (None, false) => None,
        };
        let grid = args.top.is_none()
            || args.full
            || args.uavs.is_some()
            || args.regions.is_some()
            || args.workloads.is_some();
        Ok(Scales {
            uavs,
            regions,
            workloads,
            grid,
        })
    }

    /// Every configuration of the grid, none where it does not run.
    fn configs(&self) -> Vec<Config> {
        let mut configs = Vec::new();
        if !self.grid {
            return configs;
        }
        for &m in &self.uavs {
            for &n in &self.regions {
                match &self.workloads {
                    Some(ws) => configs.extend(ws.iter().map(|&w| Config {
                        uavs: m,
                        regions: n,
                        workload: Some(w),
                    })),
                    None => configs.push(Config {
                        uavs: m,
                        regions: n,
                        workload: None,
                    }),
                }
            }
        }
        configs
    }
}

/// `--time-limit`'s list, each limit by `sward solve --time-limit`'s own rule,
/// duplicates dropped.
fn time_limits(list: Option<&str>) -> Result<Vec<f64>> {
    let mut time_limits: Vec<f64> = Vec::new();
    for item in list.iter().flat_map(|s| s.split(',')) {
        let t = crate::args::parse_time_limit(item).map_err(|e| anyhow!("--time-limit: {e}"))?;
        if !time_limits.contains(&t) {
            time_limits.push(t);
        }
    }
    Ok(time_limits)
}

/// What every instance of the run is planned with.
struct Run<'a> {
    entries: &'a [grid::Entry],
    budget: Budget,
    bound_time_limit: Option<f64>,
    policy: Option<&'a Models>,
    threads: usize,
    /// The preset every generated instance flies, if any.
    airframe: Option<&'static sward_core::airframe::Airframe>,
    /// The no-fly zones scattered over every generated field.
    no_fly: usize,
}

fn progress_bar(runs: u64) -> ProgressBar {
    let progress = ProgressBar::new(runs);
    if let Ok(style) =
        ProgressStyle::with_template("bench {elapsed_precise} [{bar:25}] {pos}/{len} runs {msg}")
    {
        progress.set_style(style.progress_chars("=> "));
    }
    progress
}

/// Every configuration's `instances` seeds planned by every entry, on the run's threads,
/// aggregated per configuration.
fn run_grid(
    run: &Run<'_>,
    configs: &[Config],
    instances: u64,
    progress: &ProgressBar,
) -> Result<Vec<ConfigResult>> {
    // Jobs: one per instance, the largest first so that the threads finish together.
    let mut jobs: Vec<(usize, u64)> = (0..configs.len())
        .flat_map(|c| (1..=instances).map(move |s| (c, s)))
        .collect();
    jobs.sort_by_key(|&(c, s)| {
        let cfg = configs[c];
        (
            std::cmp::Reverse(cfg.regions),
            std::cmp::Reverse(cfg.uavs),
            c,
            s,
        )
    });
    let results = parallel(&jobs, run.threads, |&(c, seed)| {
        let cfg = configs[c];
        let scenario = Scenario {
            uavs: cfg.uavs,
            regions: cfg.regions,
        };
        let mut instance = scenario.generate(cfg.workload, seed);
        if let Some(a) = run.airframe {
            a.apply(&mut instance);
        }
        sward_core::scenario::add_no_fly(&mut instance, run.no_fly, seed);
        progress.set_message(instance.name.clone());
        run_instance(
            &instance,
            run.entries,
            seed,
            run.budget,
            run.bound_time_limit,
            run.policy,
            progress,
        )
        .map(|r| (c, r))
    })?;
    let mut per_config: Vec<Vec<InstanceResult>> = vec![Vec::new(); configs.len()];
    for (c, r) in results {
        per_config[c].push(r);
    }
    Ok(configs
        .iter()
        .zip(per_config)
        .map(|(&config, mut instances)| {
            instances.sort_by_key(|r| r.seed);
            aggregate(config, instances, run.entries.len())
        })
        .collect())
}

/// `--paper`: the paper's comparison at `path`, its box plot beside it.
fn write_paper(
    path: &Path,
    setup: &Setup,
    config_results: &[ConfigResult],
    instances: u64,
) -> Result<()> {
    let svg_path = path.with_file_name(format!(
        "{}-boxplot.svg",
        path.file_stem()
            .map_or("paper".into(), |s| s.to_string_lossy())
    ));
    let svg_name = svg_path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let (md, svg) = paper::report(&setup.planners, config_results, instances, &svg_name)?;
    write_text(&path.to_string_lossy(), &md)?;
    write_text(&svg_path.to_string_lossy(), &svg)
}

/// The planners to run and the default ones skipped because they are not registered (or
/// are learned and no policy loaded).
fn choose_planners(list: Option<&str>, models: &Models) -> Result<(Vec<String>, Vec<String>)> {
    let registry = registry();
    let runnable = |name: &str| registry.get(name).is_ok() && models.serves(name);
    match list {
        Some(s) => {
            let names: Vec<String> = parse_list("--planners", s)?;
            for name in &names {
                registry.get(name).context("--planners")?;
            }
            Ok((names, Vec::new()))
        }
        None => {
            let (run, skip): (Vec<&str>, Vec<&str>) = registry.names().partition(|n| runnable(n));
            if run.is_empty() {
                bail!("none of the default planners is registered; name some with --planners");
            }
            Ok((
                run.into_iter().map(String::from).collect(),
                skip.into_iter().map(String::from).collect(),
            ))
        }
    }
}

/// A comma-separated list, each item parsed, duplicates dropped (first kept).
fn parse_list<T: FromStr + PartialEq>(flag: &str, s: &str) -> Result<Vec<T>> {
    let mut out: Vec<T> = Vec::new();
    for item in s.split(',') {
        let item = item.trim();
        if item.is_empty() {
            bail!("{flag}: empty item in {s:?}; expected a comma-separated list");
        }
        let v: T = item
            .parse()
            .map_err(|_| anyhow!("{flag}: {item:?} is not a valid value"))?;
        if !out.contains(&v) {
            out.push(v);
        }
    }
    if out.is_empty() {
        bail!("{flag}: empty list");
    }
    Ok(out)
}

/// Checks that the generator accepts `U{m}-R{n}`.
fn check_scenario(flag: &str, uavs: usize, regions: usize) -> Result<()> {
    format!("U{uavs}-R{regions}")
        .parse::<Scenario>()
        .map(|_| ())
        .map_err(|e| anyhow!("{flag}: {e}"))
}

/// Where the Markdown and the JSON go (`None`: not written).
fn outputs(markdown: Option<&str>, json: Option<&str>) -> Result<(Option<String>, Option<String>)> {
    match (markdown, json) {
        (Some("-"), Some("-")) => {
            bail!("--markdown and --json cannot both write to standard output")
        }
        // JSON on standard output: no Markdown there unless it goes to a file.
        (None, Some("-")) => Ok((None, Some("-".to_string()))),
        (m, j) => {
            let m = m.unwrap_or("-");
            check_output("--markdown", m)?;
            if let Some(j) = j {
                check_output("--json", j)?;
            }
            Ok((Some(m.to_string()), j.map(str::to_string)))
        }
    }
}

/// Refuses an output file whose folder does not exist before the work, not after.
fn check_output(flag: &str, path: &str) -> Result<()> {
    if path == "-" {
        return Ok(());
    }
    let parent = Path::new(path)
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!(
            "{flag}: cannot write {path}: {} is not a directory",
            parent.display()
        );
    }
    Ok(())
}
