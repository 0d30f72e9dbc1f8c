//! `sward-import`: fields from the tools crews already use (docs/AIRSPACE.md, "Field files
//! from other tools"): GeoJSON, KML and KMZ (Google Earth, the field apps of agricultural
//! drones), and ESRI Shapefiles (a `.shp` with its `.shx`, `.dbf` and `.prj`, or a `.zip`
//! of them) in whatever CRS the `.prj` names, read into a `sward-instance/1`.
//!
//! Every format becomes GeoJSON features in WGS84 first (`from_kml`, `from_shapefile`,
//! the reprojection in `crs`), with the attributes the user maps ([`Mapping`]) renamed, and
//! then goes through the core's one GeoJSON import (`sward_core::geojson_import`), so that
//! regions, no-fly zones, the boundary, the depot and the report of what was skipped are
//! the same whatever the file. Like the core it does no IO: files arrive as bytes.

mod crs;
mod error;
mod from_kml;
mod from_shapefile;

use std::io::Read;

use geojson::{Feature, FeatureCollection};
use serde_json::Value;
use sward_core::geojson_import::{self, Imported};
use sward_core::Instance;

pub use crate::error::ImportError;
use crate::error::{one_line, refuse};

/// One file as it arrived: its name (which says its format) and its bytes.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    pub name: &'a str,
    pub bytes: &'a [u8],
}

/// A field file's formats, by the ending of its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    GeoJson,
    Kml,
    Kmz,
    /// A `.shp`, with its companions beside it.
    Shapefile,
    /// A `.zip` holding a Shapefile and its companions.
    Zip,
}

impl Format {
    /// The format a file's name says, if any.
    pub fn of_name(name: &str) -> Option<Format> {
        let lower = name.to_ascii_lowercase();
        let ends = |suffix: &str| lower.ends_with(suffix);
        if ends(".geojson") || ends(".json") {
            Some(Format::GeoJson)
        } else if ends(".kml") {
            Some(Format::Kml)
        } else if ends(".kmz") {
            Some(Format::Kmz)
        } else if ends(".shp") {
            Some(Format::Shapefile)
        } else if ends(".zip") {
            Some(Format::Zip)
        } else {
            None
        }
    }
}

/// The endings of the files a field may come as, for messages and file pickers.
pub const ACCEPTED: &str = ".geojson, .json, .kml, .kmz, .shp (with its .shx, .dbf, .prj) or .zip";

/// Which attributes of the file are the region's degradation and the feature's kind, when
/// they go by other names (`--degradation-field`, `--kind-field`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Mapping {
    pub degradation_field: Option<String>,
    pub kind_field: Option<String>,
}

/// An imported field, and what the conversion said beside the core import's report (the
/// CRS it reprojected from, coordinates taken as WGS84).
#[derive(Debug, Clone)]
pub struct FieldImport {
    pub imported: Imported,
    pub notes: Vec<String>,
}

/// Imports `main` (with `companions`: a Shapefile's `.shx`, `.dbf` and `.prj`) into a copy
/// of `base`, its regions, zones and boundary replaced by the file's, `mapping`'s
/// attributes renamed first.
pub fn import(
    main: Source<'_>,
    companions: &[Source<'_>],
    base: &Instance,
    mapping: &Mapping,
) -> Result<FieldImport, ImportError> {
    let format = Format::of_name(main.name).ok_or_else(|| {
        ImportError::File(format!(
            "{} is not a field file Sward reads: {ACCEPTED}",
            main.name
        ))
    })?;
    let mut notes = Vec::new();
    let features = match format {
        Format::GeoJson => {
            // Renamed in place, so that what a Sward export records (its origin) stays.
            let text = mapped_geojson(utf8(main)?, mapping)?;
            let imported = geojson_import::import(&text, base)?;
            return Ok(FieldImport { imported, notes });
        }
        Format::Kml => from_kml::features(utf8(main)?)?,
        Format::Kmz => from_kml::features(&kmz_document(main)?)?,
        Format::Shapefile => {
            let stem = stem_of(main.name);
            let find = |ending: &str| {
                companions
                    .iter()
                    .find(|c| {
                        stem_of(c.name).eq_ignore_ascii_case(stem)
                            && c.name.to_ascii_lowercase().ends_with(ending)
                    })
                    .map(|c| c.bytes.to_vec())
            };
            let files = from_shapefile::Files {
                shp: main.bytes.to_vec(),
                dbf: find(".dbf"),
                prj: find(".prj"),
            };
            from_shapefile::features(&files, &mut notes)?
        }
        Format::Zip => from_shapefile::features(&zipped_shapefile(main)?, &mut notes)?,
    };
    let features: Vec<Feature> = features.into_iter().map(|f| mapped(f, mapping)).collect();
    let text = FeatureCollection::from_iter(features).to_string();
    let imported = geojson_import::import(&text, base)?;
    Ok(FieldImport { imported, notes })
}

fn utf8<'a>(source: Source<'a>) -> Result<&'a str, ImportError> {
    std::str::from_utf8(source.bytes)
        .or_else(|_| refuse(format!("{} is not UTF-8 text", source.name)))
}

