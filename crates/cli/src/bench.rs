//! `sward bench`: the paper's tables, planners side by side. For every configuration
//! `U{m}-R{N}` (and workload level) of the grid and every seed, it generates the instance,
//! computes the proven upper bound once, runs each planner (timed with the wall clock),
//! checks the plan with the evaluator and records its metrics; it then prints per
//! configuration the mean objective, areas, time, the gap to the best planner (the paper's
//! definition, on the configuration means) and to the bound, energy efficiency and
//! trajectory length, a summary per planner, and optionally the gap to the best known
//! scores on Chao's team-orienteering instances. Instances run on worker threads (the core
//! spawns none).

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{json, Value};
use sward_core::planner::{self, Budget, PlanContext};
use sward_core::scenario::{check_workload, PAPER_REGIONS, PAPER_UAVS, WORKLOADS};
use sward_core::{evaluate, Instance, Problem, Scenario};
use sward_policy::decode::registry;
use sward_policy::planners::is_learned;
use sward_policy::Policy;

use crate::io::{read_text, write_text};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Planners to compare, comma-separated [default: every registered planner, as
    /// `sward planners` lists them, skipping the learned ones when no policy loads].
    #[arg(long)]
    planners: Option<String>,
    /// The learned planners' policy: a directory with encoder.onnx and decoder.onnx
    /// [default: the shipped policy].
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
    /// Worker threads [default: the available parallelism].
    #[arg(long)]
    threads: Option<usize>,
    /// Write the Markdown report here (`-`: standard output, the default).
    #[arg(long)]
    markdown: Option<String>,
    /// Write the raw aggregates and per-instance numbers as JSON here (`-`: standard output).
    #[arg(long)]
    json: Option<String>,
    /// Also run the planners on every `*.txt` team-orienteering file of DIR and report the
    /// gap to `DIR/bks.csv`. With --top the scenario grid runs only when one of --uavs,
    /// --regions, --workloads or --full is given.
    #[arg(long, value_name = "DIR")]
    top: Option<String>,
}

/// One configuration of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Config {
    uavs: usize,
    regions: usize,
    workload: Option<u32>,
}

impl Config {
    fn name(&self) -> String {
        match self.workload {
            Some(w) => format!("U{}-R{}-w{w}", self.uavs, self.regions),
            None => format!("U{}-R{}-wmix", self.uavs, self.regions),
        }
    }
}

/// One planner run on one instance.
#[derive(Debug, Clone)]
struct Run {
    objective: f64,
    circles: u64,
    regions_served: usize,
    time_ms: f64,
    energy_efficiency: f64,
    length_m: f64,
}

/// Every planner's run on one instance, with the instance's bound.
#[derive(Debug, Clone)]
struct InstanceResult {
    name: String,
    seed: u64,
    circles_on_offer: u64,
    bound: f64,
    bound_method: String,
    /// In the order of the planners.
    runs: Vec<Run>,
}

/// A planner's means over the instances of one configuration.
#[derive(Debug, Clone, Default)]
struct Agg {
    objective: f64,
    circles: f64,
    time_ms: f64,
    /// (best mean objective − mean objective) / best mean objective, %.
    gap_best_pct: f64,
    /// Mean over instances of (bound − objective) / bound, %.
    gap_bound_pct: f64,
    energy_efficiency: f64,
    length_m: f64,
    best: bool,
}

#[derive(Debug, Clone)]
struct ConfigResult {
    config: Config,
    bound: f64,
    aggs: Vec<Agg>,
    instances: Vec<InstanceResult>,
}

/// A planner's summary over all configurations.
#[derive(Debug, Clone, Default)]
struct Summary {
    objective: f64,
    gap_best_pct: f64,
    gap_bound_pct: f64,
    time_ms: f64,
    wins: usize,
}

#[derive(Debug, Clone)]
struct TopRun {
    score: f64,
    time_ms: f64,
    gap_bks_pct: Option<f64>,
}

