//! The paper's scenario generator (`U{m}-R{N}`, a workload level, a seed): square field
//! of side `500 + 5 (N - 60)` m, depot at the corner, regions uniform in the field,
//! degradation uniform in `[0.3, 0.8]`, and the fleet sized by the calibrated rule.
//! Deterministic: the same arguments give bit-identical instances on native and wasm32.

use std::fmt;
use std::str::FromStr;

use crate::calibration;
use crate::error::InputError;
use crate::model::{Instance, Physics, Point, Region, INSTANCE_FORMAT};
use crate::rng::SeededRng;

/// Fleet sizes of the paper's grid.
pub const PAPER_UAVS: [usize; 3] = [4, 6, 8];
/// Region counts of the paper's grid.
pub const PAPER_REGIONS: [usize; 6] = [60, 80, 100, 120, 140, 160];
/// Workload levels (circles per region) of the paper's grid.
pub const WORKLOADS: [u32; 6] = [10, 15, 20, 25, 30, 35];

/// A scenario name `U{m}-R{N}`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Scenario {
    pub uavs: usize,
    pub regions: usize,
}

impl FromStr for Scenario {
    type Err = InputError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || {
            InputError::Other(format!(
                "scenario {s:?} is not of the form U<uavs>-R<regions>, e.g. U4-R60"
            ))
        };
        let (u, r) = s.split_once('-').ok_or_else(bad)?;
        let uavs: usize = u
            .strip_prefix(['U', 'u'])
            .and_then(|v| v.parse().ok())
            .ok_or_else(bad)?;
        let regions: usize = r
            .strip_prefix(['R', 'r'])
            .and_then(|v| v.parse().ok())
            .ok_or_else(bad)?;
        if uavs == 0 || uavs > 64 {
            return Err(InputError::Other(format!(
                "scenario {s:?}: uavs must be 1 to 64"
            )));
        }
        if regions == 0 || regions > 10_000 {
            return Err(InputError::Other(format!(
                "scenario {s:?}: regions must be 1 to 10000"
            )));
        }
        Ok(Scenario { uavs, regions })
    }
}

impl fmt::Display for Scenario {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "U{}-R{}", self.uavs, self.regions)
    }
}

/// Side of the square field for `n` regions: `500 + 5 (N - 60)` m (500 m at most below 60).
pub fn field_side_m(regions: usize) -> f64 {
    (500.0 + 5.0 * (regions as f64 - 60.0)).max(100.0)
}

/// Checks a workload level against the paper's set.
pub fn check_workload(w: u32) -> Result<u32, InputError> {
    if WORKLOADS.contains(&w) {
        Ok(w)
    } else {
        Err(InputError::Other(format!(
            "workload {w} is not one of the paper's levels 10, 15, 20, 25, 30, 35"
        )))
    }
}

impl Scenario {
    /// Generates the instance of this scenario for a workload level (`None`: circles
    /// drawn per region from the levels) and a seed.
    pub fn generate(self, workload: Option<u32>, seed: u64) -> Instance {
        let mut rng = SeededRng::new(seed);
        let side = field_side_m(self.regions);
        let regions = (0..self.regions)
            .map(|i| {
                let x = rng.uniform(0.0, side);
                let y = rng.uniform(0.0, side);
                let degradation = rng.uniform(0.3, 0.8);
                let circles = match workload {
                    Some(w) => w,
                    None => WORKLOADS[rng.index(WORKLOADS.len())],
                };
                Region {
                    id: format!("r{}", i + 1),
                    x,
                    y,
                    degradation,
                    circles,
                    priority: None,
                    polygon: None,
                }
            })
            .collect::<Vec<_>>();
        let physics = Physics::default();
        let offered: u64 = regions.iter().map(|r| r.circles as u64).sum();
        let fleet = calibration::FLEET_RULE.fleet(self.uavs, self.regions, offered, side, &physics);
        let name = match workload {
            Some(w) => format!("{self}-w{w}-s{seed}"),
            None => format!("{self}-wmix-s{seed}"),
        };
        Instance {
            airspace: Default::default(),
            format: INSTANCE_FORMAT.to_string(),
            name,
            origin: None,
            landing: None,
            fleet,
            physics,
            regions,
        }
    }
}

/// Adds `count` regions outside the restorable band (half below 0.3, half above 0.8)
/// to an instance, for scenarios that show what the planner must leave alone.
pub fn add_ineligible(instance: &mut Instance, count: usize, seed: u64) {
    let mut rng = SeededRng::new(seed ^ 0x1e1f_0a11_b1e5_eed5);
    let side = instance
        .regions
        .iter()
        .map(|r| r.x.max(r.y))
        .fold(field_side_m(instance.regions.len()), f64::max);
    for k in 0..count {
        let degradation = if k % 2 == 0 {
            rng.uniform(0.05, 0.3)
        } else {
            // Strictly above 0.8: the draw is in (0.8, 0.95].
            0.95 - rng.uniform(0.0, 0.15)
        };
        let n = instance.regions.len() + 1;
        instance.regions.push(Region {
            id: format!("r{n}"),
            x: rng.uniform(0.0, side),
            y: rng.uniform(0.0, side),
            degradation,
            circles: WORKLOADS[rng.index(WORKLOADS.len())],
            priority: None,
            polygon: None,
        });
    }
}

