//! The export formats on a tiny georeferenced field: the missions item by item, the files
//! each format writes, and the refusals.

use super::mission::{self, items};
use super::*;
use crate::model::{GeoOrigin, Instance, Point};
use crate::plan::{Plan, Route, Stop};
use crate::problem::IndexedStop;

/// Three regions near Hulunbuir (one with a polygon, one outside the restorable band),
/// two UAVs, a landing site.
const FIELD: &str = r#"{"format":"sward-instance/1","name":"tiny field","origin":{"lon":119.7,"lat":49.2},
    "landing":{"x":40,"y":-20},
    "fleet":{"uavs":2,"energy_j":2e6,"payload_kg":20},
    "regions":[{"id":"a","x":120,"y":80,"degradation":0.5,"circles":6},
               {"id":"b&c","x":-90,"y":60,"degradation":0.7,"circles":4,
                "polygon":[[-100,50],[-80,50],[-80,70],[-100,70]]},
               {"id":"bare","x":30,"y":200,"degradation":0.9,"circles":3}]}"#;

fn field() -> Instance {
    Instance::from_json(FIELD)
        .expect("the field loads")
        .instance
}

/// UAV 0 serves `a` with 5 circles then `b&c` with 2; UAV 1 stays home.
fn plan() -> Plan {
    Plan {
        format: "sward-plan/1".to_string(),
        instance: "tiny field".to_string(),
        planner: "hand".to_string(),
        routes: vec![
            Route::new(0, vec![Stop::new("a", 5), Stop::new("b&c", 2)]),
            Route::new(1, vec![]),
        ],
        metrics: None,
    }
}

fn files(name: &str, options: ExportOptions) -> Result<Vec<ExportFile>, InputError> {
    let (instance, plan) = (field(), plan());
    let flight = Flight::new(&instance, &plan, options)?;
    format(name)?.export(&flight)
}

/// The commands a mission of `route` holds, by docs/FIELD.md: take-off, the speed, per stop
/// a waypoint and a loiter at each circle with the seeder (`seeder`) opened after the first
/// waypoint and closed after the last loiter, then the landing.
fn expected_commands(route: &[IndexedStop], seeder: u32) -> Vec<u32> {
    let mut commands = vec![22, 178];
    for stop in route {
        commands.extend([16, seeder, 19]);
        for _ in 1..stop.circles {
            commands.extend([16, 19]);
        }
        commands.push(seeder);
    }
    commands.push(21);
    commands
}

