//! The `sward` command end to end: pipelines through standard streams, the evaluator's
//! verdicts, the GeoJSON export, the TOP import, and a one-line error for each bad input.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

pub(crate) fn data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

pub(crate) fn sward(args: &[&str], stdin: Option<&str>) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sward"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sward starts");
    if let Some(text) = stdin {
        child
            .stdin
            .take()
            .expect("stdin")
            .write_all(text.as_bytes())
            .expect("write stdin");
    } else {
        drop(child.stdin.take());
    }
    child.wait_with_output().expect("sward ends")
}

/// `sward ARGS` (no standard input), asserted to succeed; its output.
pub(crate) fn sward_ok(args: &[&str]) -> Output {
    let o = sward(args, None);
    assert!(
        o.status.success(),
        "sward {}: {}",
        args.join(" "),
        stderr(&o)
    );
    o
}

pub(crate) fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub(crate) fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts a refusal: exit code 2 and exactly one line on standard error naming `needle`.
pub(crate) fn assert_refused(o: &Output, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "expected one line, got {err:?}");
    assert!(lines[0].starts_with("sward: error: "), "{err}");
    assert!(err.contains(needle), "{err:?} lacks {needle:?}");
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
}

pub(crate) fn temp(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("sward-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name).to_string_lossy().into_owned()
}

/// The issue's pipeline: generate | solve prints a plan that eval finds feasible, with the same objective.
#[test]
fn generate_solve_eval_pipeline_agrees() {
    let inst = sward(
        &[
            "generate",
            "--scenario",
            "U4-R60",
            "--workload",
            "20",
            "--seed",
            "7",
        ],
        None,
    );
    assert!(inst.status.success(), "{}", stderr(&inst));
    let plan = sward(&["solve", "-", "--planner", "greedy"], Some(&stdout(&inst)));
    assert!(plan.status.success(), "{}", stderr(&plan));
    let plan_json: serde_json::Value = serde_json::from_str(&stdout(&plan)).expect("plan JSON");
    assert_eq!(plan_json["format"], "sward-plan/1");
    assert_eq!(plan_json["routes"].as_array().map(Vec::len), Some(4));
    let inst_path = temp("u4.json");
    std::fs::write(&inst_path, stdout(&inst)).expect("write");
    let eval = sward(&["eval", &inst_path, "-", "--json"], Some(&stdout(&plan)));
    assert!(eval.status.success(), "{}", stderr(&eval));
    let e: serde_json::Value = serde_json::from_str(&stdout(&eval)).expect("eval JSON");
    assert_eq!(e["feasible"], true);
    let a = e["metrics"]["objective"].as_f64().expect("objective");
    let b = plan_json["metrics"]["objective"]
        .as_f64()
        .expect("objective");
    assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} vs {b}");
    assert!(e["violations"].as_array().is_some_and(Vec::is_empty));
}

