//! Files in and out of the document: field imports (GeoJSON through the core, KML, KMZ and
//! Shapefiles through `sward-import`; their report as lines for the page), the instance file (`sward-instance/1`) read and written, and a reader
//! that tells the two apart. Every import builds a new document and leaves the current one
//! alone: a bad file is `Err(one line)` and the page keeps its work; a good one is applied
//! as one `ReplaceAll` edit, so undo brings the old work back.

use serde_json::Value;
use sward_core::geo::LocalFrame;
use sward_core::geojson_import::{self, Georeference, ImportError, Imported, NoteKind};
use sward_core::shape;
use sward_core::{Instance, Point};
use sward_import::{Format, Mapping, Source};

use crate::state::document::{Document, Outline};
use crate::state::format::{file_name_safe, grouped};
use crate::state::status::one_line;

/// The media type of an instance file.
pub const INSTANCE_MEDIA_TYPE: &str = "application/json";

/// A document read from a file, and what the page should say about it (the first line is
/// the summary, for the status line; the rest are details, for a list under it).
#[derive(Debug, Clone, PartialEq)]
pub struct FileImport {
    pub document: Document,
    pub lines: Vec<String>,
}

/// A file to offer as a download.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportedFile {
    pub file_name: String,
    pub text: String,
    pub media_type: &'static str,
}

/// Reads the files chosen or dropped together: a Sward instance (a `.json` whose `format`
/// says so), GeoJSON, KML, KMZ, or a Shapefile with its `.shx`, `.dbf` and `.prj` (or a
/// zip of them), through `sward-import`.
pub fn import_files(
    files: &[(String, Vec<u8>)],
    current: &Document,
    mapping: &Mapping,
) -> Result<FileImport, String> {
    let companion = |name: &str| {
        let lower = name.to_ascii_lowercase();
        [".shx", ".dbf", ".prj", ".cpg"]
            .iter()
            .any(|e| lower.ends_with(e))
    };
    let Some((name, bytes)) = files
        .iter()
        .find(|(name, _)| !companion(name) && Format::of_name(name).is_some())
    else {
        return Err(match files.first() {
            Some((name, _)) if companion(name) => format!(
                "{name} is one part of a Shapefile: choose its .shp with it (or a zip of them)"
            ),
            _ => format!("Not a field file: Sward reads {}", sward_import::ACCEPTED),
        });
    };
    if Format::of_name(name) == Some(Format::GeoJson) && mapping == &Mapping::default() {
        let text = std::str::from_utf8(bytes).map_err(|_| format!("{name} is not UTF-8 text"))?;
        return import_any(text, current);
    }
    let others: Vec<Source<'_>> = files
        .iter()
        .filter(|(other, _)| other != name)
        .map(|(other, bytes)| Source { name: other, bytes })
        .collect();
    let main = Source { name, bytes };
    import_field(current, |base| {
        sward_import::import(main, &others, base, mapping)
            .map(|done| (done.imported, done.notes))
            .map_err(|e| one_line(&e.to_string()))
    })
}

/// Reads `text` as whichever file it is: a Sward instance (its `format` says so) or
/// GeoJSON (it has a `type`).
pub fn import_any(text: &str, current: &Document) -> Result<FileImport, String> {
    let value: Value = serde_json::from_str(text)
        .map_err(|e| format!("Not a JSON file: {}", one_line(&e.to_string())))?;
    let format = value.get("format").and_then(Value::as_str);
    if format.is_some_and(|f| f.starts_with("sward-instance/")) {
        import_instance(text, current)
    } else if value.get("type").is_some() {
        import_geojson(text, current)
    } else {
        Err("Neither a Sward instance (sward-instance/1) nor GeoJSON".to_string())
    }
}

/// Imports a GeoJSON file (see `sward_core::geojson_import` for what it may hold); the
/// file's regions replace the current ones, and fleet, physics, name and cell rule stay.
///
/// Where the depot is: a file that places its own depot (a depot point, or the origin that
/// Sward's export records) brings it along. A file of regions alone keeps the current
/// depot when the document is georeferenced and the regions lie within reach of it, else
/// its first region's centroid becomes the depot. When the depot moves, the current
/// landing site is carried over to the new frame (or dropped, without a georeference),
/// unless the file gives one.
pub fn import_geojson(text: &str, current: &Document) -> Result<FileImport, String> {
    import_field(current, |base| {
        geojson_import::import(text, base)
            .map(|imported| (imported, Vec::new()))
            .map_err(|e| import_error(&e))
    })
}