/// A mission flies every seeded circle: a waypoint and a loiter of one circle's hover at
/// each of the stop's points (the rule's: inside the polygon, around a point region), at the
/// UAV's altitude; the ground speed set after take-off; PX4's seeder by `DO_SET_ACTUATOR`
/// (1 open, -1 closed, the other actuators NaN); take-off and landing beside the depot and
/// the landing site, a launch spacing apart per UAV.
#[test]
fn a_mission_flies_every_seeded_circle() {
    let (instance, plan) = (field(), plan());
    let options = ExportOptions {
        altitude_m: 15.0,
        altitude_step_m: 3.0,
        ..ExportOptions::default()
    };
    let flight = Flight::new(&instance, &plan, options).expect("fits");
    let route = &flight.routes[0];
    let mission = items(&flight, 0, route);
    let commands: Vec<u32> = mission.iter().map(|i| i.command).collect();
    assert_eq!(commands, expected_commands(route, 187));
    assert_eq!(mission[1].params[..3], [1.0, 10.0, -1.0]);
    let local = |item: &mission::Item| flight.frame.to_local([item.params[5], item.params[4]]);
    let at_circles: Vec<Point> = mission
        .iter()
        .filter(|i| i.command == 19)
        .map(local)
        .collect();
    let planned: Vec<Point> = flight.points.points[0].iter().flatten().copied().collect();
    assert_eq!(at_circles.len(), 7, "five circles of a, two of b&c");
    for (flown, point) in at_circles.iter().zip(&planned) {
        assert!(flown.distance(*point) < 0.01, "{flown:?} is off {point:?}");
    }
    let square = instance.regions[1]
        .polygon
        .clone()
        .expect("b&c has a polygon");
    assert!(planned[5..]
        .iter()
        .all(|p| crate::pattern::inside(&square, *p)));
    assert!(planned[..5]
        .iter()
        .all(|p| p.distance(Point::new(120.0, 80.0)) <= 15.0));
    for item in mission
        .iter()
        .filter(|i| i.is_navigation() && i.command != 21)
    {
        assert_eq!(item.params[6], 15.0, "UAV 0 flies at the base altitude");
    }
    for item in mission.iter().filter(|i| i.command == 19) {
        assert_eq!(item.params[0], 10.0, "one circle's hover");
    }
    let seeder: Vec<&mission::Item> = mission.iter().filter(|i| i.command == 187).collect();
    assert_eq!(seeder[0].params[0], 1.0);
    assert_eq!(seeder[1].params[0], -1.0);
    assert!(seeder[0].params[1..6].iter().all(|v| v.is_nan()));
    assert!(local(&mission[0]).distance(Point::ORIGIN) < 1.0);
    let landing = instance.landing.expect("a landing site");
    assert!(local(mission.last().expect("a landing")).distance(landing) < 1.0);
    assert_eq!(options.altitude_of(1), 18.0);
    assert_eq!(
        mission::launch_point(&flight, 1, Point::ORIGIN),
        Point::new(5.0, 0.0)
    );
    // ArduPilot's seeder is its servo.
    let ardupilot = ExportOptions {
        firmware: "ardupilot".parse().expect("a firmware"),
        ..options
    };
    let flight = Flight::new(&instance, &plan, ardupilot).expect("fits");
    let mission = items(&flight, 0, &flight.routes[0]);
    let commands: Vec<u32> = mission.iter().map(|i| i.command).collect();
    assert_eq!(commands, expected_commands(&flight.routes[0], 183));
    let servo: Vec<&mission::Item> = mission.iter().filter(|i| i.command == 183).collect();
    assert_eq!((servo[0].params[0], servo[0].params[1]), (9.0, 1900.0));
    assert_eq!((servo[1].params[0], servo[1].params[1]), (9.0, 1100.0));
}

/// A waypoint file per flying UAV (none for the idle one): `QGC WPL 110`, the home on
/// line 0 as the current item, then one line of twelve tab-separated fields an item, a
/// parameter left as it is written `nan`.
#[test]
fn waypoint_files_have_a_home_line_and_twelve_fields_an_item() {
    let written = files("wpl", ExportOptions::default()).expect("writes");
    assert_eq!(written.len(), 1, "the idle UAV gets no file");
    assert_eq!(written[0].name, "tiny_field-uav0.waypoints");
    let lines: Vec<&str> = written[0].text.lines().collect();
    assert_eq!(lines[0], "QGC WPL 110");
    assert_eq!(lines.len(), 1 + 1 + 21);
    for (k, line) in lines[1..].iter().enumerate() {
        let fields: Vec<&str> = line.split('\t').collect();
        assert_eq!(fields.len(), 12, "{line}");
        assert_eq!(fields[0], k.to_string());
        assert_eq!(fields[1], if k == 0 { "1" } else { "0" });
        assert_eq!(fields[11], "1");
        if fields[2] == "2" {
            // A `DO_` item: no position (PX4's actuator leaves parameter 5 as it is).
            continue;
        }
        let lat: f64 = fields[8].parse().expect("a latitude");
        assert!((lat - 49.2).abs() < 0.01, "{line}");
        assert!(fields[8].split('.').nth(1).is_some_and(|d| d.len() >= 7));
    }
    assert!(lines.iter().any(|l| l.contains("\t187\t1\tnan\t")));
}

