//! What the page's commands ask, as pure functions of the state: what the page opens
//! with, the scenario chooser's entries and the document each names, the planner menu's
//! choice, the scenario's name, the fleet size Plan reads, and the GeoJSON export of a
//! run, each with the status line that reports it. The shell's handlers only read the
//! event, call these and carry the answer out.

use sward_core::geojson_export::export_string;
use sward_core::scenario::{PAPER_REGIONS, PAPER_UAVS};
use sward_core::{Fleet, GeoOrigin, Instance, Scenario};

use crate::state::autosave::Startup;
use crate::state::document::Document;
use crate::state::files::ExportedFile;
use crate::state::format::grouped;
use crate::state::history::Edit;
use crate::state::planning::{parse_fleet_size, planner_entries, PlannedRun};
use crate::state::status::StatusLine;

/// The scenario the page opens with.
const DEMO_SCENARIO: &str = include_str!("../../assets/demo.sward.json");

/// The bundled demo as an instance (its file is part of the site, so it always loads):
/// what the tests plan.
#[cfg(test)]
pub(crate) fn demo_instance() -> sward_core::Instance {
    scenario_named(DEMO_CHOICE).expect("the bundled demo loads")
}

/// The scenario chooser's value for the bundled demo.
pub const DEMO_CHOICE: &str = "demo";
/// The scenario chooser's value for an empty field where the current one lies.
pub const EMPTY_CHOICE: &str = "empty";
/// The seed of the paper scenarios the page generates.
pub const GENERATED_SEED: u64 = 1;

/// The media type of a GeoJSON download (RFC 7946).
pub const GEOJSON_MEDIA_TYPE: &str = "application/geo+json";

/// The paper's configurations, `U4-R60` to `U8-R160`, in the chooser's order.
pub fn paper_scenarios() -> impl Iterator<Item = String> {
    PAPER_UAVS.iter().flat_map(|&uavs| {
        PAPER_REGIONS
            .iter()
            .map(move |&regions| Scenario { uavs, regions }.to_string())
    })
}

/// The scenario the chooser names: the demo, or a paper configuration generated with
/// [`GENERATED_SEED`] (circles drawn per region from the paper's workload levels).
pub fn scenario_named(choice: &str) -> Result<Instance, String> {
    if choice == DEMO_CHOICE {
        return Instance::from_json(DEMO_SCENARIO)
            .map(|loaded| loaded.instance)
            .map_err(|error| format!("The demo scenario does not load: {error}"));
    }
    let scenario: Scenario = choice.parse().map_err(|error| format!("{error}"))?;
    Ok(scenario.generate(None, GENERATED_SEED))
}

/// The document the chooser's `choice` replaces `current` with: an empty field at the
/// same depot, the demo or a paper scenario.
pub fn chosen_document(choice: &str, current: &Document) -> Result<Document, String> {
    if choice == EMPTY_CHOICE {
        Ok(current.emptied())
    } else {
        scenario_named(choice)
            .map(|instance| Document::from_instance(&instance))
            .map_err(|error| format!("Cannot load {choice}: {error}"))
    }
}

/// The status line once `loaded` replaced the document.
pub fn loaded_message(loaded: &Document) -> String {
    let uavs = loaded.fleet.uavs;
    match loaded.regions.len() {
        0 => format!(
            "An empty field at the same depot, {uavs} UAVs: draw the degraded regions with the Polygon, Rectangle or Circle tool. Ctrl+Z brings the old field back."
        ),
        regions => format!(
            "Loaded {}: {regions} regions, {uavs} UAVs. Press Plan.",
            loaded.name
        ),
    }
}

/// Whether the page offers a planner of that name.
pub fn is_offered(planner: &str) -> bool {
    planner_entries().any(|entry| entry.name == planner)
}

/// The status line once `planner` was chosen.
pub fn planner_chosen_message(planner: &str) -> String {
    format!("Planner {planner}. Press Plan.")
}