/// A field imported by `import` (the core's GeoJSON import, or `sward-import`'s of
/// another format, with its conversion notes) into a document, the depot placed as
/// [`import_geojson`] says.
fn import_field(
    current: &Document,
    import: impl Fn(&Instance) -> Result<(Imported, Vec<String>), String>,
) -> Result<FileImport, String> {
    let base = current.to_instance();
    let unanchored = Instance {
        airspace: Default::default(),
        origin: None,
        ..base.clone()
    };
    let (own, conversion) = import(&unanchored)?;
    let mut lines = Vec::new();
    let imported = match (own.report.georeference, current.origin) {
        (Some(Georeference::FirstRegion), Some(_)) => match import(&base) {
            Ok((kept, _)) => kept,
            Err(error) => {
                lines.push(format!(
                        "The regions do not fit around the current depot ({error}): the first region became the depot"
                    ));
                own
            }
        },
        _ => own,
    };
    let Imported { instance, report } = imported;
    let mut document = Document::from_instance(&instance);
    document.cell_rule = current.cell_rule;
    document.name = current.name.clone();
    if !report.landing_from_file {
        document.landing = carried_landing(current, &document);
        if current.landing.is_some() && document.landing.is_none() {
            lines.push(
                "The landing site was reset to the depot: the depot moved and the work had no georeference"
                    .to_string(),
            );
        }
        // Carried to a field far away, the old landing site would be out of any UAV's
        // reach (and the map would fit a continent around it).
        let reach_m = document.fleet.energy_j / document.physics.flight_j_per_m(0.0);
        if let Some(far) = document
            .landing
            .filter(|l| l.distance(Point::ORIGIN) > reach_m)
        {
            document.landing = None;
            lines.push(format!(
                "The landing site was reset to the depot: carried to the imported depot it would lie {} km away, beyond a UAV's reach",
                grouped(far.distance(Point::ORIGIN) / 1000.0, 0)
            ));
        }
    }
    document
        .check()
        .map_err(|e| format!("The imported regions are not usable: {e}"))?;

    let mut all = vec![capitalised(&report.summary())];
    all.extend(conversion.iter().map(|note| capitalised(note)));
    all.extend(report.notes.iter().map(|note| {
        let kind = match note.kind {
            NoteKind::Skipped => "Skipped",
            NoteKind::Adjusted => "Adjusted",
        };
        format!("{kind} {note}")
    }));
    if report.landing_from_file {
        all.push("The landing site comes from the file".to_string());
    }
    all.extend(lines);
    all.extend(split_line(&document));
    Ok(FileImport {
        document,
        lines: all,
    })
}

/// The current landing site in the imported document's frame: unchanged when the depot
/// stayed, carried through longitude and latitude when it moved, `None` when it moved and
/// there is no georeference to carry it through.
fn carried_landing(current: &Document, imported: &Document) -> Option<Point> {
    let landing = current.landing?;
    if imported.origin == current.origin {
        return Some(landing);
    }
    let (from, to) = (current.origin?, imported.origin?);
    let lon_lat = LocalFrame::new(from).to_lon_lat(landing);
    Some(LocalFrame::new(to).to_local(lon_lat))
}

fn import_error(error: &ImportError) -> String {
    format!("GeoJSON import refused: {}", one_line(&error.to_string()))
}

fn capitalised(text: &str) -> String {
    let mut chars = text.chars();
    match chars.next() {
        Some(first) => first.to_uppercase().chain(chars).collect(),
        None => String::new(),
    }
}

/// A line saying how many regions the cell rule splits, when it splits any.
// A count of cells for the status line, not a metric of a plan (web/clippy.toml).
#[allow(clippy::disallowed_methods)]
fn split_line(document: &Document) -> Option<String> {
    let info = document.region_info();
    let split: Vec<_> = info.iter().filter(|i| i.cells > 1).collect();
    if split.is_empty() {
        return None;
    }
    let cells: u32 = split.iter().map(|i| i.cells).sum();
    Some(format!(
        "{} region{} split into {cells} cells: {}",
        split.len(),
        if split.len() == 1 { " is" } else { "s are" },
        document.cell_rule.describe()
    ))
}

