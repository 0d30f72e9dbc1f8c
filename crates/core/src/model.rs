//! The problem model of `docs/MODEL.md`: instance, fleet, physics and region types, the
//! `sward-instance/1` file format, and the checks that reject a malformed instance.

use serde::{Deserialize, Serialize};

use crate::airspace::{Airspace, NoFlyZone};
use crate::error::InputError;
pub use crate::point::Point;

/// The `format` tag of an instance file.
pub const INSTANCE_FORMAT: &str = "sward-instance/1";

/// Lowest degradation level that UAV seeding restores (below, grass recovers on its own).
pub const ELIGIBLE_MIN: f64 = 0.3;
/// Highest degradation level that UAV seeding restores (above, seeding is not effective).
pub const ELIGIBLE_MAX: f64 = 0.8;

/// `kappa`: seed mass per unit circle at degradation 0, kg (a 5 m circle is 78.5 m^2),
/// the default of [`Physics::seed_kg_per_circle`]; calibrated by `sward calibrate`
/// (docs/CALIBRATION.md) and re-exported by `calibration`.
pub const SEED_KG_PER_CIRCLE: f64 = 0.15;

/// Where the local frame's origin (the depot) lies on the WGS84 ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeoOrigin {
    pub lon: f64,
    pub lat: f64,
}

impl GeoOrigin {
    /// The farthest latitude an origin may have: the depot's tangent plane is not drawn
    /// over a pole.
    pub const MOST_LATITUDE: f64 = 89.0;

    /// What is wrong with this origin, by the one rule of files, flags and exports: a
    /// longitude from -180 to 180 and a latitude from -89 to 89.
    pub fn problem(&self) -> Option<String> {
        let fine = (-180.0..=180.0).contains(&self.lon)
            && (-Self::MOST_LATITUDE..=Self::MOST_LATITUDE).contains(&self.lat);
        (!fine).then(|| {
            format!(
                "origin ({}, {}) is not a longitude from -180 to 180 and a latitude from -{m} to {m}",
                self.lon,
                self.lat,
                m = Self::MOST_LATITUDE
            )
        })
    }

    /// This origin, or what is wrong with it ([`GeoOrigin::problem`]) as a one-line error
    /// that each reader wraps in its own error type.
    pub fn check(self) -> Result<GeoOrigin, String> {
        match self.problem() {
            Some(problem) => Err(problem),
            None => Ok(self),
        }
    }
}

/// The fleet: `uavs` identical drones with battery `energy_j` and seed hopper `payload_kg`,
/// landing with at least the share `reserve` of the battery left (docs/PHYSICS.md).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Fleet {
    pub uavs: usize,
    pub energy_j: f64,
    pub payload_kg: f64,
    /// The share of the battery every UAV still holds when it lands, in `[0, 0.9]`.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub reserve: f64,
    /// The airframe preset the fleet was set from (informative).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub airframe: Option<AirframeName>,
}

impl Fleet {
    /// The energy a route may use: the battery less the reserve, `E_max (1 - reserve)`.
    pub fn usable_energy_j(&self) -> f64 {
        self.energy_j * (1.0 - self.reserve)
    }
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The most reserve a fleet may keep: 90 % of its battery.
pub const MAX_RESERVE: f64 = 0.9;

/// An airframe's name as a fleet records it: at most [`AirframeName::MAX_BYTES`] bytes,
/// kept inline so that a fleet stays a plain value (`Copy`).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct AirframeName {
    len: u8,
    bytes: [u8; AirframeName::MAX_BYTES],
}

impl AirframeName {
    /// The longest name, in bytes of UTF-8.
    pub const MAX_BYTES: usize = 48;

    /// `name`, or why it cannot be one (empty or too long).
    pub fn new(name: &str) -> Result<Self, String> {
        let name = name.trim();
        if name.is_empty() {
            return Err("fleet.airframe must not be empty".to_string());
        }
        if name.len() > Self::MAX_BYTES {
            return Err(format!(
                "fleet.airframe must be at most {} bytes, got {}",
                Self::MAX_BYTES,
                name.len()
            ));
        }
        let mut bytes = [0; Self::MAX_BYTES];
        bytes[..name.len()].copy_from_slice(name.as_bytes());
        Ok(AirframeName {
            len: name.len() as u8,
            bytes,
        })
    }

    pub fn as_str(&self) -> &str {
        // Built from a `&str` cut at its own length, so always UTF-8.
        std::str::from_utf8(&self.bytes[..self.len as usize]).unwrap_or_default()
    }
}

