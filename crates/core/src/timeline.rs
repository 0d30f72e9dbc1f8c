//! What a plan does over time and what it leaves out: the mission clock of each UAV (legs
//! and hovers with their times, positions, energy and payload, from
//! [`Problem::walk_route`], so the clock and the evaluator's metrics are one computation)
//! and why each region that no route serves was left unserved.
//!
//! Time follows docs/MODEL.md: a leg takes `d / v`, a stop hovers `σ t_c`, so a UAV's clock
//! ends at the evaluator's `mission_s` (flight plus hover). Energy is spent along a leg in
//! proportion to its length (the load is constant on a leg) and during a hover in
//! proportion to the circles seeded, which is exactly how the route's energy adds up;
//! the paper's model charges no energy for hovering itself beyond each circle's task
//! energy. In the physical model (docs/PHYSICS.md) the clock adds the climb after
//! take-off and the descent before landing (segments of their own) and the flight over a
//! stop's circles, and the battery is the whole battery, the reserve below it kept.
//! During a stop the UAV is over its circles in turn (docs/FIELD.md's points).

use crate::model::Point;
use crate::problem::{Barred, IndexedStop, Problem, RouteStep};

pub use crate::problem::mission_seconds;

/// What a UAV does during a [`Segment`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SegmentKind {
    /// Flying a leg (to a stop, or home to the landing site on the last leg).
    Fly,
    /// Over site `site` (an index of `Problem::sites`) seeding `circles` circles, its
    /// `stop`-th stop (the index of its points in [`UavTimeline::points`]).
    Seed {
        site: usize,
        circles: u32,
        stop: usize,
    },
    /// Climbing after take-off (physical model).
    Climb,
    /// Descending before landing (physical model).
    Descend,
}

/// One leg or hover of a UAV's mission, with its state at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    pub kind: SegmentKind,
    pub start_s: f64,
    pub end_s: f64,
    pub from: Point,
    /// Where the segment ends (`from` itself for a hover).
    pub to: Point,
    /// Battery energy left at the start, J (negative once an infeasible plan overdraws).
    pub energy_start_j: f64,
    pub energy_end_j: f64,
    /// Seed on board at the start, kg.
    pub payload_start_kg: f64,
    pub payload_end_kg: f64,
}

/// What a UAV is doing at a moment of the mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// The UAV has an empty route and never takes off.
    Idle,
    /// At the depot, loaded, before take-off (time zero and earlier).
    Ready,
    Flying,
    Climbing,
    Descending,
    Seeding {
        site: usize,
    },
    /// At the landing site, the mission over.
    Landed,
}

/// A UAV's state at a moment, interpolated within its segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UavState {
    pub position: Point,
    pub energy_j: f64,
    pub payload_kg: f64,
    /// `energy_j` over the battery capacity `E_max` (below the reserve's share for an
    /// overdrawn plan; zero when the battery has no capacity).
    pub battery_fraction: f64,
    /// `payload_kg` over the hopper capacity `Q` (zero when the hopper has no capacity).
    pub payload_fraction: f64,
    pub phase: Phase,
}

/// One UAV's mission clock: its segments in time order, from take-off at the depot to
/// landing, with no gap between one segment's end and the next one's start.
#[derive(Debug, Clone, PartialEq)]
pub struct UavTimeline {
    pub uav: usize,
    /// Two segments per stop (the leg to it, the hover over it) and the leg home, a leg
    /// around no-fly zones one segment per straight piece; empty for a UAV that does not
    /// fly.
    pub segments: Vec<Segment>,
    /// When the UAV lands, s: the evaluator's `mission_s` (zero for an empty route).
    pub end_s: f64,
    /// Where the UAV waits when it does not fly (the depot).
    pub depot: Point,
    /// The whole battery, `E_max`.
    pub energy_capacity_j: f64,
    /// What the fleet keeps for landing (`E_max reserve`): a feasible plan lands above it.
    pub reserve_j: f64,
    pub payload_capacity_kg: f64,
    /// Per stop, the centres of its circles in flight order (docs/FIELD.md).
    pub points: Vec<Vec<Point>>,
    /// Whether the clock flies between the circles (the physical model) or jumps (the
    /// paper's, which charges no path over them).
    pub flies_patterns: bool,
    pub speed_mps: f64,
    pub seconds_per_circle: f64,
}

