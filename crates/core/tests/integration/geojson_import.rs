//! The GeoJSON import, one scenario per test: the small files under `data/geojson/` (a good
//! one, and one per way a file goes wrong), the georeference rules, the round trip through
//! the export, and inputs that must be refused without a panic.
#![cfg(not(target_arch = "wasm32"))]

use crate::common;

use proptest::prelude::*;
use sward_core::geojson_export::export_string;
use sward_core::geojson_import::{
    import, Georeference, ImportError, ImportReport, Imported, NoteKind,
};
use sward_core::plan::{Plan, Route, PLAN_FORMAT};
use sward_core::shape;
use sward_core::{GeoOrigin, Instance, Point, Region};

const GOOD: &str = include_str!("../data/geojson/good.geojson");
const NOT_JSON: &str = include_str!("../data/geojson/not_json.geojson");
const MISSING_DEGRADATION: &str = include_str!("../data/geojson/missing_degradation.geojson");
const BOW_TIE: &str = include_str!("../data/geojson/bow_tie.geojson");
const TINY: &str = include_str!("../data/geojson/tiny.geojson");
const LINESTRING: &str = include_str!("../data/geojson/linestring.geojson");
const OUT_OF_RANGE: &str = include_str!("../data/geojson/degradation_out_of_range.geojson");
const MULTIPOLYGON_HOLE: &str = include_str!("../data/geojson/multipolygon_hole.geojson");

const ORIGIN: GeoOrigin = GeoOrigin {
    lon: 103.85,
    lat: 36.05,
};

/// A base instance without regions and without origin: fleet and physics only.
fn base() -> Instance {
    let mut inst = common::instance(2, &[], 2.0e6, 10.0, None);
    inst.regions.clear();
    inst
}

fn base_with_origin(origin: GeoOrigin) -> Instance {
    Instance {
        airspace: Default::default(),
        origin: Some(origin),
        ..base()
    }
}

fn imported(text: &str) -> Imported {
    import(text, &base()).expect("the file imports")
}

fn region<'a>(inst: &'a Instance, id: &str) -> &'a Region {
    inst.region(id)
        .unwrap_or_else(|| panic!("no region {id} in {:?}", ids(inst)))
}

fn ids(inst: &Instance) -> Vec<&str> {
    inst.regions.iter().map(|r| r.id.as_str()).collect()
}

/// The one skipped note of a report, checked to be the only one.
fn only_skip(report: &ImportReport) -> String {
    let skipped: Vec<_> = report.notes_of(NoteKind::Skipped).collect();
    assert_eq!(skipped.len(), 1, "{:?}", report.notes);
    assert_eq!(report.skipped, 1);
    skipped[0].to_string()
}

/// The good file gives its three regions with ids, levels, circles, priority and
/// polygons, the depot as origin and the landing site, and the instance passes the model's
/// checks.
#[test]
fn good_file_imports_regions_depot_and_landing() {
    let Imported { instance, report } = imported(GOOD);
    assert_eq!(ids(&instance), ["north-field", "east slope", "west"]);
    assert_eq!(report.regions, 3);
    assert_eq!(
        (report.skipped, report.adjusted),
        (0, 0),
        "{:?}",
        report.notes
    );
    assert_eq!(report.georeference, Some(Georeference::DepotPoint));
    assert_eq!(instance.origin, Some(ORIGIN));

    let north = region(&instance, "north-field");
    assert_eq!(
        (north.degradation, north.circles, north.priority),
        (0.55, 20, None)
    );
    let poly = north.polygon.as_ref().expect("a polygon");
    assert_eq!(poly.len(), 4, "the closing vertex is dropped");
    assert!(shape::is_counter_clockwise(poly));
    // Drawn as the square 80..120 x 30..70 m with a flat-Earth approximation.
    assert!(
        (shape::area_m2(poly) - 1600.0).abs() < 16.0,
        "{}",
        shape::area_m2(poly)
    );
    assert!((north.x - 100.0).abs() < 1.0 && (north.y - 50.0).abs() < 1.0);

    let east = region(&instance, "east slope");
    let expected = shape::circles_for_area(
        shape::area_m2(east.polygon.as_ref().expect("a polygon")),
        5.0,
    );
    assert_eq!(east.circles, expected, "circles come from the area");
    assert_eq!(region(&instance, "west").priority, Some(2.5));

    let landing = instance.landing.expect("a landing site");
    assert!((landing.x - 300.0).abs() < 1.0 && (landing.y + 20.0).abs() < 1.0);
    assert!(report.landing_from_file);
    instance.check().expect("the imported instance is valid");
    let back = Instance::from_json(&instance.to_json()).expect("it reads back");
    assert_eq!(back.instance, instance);
}