/// Imports an instance file (`sward-instance/1`) as a new document; the cell rule stays.
/// The lines say what was loaded, which physics fields were filled from the defaults, which
/// polygons the editor would not accept as drawn (they are kept; an edit must make them
/// valid), and which regions keep circles that differ from their area's count.
pub fn import_instance(text: &str, current: &Document) -> Result<FileImport, String> {
    let loaded = Instance::from_json(text)
        .map_err(|e| format!("Instance file refused: {}", one_line(&e.to_string())))?;
    let instance = loaded.instance;
    let mut document = Document::from_instance(&instance);
    document.cell_rule = current.cell_rule;
    document
        .check()
        .map_err(|e| format!("Instance file refused: {e}"))?;

    let restorable = instance.regions.iter().filter(|r| r.is_eligible()).count();
    let mut lines = vec![format!(
        "Loaded {}: {} region{} ({restorable} restorable)",
        instance.name,
        instance.regions.len(),
        if instance.regions.len() == 1 { "" } else { "s" }
    )];
    if !loaded.defaulted_physics.is_empty() {
        lines.push(format!(
            "Physics fields missing from the file, filled from the defaults: {}",
            loaded.defaulted_physics.join(", ")
        ));
    }
    let radius = document.physics.circle_radius_m;
    let mut overridden = 0;
    for region in &document.regions {
        if let Outline::Polygon(polygon) = &region.outline {
            if let Err(e) = shape::validate(polygon, radius) {
                lines.push(format!("Region {}: {e} (kept as it is)", region.id));
            }
            if region.circles.is_some() {
                overridden += 1;
            }
        }
    }
    if overridden > 0 {
        lines.push(format!(
            "{overridden} region{} keep{} the file's circles, which differ from the count from the area",
            if overridden == 1 { "" } else { "s" },
            if overridden == 1 { "s" } else { "" }
        ));
    }
    lines.extend(split_line(&document));
    Ok(FileImport { document, lines })
}