impl UavTimeline {
    /// The UAV's state at mission time `t_s`, clamped to the mission: before take-off it
    /// is ready at the depot, after `end_s` it has landed.
    pub fn state_at(&self, t_s: f64) -> UavState {
        let (Some(first), Some(last)) = (self.segments.first(), self.segments.last()) else {
            return self.state(self.depot, self.energy_capacity_j, 0.0, Phase::Idle);
        };
        // A NaN time reads as the start, so a bad slider value cannot hide the UAVs.
        if t_s.is_nan() || t_s <= 0.0 {
            return self.state(
                first.from,
                first.energy_start_j,
                first.payload_start_kg,
                Phase::Ready,
            );
        }
        if t_s >= self.end_s {
            return self.state(
                last.to,
                last.energy_end_j,
                last.payload_end_kg,
                Phase::Landed,
            );
        }
        // The first segment not over by `t_s`; at a boundary the earlier segment's end,
        // which is where the later one starts.
        let index = self
            .segments
            .partition_point(|segment| segment.end_s < t_s)
            .min(self.segments.len() - 1);
        let segment = &self.segments[index];
        let duration = segment.end_s - segment.start_s;
        let fraction = if duration > 0.0 {
            ((t_s - segment.start_s) / duration).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let position = match segment.kind {
            SegmentKind::Seed { stop, .. } => {
                self.over_circles(stop, segment.from, t_s - segment.start_s)
            }
            _ => Some(Point::new(
                between(segment.from.x, segment.to.x, fraction),
                between(segment.from.y, segment.to.y, fraction),
            )),
        }
        .unwrap_or(segment.from);
        let phase = match segment.kind {
            SegmentKind::Fly => Phase::Flying,
            SegmentKind::Climb => Phase::Climbing,
            SegmentKind::Descend => Phase::Descending,
            SegmentKind::Seed { site, .. } => Phase::Seeding { site },
        };
        self.state(
            position,
            between(segment.energy_start_j, segment.energy_end_j, fraction),
            between(segment.payload_start_kg, segment.payload_end_kg, fraction),
            phase,
        )
    }

    /// Where the UAV is `elapsed_s` into its `stop`-th stop at `centre`: from the centre
    /// to each circle in turn, hovering `t_c` over each, and back (in the paper's model,
    /// which charges no flight there, it is over each circle in turn for `t_c`).
    fn over_circles(&self, stop: usize, centre: Point, elapsed_s: f64) -> Option<Point> {
        let points = self.points.get(stop).filter(|p| !p.is_empty())?;
        let hover = self.seconds_per_circle.max(0.0);
        if !self.flies_patterns {
            let k = if hover > 0.0 {
                ((elapsed_s / hover).floor().max(0.0) as usize).min(points.len() - 1)
            } else {
                points.len() - 1
            };
            return Some(points[k]);
        }
        let speed = self.speed_mps.max(1e-9);
        let towards = |from: Point, to: Point, left: f64, fly: f64| {
            let f = if fly > 0.0 { left / fly } else { 1.0 };
            Point::new(between(from.x, to.x, f), between(from.y, to.y, f))
        };
        let mut left = elapsed_s.max(0.0);
        let mut at = centre;
        for &p in points {
            let fly = at.distance(p) / speed;
            if left <= fly {
                return Some(towards(at, p, left, fly));
            }
            left -= fly;
            if left <= hover {
                return Some(p);
            }
            left -= hover;
            at = p;
        }
        let fly = at.distance(centre) / speed;
        Some(if left <= fly {
            towards(at, centre, left, fly)
        } else {
            centre
        })
    }

    /// The segment under way at `t_s` (clamped as [`Self::state_at`]), if the UAV flies.
    pub fn segment_at(&self, t_s: f64) -> Option<&Segment> {
        let index = self
            .segments
            .partition_point(|segment| segment.end_s < t_s)
            .min(self.segments.len().checked_sub(1)?);
        self.segments.get(index)
    }

    fn state(&self, position: Point, energy_j: f64, payload_kg: f64, phase: Phase) -> UavState {
        UavState {
            position,
            energy_j,
            payload_kg,
            battery_fraction: ratio(energy_j, self.energy_capacity_j),
            payload_fraction: ratio(payload_kg, self.payload_capacity_kg),
            phase,
        }
    }
}

/// Pushes the leg `leg` as one [`SegmentKind::Fly`] segment per straight piece through
/// `corners` (docs/AIRSPACE.md), its time and energy shared by the pieces' lengths.
fn fly_leg(segments: &mut Vec<Segment>, corners: &[Point], leg: Segment) {
    if corners.is_empty() {
        segments.push(leg);
        return;
    }
    let mut path = Vec::with_capacity(corners.len() + 2);
    path.push(leg.from);
    path.extend_from_slice(corners);
    path.push(leg.to);
    let total: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
    let mut flown = 0.0;
    for (k, w) in path.windows(2).enumerate() {
        let start = if total > 0.0 { flown / total } else { 0.0 };
        flown += w[0].distance(w[1]);
        let last = k + 2 == path.len();
        let end = if last || total <= 0.0 {
            1.0
        } else {
            flown / total
        };
        segments.push(Segment {
            start_s: between(leg.start_s, leg.end_s, start),
            end_s: between(leg.start_s, leg.end_s, end),
            from: w[0],
            to: w[1],
            energy_start_j: between(leg.energy_start_j, leg.energy_end_j, start),
            energy_end_j: between(leg.energy_start_j, leg.energy_end_j, end),
            ..leg
        });
    }
}

/// `part / whole`, or zero for a whole of zero (a fleet with no battery or no hopper).
fn ratio(part: f64, whole: f64) -> f64 {
    if whole > 0.0 {
        part / whole
    } else {
        0.0
    }
}

/// `start + (end - start) fraction`, exactly `end` at a fraction of one and kept between
/// the two, so a quantity that falls segment by segment falls across boundaries too.
fn between(start: f64, end: f64, fraction: f64) -> f64 {
    if fraction >= 1.0 {
        return end;
    }
    let value = start + (end - start) * fraction;
    value.clamp(start.min(end), start.max(end))
}

/// The mission clock of every route of `routes` (one per UAV, in UAV order: a
/// [`crate::planner::Solution`] or the evaluator's indexed plan).
pub fn timeline(problem: &Problem, routes: &[Vec<IndexedStop>]) -> Vec<UavTimeline> {
    routes
        .iter()
        .enumerate()
        .map(|(uav, route)| uav_timeline(problem, uav, route))
        .collect()
}

/// The mission clock of one route.
pub fn uav_timeline(problem: &Problem, uav: usize, route: &[IndexedStop]) -> UavTimeline {
    let points = route
        .iter()
        .map(|s| problem.stop_points(s.region, s.circles))
        .collect();
    uav_timeline_over(problem, uav, route, points)
}

/// [`uav_timeline`] with each stop's points given (a plan's own).
pub fn uav_timeline_over(
    problem: &Problem,
    uav: usize,
    route: &[IndexedStop],
    points: Vec<Vec<Point>>,
) -> UavTimeline {
    let physics = &problem.instance.physics;
    // Energy left is of the whole battery; the reserve stays below what a route may use.
    let capacity = problem.battery_j;
    let mut segments = Vec::with_capacity(2 * route.len() + 3);
    // Running totals before the step being visited.
    let (mut length_before, mut circles_before, mut used_before) = (0.0, 0u64, 0.0);
    // The physical model's clock adds the paths over the circles flown so far and the
    // climb and the descent, each a segment of its own.
    let (mut pattern_before, mut climbs_before) = (0.0, 0u32);
    let mut end_s = 0.0;
    let powers = problem.powers().copied();
    let clock = |length_m, circles, pattern_m, climbs| {
        problem.clock_s(length_m, circles, pattern_m, climbs)
    };
    let mut stop_index = 0;
    problem.walk_route(route.iter().copied(), |step: &RouteStep| {
        if let (Some(w), true) = (&powers, segments.is_empty()) {
            // The climb after take-off, at the depot, with the take-off load (the first
            // leg's).
            let climbed = w.ascent_j(step.load_on_leg_kg);
            segments.push(Segment {
                kind: SegmentKind::Climb,
                start_s: 0.0,
                end_s: w.climb_s(),
                from: step.from,
                to: step.from,
                energy_start_j: capacity,
                energy_end_j: capacity - climbed,
                payload_start_kg: step.load_on_leg_kg,
                payload_end_kg: step.load_on_leg_kg,
            });
            used_before = climbed;
            climbs_before = 1;
        }
        // The descent is the leg home's last part: its energy is charged after the leg.
        let descent = match (&powers, step.stop) {
            (Some(w), None) => w.descent_j(),
            _ => 0.0,
        };
        let leg_start_s = clock(length_before, circles_before, pattern_before, climbs_before);
        let leg_end_s = clock(step.length_m, circles_before, pattern_before, climbs_before);
        fly_leg(
            &mut segments,
            &problem.leg_path(step.from_place, step.to_place),
            Segment {
                kind: SegmentKind::Fly,
                start_s: leg_start_s,
                end_s: leg_end_s,
                from: step.from,
                to: step.to,
                energy_start_j: capacity - used_before,
                energy_end_j: capacity - (step.energy_after_flight_j - descent),
                payload_start_kg: step.load_on_leg_kg,
                payload_end_kg: step.load_on_leg_kg,
            },
        );
        end_s = leg_end_s;
        match step.stop {
            Some(IndexedStop {
                region: site,
                circles,
            }) => {
                let circles_after = circles_before + u64::from(circles);
                let pattern_after = pattern_before + step.pattern_m;
                let hover_end_s = clock(step.length_m, circles_after, pattern_after, climbs_before);
                segments.push(Segment {
                    kind: SegmentKind::Seed {
                        site,
                        circles,
                        stop: stop_index,
                    },
                    start_s: leg_end_s,
                    end_s: hover_end_s,
                    from: step.to,
                    to: step.to,
                    energy_start_j: capacity - step.energy_after_flight_j,
                    energy_end_j: capacity - step.energy_after_task_j,
                    payload_start_kg: step.load_on_leg_kg,
                    payload_end_kg: step.load_after_kg,
                });
                stop_index += 1;
                pattern_before = pattern_after;
                circles_before = circles_after;
                end_s = hover_end_s;
            }
            None => {
                // The UAV took off with exactly what its route drops, so the hopper is empty
                // after the last stop; the running subtraction can leave a rounding residue
                // (even a negative one) that the leg home, flown empty, does not have.
                let last_hover = segments
                    .iter_mut()
                    .rev()
                    .find(|s| matches!(s.kind, SegmentKind::Seed { .. }));
                if let Some(hover) = last_hover {
                    hover.payload_end_kg = 0.0;
                }
                if let Some(w) = &powers {
                    let landed_s = leg_end_s + w.climb_s();
                    segments.push(Segment {
                        kind: SegmentKind::Descend,
                        start_s: leg_end_s,
                        end_s: landed_s,
                        from: step.to,
                        to: step.to,
                        energy_start_j: capacity - (step.energy_after_flight_j - descent),
                        energy_end_j: capacity - step.energy_after_flight_j,
                        payload_start_kg: 0.0,
                        payload_end_kg: 0.0,
                    });
                    end_s = landed_s;
                }
            }
        }
        length_before = step.length_m;
        used_before = step.energy_after_task_j;
    });
    UavTimeline {
        uav,
        segments,
        end_s,
        depot: problem.depot,
        energy_capacity_j: capacity,
        reserve_j: capacity - problem.energy_j,
        payload_capacity_kg: problem.payload_kg,
        points,
        flies_patterns: powers.is_some(),
        speed_mps: physics.speed_mps,
        seconds_per_circle: physics.seconds_per_circle,
    }
}

/// Why a region of the instance is in no route of a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnservedReason {
    /// Its degradation lies outside `[0.3, 0.8]`: UAV seeding does not restore it.
    Ineligible,
    /// The airspace bars it: inside a no-fly zone, outside the boundary, or unreachable.
    Airspace(Barred),
    /// No UAV reaches it: a flight from the depot, one circle, and on to the landing site
    /// needs more than a full battery.
    OutOfRange,
    /// Reachable, but adding one circle of it anywhere in any route (an idle UAV's empty
    /// route included) needs more energy than the battery holds.
    NoEnergy,
    /// Some route has the energy for one circle of it, but none of those has room in the
    /// hopper for its seed (also when one circle's seed outweighs the hopper).
    NoPayload,
    /// One circle of it would fit a route: the plan left it out (a hand-made or budgeted
    /// plan, or one made before the last edit).
    Unplanned,
}

