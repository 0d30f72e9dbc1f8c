//! `sward scale`: each planner's and `sward bound`'s wall time and peak resident memory on
//! generated fields of 1,000, 10,000 and 100,000 regions (docs/BENCHMARKS.md's table).
//! Each run is this same program as a child process (`sward --stats solve ...`), so one
//! run's memory is its own, under an address-space cap so that a run that would take the
//! machine's memory fails alone, and under a wall-clock limit.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use sward_core::model::limits::MAX_REGIONS;
use sward_core::Scenario;
use sward_policy::decode::registry;

use super::report::{command_line, cpu_model};
use crate::args::parse_time_limit;
use crate::io::write_text;
use crate::stats::Stats;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Region counts, comma-separated [default: 1000,10000,100000].
    #[arg(long)]
    regions: Option<String>,
    /// Planners, comma-separated [default: every registered planner].
    #[arg(long)]
    planners: Option<String>,
    /// UAVs of every field.
    #[arg(long, default_value_t = 8)]
    uavs: usize,
    /// The searching planners' and the bound's --time-limit.
    #[arg(long, value_name = "SECONDS", default_value_t = 10.0, value_parser = parse_time_limit)]
    time_limit: f64,
    /// The address space each run may take, in GB (a run past it fails alone).
    #[arg(long, value_name = "GB", default_value_t = 8.0)]
    memory_cap: f64,
    /// Each run is stopped after SECONDS of wall time.
    #[arg(long, value_name = "SECONDS", default_value_t = 300.0, value_parser = parse_time_limit)]
    wall_limit: f64,
    /// The learned planners' models [default: the shipped models].
    #[arg(long, value_name = "DIR")]
    policy: Option<PathBuf>,
    /// Write the Markdown table here (`-`: standard output, the default).
    #[arg(short, long, default_value = "-")]
    output: String,
}

/// The region counts `sward scale` measures unless told.
const DEFAULT_REGIONS: [usize; 3] = [1_000, 10_000, 100_000];

/// What one run came to.
#[derive(Debug, Clone, PartialEq)]
enum Outcome {
    Done(Stats),
    /// The one-line error it ended with (a documented limit, say).
    Refused(String),
    /// It died asking for more than the cap allows (an allocation failed).
    OverMemory,
    /// It ran past the wall-clock limit and was stopped.
    OverTime,
    /// Anything else: the exit and the last line it wrote.
    Failed(String),
}

/// One row of the table: a planner, or the bound.
#[derive(Debug)]
struct Row {
    label: String,
    cells: Vec<Outcome>,
}

pub fn run(args: Args) -> Result<()> {
    let sizes = match &args.regions {
        Some(list) => parse_sizes(list)?,
        None => DEFAULT_REGIONS.to_vec(),
    };
    let planners: Vec<String> = match &args.planners {
        Some(list) => list.split(',').map(|p| p.trim().to_string()).collect(),
        None => registry()
            .infos()
            .map(|info| info.name.to_string())
            .collect(),
    };
    for name in &planners {
        registry().get(name)?;
    }
    if !(args.memory_cap > 0.0 && args.memory_cap <= 1e6) {
        bail!(
            "--memory-cap must be above 0 and at most 1e6 GB, got {}",
            args.memory_cap
        );
    }
    let cap_bytes = (args.memory_cap * 1e9) as u64;
    let exe = std::env::current_exe().context("finding the sward program to run")?;
    let folder = std::env::temp_dir().join(format!("sward-scale-{}", std::process::id()));
    std::fs::create_dir_all(&folder).with_context(|| format!("creating {}", folder.display()))?;
    let result = measure_all(&args, &exe, &folder, &sizes, &planners, cap_bytes);
    let _ = std::fs::remove_dir_all(&folder);
    let rows = result?;
    write_text(&args.output, &markdown(&args, &sizes, &rows))
}

