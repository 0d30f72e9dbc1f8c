//! Plans as files for the tools that fly and map them: the formats of docs/FORMATS.md and
//! docs/FIELD.md (GeoJSON, QGroundControl plans, MAVLink waypoint files, KML), each one file
//! of this folder and one entry of [`FORMATS`]. A format turns a checked [`Flight`] (the
//! instance, its plan indexed against it, the local frame on the Earth and the flight
//! options) into named text files; the caller writes them.

pub mod geojson;
pub mod kml;
pub mod mission;
pub mod qgc;
pub mod wpl;

use crate::error::InputError;
use crate::eval::{evaluate_indexed, index_plan, Evaluation};
use crate::geo::LocalFrame;
use crate::model::{GeoOrigin, Instance, Point};
use crate::plan::Plan;
use crate::problem::{IndexedStop, Problem};
use crate::Violation;

/// What a format is, for the registry, the command line and the page.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FormatInfo {
    /// The name `--format` takes.
    pub name: &'static str,
    pub description: &'static str,
    /// Whether it writes one file per flying UAV (into a directory) rather than one.
    pub per_uav: bool,
    /// Whether it is flown: a plan the evaluator refuses is then refused, as a drone
    /// flying it could run out of battery on the way.
    pub flown: bool,
}

/// One file a format writes: its name (no directory) and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportFile {
    pub name: String,
    pub text: String,
}

/// An export format.
pub trait ExportFormat: Sync {
    fn info(&self) -> &'static FormatInfo;
    /// The format's own files of `flight`, or why there are none (one line); callers go
    /// through [`ExportFormat::export`].
    fn files(&self, flight: &Flight<'_>) -> Result<Vec<ExportFile>, InputError>;
    /// The files of `flight`; for a flown format ([`FormatInfo::flown`]) a plan the
    /// evaluator refuses is refused first.
    fn export(&self, flight: &Flight<'_>) -> Result<Vec<ExportFile>, InputError> {
        if self.info().flown {
            refuse_infeasible(flight, self.info().name)?;
        }
        self.files(flight)
    }
}

/// Every export format: adding one is a file of this folder and a line here.
pub const FORMATS: &[&dyn ExportFormat] = &[&geojson::GeoJson, &qgc::Qgc, &wpl::Wpl, &kml::Kml];

/// The format called `name`, or a one-line error naming those there are.
pub fn format(name: &str) -> Result<&'static dyn ExportFormat, InputError> {
    FORMATS
        .iter()
        .copied()
        .find(|f| f.info().name == name)
        .ok_or_else(|| {
            let known: Vec<&str> = FORMATS.iter().map(|f| f.info().name).collect();
            InputError::Other(format!(
                "unknown export format {name:?}: one of {}",
                known.join(", ")
            ))
        })
}

/// The autopilot firmware a QGroundControl plan is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Firmware {
    #[default]
    Px4,
    ArduPilot,
}

impl Firmware {
    /// MAVLink's `MAV_AUTOPILOT` number, as `.plan` files carry it.
    pub fn mav_autopilot(self) -> u32 {
        match self {
            Firmware::Px4 => 12,
            Firmware::ArduPilot => 3,
        }
    }
}

impl std::str::FromStr for Firmware {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "px4" => Ok(Firmware::Px4),
            "ardupilot" | "apm" => Ok(Firmware::ArduPilot),
            _ => Err(InputError::Other(format!(
                "unknown firmware {s:?}: px4 or ardupilot"
            ))),
        }
    }
}

/// Where the files lie on the Earth and how the missions fly (docs/FIELD.md's options, with
/// its defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportOptions {
    /// The depot's longitude and latitude, over the instance's own origin.
    pub origin: Option<GeoOrigin>,
    /// GeoJSON: one layer alone (a Shapefile's one geometry type and short names).
    pub layer: Option<crate::geojson_export::Layer>,
    /// Flight altitude above the take-off point, metres.
    pub altitude_m: f64,
    /// Added per UAV (UAV `k` flies `altitude_m + k * altitude_step_m`), metres.
    pub altitude_step_m: f64,
    /// The seeder's servo output.
    pub servo_channel: u32,
    /// The servo's PWM that opens the seeder, microseconds.
    pub pwm_open_us: u32,
    /// The servo's PWM that closes it.
    pub pwm_closed_us: u32,
    pub firmware: Firmware,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            origin: None,
            layer: None,
            altitude_m: 10.0,
            altitude_step_m: 2.0,
            servo_channel: 9,
            pwm_open_us: 1900,
            pwm_closed_us: 1100,
            firmware: Firmware::Px4,
        }
    }
}

/// The highest altitude a mission may fly at, metres: drones of this kind fly low, and a
/// larger number is a typing slip (a mission to 10 km would be flown as written).
pub const MOST_ALTITUDE_M: f64 = 500.0;
/// Servo PWM values a mission may carry, microseconds.
pub const PWM_RANGE_US: std::ops::RangeInclusive<u32> = 500..=2500;
/// Servo outputs a mission may name (MAVLink's `DO_SET_SERVO` instance).
pub const SERVO_CHANNELS: std::ops::RangeInclusive<u32> = 1..=16;