impl std::fmt::Debug for AirframeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

impl std::fmt::Display for AirframeName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for AirframeName {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for AirframeName {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        AirframeName::new(&name).map_err(serde::de::Error::custom)
    }
}

/// The fleet of a field drawn or imported without one (the page's empty field, `sward
/// import-geojson` without `--base`): the demo scenario's four UAVs, with the battery and
/// hopper of its calibrated fleet, rounded.
pub const DEFAULT_FLEET: Fleet = Fleet {
    uavs: 4,
    energy_j: 1.0e7,
    payload_kg: 60.0,
    reserve: 0.0,
    airframe: None,
};

/// Physical constants of the energy model (docs/MODEL.md, "Parameters and defaults").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Physics {
    pub tare_kg: f64,
    pub gravity: f64,
    pub air_density: f64,
    pub rotor_area_m2: f64,
    pub rotors: u32,
    pub seeding_j_per_kg: f64,
    pub gamma: f64,
    pub photo_j_per_circle: f64,
    pub seed_kg_per_circle: f64,
    pub speed_mps: f64,
    pub circle_radius_m: f64,
    pub seconds_per_circle: f64,
    /// The physical energy model of docs/PHYSICS.md (`energy_model: "physical"`), or
    /// `None` for the paper's (docs/MODEL.md), the default.
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub physical: Option<Rotorcraft>,
}

/// What the physical energy model adds to the paper's parameters (docs/PHYSICS.md): how
/// the rotors' power grows with mass, the drag in cruise, the avionics, the climb.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotorcraft {
    /// Rotor figure of merit at the empty mass, in (0, 1].
    pub figure_of_merit: f64,
    /// How hover power grows with mass, `(m / M)^alpha`, alpha in [1, 3].
    pub mass_exponent: f64,
    /// Drag coefficient times frontal area, m² (may be 0).
    pub drag_area_m2: f64,
    /// Avionics and spreader power, W (may be 0).
    pub avionics_w: f64,
    /// Climb and descent speed, m/s.
    pub vertical_speed_mps: f64,
    /// Height climbed after take-off and descended before landing, m.
    pub climb_m: f64,
}

impl Serialize for Rotorcraft {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(7))?;
        map.serialize_entry("energy_model", ENERGY_MODEL_PHYSICAL)?;
        map.serialize_entry("figure_of_merit", &self.figure_of_merit)?;
        map.serialize_entry("mass_exponent", &self.mass_exponent)?;
        map.serialize_entry("drag_area_m2", &self.drag_area_m2)?;
        map.serialize_entry("avionics_w", &self.avionics_w)?;
        map.serialize_entry("vertical_speed_mps", &self.vertical_speed_mps)?;
        map.serialize_entry("climb_m", &self.climb_m)?;
        map.end()
    }
}

/// `physics.energy_model` of the paper's model (docs/MODEL.md), the default.
pub const ENERGY_MODEL_PAPER: &str = "paper";
/// `physics.energy_model` of the physical model (docs/PHYSICS.md).
pub const ENERGY_MODEL_PHYSICAL: &str = "physical";

impl Default for Physics {
    fn default() -> Self {
        Physics {
            tare_kg: 1.5,
            gravity: 9.8,
            air_density: 1.024,
            rotor_area_m2: 0.2,
            rotors: 6,
            seeding_j_per_kg: 5.0e4,
            gamma: 1.5,
            photo_j_per_circle: 2.0e4,
            seed_kg_per_circle: SEED_KG_PER_CIRCLE,
            speed_mps: 10.0,
            circle_radius_m: 5.0,
            seconds_per_circle: 10.0,
            physical: None,
        }
    }
}

/// A degraded region: a position, a degradation level and `circles` seeding cells.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Region {
    pub id: String,
    pub x: f64,
    pub y: f64,
    pub degradation: f64,
    pub circles: u32,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub priority: Option<f64>,
    /// Vertices `[x, y]` in the local frame, not closed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub polygon: Option<Vec<[f64; 2]>>,
}

impl Region {
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// Whether UAV seeding may serve this region (`0.3 <= l <= 0.8`).
    pub fn is_eligible(&self) -> bool {
        (ELIGIBLE_MIN..=ELIGIBLE_MAX).contains(&self.degradation)
    }

    /// The ecological weight `w_i`: the priority override, else
    /// [`Region::weight_of_degradation`].
    pub fn weight(&self) -> f64 {
        self.priority
            .unwrap_or_else(|| Region::weight_of_degradation(self.degradation))
    }

