//! A UAV's mission as docs/FIELD.md fixes it, item by item, in MAVLink's common commands: take
//! off above the depot, then for each stop a waypoint at the region's point, the seeder
//! on, a loiter for the stop's hover time, the seeder off, and a landing at the landing
//! site. The QGroundControl plan and the waypoint file write these same items.

use super::flight::{ExportFile, Flight};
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
    fn at(command: u32, first: [f64; 4], [lon, lat]: [f64; 2], altitude_m: f64) -> Item {
        let [p1, p2, p3, p4] = first;
        Item {
            command,
            frame: FRAME_GLOBAL_RELATIVE_ALT,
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

    /// Whether it flies somewhere (its parameters 5 to 7 are a position).
    pub fn is_navigation(&self) -> bool {
        self.frame == FRAME_GLOBAL_RELATIVE_ALT
    }
}

/// The mission of UAV `uav` flying `route`, after its home (the depot).
pub fn items(flight: &Flight<'_>, uav: usize, route: &[IndexedStop]) -> Vec<Item> {
    let problem = &flight.problem;
    let physics = &flight.instance.physics;
    let options = &flight.options;
    let altitude = options.altitude_of(uav);
    let mut items = Vec::with_capacity(2 + 4 * route.len());
    items.push(Item::at(
        NAV_TAKEOFF,
        [0.0; 4],
        flight.lon_lat(problem.depot),
        altitude,
    ));
    for &IndexedStop {
        region: site,
        circles,
    } in route
    {
        let at = flight.lon_lat(problem.pos(site));
        // Acceptance radius: the stop is reached within one seeding circle of its point.
        items.push(Item::at(
            NAV_WAYPOINT,
            [0.0, physics.circle_radius_m, 0.0, 0.0],
            at,
            altitude,
        ));
        items.push(Item::servo(options.servo_channel, options.pwm_open_us));
        items.push(Item::at(
            NAV_LOITER_TIME,
            [hover_s(flight, circles), 0.0, 0.0, 0.0],
            at,
            altitude,
        ));
        items.push(Item::servo(options.servo_channel, options.pwm_closed_us));
    }
    items.push(Item::at(
        NAV_LAND,
        [0.0; 4],
        flight.lon_lat(problem.landing),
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