/// Every planner, then the bound, on every field size.
fn measure_all(
    args: &Args,
    exe: &Path,
    folder: &Path,
    sizes: &[usize],
    planners: &[String],
    cap_bytes: u64,
) -> Result<Vec<Row>> {
    let mut rows: Vec<Row> = planners
        .iter()
        .map(|p| Row {
            label: p.clone(),
            cells: Vec::new(),
        })
        .chain(std::iter::once(Row {
            label: "bound".to_string(),
            cells: Vec::new(),
        }))
        .collect();
    let time_limit = format!("{}", args.time_limit);
    for &n in sizes {
        let instance = folder.join(format!("U{}-R{n}.json", args.uavs));
        write_text(&instance.to_string_lossy(), &field(args.uavs, n)?.to_json())?;
        let plan = folder.join("plan.json");
        for row in &mut rows {
            let mut cmd = Command::new(exe);
            cmd.arg("--stats");
            if row.label == "bound" {
                cmd.arg("bound")
                    .arg(&instance)
                    .args(["--time-limit", &time_limit]);
            } else {
                cmd.arg("solve")
                    .arg(&instance)
                    .args(["--planner", &row.label]);
                if registry().get(&row.label)?.info().searches {
                    cmd.args(["--time-limit", &time_limit]);
                }
                if let Some(dir) = &args.policy {
                    cmd.arg("--policy").arg(dir);
                }
                cmd.arg("-o").arg(&plan);
            }
            let outcome = measure(cmd, cap_bytes, args.wall_limit)?;
            eprintln!(
                "sward: scale: {} on {n} regions: {}",
                row.label,
                cell(&outcome)
            );
            row.cells.push(outcome);
        }
    }
    Ok(rows)
}

/// The fields' fleet is the one the paper's generator calibrates for this many regions:
/// a larger field keeps it (the generator's battery grows with the field, past the
/// readers' 1e15 J at 100,000 regions), so that its routes are as long as on fields of
/// this size and the field is more than a sortie.
const FLEET_OF_REGIONS: usize = 1_000;

/// The generated field of `n` regions for `uavs` UAVs (seed 1), with the fleet of
/// [`FLEET_OF_REGIONS`] regions where it is larger.
fn field(uavs: usize, n: usize) -> Result<sward_core::Instance> {
    let mut instance = Scenario { uavs, regions: n }.generate(None, 1);
    if n > FLEET_OF_REGIONS {
        let fleet = Scenario {
            uavs,
            regions: FLEET_OF_REGIONS,
        }
        .generate(None, 1)
        .fleet;
        instance.fleet = fleet;
    }
    instance
        .check()
        .map_err(|e| anyhow::anyhow!("the generated field of {n} regions is refused: {e}"))?;
    Ok(instance)
}

/// Runs `cmd` as a child under the address-space cap and the wall-clock limit.
fn measure(mut cmd: Command, cap_bytes: u64, wall_limit_s: f64) -> Result<Outcome> {
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .context("starting a measured run")?;
    // Set at once, before the run has read its instance, so that it is under the cap
    // from its first large allocation on.
    cap(&child, cap_bytes)?;
    let mut pipe = child.stderr.take().context("the run's standard error")?;
    let reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = pipe.read_to_string(&mut text);
        text
    });
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().context("waiting for a measured run")? {
            break Some(status);
        }
        if started.elapsed().as_secs_f64() > wall_limit_s {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let stderr = reader.join().unwrap_or_default();
    Ok(match status {
        None => Outcome::OverTime,
        Some(status) => classify(status.success(), &stderr),
    })
}

/// What a run's exit and standard error say it came to.
fn classify(success: bool, stderr: &str) -> Outcome {
    if success {
        return Stats::parse(stderr).map_or_else(
            || Outcome::Failed("no --stats line".to_string()),
            Outcome::Done,
        );
    }
    if stderr.contains("memory allocation of") {
        return Outcome::OverMemory;
    }
    if let Some(error) = stderr
        .lines()
        .find_map(|l| l.strip_prefix("sward: error: "))
    {
        return Outcome::Refused(error.to_string());
    }
    let last = stderr
        .lines()
        .rev()
        .find(|l| !l.starts_with(crate::stats::PREFIX))
        .unwrap_or("no message");
    Outcome::Failed(last.to_string())
}

#[cfg(target_os = "linux")]
fn cap(child: &Child, bytes: u64) -> Result<()> {
    use rustix::process::{prlimit, Pid, Resource, Rlimit};
    let limit = Rlimit {
        current: Some(bytes),
        maximum: Some(bytes),
    };
    prlimit(Some(Pid::from_child(child)), Resource::As, limit)
        .context("capping a measured run's memory")?;
    Ok(())
}

