//! `sward bench --paper FILE`: the paper's comparison reproduced. The grid's results for
//! the paper's four algorithms (CAMP, CHAPBILM, MAPDP, KC-BFPRL) beside the figures the
//! paper reports (`paper_tables.csv`, `paper_average.csv`, transcribed from its Tables
//! UAV4/UAV6/UAV8-performance and average-performance-comparison): per scenario Obj.,
//! Areas, Time and Gap; the average-performance table over every run; the box plot of the
//! four metrics (an SVG beside FILE); and which of the paper's claims hold here, from the
//! numbers.

use std::fmt::Write as _;

use anyhow::{bail, Result};

use super::grid::{gap_pct, ConfigResult};
use super::report::{command_line, cpu_model, num};

/// The paper's algorithms, in its column order, as our planner names.
pub(super) const PAPER_PLANNERS: [&str; 4] = ["camp", "chapbilm", "mapdp", "kc-bfprl"];
/// Their names in the paper.
const PAPER_NAMES: [&str; 4] = ["CAMP", "CHAPBILM", "MAPDP", "KC-BFPRL"];

const TABLES: &str = include_str!("paper_tables.csv");
const AVERAGE: &str = include_str!("paper_average.csv");

/// One of the paper's per-scenario figures.
fn paper_value(uavs: usize, regions: usize, metric: &str, planner: usize) -> Option<f64> {
    TABLES
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|f| {
            f.len() == 7
                && f[0] == uavs.to_string()
                && f[1] == regions.to_string()
                && f[2] == metric
        })
        .and_then(|f| f[3 + planner].parse().ok())
}

/// The paper's average-performance row of `metric` for `planner`: mean, std, median,
/// min, max, Q75.
fn paper_average(metric: &str, planner: usize) -> Option<Vec<f64>> {
    AVERAGE
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|f| f.len() == 8 && f[0] == metric && f[1] == PAPER_PLANNERS[planner])
        .map(|f| f[2..].iter().filter_map(|v| v.parse().ok()).collect())
}

/// Mean, standard deviation (population), median, minimum, maximum, upper quartile (the
/// paper's columns) and lower quartile (for the box plot).
fn stats(values: &[f64]) -> [f64; 7] {
    if values.is_empty() {
        return [0.0; 7];
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let std = (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n).sqrt();
    [
        mean,
        std,
        quantile(&v, 0.5),
        v[0],
        v[v.len() - 1],
        quantile(&v, 0.75),
        quantile(&v, 0.25),
    ]
}

/// The `q` quantile of sorted values, linear between ranks (NumPy's default).
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo as f64)
}

/// The four metrics of the average table, as (paper's name, title, value of a run).
type Metric = (&'static str, &'static str, fn(&super::grid::Run) -> f64);
/// A row of a configuration's table: its label, the paper's metric, and our cell for a
/// planner's column.
type Row<'a> = (&'a str, &'a str, Box<dyn Fn(usize) -> String + 'a>);
const METRICS: [Metric; 4] = [
    ("restoration areas", "Restored areas (circles)", |r| {
        r.circles as f64
    }),
    ("energy efficiency", "Energy efficiency", |r| {
        r.energy_efficiency
    }),
    ("trajectory length", "Trajectory length (m)", |r| r.length_m),
    ("objective value", "Objective", |r| r.objective),
];

/// The column of each paper algorithm among the bench's planners.
pub(super) fn columns(planners: &[String]) -> Result<[usize; 4]> {
    let mut out = [0; 4];
    for (i, name) in PAPER_PLANNERS.iter().enumerate() {
        match planners.iter().position(|p| p == name) {
            Some(c) => out[i] = c,
            None => bail!(
                "--paper compares the paper's algorithms: run it with --planners {} (or none)",
                PAPER_PLANNERS.join(",")
            ),
        }
    }
    Ok(out)
}