#[derive(Debug, Clone)]
struct TopResult {
    name: String,
    vehicles: usize,
    bks: Option<f64>,
    bound: f64,
    runs: Vec<TopRun>,
}

#[derive(Debug, Clone)]
struct TopReport {
    dir: String,
    instances: Vec<TopResult>,
    /// Per planner, over the instances with a best known score.
    mean_gap_pct: Vec<Option<f64>>,
}

/// What the report says about the run itself.
#[derive(Debug, Clone)]
struct Setup {
    command: String,
    threads: usize,
    available: usize,
    cpu: Option<String>,
    planners: Vec<String>,
    skipped: Vec<String>,
    uavs: Vec<usize>,
    regions: Vec<usize>,
    workloads: Option<Vec<u32>>,
    instances: u64,
    iterations: u32,
    restarts: u32,
    grid: bool,
}

pub fn run(args: Args) -> Result<()> {
    // The policy takes a while to optimize: only when a learned planner may run.
    let wants_policy = args
        .planners
        .as_deref()
        .is_none_or(|list| list.split(',').any(|name| is_learned(name.trim())));
    let policy = if wants_policy {
        crate::policy::load(args.policy.as_deref())
    } else {
        Err(anyhow!("no learned planner was asked for"))
    };
    let (planners, skipped) = choose_planners(args.planners.as_deref(), policy.as_ref().ok())?;
    if let Err(e) = &policy {
        if planners.iter().any(|p| is_learned(p)) {
            bail!("{e:#}");
        }
    }
    let policy = policy.ok();
    let policy = policy.as_ref();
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
    let (markdown_out, json_out) = outputs(args.markdown.as_deref(), args.json.as_deref())?;
    let top_files = match &args.top {
        Some(dir) => Some(top_inputs(dir)?),
        None => None,
    };
    // Every input is checked: say what is skipped, then run.
    for name in &skipped {
        eprintln!("sward: note: bench: default planner {name} is not registered; skipped");
    }

    let mut configs = Vec::new();
    if grid {
        for &m in &uavs {
            for &n in &regions {
                match &workloads {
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
    }
    let iterations = args.iterations.unwrap_or(Budget::default().iterations);
    let restarts = args.restarts.unwrap_or(Budget::default().restarts).max(1);
    let budget = Budget {
        iterations,
        restarts,
    };

    let grid_runs = configs.len() as u64 * args.instances * planners.len() as u64;
    let top_runs = top_files
        .as_ref()
        .map_or(0, |t| t.files.len() as u64 * planners.len() as u64);
    let progress = ProgressBar::new(grid_runs + top_runs);
    if let Ok(style) =
        ProgressStyle::with_template("bench {elapsed_precise} [{bar:25}] {pos}/{len} runs {msg}")
    {
        progress.set_style(style.progress_chars("=> "));
    }
    let started = Instant::now();

    // Jobs: one per instance, the largest first so that the threads finish together.
    let mut jobs: Vec<(usize, u64)> = (0..configs.len())
        .flat_map(|c| (1..=args.instances).map(move |s| (c, s)))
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
    let results = parallel(&jobs, threads, |&(c, seed)| {
        let cfg = configs[c];
        let scenario = Scenario {
            uavs: cfg.uavs,
            regions: cfg.regions,
        };
        let instance = scenario.generate(cfg.workload, seed);
        progress.set_message(instance.name.clone());
        run_instance(&instance, &planners, seed, budget, policy, &progress).map(|r| (c, r))
    });
    let results = match results {
        Ok(r) => r,
        Err(e) => {
            progress.finish_and_clear();
            return Err(e);
        }
    };
    let mut per_config: Vec<Vec<InstanceResult>> = vec![Vec::new(); configs.len()];
    for (c, r) in results {
        per_config[c].push(r);
    }
    let config_results: Vec<ConfigResult> = configs
        .iter()
        .zip(per_config)
        .map(|(&config, mut instances)| {
            instances.sort_by_key(|r| r.seed);
            aggregate(config, instances, planners.len())
        })
        .collect();
    let summary = summarize(&config_results, planners.len());

    let top = match top_files {
        Some(inputs) => {
            let t = run_top(&inputs, &planners, budget, threads, policy, &progress);
            if t.is_err() {
                progress.finish_and_clear();
            }
            Some(t?)
        }
        None => None,
    };
    progress.finish_and_clear();
    let plural = |n: u64| if n == 1 { "" } else { "s" };
    let runs = grid_runs + top_runs;
    let instances = (jobs.len() + top.as_ref().map_or(0, |t| t.instances.len())) as u64;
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
        planners,
        skipped,
        uavs,
        regions,
        workloads,
        instances: args.instances,
        iterations,
        restarts,
        grid,
    };
    if let Some(path) = json_out {
        let value = to_json(&setup, &config_results, &summary, top.as_ref());
        write_text(&path, &serde_json::to_string_pretty(&value)?)?;
    }
    if let Some(path) = markdown_out {
        write_text(
            &path,
            &markdown(&setup, &config_results, &summary, top.as_ref()),
        )?;
    }
    Ok(())
}

/// The planners to run and the default ones skipped because they are not registered (or
/// are learned and no policy loaded).
fn choose_planners(
    list: Option<&str>,
    policy: Option<&Policy>,
) -> Result<(Vec<String>, Vec<String>)> {
    let registry = registry();
    let runnable = |name: &str| {
        registry
            .get(name)
            .is_ok_and(|p| !p.info().needs_model || policy.is_some())
    };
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

/// Runs `f` on every job with `threads` workers taking the next job in order; the results
/// come back in the order of the jobs. The first error (in job order) stops the workers
/// and is returned.
fn parallel<J, R, F>(jobs: &[J], threads: usize, f: F) -> Result<Vec<R>>
where
    J: Sync,
    R: Send,
    F: Fn(&J) -> Result<R> + Sync,
{
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let slots: Mutex<Vec<Option<Result<R>>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    let workers = threads.min(jobs.len()).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| loop {
                    if failed.load(Ordering::Relaxed) {
                        break;
                    }
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(i) else { break };
                    let r = f(job);
                    if r.is_err() {
                        failed.store(true, Ordering::Relaxed);
                    }
                    if let Ok(mut slots) = slots.lock() {
                        slots[i] = Some(r);
                    }
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().map_err(|_| anyhow!("a bench worker panicked")))
            .collect::<Result<Vec<()>>>()
    })?;
    let slots = slots
        .into_inner()
        .map_err(|_| anyhow!("a bench worker panicked"))?;
    let mut out = Vec::with_capacity(jobs.len());
    let mut missing = false;
    for slot in slots {
        match slot {
            Some(Ok(r)) => out.push(r),
            Some(Err(e)) => return Err(e),
            None => missing = true,
        }
    }
    if missing {
        bail!("a bench worker stopped before finishing its jobs");
    }
    Ok(out)
}

/// Runs every planner on one instance, checks each plan and records its metrics.
fn run_instance(
    instance: &Instance,
    planners: &[String],
    seed: u64,
    budget: Budget,
    policy: Option<&Policy>,
    progress: &ProgressBar,
) -> Result<InstanceResult> {
    let problem = Problem::new(instance);
    let bound = sward_core::bound::upper_bound(&problem);
    let mut options = PlanContext {
        budget,
        ..PlanContext::seeded(seed)
    };
    if let Some(policy) = policy {
        options = options.with_models(policy);
    }
    let registry = registry();
    let mut runs = Vec::with_capacity(planners.len());
    for name in planners {
        let start = Instant::now();
        let solution = registry
            .solve(name, &problem, &options)
            .map_err(|e| anyhow!("planner {name} on instance {}: {e}", instance.name))?;
        let time_ms = start.elapsed().as_secs_f64() * 1e3;
        let plan = planner::to_plan(&problem, name, &solution, time_ms);
        let evaluation = evaluate(instance, &plan);
        if !evaluation.feasible {
            bail!(
                "planner {name} produced an infeasible plan on instance {} ({}); please report this",
                instance.name,
                evaluation
                    .violations
                    .first()
                    .map_or_else(String::new, |v| v.to_string())
            );
        }
        let m = evaluation.metrics;
        if m.objective > bound.bound * (1.0 + 1e-9) + 1e-9 {
            progress.suspend(|| {
                eprintln!(
                    "sward: note: bench: planner {name} on {} scores {} over the proven bound {} ({}); please report this",
                    instance.name, m.objective, bound.bound, bound.method
                )
            });
        }
        runs.push(Run {
            objective: m.objective,
            circles: m.circles,
            regions_served: m.regions_served,
            time_ms,
            energy_efficiency: m.energy_efficiency,
            length_m: m.length_m,
        });
        progress.inc(1);
    }
    let circles_on_offer = instance.regions.iter().map(|r| r.circles as u64).sum();
    Ok(InstanceResult {
        name: instance.name.clone(),
        seed,
        circles_on_offer,
        bound: bound.bound,
        bound_method: bound.method.to_string(),
        runs,
    })
}

fn gap_pct(reference: f64, value: f64) -> f64 {
    if reference > 0.0 {
        (reference - value) / reference * 100.0
    } else {
        0.0
    }
}

fn is_best(value: f64, best: f64) -> bool {
    value >= best - 1e-9 * best.abs().max(1.0)
}

fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

fn aggregate(config: Config, instances: Vec<InstanceResult>, planners: usize) -> ConfigResult {
    let mut aggs: Vec<Agg> = (0..planners)
        .map(|p| {
            let runs = || instances.iter().map(move |i| (&i.runs[p], i.bound));
            Agg {
                objective: mean(runs().map(|(r, _)| r.objective)),
                circles: mean(runs().map(|(r, _)| r.circles as f64)),
                time_ms: mean(runs().map(|(r, _)| r.time_ms)),
                gap_bound_pct: mean(runs().map(|(r, b)| gap_pct(b, r.objective))),
                energy_efficiency: mean(runs().map(|(r, _)| r.energy_efficiency)),
                length_m: mean(runs().map(|(r, _)| r.length_m)),
                ..Agg::default()
            }
        })
        .collect();
    let best = aggs
        .iter()
        .map(|a| a.objective)
        .fold(f64::NEG_INFINITY, f64::max);
    for a in &mut aggs {
        a.gap_best_pct = gap_pct(best, a.objective).max(0.0);
        a.best = is_best(a.objective, best);
    }
    ConfigResult {
        config,
        bound: mean(instances.iter().map(|i| i.bound)),
        aggs,
        instances,
    }
}

fn summarize(results: &[ConfigResult], planners: usize) -> Vec<Summary> {
    (0..planners)
        .map(|p| Summary {
            objective: mean(results.iter().map(|r| r.aggs[p].objective)),
            gap_best_pct: mean(results.iter().map(|r| r.aggs[p].gap_best_pct)),
            gap_bound_pct: mean(results.iter().map(|r| r.aggs[p].gap_bound_pct)),
            time_ms: mean(results.iter().map(|r| r.aggs[p].time_ms)),
            wins: results.iter().filter(|r| r.aggs[p].best).count(),
        })
        .collect()
}

/// The TOP files of a directory and its best known scores.
#[derive(Debug)]
struct TopInputs {
    dir: String,
    files: Vec<PathBuf>,
    /// instance -> (vehicles, best known score)
    bks: HashMap<String, (Option<usize>, f64)>,
}

fn top_inputs(dir: &str) -> Result<TopInputs> {
    let entries =
        std::fs::read_dir(dir).with_context(|| format!("--top: reading directory {dir}"))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry
            .with_context(|| format!("--top: reading directory {dir}"))?
            .path();
        if path.extension().is_some_and(|e| e == "txt") && path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    if files.is_empty() {
        bail!("--top: no *.txt team-orienteering file in {dir}");
    }
    let bks_path = Path::new(dir).join("bks.csv");
    let text = read_text(&bks_path.to_string_lossy()).context("--top")?;
    let bks = parse_bks(&text).with_context(|| format!("--top: {}", bks_path.display()))?;
    Ok(TopInputs {
        dir: dir.to_string(),
        files,
        bks,
    })
}

/// `instance,vehicles,tmax,best_known_score` (columns found by name; vehicles optional).
fn parse_bks(text: &str) -> Result<HashMap<String, (Option<usize>, f64)>> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| anyhow!("empty file"))?;
    let cols: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| cols.iter().position(|c| *c == name);
    let (Some(ci), Some(cs)) = (col("instance"), col("best_known_score")) else {
        bail!("the header {header:?} lacks the columns instance and best_known_score");
    };
    let cv = col("vehicles");
    let mut out = HashMap::new();
    for (no, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |i: usize| {
            fields
                .get(i)
                .copied()
                .ok_or_else(|| anyhow!("line {}: too few fields in {line:?}", no + 1))
        };
        let name = get(ci)?.to_string();
        let score: f64 = get(cs)?
            .parse()
            .ok()
            .filter(|v: &f64| v.is_finite())
            .ok_or_else(|| anyhow!("line {}: best_known_score is not a number", no + 1))?;
        let vehicles = match cv {
            Some(i) => Some(
                get(i)?
                    .parse::<usize>()
                    .map_err(|_| anyhow!("line {}: vehicles is not a whole number", no + 1))?,
            ),
            None => None,
        };
        out.insert(name, (vehicles, score));
    }
    Ok(out)
}