/// An infeasible plan exits 1 and lists all of its violations.
#[test]
fn eval_of_infeasible_plan_exits_one_with_every_violation() {
    let o = sward(
        &[
            "eval",
            &data("small.sward.json"),
            &data("infeasible.plan.json"),
            "--json",
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("eval JSON");
    let kinds: Vec<&str> = e["violations"]
        .as_array()
        .expect("violations")
        .iter()
        .filter_map(|v| v["kind"].as_str())
        .collect();
    for k in ["ineligible_region", "repeated_region", "payload", "energy"] {
        assert!(kinds.contains(&k), "{kinds:?} lacks {k}");
    }
    let text = sward(
        &[
            "eval",
            &data("small.sward.json"),
            &data("infeasible.plan.json"),
        ],
        None,
    );
    assert!(stdout(&text).contains("INFEASIBLE"));
}

/// Malformed, mislabelled and out-of-range instances are refused in one line each.
#[test]
fn bad_instances_are_refused_in_one_line() {
    for (file, needle) in [
        ("truncated.json", "malformed JSON"),
        ("wrong-format.json", "sward-instance/1"),
        (
            "negative-energy.json",
            "fleet.energy_j must be a non-negative",
        ),
        ("nan-energy.json", "malformed JSON"),
        ("duplicate-ids.json", "used twice"),
        ("zero-circles.json", "degradation"),
        ("does-not-exist.json", "reading"),
        ("reserve-too-large.json", "fleet.reserve"),
        ("figure-of-merit-above-one.json", "physics.figure_of_merit"),
        ("negative-drag.json", "physics.drag_area_m2"),
        ("physical-without-climb.json", "physics.climb_m is required"),
        ("unknown-energy-model.json", "physics.energy_model"),
        (
            "physical-field-under-paper.json",
            "belongs to the physical model",
        ),
        (
            "zone-crossing-itself.json",
            "no-fly zone \"bow\": the polygon crosses itself",
        ),
        ("zone-without-area.json", "no-fly zone \"fence\""),
        (
            "depot-in-zone.json",
            "the depot (0, 0) lies inside no-fly zone \"yard\"",
        ),
        (
            "boundary-without-depot.json",
            "the depot (0, 0) lies outside the boundary",
        ),
    ] {
        let o = sward(&["solve", &data(file)], None);
        assert_refused(&o, needle);
    }
}

/// A plan naming a region the instance lacks is an error for export and a violation for eval.
#[test]
fn unknown_region_is_reported() {
    let o = sward(
        &[
            "eval",
            &data("small.sward.json"),
            &data("unknown-region.plan.json"),
        ],
        None,
    );
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stdout(&o).contains("unknown region \"nowhere\""),
        "{}",
        stdout(&o)
    );
    let o = sward(
        &[
            "export",
            &data("small.sward.json"),
            &data("unknown-region.plan.json"),
        ],
        None,
    );
    assert_refused(&o, "nowhere");
}

/// Bad arguments get one-line errors too: unknown planner, scenario, workload, stdin twice.
#[test]
fn bad_arguments_are_refused() {
    assert_refused(
        &sward(
            &["solve", &data("small.sward.json"), "--planner", "magic"],
            None,
        ),
        "unknown planner",
    );
    assert_refused(
        &sward(&["generate", "--scenario", "U4R60"], None),
        "U<uavs>-R<regions>",
    );
    assert_refused(
        &sward(
            &["generate", "--scenario", "U4-R60", "--workload", "12"],
            None,
        ),
        "workload 12",
    );
    assert_refused(&sward(&["eval", "-", "-"], Some("")), "standard input");
    assert_refused(&sward(&["solve", "-"], Some("")), "malformed JSON");
}

/// The export is valid RFC 7946 with a feature for every part of the plan, written to a file.
#[test]
fn export_writes_valid_geojson() {
    let plan = temp("small.plan.json");
    let o = sward(&["solve", &data("small.sward.json"), "-o", &plan], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = temp("small.geojson");
    let o = sward(
        &["export", &data("small.sward.json"), &plan, "-o", &out],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).expect("export written");
    let s = sward_tests::check_geojson(&text).expect("valid GeoJSON");
    assert_eq!(s.regions, 4);
    assert_eq!(s.polygons, 1, "one region has a polygon");
    assert!(s.routes >= 1 && s.routes == s.line_strings);
    assert!(s.stops >= 2);
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let depot = v["features"]
        .as_array()
        .and_then(|f| f.iter().find(|f| f["properties"]["kind"] == "depot"))
        .expect("depot feature");
    assert_eq!(
        depot["geometry"]["coordinates"],
        serde_json::json!([103.85, 36.05])
    );
}

/// Without an origin the command line refuses to export; --origin supplies one.
#[test]
fn export_without_origin_is_refused_then_accepted_with_flag() {
    let inst = sward(
        &[
            "generate",
            "--scenario",
            "U4-R60",
            "--workload",
            "10",
            "--seed",
            "1",
        ],
        None,
    );
    let path = temp("noorigin.json");
    std::fs::write(&path, stdout(&inst)).expect("write");
    let plan = sward(&["solve", &path], None);
    let o = sward(&["export", &path, "-"], Some(&stdout(&plan)));
    assert_refused(&o, "no origin");
    let o = sward(
        &["export", &path, "-", "--origin", "-105.2,40.0"],
        Some(&stdout(&plan)),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    sward_tests::check_geojson(&stdout(&o)).expect("valid GeoJSON");
}

/// A Chao TOP file converts to an instance the planner serves; a bad one names its line.
#[test]
fn import_top_converts_and_refuses_bad_lines() {
    let o = sward(&["import-top", &data("tiny.top.txt")], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let inst: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("instance");
    assert_eq!(inst["name"], "tiny.top");
    assert_eq!(inst["regions"].as_array().map(Vec::len), Some(3));
    assert_eq!(inst["landing"], serde_json::json!({"x": 4.0, "y": 0.0}));
    let plan = sward(&["solve", "-"], Some(&stdout(&o)));
    assert!(plan.status.success(), "{}", stderr(&plan));
    assert_refused(
        &sward(&["import-top", &data("bad.top.txt")], None),
        "line 5",
    );
}

/// The Chao p4.3 files the repository carries (`tests/data/top`) all import.
#[test]
fn top_benchmarks_import() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/top");
    let entries = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}: the repository's TOP files", dir.display()));
    let mut n = 0;
    for e in entries.flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "txt") {
            let o = sward(&["import-top", &p.to_string_lossy()], None);
            assert!(o.status.success(), "{}: {}", p.display(), stderr(&o));
            let inst: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("instance");
            assert_eq!(inst["fleet"]["uavs"], 3);
            assert_eq!(inst["regions"].as_array().map(Vec::len), Some(98));
            n += 1;
        }
    }
    assert!(n >= 1, "no TOP file in {}", dir.display());
}

