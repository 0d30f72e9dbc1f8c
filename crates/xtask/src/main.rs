//! `cargo xtask`: the two entry points of the README. `serve` builds the workbench and
//! serves it on http://127.0.0.1:8080; `test` runs every test. Both first install what is
//! missing: the wasm32 target, Trunk, wasm-bindgen-cli at Cargo.lock's version, and (for
//! tests) Debian's Chromium, ChromeDriver and GDAL, and PyPI's `onnx` and `pymavlink`
//! (`install.rs`).

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]

mod cycles;
mod fuzz;
mod install;
mod pins;
mod process;
mod standalone;
mod state_layer;

use std::path::PathBuf;
use std::process::Command;
use std::time::Instant;

use anyhow::{bail, Context, Result};

use process::{cargo, root, run, Beside};

const USAGE: &str = "usage: cargo xtask <serve | test | build | install | fuzz | cycles>
  serve    install what is missing, build and serve the workbench on http://127.0.0.1:8080
  test     install what is missing, then run every test (native, wasm32 in headless
           Chromium, and the end-to-end browser test)
  build    install what is missing and build the site into dist/
  install  only install what is missing
  fuzz     [--seconds N] [TARGET ...]  build the core's libFuzzer targets (instance, plan,
           geojson, top) and run each N seconds (60 unless told)
  cycles   list the import circles between the files of each crate (and fail on one)
  invariants  the checks that run before anything compiles (formatting, a repository
           standing alone, no import circles, the page's state layer, the wasm32 graphs)";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("serve") => serve(),
        Some("test") => test(),
        Some("build") => install::tools(false).and_then(|()| build_site(false)),
        Some("install") => install::tools(true),
        Some("fuzz") => fuzz::main(&args[1..]),
        Some("cycles") => cycles::main(),
        Some("invariants") => invariants(),
        _ => {
            eprintln!("{USAGE}");
            std::process::exit(2);
        }
    };
    if let Err(e) = result {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

/// Builds the site into `dist/`; `linted`, with clippy linting the page and the worker as
/// they compile (as `cargo xtask test` does, so that they reuse its browser tests' build).
fn build_site(linted: bool) -> Result<()> {
    let mut trunk = Command::new(install::cargo_bin("trunk"));
    if linted {
        lint(&mut trunk)?;
    }
    run(trunk.args(["build", "--release"]))
}

fn serve() -> Result<()> {
    install::tools(false)?;
    eprintln!("xtask: serving the workbench on http://127.0.0.1:8080 (Ctrl+C stops)");
    run(Command::new(install::cargo_bin("trunk")).args(["serve", "--release"]))
}

/// The cargo profile of every wasm32 build: the site's (index.html names it for Trunk's
/// release builds) and the browser tests', so that the tests compile tract, Leptos and the
/// rest once and the site build reuses them.
pub const WASM_PROFILE: &str = "wasm-release";

/// Runs wasm-bindgen tests in headless Chromium: those of `targets` (e.g. `--test wasm`,
/// or `--lib` for a library's own test modules) of the `packages` (`-p NAME` each).
fn wasm_test(packages: &[&str], targets: &[&str], timeout_s: &str) -> Result<()> {
    let mut args = vec!["test", "--profile", WASM_PROFILE];
    for package in packages {
        args.extend(["-p", package]);
    }
    args.extend(["--target", "wasm32-unknown-unknown"]);
    args.extend(targets);
    run(linted_cargo()?
        .args(args)
        .env(
            "CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER",
            install::cargo_bin("wasm-bindgen-test-runner"),
        )
        .env("CHROMEDRIVER", install::CHROMEDRIVER)
        .env("WASM_BINDGEN_TEST_TIMEOUT", timeout_s))
}

/// The architecture invariants that tools can check before anything compiles: every file
/// formatted by rustfmt; no tracked file naming a folder beside the checkout
/// (`standalone.rs`); no import circle between the files of a crate (`cycles.rs`); no
/// state module of the page naming a component (`state_layer.rs`); and a page that links
/// no tract and resolves the dependencies it shares with the worker alike (`pins.rs`). Clippy runs inside the builds of the later steps ([`lint`]).
fn invariants() -> Result<()> {
    run(cargo().args(["fmt", "--all", "--check"]))?;
    // The fuzz targets are a workspace of their own, so `--all` does not reach them.
    run(cargo()
        .args(["fmt", "--check", "--manifest-path"])
        .arg(root().join("crates/core/fuzz/Cargo.toml")))?;
    standalone::check()?;
    cycles::main()?;
    state_layer::check()?;
    pins::check()?;
    eprintln!(
        "xtask: invariants hold: formatted, no tracked file names a folder beside the \
         checkout, no import circles, a state layer apart, and the wasm32 graphs as \
         pinned (clippy lints every target in the builds of the later steps)"
    );
    Ok(())
}

/// The targets of the native stage's `cargo test`: every crate but the page, every
/// target. The page's tests run in headless Chromium instead (`wasm_test`), in the
/// wasm32 build that the site reuses: a native build of Leptos and web-sys for them
/// cost the clean CI run about a minute.
/// The wasm32 feature pins (web/pins) are left out too: on the host they would turn on
/// Leptos's proc-macro2 features in the native build.
const NATIVE_TESTS: &[&str] = &[
    "--workspace",
    "--exclude",
    "sward-web",
    "--exclude",
    "sward-wasm-pins",
    "--all-targets",
];

/// Makes `cmd` (cargo, or Trunk, which runs cargo) compile with clippy linting every
/// target of every workspace crate as it compiles it (`-D warnings`: the workspace's
/// lints, functions of at most 150 lines, the core's disallowed clocks, threads, IO and
/// hash maps, the page's disallowed sums). `cargo clippy` is this same driver in check
/// mode; a check build of every dependency (burn, tract, Leptos) that nothing else
/// reuses cost CI about six minutes, so the lints ride on the test and site builds
/// instead: the native build lints the native crates, the browser tests' build the page
/// (and the core and the worker on wasm32), and the site build the page's and the
/// worker's programs. Every cargo run of `cargo xtask test` is linted, so the members
/// are compiled once per target.
fn lint(cmd: &mut Command) -> Result<&mut Command> {
    let out = Command::new("rustc")
        .args(["--print", "sysroot"])
        .output()
        .context("asking rustc for its sysroot")?;
    let sysroot = String::from_utf8_lossy(&out.stdout).trim().to_string();
    let driver = PathBuf::from(sysroot).join("bin").join("clippy-driver");
    if !driver.is_file() {
        bail!(
            "clippy-driver is not at {}: install clippy (rustup component add clippy)",
            driver.display()
        );
    }
    Ok(cmd.env("RUSTC_WORKSPACE_WRAPPER", driver).env(
        "CLIPPY_ARGS",
        "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__",
    ))
}

/// Cargo with clippy's lints ([`lint`]).
fn linted_cargo() -> Result<Command> {
    let mut cmd = cargo();
    lint(&mut cmd)?;
    Ok(cmd)
}

/// The path of the test binary `name` as the native stage built it, asked of cargo with
/// that stage's own arguments, so nothing is compiled again (a build of that one target
/// alone would resolve it anew, and compile it again).
fn native_test_binary(name: &str) -> Result<PathBuf> {
    let out = linted_cargo()?
        .current_dir(root())
        .args(["test", "--no-run", "--message-format=json"])
        .args(NATIVE_TESTS)
        .stderr(std::process::Stdio::inherit())
        .output()
        .context("asking cargo for the test binaries")?;
    if !out.status.success() {
        bail!("cargo test --no-run failed ({})", out.status);
    }
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(message) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let target = &message["target"];
        let is_test = target["kind"]
            .as_array()
            .is_some_and(|kinds| kinds.iter().any(|k| k == "test"));
        if message["reason"] == "compiler-artifact" && target["name"] == name && is_test {
            if let Some(executable) = message["executable"].as_str() {
                return Ok(PathBuf::from(executable));
            }
        }
    }
    bail!("cargo built no test binary named {name}")
}

