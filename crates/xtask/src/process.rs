//! Commands run from the workspace root, for every step of `cargo xtask` (a module of its
//! own, below the steps that use it, so that they need not import from `main.rs`), and
//! commands running beside them.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitStatus};
use std::thread::JoinHandle;
use std::time::Instant;

use anyhow::{bail, Context, Result};

/// The workspace root (the folder above `crates/xtask`).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// Runs a command in the workspace root, failing on a non-zero exit.
pub fn run(cmd: &mut Command) -> Result<()> {
    cmd.current_dir(root());
    eprintln!("xtask: $ {}", describe(cmd));
    let status = cmd
        .status()
        .with_context(|| format!("starting {}", describe(cmd)))?;
    if !status.success() {
        bail!("{} failed ({status})", describe(cmd));
    }
    Ok(())
}

fn describe(cmd: &Command) -> String {
    std::iter::once(cmd.get_program())
        .chain(cmd.get_args())
        .map(|s| s.to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Cargo itself: the one running `cargo xtask`, where it says so.
pub fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string()))
}

/// `cmd` run through `nice -n 19` where `background`: it then takes only the cores that
/// other work leaves idle. Its arguments, environment and folder are `cmd`'s.
pub fn at_priority(cmd: &Command, background: bool) -> Command {
    let mut out = if background {
        let mut nice = Command::new("nice");
        nice.args(["-n", "19"]).arg(cmd.get_program());
        nice
    } else {
        Command::new(cmd.get_program())
    };
    out.args(cmd.get_args());
    for (key, value) in cmd.get_envs() {
        match value {
            Some(value) => out.env(key, value),
            None => out.env_remove(key),
        };
    }
    if let Some(dir) = cmd.get_current_dir() {
        out.current_dir(dir);
    }
    out
}

/// A command running beside the steps of `cargo xtask test`, its output in a log file;
/// a thread waits for it, so that the time it took is known whenever it is asked.
pub struct Beside {
    what: &'static str,
    log: PathBuf,
    pid: u32,
    started: Instant,
    waiter: Option<JoinHandle<std::io::Result<(ExitStatus, Instant)>>>,
}

impl Beside {
    /// Starts `cmd` (in the workspace root unless it names a folder), `what` naming it in
    /// messages, its stdout and stderr into `log`.
    pub fn start(mut cmd: Command, what: &'static str, log: PathBuf) -> Result<Beside> {
        if let Some(folder) = log.parent() {
            std::fs::create_dir_all(folder)
                .with_context(|| format!("creating {}", folder.display()))?;
        }
        let file = File::create(&log).with_context(|| format!("creating {}", log.display()))?;
        if cmd.get_current_dir().is_none() {
            cmd.current_dir(root());
        }
        eprintln!(
            "xtask: $ {} (beside the next steps, into {})",
            describe(&cmd),
            log.display()
        );
        let mut child = cmd
            .stdout(file.try_clone()?)
            .stderr(file)
            .spawn()
            .with_context(|| format!("starting {what}"))?;
        let pid = child.id();
        let waiter = std::thread::spawn(move || {
            let status = child.wait()?;
            Ok((status, Instant::now()))
        });
        Ok(Beside {
            what,
            log,
            pid,
            started: Instant::now(),
            waiter: Some(waiter),
        })
    }

    fn log_lines(&self) -> Vec<String> {
        std::fs::read_to_string(&self.log)
            .map(|text| text.lines().map(str::to_string).collect())
            .unwrap_or_default()
    }

    /// Waits for the command and returns the seconds it ran and the lines of its log; a
    /// failure shows the end of the log.
    pub fn finish(mut self) -> Result<(f64, Vec<String>)> {
        let waiter = self.waiter.take().context("waited for twice")?;
        let (status, ended) = waiter
            .join()
            .map_err(|_| anyhow::anyhow!("the thread waiting for {} panicked", self.what))?
            .with_context(|| format!("waiting for {}", self.what))?;
        if !status.success() {
            let lines = self.log_lines();
            for line in &lines[lines.len().saturating_sub(80)..] {
                eprintln!("  {line}");
            }
            bail!(
                "{} failed ({status}); its whole output is in {}",
                self.what,
                self.log.display()
            );
        }
        Ok((
            ended.duration_since(self.started).as_secs_f64(),
            self.log_lines(),
        ))
    }
}

impl Drop for Beside {
    /// A command left behind (a step before the one that waits for it failed) is stopped.
    fn drop(&mut self) {
        if let Some(waiter) = self.waiter.take() {
            let _ = Command::new("kill").arg(self.pid.to_string()).status();
            let _ = waiter.join();
        }
    }
}
