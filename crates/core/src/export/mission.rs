//! A UAV's mission as docs/FIELD.md fixes it ("Missions flown as seeded"), item by item,
//! in MAVLink's common commands: take off beside the depot (UAV `k` offset by `k` launch
//! spacings east), set the model's ground speed, then for each stop fly round the no-fly
//! zones (a waypoint at each corner of the leg, docs/AIRSPACE.md) to its first circle, open the seeder, hover there for a circle's time, fly to and hover over each
//! further circle, close the seeder; fly the leg home's corners and land beside the landing site. The seeder is the
//! command each firmware obeys in a mission: `DO_SET_SERVO` for ArduPilot,
//! `DO_SET_ACTUATOR` for PX4 (which ignores `DO_SET_SERVO` in missions). The
//! QGroundControl plan and the waypoint file write these same items.

use super::flight::{ExportFile, Flight};
use super::options::Firmware;
use crate::model::Point;
use crate::problem::IndexedStop;

/// `MAV_CMD_NAV_WAYPOINT`.
pub const NAV_WAYPOINT: u32 = 16;
/// `MAV_CMD_NAV_LOITER_TIME`.
pub const NAV_LOITER_TIME: u32 = 19;
/// `MAV_CMD_NAV_LAND`.
pub const NAV_LAND: u32 = 21;
/// `MAV_CMD_NAV_TAKEOFF`.
pub const NAV_TAKEOFF: u32 = 22;
/// `MAV_CMD_DO_SET_SERVO`.
pub const DO_SET_SERVO: u32 = 183;
/// `MAV_CMD_DO_CHANGE_SPEED`.
pub const DO_CHANGE_SPEED: u32 = 178;
/// `MAV_CMD_DO_SET_ACTUATOR`.
pub const DO_SET_ACTUATOR: u32 = 187;

