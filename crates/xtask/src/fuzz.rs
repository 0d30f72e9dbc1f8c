//! `cargo xtask fuzz`: builds the core's libFuzzer targets (`crates/core/fuzz`) with
//! cargo-fuzz's coverage instrumentation on stable Rust (no sanitizer, which needs
//! nightly) and runs each for a bounded time from a seed corpus of the repository's own
//! test files, good and malformed, with `hostile.dict`, every target at once. A crash
//! fails the run and names the input that libFuzzer saved under `target/fuzz/artifacts/`.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

use anyhow::{bail, Context, Result};

use crate::process::{at_priority, cargo, root, run, Beside};

/// One fuzz target and where its seeds come from: every file of `dir` whose name ends
/// with one of `suffixes`.
pub struct Target {
    name: &'static str,
    seeds: &'static [(&'static str, &'static [&'static str])],
}

pub const TARGETS: [Target; 4] = [
    Target {
        name: "instance",
        seeds: &[
            ("crates/core/tests/data", &[".sward.json"]),
            ("crates/core/tests/data/golden", &[".json"]),
            ("crates/cli/tests/data", &[".json"]),
            ("tests/data/pinned", &[".sward.json"]),
        ],
    },
    Target {
        name: "plan",
        seeds: &[("crates/cli/tests/data", &[".plan.json"])],
    },
    Target {
        name: "geojson",
        seeds: &[("crates/core/tests/data/geojson", &[".geojson"])],
    },
    Target {
        name: "top",
        seeds: &[("crates/cli/tests/data", &[".top.txt"])],
    },
];

/// Seconds that `cargo xtask test` fuzzes for, every target at once.
pub const CI_SECONDS: u64 = 20;

/// cargo-fuzz's instrumentation (`--sanitizer none`), as stable rustc takes it.
const RUSTFLAGS: &str = "--cfg fuzzing -Cpasses=sancov-module \
    -Cllvm-args=-sanitizer-coverage-level=4 \
    -Cllvm-args=-sanitizer-coverage-inline-8bit-counters \
    -Cllvm-args=-sanitizer-coverage-pc-table \
    -Cllvm-args=-sanitizer-coverage-trace-compares";

/// The host triple: naming it keeps RUSTFLAGS off build scripts and proc macros.
const HOST: &str = "x86_64-unknown-linux-gnu";

fn fuzz_dir() -> PathBuf {
    root().join("crates/core/fuzz")
}

fn out_dir() -> PathBuf {
    root().join("target/fuzz")
}

/// `cargo xtask fuzz [--seconds N] [TARGET ...]`: every target when none is named.
pub fn main(args: &[String]) -> Result<()> {
    let mut seconds = 60;
    let mut names = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if arg == "--seconds" {
            let value = it.next().context("--seconds wants a number")?;
            seconds = value
                .parse()
                .with_context(|| format!("--seconds: not a whole number: {value}"))?;
        } else {
            names.push(arg.as_str());
        }
    }
    let chosen = chosen(&names)?;
    run(&mut build_command())?;
    run_targets(&chosen, seconds, false)
}

/// The targets `names` names, all of them when it is empty.
fn chosen(names: &[&str]) -> Result<Vec<&'static Target>> {
    if names.is_empty() {
        return Ok(TARGETS.iter().collect());
    }
    names
        .iter()
        .map(|n| {
            TARGETS.iter().find(|t| t.name == *n).with_context(|| {
                let known: Vec<&str> = TARGETS.iter().map(|t| t.name).collect();
                format!("no fuzz target {n}; the targets: {}", known.join(", "))
            })
        })
        .collect()
}

/// The cargo command that builds the targets, with the instrumentation flags.
fn build_command() -> Command {
    let mut command = cargo();
    command
        .current_dir(root())
        .args(["build", "--release", "--bins", "--target", HOST])
        .arg("--manifest-path")
        .arg(fuzz_dir().join("Cargo.toml"))
        .arg("--target-dir")
        .arg(out_dir().join("build"))
        .env("RUSTFLAGS", RUSTFLAGS);
    command
}