/// What the page opens: the restored work with its planner (the default where the
/// saved one is no longer offered), else the demo; and the status line that says which.
pub fn opening(startup: &Startup, default_planner: &str) -> (Document, String, StatusLine) {
    let demo = scenario_named(DEMO_CHOICE);
    let demo_name = demo.as_ref().map_or_else(
        |_| "an empty field".to_string(),
        |instance| instance.name.clone(),
    );
    let message = startup.message(&demo_name);
    let fresh = |status: StatusLine| match &demo {
        Ok(instance) => (
            Document::from_instance(instance),
            default_planner.to_string(),
            status,
        ),
        Err(error) => (
            Document::default(),
            default_planner.to_string(),
            StatusLine::error(error.clone()),
        ),
    };
    match startup {
        Startup::Restored(saved) => (
            saved.document.clone(),
            saved
                .planner
                .clone()
                .filter(|planner| is_offered(planner))
                .unwrap_or_else(|| default_planner.to_string()),
            StatusLine::info(message),
        ),
        Startup::Fresh => fresh(StatusLine::info(message)),
        Startup::Unreadable(_) => fresh(StatusLine::error(message)),
    }
}

/// The edit that typed scenario name asks for: a name needs a character.
pub fn rename_edit(text: String) -> Result<Option<Edit>, String> {
    if text.trim().is_empty() {
        return Err("The scenario needs a name".to_string());
    }
    Ok(Some(Edit::RenameScenario(text)))
}

/// `fleet` with the fleet size typed as `text` ([`parse_fleet_size`]'s rule).
pub fn fleet_of_size(fleet: Fleet, text: &str) -> Result<Fleet, String> {
    Ok(Fleet {
        uavs: parse_fleet_size(text)?,
        ..fleet
    })
}

/// A run's GeoJSON export, with the status line's summary of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct GeoJsonExport {
    pub file: ExportedFile,
    pub summary: String,
}

impl GeoJsonExport {
    /// The status line once the file was saved.
    pub fn saved_message(&self) -> String {
        format!(
            "{} · saved {} ({} bytes)",
            self.summary,
            self.file.file_name,
            grouped(self.file.text.len() as f64, 0)
        )
    }
}

