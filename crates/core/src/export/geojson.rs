//! The GeoJSON export of docs/FORMATS.md (RFC 7946): depot, landing site, regions, the
//! no-fly zones and the boundary, one `LineString` per flying UAV (through its legs'
//! corners) and one `Point` per stop, in WGS84 `[lon, lat]` with at
//! most 7 decimals, exterior rings closed and counter-clockwise, simplestyle properties.
//!
//! For GIS tools (docs/FIELD.md's issue: GDAL, shapely, QGIS): every feature has a `name` and
//! a `title`; regions without polygons carry `marker-color` as points do; lines and
//! polygons that cross the antimeridian are cut there (RFC 7946 3.1.9) into
//! `MultiLineString`s and `MultiPolygon`s; and [`Layer`] picks one kind of feature with
//! one kind of geometry and property names of at most ten characters, which a Shapefile
//! holds whole.
//!
//! [`GeoJson`] is this writer as an export format: one `FeatureCollection` of the plan.

use geojson::{Feature, FeatureCollection, Geometry, JsonObject, JsonValue};
use serde_json::json;

use super::flight::{
    check_origin, file_name_safe, served_by, ExportFile, ExportFormat, Flight, FormatInfo,
};
use super::options::Layer;
use crate::error::InputError;
use crate::eval::{index_plan, metrics_of, UavMetrics, Violation};
use crate::geo::LocalFrame;
use crate::model::{GeoOrigin, Instance, Point, Region};
use crate::plan::Plan;
use crate::problem::{IndexedStop, Problem};
use crate::shape::counter_clockwise;
use crate::style::{degradation_colour, uav_colour};

/// Rounds a coordinate to 7 decimals (about 1 cm), as docs/FORMATS.md asks.
fn round7(v: f64) -> f64 {
    (v * 1e7).round() / 1e7
}

pub(super) fn position(frame: &LocalFrame, p: Point) -> Vec<f64> {
    let [lon, lat] = frame.to_lon_lat(p);
    vec![round7(lon), round7(lat)]
}

/// A property's name in a [`Layer`]: at most ten characters, as a Shapefile's fields.
fn short_name(key: &str) -> &str {
    match key {
        "degradation" => "degrad",
        "circles_planned" => "planned",
        "fill-opacity" => "fill_opac",
        "stroke-width" => "stroke_w",
        "stroke-opacity" => "stroke_op",
        "marker-color" => "marker_col",
        "marker-size" => "marker_siz",
        "marker-symbol" => "marker_sym",
        "energy_left_j" => "energy_lft",
        other => other,
    }
}

/// Longitudes of a line made continuous (no jump of more than 180 degrees between
/// neighbours), so that a line across the antimeridian runs past 180 (or -180).
fn unwrapped(line: &[Vec<f64>]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(line.len());
    for p in line {
        let mut lon = p[0];
        if let Some(prev) = out.last() {
            while lon - prev[0] > 180.0 {
                lon -= 360.0;
            }
            while lon - prev[0] < -180.0 {
                lon += 360.0;
            }
        }
        out.push([lon, p[1]]);
    }
    out
}

/// A longitude back into [-180, 180], keeping 180 and -180 as they are.
fn wrapped(lon: f64) -> f64 {
    if lon > 180.0 {
        lon - 360.0
    } else if lon < -180.0 {
        lon + 360.0
    } else {
        lon
    }
}

/// The point where segment `a`-`b` (unwrapped) meets longitude `at`.
fn crossing(a: [f64; 2], b: [f64; 2], at: f64) -> [f64; 2] {
    let t = (at - a[0]) / (b[0] - a[0]);
    [at, a[1] + t * (b[1] - a[1])]
}

