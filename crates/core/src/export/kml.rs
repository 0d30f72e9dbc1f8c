//! OGC KML 2.2 (docs/FIELD.md): one `Document` with a folder of regions (polygons, or points
//! where no polygon is known) coloured by degradation, a folder of the no-fly zones and the
//! boundary, a folder per flying UAV with its route at its altitude (through its legs'
//! corners) and its stops in order, and the depot and landing site; every
//! placemark named, described in units for people, its figures in `ExtendedData`, its
//! style inline, so Google Earth and GIS programs show it alike.

use std::fmt::Write;

use super::flight::{file_name_safe, ExportFile, ExportFormat, Flight, FormatInfo};
use super::geojson::{position, split_line, split_ring};
use super::mission::hover_s;
use crate::error::InputError;
use crate::model::{Point, Region};
use crate::problem::IndexedStop;
use crate::shape::{circle_area_m2, counter_clockwise};
use crate::style::{degradation_colour, uav_colour};
use crate::units;

/// The `kml` format.
#[derive(Debug, Clone, Copy, Default)]
pub struct Kml;

/// What the format is, for the registry.
pub const INFO: FormatInfo = FormatInfo {
    name: "kml",
    description:
        "KML 2.2 for Google Earth and GIS programs: regions, a folder per UAV, styles inline",
    per_uav: false,
    flown: false,
};

impl ExportFormat for Kml {
    fn info(&self) -> &'static FormatInfo {
        &INFO
    }

    fn files(&self, flight: &Flight<'_>) -> Result<Vec<ExportFile>, InputError> {
        Ok(vec![ExportFile {
            name: format!(
                "{}-{}.kml",
                flight.file_stem(),
                file_name_safe(&flight.plan.planner)
            ),
            text: document(flight),
        }])
    }
}

/// `&`, `<`, `>`, `"` and `'` escaped for XML text and attributes, and each character
/// that XML 1.0 does not allow in a document at all, escaped or not (the control
/// characters but tab, line feed and carriage return, and U+FFFE and U+FFFF), written as
/// U+FFFD, the replacement character: any name gives well-formed XML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if c < ' ' || c == '\u{fffe}' || c == '\u{ffff}' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

/// A `#rrggbb` colour with `alpha` (0 to 1) as KML's `aabbggrr`.
pub fn kml_colour(rgb: &str, alpha: f64) -> String {
    let hex = rgb.trim_start_matches('#');
    let pair = |k: usize| hex.get(2 * k..2 * k + 2).unwrap_or("00");
    let a = (alpha.clamp(0.0, 1.0) * 255.0).round() as u8;
    format!("{a:02x}{}{}{}", pair(2), pair(1), pair(0)).to_ascii_lowercase()
}

/// `lon,lat,alt` with 7 decimals (about 1 cm).
fn coordinate(flight: &Flight<'_>, p: Point, altitude_m: f64) -> String {
    let [lon, lat] = flight.lon_lat(p);
    format!("{lon:.7},{lat:.7},{altitude_m:.1}")
}

/// The typed schemas of the placemarks' data (KML 2.2's `Schema`, which GDAL reads as
/// typed fields): per kind of placemark, each field's name and type.
const SCHEMAS: [(&str, &[(&str, &str)]); 5] = [
    (
        "region",
        &[
            ("id", "string"),
            ("degradation", "double"),
            ("eligible", "bool"),
            ("weight", "double"),
            ("circles", "int"),
            ("circles_planned", "int"),
            ("uav", "int"),
        ],
    ),
    (
        "route",
        &[
            ("uav", "int"),
            ("stops", "int"),
            ("circles", "int"),
            ("length_m", "double"),
            ("energy_j", "double"),
            ("payload_kg", "double"),
            ("mission_s", "double"),
            ("altitude_m", "double"),
        ],
    ),
    (
        "stop",
        &[
            ("uav", "int"),
            ("order", "int"),
            ("region", "string"),
            ("circles", "int"),
            ("hover_s", "double"),
        ],
    ),
    (
        "zone",
        &[("kind", "string"), ("id", "string"), ("margin_m", "double")],
    ),
    ("boundary", &[("kind", "string")]),
];

/// The `<Schema>` declarations of [`SCHEMAS`], at the document's head.
fn schemas() -> String {
    let mut out = String::new();
    for (schema, fields) in SCHEMAS {
        let _ = write!(out, "<Schema name=\"{schema}\" id=\"{schema}\">");
        for (name, kind) in fields {
            let _ = write!(out, "<SimpleField name=\"{name}\" type=\"{kind}\"/>");
        }
        out.push_str("</Schema>\n");
    }
    out
}