/// An instance without physics is planned with docs/MODEL.md's defaults, and the reader says so.
#[test]
fn missing_physics_is_filled_and_noted() {
    let text = r#"{"format":"sward-instance/1","name":"bare","fleet":{"uavs":1,"energy_j":1e6,"payload_kg":5},
        "regions":[{"id":"a","x":30,"y":0,"degradation":0.5,"circles":2}]}"#;
    let o = sward(&["solve", "-"], Some(text));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("filled from docs/MODEL.md's defaults"),
        "{}",
        stderr(&o)
    );
}

/// The objective of the plan `sward solve` printed.
fn objective(o: &Output) -> f64 {
    assert!(o.status.success(), "{}", stderr(o));
    let v: serde_json::Value = serde_json::from_str(&stdout(o)).expect("plan");
    v["metrics"]["objective"].as_f64().expect("objective")
}

/// `kc+ls` on the generated U3-R40 instance `budget.sward.json` with extra flags.
fn kc_ls(flags: &[&str]) -> f64 {
    let mut args = vec!["solve", "--planner", "kc+ls"];
    let path = data("budget.sward.json");
    args.push(&path);
    args.extend(flags);
    objective(&sward(&args, None))
}

/// The search budget flags reach the planner: rounds improve the plan (zero rounds is the
/// start's descent alone), and four restarts from seed 5 are the best of seeds 5 to 8
/// with one restart each, which here is not seed 5's own plan (so an ignored
/// `--restarts` fails).
#[test]
fn solve_takes_a_search_budget() {
    let none = kc_ls(&["--iterations", "0"]);
    let some = kc_ls(&["--iterations", "60"]);
    assert!(some > none, "60 rounds gave {some}, 0 rounds {none}");
    let single: Vec<f64> = ["5", "6", "7", "8"]
        .iter()
        .map(|seed| kc_ls(&["--iterations", "10", "--seed", seed]))
        .collect();
    let best = single.iter().copied().fold(f64::MIN, f64::max);
    assert!(
        best > single[0],
        "seed 5 is already the best of {single:?}: pick another"
    );
    let four = kc_ls(&["--iterations", "10", "--seed", "5", "--restarts", "4"]);
    assert_eq!(four, best, "restarts {four}, single seeds {single:?}");
}

/// Argument errors are one line that names what is wrong, like every other error.
#[test]
fn argument_errors_are_one_line() {
    assert_refused(&sward(&["solve"], None), "<INSTANCE>");
    assert_refused(&sward(&["solve", "x.json", "--bogus"], None), "--bogus");
    assert_refused(&sward(&["frobnicate"], None), "frobnicate");
    assert_refused(
        &sward(&["solve", "x.json", "--seed", "abc"], None),
        "--seed",
    );
}

/// A time limit ends an unbounded search: `--time-limit` without `--iterations` plans
/// feasibly and stops, and an iteration budget under a generous limit is the same plan
/// as without a limit. Bad limits are one-line errors.
#[test]
fn solve_takes_a_time_limit() {
    let limited = kc_ls(&["--time-limit", "0.3"]);
    assert!(limited > 0.0);
    assert_eq!(
        kc_ls(&["--iterations", "20", "--time-limit", "600"]),
        kc_ls(&["--iterations", "20"])
    );
    for bad in ["0", "-1", "abc", "1e9", "NaN"] {
        let o = sward(
            &["solve", &data("small.sward.json"), "--time-limit", bad],
            None,
        );
        assert_refused(&o, "--time-limit");
    }
}