/// A line cut at the antimeridian: its parts, each within [-180, 180].
pub(super) fn split_line(line: Vec<Vec<f64>>) -> Vec<Vec<Vec<f64>>> {
    // Which side of the cut an unwrapped longitude lies: beyond 180, beyond -180, within.
    let side = |x: f64| {
        if x > 180.0 {
            1
        } else if x < -180.0 {
            -1
        } else {
            0
        }
    };
    let points = unwrapped(&line);
    let mut parts = Vec::new();
    let mut current: Vec<Vec<f64>> = Vec::new();
    for (k, &p) in points.iter().enumerate() {
        if k > 0 {
            let a = points[k - 1];
            if side(a[0]) != side(p[0]) {
                let at = if a[0].max(p[0]) > 180.0 {
                    180.0
                } else {
                    -180.0
                };
                let c = crossing(a, p, at);
                current.push(wrapped_position(c, side(a[0])));
                parts.push(std::mem::take(&mut current));
                current.push(wrapped_position(c, side(p[0])));
            }
        }
        current.push(vec![round7(wrapped(p[0])), p[1]]);
    }
    parts.push(current);
    parts.retain(|part| part.len() >= 2);
    parts
}

/// A crossing point on the antimeridian as the part on `side` (1: beyond 180, -1: beyond
/// -180, 0: within) writes it.
fn wrapped_position(c: [f64; 2], side: i32) -> Vec<f64> {
    let lon = match side {
        1 => -180.0,
        -1 => 180.0,
        _ => c[0],
    };
    vec![lon, round7(c[1])]
}

/// A closed ring cut at the antimeridian: the closed rings of its parts on each side (a
/// ring that does not cross comes back whole). Each part is the ring clipped to one side
/// of the cut (Sutherland and Hodgman), so a field's ring, which is simple, gives one
/// part a side.
pub(super) fn split_ring(ring: Vec<Vec<f64>>) -> Vec<Vec<Vec<f64>>> {
    let points = unwrapped(&ring);
    let (lo, hi) = points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p[0]), hi.max(p[0]))
        });
    let cut = if hi > 180.0 {
        180.0
    } else if lo < -180.0 {
        -180.0
    } else {
        return vec![ring];
    };
    let clip = |keep_below: bool| -> Vec<Vec<f64>> {
        let inside = |p: [f64; 2]| if keep_below { p[0] <= cut } else { p[0] >= cut };
        let mut out: Vec<[f64; 2]> = Vec::new();
        // The ring is closed: its last point repeats the first.
        for w in points.windows(2) {
            let (a, b) = (w[0], w[1]);
            match (inside(a), inside(b)) {
                (true, true) => out.push(b),
                (true, false) => out.push(crossing(a, b, cut)),
                (false, true) => {
                    out.push(crossing(a, b, cut));
                    out.push(b);
                }
                (false, false) => {}
            }
        }
        let shift = if keep_below == (cut > 0.0) {
            0.0
        } else if cut > 0.0 {
            -360.0
        } else {
            360.0
        };
        let mut ring: Vec<Vec<f64>> = out
            .iter()
            .map(|p| vec![round7(p[0] + shift), round7(p[1])])
            .collect();
        if let Some(first) = ring.first().cloned() {
            if ring.last() != Some(&first) {
                ring.push(first);
            }
        }
        ring
    };
    [clip(true), clip(false)]
        .into_iter()
        .filter(|r| r.len() >= 4)
        .collect()
}

/// A line's geometry: a `LineString`, or a `MultiLineString` where it crosses the
/// antimeridian.
fn line_geometry(line: Vec<Vec<f64>>) -> Geometry {
    let mut parts = split_line(line);
    if parts.len() == 1 {
        Geometry::new_line_string(parts.remove(0))
    } else {
        Geometry::new_multi_line_string(parts)
    }
}

/// A polygon's geometry: a `Polygon`, or a `MultiPolygon` where it crosses the
/// antimeridian.
fn polygon_geometry(ring: Vec<Vec<f64>>) -> Geometry {
    let mut parts = split_ring(ring);
    if parts.len() == 1 {
        Geometry::new_polygon(vec![parts.remove(0)])
    } else {
        Geometry::new_multi_polygon(parts.into_iter().map(|r| vec![r]))
    }
}