/// A file that is not JSON is refused with one line that says so.
#[test]
fn not_json_is_refused_in_one_line() {
    let err = import(NOT_JSON, &base()).expect_err("not JSON");
    assert!(matches!(err, ImportError::NotJson(_)), "{err:?}");
    let line = err.to_string();
    assert!(line.starts_with("not a JSON file"), "{line}");
    assert!(!line.contains('\n'));
}

/// A polygon without a degradation is skipped with that reason; the rest imports.
#[test]
fn polygon_without_degradation_is_skipped() {
    let Imported { instance, report } = imported(MISSING_DEGRADATION);
    assert_eq!(ids(&instance), ["north-field"]);
    let note = only_skip(&report);
    assert_eq!(note, "feature 3 (no-level): missing degradation");
}

/// A bow-tie polygon is skipped as crossing itself, naming the two edges.
#[test]
fn bow_tie_is_skipped_as_self_intersecting() {
    let Imported { instance, report } = imported(BOW_TIE);
    assert_eq!(ids(&instance), ["north-field"]);
    let note = only_skip(&report);
    assert!(
        note.contains("bow-tie") && note.contains("crosses itself between vertices 1–2 and 3–4"),
        "{note}"
    );
}

/// A polygon smaller than one seeding circle is skipped as too small.
#[test]
fn tiny_polygon_is_skipped_as_too_small() {
    let Imported { instance, report } = imported(TINY);
    assert_eq!(ids(&instance), ["north-field"]);
    let note = only_skip(&report);
    assert!(
        note.contains("tiny") && note.contains("less than one seeding circle"),
        "{note}"
    );
}

/// A LineString is skipped as an unsupported geometry.
#[test]
fn linestring_is_skipped_as_unsupported() {
    let Imported { report, .. } = imported(LINESTRING);
    assert_eq!(
        only_skip(&report),
        "feature 3 (fence): unsupported geometry LineString"
    );
}

/// A degradation outside [0, 1] is skipped, quoting the value.
#[test]
fn degradation_out_of_range_is_skipped() {
    let Imported { instance, report } = imported(OUT_OF_RANGE);
    assert_eq!(ids(&instance), ["north-field"]);
    assert_eq!(
        only_skip(&report),
        "feature 3 (too-degraded): degradation 1.7 out of [0, 1]"
    );
}

/// A MultiPolygon gives one region per part with suffixed ids, and its hole is ignored
/// and reported as an adjustment.
#[test]
fn multipolygon_parts_become_regions_and_the_hole_is_reported() {
    let Imported { instance, report } = imported(MULTIPOLYGON_HOLE);
    assert_eq!(ids(&instance), ["pasture-1", "pasture-2"]);
    assert_eq!((report.skipped, report.adjusted), (0, 1));
    let note = report.notes_of(NoteKind::Adjusted).next().expect("a note");
    assert_eq!(note.name.as_deref(), Some("pasture-1"));
    assert!(note.reason.contains("1 hole ignored"), "{}", note.reason);
    let outer = region(&instance, "pasture-1");
    // The hole does not reduce the area: the region is the 60 x 60 m outer ring.
    let area = shape::area_m2(outer.polygon.as_ref().expect("a polygon"));
    assert!((area - 3600.0).abs() < 36.0, "{area}");
}