/// The learned planners run from the shipped policy, and `sward eval` finds their plans
/// feasible.
#[test]
fn learned_planners_plan_feasibly_with_the_shipped_policy() {
    let plans = sward(&["planners"], None);
    for name in [
        "bfprl",
        "kc-bfprl",
        "kc-bfprl-raw",
        "mapdp",
        "camp",
        "mapdp+ls",
    ] {
        assert!(stdout(&plans).contains(name), "planners lacks {name}");
        let o = sward(
            &["solve", &data("small.sward.json"), "--planner", name],
            None,
        );
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let path = temp(&format!("{name}.plan.json"));
        std::fs::write(&path, stdout(&o)).expect("write plan");
        let e = sward(&["eval", &data("small.sward.json"), &path], None);
        assert!(e.status.success(), "{name}: {}", stdout(&e));
    }
}

/// A missing or malformed policy file is one line naming the file, never a panic.
#[test]
fn bad_policy_files_are_refused_in_one_line() {
    let dir = temp("no-policy-here");
    let o = sward(
        &[
            "solve",
            &data("small.sward.json"),
            "--planner",
            "kc-bfprl",
            "--policy",
            &dir,
        ],
        None,
    );
    assert_refused(&o, "encoder.onnx");
    let bad = std::path::Path::new(&temp("bad-policy")).to_path_buf();
    std::fs::create_dir_all(&bad).expect("dir");
    std::fs::write(bad.join("encoder.onnx"), b"not onnx").expect("write");
    std::fs::write(bad.join("decoder.onnx"), b"not onnx either").expect("write");
    let o = sward(
        &[
            "solve",
            &data("small.sward.json"),
            "--planner",
            "kc-bfprl",
            "--policy",
            &bad.to_string_lossy(),
        ],
        None,
    );
    assert_refused(&o, "not a usable ONNX model");
    // A fleet model is looked for under its name in the --policy directory.
    let o = sward(
        &[
            "solve",
            &data("small.sward.json"),
            "--planner",
            "camp",
            "--policy",
            &bad.to_string_lossy(),
        ],
        None,
    );
    assert_refused(&o, "camp/encoder.onnx");
}

/// Hostile instances are refused in one line that names the limit or the fault, before
/// any planner allocates for them; a byte order mark is no fault.
#[test]
fn hostile_instances_are_refused_in_one_line() {
    for (file, needle) in [
        // A billion UAVs once aborted on allocation, u64::MAX panicked.
        ("too-many-uavs.json", "fleet.uavs must be at most 1000"),
        ("max-u64-uavs.json", "fleet.uavs must be at most 1000"),
        // Finite but huge numbers once gave an objective of infinity, written as null.
        (
            "huge-priority.json",
            "priority must be a non-negative finite number, at most 1e15, got 1e308",
        ),
        (
            "huge-gamma.json",
            "physics.gamma must be a number from -16 to 16",
        ),
        (
            "bow-tie.json",
            "crosses itself between vertices 1–2 and 3–4",
        ),
        ("far-polygon.json", "lies far from the polygon"),
        ("three-value-vertex.json", "[x, y] vertex"),
        // An origin of longitude 200 was once wrapped silently, while --origin 200 was
        // refused: one rule refuses both now.
        (
            "origin-lon-200.json",
            "origin (200, 36.05) is not a longitude from -180 to 180",
        ),
    ] {
        let o = sward(&["solve", &data(file)], None);
        assert_refused(&o, needle);
    }
    let o = sward(&["solve", &data("bom.json")], None);
    assert!(o.status.success(), "a BOM: {}", stderr(&o));
}

