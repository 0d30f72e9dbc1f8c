//! Chao's team-orienteering files: every planner on each, against the best known scores
//! of `bks.csv` and the proven bound.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use indicatif::ProgressBar;
use sward_core::planner::Budget;
use sward_policy::Models;

use super::grid::{gap_pct, mean, run_instance, Entry};
use super::parallel::parallel;
use crate::io::read_text;

#[derive(Debug, Clone)]
pub(super) struct TopRun {
    pub(super) score: f64,
    pub(super) time_ms: f64,
    pub(super) gap_bks_pct: Option<f64>,
}

#[derive(Debug, Clone)]
pub(super) struct TopResult {
    pub(super) name: String,
    pub(super) vehicles: usize,
    pub(super) bks: Option<f64>,
    pub(super) bound: f64,
    pub(super) runs: Vec<TopRun>,
}

#[derive(Debug, Clone)]
pub(super) struct TopReport {
    pub(super) dir: String,
    pub(super) instances: Vec<TopResult>,
    /// Per planner, over the instances with a best known score.
    pub(super) mean_gap_pct: Vec<Option<f64>>,
}

/// The TOP files of a directory and its best known scores.
#[derive(Debug)]
pub(super) struct TopInputs {
    pub(super) dir: String,
    pub(super) files: Vec<PathBuf>,
    /// instance -> (vehicles, best known score)
    pub(super) bks: HashMap<String, (Option<usize>, f64)>,
}

pub(super) fn top_inputs(dir: &str) -> Result<TopInputs> {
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
pub(super) fn parse_bks(text: &str) -> Result<HashMap<String, (Option<usize>, f64)>> {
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

pub(super) fn run_top(
    inputs: &TopInputs,
    planners: &[Entry],
    budget: Budget,
    bound_time_limit: Option<f64>,
    threads: usize,
    policy: Option<&Models>,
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
        let result = run_instance(
            &instance,
            planners,
            1,
            budget,
            bound_time_limit,
            policy,
            progress,
        )?;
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