#[cfg(not(target_os = "linux"))]
fn cap(_child: &Child, _bytes: u64) -> Result<()> {
    bail!("sward scale caps each run's memory with Linux's prlimit, which this system lacks")
}

fn parse_sizes(list: &str) -> Result<Vec<usize>> {
    list.split(',')
        .map(|s| {
            let n: usize = s
                .trim()
                .parse()
                .with_context(|| format!("--regions: {s:?} is not a count"))?;
            if !(1..=MAX_REGIONS).contains(&n) {
                bail!("--regions: each count must be 1 to {MAX_REGIONS}, got {n}");
            }
            Ok(n)
        })
        .collect()
}

/// One cell of the table.
fn cell(outcome: &Outcome) -> String {
    match outcome {
        Outcome::Done(stats) => {
            let memory = stats
                .peak_rss_bytes
                .map_or_else(|| "?".to_string(), |b| format!("{:.0} MB", b as f64 / 1e6));
            format!("{:.2} s, {memory}", stats.wall_s)
        }
        Outcome::Refused(error) => format!("refused: {}", short(error)),
        Outcome::OverMemory => "over the memory cap".to_string(),
        Outcome::OverTime => "over the wall limit".to_string(),
        Outcome::Failed(error) => format!("failed: {}", short(error)),
    }
}

/// At most 90 characters of a message, for a table cell (`|` escaped).
fn short(message: &str) -> String {
    let cut: String = message.chars().take(90).collect();
    let cut = if cut.len() < message.len() {
        format!("{cut}…")
    } else {
        cut
    };
    cut.replace('|', "\\|")
}

fn markdown(args: &Args, sizes: &[usize], rows: &[Row]) -> String {
    let mut md = format!(
        "Wall time and peak resident memory of each run (`{}`; {}; U{} fields of the paper's \
         generator, seed 1, with the fleet it calibrates for {FLEET_OF_REGIONS} regions; the \
         searching planners and the bound with --time-limit {} s; \
         each run capped at {} GB of address space and stopped after {} s).\n\n",
        command_line(),
        cpu_model().unwrap_or_else(|| "CPU unknown".to_string()),
        args.uavs,
        args.time_limit,
        args.memory_cap,
        args.wall_limit
    );
    md.push_str("| planner |");
    for n in sizes {
        md.push_str(&format!(" {n} regions |"));
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(sizes.len()));
    md.push('\n');
    for row in rows {
        md.push_str(&format!("| {} |", row.label));
        for outcome in &row.cells {
            md.push_str(&format!(" {} |", cell(outcome)));
        }
        md.push('\n');
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_is_classified_by_its_exit_and_its_last_words() {
        let done = "sward: stats: wall_s=1.250 peak_rss_bytes=2000000\n";
        assert_eq!(
            classify(true, done),
            Outcome::Done(Stats {
                wall_s: 1.25,
                peak_rss_bytes: Some(2_000_000)
            })
        );
        assert_eq!(
            classify(false, "memory allocation of 2097152 bytes failed\n"),
            Outcome::OverMemory
        );
        assert_eq!(
            classify(false, "sward: error: camp takes at most 2000 regions\n"),
            Outcome::Refused("camp takes at most 2000 regions".to_string())
        );
        assert_eq!(
            classify(false, "Killed\n"),
            Outcome::Failed("Killed".to_string())
        );
    }

    #[test]
    fn the_cells_say_time_and_memory_or_why_not() {
        let done = Outcome::Done(Stats {
            wall_s: 0.5,
            peak_rss_bytes: Some(41_500_000),
        });
        assert_eq!(cell(&done), "0.50 s, 42 MB");
        assert_eq!(
            cell(&Outcome::Refused("a | b".to_string())),
            "refused: a \\| b"
        );
    }

    #[test]
    fn every_field_size_up_to_the_limit_is_one_the_readers_take() {
        for n in [1, 1_000, 1_001, MAX_REGIONS] {
            let instance = field(2, n).unwrap();
            assert_eq!(instance.regions.len(), n);
        }
    }

    #[test]
    fn sizes_are_counts_within_the_documented_limit() {
        assert_eq!(parse_sizes("1000, 10000").unwrap(), vec![1000, 10000]);
        assert!(parse_sizes("0").is_err());
        assert!(parse_sizes("100001").is_err());
        assert!(parse_sizes("ten").is_err());
    }
}