fn run_top(
    inputs: &TopInputs,
    planners: &[String],
    budget: Budget,
    threads: usize,
    policy: Option<&Policy>,
    progress: &ProgressBar,
) -> Result<TopReport> {
    let instances = parallel(&inputs.files, threads, |path| {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "top".to_string());
        let text = read_text(&path.to_string_lossy())?;
        let instance = sward_core::top::import_top(&name, &text)
            .with_context(|| format!("--top: TOP file {}", path.display()))?;
        progress.set_message(name.clone());
        let result = run_instance(&instance, planners, 1, budget, policy, progress)?;
        let entry = inputs.bks.get(&name).copied();
        if let Some((Some(v), _)) = entry {
            if v != instance.fleet.uavs {
                progress.suspend(|| {
                    eprintln!(
                        "sward: note: bench: bks.csv gives {name} {v} vehicles, the file {}",
                        instance.fleet.uavs
                    )
                });
            }
        }
        let bks = entry.map(|(_, s)| s);
        Ok(TopResult {
            name,
            vehicles: instance.fleet.uavs,
            bks,
            bound: result.bound,
            runs: result
                .runs
                .iter()
                .map(|r| TopRun {
                    score: r.objective,
                    time_ms: r.time_ms,
                    gap_bks_pct: bks.map(|b| gap_pct(b, r.objective)),
                })
                .collect(),
        })
    })?;
    for t in instances.iter().filter(|t| t.bks.is_none()) {
        eprintln!(
            "sward: note: bench: {} has no best known score in bks.csv",
            t.name
        );
    }
    let mean_gap_pct = (0..planners.len())
        .map(|p| {
            let gaps: Vec<f64> = instances
                .iter()
                .filter_map(|t| t.runs[p].gap_bks_pct)
                .collect();
            (!gaps.is_empty()).then(|| mean(gaps.into_iter()))
        })
        .collect();
    Ok(TopReport {
        dir: inputs.dir.clone(),
        instances,
        mean_gap_pct,
    })
}