/// A file whose every feature is skipped is an error that names the reasons.
#[test]
fn file_without_a_region_is_an_error() {
    let text = r#"{"type":"FeatureCollection","features":[
        {"type":"Feature","properties":{"name":"depot"},"geometry":{"type":"Point","coordinates":[10,50]}},
        {"type":"Feature","properties":{"name":"road"},"geometry":{"type":"LineString","coordinates":[[10,50],[10.01,50]]}}]}"#;
    let err = import(text, &base()).expect_err("no region");
    let line = err.to_string();
    assert!(matches!(err, ImportError::NoRegions(_)));
    assert_eq!(
        line,
        "no region to import: skipped 1 of 2 features: feature 2 (road): unsupported geometry LineString"
    );
    let empty =
        import(r#"{"type":"FeatureCollection","features":[]}"#, &base()).expect_err("no features");
    assert_eq!(
        empty.to_string(),
        "no region to import: the file holds no features"
    );
}

/// JSON that is not GeoJSON is refused, each way with one line.
#[test]
fn json_that_is_not_geojson_is_refused() {
    for text in [
        "[1, 2, 3]",
        r#"{"regions": []}"#,
        r#"{"type": "Topology"}"#,
        r#"{"type": "FeatureCollection"}"#,
        r#"{"type": "Polygon", "coordinates": "none"}"#,
    ] {
        let err = import(text, &base()).expect_err(text);
        assert!(matches!(err, ImportError::NotGeoJson(_)), "{text}: {err:?}");
        assert!(!err.to_string().contains('\n'), "{err}");
    }
}

/// A single Feature imports as a region; a bare Polygon, having no properties, is refused
/// for its missing degradation.
#[test]
fn single_feature_and_bare_geometry_are_read() {
    let geometry = r#"{"type":"Polygon","coordinates":[[[10,50],[10.001,50],[10.001,50.001],[10,50.001],[10,50]]]}"#;
    let feature = format!(
        r#"{{"type":"Feature","id":7,"properties":{{"degradation":0.5}},"geometry":{geometry}}}"#
    );
    let Imported { instance, report } = import(&feature, &base()).expect("a feature");
    assert_eq!(
        ids(&instance),
        ["7"],
        "the feature's own id names the region"
    );
    assert_eq!(report.georeference, Some(Georeference::FirstRegion));

    let err = import(geometry, &base()).expect_err("no degradation");
    assert_eq!(
        err.to_string(),
        "no region to import: skipped 1 of 1 feature: feature 1: missing degradation"
    );
}

/// Without origin or depot point, the first region's centroid becomes the depot, and
/// the summary says so.
#[test]
fn first_region_centroid_is_the_origin_of_last_resort() {
    let without_depot: String = GOOD
        .lines()
        .filter(|l| !l.contains("\"depot\""))
        .collect::<Vec<_>>()
        .join("\n");
    let Imported { instance, report } = imported(&without_depot);
    assert_eq!(report.georeference, Some(Georeference::FirstRegion));
    let north = region(&instance, "north-field");
    // The provisional frame at the first vertex and the final one differ by millimetres.
    assert!(north.x.abs() < 1e-2 && north.y.abs() < 1e-2, "{north:?}");
    assert!(
        report
            .summary()
            .contains("origin: the first region's centroid"),
        "{}",
        report.summary()
    );
}