/// The document as an instance file (`<name>.sward.json`), cells split as planned.
pub fn export_instance(document: &Document) -> ExportedFile {
    ExportedFile {
        file_name: format!("{}.sward.json", file_name_safe(&document.name)),
        text: document.to_instance().to_json(),
        media_type: INSTANCE_MEDIA_TYPE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::tests::{small_document, DEMO};
    use crate::state::history::{Edit, History};
    use crate::state::tools::rectangle_ring;
    use sward_core::Point;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A Shapefile chosen with its companions, and a KMZ, import as fields with their
    /// regions and no-fly zone (`sward-import`'s test data); a .dbf alone says what is
    /// missing.
    #[test]
    fn shapefiles_and_kmz_import_as_fields() {
        // Built in, for the browser's run of these tests too (it reads no files).
        let data = |name: &str| -> (String, Vec<u8>) {
            let bytes: &[u8] = match name {
                "field-utm.shp" => {
                    include_bytes!("../../../crates/import/tests/data/field-utm.shp")
                }
                "field-utm.shx" => {
                    include_bytes!("../../../crates/import/tests/data/field-utm.shx")
                }
                "field-utm.dbf" => {
                    include_bytes!("../../../crates/import/tests/data/field-utm.dbf")
                }
                "field-utm.prj" => {
                    include_bytes!("../../../crates/import/tests/data/field-utm.prj")
                }
                "field.kmz" => include_bytes!("../../../crates/import/tests/data/field.kmz"),
                other => panic!("no test file {other}"),
            };
            (name.to_string(), bytes.to_vec())
        };
        let current = Document::default();
        let mapping = Mapping {
            degradation_field: Some("degr_level".to_string()),
            kind_field: None,
        };
        let shapefile = [
            "field-utm.dbf",
            "field-utm.shp",
            "field-utm.prj",
            "field-utm.shx",
        ]
        .map(data);
        let kmz = [data("field.kmz")];
        for files in [&shapefile[..], &kmz[..]] {
            let file = import_files(files, &current, &mapping).expect("imports");
            assert_eq!(file.document.airspace.no_fly.len(), 1);
            assert_eq!(file.document.regions.len(), 3);
            assert!(
                file.lines[0].starts_with("Imported 3 regions"),
                "{:?}",
                file.lines
            );
        }
        let reprojected = import_files(&shapefile, &current, &mapping).expect("imports");
        assert!(
            reprojected
                .lines
                .iter()
                .any(|l| l.starts_with("Reprojected from")),
            "{:?}",
            reprojected.lines
        );
        let alone =
            import_files(&[data("field-utm.dbf")], &current, &mapping).expect_err("refused");
        let unmapped = import_files(&kmz, &current, &Mapping::default()).expect_err("refused");
        assert!(unmapped.contains("missing degradation"), "{unmapped}");
        assert!(alone.contains("one part of a Shapefile"), "{alone}");
    }

    /// Three regions around a depot point, one of them refused, and a landing point.
    const SMALL_GEOJSON: &str = r#"{ "type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "depot"},
       "geometry": {"type": "Point", "coordinates": [10.0, 50.0]}},
      {"type": "Feature", "properties": {"id": "meadow", "degradation": 0.55},
       "geometry": {"type": "Polygon", "coordinates": [[[10.001, 50.001], [10.0015, 50.001],
         [10.0015, 50.0013], [10.001, 50.0013], [10.001, 50.001]]]}},
      {"type": "Feature", "properties": {"id": "slope", "degradation": 0.9, "circles": 5},
       "geometry": {"type": "Polygon", "coordinates": [[[9.999, 49.999], [9.9995, 49.999],
         [9.9995, 49.9993], [9.999, 49.999]]]}},
      {"type": "Feature", "properties": {"id": "bad"},
       "geometry": {"type": "Polygon", "coordinates": [[[10.002, 50.002], [10.0025, 50.002],
         [10.0025, 50.0025], [10.002, 50.002]]]}},
      {"type": "Feature", "properties": {"role": "landing"},
       "geometry": {"type": "Point", "coordinates": [10.0005, 50.0]}}
    ] }"#;

    /// A small GeoJSON file becomes a document placed at its depot point, and the report
    /// names the skipped feature and why.
    #[test]
    fn a_small_geojson_file_imports_with_its_report() {
        let current = small_document();
        let imported = import_geojson(SMALL_GEOJSON, &current).expect("imports");
        let document = &imported.document;
        let ids: Vec<&str> = document.regions.iter().map(|r| r.id.as_str()).collect();
        assert_eq!(ids, ["meadow", "slope"]);
        assert_eq!(document.origin.map(|o| (o.lon, o.lat)), Some((10.0, 50.0)));
        assert_eq!(
            (document.fleet, document.physics),
            (current.fleet, current.physics)
        );
        let landing = document.landing.expect("the file's landing site");
        assert!(
            (landing.x - 35.8).abs() < 0.5 && landing.y.abs() < 0.5,
            "{landing:?}"
        );
        // The meadow's circles come from its area; the slope keeps its own count.
        assert_eq!(document.regions[0].circles, None);
        assert_eq!(document.regions[1].circles, Some(5));
        assert!(!document.regions[1].is_eligible());
        let lines = &imported.lines;
        assert!(
            lines[0].starts_with("Imported 2 regions, skipped 1"),
            "{lines:?}"
        );
        assert!(
            lines
                .iter()
                .any(|l| l.starts_with("Skipped feature 4 (bad): missing degradation")),
            "{lines:?}"
        );
        assert!(lines.iter().all(|l| !l.contains('\n')));
    }

    /// An imported field far from the current one does not inherit its landing site: it
    /// would lie out of reach, so the depot is the landing site, and the report says so.
    #[test]
    fn a_far_field_does_not_inherit_the_landing_site() {
        let mut current = small_document(); // at (103.85, 36.05)
        current.landing = Some(Point::new(50.0, 0.0));
        let text = r#"{ "type": "FeatureCollection", "features": [
          {"type": "Feature", "properties": {"name": "depot"},
           "geometry": {"type": "Point", "coordinates": [10.0, 50.0]}},
          {"type": "Feature", "properties": {"degradation": 0.5},
           "geometry": {"type": "Polygon", "coordinates": [[[10.001, 50.001], [10.0015, 50.001],
             [10.0015, 50.0013], [10.001, 50.0013], [10.001, 50.001]]]}}
        ] }"#;
        let imported = import_geojson(text, &current).expect("imports");
        assert_eq!(imported.document.landing, None);
        assert!(
            imported
                .lines
                .iter()
                .any(|l| l.starts_with("The landing site was reset to the depot: carried to the imported depot it would lie ") && l.ends_with(" km away, beyond a UAV's reach")),
            "{:?}",
            imported.lines
        );
    }

    /// A file of regions alone keeps the current depot when it is georeferenced.
    #[test]
    fn regions_alone_keep_the_current_depot() {
        let current = small_document(); // at (103.85, 36.05)
        let text = r#"{"type": "Feature", "properties": {"degradation": 0.5},
          "geometry": {"type": "Polygon", "coordinates": [[[103.851, 36.051], [103.8512, 36.051],
          [103.8512, 36.0512], [103.851, 36.0512], [103.851, 36.051]]]}}"#;
        let imported = import_geojson(text, &current).expect("imports");
        assert_eq!(imported.document.origin, current.origin);
        let [x, y] = imported.document.regions[0].outline.position();
        assert!(x > 80.0 && y > 100.0, "{x}, {y}");
    }

    /// A bad file is one line of error and the current document, applied through the
    /// history, stays exactly as it was.
    #[test]
    fn a_bad_file_leaves_the_document_unchanged() {
        let mut document = small_document();
        let mut history = History::default();
        let before = document.clone();
        let no_regions = r#"{"type":"FeatureCollection","features":[
          {"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[0,0],[1,1]]}}]}"#;
        let bow_tie = r#"{"type":"Feature","properties":{"degradation":0.5},"geometry":{"type":"Polygon",
          "coordinates":[[[10,50],[10.001,50.001],[10.001,50],[10,50.001],[10,50]]]}}"#;
        for text in [
            "",
            "{not json",
            "[]",
            "{\"type\":\"Nonsense\"}",
            no_regions,
            bow_tie,
            r#"{"format":"sward-instance/1","fleet":{"uavs":0,"energy_j":1,"payload_kg":1},"regions":[]}"#,
            r#"{"format":"sward-instance/9"}"#,
        ] {
            let outcome = import_any(text, &document).and_then(|file| {
                history
                    .apply(&mut document, Edit::ReplaceAll(Box::new(file.document)))
                    .map_err(|e| e.0)
            });
            let error = outcome.expect_err(text);
            assert!(
                !error.contains('\n') && !error.is_empty(),
                "{text}: {error}"
            );
            assert_eq!(document, before, "{text}");
        }
        assert!(!history.can_undo());
    }

    /// A good import is one undo step away from the old work.
    #[test]
    fn an_import_can_be_undone() {
        let mut document = small_document();
        let mut history = History::default();
        let before = document.clone();
        let file = import_any(SMALL_GEOJSON, &document).expect("imports");
        history
            .apply(
                &mut document,
                Edit::ReplaceAll(Box::new(file.document.clone())),
            )
            .expect("applies");
        assert_eq!(document, file.document);
        assert!(history.undo(&mut document));
        assert_eq!(document, before);
    }

    /// Instance export then import gives the same instance, and the document back.
    #[test]
    fn instance_json_round_trips() {
        let demo = Document::from_instance(&Instance::from_json(DEMO).expect("demo").instance);
        for document in [demo, small_document()] {
            let file = export_instance(&document);
            assert!(file.file_name.ends_with(".sward.json"));
            let back = import_any(&file.text, &Document::default()).expect("reads back");
            assert_eq!(back.document.to_instance(), document.to_instance());
            assert_eq!(back.document, document);
            assert!(back.lines[0].starts_with("Loaded"), "{:?}", back.lines);
        }
    }

    /// An instance file lacking physics fields says which ones were filled in.
    #[test]
    fn missing_physics_fields_are_reported() {
        let text = r#"{"format":"sward-instance/1","name":"t",
            "fleet":{"uavs":2,"energy_j":1e7,"payload_kg":20},
            "physics":{"gamma":1.5},
            "regions":[{"id":"a","x":10,"y":10,"degradation":0.5,"circles":8}]}"#;
        let file = import_instance(text, &Document::default()).expect("reads");
        assert!(
            file.lines.iter().any(|l| l.contains("tare_kg")),
            "{:?}",
            file.lines
        );
        assert_eq!(
            file.document.regions[0].outline,
            Outline::Point([10.0, 10.0])
        );
    }

    /// A big region read from a file is split by the current cell rule, and says so.
    #[test]
    fn imported_big_regions_are_split_and_reported() {
        let mut document = small_document();
        document.regions[0].outline = Outline::Polygon(rectangle_ring(
            Point::new(0.0, 0.0),
            Point::new(200.0, 200.0),
        ));
        let file = export_instance(&Document {
            cell_rule: sward_core::shape::CellRule {
                max_circles_per_cell: 10_000,
            },
            ..document.clone()
        });
        let back = import_instance(&file.text, &document).expect("reads");
        assert!(
            back.lines.iter().any(|l| l.contains("split into 15 cells")),
            "{:?}",
            back.lines
        );
    }

    /// These checks again in headless Chromium, where the page runs (run-in-browser is
    /// configured once for the binary, in `autosave::browser_tests`).
    #[cfg(target_arch = "wasm32")]
    mod in_browser {
        use wasm_bindgen_test::wasm_bindgen_test;

        /// `a_small_geojson_file_imports_with_its_report`, in the browser.
        #[wasm_bindgen_test]
        fn a_small_geojson_file_imports_with_its_report() {
            super::a_small_geojson_file_imports_with_its_report();
        }

        /// `a_bad_file_leaves_the_document_unchanged`, in the browser.
        #[wasm_bindgen_test]
        fn a_bad_file_leaves_the_document_unchanged() {
            super::a_bad_file_leaves_the_document_unchanged();
        }

        /// `instance_json_round_trips`, in the browser.
        #[wasm_bindgen_test]
        fn instance_json_round_trips() {
            super::instance_json_round_trips();
        }
    }
}
