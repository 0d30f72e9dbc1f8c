//! The page's "Download missions": every flying UAV's file of a flown export format
//! (`sward_core::export`, FIELD.md's missions), gathered into one zip, stored without
//! compression. The same files as `sward export --format F -o DIR` writes.

use std::io::Write;

use sward_core::export::{self, ExportOptions, Flight, FormatInfo, FORMATS};
use sward_core::GeoOrigin;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

use crate::state::planning::PlannedRun;

/// The media type of a zip archive.
pub const ZIP_MEDIA_TYPE: &str = "application/zip";

/// The formats "Download missions" offers: the flown ones, in the registry's order.
pub fn mission_formats() -> impl Iterator<Item = &'static FormatInfo> {
    FORMATS.iter().map(|f| f.info()).filter(|info| info.flown)
}

/// The format a fresh page offers first.
pub const DEFAULT_MISSION_FORMAT: &str = export::qgc::INFO.name;

/// A zip of missions, ready to download.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionsZip {
    pub file_name: String,
    pub bytes: Vec<u8>,
    /// The names of the files in it, one per flying UAV.
    pub files: Vec<String>,
}

impl MissionsZip {
    /// What the status line says once it is saved.
    pub fn saved_message(&self) -> String {
        format!(
            "Saved {} ({} mission file{}: {})",
            self.file_name,
            self.files.len(),
            if self.files.len() == 1 { "" } else { "s" },
            self.files.join(", ")
        )
    }
}

/// The missions of `run`'s plan in `format`, zipped: the depot placed at `origin` (the
/// document's) or the instance's own, FIELD.md's default altitudes and seeder settings.
pub fn missions_zip(
    run: Option<&PlannedRun>,
    origin: Option<GeoOrigin>,
    format: &str,
) -> Result<MissionsZip, String> {
    let run = run.ok_or("Plan first: there are no missions to download yet")?;
    let origin = origin.or(run.instance.origin).ok_or(
        "Missions fly on the Earth: enter the depot's longitude and latitude under Fleet, then download again",
    )?;
    let exporter = export::format(format).map_err(|e| format!("Cannot download missions: {e}"))?;
    let options = ExportOptions {
        origin: Some(origin),
        ..ExportOptions::default()
    };
    let flight = Flight::new(&run.instance, &run.plan, options)
        .map_err(|e| format!("Cannot download missions: {e}"))?;
    let files = exporter
        .export(&flight)
        .map_err(|e| format!("Cannot download missions: {e}"))?;
    if files.is_empty() {
        return Err("No UAV flies in this plan: there is no mission to download".to_string());
    }
    let mut zip = ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let stored = SimpleFileOptions::default().compression_method(CompressionMethod::Stored);
    let failed = |e: &dyn std::fmt::Display| format!("Cannot zip the missions: {e}");
    for file in &files {
        zip.start_file(file.name.as_str(), stored)
            .map_err(|e| failed(&e))?;
        zip.write_all(file.text.as_bytes())
            .map_err(|e| failed(&e))?;
    }
    let bytes = zip.finish().map_err(|e| failed(&e))?.into_inner();
    Ok(MissionsZip {
        file_name: format!("{}-{}-missions.zip", run.file_stem(), exporter.info().name),
        bytes,
        files: files.into_iter().map(|f| f.name).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::planning::plan_here;

    use crate::state::commands::demo_instance as demo;

    /// The zip holds one waypoint file per flying UAV, each as `sward export` writes it.
    #[test]
    fn the_zip_holds_a_mission_per_flying_uav() {
        let run = plan_here(&demo(), 3, "greedy", &|| 0.0).expect("plans");
        let zipped = missions_zip(Some(&run), None, "wpl").expect("zips");
        assert_eq!(zipped.files.len(), run.flying_uavs());
        assert!(
            zipped.file_name.ends_with("-greedy-wpl-missions.zip"),
            "{}",
            zipped.file_name
        );
        let mut archive =
            zip::ZipArchive::new(std::io::Cursor::new(zipped.bytes.clone())).expect("a zip");
        assert_eq!(archive.len(), zipped.files.len());
        let mut text = String::new();
        std::io::Read::read_to_string(&mut archive.by_index(0).expect("a file"), &mut text)
            .expect("text");
        assert!(text.starts_with("QGC WPL 110\n"), "{text}");
        assert!(zipped.saved_message().starts_with("Saved "));
        assert_eq!(
            mission_formats().map(|f| f.name).collect::<Vec<_>>(),
            ["qgc", "wpl"]
        );
    }

    /// Without a plan, without an origin, or with an unknown format: a one-line refusal.
    #[test]
    fn missions_need_a_plan_and_an_origin() {
        assert!(missions_zip(None, None, "qgc").is_err_and(|e| e.starts_with("Plan first")));
        let mut field = demo();
        field.origin = None;
        let run = plan_here(&field, 2, "greedy", &|| 0.0).expect("plans");
        let error = missions_zip(Some(&run), None, "qgc").expect_err("no origin");
        assert!(error.contains("longitude and latitude"), "{error}");
        let origin = Some(GeoOrigin {
            lon: 103.85,
            lat: 36.05,
        });
        assert!(missions_zip(Some(&run), origin, "qgc").is_ok());
        let error = missions_zip(Some(&run), origin, "shp").expect_err("unknown");
        assert!(error.contains("unknown export format") && !error.contains('\n'));
    }
}