/// A `.plan` is QGroundControl's JSON: its file type and versions, the hexarotor, the
/// firmware chosen, the home and one `SimpleItem` an item, numbered from 1.
#[test]
fn a_qgroundcontrol_plan_is_its_documented_json() {
    let options = ExportOptions {
        firmware: "ardupilot".parse().expect("a firmware"),
        ..ExportOptions::default()
    };
    let written = files("qgc", options).expect("writes");
    assert_eq!(written.len(), 1);
    assert_eq!(written[0].name, "tiny_field-uav0.plan");
    let plan: serde_json::Value = serde_json::from_str(&written[0].text).expect("JSON");
    assert_eq!(plan["fileType"], "Plan");
    assert_eq!(plan["version"], 1);
    let mission = &plan["mission"];
    assert_eq!(mission["firmwareType"], 3);
    assert_eq!(mission["vehicleType"], 13);
    assert_eq!(mission["cruiseSpeed"], 10.0);
    let home = mission["plannedHomePosition"].as_array().expect("home");
    assert!((home[0].as_f64().unwrap_or(0.0) - 49.2).abs() < 1e-9);
    let items = mission["items"].as_array().expect("items");
    assert_eq!(items.len(), 21);
    for (k, item) in items.iter().enumerate() {
        assert_eq!(item["type"], "SimpleItem");
        assert_eq!(item["doJumpId"], k + 1);
        assert_eq!(item["autoContinue"], true);
        assert_eq!(item["params"].as_array().map(Vec::len), Some(7));
    }
    assert_eq!(items[1]["command"], 178);
    assert_eq!(items[4]["command"], 19);
    assert_eq!(items[4]["params"][0], 10.0);
    assert!(plan["geoFence"].is_object() && plan["rallyPoints"].is_object());
    // PX4's: the actuator's other parameters are null.
    let written = files("qgc", ExportOptions::default()).expect("writes");
    let plan: serde_json::Value = serde_json::from_str(&written[0].text).expect("JSON");
    let seeder = &plan["mission"]["items"][3];
    assert_eq!(seeder["command"], 187);
    assert_eq!(seeder["params"][0], 1.0);
    assert!(seeder["params"][1].is_null());
}

/// KML: a named placemark for every region, route, stop, the depot and the landing site;
/// names escaped; styles inline in KML's colour order.
#[test]
fn kml_names_every_placemark_and_styles_it_inline() {
    let written = files("kml", ExportOptions::default()).expect("writes");
    assert_eq!(written.len(), 1);
    assert_eq!(written[0].name, "tiny_field-hand.kml");
    let kml = &written[0].text;
    assert!(kml.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">"));
    assert_eq!(kml.matches("<Placemark>").count(), 3 + 1 + 2 + 2);
    assert_eq!(kml.matches("<Placemark><name>").count(), 8);
    assert!(kml.contains("<name>Region b&amp;c</name>"));
    assert!(kml.contains("<name>UAV 0 stop 2: b&amp;c</name>"));
    assert!(kml.contains("<altitudeMode>relativeToGround</altitudeMode>"));
    assert!(kml.contains("<Folder><name>UAV 0</name>"));
    assert!(!kml.contains("UAV 1"), "the idle UAV has no folder");
    assert!(kml.contains(" ha)"), "areas for people");
    assert_eq!(super::kml::kml_colour("#0072b2", 1.0), "ffb27200");
    assert_eq!(kml.matches("<Polygon>").count(), 1);
}

/// Every format is found by its name, and an unknown one is a one-line error naming them.
#[test]
fn formats_are_found_by_name() {
    for f in FORMATS {
        assert_eq!(
            format(f.info().name).map(|f| f.info().name).ok(),
            Some(f.info().name)
        );
    }
    let error = format("shp").err().expect("refused").to_string();
    assert!(
        error.contains("unknown export format \"shp\"") && error.contains("geojson, qgc, wpl, kml")
    );
    assert!(!error.contains('\n'));
}