/// The GeoJSON of `run` placed at the document's georeference (`origin`), else the one
/// the run's instance came with; why not, in one line, when there is no run, no
/// georeference or the export fails.
pub fn geojson_export(
    run: Option<&PlannedRun>,
    origin: Option<GeoOrigin>,
) -> Result<GeoJsonExport, String> {
    let run = run.ok_or("Plan first: there is nothing to export yet")?;
    let origin = origin.or(run.instance.origin).ok_or(
        "GeoJSON needs to know where the depot is on the Earth: enter its longitude and latitude under Fleet, then export again",
    )?;
    let text = export_string(&run.instance, &run.plan, Some(origin))
        .map_err(|error| format!("Export failed: {error}"))?;
    Ok(GeoJsonExport {
        file: ExportedFile {
            file_name: run.export_file_name(),
            text,
            media_type: GEOJSON_MEDIA_TYPE,
        },
        summary: run.summary(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::autosave::Saved;
    use crate::state::planning::plan_here;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn demo() -> Document {
        Document::from_instance(&scenario_named(DEMO_CHOICE).expect("the demo loads"))
    }

    /// The chooser lists the paper's nine configurations, each of which generates.
    #[test]
    fn the_paper_scenarios_are_listed_and_generate() {
        let names: Vec<String> = paper_scenarios().collect();
        assert_eq!(names.len(), PAPER_UAVS.len() * PAPER_REGIONS.len());
        assert_eq!(names.first().map(String::as_str), Some("U4-R60"));
        let instance = scenario_named("U6-R100").expect("generates");
        assert_eq!((instance.fleet.uavs, instance.regions.len()), (6, 100));
        assert!(scenario_named("U6-R-7").is_err());
    }

    /// Choosing the empty field keeps the depot and fleet and says how to go on; a
    /// scenario says its size; an unknown choice is refused in one line.
    #[test]
    fn a_chosen_scenario_replaces_the_document_and_says_so() {
        let current = demo();
        let empty = chosen_document(EMPTY_CHOICE, &current).expect("empties");
        assert!(empty.regions.is_empty());
        assert_eq!(empty.fleet, current.fleet);
        assert!(loaded_message(&empty).starts_with("An empty field at the same depot"));

        let paper = chosen_document("U4-R60", &current).expect("generates");
        assert_eq!(
            loaded_message(&paper),
            format!("Loaded {}: 60 regions, 4 UAVs. Press Plan.", paper.name)
        );
        let refused = chosen_document("nonsense", &current).expect_err("refused");
        assert!(refused.starts_with("Cannot load nonsense:"), "{refused}");
        assert!(!refused.contains('\n'));
    }

    /// A fresh page opens the demo with the default planner; restored work keeps its
    /// planner unless the page no longer offers it; an unreadable save says so as an error.
    #[test]
    fn the_page_opens_the_saved_work_else_the_demo() {
        let (document, planner, status) = opening(&Startup::Fresh, "greedy");
        assert_eq!(document, demo());
        assert_eq!(planner, "greedy");
        assert!(!status.is_error);

        let saved = |planner: &str| {
            Startup::Restored(Box::new(Saved {
                document: chosen_document("U4-R60", &demo()).expect("generates"),
                planner: Some(planner.to_string()),
            }))
        };
        let (document, planner, _) = opening(&saved("kc+ls"), "greedy");
        assert_eq!(document.regions.len(), 60);
        assert_eq!(planner, "kc+ls");
        let (_, planner, _) = opening(&saved("retired-planner"), "greedy");
        assert_eq!(planner, "greedy");

        let (_, _, status) = opening(&Startup::Unreadable("garbage".to_string()), "greedy");
        assert!(status.is_error);
    }

    /// A name needs a character; the fleet size follows the fleet-size rule and keeps
    /// the rest of the fleet.
    #[test]
    fn names_and_fleet_sizes_are_checked() {
        assert!(rename_edit("  ".to_string()).is_err());
        assert_eq!(
            rename_edit("North slope".to_string()),
            Ok(Some(Edit::RenameScenario("North slope".to_string())))
        );
        let fleet = demo().fleet;
        let resized = fleet_of_size(fleet, " 7 ").expect("in range");
        assert_eq!(resized, Fleet { uavs: 7, ..fleet });
        assert!(fleet_of_size(fleet, "0").is_err());
        assert!(fleet_of_size(fleet, "2.5").is_err());
    }

    /// Export needs a run and a georeference; with both it names the file after the
    /// scenario and planner and writes RFC 7946 GeoJSON.
    #[test]
    fn the_export_needs_a_plan_and_a_georeference() {
        let instance = scenario_named(DEMO_CHOICE).expect("demo");
        assert!(geojson_export(None, None)
            .expect_err("no run")
            .starts_with("Plan first"));
        let mut run = plan_here(&instance, instance.fleet.uavs, "greedy", &|| 0.0).expect("plans");
        run.instance.origin = None;
        assert!(geojson_export(Some(&run), None)
            .expect_err("no origin")
            .starts_with("GeoJSON needs to know where the depot is"));
        let origin = GeoOrigin {
            lon: 103.85,
            lat: 36.05,
        };
        let export = geojson_export(Some(&run), Some(origin)).expect("exports");
        assert_eq!(export.file.file_name, run.export_file_name());
        assert_eq!(export.file.media_type, GEOJSON_MEDIA_TYPE);
        assert!(export.file.text.contains("\"FeatureCollection\""));
        assert!(export.saved_message().contains(&export.file.file_name));
        assert!(export.saved_message().starts_with("Planned with greedy"));
    }
}