fn feature(geometry: Geometry, properties: JsonValue) -> Feature {
    let properties: Option<JsonObject> = match properties {
        JsonValue::Object(map) => Some(map),
        _ => None,
    };
    Feature {
        geometry: Some(geometry),
        properties,
        ..Feature::default()
    }
}

/// Exports a plan as a GeoJSON `FeatureCollection`. `origin` overrides the instance's.
/// Unknown regions in the plan are refused; other violations are exported as they are
/// (the evaluator reports them).
pub fn export(
    instance: &Instance,
    plan: &Plan,
    origin: Option<GeoOrigin>,
) -> Result<FeatureCollection, InputError> {
    export_layer(instance, plan, origin, None)
}

/// [`export`], or only the features of `layer` with short property names.
pub fn export_layer(
    instance: &Instance,
    plan: &Plan,
    origin: Option<GeoOrigin>,
    layer: Option<Layer>,
) -> Result<FeatureCollection, InputError> {
    let origin = origin.or(instance.origin).ok_or_else(|| {
        InputError::Other(
            "the instance has no origin (lon, lat): GeoJSON has no local frames; give one with --origin LON,LAT".to_string(),
        )
    })?;
    check_origin(origin)?;
    let problem = Problem::new(instance);
    let (routes, violations) = index_plan(instance, plan);
    if let Some(v) = violations
        .iter()
        .find(|v| matches!(v, Violation::UnknownRegion { .. }))
    {
        return Err(InputError::Other(format!("cannot export: {v}")));
    }
    let metrics = metrics_of(&problem, &routes, 0.0);
    let frame = LocalFrame::new(origin);
    let wanted = |kind: Layer| layer.is_none_or(|l| l == kind);
    let mut shown: Vec<Shown> = Vec::new();
    if wanted(Layer::Stops) {
        shown.extend(ends(&frame, instance));
    }
    let served = served_by(instance.regions.len(), &routes);
    for (region, served) in instance.regions.iter().zip(served) {
        shown.extend(region_feature(&frame, region, served, layer));
    }
    if wanted(Layer::Airspace) {
        shown.extend(airspace_features(&frame, instance));
    }
    for (uav, route) in routes.iter().enumerate() {
        if route.is_empty() {
            continue;
        }
        if wanted(Layer::Routes) {
            shown.push(route_feature(
                &frame,
                &problem,
                uav,
                route,
                &metrics.uavs[uav],
            ));
        }
        if wanted(Layer::Stops) {
            shown.extend(stop_features(&frame, &problem, instance, uav, route));
        }
    }
    let features: Vec<Feature> = shown
        .into_iter()
        .map(|(geometry, properties)| feature(geometry, shortened(layer, properties)))
        .collect();
    let mut collection = FeatureCollection::new(features);
    let feasible = violations.is_empty()
        && metrics
            .uavs
            .iter()
            .all(|u| problem.energy_fits(u.energy_j) && problem.payload_fits(u.payload_kg));
    let mut meta = JsonObject::new();
    meta.insert(
        "sward".to_string(),
        json!({
            "instance": instance.name, "planner": plan.planner,
            "objective": metrics.objective, "circles": metrics.circles,
            "feasible": feasible,
            "origin": {"lon": origin.lon, "lat": origin.lat},
            "layer": layer.map(Layer::name),
        }),
    );
    collection.foreign_members = Some(meta);
    Ok(collection)
}

/// A feature's geometry and properties, before [`feature`] makes one of them.
type Shown = (Geometry, JsonValue);

/// `properties` with a [`Layer`]'s short names, or as they are for the whole export.
fn shortened(layer: Option<Layer>, properties: JsonValue) -> JsonValue {
    match (layer, properties) {
        (Some(_), JsonValue::Object(map)) => JsonValue::Object(
            map.into_iter()
                .map(|(k, v)| (short_name(&k).to_string(), v))
                .collect(),
        ),
        (_, properties) => properties,
    }
}