/// The command line as typed, quoted for a POSIX shell, with the program named `sward`.
fn command_line() -> String {
    let quote = |a: &str| {
        let plain = !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_.,/=+:@%".contains(c));
        if plain {
            a.to_string()
        } else {
            format!("'{}'", a.replace('\'', r"'\''"))
        }
    };
    std::iter::once("sward".to_string())
        .chain(std::env::args().skip(1).map(|a| quote(&a)))
        .collect::<Vec<_>>()
        .join(" ")
}

fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

fn list<T: ToString>(v: &[T]) -> String {
    v.iter().map(T::to_string).collect::<Vec<_>>().join(",")
}

/// A number for the tables with `decimals` decimals.
fn num(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$}")
}

/// A TOP score: whole numbers without decimals.
fn score(x: f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

fn time(ms: f64) -> String {
    if ms < 10.0 {
        format!("{ms:.2}")
    } else {
        format!("{ms:.1}")
    }
}

fn bold_if(s: String, bold: bool) -> String {
    if bold {
        format!("**{s}**")
    } else {
        s
    }
}

fn markdown(
    setup: &Setup,
    results: &[ConfigResult],
    summary: &[Summary],
    top: Option<&TopReport>,
) -> String {
    let mut md = String::new();
    let p = &setup.planners;
    let _ = writeln!(md, "# sward bench\n");
    let _ = writeln!(md, "- Command: `{}`", setup.command);
    let _ = writeln!(
        md,
        "- Machine: {} worker threads ({} available); {} {}{}; sward {}, {} build",
        setup.threads,
        setup.available,
        std::env::consts::OS,
        std::env::consts::ARCH,
        setup
            .cpu
            .as_ref()
            .map_or_else(String::new, |c| format!(", {c}")),
        env!("CARGO_PKG_VERSION"),
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    let mut planners_line = format!("- Planners: {}", p.join(", "));
    if !setup.skipped.is_empty() {
        let _ = write!(
            planners_line,
            " (not registered, skipped: {})",
            setup.skipped.join(", ")
        );
    }
    let _ = writeln!(
        md,
        "{planners_line}; local-search budget {} iterations, {} start(s) kept best of",
        setup.iterations, setup.restarts
    );
    if setup.grid {
        let _ = writeln!(
            md,
            "- Grid: {} configurations: UAVs {} × regions {} × {}; {} instance{} each (seeds 1..={}, the planners get the instance's seed)",
            results.len(),
            list(&setup.uavs),
            list(&setup.regions),
            setup.workloads.as_ref().map_or_else(
                || "workload drawn per region from {10,15,20,25,30,35} (wmix)".to_string(),
                |w| format!("workloads {}", list(w))
            ),
            setup.instances,
            if setup.instances == 1 { "" } else { "s" },
            setup.instances
        );
    }
    if setup.grid {
        let _ = writeln!(
        md,
        "- Columns: Obj. = objective C (degradation-weighted circles), Areas = restored circles, \
         Time = planning wall time of one run (ms; {} runs share the machine), all means over the instances; \
         Gap = (Obj_best − Obj) / Obj_best on the configuration means (the paper's definition); \
         Gap UB = mean over instances of (UB − Obj) / UB, UB the proven upper bound of `sward bound`; \
         Eff. = energy efficiency (task energy / energy used); Length = total trajectory length (m). \
         **Bold**: the best mean objective of the configuration.",
        setup.threads
    );
    }

    if setup.grid {
        let _ = writeln!(
            md,
            "\n## Objective, areas, time and gap to the best planner\n"
        );
        let mut head = String::from("| Config |");
        let mut rule = String::from("|---|");
        for name in p {
            let _ = write!(
                head,
                " {name} Obj. | {name} Areas | {name} Time (ms) | {name} Gap (%) |"
            );
            rule.push_str("---:|---:|---:|---:|");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for r in results {
            let mut row = format!("| {} |", r.config.name());
            for a in &r.aggs {
                let _ = write!(
                    row,
                    " {} | {} | {} | {} |",
                    bold_if(num(a.objective, 2), a.best),
                    num(a.circles, 1),
                    time(a.time_ms),
                    num(a.gap_best_pct, 2)
                );
            }
            let _ = writeln!(md, "{row}");
        }

        let _ = writeln!(
            md,
            "\n## Gap to the proven bound, energy efficiency and trajectory length\n"
        );
        let mut head = String::from("| Config | UB |");
        let mut rule = String::from("|---|---:|");
        for name in p {
            let _ = write!(
                head,
                " {name} Gap UB (%) | {name} Eff. | {name} Length (m) |"
            );
            rule.push_str("---:|---:|---:|");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for r in results {
            let mut row = format!("| {} | {} |", r.config.name(), num(r.bound, 2));
            for a in &r.aggs {
                let _ = write!(
                    row,
                    " {} | {} | {} |",
                    num(a.gap_bound_pct, 2),
                    num(a.energy_efficiency, 3),
                    num(a.length_m, 0)
                );
            }
            let _ = writeln!(md, "{row}");
        }

        let _ = writeln!(
            md,
            "\n## Summary over the {} configurations\n",
            results.len()
        );
        let _ = writeln!(
            md,
            "| Planner | Mean Obj. | Mean Gap (%) | Mean Gap UB (%) | Mean Time (ms) | Best in |"
        );
        let _ = writeln!(md, "|---|---:|---:|---:|---:|---:|");
        let best_obj = summary
            .iter()
            .map(|s| s.objective)
            .fold(f64::NEG_INFINITY, f64::max);
        for (name, s) in p.iter().zip(summary) {
            let _ = writeln!(
                md,
                "| {name} | {} | {} | {} | {} | {} of {} |",
                bold_if(num(s.objective, 2), is_best(s.objective, best_obj)),
                num(s.gap_best_pct, 2),
                num(s.gap_bound_pct, 2),
                time(s.time_ms),
                s.wins,
                results.len()
            );
        }
    }

    if let Some(top) = top {
        let _ = writeln!(
            md,
            "\n## Team orienteering (Chao et al.), {}\n\nScore = the planner's objective on the converted instance (its TOP score, seed 1); \
             Gap = (BKS − Score) / BKS; UB = the proven bound.\n",
            top.dir
        );
        let mut head = String::from("| Instance | m | BKS | UB |");
        let mut rule = String::from("|---|---:|---:|---:|");
        for name in p {
            let _ = write!(head, " {name} Score | {name} Gap (%) | {name} Time (ms) |");
            rule.push_str("---:|---:|---:|");
        }
        let _ = writeln!(md, "{head}\n{rule}");
        for t in &top.instances {
            let best = t
                .runs
                .iter()
                .map(|r| r.score)
                .fold(f64::NEG_INFINITY, f64::max);
            let mut row = format!(
                "| {} | {} | {} | {} |",
                t.name,
                t.vehicles,
                t.bks.map_or_else(|| "—".to_string(), score),
                num(t.bound, 2)
            );
            for r in &t.runs {
                let _ = write!(
                    row,
                    " {} | {} | {} |",
                    bold_if(score(r.score), p.len() > 1 && is_best(r.score, best)),
                    r.gap_bks_pct.map_or_else(|| "—".to_string(), |g| num(g, 2)),
                    time(r.time_ms)
                );
            }
            let _ = writeln!(md, "{row}");
        }
        let mut row = String::from("| **Mean gap** | | | |");
        for g in &top.mean_gap_pct {
            let _ = write!(
                row,
                " | {} | |",
                g.map_or_else(|| "—".to_string(), |g| num(g, 2))
            );
        }
        let _ = writeln!(md, "{row}");
    }
    md
}

fn to_json(
    setup: &Setup,
    results: &[ConfigResult],
    summary: &[Summary],
    top: Option<&TopReport>,
) -> Value {
    let p = &setup.planners;
    let configurations: Vec<Value> = results
        .iter()
        .map(|r| {
            json!({
                "name": r.config.name(),
                "uavs": r.config.uavs,
                "regions": r.config.regions,
                "workload": r.config.workload,
                "bound_mean": r.bound,
                "best": p.iter().zip(&r.aggs).filter(|(_, a)| a.best).map(|(n, _)| n.as_str()).collect::<Vec<_>>(),
                "planners": p.iter().zip(&r.aggs).map(|(name, a)| json!({
                    "planner": name,
                    "objective": a.objective,
                    "circles": a.circles,
                    "time_ms": a.time_ms,
                    "gap_best_pct": a.gap_best_pct,
                    "gap_bound_pct": a.gap_bound_pct,
                    "energy_efficiency": a.energy_efficiency,
                    "length_m": a.length_m,
                    "best": a.best,
                })).collect::<Vec<_>>(),
                "instances": r.instances.iter().map(|i| json!({
                    "name": i.name,
                    "seed": i.seed,
                    "circles_on_offer": i.circles_on_offer,
                    "bound": i.bound,
                    "bound_method": i.bound_method,
                    "runs": p.iter().zip(&i.runs).map(|(name, run)| json!({
                        "planner": name,
                        "objective": run.objective,
                        "circles": run.circles,
                        "regions_served": run.regions_served,
                        "time_ms": run.time_ms,
                        "gap_bound_pct": gap_pct(i.bound, run.objective),
                        "energy_efficiency": run.energy_efficiency,
                        "length_m": run.length_m,
                    })).collect::<Vec<_>>(),
                })).collect::<Vec<_>>(),
            })
        })
        .collect();
    let summary: Vec<Value> = p
        .iter()
        .zip(summary)
        .map(|(name, s)| {
            json!({
                "planner": name,
                "objective": s.objective,
                "gap_best_pct": s.gap_best_pct,
                "gap_bound_pct": s.gap_bound_pct,
                "time_ms": s.time_ms,
                "best_in": s.wins,
                "configurations": results.len(),
            })
        })
        .collect();
    let top = top.map(|t| {
        json!({
            "dir": t.dir,
            "instances": t.instances.iter().map(|i| json!({
                "name": i.name,
                "vehicles": i.vehicles,
                "bks": i.bks,
                "bound": i.bound,
                "runs": p.iter().zip(&i.runs).map(|(name, r)| json!({
                    "planner": name,
                    "score": r.score,
                    "gap_bks_pct": r.gap_bks_pct,
                    "time_ms": r.time_ms,
                })).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "mean_gap_bks_pct": p.iter().zip(&t.mean_gap_pct).map(|(name, g)| json!({
                "planner": name,
                "gap_bks_pct": g,
            })).collect::<Vec<_>>(),
        })
    });
    json!({
        "format": "sward-bench/1",
        "command": setup.command,
        "machine": {
            "threads": setup.threads,
            "available_parallelism": setup.available,
            "os": std::env::consts::OS,
            "arch": std::env::consts::ARCH,
            "cpu": setup.cpu,
            "sward": env!("CARGO_PKG_VERSION"),
            "profile": if cfg!(debug_assertions) { "debug" } else { "release" },
        },
        "settings": {
            "planners": p,
            "skipped_planners": setup.skipped,
            "uavs": setup.uavs,
            "regions": setup.regions,
            "workloads": setup.workloads,
            "instances": setup.instances,
            "iterations": setup.iterations,
            "restarts": setup.restarts,
            "grid": setup.grid,
        },
        "configurations": configurations,
        "summary": summary,
        "top": top,
    })
}