/// The base instance's origin places the frame; a depot point elsewhere is reported and
/// the depot stays at that origin.
#[test]
fn base_origin_wins_over_a_distant_depot_point() {
    // 0.001° of latitude north of the file's depot: about 111 m.
    let moved = GeoOrigin {
        lon: 103.85,
        lat: 36.051,
    };
    let Imported { instance, report } = import(GOOD, &base_with_origin(moved)).expect("imports");
    assert_eq!(instance.origin, Some(moved));
    assert_eq!(report.georeference, Some(Georeference::Base));
    let note = only_skip(&report);
    assert!(
        note.contains("the depot point lies 111 m from the base instance's origin"),
        "{note}"
    );
    let north = region(&instance, "north-field");
    assert!((north.y - (50.0 - 111.0)).abs() < 1.5, "{north:?}");

    let Imported { report, .. } = import(GOOD, &base_with_origin(ORIGIN)).expect("imports");
    assert_eq!(
        report.skipped, 0,
        "the same depot is no news: {:?}",
        report.notes
    );
}

/// Circles that are not a positive integer are counted from the area instead, and the
/// adjustment is reported; a bad priority is dropped the same way.
#[test]
fn bad_circles_and_priority_are_adjusted() {
    let text = GOOD
        .replace(r#""circles": 20"#, r#""circles": 2.5"#)
        .replace(r#""priority": 2.5"#, r#""priority": -1"#);
    let Imported { instance, report } = imported(&text);
    let north = region(&instance, "north-field");
    let area = shape::area_m2(north.polygon.as_ref().expect("a polygon"));
    assert_eq!(north.circles, shape::circles_for_area(area, 5.0));
    assert_eq!(region(&instance, "west").priority, None);
    assert_eq!(report.adjusted, 2);
    let reasons: Vec<&str> = report.notes.iter().map(|n| n.reason.as_str()).collect();
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("circles 2.5 is not a positive integer")),
        "{reasons:?}"
    );
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("priority -1 is not a positive number")),
        "{reasons:?}"
    );
}

/// Two features with one id both import, the second renamed and reported.
#[test]
fn repeated_ids_are_renamed() {
    let text = GOOD.replace(r#""id": "west""#, r#""id": "north-field""#);
    let Imported { instance, report } = imported(&text);
    assert_eq!(
        ids(&instance),
        ["north-field", "east slope", "north-field-2"]
    );
    assert!(
        report.notes[0].reason.contains("renamed north-field-2"),
        "{:?}",
        report.notes
    );
    instance.check().expect("ids are unique");
}

/// Coordinates in metres instead of degrees are skipped with a hint at the cause.
#[test]
fn projected_coordinates_are_skipped_with_a_hint() {
    let text = r#"{"type":"FeatureCollection","features":[
        {"type":"Feature","properties":{"degradation":0.5},"geometry":{"type":"Polygon","coordinates":[[[10,50],[10.001,50],[10.001,50.001],[10,50]]]}},
        {"type":"Feature","properties":{"degradation":0.5},"geometry":{"type":"Polygon","coordinates":[[[500100,4100000],[500200,4100000],[500200,4100100],[500100,4100000]]]}}]}"#;
    let Imported { report, .. } = imported(text);
    let note = only_skip(&report);
    assert!(
        note.contains("is not a longitude and latitude in degrees"),
        "{note}"
    );
}

/// A polygon with more vertices than an import takes is skipped, not checked for ever.
#[test]
fn huge_polygons_are_skipped() {
    let n = sward_core::geojson_import::MAX_VERTICES + 1;
    let mut ring: Vec<[f64; 2]> = (0..n)
        .map(|k| {
            let a = k as f64 / n as f64 * std::f64::consts::TAU;
            [10.0 + 0.01 * a.cos(), 50.0 + 0.01 * a.sin()]
        })
        .collect();
    ring.push(ring[0]);
    let feature = |ring: &[[f64; 2]]| {
        serde_json::json!({"type": "Feature", "properties": {"degradation": 0.5},
                           "geometry": {"type": "Polygon", "coordinates": [ring]}})
    };
    let small = [[10.0, 50.0], [10.001, 50.0], [10.001, 50.001], [10.0, 50.0]];
    let text = serde_json::json!({"type": "FeatureCollection",
                                  "features": [feature(&small), feature(&ring)]})
    .to_string();
    let Imported { report, .. } = imported(&text);
    assert!(only_skip(&report).contains("more than the 10000 an import takes"));
}

