//! `sward bench` end to end: a tiny run's JSON has the documented shape and its gaps have
//! the signs they must have; bad flags are refused in one line.

use std::path::PathBuf;
use std::process::{Command, Output};

use serde_json::Value;

fn sward(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sward"))
        .args(args)
        .output()
        .expect("sward runs")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sward-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// `sward bench ARGS --json FILE`: the run, and the JSON it wrote (the run must succeed).
fn bench_json(file: &str, args: &[&str]) -> (Output, Value) {
    let json = temp(file);
    let json_path = json.to_string_lossy().into_owned();
    let mut all = vec!["bench"];
    all.extend_from_slice(args);
    all.extend(["--json", json_path.as_str()]);
    let out = sward(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&json).expect("the JSON is written");
    (out, serde_json::from_str(&text).expect("valid JSON"))
}

fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

fn arr<'a>(v: &'a Value, key: &str) -> &'a Vec<Value> {
    v[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array in {v}"))
}

#[test]
fn tiny_bench_json_has_its_shape_and_sound_gaps() {
    let (out, v) = bench_json(
        "tiny.json",
        &[
            "--instances",
            "1",
            "--regions",
            "60",
            "--uavs",
            "4",
            "--planners",
            "greedy,kc",
            "--threads",
            "2",
        ],
    );
    // The Markdown still goes to standard output, with the command line at the top.
    let md = String::from_utf8_lossy(&out.stdout);
    assert!(
        md.contains("sward bench --instances 1 --regions 60"),
        "{md}"
    );
    assert!(md.contains("| U4-R60-wmix |"), "{md}");
    assert!(md.contains("**"), "the best objective is marked: {md}");

    assert_eq!(v["format"], "sward-bench/1");
    assert!(v["command"]
        .as_str()
        .is_some_and(|c| c.starts_with("sward bench")));
    assert_eq!(v["machine"]["threads"], 2);
    assert_eq!(
        v["settings"]["planners"],
        serde_json::json!(["greedy", "kc"])
    );

    let configs = arr(&v, "configurations");
    assert_eq!(configs.len(), 1);
    let c = &configs[0];
    assert_eq!(c["name"], "U4-R60-wmix");
    assert_eq!(c["uavs"], 4);
    assert_eq!(c["regions"], 60);
    assert!(c["workload"].is_null());
    let planners = arr(c, "planners");
    assert_eq!(planners.len(), 2);
    let names: Vec<&str> = planners
        .iter()
        .map(|p| p["planner"].as_str().expect("planner name"))
        .collect();
    assert_eq!(names, ["greedy", "kc"]);
    let best = planners
        .iter()
        .map(|p| num(p, "objective"))
        .fold(f64::NEG_INFINITY, f64::max);
    let bound = num(c, "bound_mean");
    for p in planners {
        let obj = num(p, "objective");
        assert!(obj > 0.0, "{p}");
        assert!(num(p, "circles") >= 1.0, "{p}");
        assert!(num(p, "time_ms") >= 0.0, "{p}");
        assert!(num(p, "gap_best_pct") >= 0.0, "{p}");
        assert!(num(p, "gap_bound_pct") >= -1e-6, "{p}");
        assert!(obj <= bound * (1.0 + 1e-9), "{p} over the bound {bound}");
        let e = num(p, "energy_efficiency");
        assert!((0.0..=1.0).contains(&e), "{p}");
        assert!(num(p, "length_m") > 0.0, "{p}");
        // The paper's gap: relative to the best mean objective of the configuration.
        let expected = (best - obj) / best * 100.0;
        assert!((num(p, "gap_best_pct") - expected).abs() < 1e-9, "{p}");
        assert_eq!(
            p["best"].as_bool(),
            Some(obj >= best - 1e-9 * best.max(1.0)),
            "{p}"
        );
    }
    assert!(
        planners.iter().any(|p| num(p, "gap_best_pct") == 0.0),
        "the best planner has gap 0"
    );

    let instances = arr(c, "instances");
    assert_eq!(instances.len(), 1);
    let inst = &instances[0];
    assert_eq!(inst["seed"], 1);
    assert_eq!(inst["name"], "U4-R60-wmix-s1");
    let runs = arr(inst, "runs");
    assert_eq!(runs.len(), 2);
    for r in runs {
        assert!(num(r, "gap_bound_pct") >= -1e-6, "{r}");
        assert!(
            num(r, "objective") <= num(inst, "bound") * (1.0 + 1e-9),
            "{r}"
        );
    }

    let summary = arr(&v, "summary");
    assert_eq!(summary.len(), 2);
    let wins: u64 = summary
        .iter()
        .map(|s| s["best_in"].as_u64().expect("best_in"))
        .sum();
    assert!(wins >= 1, "some planner is best in the configuration");
    for s in summary {
        assert!(num(s, "gap_best_pct") >= 0.0, "{s}");
        assert!(num(s, "gap_bound_pct") >= -1e-6, "{s}");
    }
    assert!(v["top"].is_null());
    let _ = std::fs::remove_file(temp("tiny.json"));
}