impl ExportOptions {
    /// Refuses options no drone should fly, in one line.
    pub fn check(&self, uavs: usize) -> Result<(), InputError> {
        let highest = self.altitude_of(uavs.saturating_sub(1));
        let refuse = |what: String| Err(InputError::Other(what));
        if !(self.altitude_m.is_finite() && self.altitude_m > 0.0) {
            return refuse(format!(
                "altitude {} m is not above the ground",
                self.altitude_m
            ));
        }
        if !(self.altitude_step_m.is_finite() && self.altitude_step_m >= 0.0) {
            return refuse(format!(
                "altitude step {} m is not a height of 0 or more",
                self.altitude_step_m
            ));
        }
        if highest > MOST_ALTITUDE_M {
            return refuse(format!(
                "the highest UAV would fly at {highest} m, above the {MOST_ALTITUDE_M} m this export allows"
            ));
        }
        if !SERVO_CHANNELS.contains(&self.servo_channel) {
            return refuse(format!(
                "servo channel {} is not one of {} to {}",
                self.servo_channel,
                SERVO_CHANNELS.start(),
                SERVO_CHANNELS.end()
            ));
        }
        for (what, pwm) in [("open", self.pwm_open_us), ("closed", self.pwm_closed_us)] {
            if !PWM_RANGE_US.contains(&pwm) {
                return refuse(format!(
                    "seeder {what} PWM {pwm} us is not from {} to {} us",
                    PWM_RANGE_US.start(),
                    PWM_RANGE_US.end()
                ));
            }
        }
        Ok(())
    }

    /// The altitude UAV `uav` flies at.
    pub fn altitude_of(&self, uav: usize) -> f64 {
        self.altitude_m + self.altitude_step_m * uav as f64
    }
}

/// A plan checked for export: its routes indexed against the instance, the frame that
/// georeferences them, and the options.
#[derive(Debug)]
pub struct Flight<'a> {
    pub instance: &'a Instance,
    pub plan: &'a Plan,
    pub problem: Problem<'a>,
    /// One route of (region index, circles) per UAV.
    pub routes: Vec<Vec<IndexedStop>>,
    /// The evaluator's verdict on the plan: its metrics, and what it refuses (a flown
    /// format refuses the plan then).
    pub evaluation: Evaluation,
    pub origin: GeoOrigin,
    pub frame: LocalFrame,
    pub options: ExportOptions,
}

impl<'a> Flight<'a> {
    /// Checks `plan` against `instance` for export: an origin (the options' or the
    /// instance's) that is a longitude and latitude, options a drone can fly, and a plan
    /// whose routes and regions are the instance's.
    pub fn new(
        instance: &'a Instance,
        plan: &'a Plan,
        options: ExportOptions,
    ) -> Result<Self, InputError> {
        let origin = options.origin.or(instance.origin).ok_or_else(|| {
            InputError::Other(
                "the instance has no origin (lon, lat): exported files are on the Earth, not in local metres; give one with --origin LON,LAT".to_string(),
            )
        })?;
        check_origin(origin)?;
        options.check(instance.fleet.uavs)?;
        let problem = Problem::new(instance);
        let (routes, violations) = index_plan(instance, plan);
        let evaluation = evaluate_indexed(&problem, &routes, violations, 0.0);
        let misfit = evaluation.violations.iter().find(|v| {
            matches!(
                v,
                Violation::UnknownRegion { .. }
                    | Violation::UavIndex { .. }
                    | Violation::RouteCount { .. }
                    | Violation::RepeatedRegion { .. }
            )
        });
        if let Some(v) = misfit {
            return Err(InputError::Other(format!(
                "the plan does not fit the instance: {v}"
            )));
        }
        Ok(Flight {
            instance,
            plan,
            problem,
            routes,
            evaluation,
            origin,
            frame: LocalFrame::new(origin),
            options,
        })
    }

    /// `[lon, lat]` of a local point.
    pub fn lon_lat(&self, p: Point) -> [f64; 2] {
        self.frame.to_lon_lat(p)
    }

    /// The UAVs that fly (have a stop), in order.
    pub fn flying(&self) -> impl Iterator<Item = (usize, &[IndexedStop])> + '_ {
        self.routes
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.is_empty())
            .map(|(u, r)| (u, r.as_slice()))
    }

    /// The base of this flight's file names: the instance's name, made safe for a file.
    pub fn file_stem(&self) -> String {
        file_name_safe(&self.instance.name)
    }

    /// The UAV (the first) and circles that serve each region, `None` where none does.
    pub fn served(&self) -> Vec<Option<(usize, u32)>> {
        served_by(self.instance.regions.len(), &self.routes)
    }
}

/// The UAV (the first) and circles that serve each of `regions` regions in `routes`, `None`
/// where none does: what the map exports colour and describe each region by.
pub fn served_by(regions: usize, routes: &[Vec<IndexedStop>]) -> Vec<Option<(usize, u32)>> {
    let mut served = vec![None; regions];
    for (uav, route) in routes.iter().enumerate() {
        for &(s, n) in route {
            served[s].get_or_insert((uav, n));
        }
    }
    served
}

/// Refuses an origin that is not a longitude and latitude ([`GeoOrigin::problem`]: the
/// same rule for files and flags).
pub fn check_origin(origin: GeoOrigin) -> Result<(), InputError> {
    origin.check().map(|_| ()).map_err(InputError::Other)
}

/// `text` as a file name on every system: ASCII letters, digits and `-_.+` kept, every
/// other character `_`; `sward` when nothing is left. The page's downloads use it too.
pub fn file_name_safe(text: &str) -> String {
    let safe: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '+') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() {
        "sward".to_string()
    } else {
        safe
    }
}

/// Refuses a plan that the evaluator does not accept, for a flown format.
fn refuse_infeasible(flight: &Flight<'_>, format: &str) -> Result<(), InputError> {
    match flight.evaluation.violations.first() {
        None => Ok(()),
        Some(v) => Err(InputError::Other(format!(
            "cannot write {format} missions for a plan the evaluator refuses ({v}): a drone could not fly it"
        ))),
    }
}

#[cfg(test)]
mod tests;
