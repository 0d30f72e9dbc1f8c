//! The bench's report: the Markdown tables of docs/BENCHMARKS.md and the JSON of
//! `--json`, with what they say about the run itself.

use std::fmt::Write as _;

use serde_json::{json, Value};

use super::grid::{gap_pct, is_best, ConfigResult, Summary};
use super::setup::Setup;
use super::top::TopReport;

/// The command line as typed, quoted for a POSIX shell, with the program named `sward`.
pub(super) fn command_line() -> String {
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

pub(super) fn cpu_model() -> Option<String> {
    let text = std::fs::read_to_string("/proc/cpuinfo").ok()?;
    text.lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
}

pub(super) fn list<T: ToString>(v: &[T]) -> String {
    v.iter().map(T::to_string).collect::<Vec<_>>().join(",")
}

/// A number for the tables with `decimals` decimals.
pub(super) fn num(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$}")
}

/// A TOP score: whole numbers without decimals.
pub(super) fn score(x: f64) -> String {
    if (x - x.round()).abs() < 1e-9 {
        format!("{x:.0}")
    } else {
        format!("{x:.2}")
    }
}

pub(super) fn time(ms: f64) -> String {
    if ms < 10.0 {
        format!("{ms:.2}")
    } else {
        format!("{ms:.1}")
    }
}

pub(super) fn bold_if(s: String, bold: bool) -> String {
    if bold {
        format!("**{s}**")
    } else {
        s
    }
}

/// The whole Markdown report: what ran, then the grid's tables and the TOP table where
/// they ran.
pub(super) fn markdown(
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
    if setup.time_limits.is_empty() {
        let _ = writeln!(
            md,
            "{planners_line}; local-search budget {} iterations, {} start(s) kept best of",
            setup.iterations, setup.restarts
        );
    } else {
        let limits: Vec<String> = setup.time_limits.iter().map(|t| format!("{t} s")).collect();
        let _ = writeln!(
            md,
            "{planners_line}; the searching planners at time limits of {} each (`NAME@SECONDSs`: searching until the limit, on each run's own clock), {} start(s) kept best of",
            limits.join(", "),
            setup.restarts
        );
    }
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
        if let Some(name) = setup.airframe {
            let _ = writeln!(
                md,
                "- Airframe: `{name}` (`sward airframes`): the physical energy model with the preset's battery, hopper and {:.0} % reserve; the fleets and fields are the paper's",
                100.0 * sward_core::airframe::PRESET_RESERVE
            );
        }
        if setup.no_fly > 0 {
            let _ = writeln!(
                md,
                "- No-fly zones: {} a field (`sward generate --no-fly {}`), legs round them, the regions under them barred",
                setup.no_fly, setup.no_fly
            );
        }
    }
    if setup.grid {
        let _ = writeln!(
        md,
        "- Columns: Obj. = objective C (degradation-weighted circles), Areas = restored circles, \
         Time = planning wall time of one run (ms; {} runs share the machine), all means over the instances; \
         Gap = (Obj_best − Obj) / Obj_best on the configuration means (the paper's definition); \
         Gap UB = mean over instances of (UB − Obj) / UB, UB the proven upper bound ({}); \
         Eff. = energy efficiency (task energy / energy used); Length = total trajectory length (m). \
         **Bold**: the best mean objective of the configuration.",
        setup.threads,
        bound_text(setup)
    );
    }

    if setup.grid {
        objective_table(&mut md, &setup.planners, results);
        bound_table(&mut md, &setup.planners, results);
        summary_table(&mut md, &setup.planners, results, summary);
    }
    if let Some(top) = top {
        top_table(&mut md, setup, top);
    }
    md
}

/// Per configuration: each planner's objective, areas, time and gap to the best.
fn objective_table(md: &mut String, p: &[String], results: &[ConfigResult]) {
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
}

/// Per configuration: the bound, and each planner's gap to it, efficiency and length.
fn bound_table(md: &mut String, p: &[String], results: &[ConfigResult]) {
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
}

/// Per planner over the grid: the means and the configurations it is best in.
fn summary_table(md: &mut String, p: &[String], results: &[ConfigResult], summary: &[Summary]) {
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

/// The team-orienteering files: each planner's score against the best known and the
/// bound, the mean gap and the instances proven optimal.
fn top_table(md: &mut String, setup: &Setup, top: &TopReport) {
    let p = &setup.planners;
    let _ = writeln!(
        md,
        "\n## Team orienteering (Chao et al.), {}\n\nScore = the planner's objective on the converted instance (its TOP score, seed 1); \
         Gap = (BKS − Score) / BKS; UB = the proven bound ({}); proven optimal = the instances whose score meets UB.\n",
        top.dir,
        bound_text(setup)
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
    let mut row = String::from("| **Proven optimal** | | | |");
    for k in 0..p.len() {
        let proven = top
            .instances
            .iter()
            .filter(|t| {
                t.runs
                    .get(k)
                    .is_some_and(|r| sward_core::bound::meets(t.bound, r.score))
            })
            .count();
        let _ = write!(row, " {proven} of {} | | |", top.instances.len());
    }
    let _ = writeln!(md, "{row}");
}

pub(super) fn to_json(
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
            "time_limits_s": setup.time_limits,
            "grid": setup.grid,
            "airframe": setup.airframe,
            "no_fly": setup.no_fly,
        },
        "configurations": configurations,
        "summary": summary,
        "top": top,
    })
}

/// How the report's bounds were proven, for its notes.
fn bound_text(setup: &Setup) -> String {
    match setup.bound_time_limit {
        None => "the Lagrangian bound, `sward bound --method lagrangian`".to_string(),
        Some(s) => format!(
            "column generation for up to {s} s an instance, seeded with the run's plans, where it proves less than the Lagrangian bound: `sward bound --time-limit {s}`"
        ),
    }
}