    /// The weight of a region of degradation `l_i` that no priority overrides:
    /// `1 + (l_i - 0.3)` (the page shows it where the priority is left empty).
    pub fn weight_of_degradation(degradation: f64) -> f64 {
        1.0 + (degradation - ELIGIBLE_MIN)
    }
}

/// A whole planning problem, as stored in a `sward-instance/1` file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Instance {
    pub format: String,
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub origin: Option<GeoOrigin>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub landing: Option<Point>,
    pub fleet: Fleet,
    pub physics: Physics,
    pub regions: Vec<Region>,
    /// No-fly zones and the boundary (docs/AIRSPACE.md), written only where there are any.
    #[serde(flatten)]
    pub airspace: Airspace,
}

/// An instance read from a file, with the physics fields that the file lacked and
/// that were filled from the defaults (a reader must say so).
#[derive(Debug, Clone)]
pub struct LoadedInstance {
    pub instance: Instance,
    pub defaulted_physics: Vec<&'static str>,
}

/// Physics as a file may hold it: every field optional.
#[derive(Debug, Default, Deserialize)]
struct PhysicsFile {
    tare_kg: Option<f64>,
    gravity: Option<f64>,
    air_density: Option<f64>,
    rotor_area_m2: Option<f64>,
    rotors: Option<u32>,
    seeding_j_per_kg: Option<f64>,
    gamma: Option<f64>,
    photo_j_per_circle: Option<f64>,
    seed_kg_per_circle: Option<f64>,
    speed_mps: Option<f64>,
    circle_radius_m: Option<f64>,
    seconds_per_circle: Option<f64>,
    energy_model: Option<String>,
    figure_of_merit: Option<f64>,
    mass_exponent: Option<f64>,
    drag_area_m2: Option<f64>,
    avionics_w: Option<f64>,
    vertical_speed_mps: Option<f64>,
    climb_m: Option<f64>,
}

#[derive(Debug, Deserialize)]
struct InstanceFile {
    format: Option<String>,
    name: Option<String>,
    #[serde(default)]
    origin: Option<GeoOrigin>,
    #[serde(default)]
    landing: Option<Point>,
    fleet: Fleet,
    #[serde(default)]
    physics: PhysicsFile,
    regions: Vec<Region>,
    #[serde(default)]
    no_fly: Vec<NoFlyZone>,
    #[serde(default)]
    boundary: Option<Vec<[f64; 2]>>,
}

impl PhysicsFile {
    /// The physical model's fields, required when `energy_model` is `"physical"` and
    /// refused under the paper's model (where nothing would read them).
    fn rotorcraft(&self) -> Result<Option<Rotorcraft>, InputError> {
        let fields = [
            ("figure_of_merit", self.figure_of_merit),
            ("mass_exponent", self.mass_exponent),
            ("drag_area_m2", self.drag_area_m2),
            ("avionics_w", self.avionics_w),
            ("vertical_speed_mps", self.vertical_speed_mps),
            ("climb_m", self.climb_m),
        ];
        let invalid = |first: String| InputError::Invalid { first, more: 0 };
        match self.energy_model.as_deref() {
            None | Some(ENERGY_MODEL_PAPER) => match fields.iter().find(|(_, v)| v.is_some()) {
                Some((name, _)) => Err(invalid(format!(
                    "physics.{name} belongs to the physical model: set physics.energy_model to \"physical\", or leave it out"
                ))),
                None => Ok(None),
            },
            Some(ENERGY_MODEL_PHYSICAL) => {
                let mut value = [0.0; 6];
                for (slot, (name, v)) in value.iter_mut().zip(fields) {
                    *slot = v.ok_or_else(|| {
                        invalid(format!(
                            "physics.{name} is required when physics.energy_model is \"physical\""
                        ))
                    })?;
                }
                let [figure_of_merit, mass_exponent, drag_area_m2, avionics_w, vertical_speed_mps, climb_m] =
                    value;
                Ok(Some(Rotorcraft {
                    figure_of_merit,
                    mass_exponent,
                    drag_area_m2,
                    avionics_w,
                    vertical_speed_mps,
                    climb_m,
                }))
            }
            Some(other) => Err(invalid(format!(
                "physics.energy_model must be \"paper\" or \"physical\", got {}",
                crate::error::quote(other)
            ))),
        }
    }

