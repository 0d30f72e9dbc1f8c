//! The GeoJSON export of FORMATS.md (RFC 7946): depot, landing site, regions, one
//! `LineString` per flying UAV and one `Point` per stop, in WGS84 `[lon, lat]` with at
//! most 7 decimals, exterior rings closed and counter-clockwise, simplestyle properties.

use geojson::{Feature, FeatureCollection, Geometry, JsonObject, JsonValue};
use serde_json::json;

use crate::error::InputError;
use crate::eval::{index_plan, metrics_of};
use crate::geo::LocalFrame;
use crate::model::{GeoOrigin, Instance, Point};
use crate::plan::Plan;
use crate::problem::Problem;
use crate::shape::counter_clockwise;
use crate::style::{degradation_colour, uav_colour};

/// Rounds a coordinate to 7 decimals (about 1 cm), as FORMATS.md asks.
fn round7(v: f64) -> f64 {
    (v * 1e7).round() / 1e7
}

fn position(frame: &LocalFrame, p: Point) -> Vec<f64> {
    let [lon, lat] = frame.to_lon_lat(p);
    vec![round7(lon), round7(lat)]
}

/// Twice the signed area of a ring, kept here for the callers that know it by this path;
/// the one implementation lives in [`crate::shape`].
pub use crate::shape::signed_area2;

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
    let origin = origin.or(instance.origin).ok_or_else(|| {
        InputError::Other(
            "the instance has no origin (lon, lat): GeoJSON has no local frames; give one with --origin LON,LAT".to_string(),
        )
    })?;
    if !(origin.lon.is_finite() && origin.lat.is_finite() && origin.lat.abs() < 90.0) {
        return Err(InputError::Other(format!(
            "origin ({}, {}) is not a longitude and latitude",
            origin.lon, origin.lat
        )));
    }
    let problem = Problem::new(instance);
    let (routes, violations) = index_plan(instance, plan);
    if let Some(v) = violations
        .iter()
        .find(|v| matches!(v, crate::Violation::UnknownRegion { .. }))
    {
        return Err(InputError::Other(format!("cannot export: {v}")));
    }
    let metrics = metrics_of(&problem, &routes, 0.0);
    let frame = LocalFrame::new(origin);
    let mut features = Vec::new();

    features.push(feature(
        Geometry::new_point(position(&frame, Point::ORIGIN)),
        json!({"kind": "depot", "name": "depot", "marker-color": "#222222", "marker-symbol": "airport"}),
    ));
    if let Some(l) = instance.landing {
        features.push(feature(
            Geometry::new_point(position(&frame, l)),
            json!({"kind": "landing", "name": "landing site", "marker-color": "#555555", "marker-symbol": "triangle"}),
        ));
    }

    let mut served: Vec<Option<(usize, u32)>> = vec![None; instance.regions.len()];
    for (uav, route) in routes.iter().enumerate() {
        for &(s, n) in route {
            served[s].get_or_insert((uav, n));
        }
    }
    for (i, r) in instance.regions.iter().enumerate() {
        let fill = degradation_colour(r.degradation, r.is_eligible());
        let (uav, planned) = match served[i] {
            Some((u, n)) => (json!(u), n),
            None => (JsonValue::Null, 0),
        };
        let props = json!({
            "kind": "region", "id": r.id, "degradation": r.degradation,
            "eligible": r.is_eligible(), "weight": r.weight(),
            "circles": r.circles, "circles_planned": planned, "uav": uav,
            "fill": fill, "fill-opacity": 0.55,
            "stroke": served[i].map_or("#666666", |(u, _)| uav_colour(u)), "stroke-width": 1.5,
        });
        let geometry = match &r.polygon {
            Some(poly) if poly.len() >= 3 => {
                let ring = counter_clockwise(poly);
                let mut positions: Vec<Vec<f64>> = ring
                    .iter()
                    .map(|&[x, y]| position(&frame, Point::new(x, y)))
                    .collect();
                positions.push(positions[0].clone());
                Geometry::new_polygon(vec![positions])
            }
            _ => Geometry::new_point(position(&frame, r.position())),
        };
        features.push(feature(geometry, props));
    }

    for (uav, route) in routes.iter().enumerate() {
        if route.is_empty() {
            continue;
        }
        let um = &metrics.uavs[uav];
        let mut line = vec![position(&frame, problem.depot)];
        line.extend(route.iter().map(|&(s, _)| position(&frame, problem.pos(s))));
        line.push(position(&frame, problem.landing));
        features.push(feature(
            Geometry::new_line_string(line),
            json!({
                "kind": "route", "uav": uav, "stops": route.len(),
                "energy_j": um.energy_j, "energy_left_j": um.energy_left_j,
                "payload_kg": um.payload_kg, "length_m": um.length_m,
                "circles": um.circles, "mission_s": um.mission_s,
                "stroke": uav_colour(uav), "stroke-width": 3, "stroke-opacity": 0.9,
            }),
        ));
        for (order, &(s, n)) in route.iter().enumerate() {
            features.push(feature(
                Geometry::new_point(position(&frame, problem.pos(s))),
                json!({
                    "kind": "stop", "uav": uav, "order": order + 1,
                    "region": instance.regions[s].id, "circles": n,
                    "marker-color": uav_colour(uav), "marker-size": "small",
                }),
            ));
        }
    }

    let mut collection = FeatureCollection::new(features);
    let mut meta = JsonObject::new();
    meta.insert(
        "sward".to_string(),
        json!({
            "instance": instance.name, "planner": plan.planner,
            "objective": metrics.objective, "circles": metrics.circles,
            "feasible": violations.is_empty() && metrics.uavs.iter().all(|u| problem.energy_fits(u.energy_j) && problem.payload_fits(u.payload_kg)),
            "origin": {"lon": origin.lon, "lat": origin.lat},
        }),
    );
    collection.foreign_members = Some(meta);
    Ok(collection)
}

/// The export as a JSON string.
pub fn export_string(
    instance: &Instance,
    plan: &Plan,
    origin: Option<GeoOrigin>,
) -> Result<String, InputError> {
    let fc = export(instance, plan, origin)?;
    serde_json::to_string(&fc).map_err(|e| InputError::Other(e.to_string()))
}