/// The end-to-end WebDriver test against the built site (`dist/`), run by its test
/// binary `binary` ([`native_test_binary`]).
fn end_to_end(binary: &std::path::Path) -> Result<()> {
    run(Command::new(binary)
        .args(["--ignored", "--nocapture", "--test-threads=1"])
        .env("SWARD_DIST", root().join("dist"))
        .env("CHROMEDRIVER", install::CHROMEDRIVER)
        .env("CHROMIUM", install::CHROMIUM))
}

/// The user and system CPU seconds of this process's children that have been waited
/// for (`/proc/self/stat`'s `cutime` and `cstime`), where Linux tells them.
fn children_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // The fields after the command name, which is in parentheses and may hold spaces.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    // cutime and cstime are fields 16 and 17 of the whole line, 14 and 15 after it.
    let ticks = fields.get(13)?.parse::<f64>().ok()? + fields.get(14)?.parse::<f64>().ok()?;
    // USER_HZ is 100 on every Linux this project runs on.
    Some(ticks / 100.0)
}

fn test() -> Result<()> {
    let start = Instant::now();
    install::tools(true)?;
    let mut steps: Vec<(&str, f64, Option<f64>)> = Vec::new();
    let mut step = |name: &'static str, f: &mut dyn FnMut() -> Result<()>| -> Result<()> {
        let t = Instant::now();
        let cpu = children_cpu_seconds();
        eprintln!("xtask: == {name}");
        f()?;
        let used = cpu.zip(children_cpu_seconds()).map(|(a, b)| b - a);
        steps.push((name, t.elapsed().as_secs_f64(), used));
        Ok(())
    };
    step(
        "invariants (formatting, a repository standing alone, no import circles, the page's dependencies)",
        &mut invariants,
    )?;
    // One cargo build for every native crate: both cores stay busy while the slow
    // crates compile.
    step(
        "native build of every crate but the page, every target, clippy linting as it builds",
        &mut || {
            run(linted_cargo()?
                .args(["test", "--no-run"])
                .args(NATIVE_TESTS))
        },
    )?;
    // Asked of cargo now, before the native tests hold the build's folder.
    let e2e_binary = native_test_binary("e2e_browser")?;
    // The native tests then run beside the browser tests' build (nothing is compiled
    // again: the same arguments). At the lowest priority they starved until the end and
    // then ran alone, longer than beside it; the build is slowed by about what they take.
    let mut native_tests = linted_cargo()?;
    native_tests.args(["test"]).args(NATIVE_TESTS);
    let native_tests = Beside::start(
        native_tests,
        "the native tests",
        root().join("target/xtask/native-tests.log"),
    )?;
    // Every wasm32 build uses the site's profile: tract's debug build runs the policy far
    // too slowly in the browser, and the site build below reuses these artifacts. First
    // the page's own tests in a real browser (its state: localStorage, undo, splitting,
    // imports; the plots' pixels), built as the page is (without tract); then the core's
    // plans against the native ones, resolved with the page (`-p sward-web`, whose
    // target filter matches nothing there) so that the core and its dependencies are the
    // page's, not compiled again under the core's own feature set. The learned models in
    // the browser are tested through the shipped worker itself, in the end-to-end test.
    step(
        "the page and the core on wasm32 in headless Chromium",
        &mut || {
            wasm_test(&["sward-web"], &["--lib"], "120")?;
            wasm_test(&["sward-core", "sward-web"], &["--test", "wasm"], "120")
        },
    )?;
    // The fuzz targets build at the lowest priority beside the site build, on the core
    // its single-threaded LTO links leave idle.
    let fuzz_build = fuzz::build_beside()?;
    step(
        "site build (trunk), the fuzz targets' build beside it",
        &mut || build_site(true),
    )?;
    // The end-to-end test mostly waits on the browser, so the fuzz targets run beside
    // it at the lowest priority. It runs the test binary that the native build built.
    let mut fuzz_build = Some(fuzz_build);
    step(
        "end-to-end browser test, the core's readers fuzzed beside it (libFuzzer)",
        &mut || {
            let build = fuzz_build.take().context("the fuzz build runs once")?;
            let targets: Vec<_> = fuzz::TARGETS.iter().collect();
            let (fuzzed, e2e) = std::thread::scope(|scope| {
                let fuzzing = scope.spawn(|| {
                    build.finish()?;
                    fuzz::run_targets(&targets, fuzz::CI_SECONDS, true)
                });
                let e2e = end_to_end(&e2e_binary);
                let fuzzed = fuzzing
                    .join()
                    .unwrap_or_else(|_| Err(anyhow::anyhow!("the fuzzing thread panicked")));
                (fuzzed, e2e)
            });
            e2e.and(fuzzed)
        },
    )?;
    let waited = Instant::now();
    let (native_s, log) = native_tests.finish()?;
    // What cargo would have printed of them: each binary and its count.
    for line in log
        .iter()
        .map(|line| line.trim())
        .filter(|line| line.starts_with("Running ") || line.starts_with("test result:"))
    {
        eprintln!("xtask:   {line}");
    }
    steps.push((
        "the native tests' end, waited for after the end-to-end test",
        waited.elapsed().as_secs_f64(),
        None,
    ));
    steps.insert(
        2,
        (
            "native tests, beside the steps after the native build",
            native_s,
            None,
        ),
    );
    // CPU time beside wall time: how busy the cores were (2.0 x wall is both, all along).
    for (name, secs, cpu) in &steps {
        let cpu = cpu.map_or_else(String::new, |c| format!(" (cpu {c:.0} s)"));
        eprintln!("xtask: {secs:>7.1} s{cpu}  {name}");
    }
    eprintln!(
        "xtask: every test passed in {:.1} s",
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