/// The summary is one line that counts regions and names the skipped features.
#[test]
fn summary_is_one_line() {
    let Imported { report, .. } = imported(LINESTRING);
    assert_eq!(
        report.summary(),
        "imported 1 region, skipped 1: feature 3 (fence): unsupported geometry LineString; origin: the depot point"
    );
}

/// An instance with an origin, polygons (one drawn clockwise, one concave), a priority, a
/// landing site and a region without polygon.
fn exportable() -> Instance {
    let square = |x: f64, y: f64, s: f64| vec![[x, y], [x + s, y], [x + s, y + s], [x, y + s]];
    let mut clockwise = square(-300.0, 200.0, 50.0);
    clockwise.reverse();
    let concave = vec![
        [400.0, -100.0],
        [480.0, -100.0],
        [480.0, -20.0],
        [440.0, -20.0],
        [440.0, -60.0],
        [400.0, -60.0],
    ];
    let mut inst = base_with_origin(GeoOrigin {
        lon: -60.25,
        lat: -35.5,
    });
    inst.landing = Some(Point::new(250.0, 250.0));
    for (k, (polygon, degradation, circles, priority)) in [
        (Some(square(100.0, 40.0, 40.0)), 0.55, 20, None),
        (Some(clockwise), 0.31, 30, Some(2.0)),
        (Some(concave), 0.8, 12, None),
        (None, 0.9, 5, None),
    ]
    .into_iter()
    .enumerate()
    {
        let [x, y] = polygon.as_deref().map_or([10.0, 900.0], shape::centroid);
        inst.regions.push(Region {
            id: format!("r{}", k + 1),
            x,
            y,
            degradation,
            circles,
            priority,
            polygon,
        });
    }
    inst.check().expect("a valid instance");
    inst
}

fn empty_plan(inst: &Instance) -> Plan {
    Plan {
        format: PLAN_FORMAT.to_string(),
        instance: inst.name.clone(),
        planner: "none".to_string(),
        routes: (0..inst.fleet.uavs)
            .map(|uav| Route::new(uav, vec![]))
            .collect(),
        metrics: None,
    }
}

/// Compares imported regions with the exported ones: ids, degradation, circles and
/// priority exactly, polygons (counter-clockwise) and positions within `tolerance_m`;
/// returns the largest vertex error.
fn assert_same_regions(original: &Instance, back: &Instance, tolerance_m: f64) -> f64 {
    let mut worst: f64 = 0.0;
    assert_eq!(ids(back), ids(original));
    for (a, b) in original.regions.iter().zip(&back.regions) {
        assert_eq!(
            (a.degradation, a.circles, a.priority),
            (b.degradation, b.circles, b.priority),
            "{}",
            a.id
        );
        assert!(
            (a.x - b.x).abs() < tolerance_m && (a.y - b.y).abs() < tolerance_m,
            "{}: {:?} vs {:?}",
            a.id,
            (a.x, a.y),
            (b.x, b.y)
        );
        match (&a.polygon, &b.polygon) {
            (None, None) => {}
            (Some(pa), Some(pb)) => {
                let pa = shape::counter_clockwise(pa);
                assert_eq!(pa.len(), pb.len(), "{}", a.id);
                for (u, v) in pa.iter().zip(pb) {
                    let d = ((u[0] - v[0]).powi(2) + (u[1] - v[1]).powi(2)).sqrt();
                    assert!(d < tolerance_m, "{}: vertex {u:?} came back at {v:?}", a.id);
                    worst = worst.max(d);
                }
            }
            other => panic!("{}: polygons {other:?}", a.id),
        }
    }
    worst
}