/// `<ExtendedData>` of `(name, value)` pairs as typed `SimpleData` of `schema` (one of
/// [`SCHEMAS`]); an empty value is left out (a null, not an empty number).
fn extended(schema: &str, data: &[(&str, String)]) -> String {
    let mut out = format!("<ExtendedData><SchemaData schemaUrl=\"#{schema}\">");
    for (name, value) in data.iter().filter(|(_, value)| !value.is_empty()) {
        let _ = write!(
            out,
            "<SimpleData name=\"{}\">{}</SimpleData>",
            escape(name),
            escape(value)
        );
    }
    out.push_str("</SchemaData></ExtendedData>");
    out
}

/// One placemark, its elements in KML 2.2's order.
fn placemark(name: &str, description: &str, style: &str, data: &str, geometry: &str) -> String {
    format!(
        "<Placemark><name>{}</name><description>{}</description>{style}{data}{geometry}</Placemark>\n",
        escape(name),
        escape(description)
    )
}

/// A point's style: Google Earth's round icon in `colour`. The icon is named, not left
/// to the viewer: GDAL's LIBKML driver refuses an `IconStyle` with a colour and no `Icon`.
fn point_style(colour: &str) -> String {
    format!(
        "<Style><IconStyle><color>{}</color><Icon><href>{POINT_ICON}</href></Icon></IconStyle></Style>",
        kml_colour(colour, 1.0)
    )
}

/// The icon of every point: Google Earth's own round placemark.
const POINT_ICON: &str = "http://maps.google.com/mapfiles/kml/shapes/placemark_circle.png";

/// The whole document: its name and summary, a folder of regions, a folder per flying
/// UAV, and the depot and landing site.
fn document(flight: &Flight<'_>) -> String {
    let circle_m2 = circle_area_m2(flight.instance.physics.circle_radius_m);
    let mut kml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n",
    );
    kml.push_str(&heading(flight));
    kml.push_str(&schemas());
    kml.push_str("<Folder><name>Regions</name>\n");
    for (region, served) in flight.instance.regions.iter().zip(flight.served()) {
        kml.push_str(&region_placemark(flight, region, served, circle_m2));
    }
    kml.push_str("</Folder>\n");
    kml.push_str(&airspace_folder(flight));
    for (uav, route) in flight.flying() {
        kml.push_str(&uav_folder(flight, uav, route, circle_m2));
    }
    kml.push_str(&ends(flight));
    kml.push_str("</Document>\n</kml>\n");
    kml
}

/// The document's name and its summary of the plan, one line.
fn heading(flight: &Flight<'_>) -> String {
    let instance = flight.instance;
    let metrics = &flight.evaluation.metrics;
    format!(
        "<name>{}</name><description>{}</description>\n",
        escape(&format!("{} with {}", instance.name, flight.plan.planner)),
        escape(&format!(
            "Objective {:.2}; {} circles restored, {}; seed {}; {} UAVs, {} flying",
            metrics.objective,
            units::grouped(metrics.circles as f64, 0),
            units::area(metrics.area_m2),
            units::seed(metrics.seed_kg(), metrics.area_m2),
            instance.fleet.uavs,
            flight.flying().count(),
        ))
    )
}

/// A region's placemark: its polygon (or point), coloured by degradation and outlined in
/// the colour of the UAV that serves it (`served`: the UAV and its circles).
fn region_placemark(
    flight: &Flight<'_>,
    region: &Region,
    served: Option<(usize, u32)>,
    circle_m2: f64,
) -> String {
    let eligible = region.is_eligible();
    let (planned, by) = match served {
        Some((u, n)) => (n, Some(u)),
        None => (0, None),
    };
    let description = format!(
        "Degradation {:.2}{}; {} circles on offer ({}); {}",
        region.degradation,
        if eligible {
            ""
        } else {
            ", outside the restorable band"
        },
        region.circles,
        units::area(f64::from(region.circles) * circle_m2),
        match by {
            Some(u) => format!(
                "{planned} planned by UAV {u} ({}, {})",
                units::area(f64::from(planned) * circle_m2),
                units::duration(hover_s(flight, planned))
            ),
            None => "not planned".to_string(),
        }
    );
    let data = extended(
        "region",
        &[
            ("id", region.id.clone()),
            ("degradation", region.degradation.to_string()),
            // XML Schema's boolean as 1 or 0, which GDAL reads as the integer it maps `bool` to.
            ("eligible", if eligible { "1" } else { "0" }.to_string()),
            ("weight", region.weight().to_string()),
            ("circles", region.circles.to_string()),
            ("circles_planned", planned.to_string()),
            ("uav", by.map_or(String::new(), |u| u.to_string())),
        ],
    );
    let fill = degradation_colour(region.degradation, eligible);
    let stroke = by.map_or("#666666", uav_colour);
    let (style, geometry) = region_shape(flight, region, &fill, stroke);
    placemark(
        &format!("Region {}", region.id),
        &description,
        &style,
        &data,
        &geometry,
    )
}