/// One sample statistic of the average table: the metric's paper name, the algorithm
/// (index into `PAPER_NAMES`) and its seven statistics.
type MetricStats = (&'static str, usize, [f64; 7]);

/// The report's Markdown, and the box plot's SVG.
pub(super) fn report(
    planners: &[String],
    results: &[ConfigResult],
    instances: u64,
    svg_name: &str,
) -> Result<(String, String)> {
    let cols = columns(planners)?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# The paper's comparison, reproduced\n\nWritten by `{}`{}. Our figures are means over \
         {instances} generated instance(s) per scenario (seeds 1..={instances}, circles drawn per \
         region: the paper's mixed workload); the paper's are those it reports (its Tables \
         UAV4/UAV6/UAV8-performance and average-performance-comparison). Our times are \
         wall-clock milliseconds of one planner run on this machine; the paper's are seconds \
         on its own. Gap = (best Obj. − Obj.) / best Obj. of the scenario, the paper's \
         definition, over the four algorithms. The paper's instances are not published: ours come \
         from its generator as `sward generate` implements it (`docs/CALIBRATION.md`), so \
         absolute objectives differ between the two sources; compare the algorithms within \
         each. MAPDP and CAMP are our reconstructions (`docs/BASELINES.md`), trained 40 \
         minutes each on two CPU cores.\n",
        command_line(),
        cpu_model().map_or(String::new(), |c| format!(" on {c}"))
    );
    fleet_tables(&mut md, results, &cols);
    let all_stats = average_table(&mut md, results, &cols);
    let _ = writeln!(
        md,
        "\n![Box plots of the four metrics]({svg_name})\n\n`{svg_name}`: the box plots of the four \
         metrics over every run (the paper's figure \"Comparative performance of the four \
         algorithms on four key metrics\"): box from the first to the third quartile, the \
         median inside, whiskers to the minimum and the maximum.\n"
    );
    let _ = writeln!(md, "## The paper's claims, checked here\n");
    for c in claims(results, &cols, &all_stats) {
        let _ = writeln!(md, "- {c}");
    }
    Ok((md, boxplot(&all_stats)))
}

/// One table per fleet: each scenario's four metrics, ours beside the paper's.
fn fleet_tables(md: &mut String, results: &[ConfigResult], cols: &[usize; 4]) {
    let fleets: Vec<usize> = {
        let mut f: Vec<usize> = results.iter().map(|r| r.config.uavs).collect();
        f.dedup();
        f
    };
    for &m in &fleets {
        let _ = writeln!(
            md,
            "## {m} UAVs (the paper's Table UAV{m}-performance)\n\n| Regions | Metric | {} |\n|---|---|{}",
            PAPER_NAMES
                .iter()
                .map(|n| format!("{n} (ours) | {n} (paper)"))
                .collect::<Vec<_>>()
                .join(" | "),
            "---:|".repeat(8)
        );
        for r in results.iter().filter(|r| r.config.uavs == m) {
            let n = r.config.regions;
            let best = cols
                .iter()
                .map(|&c| r.aggs[c].objective)
                .fold(f64::NEG_INFINITY, f64::max);
            let rows: [Row<'_>; 4] = [
                (
                    "Obj.",
                    "objective",
                    Box::new(|c: usize| num(r.aggs[c].objective, 2)),
                ),
                (
                    "Areas",
                    "areas",
                    Box::new(|c: usize| num(r.aggs[c].circles, 0)),
                ),
                (
                    "Time",
                    "time_s",
                    Box::new(|c: usize| format!("{} ms", num(r.aggs[c].time_ms, 1))),
                ),
                (
                    "Gap (%)",
                    "gap_pct",
                    Box::new(|c: usize| num(gap_pct(best, r.aggs[c].objective).max(0.0), 2)),
                ),
            ];
            for (label, key, ours) in &rows {
                let cells: Vec<String> = (0..4)
                    .map(|i| {
                        let theirs = paper_value(m, n, key, i).map_or("–".to_string(), |v| {
                            if *key == "time_s" {
                                format!("{v} s")
                            } else {
                                v.to_string()
                            }
                        });
                        format!("{} | {theirs}", ours(cols[i]))
                    })
                    .collect();
                let _ = writeln!(md, "| {n} | {label} | {} |", cells.join(" | "));
            }
        }
        md.push('\n');
    }
}

/// The average-performance table over every run of the grid; returns its statistics.
fn average_table(md: &mut String, results: &[ConfigResult], cols: &[usize; 4]) -> Vec<MetricStats> {
    let samples = |p: usize, f: fn(&super::grid::Run) -> f64| -> Vec<f64> {
        results
            .iter()
            .flat_map(|r| r.instances.iter().map(move |i| f(&i.runs[p])))
            .collect()
    };
    let _ = writeln!(
        md,
        "## Average performance over every run (the paper's Table average-performance-comparison)\n\n\
         Each run (one algorithm on one instance) is a sample; ours and the paper's side by side.\n\n\
         | Metric | Algorithm | Mean | Std | Median | Min | Max | Q75 | Paper: Mean | Std | Median | Min | Max | Q75 |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    let mut all_stats = Vec::new();
    for (key, title, f) in METRICS {
        let decimals = if key == "energy efficiency" { 3 } else { 2 };
        for i in 0..4 {
            let s = stats(&samples(cols[i], f));
            all_stats.push((key, i, s));
            let theirs = paper_average(key, i).map_or_else(
                || "– | – | – | – | – | –".to_string(),
                |v| {
                    v.iter()
                        .map(|x| x.to_string())
                        .collect::<Vec<_>>()
                        .join(" | ")
                },
            );
            let _ = writeln!(
                md,
                "| {title} | {} | {} | {theirs} |",
                PAPER_NAMES[i],
                s[..6]
                    .iter()
                    .map(|x| num(*x, decimals))
                    .collect::<Vec<_>>()
                    .join(" | ")
            );
        }
    }
    all_stats
}

/// The paper's claims, each checked on this run's figures.
fn claims(results: &[ConfigResult], cols: &[usize; 4], all_stats: &[MetricStats]) -> Vec<String> {
    let mean_of = |key: &str, i: usize| {
        all_stats
            .iter()
            .find(|(k, j, _)| *k == key && *j == i)
            .map_or(0.0, |(_, _, s)| s[0])
    };
    let u8r160 = results
        .iter()
        .find(|r| r.config.uavs == 8 && r.config.regions == 160);
    let mut claims = Vec::new();
    if let Some(r) = u8r160 {
        let (kc, mapdp) = (&r.aggs[cols[3]], &r.aggs[cols[2]]);
        let gain = 100.0 * (kc.objective / mapdp.objective - 1.0);
        let speed = mapdp.time_ms / kc.time_ms.max(1e-9);
        claims.push(format!(
            "**KC-BFPRL +12 % objective over MAPDP on U8-R160**: here {gain:+.1} % ({} against {}): {}.",
            num(kc.objective, 2),
            num(mapdp.objective, 2),
            if gain >= 12.0 { "holds" } else { "does not hold" }
        ));
        claims.push(format!(
            "**KC-BFPRL about 3x faster than MAPDP on U8-R160**: here MAPDP takes {:.2}x KC-BFPRL's time ({} ms against {} ms): {}.",
            speed,
            num(mapdp.time_ms, 1),
            num(kc.time_ms, 1),
            if speed >= 3.0 { "holds" } else { "does not hold" }
        ));
    }
    let areas = |i| mean_of("restoration areas", i);
    let over_camp = 100.0 * (areas(3) / areas(0).max(1e-9) - 1.0);
    claims.push(format!(
        "**KC-BFPRL +58 % restored areas over CAMP** (mean over every run): here {over_camp:+.1} %: {}.",
        if over_camp >= 58.0 { "holds" } else { "does not hold" }
    ));
    let objective = |i| mean_of("objective value", i);
    let order: Vec<usize> = {
        let mut o: Vec<usize> = (0..4).collect();
        o.sort_by(|&a, &b| objective(b).total_cmp(&objective(a)));
        o
    };
    let paper_order = [3usize, 2, 1, 0];
    claims.push(format!(
        "**The paper's ranking by mean objective, KC-BFPRL > MAPDP > CHAPBILM > CAMP**: here {}: {}.",
        order
            .iter()
            .map(|&i| format!("{} {}", PAPER_NAMES[i], num(objective(i), 2)))
            .collect::<Vec<_>>()
            .join(" > "),
        if order == paper_order { "holds" } else { "does not hold" }
    ));
    let wins = results
        .iter()
        .filter(|r| {
            let best = cols
                .iter()
                .map(|&c| r.aggs[c].objective)
                .fold(f64::NEG_INFINITY, f64::max);
            r.aggs[cols[3]].objective >= best - 1e-9
        })
        .count();
    claims.push(format!(
        "**KC-BFPRL best in 16 of the paper's 18 scenarios** (MAPDP in U4-R100 and U4-R160): here KC-BFPRL is best in {wins} of {}.",
        results.len()
    ));
    claims
}

/// The box plots: one panel per metric, one box per algorithm.
fn boxplot(stats: &[(&str, usize, [f64; 7])]) -> String {
    let (panel_w, panel_h, pad) = (300.0, 260.0, 40.0);
    let colours = ["#8c6bb1", "#e08214", "#2c7fb8", "#1a9850"];
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" font-size=\"11\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        4.0 * panel_w,
        panel_h + 30.0
    );
    for (k, (key, title, _)) in METRICS.iter().enumerate() {
        let x0 = k as f64 * panel_w;
        let rows: Vec<&[f64; 7]> = (0..4)
            .filter_map(|i| {
                stats
                    .iter()
                    .find(|(m, j, _)| m == key && *j == i)
                    .map(|(_, _, s)| s)
            })
            .collect();
        let lo = rows.iter().map(|s| s[3]).fold(f64::INFINITY, f64::min);
        let hi = rows.iter().map(|s| s[4]).fold(f64::NEG_INFINITY, f64::max);
        let span = if hi > lo { hi - lo } else { 1.0 };
        let y = |v: f64| pad + (panel_h - 2.0 * pad) * (1.0 - (v - lo) / span);
        let _ = writeln!(
            svg,
            "<text x=\"{}\" y=\"18\" text-anchor=\"middle\" font-size=\"13\">{title}</text>",
            x0 + panel_w / 2.0
        );
        for (v, label) in [(lo, lo), (hi, hi)] {
            let _ = writeln!(
                svg,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"end\" fill=\"#555\">{}</text>",
                x0 + 36.0,
                y(v) + 4.0,
                if label.abs() < 10.0 {
                    format!("{label:.3}")
                } else {
                    format!("{label:.0}")
                }
            );
        }
        for (i, s) in rows.iter().enumerate() {
            let cx = x0 + 60.0 + i as f64 * 60.0;
            let c = colours[i];
            let (q1, q3) = (s[6], s[5]);
            let _ = writeln!(
                svg,
                "<line x1=\"{cx}\" x2=\"{cx}\" y1=\"{}\" y2=\"{}\" stroke=\"{c}\"/>\n<rect x=\"{}\" y=\"{}\" width=\"30\" height=\"{}\" fill=\"{c}\" fill-opacity=\"0.35\" stroke=\"{c}\"/>\n<line x1=\"{}\" x2=\"{}\" y1=\"{}\" y2=\"{}\" stroke=\"{c}\" stroke-width=\"2\"/>\n<text x=\"{cx}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                y(s[4]),
                y(s[3]),
                cx - 15.0,
                y(q3),
                (y(q1) - y(q3)).max(1.0),
                cx - 15.0,
                cx + 15.0,
                y(s[2]),
                y(s[2]),
                panel_h - 10.0,
                PAPER_NAMES[i]
            );
        }
    }
    svg.push_str("</svg>\n");
    svg
}