/// The depot, and the landing site where the instance has one.
fn ends(frame: &LocalFrame, instance: &Instance) -> Vec<Shown> {
    let mut ends = vec![(
        Geometry::new_point(position(frame, Point::ORIGIN)),
        json!({"kind": "depot", "name": "depot", "title": "Depot: every UAV takes off here",
               "marker-color": "#222222", "marker-symbol": "airport"}),
    )];
    if let Some(l) = instance.landing {
        ends.push((
            Geometry::new_point(position(frame, l)),
            json!({"kind": "landing", "name": "landing site", "title": "Landing site: every UAV lands here",
                   "marker-color": "#555555", "marker-symbol": "triangle"}),
        ));
    }
    ends
}

/// A region as `layer` shows it (`served`: the UAV that serves it and its circles): its
/// polygon, or a point where it has none or the layer asks for points; `None` where the
/// layer leaves it out.
fn region_feature(
    frame: &LocalFrame,
    r: &Region,
    served: Option<(usize, u32)>,
    layer: Option<Layer>,
) -> Option<Shown> {
    let fill = degradation_colour(r.degradation, r.is_eligible());
    let (uav, planned) = match served {
        Some((u, n)) => (json!(u), n),
        None => (JsonValue::Null, 0),
    };
    let title = match served {
        Some((u, n)) => format!(
            "Region {}: degradation {:.2}, {n} of {} circles by UAV {u}",
            r.id, r.degradation, r.circles
        ),
        None => format!(
            "Region {}: degradation {:.2}, {} circles, not planned",
            r.id, r.degradation, r.circles
        ),
    };
    let stroke = served.map_or("#666666", |(u, _)| uav_colour(u));
    let mut props = json!({
        "kind": "region", "id": r.id, "name": format!("Region {}", r.id), "title": title,
        "degradation": r.degradation,
        "eligible": r.is_eligible(), "weight": r.weight(),
        "circles": r.circles, "circles_planned": planned, "uav": uav,
        "fill": fill, "fill-opacity": 0.55,
        "stroke": stroke, "stroke-width": 1.5,
    });
    let polygon = r.polygon.as_ref().filter(|poly| poly.len() >= 3);
    let as_point = |mut props: JsonValue| {
        // Point renderers read `marker-color`, not `fill`.
        props["marker-color"] = json!(fill);
        (Geometry::new_point(position(frame, r.position())), props)
    };
    match (polygon, layer) {
        (_, Some(Layer::RegionPoints)) => Some(as_point(props)),
        (Some(poly), None | Some(Layer::Regions)) => Some((ring_geometry(frame, poly), props)),
        (None, None) => {
            props["marker-size"] = json!("medium");
            Some(as_point(props))
        }
        _ => None,
    }
}

/// A ring of the local frame as a closed counter-clockwise GeoJSON ring's geometry.
fn ring_geometry(frame: &LocalFrame, ring: &[[f64; 2]]) -> Geometry {
    let mut positions: Vec<Vec<f64>> = counter_clockwise(ring)
        .iter()
        .map(|&[x, y]| position(frame, Point::new(x, y)))
        .collect();
    positions.push(positions[0].clone());
    polygon_geometry(positions)
}

/// The no-fly zones (`"kind": "no-fly"`, with their id, name and margin) and the boundary
/// (`"kind": "boundary"`), docs/AIRSPACE.md.
fn airspace_features(frame: &LocalFrame, instance: &Instance) -> Vec<Shown> {
    let mut out: Vec<Shown> = instance
        .airspace
        .no_fly
        .iter()
        .map(|z| {
            (
                ring_geometry(frame, &z.polygon),
                json!({
                    "kind": "no-fly", "id": z.id, "name": z.label(),
                    "title": format!("No-fly zone {}", z.label()),
                    "margin_m": z.margin_m,
                    "fill": "#d62728", "fill-opacity": 0.35,
                    "stroke": "#d62728", "stroke-width": 2,
                }),
            )
        })
        .collect();
    if let Some(ring) = &instance.airspace.boundary {
        out.push((
            ring_geometry(frame, ring),
            json!({
                "kind": "boundary", "id": "boundary", "name": "boundary",
                "title": "Field boundary: the fleet flies inside it",
                "fill": "#000000", "fill-opacity": 0.0,
                "stroke": "#222222", "stroke-width": 2,
            }),
        ));
    }
    out
}

