//! `sward import` (also `sward import-geojson`): a field from the tools crews use (GeoJSON,
//! KML, KMZ, an ESRI Shapefile with its `.shx`, `.dbf` and `.prj` beside it, or a zip of
//! them: `sward-import`) into a `sward-instance/1` on a base instance, with what was
//! skipped and why.

use std::path::Path;

use anyhow::{Context, Result};
use sward_core::model::{DEFAULT_FLEET, INSTANCE_FORMAT};
use sward_core::{Instance, Physics};

use sward_import::{FieldImport, Mapping, Source};

use crate::io::{read_instance, read_text, write_text};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// A .geojson (or .json), .kml, .kmz, .shp (its .shx, .dbf and .prj beside it) or
    /// .zip of a Shapefile.
    file: String,
    /// The attribute that holds each region's degradation, where it is not called
    /// `degradation` (a Shapefile's ten characters, a survey's own name).
    #[arg(long, value_name = "NAME")]
    degradation_field: Option<String>,
    /// The attribute that says what a feature is (`region`, `no-fly`, `boundary`,
    /// `depot`, `landing`), where it is not called `kind`.
    #[arg(long, value_name = "NAME")]
    kind_field: Option<String>,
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
    let bytes = read_bytes(file)?;
    let companions = companions_of(file)?;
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
    let mapping = Mapping {
        degradation_field: args.degradation_field,
        kind_field: args.kind_field,
    };
    let sources: Vec<Source<'_>> = companions
        .iter()
        .map(|(name, bytes)| Source { name, bytes })
        .collect();
    // A file read from standard input is taken as GeoJSON.
    let name = if file == "-" {
        "stdin.geojson"
    } else {
        file.as_str()
    };
    // The import checks the instance it makes.
    let FieldImport { imported, notes } = sward_import::import(
        Source {
            name,
            bytes: &bytes,
        },
        &sources,
        &base,
        &mapping,
    )
    .map_err(|e| {
        // The reasons about the file's own parts name it already.
        let reason = e.to_string();
        if reason.contains(name) {
            anyhow::anyhow!(reason)
        } else {
            anyhow::anyhow!("{file}: {reason}")
        }
    })?;
    for note in &notes {
        eprintln!("sward: {note}");
    }
    eprintln!("sward: {}", imported.report.summary());
    for note in &imported.report.notes {
        eprintln!("sward: {note}");
    }
    write_text(&args.output, &imported.instance.to_json())
}

/// The bytes of `path`, or of standard input for `-`.
fn read_bytes(path: &str) -> Result<Vec<u8>> {
    if path == "-" {
        return Ok(read_text(path)?.into_bytes());
    }
    std::fs::read(path).with_context(|| format!("reading {path}"))
}

/// A Shapefile's companions beside it: the `.shx`, `.dbf` and `.prj` of its stem, in
/// either case; nothing for another format.
fn companions_of(file: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let path = Path::new(file);
    let is_shp = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("shp"));
    if !is_shp {
        return Ok(Vec::new());
    }
    let mut out = Vec::new();
    for ending in ["shx", "dbf", "prj"] {
        for candidate in [ending.to_string(), ending.to_ascii_uppercase()] {
            let sibling = path.with_extension(&candidate);
            if sibling.is_file() {
                let bytes = std::fs::read(&sibling)
                    .with_context(|| format!("reading {}", sibling.display()))?;
                out.push((sibling.to_string_lossy().into_owned(), bytes));
                break;
            }
        }
    }
    Ok(out)
}

/// The base of an import without `--base`: the page's empty field (its fleet, docs/MODEL.md's
/// physics, no origin), named after the file's stem.
fn empty_field(file: &str) -> Instance {
    let stem = Path::new(file)
        .file_stem()
        .and_then(|s| s.to_str())
        .map(|s| s.to_string())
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
