//! The options of an export (docs/FIELD.md's, with its defaults): where the files lie on the
//! Earth, how the missions fly, the firmware a QGroundControl plan is for and the one
//! GeoJSON layer a Shapefile holds; and the limits a drone's options must keep to.

use crate::error::InputError;
use crate::model::GeoOrigin;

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

/// What the missions' altitudes are measured from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AltitudeFrame {
    /// Above the take-off point (`MAV_FRAME_GLOBAL_RELATIVE_ALT`, 3; QGroundControl's
    /// "relative to launch").
    #[default]
    Relative,
    /// Above the ground under the drone (`MAV_FRAME_GLOBAL_TERRAIN_ALT`, 10;
    /// QGroundControl's terrain frame): the autopilot needs the terrain's height there,
    /// from terrain data or a downward rangefinder (docs/MISSIONS.md).
    Terrain,
}

impl AltitudeFrame {
    /// The MAVLink frame of the navigation items.
    pub fn mav_frame(self) -> u32 {
        match self {
            AltitudeFrame::Relative => 3,
            AltitudeFrame::Terrain => 10,
        }
    }

    /// QGroundControl's `AltitudeMode` (its `AltMode` enum: 1 relative, 4 terrain frame).
    pub fn qgc_altitude_mode(self) -> u32 {
        match self {
            AltitudeFrame::Relative => 1,
            AltitudeFrame::Terrain => 4,
        }
    }
}

impl std::str::FromStr for AltitudeFrame {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "relative" => Ok(AltitudeFrame::Relative),
            "terrain" => Ok(AltitudeFrame::Terrain),
            _ => Err(InputError::Other(format!(
                "unknown altitude frame {s:?}: relative or terrain"
            ))),
        }
    }
}

/// One kind of feature alone, for formats that hold one geometry type a layer and short
/// field names (a Shapefile: ten characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layer {
    /// The regions that have polygons, as (Multi)Polygons.
    Regions,
    /// Every region as a Point at its centre.
    RegionPoints,
    /// The routes, as (Multi)LineStrings.
    Routes,
    /// The stops, the depot and the landing site, as Points.
    Stops,
    /// The no-fly zones and the boundary (docs/AIRSPACE.md), as (Multi)Polygons.
    Airspace,
}

impl Layer {
    pub const ALL: [Layer; 5] = [
        Layer::Regions,
        Layer::RegionPoints,
        Layer::Routes,
        Layer::Stops,
        Layer::Airspace,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Layer::Regions => "regions",
            Layer::RegionPoints => "region-points",
            Layer::Routes => "routes",
            Layer::Stops => "stops",
            Layer::Airspace => "airspace",
        }
    }
}

impl std::str::FromStr for Layer {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Layer::ALL
            .into_iter()
            .find(|l| l.name() == s)
            .ok_or_else(|| {
                InputError::Other(format!(
                    "unknown layer {s:?}: one of regions, region-points, routes, stops, airspace"
                ))
            })
    }
}

/// Where the files lie on the Earth and how the missions fly (docs/FIELD.md's options, with
/// its defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportOptions {
    /// The depot's longitude and latitude, over the instance's own origin.
    pub origin: Option<GeoOrigin>,
    /// GeoJSON: one layer alone (a Shapefile's one geometry type and short names).
    pub layer: Option<Layer>,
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
    /// PX4's seeder: the actuator (1 to 6) that `DO_SET_ACTUATOR` sets to 1 to open and
    /// -1 to close (PX4 ignores `DO_SET_SERVO` in missions).
    pub actuator: u32,
    /// UAV `k` takes off and lands `k` times this far east of the depot and the landing
    /// site, metres (the energy is the model's, from the points themselves: the offset is
    /// within the reserve).
    pub launch_spacing_m: f64,
    pub firmware: Firmware,
    /// What the altitudes are above: the take-off point or the terrain.
    pub altitude_frame: AltitudeFrame,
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
            actuator: 1,
            launch_spacing_m: 5.0,
            firmware: Firmware::Px4,
            altitude_frame: AltitudeFrame::Relative,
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
/// Actuators `DO_SET_ACTUATOR` sets (its parameters 1 to 6).
pub const ACTUATORS: std::ops::RangeInclusive<u32> = 1..=6;
/// The widest launch spacing, metres: UAVs take off beside one another, not across a field.
pub const MOST_LAUNCH_SPACING_M: f64 = 100.0;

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
        if !ACTUATORS.contains(&self.actuator) {
            return refuse(format!(
                "actuator {} is not one of {} to {}",
                self.actuator,
                ACTUATORS.start(),
                ACTUATORS.end()
            ));
        }
        let spacing = self.launch_spacing_m;
        if !(spacing.is_finite() && (0.0..=MOST_LAUNCH_SPACING_M).contains(&spacing)) {
            return refuse(format!(
                "launch spacing {spacing} m is not from 0 to {MOST_LAUNCH_SPACING_M} m"
            ));
        }
        if self.altitude_frame == AltitudeFrame::Terrain && self.firmware == Firmware::Px4 {
            return refuse(
                "--altitude-frame terrain is MAVLink's GLOBAL_TERRAIN_ALT, which ArduPilot flies and PX4's missions do not take: use --firmware ardupilot, or relative altitudes"
                    .to_string(),
            );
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
