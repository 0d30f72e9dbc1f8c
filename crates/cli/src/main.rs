//! `sward`: the command line of docs/FORMATS.md. Every failure ends in one line on standard
//! error and a non-zero exit, never a panic or a backtrace. Each subcommand is a module
//! with its `Args` and its `run`; this file parses and dispatches.

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]

mod airframes;
mod args;
mod bench;
mod bound;
mod calibrate;
mod campaign;
mod eval;
mod export;
mod generate;
mod import;
mod import_top;
mod io;
mod planning;
mod policy;
mod solve;
mod stats;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

use crate::io::write_text;

#[derive(Parser, Debug)]
#[command(
    name = "sward",
    version,
    about = "Plan aerial seeding of degraded grassland with a drone fleet"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// After the command, print its wall time and peak resident memory on standard error
    /// (one line, `sward: stats: wall_s=... peak_rss_bytes=...`).
    #[arg(long, global = true)]
    stats: bool,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generate a paper scenario (U{m}-R{N}, workload, seed) as a sward-instance/1.
    Generate(generate::Args),
    /// Plan an instance and print the sward-plan/1.
    Solve(solve::Args),
    /// Plan sorties until every eligible circle is restored (docs/FIELD.md's campaign, a
    /// sward-campaign/1): each sortie plans what earlier ones left, after a turnaround.
    /// The planner options are each sortie's (--time-limit included), and every --goal
    /// tried plans a whole campaign.
    Campaign(campaign::Args),
    /// Check a plan against its instance and print its metrics; exit 1 if infeasible.
    Eval(eval::Args),
    /// A proven upper bound on the objective of any feasible plan.
    Bound(bound::Args),
    /// Export a plan for the tools that map and fly it: GeoJSON (RFC 7946), KML 2.2, and
    /// flight missions (QGroundControl plans, MAVLink waypoint files), docs/FIELD.md's items.
    Export(export::Args),
    /// Read a field from the tools crews use (GeoJSON, KML, KMZ, an ESRI Shapefile in any
    /// CRS its .prj names, or a zip of one) into a sward-instance/1: regions, no-fly
    /// zones, the boundary, the depot; saying what was skipped and why.
    #[command(alias = "import-geojson")]
    Import(import::Args),
    /// Convert a Chao team-orienteering file into a sward-instance/1.
    ImportTop(import_top::Args),
    /// List the planners.
    Planners,
    /// The airframe presets (real drones, docs/PHYSICS.md): sources, published and
    /// modelled hover times, and what `--airframe NAME` sets.
    Airframes(airframes::Args),
    /// Measure the calibration criteria of docs/MODEL.md over the paper grid.
    Calibrate(calibrate::Args),
    /// The paper's tables: planners side by side over the scenario grid (and TOP files).
    Bench(bench::Args),
    /// Every planner's and the bound's wall time and peak memory on fields of 1,000 to
    /// 100,000 regions, each run a child process under a memory cap.
    Scale(bench::scale::Args),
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
    let started = std::time::Instant::now();
    let result = run(cli.command);
    if cli.stats {
        eprintln!(
            "{}",
            stats::Stats::now(started.elapsed().as_secs_f64()).line()
        );
    }
    match result {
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
        Command::Generate(args) => generate::run(args)?,
        Command::Solve(args) => solve::run(args)?,
        Command::Campaign(args) => campaign::run(args)?,
        Command::Eval(args) => return eval::run(args),
        Command::Bound(args) => bound::run(args)?,
        Command::Export(args) => export::run(args)?,
        Command::Import(args) => import::run(args)?,
        Command::ImportTop(args) => import_top::run(args)?,
        Command::Planners => planners()?,
        Command::Airframes(args) => airframes::run(args)?,
        Command::Calibrate(args) => calibrate::run(args)?,
        Command::Bench(args) => bench::run(args)?,
        Command::Scale(args) => bench::scale::run(args)?,
    }
    Ok(ExitCode::SUCCESS)
}

/// `sward planners`: every planner of the registry, the learned ones included.
fn planners() -> Result<()> {
    let mut text = String::new();
    for info in sward_policy::decode::registry().infos() {
        text.push_str(&format!("{:<13} {}\n", info.name, info.description));
    }
    write_text("-", &text)
}