/// `MAV_FRAME_GLOBAL` (altitude above mean sea level): the home line of a waypoint file.
pub const FRAME_GLOBAL: u32 = 0;
/// `MAV_FRAME_MISSION`: the `DO_` items, which have no position.
pub const FRAME_MISSION: u32 = 2;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT`: navigation, altitude above home.
pub const FRAME_GLOBAL_RELATIVE_ALT: u32 = 3;

/// One mission item: a command, its frame and its seven parameters (5 to 7 latitude,
/// longitude and altitude for navigation items).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Item {
    pub command: u32,
    pub frame: u32,
    pub params: [f64; 7],
}

impl Item {
    /// A navigation item to `[lon, lat]` at `altitude_m` in `frame`.
    fn at(
        command: u32,
        first: [f64; 4],
        [lon, lat]: [f64; 2],
        altitude_m: f64,
        frame: u32,
    ) -> Item {
        let [p1, p2, p3, p4] = first;
        Item {
            command,
            frame,
            params: [p1, p2, p3, p4, lat, lon, altitude_m],
        }
    }

    fn servo(channel: u32, pwm_us: u32) -> Item {
        Item {
            command: DO_SET_SERVO,
            frame: FRAME_MISSION,
            params: [
                f64::from(channel),
                f64::from(pwm_us),
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        }
    }

    /// PX4's `DO_SET_ACTUATOR`: actuator `index` (1 to 6) set to `value`, the others left
    /// as they are (NaN), parameter 7 the actuator set's offset, 0.
    fn actuator(index: u32, value: f64) -> Item {
        let mut params = [
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            0.0,
        ];
        params[(index.clamp(1, 6) - 1) as usize] = value;
        Item {
            command: DO_SET_ACTUATOR,
            frame: FRAME_MISSION,
            params,
        }
    }

    /// `DO_CHANGE_SPEED` to a ground speed of `speed_mps`, the throttle unchanged.
    fn speed(speed_mps: f64) -> Item {
        Item {
            command: DO_CHANGE_SPEED,
            frame: FRAME_MISSION,
            params: [1.0, speed_mps, -1.0, 0.0, 0.0, 0.0, 0.0],
        }
    }

    /// Whether it flies somewhere (its parameters 5 to 7 are a position).
    pub fn is_navigation(&self) -> bool {
        self.frame != FRAME_MISSION
    }
}

/// The seeder opened (`true`) or closed, by the command the firmware obeys in missions.
fn seeder(flight: &Flight<'_>, open: bool) -> Item {
    let options = &flight.options;
    match options.firmware {
        Firmware::ArduPilot => Item::servo(
            options.servo_channel,
            if open {
                options.pwm_open_us
            } else {
                options.pwm_closed_us
            },
        ),
        Firmware::Px4 => Item::actuator(options.actuator, if open { 1.0 } else { -1.0 }),
    }
}

/// Where UAV `uav` takes off or lands for `site` (the depot or the landing site): its
/// launch spacing east of it.
pub fn launch_point(flight: &Flight<'_>, uav: usize, site: Point) -> Point {
    Point::new(
        site.x + uav as f64 * flight.options.launch_spacing_m,
        site.y,
    )
}

/// The mission of UAV `uav` flying `route` (whose stops' points are `flight.points`'),
/// after its home.
pub fn items(flight: &Flight<'_>, uav: usize, route: &[IndexedStop]) -> Vec<Item> {
    let problem = &flight.problem;
    let physics = &flight.instance.physics;
    let options = &flight.options;
    let altitude = options.altitude_of(uav);
    let frame = options.altitude_frame.mav_frame();
    let nav =
        |command, first, lon_lat, altitude_m| Item::at(command, first, lon_lat, altitude_m, frame);
    let circles: usize = route.iter().map(|s| s.circles as usize).sum();
    let mut items = Vec::with_capacity(4 + 3 * route.len() + 2 * circles);
    items.push(nav(
        NAV_TAKEOFF,
        [0.0; 4],
        flight.lon_lat(launch_point(flight, uav, problem.depot)),
        altitude,
    ));
    items.push(Item::speed(physics.speed_mps));
    let no_points = Vec::new();
    // Around the no-fly zones, a waypoint at each corner of a leg (docs/AIRSPACE.md).
    let legs = problem.route_paths(route);
    let corners = |items: &mut Vec<Item>, leg: usize| {
        for &p in legs.get(leg).into_iter().flatten() {
            items.push(nav(NAV_WAYPOINT, [0.0; 4], flight.lon_lat(p), altitude));
        }
    };
    for (k, stop) in route.iter().enumerate() {
        corners(&mut items, k);
        let points = flight
            .points
            .points
            .get(uav)
            .and_then(|p| p.get(k))
            .unwrap_or(&no_points);
        let fallback = [problem.pos(stop.region)];
        let points: &[Point] = if points.is_empty() { &fallback } else { points };
        for (n, &p) in points.iter().enumerate() {
            let at = flight.lon_lat(p);
            // Acceptance radius: a circle is reached within its radius of its centre.
            items.push(nav(
                NAV_WAYPOINT,
                [0.0, physics.circle_radius_m, 0.0, 0.0],
                at,
                altitude,
            ));
            if n == 0 {
                items.push(seeder(flight, true));
            }
            items.push(nav(
                NAV_LOITER_TIME,
                [physics.seconds_per_circle, 0.0, 0.0, 0.0],
                at,
                altitude,
            ));
        }
        items.push(seeder(flight, false));
    }
    corners(&mut items, route.len());
    items.push(nav(
        NAV_LAND,
        [0.0; 4],
        flight.lon_lat(launch_point(flight, uav, problem.landing)),
        0.0,
    ));
    items
}

/// One mission file per flying UAV, `<instance>-uav<k>.<extension>`, each the text that
/// `write` makes of that UAV's [`items`].
pub fn per_uav_files(
    flight: &Flight<'_>,
    extension: &str,
    write: impl Fn(&[Item]) -> String,
) -> Vec<ExportFile> {
    flight
        .flying()
        .map(|(uav, route)| ExportFile {
            name: format!("{}-uav{uav}.{extension}", flight.file_stem()),
            text: write(&items(flight, uav, route)),
        })
        .collect()
}

/// The hover time at a stop of `circles` circles, seconds: what the model charges.
pub fn hover_s(flight: &Flight<'_>, circles: u32) -> f64 {
    f64::from(circles) * flight.instance.physics.seconds_per_circle
}