/// Hostile TOP files and counts: a fleet of 1e30, a 40,000-character line (quoted in
/// 80 characters at most), ten million extra regions.
#[test]
fn hostile_top_files_and_counts_are_refused_in_one_line() {
    assert_refused(
        &sward(&["import-top", &data("huge-m.top.txt")], None),
        "m must be a whole number from 1 to 1000, got 1e30",
    );
    let o = sward(&["import-top", &data("long-line.top.txt")], None);
    assert_refused(&o, "line 4");
    assert!(
        stderr(&o).len() < 300,
        "{} bytes: {}",
        stderr(&o).len(),
        stderr(&o)
    );
    assert_refused(
        &sward(
            &[
                "generate",
                "--scenario",
                "U4-R60",
                "--ineligible",
                "10000000",
            ],
            None,
        ),
        "--ineligible must be at most",
    );
}

/// `-o` writes through a temporary file and a rename: a write cut short (here by a
/// file-size limit of 512 bytes) is a one-line error that leaves the old file whole and
/// no temporary file behind.
#[test]
fn a_failed_output_write_keeps_the_old_file() {
    let dir = temp("atomic");
    std::fs::create_dir_all(&dir).expect("dir");
    let target = std::path::Path::new(&dir).join("plan.json");
    std::fs::write(&target, "the old plan\n").expect("write");
    let script = format!(
        "trap '' XFSZ; ulimit -f 1; exec '{}' solve '{}' -o '{}'",
        env!("CARGO_BIN_EXE_sward"),
        data("small.sward.json"),
        target.display()
    );
    let o = Command::new("sh")
        .args(["-c", &script])
        .output()
        .expect("sh runs");
    assert_refused(&o, "writing");
    assert_eq!(
        std::fs::read_to_string(&target).expect("read"),
        "the old plan\n"
    );
    let left: Vec<_> = std::fs::read_dir(&dir)
        .expect("list")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(left, ["plan.json"], "{left:?}");
    let ok = sward(
        &[
            "solve",
            &data("small.sward.json"),
            "-o",
            &target.to_string_lossy(),
        ],
        None,
    );
    assert!(ok.status.success(), "{}", stderr(&ok));
    assert!(std::fs::read_to_string(&target)
        .expect("read")
        .contains("sward-plan/1"));
}

/// `-o` onto a file that exists keeps its permissions (a private file stays private),
/// writes through a symbolic link to the file it names (the link stays a link), and
/// refuses a read-only file in one line, leaving it as it was.
#[test]
fn output_writes_keep_modes_follow_links_and_spare_read_only_files() {
    use std::os::unix::fs::{symlink, PermissionsExt};
    let dir = PathBuf::from(temp("safe-writes"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let solve_to = |target: &std::path::Path| {
        sward(
            &[
                "solve",
                &data("small.sward.json"),
                "-o",
                &target.to_string_lossy(),
            ],
            None,
        )
    };
    let mode = |path: &std::path::Path| {
        std::fs::metadata(path).expect("stat").permissions().mode() & 0o777
    };
    let private = dir.join("private.json");
    std::fs::write(&private, "old\n").expect("write");
    std::fs::set_permissions(&private, std::fs::Permissions::from_mode(0o600)).expect("chmod");
    let o = solve_to(&private);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(mode(&private), 0o600);
    assert!(std::fs::read_to_string(&private)
        .expect("read")
        .contains("sward-plan/1"));

    let real = dir.join("real.json");
    std::fs::write(&real, "old\n").expect("write");
    let link = dir.join("link.json");
    symlink("real.json", &link).expect("symlink");
    let o = solve_to(&link);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(&link)
        .expect("lstat")
        .file_type()
        .is_symlink());
    assert!(std::fs::read_to_string(&real)
        .expect("read")
        .contains("sward-plan/1"));

    let locked = dir.join("locked.json");
    std::fs::write(&locked, "keep me\n").expect("write");
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o444)).expect("chmod");
    let o = solve_to(&locked);
    let err = stderr(&o);
    assert!(!o.status.success() && err.lines().count() == 1, "{err}");
    assert!(err.contains("is read-only"), "{err}");
    assert_eq!(std::fs::read_to_string(&locked).expect("read"), "keep me\n");
    assert_eq!(mode(&locked), 0o444);
}

