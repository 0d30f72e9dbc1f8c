//! Installs what the build and the tests need when it is missing, from the registries
//! this machine reaches: rustup's wasm32 target, clippy and rustfmt, Trunk 0.21.14 (`--locked`: later
//! versions need a newer rustc), wasm-bindgen-cli at exactly Cargo.lock's wasm-bindgen
//! version (Trunk and the test runner refuse any other), Debian's Chromium, ChromeDriver,
//! a C++ compiler (libFuzzer), GDAL's command-line tools (`gdal-bin`: `ogrinfo` reads the
//! KML export) and Python with pip, and PyPI's `onnx` (its checker tests the exported
//! policy files), `pymavlink` (it loads the exported missions) and `mavsdk` (it imports the
//! QGroundControl plans).

use std::path::PathBuf;
use std::process::{Command, Stdio};

use anyhow::{bail, Context, Result};

use crate::process::{root, run};

pub const TRUNK_VERSION: &str = "0.21.14";
pub const CHROMIUM: &str = "/usr/bin/chromium";
pub const CHROMEDRIVER: &str = "/usr/bin/chromedriver";

/// Path of a tool installed by `cargo install`.
pub fn cargo_bin(name: &str) -> PathBuf {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".cargo")))
        .unwrap_or_else(|| PathBuf::from(".cargo"));
    home.join("bin").join(name)
}

/// The first line a command prints for `--version`, if it runs.
fn version_of(program: &std::path::Path) -> Option<String> {
    let out = Command::new(program)
        .arg("--version")
        .stderr(Stdio::null())
        .output()
        .ok()?;
    out.status.success().then(|| {
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .next()
            .unwrap_or("")
            .to_string()
    })
}

/// The wasm-bindgen version Cargo.lock pins.
pub fn locked_wasm_bindgen() -> Result<String> {
    let lock = std::fs::read_to_string(root().join("Cargo.lock")).context("reading Cargo.lock")?;
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "name = \"wasm-bindgen\"" {
            if let Some(v) = lines
                .next()
                .and_then(|l| l.trim().strip_prefix("version = "))
            {
                return Ok(v.trim_matches('"').to_string());
            }
        }
    }
    bail!("Cargo.lock has no wasm-bindgen package")
}

/// PyPI packages the tests run, each with the module that shows it is there. Each is held
/// to the major version the tests were written against (onnx 1.23, pymavlink 2.4.50 and
/// mavsdk 4.1.0 here), so that a new major version's changed calls cannot fail a fresh
/// machine's run.
const PYTHON_PACKAGES: [(&str, &str); 3] = [
    ("onnx>=1.16,<2", "onnx"),
    ("pymavlink>=2.4.40,<3", "pymavlink.mavwp"),
    ("mavsdk>=4.1,<5", "mavsdk.plugins.mission_raw"),
];

/// Installs every tool that is missing; `browser` adds the test tools (Chromium and
/// ChromeDriver, GDAL, the Python packages).
pub fn tools(browser: bool) -> Result<()> {
    let targets = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .context("running rustup (the Rust toolchain is the one thing to install by hand)")?;
    if !String::from_utf8_lossy(&targets.stdout).contains("wasm32-unknown-unknown") {
        run(Command::new("rustup").args(["target", "add", "wasm32-unknown-unknown"]))?;
    }
    // `cargo xtask test` runs rustfmt (invariants) and clippy-driver (native stage), which a
    // minimal rustup profile leaves out.
    for component in ["clippy", "fmt"] {
        let present = Command::new("cargo")
            .args([component, "--version"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if !present {
            let name = if component == "fmt" {
                "rustfmt"
            } else {
                component
            };
            run(Command::new("rustup").args(["component", "add", name]))?;
        }
    }
    let trunk = cargo_bin("trunk");
    if !version_of(&trunk).is_some_and(|v| v.contains(TRUNK_VERSION)) {
        run(Command::new("cargo").args([
            "install",
            "trunk",
            "--version",
            TRUNK_VERSION,
            "--locked",
        ]))?;
    }
    let wbg = locked_wasm_bindgen()?;
    let have = version_of(&cargo_bin("wasm-bindgen"));
    let runner_present = cargo_bin("wasm-bindgen-test-runner").exists();
    let matches = have
        .as_deref()
        .is_some_and(|v| v.split_whitespace().nth(1) == Some(wbg.as_str()));
    if !matches || !runner_present {
        // Without --locked: a locked dependency of this release is gone from the registry.
        run(Command::new("cargo").args([
            "install",
            "wasm-bindgen-cli",
            "--version",
            &wbg,
            "--force",
        ]))?;
    }
    // Debian packages: the browser and its driver for the browser tests, a C++ compiler
    // for libFuzzer (the fuzz stage builds it from source), and Python with pip for the
    // Python packages of the tests (`PYTHON_PACKAGES`).
    let mut packages = Vec::new();
    if browser
        && !(std::path::Path::new(CHROMIUM).exists() && std::path::Path::new(CHROMEDRIVER).exists())
    {
        packages.extend(["chromium", "chromium-driver"]);
    }
    if browser && version_of(std::path::Path::new("c++")).is_none() {
        packages.push("g++");
    }
    if browser && version_of(std::path::Path::new("ogrinfo")).is_none() {
        packages.push("gdal-bin");
    }
    if browser && !python_packages_present() && !python3_runs(&["-m", "pip", "--version"]) {
        packages.extend(["python3", "python3-pip"]);
    }
    if !packages.is_empty() {
        let sudo = !is_root();
        let apt = |args: &[&str]| {
            let mut cmd = if sudo {
                Command::new("sudo")
            } else {
                Command::new("apt-get")
            };
            if sudo {
                cmd.arg("apt-get");
            }
            cmd.args(args).env("DEBIAN_FRONTEND", "noninteractive");
            run(&mut cmd)
        };
        apt(&["update", "-qq"])?;
        let mut install = vec!["install", "-y", "-qq"];
        install.extend(&packages);
        apt(&install)?;
    }
    if browser {
        python_packages()?;
    }
    Ok(())
}

/// Whether `python3 ARGS` runs and succeeds (`-m pip --version`: Debian's `python3`
/// comes without pip).
fn python3_runs(args: &[&str]) -> bool {
    Command::new("python3")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Whether every package of [`PYTHON_PACKAGES`] imports.
fn python_packages_present() -> bool {
    PYTHON_PACKAGES
        .iter()
        .all(|(_, module)| python3_runs(&["-c", &format!("import {module}")]))
}

/// The PyPI packages the tests run (they fail without them), into the `python3` that
/// Debian's packages above provide.
fn python_packages() -> Result<()> {
    for (package, module) in PYTHON_PACKAGES {
        if python3_runs(&["-c", &format!("import {module}")]) {
            continue;
        }
        let pip = |extra: &[&str]| {
            run(Command::new("python3")
                .args(["-m", "pip", "install", "--quiet"])
                .args(extra)
                .arg(package))
        };
        // A distribution's own Python refuses plain installs (PEP 668): then into the
        // user's site-packages, which the tests' `python3` also reads.
        pip(&[]).or_else(|_| pip(&["--user", "--break-system-packages"]))?;
    }
    Ok(())
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false)
}