    fn resolve(self) -> Result<(Physics, Vec<&'static str>), InputError> {
        let physical = self.rotorcraft()?;
        let d = Physics::default();
        let mut missing = Vec::new();
        macro_rules! take {
            ($field:ident) => {
                match self.$field {
                    Some(v) => v,
                    None => {
                        missing.push(stringify!($field));
                        d.$field
                    }
                }
            };
        }
        let physics = Physics {
            tare_kg: take!(tare_kg),
            gravity: take!(gravity),
            air_density: take!(air_density),
            rotor_area_m2: take!(rotor_area_m2),
            rotors: take!(rotors),
            seeding_j_per_kg: take!(seeding_j_per_kg),
            gamma: take!(gamma),
            photo_j_per_circle: take!(photo_j_per_circle),
            seed_kg_per_circle: take!(seed_kg_per_circle),
            speed_mps: take!(speed_mps),
            circle_radius_m: take!(circle_radius_m),
            seconds_per_circle: take!(seconds_per_circle),
            physical,
        };
        Ok((physics, missing))
    }
}

impl Instance {
    /// Parses and checks a `sward-instance/1` document.
    pub fn from_json(text: &str) -> Result<LoadedInstance, InputError> {
        let file: InstanceFile = crate::error::parse_json(text)?;
        match file.format.as_deref() {
            Some(INSTANCE_FORMAT) => {}
            Some(other) => {
                return Err(InputError::Format {
                    expected: INSTANCE_FORMAT,
                    found: other.to_string(),
                })
            }
            None => {
                return Err(InputError::Format {
                    expected: INSTANCE_FORMAT,
                    found: "nothing".to_string(),
                })
            }
        }
        let (physics, defaulted_physics) = file.physics.resolve()?;
        let instance = Instance {
            format: INSTANCE_FORMAT.to_string(),
            name: file.name.unwrap_or_else(|| "unnamed".to_string()),
            origin: file.origin,
            landing: file.landing,
            fleet: file.fleet,
            physics,
            regions: file.regions,
            airspace: Airspace {
                no_fly: file.no_fly,
                boundary: file.boundary,
            },
        };
        instance.check()?;
        Ok(LoadedInstance {
            instance,
            defaulted_physics,
        })
    }

    /// The instance as pretty JSON, every physics field written.
    pub fn to_json(&self) -> String {
        // Serializing plain structs of finite numbers cannot fail.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Where every route ends: the landing site, else the depot.
    pub fn landing_point(&self) -> Point {
        self.landing.unwrap_or(Point::ORIGIN)
    }

    /// Looks a region up by id.
    pub fn region(&self, id: &str) -> Option<&Region> {
        self.regions.iter().find(|r| r.id == id)
    }

    /// Checks every number and id of the instance; the error names the first problem
    /// and counts the others.
    pub fn check(&self) -> Result<(), InputError> {
        let problems = self.problems();
        match problems.split_first() {
            None => Ok(()),
            Some((first, rest)) => Err(InputError::Invalid {
                first: first.clone(),
                more: rest.len(),
            }),
        }
    }

    /// Every problem of the instance, in file order. Besides the model's own rules, every
    /// number has a magnitude far beyond any field ([`limits`]), so that nothing derived
    /// from it (energies, objectives, lengths) can overflow to infinity, and the counts
    /// are bounded so that a planner's memory and time stay within reach.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        self.size_problems(&mut out);
        self.physics_problems(&mut out);
        for (k, r) in self.regions.iter().enumerate() {
            region_number_problems(&mut out, k, r);
        }
        if self.physics.rotors == 0 {
            out.push("physics.rotors must be at least 1".to_string());
        }
        if self.fleet.uavs == 0 {
            out.push("fleet.uavs must be at least 1".to_string());
        }
        self.region_problems(&mut out);
        self.airspace_problems(&mut out);
        out
    }

    /// The fleet's and the field's sizes, the origin, the landing site, the battery and
    /// the payload.
    fn size_problems(&self, out: &mut Vec<String>) {
        if self.fleet.uavs > limits::MAX_UAVS {
            out.push(format!(
                "fleet.uavs must be at most {}, got {}",
                limits::MAX_UAVS,
                self.fleet.uavs
            ));
        }
        if self.regions.len() > limits::MAX_REGIONS {
            out.push(format!(
                "an instance has at most {} regions, this one {}",
                limits::MAX_REGIONS,
                self.regions.len()
            ));
        }
        if let Some(problem) = self.origin.and_then(|o| o.problem()) {
            out.push(problem);
        }
        if let Some(l) = self.landing {
            check_number(out, "landing.x", l.x, Rule::Coordinate);
            check_number(out, "landing.y", l.y, Rule::Coordinate);
        }
        check_number(out, "fleet.energy_j", self.fleet.energy_j, Rule::Quantity);
        check_number(
            out,
            "fleet.payload_kg",
            self.fleet.payload_kg,
            Rule::Quantity,
        );
        let reserve = self.fleet.reserve;
        if !(0.0..=MAX_RESERVE).contains(&reserve) {
            out.push(format!(
                "fleet.reserve must be a share of the battery from 0 to {MAX_RESERVE}, got {}",
                crate::error::short_number(reserve)
            ));
        }
    }

