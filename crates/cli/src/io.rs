//! Reading and writing files or standard streams (`-`), and the human-readable report.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use sward_core::bound::Bound;
use sward_core::units;
use sward_core::{Evaluation, Instance};

/// Reads a whole file, or standard input for `-`.
pub fn read_text(path: &str) -> Result<String> {
    if path == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .context("reading standard input")?;
        Ok(text)
    } else {
        std::fs::read_to_string(path).with_context(|| format!("reading {path}"))
    }
}

/// Reads and checks an instance, noting physics fields filled from the defaults.
pub fn read_instance(path: &str) -> Result<Instance> {
    let text = read_text(path)?;
    let loaded = Instance::from_json(&text).with_context(|| format!("instance {path}"))?;
    if !loaded.defaulted_physics.is_empty() {
        eprintln!(
            "sward: note: instance {path} lacks physics fields {}; filled from docs/MODEL.md's defaults",
            loaded.defaulted_physics.join(", ")
        );
    }
    Ok(loaded.instance)
}

/// A plan's figures as people read them (docs/FIELD.md): the area in m² and ha, the seed in
/// kg and kg/ha, the battery in Wh and as a share, the longest mission in minutes.
pub fn for_people(instance: &Instance, e: &Evaluation) -> String {
    let m = &e.metrics;
    let used_j = m.total_energy_j;
    let flying = m.uavs.iter().filter(|u| u.stops > 0).count();
    let capacity_j = instance.fleet.energy_j * flying as f64;
    format!(
        "restored {}; seed {}; battery {} over {flying} flying UAVs; longest mission {}",
        units::area(m.area_m2),
        units::seed(m.seed_kg(), m.area_m2),
        units::battery(used_j, capacity_j),
        units::duration(m.longest_mission_s())
    )
}

/// Writes text (with a final newline) to a file, or standard output for `-`.
pub fn write_text(path: &str, text: &str) -> Result<()> {
    if path == "-" {
        let mut out = std::io::stdout().lock();
        out.write_all(text.as_bytes())?;
        if !text.ends_with('\n') {
            out.write_all(b"\n")?;
        }
        out.flush()?;
        Ok(())
    } else {
        let mut body = text.to_string();
        if !body.ends_with('\n') {
            body.push('\n');
        }
        write_atomically(Path::new(path), body.as_bytes())
            .with_context(|| format!("writing {path}"))
    }
}

/// Writes `bytes` to a temporary file beside `path`, then renames it over `path`: a write
/// that fails (a full disk, a file-size limit) leaves the old file as it was and no cut
/// one, and a reader never sees half a file. A symbolic link is written through, to the
/// file it names; a file replaced keeps its permissions; a read-only one is refused.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let path = &link_target(path)?;
    let existing = std::fs::metadata(path).ok();
    // A device or a pipe (`-o /dev/stdout`) is written as it is, never replaced.
    if existing.as_ref().is_some_and(|m| !m.is_file()) {
        return std::fs::write(path, bytes).map_err(Into::into);
    }
    if existing
        .as_ref()
        .is_some_and(|m| m.permissions().readonly())
    {
        bail!(
            "{} is read-only: it is left as it is (make it writable, or write elsewhere)",
            path.display()
        );
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    let temporary = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    let written = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        // The old file's permissions before any byte is written: a private file stays
        // private.
        if let Some(meta) = &existing {
            file.set_permissions(meta.permissions())?;
        }
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written.map_err(Into::into)
}

/// The file that `path` names, through any symbolic links (one that names a file not
/// made yet included); `path` itself where it is no link.
fn link_target(path: &Path) -> Result<PathBuf> {
    let mut path = path.to_path_buf();
    // As many hops as the kernel follows before it calls a loop a loop.
    for _ in 0..40 {
        let Ok(meta) = std::fs::symlink_metadata(&path) else {
            return Ok(path);
        };
        if !meta.file_type().is_symlink() {
            return Ok(path);
        }
        let target = std::fs::read_link(&path)
            .with_context(|| format!("reading the link {}", path.display()))?;
        path = match path.parent() {
            Some(dir) if target.is_relative() => dir.join(target),
            _ => target,
        };
    }
    bail!("{} is a loop of symbolic links", path.display())
}

/// Whether an error is a closed pipe on standard output (`sward ... | head`).
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// The terminal report of `sward eval`, with what the proven `bound` says of a feasible
/// plan.
pub fn describe(instance: &Instance, e: &Evaluation, bound: &Bound) -> String {
    let m = &e.metrics;
    let mut s = String::new();
    s.push_str(&format!(
        "instance {}: {} UAVs, {} regions, {} circles on offer\n",
        instance.name,
        instance.fleet.uavs,
        instance.regions.len(),
        m.circles_on_offer
    ));
    s.push_str(&format!(
        "{}\nobjective {:.4}  circles {}  area {:.1} m2  regions {}  length {:.1} m  efficiency {:.4}\n",
        if e.feasible { "feasible" } else { "INFEASIBLE" },
        m.objective,
        m.circles,
        m.area_m2,
        m.regions_served,
        m.length_m,
        m.energy_efficiency
    ));
    s.push_str(&format!("{}\n", for_people(instance, e)));
    if e.feasible {
        s.push_str(&format!("{}\n", bound.verdict(m.objective)));
    }
    s.push_str("uav  stops circles   energy_J      left_J   payload_kg  length_m  mission_s\n");
    for (u, um) in m.uavs.iter().enumerate() {
        s.push_str(&format!(
            "{u:>3} {:>6} {:>7} {:>10.4e} {:>11.4e} {:>12.3} {:>9.1} {:>10.1}\n",
            um.stops,
            um.circles,
            um.energy_j,
            um.energy_left_j,
            um.payload_kg,
            um.length_m,
            um.mission_s
        ));
    }
    for v in e.violations.iter().take(MOST_VIOLATIONS_SHOWN) {
        s.push_str(&format!("violation: {v}\n"));
    }
    if let Some(more) = e.violations.len().checked_sub(MOST_VIOLATIONS_SHOWN) {
        if more > 0 {
            s.push_str(&format!(
                "and {more} more violations (--json lists every one)\n"
            ));
        }
    }
    s
}

/// The violations the terminal report lists, at most: a plan of a million bad stops
/// reads in a screen, not in 68 MB.
pub const MOST_VIOLATIONS_SHOWN: usize = 20;
