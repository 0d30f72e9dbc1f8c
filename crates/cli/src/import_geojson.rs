//! `sward import-geojson`: regions drawn in a GIS or on a web map (GeoJSON, WGS84) into a
//! `sward-instance/1` on a base instance, with what was skipped and why.

use std::path::Path;

use anyhow::{Context, Result};
use sward_core::model::{DEFAULT_FLEET, INSTANCE_FORMAT};
use sward_core::{Instance, Physics};

use crate::io::{read_instance, read_text, write_text};

#[derive(clap::Args, Debug)]
pub struct Args {
    file: String,
    /// The instance whose fleet, physics, name and origin the regions get [default:
    /// the page's empty field: 4 UAVs, docs/MODEL.md's physics].
    #[arg(long, value_name = "INSTANCE")]
    base: Option<String>,
    /// Instance name [default: the base's, or the file's stem].
    #[arg(long)]
    name: Option<String>,
    /// Fly a real airframe (`sward airframes`) over the imported field: its physics under
    /// the physical energy model, its battery, hopper and a 25 % reserve.
    #[arg(long, value_name = "NAME")]
    airframe: Option<String>,
    #[arg(short, long, default_value = "-")]
    output: String,
}

pub fn run(args: Args) -> Result<()> {
    let file = &args.file;
    let text = read_text(file)?;
    let mut base = match &args.base {
        Some(path) => read_instance(path)?,
        None => empty_field(file),
    };
    if let Some(name) = args.name {
        base.name = name;
    }
    if let Some(name) = &args.airframe {
        sward_core::airframe::airframe(name)
            .map_err(anyhow::Error::msg)?
            .apply(&mut base);
    }
    // The import checks the instance it makes.
    let imported = sward_core::geojson_import::import(&text, &base)
        .with_context(|| format!("GeoJSON {file}"))?;
    eprintln!("sward: {}", imported.report.summary());
    for note in &imported.report.notes {
        eprintln!("sward: {note}");
    }
    write_text(&args.output, &imported.instance.to_json())
}

/// The base of an import without `--base`: the page's empty field (its fleet, docs/MODEL.md's
/// physics, no origin), named after the file's stem.
fn empty_field(file: &str) -> Instance {
    let stem = Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .map(|s| s.trim_end_matches(".geojson").to_string())
        .filter(|s| !s.is_empty() && file != "-")
        .unwrap_or_else(|| "imported".to_string());
    Instance {
        airspace: Default::default(),
        format: INSTANCE_FORMAT.to_string(),
        name: stem,
        origin: None,
        landing: None,
        fleet: DEFAULT_FLEET,
        physics: Physics::default(),
        regions: Vec::new(),
    }
}