    /// Every physics field against its rule, in the order of the format.
    fn physics_problems(&self, out: &mut Vec<String>) {
        let p = &self.physics;
        let before_rotors = [
            ("physics.tare_kg", p.tare_kg, Rule::Positive),
            ("physics.gravity", p.gravity, Rule::Positive),
            ("physics.air_density", p.air_density, Rule::Positive),
            ("physics.rotor_area_m2", p.rotor_area_m2, Rule::Positive),
            (
                "physics.seeding_j_per_kg",
                p.seeding_j_per_kg,
                Rule::NonNegative,
            ),
            ("physics.gamma", p.gamma, Rule::Exponent),
        ];
        for (name, value, rule) in before_rotors {
            check_number(out, name, value, rule);
        }
        if p.rotors > limits::MAX_ROTORS {
            out.push(format!(
                "physics.rotors must be at most {}, got {}",
                limits::MAX_ROTORS,
                p.rotors
            ));
        }
        let after_rotors = [
            (
                "physics.photo_j_per_circle",
                p.photo_j_per_circle,
                Rule::NonNegative,
            ),
            (
                "physics.seed_kg_per_circle",
                p.seed_kg_per_circle,
                Rule::NonNegative,
            ),
            ("physics.speed_mps", p.speed_mps, Rule::Positive),
            ("physics.circle_radius_m", p.circle_radius_m, Rule::Positive),
            (
                "physics.seconds_per_circle",
                p.seconds_per_circle,
                Rule::NonNegative,
            ),
        ];
        for (name, value, rule) in after_rotors {
            check_number(out, name, value, rule);
        }
        if let Some(r) = &p.physical {
            rotorcraft_problems(out, r);
        }
    }

    /// The no-fly zones and the boundary (docs/AIRSPACE.md): numbers, ids, simple rings of
    /// positive area, and the depot and the landing site free of them.
    fn airspace_problems(&self, out: &mut Vec<String>) {
        let a = &self.airspace;
        if a.is_open() {
            return;
        }
        if a.no_fly.len() > limits::MAX_ZONES {
            out.push(format!(
                "an instance has at most {} no-fly zones, this one {}",
                limits::MAX_ZONES,
                a.no_fly.len()
            ));
            return;
        }
        let eligible = self.regions.iter().filter(|r| r.is_eligible()).count();
        if eligible > limits::MAX_REGIONS_WITH_AIRSPACE {
            out.push(format!(
                "a field with no-fly zones or a boundary has at most {} eligible regions, this one {eligible}",
                limits::MAX_REGIONS_WITH_AIRSPACE
            ));
        }
        let before = out.len();
        let mut ids = std::collections::BTreeSet::new();
        let mut vertices = 0;
        for (k, zone) in a.no_fly.iter().enumerate() {
            let at = if zone.id.is_empty() {
                out.push(format!("no_fly[{k}] has an empty id"));
                format!("no_fly[{k}]")
            } else {
                if !ids.insert(zone.id.as_str()) {
                    out.push(format!("no_fly[{k}]: id {:?} is used twice", zone.id));
                }
                format!("no-fly zone {:?}", zone.id)
            };
            if let Some(m) = zone.margin_m {
                check_number(out, &format!("{at}.margin_m"), m, Rule::Quantity);
            }
            vertices += zone.polygon.len();
            if let Some(problem) = ring_problem(&zone.polygon, &at) {
                out.push(problem);
            }
        }
        if let Some(ring) = &a.boundary {
            vertices += ring.len();
            if let Some(problem) = ring_problem(ring, "the boundary") {
                out.push(problem);
            }
        }
        if vertices > limits::MAX_AIRSPACE_VERTICES {
            out.push(format!(
                "the no-fly zones and the boundary have at most {} vertices together, these {vertices}",
                limits::MAX_AIRSPACE_VERTICES
            ));
        }
        if out.len() > before {
            return; // the places below need sound polygons
        }
        let obstacles = crate::airspace::Obstacles::new(a);
        let landing = self.landing.map(|p| ("the landing site", p));
        for (what, p) in std::iter::once(("the depot", Point::ORIGIN)).chain(landing) {
            if let Some(z) = obstacles.zone_holding(p) {
                out.push(format!(
                    "{what} ({}, {}) lies inside no-fly zone {:?}",
                    p.x, p.y, a.no_fly[z].id
                ));
            } else if obstacles.outside_boundary(p) {
                out.push(format!(
                    "{what} ({}, {}) lies outside the boundary",
                    p.x, p.y
                ));
            }
        }
    }

