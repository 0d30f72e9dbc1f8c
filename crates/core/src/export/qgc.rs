//! QGroundControl's plan file (`.plan`, docs/FIELD.md): its documented JSON, one file per flying
//! UAV, the mission of [`super::mission`] as `SimpleItem`s, the no-fly zones and the
//! boundary as its geofence (docs/AIRSPACE.md).

use serde_json::{json, Value};

use super::flight::{ExportFile, ExportFormat, Flight, FormatInfo};
use super::mission::{per_uav_files, Item};
use crate::error::InputError;

/// The `qgc` format.
#[derive(Debug, Clone, Copy, Default)]
pub struct Qgc;

/// What the format is, for the registry.
pub const INFO: FormatInfo = FormatInfo {
    name: "qgc",
    description: "QGroundControl plans (.plan), one per flying UAV",
    per_uav: true,
    flown: true,
};

/// MAVLink's `MAV_TYPE` of a multirotor of `rotors` rotors: quad-, hexa- or octorotor
/// (another count is written as a hexarotor, the paper's).
fn vehicle_type(rotors: u32) -> u32 {
    match rotors {
        3 => 15,
        4 => 2,
        8 => 14,
        _ => 13,
    }
}

impl ExportFormat for Qgc {
    fn info(&self) -> &'static FormatInfo {
        &INFO
    }

    fn files(&self, flight: &Flight<'_>) -> Result<Vec<ExportFile>, InputError> {
        Ok(per_uav_files(flight, "plan", |mission| {
            plan_text(flight, mission)
        }))
    }
}

/// The geofence of docs/AIRSPACE.md: each no-fly zone an exclusion polygon, the boundary
/// an inclusion one, `[lat, lon]` vertices, so that the autopilot enforces them.
fn geofence(flight: &Flight<'_>) -> Vec<Value> {
    let airspace = &flight.instance.airspace;
    let polygon = |ring: &[[f64; 2]], inclusion: bool| {
        let vertices: Vec<[f64; 2]> = ring
            .iter()
            .map(|&[x, y]| {
                let [lon, lat] = flight.lon_lat(crate::model::Point::new(x, y));
                [lat, lon]
            })
            .collect();
        json!({"inclusion": inclusion, "polygon": vertices, "version": 1})
    };
    airspace
        .no_fly
        .iter()
        .map(|z| polygon(&z.polygon, false))
        .chain(airspace.boundary.iter().map(|b| polygon(b, true)))
        .collect()
}

/// A `.plan` of `mission`.
fn plan_text(flight: &Flight<'_>, mission: &[Item]) -> String {
    let [lon, lat] = flight.lon_lat(flight.problem.depot);
    let speed = flight.instance.physics.speed_mps;
    // QGroundControl's altitude mode of the options' frame: relative to launch, or its
    // terrain frame.
    let altitude_mode = flight.options.altitude_frame.qgc_altitude_mode();
    let simple: Vec<Value> = mission
        .iter()
        .enumerate()
        .map(|(k, item)| {
            let altitude = if item.is_navigation() {
                item.params[6]
            } else {
                0.0
            };
            json!({
                "type": "SimpleItem",
                "autoContinue": true,
                "command": item.command,
                "doJumpId": k + 1,
                "frame": item.frame,
                "params": item.params,
                "Altitude": altitude,
                "AltitudeMode": altitude_mode,
                "AMSLAltAboveTerrain": null,
            })
        })
        .collect();
    let plan = json!({
        "fileType": "Plan",
        "version": 1,
        "groundStation": concat!("Sward ", env!("CARGO_PKG_VERSION")),
        "mission": {
            "version": 2,
            "firmwareType": flight.options.firmware.mav_autopilot(),
            "vehicleType": vehicle_type(flight.instance.physics.rotors),
            "cruiseSpeed": speed,
            "hoverSpeed": speed,
            "globalPlanAltitudeMode": altitude_mode,
            "plannedHomePosition": [lat, lon, 0.0],
            "items": simple,
        },
        "geoFence": {"version": 2, "circles": [], "polygons": geofence(flight)},
        "rallyPoints": {"version": 2, "points": []},
    });
    // The plan holds numbers (a NaN parameter, left as it is, written `null`) and
    // strings: it always serialises.
    serde_json::to_string_pretty(&plan).unwrap_or_default()
}
