//! `sward export`'s files on disk, and `sward import-geojson`'s base instance: what the
//! core's export formats write goes to standard output, a file or a directory, and nothing
//! is written where the output cannot take it all.

use std::path::Path;

use anyhow::{bail, Context, Result};
use sward_core::export::{ExportFile, Flight, FormatInfo};
use sward_core::model::{DEFAULT_FLEET, INSTANCE_FORMAT};
use sward_core::{Instance, Physics};

use crate::io::write_text;

/// Writes `files` of `format` to `output`: standard output (`-`) or a file for a one-file
/// format, a directory (made if missing) for a per-UAV one, or into an existing
/// directory under their own names. Says on standard error what went where, and which
/// UAVs have no mission.
pub fn write_files(
    format: &FormatInfo,
    flight: &Flight<'_>,
    files: &[ExportFile],
    output: &str,
) -> Result<()> {
    let idle: Vec<String> = flight
        .routes
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_empty())
        .map(|(u, _)| u.to_string())
        .collect();
    if files.is_empty() {
        bail!(
            "no UAV flies in this plan (every route is empty): there is no {} file to write",
            format.name
        );
    }
    let into_directory = format.per_uav || Path::new(output).is_dir();
    if !into_directory {
        let [file] = files else {
            bail!(
                "{} wrote {} files: give a directory with -o DIR",
                format.name,
                files.len()
            );
        };
        return write_text(output, &file.text);
    }
    if output == "-" {
        bail!(
            "{} writes one file per flying UAV: give a directory with -o DIR",
            format.name
        );
    }
    let dir = Path::new(output);
    if dir.exists() && !dir.is_dir() {
        bail!(
            "{output} is a file, not a directory for the {} files",
            format.name
        );
    }
    std::fs::create_dir_all(dir).with_context(|| format!("making the directory {output}"))?;
    for file in files {
        let path = dir.join(&file.name);
        write_text(&path.to_string_lossy(), &file.text)?;
    }
    let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
    eprintln!(
        "sward: wrote {} {} file{} to {output}: {}",
        files.len(),
        format.name,
        if files.len() == 1 { "" } else { "s" },
        names.join(", ")
    );
    if format.per_uav && !idle.is_empty() {
        eprintln!("sward: no mission for UAV {} (no stops)", idle.join(", "));
    }
    Ok(())
}

/// The base of an import without `--base`: the page's empty field (its fleet, docs/MODEL.md's
/// physics, no origin), named after the file's stem.
pub fn empty_field(file: &str) -> Instance {
    let stem = Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .map(|s| s.trim_end_matches(".geojson").to_string())
        .filter(|s| !s.is_empty() && file != "-")
        .unwrap_or_else(|| "imported".to_string());
    Instance {
        format: INSTANCE_FORMAT.to_string(),
        name: stem,
        origin: None,
        landing: None,
        fleet: DEFAULT_FLEET,
        physics: Physics::default(),
        regions: Vec::new(),
    }
}