impl UnservedReason {
    /// A short explanation for an operator.
    pub fn explanation(self) -> &'static str {
        match self {
            UnservedReason::Ineligible => {
                "degradation outside 0.3–0.8: UAV seeding does not restore it"
            }
            UnservedReason::Airspace(Barred::InZone(_)) => "in a no-fly zone",
            UnservedReason::Airspace(Barred::OutsideBoundary) => "outside the field's boundary",
            UnservedReason::Airspace(Barred::Unreachable) => {
                "unreachable: no path around the no-fly zones joins it to the depot"
            }
            UnservedReason::OutOfRange => {
                "out of range: one circle there and back needs more than a full battery"
            }
            UnservedReason::NoEnergy => "no energy: no route has the energy left for one circle",
            UnservedReason::NoPayload => {
                "no payload: a route has the energy, but no hopper has room for its seed"
            }
            UnservedReason::Unplanned => "not planned: one circle would still fit a route",
        }
    }
}

impl UnservedReason {
    /// [`Self::explanation`], naming the zone that bars a region.
    pub fn describe(self, instance: &crate::model::Instance) -> String {
        match self {
            UnservedReason::Airspace(barred) => barred.reason(instance),
            other => other.explanation().to_string(),
        }
    }
}

/// Every site of `problem` that no route of `routes` serves, in site order, with why.
///
/// The reasons are tried in this order: [`UnservedReason::Airspace`],
/// [`UnservedReason::Ineligible`], then
/// [`UnservedReason::OutOfRange`] (a route of that one stop with one circle, costed with
/// [`Problem::route_cost`], exceeds the battery), then, inserting one circle of the site at
/// every position of every route: none fits the battery, [`UnservedReason::NoEnergy`];
/// some fit the battery but none the hopper, [`UnservedReason::NoPayload`]; else
/// [`UnservedReason::Unplanned`].
pub fn unserved_reasons(
    problem: &Problem,
    routes: &[Vec<IndexedStop>],
) -> Vec<(usize, UnservedReason)> {
    let mut served = vec![false; problem.sites.len()];
    for &IndexedStop { region: site, .. } in routes.iter().flatten() {
        if let Some(flag) = served.get_mut(site) {
            *flag = true;
        }
    }
    problem
        .sites
        .iter()
        .enumerate()
        .filter(|&(site, _)| !served[site])
        .map(|(site, info)| {
            let reason = if let Some(barred) = info.barred {
                UnservedReason::Airspace(barred)
            } else if !info.eligible {
                UnservedReason::Ineligible
            } else if !problem
                .energy_fits(problem.route_cost(&[IndexedStop::new(site, 1)]).energy_j)
            {
                UnservedReason::OutOfRange
            } else {
                insertion_reason(problem, routes, site)
            };
            (site, reason)
        })
        .collect()
}

/// Whether one circle of `site` fits some route at some position, by energy and payload.
fn insertion_reason(problem: &Problem, routes: &[Vec<IndexedStop>], site: usize) -> UnservedReason {
    let extra: IndexedStop = IndexedStop::new(site, 1);
    let mut energy_fits_somewhere = false;
    for route in routes {
        for at in 0..=route.len() {
            let (before, after) = route.split_at(at);
            let with_site = before
                .iter()
                .copied()
                .chain(std::iter::once(extra))
                .chain(after.iter().copied());
            let cost = problem.cost_of(with_site);
            if problem.energy_fits(cost.energy_j) {
                if problem.payload_fits(cost.load_kg) {
                    return UnservedReason::Unplanned;
                }
                energy_fits_somewhere = true;
            }
        }
    }
    if energy_fits_somewhere {
        UnservedReason::NoPayload
    } else {
        UnservedReason::NoEnergy
    }
}