/// With time limits every searching planner is a column per limit, and the others run
/// once. (A longer limit need not end on a better plan: the search's acceptance
/// threshold follows the share of its time spent.)
#[test]
fn time_limits_give_each_searching_planner_a_column_per_limit() {
    let (_, v) = bench_json(
        "limits.json",
        &[
            "--instances",
            "1",
            "--regions",
            "60",
            "--uavs",
            "2",
            "--planners",
            "greedy,kc+ls",
            "--time-limit",
            "0.05,0.2",
            "--threads",
            "1",
        ],
    );
    let settings = &v["settings"];
    let labels: Vec<&str> = arr(settings, "planners")
        .iter()
        .map(|p| p.as_str().expect("a name"))
        .collect();
    assert_eq!(labels, ["greedy", "kc+ls@0.05s", "kc+ls@0.2s"]);
    assert_eq!(settings["time_limits_s"], serde_json::json!([0.05, 0.2]));
    let runs = arr(&arr(&arr(&v, "configurations")[0], "instances")[0], "runs");
    let run = |label: &str| {
        runs.iter()
            .find(|r| r["planner"] == label)
            .unwrap_or_else(|| panic!("no run of {label}"))
    };
    // No assertion on the wall clock: how long a limited search takes is the bench's
    // figure to report, not a test's. Each limited search ends on a plan the bound admits, whatever its clock did.
    for label in ["kc+ls@0.05s", "kc+ls@0.2s"] {
        assert!(
            num(run(label), "objective") > 0.0,
            "{label} restores something"
        );
        assert!(
            num(run(label), "gap_bound_pct") >= -1e-6,
            "{label} within the bound"
        );
    }
}

#[test]
fn bench_refuses_bad_flags_in_one_line() {
    let missing = temp("no-such-dir");
    let missing = missing.to_string_lossy().into_owned();
    for (args, needle) in [
        (vec!["--planners", "greedy,nope"], "unknown planner"),
        (vec!["--regions", "0"], "--regions"),
        (vec!["--uavs", "4,x"], "--uavs"),
        (vec!["--workloads", "12"], "--workloads"),
        (vec!["--top", missing.as_str()], "--top"),
        (vec!["--time-limit", "0"], "--time-limit"),
        (vec!["--time-limit", "1,nan"], "--time-limit"),
        (
            vec![
                "--paper",
                "/tmp/sward-never-written.md",
                "--time-limit",
                "1",
            ],
            "--paper",
        ),
    ] {
        let mut all = vec!["bench"];
        all.extend(args.iter().copied());
        let out = sward(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        let lines: Vec<&str> = err.lines().collect();
        assert_eq!(lines.len(), 1, "{args:?}: expected one line, got {err:?}");
        assert!(lines[0].starts_with("sward: error: "), "{err}");
        assert!(err.contains(needle), "{err:?} lacks {needle:?}");
        assert!(out.stdout.is_empty(), "{args:?} printed a report");
    }
}

/// `--paper` writes the paper's comparison for its four algorithms: the fleet's table with
/// ours beside the paper's figures, the average table, the claims, and the box plot; with
/// planners that are not the paper's it is a one-line error.
#[test]
fn the_paper_comparison_is_written_with_its_box_plot() {
    let md = temp("PAPER.md");
    let out = sward(&[
        "bench",
        "--instances",
        "1",
        "--regions",
        "60",
        "--uavs",
        "4",
        "--threads",
        "2",
        "--paper",
        &md.to_string_lossy(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&md).expect("PAPER.md written");
    for needle in [
        "## 4 UAVs (the paper's Table UAV4-performance)",
        // The paper's CAMP objective of U4-R60, beside ours.
        "| 675.6 |",
        "## Average performance over every run",
        "| Objective | KC-BFPRL |",
        "## The paper's claims, checked here",
        "+58 % restored areas over CAMP",
    ] {
        assert!(text.contains(needle), "{needle:?} missing from:\n{text}");
    }
    let svg = std::fs::read_to_string(temp("PAPER-boxplot.svg")).expect("box plot written");
    assert!(
        svg.starts_with("<svg") && svg.matches("<rect").count() >= 17,
        "{svg}"
    );
    let out = sward(&[
        "bench",
        "--instances",
        "1",
        "--regions",
        "60",
        "--uavs",
        "4",
        "--planners",
        "greedy",
        "--paper",
        &md.to_string_lossy(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && stderr.contains("--paper compares the paper's algorithms"));
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
}

/// The team-orienteering report ends with the mean gap and how many scores meet the
/// proven bound (p4.3.b's bound is its best known score, which `kc` reaches).
#[test]
fn the_top_report_counts_the_proven_optimal_scores() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/top");
    let out = sward(&[
        "bench",
        "--top",
        &dir.to_string_lossy(),
        "--planners",
        "greedy,kc",
        "--threads",
        "2",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let md = String::from_utf8_lossy(&out.stdout);
    let row = md
        .lines()
        .find(|l| l.starts_with("| **Proven optimal** |"))
        .unwrap_or_else(|| panic!("no proven-optimal row in {md}"));
    let counts: Vec<&str> = row
        .split('|')
        .map(str::trim)
        .filter(|c| c.contains(" of "))
        .collect();
    assert_eq!(counts.len(), 2, "{row}");
    assert!(counts.iter().all(|c| c.ends_with(" of 7")), "{row}");
    assert_ne!(counts[1], "0 of 7", "kc meets p4.3.b's bound: {row}");
}