/// [`exportable`] with a no-fly zone and a boundary (docs/AIRSPACE.md).
fn walled() -> Instance {
    let mut inst = exportable();
    inst.airspace.no_fly.push(sward_core::airspace::NoFlyZone {
        id: "line".into(),
        name: Some("110 kV line".into()),
        margin_m: Some(8.0),
        polygon: vec![
            [200.0, -50.0],
            [216.0, -50.0],
            [216.0, 150.0],
            [200.0, 150.0],
        ],
    });
    inst.airspace.boundary = Some(vec![
        [-400.0, -400.0],
        [600.0, -400.0],
        [600.0, 1000.0],
        [-400.0, 1000.0],
    ]);
    inst.check().expect("a valid instance");
    inst
}

/// Zones and the boundary come back from Sward's GeoJSON: ids, names and margins exactly,
/// vertices within the export's 7 decimals; and from the `airspace` and `regions` layers
/// (short field names: `degrad`), merged, the same field.
#[test]
fn zones_and_the_boundary_come_back_from_the_export() {
    let original = walled();
    let base = Instance {
        regions: vec![],
        landing: None,
        airspace: Default::default(),
        ..original.clone()
    };
    let near = |a: &[[f64; 2]], b: &[[f64; 2]]| {
        a.len() == b.len()
            && shape::counter_clockwise(a)
                .iter()
                .zip(b)
                .all(|(u, v)| (u[0] - v[0]).hypot(u[1] - v[1]) < 1e-2)
    };
    let text = export_string(&original, &empty_plan(&original), None).expect("exports");
    let back = import(&text, &base).expect("imports").instance;
    let (zone, again) = (&original.airspace.no_fly[0], &back.airspace.no_fly[0]);
    assert_eq!(
        (&again.id, &again.name, again.margin_m),
        (&zone.id, &zone.name, zone.margin_m)
    );
    assert!(near(&zone.polygon, &again.polygon), "{:?}", again.polygon);
    assert!(near(
        original.airspace.boundary.as_deref().expect("boundary"),
        back.airspace.boundary.as_deref().expect("boundary back")
    ));
    // The layers a Shapefile holds, merged into one collection, read back the same.
    use sward_core::geojson_export::{export_layer, Layer};
    let mut features = Vec::new();
    for layer in [Layer::Regions, Layer::Airspace] {
        let fc =
            export_layer(&original, &empty_plan(&original), None, Some(layer)).expect("exports");
        features.extend(fc.features);
    }
    let merged = geojson::FeatureCollection::new(features).to_string();
    let back = import(&merged, &base).expect("the layers import").instance;
    assert_eq!(back.airspace.no_fly.len(), 1);
    assert!(back.airspace.boundary.is_some());
    let polygons: Vec<_> = original
        .regions
        .iter()
        .filter(|r| r.polygon.is_some())
        .collect();
    assert_eq!(back.regions.len(), polygons.len());
    for (a, b) in polygons.iter().zip(&back.regions) {
        assert_eq!((a.degradation, &a.id), (b.degradation, &b.id));
    }
}

/// The export of an instance, imported into a base with the same origin, gives the same
/// regions and landing site; the 7 decimals of the export (about 5 mm) bound the error.
#[test]
fn export_then_import_gives_the_same_regions() {
    let original = exportable();
    let text = export_string(&original, &empty_plan(&original), None).expect("exports");
    let base = Instance {
        airspace: Default::default(),
        regions: vec![],
        landing: None,
        ..original.clone()
    };
    let Imported { instance, report } = import(&text, &base).expect("imports");
    let worst = assert_same_regions(&original, &instance, 1e-2);
    eprintln!("largest vertex error after the round trip: {worst:.2e} m");
    let landing = instance.landing.expect("landing");
    assert!(landing.distance(Point::new(250.0, 250.0)) < 1e-2);
    assert_eq!(
        (report.skipped, report.adjusted),
        (0, 0),
        "{:?}",
        report.notes
    );
}