/// A ring of the local frame as a KML `Polygon` on the ground, counter-clockwise and
/// closed.
fn ring_polygon(flight: &Flight<'_>, ring: &[[f64; 2]]) -> String {
    let mut positions: Vec<Vec<f64>> = counter_clockwise(ring)
        .iter()
        .map(|&[x, y]| position(&flight.frame, Point::new(x, y)))
        .collect();
    positions.push(positions[0].clone());
    // Cut at the antimeridian as the GeoJSON is (each part within [-180, 180]).
    let parts: Vec<String> = split_ring(positions)
        .into_iter()
        .map(|part| {
            format!(
                "<Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon>",
                lon_lat_text(&part, 0.0)
            )
        })
        .collect();
    multi(parts)
}

/// `lon,lat,alt` of each `[lon, lat]` position, 7 decimals, space-separated.
fn lon_lat_text(positions: &[Vec<f64>], altitude_m: f64) -> String {
    positions
        .iter()
        .map(|p| format!("{:.7},{:.7},{altitude_m:.1}", p[0], p[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One geometry, or several in a `MultiGeometry`.
fn multi(mut parts: Vec<String>) -> String {
    if parts.len() == 1 {
        parts.remove(0)
    } else {
        format!("<MultiGeometry>{}</MultiGeometry>", parts.concat())
    }
}

/// The no-fly zones (`kind` `no-fly`, their id, name and margin) and the boundary
/// (`kind` `boundary`) in a folder of their own (docs/AIRSPACE.md); nothing on an open
/// field.
fn airspace_folder(flight: &Flight<'_>) -> String {
    let airspace = &flight.instance.airspace;
    if airspace.is_open() {
        return String::new();
    }
    let mut folder = String::from("<Folder><name>Airspace</name>\n");
    let style = |stroke: &str, fill_alpha: f64| {
        format!(
            "<Style><LineStyle><color>{}</color><width>2</width></LineStyle><PolyStyle><color>{}</color></PolyStyle></Style>",
            kml_colour(stroke, 1.0),
            kml_colour(stroke, fill_alpha)
        )
    };
    for zone in &airspace.no_fly {
        let margin = zone.margin_m.map_or_else(String::new, |m| m.to_string());
        let description = match zone.margin_m {
            Some(m) => format!("No-fly zone, a margin of {} included", units::length(m)),
            None => "No-fly zone".to_string(),
        };
        folder.push_str(&placemark(
            &format!("No-fly zone {}", zone.label()),
            &description,
            &style("#d62728", 0.35),
            &extended(
                "zone",
                &[
                    ("kind", "no-fly".to_string()),
                    ("id", zone.id.clone()),
                    ("margin_m", margin),
                ],
            ),
            &ring_polygon(flight, &zone.polygon),
        ));
    }
    if let Some(ring) = &airspace.boundary {
        folder.push_str(&placemark(
            "Field boundary",
            "The fleet flies inside it",
            &style("#222222", 0.0),
            &extended("boundary", &[("kind", "boundary".to_string())]),
            &ring_polygon(flight, ring),
        ));
    }
    folder.push_str("</Folder>\n");
    folder
}

/// A region's style and geometry: its polygon counter-clockwise where it has one of three
/// vertices or more, else a point at its position.
fn region_shape(
    flight: &Flight<'_>,
    region: &Region,
    fill: &str,
    stroke: &str,
) -> (String, String) {
    match &region.polygon {
        Some(poly) if poly.len() >= 3 => (
            format!(
                "<Style><LineStyle><color>{}</color><width>1.5</width></LineStyle><PolyStyle><color>{}</color></PolyStyle></Style>",
                kml_colour(stroke, 1.0),
                kml_colour(fill, 0.55)
            ),
            ring_polygon(flight, poly),
        ),
        _ => (
            point_style(fill),
            format!(
                "<Point><coordinates>{}</coordinates></Point>",
                coordinate(flight, region.position(), 0.0)
            ),
        ),
    }
}

/// UAV `uav`'s folder: its route at its altitude, then its stops in order.
fn uav_folder(flight: &Flight<'_>, uav: usize, route: &[IndexedStop], circle_m2: f64) -> String {
    let mut folder = format!("<Folder><name>UAV {uav}</name>\n");
    folder.push_str(&route_placemark(flight, uav, route, circle_m2));
    for (k, stop) in route.iter().enumerate() {
        folder.push_str(&stop_placemark(flight, uav, k, *stop, circle_m2));
    }
    folder.push_str("</Folder>\n");
    folder
}

/// The line UAV `uav` flies, from the depot through its stops to the landing site, with
/// its figures.
fn route_placemark(
    flight: &Flight<'_>,
    uav: usize,
    route: &[IndexedStop],
    circle_m2: f64,
) -> String {
    let problem = &flight.problem;
    let used = &flight.evaluation.metrics.uavs[uav];
    let altitude = flight.options.altitude_of(uav);
    let line: Vec<Vec<f64>> = problem
        .route_line(route)
        .into_iter()
        .map(|p| position(&flight.frame, p))
        .collect();
    let geometry = multi(
        split_line(line)
            .into_iter()
            .map(|part| {
                format!(
                    "<LineString><altitudeMode>relativeToGround</altitudeMode><coordinates>{}</coordinates></LineString>",
                    lon_lat_text(&part, altitude)
                )
            })
            .collect(),
    );
    let description = format!(
        "{} stops, {} circles; {} at {altitude} m; {}; energy {}; seed {}",
        route.len(),
        units::grouped(used.circles as f64, 0),
        units::length(used.length_m),
        units::duration(used.mission_s),
        units::battery(used.energy_j, problem.battery_j),
        units::seed(used.payload_kg, used.circles as f64 * circle_m2),
    );
    placemark(
        &format!("UAV {uav} route"),
        &description,
        &format!(
            "<Style><LineStyle><color>{}</color><width>3</width></LineStyle></Style>",
            kml_colour(uav_colour(uav), 0.9)
        ),
        &extended(
            "route",
            &[
                ("uav", uav.to_string()),
                ("stops", route.len().to_string()),
                ("circles", used.circles.to_string()),
                ("length_m", used.length_m.to_string()),
                ("energy_j", used.energy_j.to_string()),
                ("payload_kg", used.payload_kg.to_string()),
                ("mission_s", used.mission_s.to_string()),
                ("altitude_m", altitude.to_string()),
            ],
        ),
        &geometry,
    )
}

/// Stop `k` (from 0) of UAV `uav`: the circles it seeds there and its hover.
fn stop_placemark(
    flight: &Flight<'_>,
    uav: usize,
    k: usize,
    stop: IndexedStop,
    circle_m2: f64,
) -> String {
    let region = &flight.instance.regions[stop.region];
    let n = stop.circles;
    let altitude = flight.options.altitude_of(uav);
    placemark(
        &format!("UAV {uav} stop {}: {}", k + 1, region.id),
        &format!(
            "{n} circles ({}), hover {}",
            units::area(f64::from(n) * circle_m2),
            units::duration(hover_s(flight, n))
        ),
        &point_style(uav_colour(uav)),
        &extended("stop", &[
            ("uav", uav.to_string()),
            ("order", (k + 1).to_string()),
            ("region", region.id.clone()),
            ("circles", n.to_string()),
            ("hover_s", hover_s(flight, n).to_string()),
        ]),
        &format!(
            "<Point><altitudeMode>relativeToGround</altitudeMode><coordinates>{}</coordinates></Point>",
            coordinate(flight, flight.problem.pos(stop.region), altitude)
        ),
    )
}

/// The depot's placemark, and the landing site's where the instance has one.
fn ends(flight: &Flight<'_>) -> String {
    let problem = &flight.problem;
    let mut kml = placemark(
        "Depot",
        "Take-off: every UAV starts here",
        &point_style("#222222"),
        "",
        &format!(
            "<Point><coordinates>{}</coordinates></Point>",
            coordinate(flight, problem.depot, 0.0)
        ),
    );
    if flight.instance.landing.is_some() {
        kml.push_str(&placemark(
            "Landing site",
            "Every UAV lands here",
            &point_style("#555555"),
            "",
            &format!(
                "<Point><coordinates>{}</coordinates></Point>",
                coordinate(flight, problem.landing, 0.0)
            ),
        ));
    }
    kml
}