/// No origin, a plan of other regions, an infeasible plan (for the flown formats only) and
/// options no drone should fly are refused, each in one line.
#[test]
fn bad_input_is_refused_in_one_line() {
    let mut lost = field();
    lost.origin = None;
    let plan = plan();
    let refused = |r: Result<Flight<'_>, InputError>| r.expect_err("refused").to_string();
    let no_origin = refused(Flight::new(&lost, &plan, ExportOptions::default()));
    assert!(no_origin.contains("no origin"), "{no_origin}");
    let instance = field();
    let mut other = plan.clone();
    other.routes[0].stops[0].region = "nowhere".to_string();
    let misfit = refused(Flight::new(&instance, &other, ExportOptions::default()));
    assert!(
        misfit.starts_with("the plan does not fit the instance"),
        "{misfit}"
    );
    let mut heavy = plan.clone();
    heavy.routes[0].stops[0].circles = 6;
    heavy.routes[0].stops[1].circles = 4;
    let mut weak = field();
    weak.fleet.energy_j = 1e5;
    let flight = Flight::new(&weak, &heavy, ExportOptions::default()).expect("fits");
    // Every flown format refuses it (qgc and wpl among them); the maps show it as it is.
    let flown: Vec<&str> = FORMATS
        .iter()
        .filter(|f| f.info().flown)
        .map(|f| f.info().name)
        .collect();
    assert_eq!(flown, ["qgc", "wpl"]);
    for f in FORMATS {
        let name = f.info().name;
        match f.export(&flight) {
            Err(error) if f.info().flown => assert!(
                error.to_string().contains("a drone could not fly it"),
                "{name}: {error}"
            ),
            Ok(files) if !f.info().flown => assert!(!files.is_empty(), "{name}"),
            other => panic!("{name}: {other:?}"),
        }
    }
    let bad = [
        ExportOptions {
            altitude_m: 0.0,
            ..ExportOptions::default()
        },
        ExportOptions {
            altitude_m: f64::NAN,
            ..ExportOptions::default()
        },
        ExportOptions {
            altitude_step_m: -1.0,
            ..ExportOptions::default()
        },
        ExportOptions {
            altitude_m: 499.0,
            ..ExportOptions::default()
        },
        ExportOptions {
            servo_channel: 0,
            ..ExportOptions::default()
        },
        ExportOptions {
            pwm_open_us: 3000,
            ..ExportOptions::default()
        },
        ExportOptions {
            origin: Some(GeoOrigin {
                lon: 200.0,
                lat: 10.0,
            }),
            ..ExportOptions::default()
        },
    ];
    for options in bad {
        let error = refused(Flight::new(&instance, &plan, options));
        assert!(
            !error.contains('\n') && !error.is_empty(),
            "{options:?}: {error}"
        );
    }
    assert!("pixhawk".parse::<Firmware>().is_err());
}

/// Characters that XML 1.0 forbids even as references become U+FFFD, so that a name
/// with control characters (which GeoJSON allows) still gives KML that parses.
#[test]
fn xml_text_holds_no_forbidden_character() {
    assert_eq!(
        kml::escape("a\u{1}b\u{1f}c\u{fffe}"),
        "a\u{fffd}b\u{fffd}c\u{fffd}"
    );
    assert_eq!(
        kml::escape("tab\tline\nreturn\r<&>"),
        "tab\tline\nreturn\r&lt;&amp;&gt;"
    );
}

#[test]
fn file_names_keep_only_safe_characters() {
    assert_eq!(file_name_safe("field 7/north"), "field_7_north");
    assert_eq!(file_name_safe(""), "sward");
    assert_eq!(file_name_safe("greedy+ls"), "greedy+ls");
}

/// A name longer than a file system takes is cut, so that the mission export of an
/// instance with a 300-character name still writes its files.
#[test]
fn file_names_are_cut_to_fit_a_file_system() {
    let long = "é".repeat(300);
    let safe = file_name_safe(&long);
    assert_eq!(safe, "_".repeat(MOST_FILE_STEM));
    assert!(format!("{safe}-uav31.waypoints").len() <= 255);
}

/// Every GeoJSON feature has a name and a title; a region without a polygon is a point
/// with `marker-color`; each layer holds one geometry type with names a Shapefile keeps.
#[test]
fn geojson_features_are_named_and_layers_hold_one_geometry() {
    let (instance, plan) = (walled_field(), plan());
    let all = crate::geojson_export::export(&instance, &plan, None).expect("exports");
    for f in &all.features {
        let props = f.properties.as_ref().expect("properties");
        assert!(
            props
                .get("name")
                .and_then(|n| n.as_str())
                .is_some_and(|n| !n.is_empty()),
            "{props:?}"
        );
        assert!(props.get("title").is_some(), "{props:?}");
        let point = matches!(
            f.geometry.as_ref().map(|g| &g.value),
            Some(::geojson::GeometryValue::Point { .. })
        );
        if point && props["kind"] == "region" {
            assert!(props.get("marker-color").is_some(), "{props:?}");
        }
    }
    use crate::geojson_export::{export_layer, Layer};
    for layer in Layer::ALL {
        let fc = export_layer(&instance, &plan, None, Some(layer)).expect("exports");
        assert!(!fc.features.is_empty(), "{layer:?}");
        let types: std::collections::BTreeSet<&str> = fc
            .features
            .iter()
            .filter_map(|f| f.geometry.as_ref().map(|g| g.value.type_name()))
            .map(|t| t.trim_start_matches("Multi"))
            .collect();
        assert_eq!(types.len(), 1, "{layer:?}: {types:?}");
        for f in &fc.features {
            for key in f.properties.as_ref().expect("properties").keys() {
                assert!(key.len() <= 10, "{layer:?}: {key}");
            }
        }
    }
    assert!("lines".parse::<Layer>().is_err());
}