    /// Ids, circles and polygons of every region, and the vertices of all polygons.
    fn region_problems(&self, out: &mut Vec<String>) {
        let mut ids = std::collections::BTreeSet::new();
        for (k, r) in self.regions.iter().enumerate() {
            if r.id.is_empty() {
                out.push(format!("regions[{k}] has an empty id"));
            } else if !ids.insert(r.id.as_str()) {
                out.push(format!("regions[{k}]: id {:?} is used twice", r.id));
            }
            if r.circles == 0 {
                out.push(format!(
                    "regions[{k}] ({}): circles must be at least 1",
                    r.id
                ));
            }
            if let Some(poly) = &r.polygon {
                if poly.len() < 3 {
                    out.push(format!(
                        "regions[{k}] ({}): a polygon needs at least 3 vertices, got {}",
                        r.id,
                        poly.len()
                    ));
                } else if poly.len() <= limits::MAX_POLYGON_VERTICES {
                    if let Some(problem) = polygon_problem(r, poly, self.physics.circle_radius_m) {
                        out.push(format!("regions[{k}] ({}): {problem}", r.id));
                    }
                }
            }
        }
        let vertices: usize = self
            .regions
            .iter()
            .filter_map(|r| r.polygon.as_ref())
            .map(Vec::len)
            .sum();
        if vertices > limits::MAX_TOTAL_VERTICES {
            out.push(format!(
                "the polygons have at most {} vertices together, these {vertices}",
                limits::MAX_TOTAL_VERTICES
            ));
        }
    }
}

/// Region `k`'s numbers: position, degradation, priority, circles, polygon vertices.
fn region_number_problems(out: &mut Vec<String>, k: usize, r: &Region) {
    let at = format!("regions[{k}] ({})", r.id);
    check_number(out, &format!("{at}.x"), r.x, Rule::Coordinate);
    check_number(out, &format!("{at}.y"), r.y, Rule::Coordinate);
    check_number(out, &format!("{at}.degradation"), r.degradation, Rule::Unit);
    if let Some(w) = r.priority {
        check_number(out, &format!("{at}.priority"), w, Rule::Quantity);
    }
    if r.circles > limits::MAX_CIRCLES_PER_REGION {
        out.push(format!(
            "{at}: circles must be at most {}, got {}",
            limits::MAX_CIRCLES_PER_REGION,
            r.circles
        ));
    }
    if let Some(poly) = &r.polygon {
        if poly.len() > limits::MAX_POLYGON_VERTICES {
            out.push(format!(
                "{at}: a polygon has at most {} vertices, this one {}",
                limits::MAX_POLYGON_VERTICES,
                poly.len()
            ));
        }
        for (v, [x, y]) in poly.iter().enumerate().take(limits::MAX_POLYGON_VERTICES) {
            check_number(out, &format!("{at}.polygon[{v}].x"), *x, Rule::Coordinate);
            check_number(out, &format!("{at}.polygon[{v}].y"), *y, Rule::Coordinate);
        }
    }
}