/// A file name without its directory and its last ending.
fn stem_of(name: &str) -> &str {
    let base = name.rsplit(['/', '\\']).next().unwrap_or(name);
    base.rsplit_once('.').map_or(base, |(stem, _)| stem)
}

/// A GeoJSON document with `mapping`'s attributes renamed in each feature (the document
/// as it is without a mapping; the core's import judges it either way).
fn mapped_geojson(text: &str, mapping: &Mapping) -> Result<String, ImportError> {
    if mapping == &Mapping::default() {
        return Ok(text.to_string());
    }
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Ok(mut value) = serde_json::from_str::<Value>(body) else {
        return Ok(text.to_string());
    };
    let mut rename = |feature: &mut Value| {
        if let Some(Value::Object(properties)) = feature.get_mut("properties") {
            rename_attributes(properties, mapping);
        }
    };
    match value.get_mut("features") {
        Some(Value::Array(features)) => features.iter_mut().for_each(&mut rename),
        _ => rename(&mut value),
    }
    Ok(value.to_string())
}

/// `mapping`'s attributes under the core's names, and numbers written as text made
/// numbers.
fn rename_attributes(properties: &mut serde_json::Map<String, Value>, mapping: &Mapping) {
    for (from, to) in [
        (&mapping.degradation_field, "degradation"),
        (&mapping.kind_field, "kind"),
    ] {
        if let Some(name) = from {
            if let Some(value) = properties.remove(name) {
                properties.insert(to.to_string(), value);
            }
        }
    }
    for key in NUMERIC {
        if let Some(Value::String(text)) = properties.get(key) {
            if let Some(number) = text
                .trim()
                .parse::<f64>()
                .ok()
                .and_then(serde_json::Number::from_f64)
            {
                properties.insert(key.to_string(), Value::Number(number));
            }
        }
    }
}

/// The attributes that are numbers in the core's import, read from text where a format
/// keeps every attribute as text (KML's `Data`, a `.dbf`'s character fields).
const NUMERIC: [&str; 5] = ["degradation", "circles", "priority", "margin_m", "weight"];

/// `feature` with [`rename_attributes`] applied.
fn mapped(mut feature: Feature, mapping: &Mapping) -> Feature {
    if let Some(properties) = feature.properties.as_mut() {
        rename_attributes(properties, mapping);
    }
    feature
}

/// The archive's entries, each name with its bytes, or why it cannot be read.
fn unzipped(source: Source<'_>) -> Result<Vec<(String, Vec<u8>)>, ImportError> {
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(source.bytes)).or_else(|e| {
        refuse(format!(
            "{} is not a zip archive ({})",
            source.name,
            one_line(&e.to_string())
        ))
    })?;
    let mut out = Vec::new();
    for k in 0..archive.len() {
        let mut entry = archive.by_index(k).or_else(|e| {
            refuse(format!(
                "{}: an entry cannot be read ({})",
                source.name,
                one_line(&e.to_string())
            ))
        })?;
        if entry.is_dir() {
            continue;
        }
        let name = entry.name().to_string();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).or_else(|e| {
            refuse(format!(
                "{}: {name} cannot be read ({})",
                source.name,
                one_line(&e.to_string())
            ))
        })?;
        out.push((name, bytes));
    }
    Ok(out)
}

/// The KML document a KMZ holds: its `doc.kml`, else its first `.kml`.
fn kmz_document(source: Source<'_>) -> Result<String, ImportError> {
    let entries = unzipped(source)?;
    let kml = entries
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case("doc.kml"))
        .or_else(|| {
            entries
                .iter()
                .find(|(name, _)| name.to_ascii_lowercase().ends_with(".kml"))
        });
    match kml {
        Some((name, bytes)) => String::from_utf8(bytes.clone())
            .or_else(|_| refuse(format!("{}: {name} is not UTF-8 text", source.name))),
        None => refuse(format!(
            "{} holds no .kml document: a KMZ is a zip of one",
            source.name
        )),
    }
}

/// The Shapefile a zip holds: its first `.shp` and the `.dbf` and `.prj` of that name.
fn zipped_shapefile(source: Source<'_>) -> Result<from_shapefile::Files, ImportError> {
    let entries = unzipped(source)?;
    let Some((shp_name, shp)) = entries
        .iter()
        .find(|(name, _)| name.to_ascii_lowercase().ends_with(".shp"))
    else {
        return refuse(format!("{} holds no .shp file", source.name));
    };
    let stem = stem_of(shp_name).to_string();
    let find = |ending: &str| {
        entries
            .iter()
            .find(|(name, _)| {
                stem_of(name).eq_ignore_ascii_case(&stem)
                    && name.to_ascii_lowercase().ends_with(ending)
            })
            .map(|(_, bytes)| bytes.clone())
    };
    Ok(from_shapefile::Files {
        shp: shp.clone(),
        dbf: find(".dbf"),
        prj: find(".prj"),
    })
}