/// Starts building the targets at the lowest CPU priority, into a log, so that the build
/// only takes the cores another build leaves idle (`cargo xtask test` starts it beside
/// the site build).
pub fn build_beside() -> Result<Beside> {
    Beside::start(
        at_priority(&build_command(), true),
        "the fuzz targets' build",
        out_dir().join("build.log"),
    )
}

/// Runs every target of `targets` for `seconds`, all at once (each is one process, and
/// the machine's cores share them), and fails on the first that found a crash. With
/// `background` they run at the lowest CPU priority, on what another job leaves idle
/// (`cargo xtask test` runs them beside the end-to-end test, which is mostly waiting).
pub fn run_targets(targets: &[&Target], seconds: u64, background: bool) -> Result<()> {
    let running: Vec<(&Target, Child, usize)> = targets
        .iter()
        .map(|target| {
            let (child, seeded) = start_target(target, seconds, background)?;
            Ok((*target, child, seeded))
        })
        .collect::<Result<_>>()?;
    let mut failures = Vec::new();
    for (target, child, seeded) in running {
        let out = child
            .wait_with_output()
            .with_context(|| format!("waiting for fuzz target {}", target.name))?;
        // libFuzzer reports on stderr, a line per new input: show the summary, or the
        // whole tail when it failed.
        let log = String::from_utf8_lossy(&out.stderr);
        let lines: Vec<&str> = log.lines().collect();
        eprintln!(
            "xtask: fuzz target {} ({seeded} seeds, {seconds} s):",
            target.name
        );
        if out.status.success() {
            for line in lines
                .iter()
                .filter(|l| l.starts_with("Done ") || l.starts_with("stat::"))
            {
                eprintln!("  {line}");
            }
        } else {
            for line in &lines[lines.len().saturating_sub(60)..] {
                eprintln!("  {line}");
            }
            failures.push(format!(
                "fuzz target {} failed ({}); the input is under {} (replay: {} FILE)",
                target.name,
                out.status,
                artifacts(target).display(),
                binary(target).display()
            ));
        }
    }
    match failures.first() {
        None => Ok(()),
        Some(first) => bail!("{first}"),
    }
}

fn artifacts(target: &Target) -> PathBuf {
    out_dir().join("artifacts").join(target.name)
}

fn binary(target: &Target) -> PathBuf {
    out_dir()
        .join("build")
        .join(HOST)
        .join("release")
        .join(target.name)
}

/// Starts `target` on its corpus (seeded from the repository) for `seconds`, at the
/// lowest priority if `background`; returns the process and the number of seeds.
fn start_target(target: &Target, seconds: u64, background: bool) -> Result<(Child, usize)> {
    let corpus = out_dir().join("corpus").join(target.name);
    fs::create_dir_all(&corpus).with_context(|| format!("creating {}", corpus.display()))?;
    fs::create_dir_all(artifacts(target))?;
    let seeded = copy_seeds(target, &corpus)?;
    if seeded == 0 {
        bail!("fuzz target {} found no seed files", target.name);
    }
    let child = at_priority(&Command::new(binary(target)), background)
        .current_dir(root())
        .arg(format!("-max_total_time={seconds}"))
        .arg("-seed=1")
        .arg("-timeout=20")
        .arg("-rss_limit_mb=4096")
        .arg("-print_final_stats=1")
        .arg(format!(
            "-dict={}",
            fuzz_dir().join("hostile.dict").display()
        ))
        .arg(format!("-artifact_prefix={}/", artifacts(target).display()))
        .arg(&corpus)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("starting {}", binary(target).display()))?;
    Ok((child, seeded))
}

/// Copies the target's seed files into its corpus folder (which libFuzzer grows);
/// returns how many seeds there are.
fn copy_seeds(target: &Target, corpus: &Path) -> Result<usize> {
    let mut count = 0;
    for (dir, suffixes) in target.seeds {
        let dir = root().join(dir);
        let entries = fs::read_dir(&dir).with_context(|| format!("reading {}", dir.display()))?;
        for entry in entries {
            let path = entry?.path();
            let name = path
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            if path.is_file() && suffixes.iter().any(|s| name.ends_with(s)) {
                fs::copy(&path, corpus.join(format!("seed-{name}")))
                    .with_context(|| format!("copying {}", path.display()))?;
                count += 1;
            }
        }
    }
    Ok(count)
}