/// The largest numbers and counts an instance may hold: far beyond any field, low enough
/// that every derived number stays finite and a plan stays computable.
pub mod limits {
    /// UAVs in a fleet.
    pub const MAX_UAVS: usize = 1_000;
    /// Regions in an instance.
    pub const MAX_REGIONS: usize = 100_000;
    /// Circles of one region.
    pub const MAX_CIRCLES_PER_REGION: u32 = 1_000_000;
    /// Vertices of one region's polygon (the simplicity check is quadratic in them).
    pub const MAX_POLYGON_VERTICES: usize = 2_000;
    /// Vertices of all polygons together.
    pub const MAX_TOTAL_VERTICES: usize = 200_000;
    /// No-fly zones of an instance.
    pub const MAX_ZONES: usize = 1_000;
    /// Vertices of the no-fly zones and the boundary together (the leg table's corners).
    pub const MAX_AIRSPACE_VERTICES: usize = 10_000;
    /// Eligible regions of a field with zones or a boundary: its legs are tabled, one
    /// number per pair (at most 36 MB).
    pub const MAX_REGIONS_WITH_AIRSPACE: usize = 3_000;
    /// Rotors of a UAV.
    pub const MAX_ROTORS: u32 = 64;
    /// Metres from the depot of any position: 10,000 km.
    pub const MAX_COORDINATE_M: f64 = 1e7;
    /// Any other magnitude (energies in J, masses in kg, rates, priorities): 1e15.
    pub const MAX_QUANTITY: f64 = 1e15;
    /// The smallest value of a physics field that must be positive (densities, areas,
    /// speeds divide).
    pub const MIN_POSITIVE: f64 = 1e-9;
    /// The largest magnitude of the seed-mass exponent `gamma` (`2^gamma` must stay finite).
    pub const MAX_EXPONENT: f64 = 16.0;
    /// The smallest area of a region's polygon, m² (a 10 cm square): a smaller one is a
    /// slip, and its vertices would meet in the exports' coordinates.
    pub const MIN_POLYGON_AREA_M2: f64 = 0.01;
}

/// What is wrong with region `r`'s polygon, if anything: it must be a simple ring of at
/// least [`limits::MIN_POLYGON_AREA_M2`] (the page's check of a drawn polygon, with a
/// smaller least area: an instance gives circles apart), around the region's position
/// (within the polygon's bounding box grown by its own size and ten circle radii on
/// every side).
fn polygon_problem(r: &Region, poly: &[[f64; 2]], circle_radius_m: f64) -> Option<String> {
    if poly.iter().any(|p| !(p[0].is_finite() && p[1].is_finite())) {
        return None; // the number check has said so
    }
    // `validate` asks for room for one circle of this radius: the least area.
    let least_radius_m = (limits::MIN_POLYGON_AREA_M2 / std::f64::consts::PI).sqrt();
    match crate::shape::validate(poly, least_radius_m) {
        Err(crate::shape::ShapeError::TooSmall { .. }) => {
            return Some(format!(
                "the polygon's area {} m² is under the {} m² a region's polygon needs",
                crate::error::short_number(crate::shape::area_m2(poly)),
                limits::MIN_POLYGON_AREA_M2
            ))
        }
        Err(e) => return Some(e.to_string()),
        Ok(()) => {}
    }
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in poly {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d]);
            hi[d] = hi[d].max(p[d]);
        }
    }
    let margin = (hi[0] - lo[0]).max(hi[1] - lo[1]) + 10.0 * circle_radius_m;
    let inside = (lo[0] - margin..=hi[0] + margin).contains(&r.x)
        && (lo[1] - margin..=hi[1] + margin).contains(&r.y);
    (!inside).then(|| {
        format!(
            "the position ({}, {}) lies far from the polygon (x {} to {}, y {} to {})",
            r.x, r.y, lo[0], hi[0], lo[1], hi[1]
        )
    })
}

/// What is wrong with a zone's or the boundary's ring `ring`, called `what`: too few or
/// too many vertices, a coordinate out of range, a crossing, no area.
fn ring_problem(ring: &[[f64; 2]], what: &str) -> Option<String> {
    if ring.len() < 3 {
        return Some(format!(
            "{what}: a polygon needs at least 3 vertices, got {}",
            ring.len()
        ));
    }
    if ring.len() > limits::MAX_POLYGON_VERTICES {
        return Some(format!(
            "{what}: a polygon has at most {} vertices, this one {}",
            limits::MAX_POLYGON_VERTICES,
            ring.len()
        ));
    }
    let mut numbers = Vec::new();
    for (v, [x, y]) in ring.iter().enumerate() {
        check_number(
            &mut numbers,
            &format!("{what}.polygon[{v}].x"),
            *x,
            Rule::Coordinate,
        );
        check_number(
            &mut numbers,
            &format!("{what}.polygon[{v}].y"),
            *y,
            Rule::Coordinate,
        );
    }
    if let Some(first) = numbers.into_iter().next() {
        return Some(first);
    }
    let least_radius_m = (limits::MIN_POLYGON_AREA_M2 / std::f64::consts::PI).sqrt();
    match crate::shape::validate(ring, least_radius_m) {
        Err(crate::shape::ShapeError::TooSmall { .. }) => Some(format!(
            "{what}: the polygon's area {} m² is under the {} m² a zone needs",
            crate::error::short_number(crate::shape::area_m2(ring)),
            limits::MIN_POLYGON_AREA_M2
        )),
        Err(e) => Some(format!("{what}: {e}")),
        Ok(()) => None,
    }
}