/// The import itself loses nothing: the regions written at full precision (unlike the
/// export's 7 decimals) come back within 1e-3 m.
#[test]
fn full_precision_coordinates_come_back_within_a_millimetre() {
    let original = exportable();
    let frame = sward_core::geo::LocalFrame::new(original.origin.expect("an origin"));
    let features: Vec<serde_json::Value> = original
        .regions
        .iter()
        .filter_map(|r| {
            let mut ring: Vec<[f64; 2]> = shape::counter_clockwise(r.polygon.as_ref()?)
                .iter()
                .map(|&[x, y]| frame.to_lon_lat(Point::new(x, y)))
                .collect();
            ring.push(ring[0]);
            Some(serde_json::json!({
                "type": "Feature",
                "properties": {"id": r.id, "degradation": r.degradation,
                               "circles": r.circles, "priority": r.priority},
                "geometry": {"type": "Polygon", "coordinates": [ring]},
            }))
        })
        .collect();
    let text = serde_json::json!({"type": "FeatureCollection", "features": features}).to_string();
    let base = Instance {
        airspace: Default::default(),
        regions: vec![],
        ..original.clone()
    };
    let Imported { instance, .. } = import(&text, &base).expect("imports");
    let polygons = Instance {
        airspace: Default::default(),
        regions: original
            .regions
            .iter()
            .filter(|r| r.polygon.is_some())
            .cloned()
            .collect(),
        ..original.clone()
    };
    let worst = assert_same_regions(&polygons, &instance, 1e-3);
    assert!(worst < 1e-6, "{worst}");
}