/// UAV `uav`'s route from the depot through its stops to the landing site, with its
/// metrics `um`.
fn route_feature(
    frame: &LocalFrame,
    problem: &Problem,
    uav: usize,
    route: &[IndexedStop],
    um: &UavMetrics,
) -> Shown {
    let line: Vec<Vec<f64>> = problem
        .route_line(route)
        .into_iter()
        .map(|p| position(frame, p))
        .collect();
    (
        line_geometry(line),
        json!({
            "kind": "route", "uav": uav, "name": format!("UAV {uav} route"),
            "title": format!("UAV {uav}: {} stops, {} circles", route.len(), um.circles),
            "stops": route.len(),
            "energy_j": um.energy_j, "energy_left_j": um.energy_left_j,
            "payload_kg": um.payload_kg, "length_m": um.length_m,
            "circles": um.circles, "mission_s": um.mission_s,
            "stroke": uav_colour(uav), "stroke-width": 3, "stroke-opacity": 0.9,
        }),
    )
}

/// UAV `uav`'s stops, in order.
fn stop_features(
    frame: &LocalFrame,
    problem: &Problem,
    instance: &Instance,
    uav: usize,
    route: &[IndexedStop],
) -> Vec<Shown> {
    route
        .iter()
        .enumerate()
        .map(|(order, stop)| {
            let id = &instance.regions[stop.region].id;
            let n = stop.circles;
            (
                Geometry::new_point(position(frame, problem.pos(stop.region))),
                json!({
                    "kind": "stop", "uav": uav, "order": order + 1,
                    "name": format!("UAV {uav} stop {}: {id}", order + 1),
                    "title": format!("UAV {uav}, stop {}: {n} circles of region {id}", order + 1),
                    "region": id, "circles": n,
                    "marker-color": uav_colour(uav), "marker-size": "small",
                }),
            )
        })
        .collect()
}

/// The export as a JSON string.
pub fn export_string(
    instance: &Instance,
    plan: &Plan,
    origin: Option<GeoOrigin>,
) -> Result<String, InputError> {
    export_layer_string(instance, plan, origin, None)
}

/// [`export_layer`] as a JSON string.
pub fn export_layer_string(
    instance: &Instance,
    plan: &Plan,
    origin: Option<GeoOrigin>,
    layer: Option<Layer>,
) -> Result<String, InputError> {
    let fc = export_layer(instance, plan, origin, layer)?;
    serde_json::to_string(&fc).map_err(|e| InputError::Other(e.to_string()))
}

/// The `geojson` format.
#[derive(Debug, Clone, Copy, Default)]
pub struct GeoJson;

/// What the format is, for the registry.
pub const INFO: FormatInfo = FormatInfo {
    name: "geojson",
    description: "GeoJSON (RFC 7946): regions, routes and stops in one FeatureCollection",
    per_uav: false,
    flown: false,
};

impl ExportFormat for GeoJson {
    fn info(&self) -> &'static FormatInfo {
        &INFO
    }

    fn files(&self, flight: &Flight<'_>) -> Result<Vec<ExportFile>, InputError> {
        let layer = flight.options.layer;
        let suffix = layer.map_or(String::new(), |l| format!("-{}", l.name()));
        Ok(vec![ExportFile {
            name: format!(
                "{}-{}{suffix}.geojson",
                flight.file_stem(),
                file_name_safe(&flight.plan.planner)
            ),
            text: export_layer_string(flight.instance, flight.plan, Some(flight.origin), layer)?,
        }])
    }
}