/// The physical model's fields against docs/PHYSICS.md's ranges.
fn rotorcraft_problems(out: &mut Vec<String>, r: &Rotorcraft) {
    let f = r.figure_of_merit;
    if !(f.is_finite() && f > 0.0 && f <= 1.0) {
        out.push(format!(
            "physics.figure_of_merit must be in (0, 1], got {}",
            crate::error::short_number(f)
        ));
    }
    let a = r.mass_exponent;
    if !(1.0..=3.0).contains(&a) {
        out.push(format!(
            "physics.mass_exponent must be from 1 to 3, got {}",
            crate::error::short_number(a)
        ));
    }
    let rest = [
        ("physics.drag_area_m2", r.drag_area_m2, Rule::NonNegative),
        ("physics.avionics_w", r.avionics_w, Rule::NonNegative),
        (
            "physics.vertical_speed_mps",
            r.vertical_speed_mps,
            Rule::Positive,
        ),
        ("physics.climb_m", r.climb_m, Rule::NonNegative),
    ];
    for (name, value, rule) in rest {
        check_number(out, name, value, rule);
    }
}

/// Adds to `out` the problem of number `v` called `name` under `rule`, if it has one.
fn check_number(out: &mut Vec<String>, name: &str, v: f64, rule: Rule) {
    let ok = v.is_finite()
        && v.abs() <= rule.max()
        && match rule {
            Rule::Coordinate | Rule::Exponent => true,
            Rule::NonNegative | Rule::Quantity => v >= 0.0,
            Rule::Positive => v >= limits::MIN_POSITIVE,
            Rule::Unit => (0.0..=1.0).contains(&v),
        };
    if !ok {
        out.push(format!(
            "{name} must be {}, got {}",
            rule.describe(),
            crate::error::short_number(v)
        ));
    }
}

#[derive(Clone, Copy)]
enum Rule {
    /// A position in metres: finite, within [`limits::MAX_COORDINATE_M`].
    Coordinate,
    NonNegative,
    /// A non-negative amount that sums and multiplies into objectives and energies.
    Quantity,
    /// An exponent, within [`limits::MAX_EXPONENT`].
    Exponent,
    Positive,
    Unit,
}

impl Rule {
    fn max(self) -> f64 {
        match self {
            Rule::Coordinate => limits::MAX_COORDINATE_M,
            Rule::Exponent => limits::MAX_EXPONENT,
            _ => limits::MAX_QUANTITY,
        }
    }

    fn describe(self) -> &'static str {
        match self {
            Rule::Coordinate => "a finite number of metres, at most 1e7 (10,000 km) from the depot",
            Rule::NonNegative | Rule::Quantity => "a non-negative finite number, at most 1e15",
            Rule::Positive => "a number from 1e-9 to 1e15",
            Rule::Exponent => "a number from -16 to 16",
            Rule::Unit => "a number in [0, 1]",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eligibility_bounds_are_inclusive() {
        let mut r = Region {
            id: "a".into(),
            x: 0.0,
            y: 0.0,
            degradation: 0.3,
            circles: 1,
            priority: None,
            polygon: None,
        };
        assert!(r.is_eligible());
        r.degradation = 0.8;
        assert!(r.is_eligible());
        r.degradation = 0.2999;
        assert!(!r.is_eligible());
        r.degradation = 0.8001;
        assert!(!r.is_eligible());
    }

    #[test]
    fn weight_uses_priority_override() {
        let mut r = Region {
            id: "a".into(),
            x: 0.0,
            y: 0.0,
            degradation: 0.5,
            circles: 1,
            priority: None,
            polygon: None,
        };
        assert!((r.weight() - 1.2).abs() < 1e-12);
        r.priority = Some(3.0);
        assert_eq!(r.weight(), 3.0);
    }

    #[test]
    fn missing_physics_fields_are_defaulted_and_reported() {
        let text = r#"{"format":"sward-instance/1","name":"t",
            "fleet":{"uavs":1,"energy_j":1e6,"payload_kg":1},
            "physics":{"gamma":2.0},
            "regions":[]}"#;
        let loaded = Instance::from_json(text).expect("valid");
        assert_eq!(loaded.instance.physics.gamma, 2.0);
        assert!(loaded.defaulted_physics.contains(&"tare_kg"));
        assert!(!loaded.defaulted_physics.contains(&"gamma"));
    }
}