/// A field on the antimeridian: its routes and polygons are cut there, into
/// `MultiLineString`s and `MultiPolygon`s whose longitudes all lie within [-180, 180].
#[test]
fn lines_and_polygons_across_the_antimeridian_are_cut() {
    let mut instance = field();
    instance.origin = Some(GeoOrigin {
        lon: 179.999,
        lat: 49.2,
    });
    let fc = crate::geojson_export::export(&instance, &plan(), None).expect("exports");
    let text = serde_json::to_string(&fc).expect("JSON");
    let mut cut = 0;
    for f in &fc.features {
        let kind = f
            .geometry
            .as_ref()
            .map(|g| g.value.type_name())
            .unwrap_or("");
        if kind.starts_with("Multi") {
            cut += 1;
        }
        let value: serde_json::Value =
            serde_json::to_value(f.geometry.as_ref().expect("geometry")).expect("JSON");
        let mut lons = Vec::new();
        fn walk(v: &serde_json::Value, out: &mut Vec<f64>) {
            match v.as_array() {
                Some(a) if a.first().is_some_and(|x| x.is_number()) => {
                    out.push(a[0].as_f64().unwrap_or(f64::NAN))
                }
                Some(a) => a.iter().for_each(|x| walk(x, out)),
                None => {}
            }
        }
        walk(&value["coordinates"], &mut lons);
        assert!(
            !lons.is_empty() && lons.iter().all(|l| (-180.0..=180.0).contains(l)),
            "{kind}: {lons:?}"
        );
    }
    assert!(cut >= 1, "nothing was cut: {text}");
    // The route from the depot east to `a` crosses: two parts meeting at the cut.
    let route = fc
        .features
        .iter()
        .find(|f| f.properties.as_ref().is_some_and(|p| p["kind"] == "route"))
        .expect("a route");
    assert_eq!(
        route.geometry.as_ref().map(|g| g.value.type_name()),
        Some("MultiLineString")
    );
}

/// The tiny field with a wall between the depot and region `a` and a boundary round it.
fn walled_field() -> Instance {
    let mut instance = field();
    instance.airspace = crate::airspace::Airspace {
        no_fly: vec![crate::airspace::NoFlyZone {
            id: "wall".into(),
            name: Some("tree row".into()),
            margin_m: Some(5.0),
            polygon: vec![[60.0, 20.0], [70.0, 20.0], [70.0, 150.0], [60.0, 150.0]],
        }],
        boundary: Some(vec![
            [-300.0, -300.0],
            [300.0, -300.0],
            [300.0, 300.0],
            [-300.0, 300.0],
        ]),
    };
    instance
}