/// A mission export into a folder that holds an earlier export of the same instance
/// removes that export's missions of UAVs that fly no more, and leaves every other file
/// (other formats, other instances, anything else) as it was.
#[test]
fn a_mission_export_replaces_the_earlier_export_of_its_instance() {
    let dir = PathBuf::from(temp("stale-missions"));
    let _ = std::fs::remove_dir_all(&dir);
    let plan = temp("stale-missions.plan.json");
    let o = sward(&["solve", &data("small.sward.json"), "-o", &plan], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let export = || {
        sward(
            &[
                "export",
                &data("small.sward.json"),
                &plan,
                "--format",
                "wpl",
                "-o",
                &dir.to_string_lossy(),
            ],
            None,
        )
    };
    let listing = || {
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .expect("list")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    let o = export();
    assert!(o.status.success(), "{}", stderr(&o));
    let first = listing();
    let stem = first[0]
        .rsplit_once("-uav")
        .expect("a mission name")
        .0
        .to_string();
    let stale = format!("{stem}-uav29.waypoints");
    let others = [
        format!("{stem}-uav29.plan"),
        format!("{stem}x-uav29.waypoints"),
        "notes.txt".to_string(),
    ];
    for name in std::iter::once(&stale).chain(&others) {
        std::fs::write(dir.join(name), "an earlier file\n").expect("write");
    }
    let o = export();
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains(&format!(
            "removed 1 mission file of an earlier export of this instance: {stale}"
        )),
        "{}",
        stderr(&o)
    );
    let mut expected: Vec<String> = first.iter().cloned().chain(others).collect();
    expected.sort();
    assert_eq!(listing(), expected);
}

/// An instance whose name is longer than a file name may be still exports its missions,
/// under a shortened name.
#[test]
fn a_long_instance_name_still_exports_its_missions() {
    let text = std::fs::read_to_string(data("small.sward.json")).expect("read");
    let mut instance: serde_json::Value = serde_json::from_str(&text).expect("json");
    instance["name"] = serde_json::Value::String("n".repeat(300));
    let path = temp("long-name.sward.json");
    std::fs::write(&path, instance.to_string()).expect("write");
    let plan = temp("long-name.plan.json");
    let o = sward(&["solve", &path, "-o", &plan], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = temp("long-name-missions");
    let _ = std::fs::remove_dir_all(&dir);
    let o = sward(
        &["export", &path, &plan, "--format", "wpl", "-o", &dir],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = std::fs::read_dir(&dir)
        .expect("list")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(!names.is_empty());
    assert!(
        names
            .iter()
            .all(|n| n.starts_with(&"n".repeat(200)) && n.len() < 255),
        "{names:?}"
    );
}

/// A plan that meets the proven bound is called optimal by `solve` and `eval`
/// (`tests/data/reach-all.top.txt`: one vehicle can reach both scoring nodes); one that
/// falls short says by how much.
#[test]
fn a_plan_that_meets_the_bound_is_reported_proven_optimal() {
    let instance = temp("reach-all.json");
    let o = sward(
        &["import-top", &data("reach-all.top.txt"), "-o", &instance],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let plan = temp("reach-all.plan.json");
    let o = sward(
        &["solve", &instance, "--planner", "greedy", "-o", &plan],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("objective 12.00") && stderr(&o).contains("proven optimal"),
        "{}",
        stderr(&o)
    );
    let o = sward(&["eval", &instance, &plan], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("proven optimal: it meets the bound 12.00"),
        "{}",
        stdout(&o)
    );
    // An empty plan of the same instance is feasible and scores nothing: 100 % below.
    let empty = temp("reach-all.empty.json");
    std::fs::write(
        &empty,
        r#"{"format":"sward-plan/1","instance":"reach-all","planner":"none","routes":[{"uav":0,"stops":[]}]}"#,
    )
    .expect("write");
    let o = sward(&["eval", &instance, &empty], None);
    assert!(o.status.success(), "{} {}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("100.00 % below the bound 12.00"),
        "{}",
        stdout(&o)
    );
}

/// `sward bound` proves by column generation by default, and says how it went; the
/// Lagrangian bound alone is never tighter; a bad method or time limit is one line.
#[test]
fn bound_proves_by_column_generation_by_default() {
    let instance = temp("tiny-top-bound.json");
    let o = sward(
        &["import-top", &data("tiny.top.txt"), "-o", &instance],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = sward(&["bound", &instance, "--json"], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let cg: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert!(
        cg["column_generation"]["iterations"].as_u64() >= Some(1),
        "{cg}"
    );
    // A number is a number or absent, never null (a bound the column generation did not
    // prove is left out).
    assert!(!stdout(&o).contains("null"), "{}", stdout(&o));
    let o = sward(
        &["bound", &instance, "--method", "lagrangian", "--json"],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let lagrangian: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(lagrangian["method"], "lagrangian-lp");
    assert!(lagrangian["column_generation"].is_null());
    let (cg_bound, lagrangian_bound) = (
        cg["bound"].as_f64().expect("bound"),
        lagrangian["bound"].as_f64().expect("bound"),
    );
    assert!(cg_bound <= lagrangian_bound, "{cg} against {lagrangian}");
    let o = sward(&["bound", &instance], None);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("sward: column generation: "),
        "{}",
        stderr(&o)
    );
    for (bad, needle) in [
        (
            vec!["bound", instance.as_str(), "--method", "simplex"],
            "simplex",
        ),
        (
            vec!["bound", instance.as_str(), "--time-limit", "-1"],
            "--time-limit",
        ),
    ] {
        let o = sward(&bad, None);
        assert_refused(&o, needle);
        assert!(stdout(&o).is_empty(), "{bad:?} wrote {}", stdout(&o));
    }
}

/// `generate` writes no instance that `solve` would refuse: a landing site 1e308 m away
/// is a one-line error, and nothing is written.
#[test]
fn generate_refuses_flags_that_make_a_bad_instance() {
    let out = temp("far-landing.sward.json");
    let _ = std::fs::remove_file(&out);
    let o = sward(
        &[
            "generate",
            "--scenario",
            "U4-R60",
            "--landing",
            "1e308,0",
            "-o",
            &out,
        ],
        None,
    );
    assert_refused(&o, "the instance these flags make is refused");
    assert!(!std::path::Path::new(&out).exists());
}

/// The terminal report of a plan with many violations lists the first 20 and counts the
/// rest (a million bad stops printed 68 MB); `--json` still lists every one.
#[test]
fn eval_lists_the_first_violations_and_counts_the_rest() {
    let stops: Vec<serde_json::Value> = (0..35)
        .map(|k| serde_json::json!({"region": format!("nowhere-{k}"), "circles": 1}))
        .collect();
    let plan = serde_json::json!({"format": "sward-plan/1", "instance": "small", "planner": "hand",
                                  "routes": [{"uav": 0, "stops": stops}, {"uav": 1, "stops": []}]});
    let path = temp("many-violations.plan.json");
    std::fs::write(&path, plan.to_string()).expect("write");
    let o = sward(&["eval", &data("small.sward.json"), &path], None);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let text = stdout(&o);
    let listed = text
        .lines()
        .filter(|l| l.starts_with("violation: "))
        .count();
    assert_eq!(listed, 20, "{text}");
    let total = sward(&["eval", &data("small.sward.json"), &path, "--json"], None);
    let e: serde_json::Value = serde_json::from_str(&stdout(&total)).expect("eval JSON");
    let all = e["violations"].as_array().expect("violations").len();
    assert!(all >= 35, "{all}");
    assert!(
        text.contains(&format!(
            "and {} more violations (--json lists every one)",
            all - 20
        )),
        "{text}"
    );
}

/// A field of more regions than the column generation takes (its distance table grows
/// with their square: 80 GB at 100,000) keeps its Lagrangian bound, says why, and still
/// ends within its time limit instead of running out of memory.
#[test]
fn bound_keeps_the_lagrangian_bound_beyond_the_column_generation_limit() {
    // Well over the limit, so that the regions out of reach (if any) do not matter.
    let regions = sward_core::bound::cg::MAX_REGIONS + 3_000;
    let instance = temp("too-large-for-cg.json");
    let o = sward(
        &[
            "generate",
            "--scenario",
            &format!("U4-R{regions}"),
            "-o",
            &instance,
        ],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = sward(&["bound", &instance, "--time-limit", "1", "--json"], None);
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    assert_eq!(report["method"], "lagrangian-lp", "{report}");
    assert_eq!(report["column_generation"]["too_large"], true, "{report}");
    let o = sward(&["bound", &instance, "--time-limit", "1"], None);
    assert!(
        stderr(&o).contains("column generation takes at most 5000 regions in reach"),
        "{}",
        stderr(&o)
    );
}

/// `sward airframes --json` lists every preset with its source, the published and the
/// modelled hover times (within docs/PHYSICS.md's 10 %), and the physics and fleet it sets.
#[test]
fn airframes_lists_the_presets_with_their_sources() {
    let o = sward_ok(&["airframes", "--json"]);
    let list: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("JSON");
    let list = list.as_array().expect("a list");
    assert!(list.len() >= 3);
    for a in list {
        let name = a["name"].as_str().expect("name");
        assert!(a["source"].as_str().is_some_and(|s| s.len() > 40), "{name}");
        for end in ["empty", "full"] {
            let published = a["published_hover_min"][end].as_f64().expect("published");
            let model = a["model_hover_min"][end].as_f64().expect("model");
            assert!((model - published).abs() <= 0.1 * published, "{name} {end}");
        }
        assert_eq!(a["physics"]["energy_model"], "physical");
        assert_eq!(a["fleet"]["airframe"], name);
        assert_eq!(a["fleet"]["reserve"], 0.25);
    }
    let text = stdout(&sward_ok(&["airframes"]));
    assert!(text.contains("dji-agras-t40") && text.contains("min published"));
}

/// `generate --airframe` makes a physical field whose plans keep the reserve, and an
/// unknown airframe is one line naming the presets.
#[test]
fn an_airframe_field_plans_within_its_reserve() {
    let field = temp("t30.json");
    let field = field.as_str();
    sward_ok(&[
        "generate",
        "--scenario",
        "U4-R60",
        "--workload",
        "20",
        "--seed",
        "2",
        "--airframe",
        "dji-agras-t30",
        "-o",
        field,
    ]);
    let plan = stdout(&sward_ok(&["solve", field, "--planner", "kc"]));
    let plan: serde_json::Value = serde_json::from_str(&plan).expect("plan");
    let instance: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(field).expect("field")).expect("JSON");
    let battery = instance["fleet"]["energy_j"].as_f64().expect("energy");
    let uavs = plan["metrics"]["uavs"].as_array().expect("uavs");
    assert!(uavs.iter().any(|u| u["circles"].as_u64() > Some(0)));
    for u in uavs {
        let used = u["energy_j"].as_f64().expect("energy");
        assert!(used <= 0.75 * battery * (1.0 + 1e-9), "{used} of {battery}");
    }
    let o = sward(
        &[
            "generate",
            "--scenario",
            "U4-R60",
            "--airframe",
            "dji-phantom",
        ],
        None,
    );
    assert_refused(&o, "unknown airframe");
}

/// A field file of `sward-import`'s test data.
fn field_file(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../import/tests/data")
        .join(name)
        .to_string_lossy()
        .into_owned()
}

/// `sward import` reads a projected Shapefile beside its .dbf and .prj (saying the CRS),
/// a KMZ, and GeoJSON under its old name `import-geojson`, with the degradation in an
/// attribute of another name; each gives the field's three regions and its no-fly zone,
/// and the instance plans.
#[test]
fn import_reads_shapefiles_kmz_and_geojson() {
    for (file, says) in [
        ("field-utm.shp", "reprojected from WGS_1984_UTM_Zone_50N"),
        ("field.kmz", "imported 3 regions"),
        ("field.geojson", "imported 3 regions"),
    ] {
        let command = if file.ends_with(".geojson") {
            "import-geojson"
        } else {
            "import"
        };
        let o = sward(
            &[
                command,
                &field_file(file),
                "--degradation-field",
                "degr_level",
            ],
            None,
        );
        assert_eq!(o.status.code(), Some(0), "{file}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{file}: {}", stderr(&o));
        let instance = sward_core::Instance::from_json(&stdout(&o))
            .expect("an instance")
            .instance;
        assert_eq!(instance.regions.len(), 3, "{file}");
        assert_eq!(instance.airspace.no_fly.len(), 1, "{file}");
        let plan = sward(&["solve", "-", "--planner", "greedy"], Some(&stdout(&o)));
        assert_eq!(plan.status.code(), Some(0), "{file}: {}", stderr(&plan));
    }
}

/// A Shapefile in metres without its .prj, and a KMZ without a KML, are refused in one
/// line that says what is missing.
#[test]
fn import_refuses_what_it_cannot_place() {
    let o = sward(&["import", &field_file("no-prj.shp")], None);
    assert_refused(
        &o,
        "has no .prj and its coordinates are not longitudes and latitudes",
    );
    let o = sward(&["import", &field_file("no-kml.kmz")], None);
    assert_refused(&o, "holds no .kml document");
}