/// Without an origin in the base, the origin that the export records places the frame
/// exactly, and the plan's routes and stops are skipped as such.
#[test]
fn export_with_a_plan_imports_into_a_base_without_origin() {
    let original = exportable();
    let problem = sward_core::Problem::new(&original);
    let solution = sward_core::planner::Registry::core()
        .solve("greedy", &problem, &Default::default())
        .expect("a planner");
    let plan = sward_core::planner::to_plan(&problem, "greedy", &solution, 0.0);
    let text = export_string(&original, &plan, None).expect("exports");
    let Imported { instance, report } = import(&text, &base()).expect("imports");
    assert_eq!(report.georeference, Some(Georeference::SwardExport));
    assert_eq!(instance.origin, original.origin);
    assert_same_regions(&original, &instance, 1e-2);
    let stops: usize = plan.routes.iter().map(|r| r.stops.len()).sum();
    assert!(stops > 0, "the plan serves something");
    let routes = plan.routes.iter().filter(|r| !r.stops.is_empty()).count();
    assert_eq!(report.skipped, stops + routes, "{:?}", report.notes);
    assert!(report
        .notes
        .iter()
        .all(|n| n.reason == "a plan's stop, not a region"
            || n.reason == "a plan's route, not a region"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Arbitrary bytes never make the import panic; they are refused (or, by chance, read).
    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = import(&text, &base());
    }

    /// Every truncation of a good file is refused with one line, never a panic.
    #[test]
    fn truncated_files_are_refused_without_panic(cut in 0usize..GOOD.trim_end().len()) {
        let text = &GOOD[..cut];
        let err = import(text, &base()).expect_err("a truncated file is not JSON");
        prop_assert!(!err.to_string().contains('\n'));
    }

    /// Random edits of numbers and structure in a good file never panic.
    #[test]
    fn mangled_files_never_panic(at in 0usize..GOOD.len(), with in prop::sample::select(vec![
        "", "-", "1e999", "null", "[]", "{}", "\"x\"", "]", "}", ",", "9", "-400", "0",
    ])) {
        let mut text = GOOD.to_string();
        if text.is_char_boundary(at) {
            text.insert_str(at, with);
        }
        let _ = import(&text, &base());
    }
}

/// Found by the fuzzer: a priority of 1e308 once made an instance that failed its own
/// checks; it is ignored with a note, and what is imported always passes them.
#[test]
fn a_priority_beyond_the_limit_is_ignored_with_a_note() {
    let text = GOOD.replace(r#""priority": 2.5"#, r#""priority": 1e308"#);
    let Imported { instance, report } = imported(&text);
    assert_eq!(region(&instance, "west").priority, None);
    assert!(instance.check().is_ok());
    assert!(
        report
            .notes
            .iter()
            .any(|n| n.reason.contains("is not a positive number (at most 1e15)")),
        "{:?}",
        report.notes
    );
}

/// A region near the depot's antipode is skipped with its distance over the ground
/// (about 20,000 km), not folded by the tangent plane to a place near the depot.
#[test]
fn a_region_across_the_globe_is_skipped_with_its_distance() {
    let (lon, lat) = (ORIGIN.lon - 180.0, -ORIGIN.lat);
    let square = [
        [lon, lat],
        [lon + 0.001, lat],
        [lon + 0.001, lat + 0.001],
        [lon, lat + 0.001],
        [lon, lat],
    ];
    let far = serde_json::json!({"type": "Feature", "properties": {"degradation": 0.5, "id": "far"},
                                 "geometry": {"type": "Polygon", "coordinates": [square]}});
    let mut document: serde_json::Value = serde_json::from_str(GOOD).expect("json");
    document["features"]
        .as_array_mut()
        .expect("features")
        .push(far);
    let Imported { instance, report } = imported(&document.to_string());
    assert!(!ids(&instance).contains(&"far"), "{:?}", ids(&instance));
    let note = only_skip(&report);
    assert!(note.contains("it lies 20015 km from the depot"), "{note}");
}

/// A file that starts with a UTF-8 byte order mark imports as the same file without it.
#[test]
fn a_byte_order_mark_is_skipped() {
    let with_mark = format!("\u{feff}{GOOD}");
    assert_eq!(imported(&with_mark).instance, imported(GOOD).instance);
}

/// A field across the antimeridian: the export cuts the polygons that cross it into two
/// parts (RFC 7946 3.1.9), and the import joins the parts back into one region each, with
/// the areas and circles of the field (and the no-fly zone across it, whole too).
#[test]
fn regions_cut_at_the_antimeridian_come_back_whole() {
    let mut original = walled();
    // The depot 120 m west of the antimeridian: it runs through the square r1 (x from 100
    // to 140 m) and the zone moved onto it.
    original.origin = Some(GeoOrigin {
        lon: 180.0 - 120.0 / (111_320.0 * (35.5f64).to_radians().cos()),
        lat: -35.5,
    });
    original.airspace.no_fly[0].polygon = vec![
        [110.0, -50.0],
        [130.0, -50.0],
        [130.0, 150.0],
        [110.0, 150.0],
    ];
    original.check().expect("a valid instance");
    let text = export_string(&original, &empty_plan(&original), None).expect("exports");
    assert!(
        text.contains("MultiPolygon"),
        "nothing was cut at the antimeridian"
    );
    let base = Instance {
        regions: vec![],
        landing: None,
        airspace: Default::default(),
        ..original.clone()
    };
    let Imported { instance, report } = import(&text, &base).expect("imports");
    assert_eq!(ids(&instance), ids(&original), "{:?}", report.notes);
    for (a, b) in original.regions.iter().zip(&instance.regions) {
        assert_eq!(a.circles, b.circles, "{}", a.id);
        if let (Some(pa), Some(pb)) = (&a.polygon, &b.polygon) {
            let (aa, ab) = (shape::area_m2(pa), shape::area_m2(pb));
            assert!(
                (aa - ab).abs() <= 1e-4 * aa,
                "{}: {aa} m² came back {ab} m²",
                a.id
            );
        }
    }
    assert_eq!(
        instance.airspace.no_fly.len(),
        1,
        "the zone came back whole"
    );
    assert!(
        report
            .notes
            .iter()
            .any(|n| n.to_string().contains("cut at the antimeridian joined")),
        "{:?}",
        report.notes
    );
}