/// Around a no-fly zone (docs/AIRSPACE.md) a mission flies a waypoint at each corner of a
/// leg before the stop's items; the `.plan`'s geofence holds the zone as an exclusion and
/// the boundary as an inclusion polygon; GeoJSON and KML carry both, and the route's line
/// runs through the corners.
#[test]
fn exports_fly_round_the_zones_and_fence_them() {
    let instance = walled_field();
    let plan = plan();
    let flight = Flight::new(&instance, &plan, ExportOptions::default()).expect("fits");
    let route = &flight.routes[0];
    let corners = flight.problem.route_paths(route);
    assert!(!corners[0].is_empty(), "the wall bends the first leg");
    let mission = items(&flight, 0, route);
    let commands: Vec<u32> = mission.iter().map(|i| i.command).collect();
    // Take-off and speed, then a waypoint per corner, then the first circle's waypoint.
    let bends = corners[0].len();
    assert_eq!(commands[2..2 + bends], vec![16; bends][..]);
    let [lon, lat] = flight.lon_lat(corners[0][0]);
    assert_eq!([mission[2].params[5], mission[2].params[4]], [lon, lat]);
    let legs_after: usize = corners[1..].iter().map(Vec::len).sum();
    assert_eq!(
        commands.len(),
        expected_commands(route, 187).len() + bends + legs_after
    );

    let plans = format("qgc")
        .expect("qgc")
        .export(&flight)
        .expect("exports");
    let doc: serde_json::Value = serde_json::from_str(&plans[0].text).expect("json");
    let fence = doc["geoFence"]["polygons"].as_array().expect("polygons");
    assert_eq!(fence.len(), 2);
    assert_eq!(fence[0]["inclusion"], false);
    assert_eq!(fence[1]["inclusion"], true);
    assert_eq!(fence[0]["polygon"].as_array().map(Vec::len), Some(4));
    assert_eq!(fence[0]["version"], 1);

    let geojson = format("geojson")
        .expect("geojson")
        .export(&flight)
        .expect("exports");
    let doc: serde_json::Value = serde_json::from_str(&geojson[0].text).expect("json");
    let features = doc["features"].as_array().expect("features");
    let kinds: Vec<&str> = features
        .iter()
        .filter_map(|f| f["properties"]["kind"].as_str())
        .collect();
    assert!(
        kinds.contains(&"no-fly") && kinds.contains(&"boundary"),
        "{kinds:?}"
    );
    let zone = features
        .iter()
        .find(|f| f["properties"]["kind"] == "no-fly")
        .expect("the zone");
    assert_eq!(zone["properties"]["id"], "wall");
    assert_eq!(zone["properties"]["name"], "tree row");
    assert_eq!(zone["properties"]["margin_m"], 5.0);
    let line = features
        .iter()
        .find(|f| f["properties"]["kind"] == "route")
        .and_then(|f| f["geometry"]["coordinates"].as_array())
        .expect("the route's line");
    assert_eq!(line.len(), route.len() + 2 + bends + legs_after);

    let kml = format("kml")
        .expect("kml")
        .export(&flight)
        .expect("exports");
    assert!(kml[0].text.contains("<Folder><name>Airspace</name>"));
    assert!(kml[0].text.contains("No-fly zone tree row"));
    assert!(kml[0].text.contains("Field boundary"));
}

/// `--altitude-frame terrain`: every navigation item of an ArduPilot mission flies in
/// MAVLink's terrain frame (10) and the `.plan` says QGroundControl's terrain frame (4);
/// PX4, whose missions do not take it, is refused in one line.
#[test]
fn the_terrain_frame_is_for_ardupilot() {
    let terrain = ExportOptions {
        firmware: super::options::Firmware::ArduPilot,
        altitude_frame: super::options::AltitudeFrame::Terrain,
        ..ExportOptions::default()
    };
    let (instance, plan) = (field(), plan());
    let flight = Flight::new(&instance, &plan, terrain).expect("fits");
    let mission = items(&flight, 0, &flight.routes[0]);
    assert!(mission
        .iter()
        .filter(|i| i.is_navigation())
        .all(|i| i.frame == 10));
    assert!(mission
        .iter()
        .filter(|i| !i.is_navigation())
        .all(|i| i.frame == mission::FRAME_MISSION));
    let plans = files("qgc", terrain).expect("exports");
    let doc: serde_json::Value = serde_json::from_str(&plans[0].text).expect("json");
    assert_eq!(doc["mission"]["globalPlanAltitudeMode"], 4);
    assert!(doc["mission"]["items"]
        .as_array()
        .expect("items")
        .iter()
        .all(|i| i["AltitudeMode"] == 4));
    let px4 = ExportOptions {
        firmware: super::options::Firmware::Px4,
        ..terrain
    };
    let err = files("qgc", px4).expect_err("refused").to_string();
    assert!(err.contains("PX4") && !err.contains('\n'), "{err}");
}