/// The most no-fly zones [`add_no_fly`] scatters.
pub const MAX_GENERATED_ZONES: usize = 1_000;

/// Scatters `count` no-fly zones over the field (docs/AIRSPACE.md), for benchmarks and
/// tests: star-shaped polygons of 3 to 8 vertices, of radius 1 to 3 % of the field's side,
/// none over the depot or the landing site (a zone that would be is drawn again). The
/// regions under them are then barred by the planners, not removed.
pub fn add_no_fly(instance: &mut Instance, count: usize, seed: u64) {
    let mut rng = SeededRng::new(seed ^ 0x70f1_7a11_20e5_0b57);
    let side = instance
        .regions
        .iter()
        .map(|r| r.x.max(r.y))
        .fold(field_side_m(instance.regions.len()), f64::max);
    let keep_clear = [Point::ORIGIN, instance.landing_point()];
    let first = instance.airspace.no_fly.len();
    let mut made = 0;
    while made < count.min(MAX_GENERATED_ZONES) {
        let centre = Point::new(
            rng.uniform(0.05, 0.95) * side,
            rng.uniform(0.05, 0.95) * side,
        );
        let radius = rng.uniform(0.01, 0.03) * side;
        let vertices = 3 + rng.index(6);
        let mut angles: Vec<f64> = (0..vertices)
            .map(|_| rng.uniform(0.0, std::f64::consts::TAU))
            .collect();
        angles.sort_by(f64::total_cmp);
        let polygon: Vec<[f64; 2]> = angles
            .iter()
            .map(|&a| {
                let (sin, cos) = libm::sincos(a);
                let r = radius * rng.uniform(0.6, 1.0);
                [centre.x + r * cos, centre.y + r * sin]
            })
            .collect();
        // The depot and the landing site stay a radius clear of every zone, and a zone
        // with too little area (angles bunched on one side: under half a circle of 0.4
        // radii) is drawn again.
        let clear = keep_clear.iter().all(|p| p.distance(centre) > 2.0 * radius);
        let sound = crate::shape::validate(&polygon, radius * 0.4).is_ok();
        if !clear || !sound {
            continue;
        }
        made += 1;
        instance.airspace.no_fly.push(crate::airspace::NoFlyZone {
            id: format!("z{}", first + made),
            name: None,
            margin_m: None,
            polygon,
        });
    }
}

/// A square polygon of `circles` unit circles' area around each region that has none,
/// so that a scenario draws like a field map.
pub fn add_square_polygons(instance: &mut Instance) {
    let r = instance.physics.circle_radius_m;
    for region in &mut instance.regions {
        if region.polygon.is_some() {
            continue;
        }
        let area = region.circles as f64 * std::f64::consts::PI * r * r;
        let h = area.sqrt() / 2.0;
        let Point { x, y } = region.position();
        region.polygon = Some(vec![
            [x - h, y - h],
            [x + h, y - h],
            [x + h, y + h],
            [x - h, y + h],
        ]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenario_names_parse_and_print() {
        let s: Scenario = "U4-R60".parse().expect("valid");
        assert_eq!(
            s,
            Scenario {
                uavs: 4,
                regions: 60
            }
        );
        assert_eq!(s.to_string(), "U4-R60");
        assert!("U4R60".parse::<Scenario>().is_err());
        assert!("U0-R60".parse::<Scenario>().is_err());
        assert!("X4-R60".parse::<Scenario>().is_err());
    }

    #[test]
    fn generator_follows_the_paper() {
        let inst = Scenario {
            uavs: 6,
            regions: 100,
        }
        .generate(Some(25), 3);
        let side = field_side_m(100);
        assert_eq!(side, 700.0);
        assert_eq!(inst.regions.len(), 100);
        assert_eq!(inst.fleet.uavs, 6);
        for r in &inst.regions {
            assert!((0.0..side).contains(&r.x) && (0.0..side).contains(&r.y));
            assert!(r.is_eligible());
            assert_eq!(r.circles, 25);
        }
        assert!(inst.check().is_ok());
    }

    #[test]
    fn mixed_workload_draws_every_level() {
        let inst = Scenario {
            uavs: 4,
            regions: 160,
        }
        .generate(None, 1);
        for w in WORKLOADS {
            assert!(
                inst.regions.iter().any(|r| r.circles == w),
                "level {w} never drawn"
            );
        }
    }

    #[test]
    fn same_seed_same_instance_other_seed_other_instance() {
        let s = Scenario {
            uavs: 4,
            regions: 60,
        };
        assert_eq!(s.generate(Some(20), 7), s.generate(Some(20), 7));
        assert_ne!(
            s.generate(Some(20), 7).regions,
            s.generate(Some(20), 8).regions
        );
    }

    #[test]
    fn ineligible_regions_are_ineligible() {
        let mut inst = Scenario {
            uavs: 4,
            regions: 60,
        }
        .generate(Some(20), 7);
        add_ineligible(&mut inst, 6, 7);
        assert_eq!(inst.regions.len(), 66);
        assert!(inst.regions[60..].iter().all(|r| !r.is_eligible()));
        assert!(inst.check().is_ok());
    }
}
