//! An instance prepared for planning: regions indexed, per-circle seed mass, task energy
//! and weight precomputed, and the route energy that both planners and the evaluator use,
//! so that what a planner reasons and what the evaluator checks cannot drift apart.

use serde::{Deserialize, Serialize};

use std::sync::Arc;

use crate::airspace::Obstacles;
use crate::energy::{flight_j_per_m, Powers};
use crate::legs::LegTable;
use crate::model::{Instance, Physics, Point};
use crate::pattern;

/// A region as planners see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Site {
    pub pos: Point,
    /// Seed mass per circle `q_i`, kg.
    pub seed_kg: f64,
    /// Task energy per circle `t_i = eta q_i + e_ap`, J.
    pub task_j: f64,
    /// Objective weight per circle `w_i`.
    pub weight: f64,
    /// The least energy a circle here adds to any route besides the flight to it, J: the
    /// task energy and, in the physical model, the hover of `t_c` flown empty (the bounds
    /// and the planners' pruning rest on it).
    pub least_j_per_circle: f64,
    /// Circles on offer `c_i`.
    pub circles: u32,
    /// Whether a route may serve it: its degradation is in `[0.3, 0.8]` and the airspace
    /// does not bar it ([`Site::barred`]).
    pub eligible: bool,
    /// Why the airspace keeps routes from it, if it does (docs/AIRSPACE.md).
    pub barred: Option<Barred>,
}

/// Why no route may serve a region of a field with no-fly zones or a boundary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Barred {
    /// Its point lies inside this no-fly zone (its index in the instance's `no_fly`).
    InZone(usize),
    /// Its point lies outside the boundary.
    OutsideBoundary,
    /// No path around the zones and inside the boundary joins it to the depot and to the
    /// landing site.
    Unreachable,
}

impl Barred {
    /// Why the airspace bars a site of `instance`, for an operator: "in no-fly zone
    /// ...", "outside the field's boundary", "unreachable ...".
    pub fn reason(self, instance: &Instance) -> String {
        match self {
            Barred::InZone(z) => match instance.airspace.no_fly.get(z) {
                Some(zone) => format!("in no-fly zone {:?}", zone.label()),
                None => "in a no-fly zone".to_string(),
            },
            Barred::OutsideBoundary => "outside the field's boundary".to_string(),
            Barred::Unreachable => {
                "unreachable: no path around the no-fly zones joins it to the depot and the landing site"
                    .to_string()
            }
        }
    }
}

/// A place a leg starts or ends at: the depot, a region's point, the landing site.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Place {
    Depot,
    Site(usize),
    Landing,
}

/// A stop of an indexed route: the region, by its index in the instance (and in
/// [`Problem::sites`]), and the circles seeded there. Written as the pair
/// `[region, circles]` where it is serialized (the page's worker messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(from = "(usize, u32)", into = "(usize, u32)")]
pub struct IndexedStop {
    pub region: usize,
    pub circles: u32,
}

impl IndexedStop {
    pub const fn new(region: usize, circles: u32) -> Self {
        IndexedStop { region, circles }
    }
}

impl From<(usize, u32)> for IndexedStop {
    fn from((region, circles): (usize, u32)) -> Self {
        IndexedStop { region, circles }
    }
}

impl From<IndexedStop> for (usize, u32) {
    fn from(stop: IndexedStop) -> Self {
        (stop.region, stop.circles)
    }
}

/// Energy, take-off load and length of one route, as the evaluator computes them.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RouteCost {
    pub energy_j: f64,
    pub task_j: f64,
    pub load_kg: f64,
    /// The legs between stops (not the paths over a stop's circles), m.
    pub length_m: f64,
    /// The paths over the stops' circles that the physical model flies (0 in the paper's).
    pub pattern_m: f64,
    /// Circles seeded.
    pub circles: u64,
}

/// One leg of a route as [`Problem::walk_route`] visits it: the flight from `from` to
/// `to` and, unless it is the leg home, the stop's task there; the running totals are the
/// route cost's own, so the last step's equal [`RouteCost`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteStep {
    pub from: Point,
    pub to: Point,
    /// The places the leg joins ([`Problem::leg_path`] gives its corners).
    pub from_place: Place,
    pub to_place: Place,
    /// The stop reached (site, circles), or `None` on the leg home.
    pub stop: Option<IndexedStop>,
    /// Seed on board while flying this leg, kg (zero on the leg home).
    pub load_on_leg_kg: f64,
    /// This leg's length, m.
    pub leg_m: f64,
    /// The flight energy per metre at this leg's load, J/m.
    pub flight_j_per_m: f64,
    /// Seed on board after the stop's drop, kg.
    pub load_after_kg: f64,
    /// Length flown from the depot to `to`, m.
    pub length_m: f64,
    /// Energy used from take-off to arriving at `to`, J.
    pub energy_after_flight_j: f64,
    /// Energy used from take-off to the end of the stop's task, J (the same as
    /// `energy_after_flight_j` on the leg home).
    pub energy_after_task_j: f64,
    /// The path over the stop's circles, m (0 in the paper's model and on the leg home).
    pub pattern_m: f64,
}

/// How a route's energy is computed: the paper's `f(L)` per metre (docs/MODEL.md) or the
/// physical model's powers (docs/PHYSICS.md).
#[derive(Debug, Clone, Copy)]
enum Energy {
    Paper { tare_kg: f64, flight_factor: f64 },
    Physical(Powers),
}

/// An instance indexed for planning.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    pub instance: &'a Instance,
    pub sites: Vec<Site>,
    pub depot: Point,
    pub landing: Point,
    pub uavs: usize,
    /// The energy a route may use: the battery less the fleet's reserve (docs/PHYSICS.md),
    /// the limit of every planner and of the evaluator.
    pub energy_j: f64,
    /// The whole battery, `E_max`, that shares of the battery are taken of.
    pub battery_j: f64,
    pub payload_kg: f64,
    energy: Energy,
    /// Per site, the path over its first `k + 1` circles ([`pattern`]) for the stops that
    /// could fit the hopper; empty in the paper's model, which does not charge them.
    patterns: Vec<Vec<f64>>,
    /// The legs around the no-fly zones and inside the boundary, `None` on an open field
    /// (every leg straight). Shared: cloning a problem does not copy the table.
    legs: Option<Arc<LegTable>>,
}

/// Relative slack on the energy comparison that docs/MODEL.md allows for rounding.
pub const ENERGY_RTOL: f64 = 1e-9;

impl<'a> Problem<'a> {
    pub fn new(instance: &'a Instance) -> Self {
        let p = &instance.physics;
        let powers = p.powers();
        let hover_empty_j = powers.map_or(0.0, |w| w.hover_w(0.0) * p.seconds_per_circle);
        let mut sites: Vec<Site> = instance
            .regions
            .iter()
            .map(|r| {
                let seed_kg = p.seed_kg_per_circle_at(r.degradation);
                let task_j = p.task_j_for_seed(seed_kg);
                Site {
                    pos: r.position(),
                    seed_kg,
                    task_j,
                    weight: r.weight(),
                    least_j_per_circle: task_j + hover_empty_j,
                    circles: r.circles,
                    eligible: r.is_eligible(),
                    barred: None,
                }
            })
            .collect();
        let legs = (!instance.airspace.is_open()).then(|| bar_sites(instance, &mut sites));
        Problem {
            instance,
            depot: Point::ORIGIN,
            landing: instance.landing_point(),
            uavs: instance.fleet.uavs,
            energy_j: instance.fleet.usable_energy_j(),
            battery_j: instance.fleet.energy_j,
            payload_kg: instance.fleet.payload_kg,
            patterns: match powers {
                None => Vec::new(),
                Some(_) => stop_patterns(instance, legs.as_deref(), &sites),
            },
            energy: match powers {
                None => Energy::Paper {
                    tare_kg: p.tare_kg,
                    flight_factor: p.flight_factor(),
                },
                Some(w) => Energy::Physical(w),
            },
            sites,
            legs,
        }
    }

    /// Where a place lies.
    #[inline]
    pub fn at(&self, place: Place) -> Point {
        match place {
            Place::Depot => self.depot,
            Place::Site(s) => self.sites[s].pos,
            Place::Landing => self.landing,
        }
    }

    /// The length of the leg from `a` to `b`, m: the straight segment on an open field,
    /// else the shortest path around the zones and inside the boundary (docs/AIRSPACE.md;
    /// infinite where none joins them). Every planner's and the evaluator's distance.
    #[inline]
    pub fn leg_m(&self, a: Place, b: Place) -> f64 {
        match &self.legs {
            None => self.at(a).distance(self.at(b)),
            Some(table) => table.leg_m(self.place_index(a), self.place_index(b)),
        }
    }

    /// The inner corners of the leg from `a` to `b`, in flight order: empty for a straight
    /// leg (docs/AIRSPACE.md's `legs` of a plan).
    pub fn leg_path(&self, a: Place, b: Place) -> Vec<Point> {
        match &self.legs {
            None => Vec::new(),
            Some(table) => table.path(self.place_index(a), self.place_index(b)),
        }
    }

    /// The inner corners of every leg of a route, from the depot to its first stop to
    /// the landing site (none for an empty route).
    pub fn route_paths(&self, stops: &[IndexedStop]) -> Vec<Vec<Point>> {
        if stops.is_empty() {
            return Vec::new();
        }
        let places: Vec<Place> = std::iter::once(Place::Depot)
            .chain(stops.iter().map(|s| Place::Site(s.region)))
            .chain(std::iter::once(Place::Landing))
            .collect();
        places
            .windows(2)
            .map(|w| self.leg_path(w[0], w[1]))
            .collect()
    }

    /// The line a route flies: the depot, each leg's corners, each stop, the landing
    /// site (the depot and the landing site alone for an empty route).
    pub fn route_line(&self, stops: &[IndexedStop]) -> Vec<Point> {
        let paths = self.route_paths(stops);
        let mut line = vec![self.depot];
        for (k, stop) in stops.iter().enumerate() {
            line.extend(paths.get(k).into_iter().flatten().copied());
            line.push(self.pos(stop.region));
        }
        line.extend(paths.get(stops.len()).into_iter().flatten().copied());
        line.push(self.landing);
        line
    }

    /// The leg table, `None` on an open field.
    pub fn leg_table(&self) -> Option<&LegTable> {
        self.legs.as_deref()
    }

    /// A place's index among the leg table's points: the sites, the depot, the landing.
    #[inline]
    fn place_index(&self, place: Place) -> usize {
        match place {
            Place::Site(s) => s,
            Place::Depot => self.sites.len(),
            Place::Landing => self.sites.len() + 1,
        }
    }

    /// The energy per metre flown with `load_kg` aboard: the paper's `f(L)`, or the
    /// physical model's cruise power over the speed, J/m.
    #[inline]
    pub fn flight_j_per_m(&self, load_kg: f64) -> f64 {
        match &self.energy {
            Energy::Paper {
                tare_kg,
                flight_factor,
            } => flight_j_per_m(*tare_kg, *flight_factor, load_kg),
            Energy::Physical(w) => w.cruise_j_per_m(load_kg),
        }
    }

    /// How [`Self::flight_j_per_m`] grows with load, J per metre and kilogram: the paper's
    /// `f'(L) = 1.5 sqrt(M + L)` times the flight factor, or the cruise power's slope.
    #[inline]
    pub fn flight_slope(&self, load_kg: f64) -> f64 {
        match &self.energy {
            Energy::Paper {
                tare_kg,
                flight_factor,
            } => 1.5 * (tare_kg + load_kg).sqrt() * flight_factor,
            Energy::Physical(w) => w.cruise_slope(load_kg),
        }
    }

    /// Whether the instance uses the physical model of docs/PHYSICS.md.
    pub fn is_physical(&self) -> bool {
        matches!(self.energy, Energy::Physical(_))
    }

    /// The physical model's powers, `None` under the paper's.
    pub fn powers(&self) -> Option<&Powers> {
        match &self.energy {
            Energy::Paper { .. } => None,
            Energy::Physical(w) => Some(w),
        }
    }

    /// The path over the first `circles` circles of `site`, m ([`pattern`]); 0 under the
    /// paper's model. Past the circles a hopper could hold (which no feasible stop
    /// reaches), four radii a circle more than the last one known.
    #[inline]
    pub fn pattern_m(&self, site: usize, circles: u32) -> f64 {
        let Some(lengths) = self.patterns.get(site) else {
            return 0.0;
        };
        match (circles as usize).checked_sub(1) {
            None => 0.0,
            Some(k) => match lengths.get(k) {
                Some(&m) => m,
                None => {
                    let known = lengths.last().copied().unwrap_or(0.0);
                    let step = 4.0 * self.instance.physics.circle_radius_m;
                    known + step * (k + 1 - lengths.len()) as f64
                }
            },
        }
    }

    /// Where a stop of `circles` circles at `site` seeds them, in flight order
    /// ([`pattern`]'s rule).
    pub fn stop_points(&self, site: usize, circles: u32) -> Vec<Point> {
        centres(self.instance, self.legs.as_deref(), site, circles as usize)
    }

    /// What a stop costs beyond the paper's task energy, arriving with `load_kg` aboard:
    /// in the physical model the hover of `sigma t_c` and the path over its circles, both
    /// at the arrival load (docs/PHYSICS.md); nothing in the paper's.
    #[inline]
    pub fn stop_extra_j(&self, stop: IndexedStop, load_kg: f64) -> f64 {
        self.stop_extra_over(stop, load_kg, self.pattern_m(stop.region, stop.circles))
    }

    /// [`Self::stop_extra_j`] with the path over the circles given, metres.
    #[inline]
    fn stop_extra_over(&self, stop: IndexedStop, load_kg: f64, pattern_m: f64) -> f64 {
        match &self.energy {
            Energy::Paper { .. } => 0.0,
            Energy::Physical(w) => {
                let hover_s = f64::from(stop.circles) * self.instance.physics.seconds_per_circle;
                w.hover_w(load_kg) * hover_s + w.cruise_j_per_m(load_kg) * pattern_m
            }
        }
    }

    /// A stop's [`Self::stop_extra_j`] as cruise flown at the arrival load: metres that,
    /// flown at [`Self::flight_j_per_m`] of that load, cost it less
    /// [`Self::hover_credit_j`] (the drag a hover does not pay). Zero in the paper's
    /// model. Costs that reorder a route's stops (2-opt, or-opt) add these metres to the leg
    /// into each stop, so that a stop's hover follows it to its new load.
    #[inline]
    pub fn dwell_m(&self, stop: IndexedStop) -> f64 {
        match &self.energy {
            Energy::Paper { .. } => 0.0,
            Energy::Physical(_) => {
                let physics = &self.instance.physics;
                physics.speed_mps * f64::from(stop.circles) * physics.seconds_per_circle
                    + self.pattern_m(stop.region, stop.circles)
            }
        }
    }

    /// What [`Self::dwell_m`] overcharges a stop of `circles` circles: the drag power
    /// over its hover, J (zero in the paper's model).
    #[inline]
    pub fn hover_credit_j(&self, circles: u32) -> f64 {
        match &self.energy {
            Energy::Paper { .. } => 0.0,
            Energy::Physical(w) => {
                w.drag_w() * f64::from(circles) * self.instance.physics.seconds_per_circle
            }
        }
    }

    /// The climb after take-off with `takeoff_kg` aboard and the descent before landing, J
    /// (nothing in the paper's model).
    #[inline]
    pub fn climb_j(&self, takeoff_kg: f64) -> f64 {
        match &self.energy {
            Energy::Paper { .. } => 0.0,
            Energy::Physical(w) => w.climb_j(takeoff_kg),
        }
    }

    /// A route's mission time from its cost: docs/MODEL.md's `d / v + sigma t_c`, and in
    /// the physical model the paths over the circles and the climb and descent too.
    pub fn mission_s(&self, cost: &RouteCost) -> f64 {
        let climbs = if cost.circles > 0 { 2 } else { 0 };
        self.clock_s(cost.length_m, cost.circles, cost.pattern_m, climbs)
    }

    /// The mission clock after `length_m` of legs, `circles` hovers, `pattern_m` over the
    /// circles and `climbs` climbs or descents: [`mission_seconds`] under the paper's model
    /// (which has neither paths nor climbs), and the physical model's additions.
    pub fn clock_s(&self, length_m: f64, circles: u64, pattern_m: f64, climbs: u32) -> f64 {
        let physics = &self.instance.physics;
        let base = mission_seconds(physics, length_m, circles);
        match &self.energy {
            Energy::Paper { .. } => base,
            Energy::Physical(w) => {
                base + pattern_m / physics.speed_mps + f64::from(climbs) * w.climb_s()
            }
        }
    }

    /// Whether a route's energy fits the battery (with docs/MODEL.md's rounding slack).
    #[inline]
    pub fn energy_fits(&self, energy_j: f64) -> bool {
        energy_j <= self.energy_j * (1.0 + ENERGY_RTOL)
    }

    /// Whether a route's take-off load fits the hopper (exact, no tolerance).
    #[inline]
    pub fn payload_fits(&self, load_kg: f64) -> bool {
        load_kg <= self.payload_kg
    }

    /// The position of stop `k` of a route, or the depot/landing at either end.
    #[inline]
    pub fn pos(&self, site: usize) -> Point {
        self.sites[site].pos
    }

    /// The exact cost of a route per docs/MODEL.md: take off with the seeds the route
    /// dispenses, drop `sigma q` at each stop, fly home empty. An empty route costs nothing.
    pub fn route_cost(&self, stops: &[IndexedStop]) -> RouteCost {
        self.cost_of(stops.iter().copied())
    }

    /// [`Self::route_cost`] of a route given as an iterator, so that a planner can cost a
    /// rearranged route without building it. This, through [`Self::walk_route`], is the one
    /// implementation of the cost.
    #[inline]
    pub fn cost_of<I>(&self, stops: I) -> RouteCost
    where
        I: Iterator<Item = IndexedStop> + Clone,
    {
        self.walk_route(stops, |_| ())
    }

    /// The cost of a route, as [`Self::cost_of`], calling `visit` with each leg in flight
    /// order and the running totals after it (the mission clock of `timeline` is built from
    /// these, so the per-leg breakdown and the route's cost are one computation). An empty
    /// route visits nothing and costs nothing.
    #[inline]
    pub fn walk_route<I, F>(&self, stops: I, visit: F) -> RouteCost
    where
        I: Iterator<Item = IndexedStop> + Clone,
        F: FnMut(&RouteStep),
    {
        self.walk_route_over(stops, None, visit)
    }

    /// [`Self::walk_route`] with each stop's path over its circles given (`patterns[k]`
    /// for stop `k`, metres: a plan's own points), not laid out by the rule.
    #[inline]
    pub fn walk_route_over<I, F>(
        &self,
        stops: I,
        patterns: Option<&[f64]>,
        mut visit: F,
    ) -> RouteCost
    where
        I: Iterator<Item = IndexedStop> + Clone,
        F: FnMut(&RouteStep),
    {
        // Take-off load summed in stop order; the load on each leg is the take-off
        // load less what was dropped so far, and the last leg flies empty.
        let load_kg: f64 = stops
            .clone()
            .map(
                |IndexedStop {
                     region: s,
                     circles: n,
                 }| self.sites[s].seed_kg * n as f64,
            )
            .sum();
        // The climb is charged with the first leg and the descent with the leg home
        // (nothing in the paper's model).
        let (ascent, descent) = match self.powers() {
            None => (0.0, 0.0),
            Some(w) => (w.ascent_j(load_kg), w.descent_j()),
        };
        let mut energy = 0.0;
        let mut climb = ascent;
        let mut task = 0.0;
        let mut length = 0.0;
        let mut pattern_total = 0.0;
        let mut circles = 0u64;
        let mut at = Place::Depot;
        let mut on_board = load_kg;
        let mut any = false;
        for (
            k,
            IndexedStop {
                region: s,
                circles: n,
            },
        ) in stops.enumerate()
        {
            any = true;
            let site = &self.sites[s];
            let d = self.leg_m(at, Place::Site(s));
            let flight_j_per_m = self.flight_j_per_m(on_board);
            energy += d * flight_j_per_m + climb;
            climb = 0.0;
            length += d;
            let energy_after_flight_j = energy;
            let t = site.task_j * n as f64;
            let stop = IndexedStop::new(s, n);
            let pattern_m = match (self.is_physical(), patterns) {
                (false, _) => 0.0,
                (true, Some(given)) => given.get(k).copied().unwrap_or(0.0),
                (true, None) => self.pattern_m(s, n),
            };
            energy += t + self.stop_extra_over(stop, on_board, pattern_m);
            task += t;
            pattern_total += pattern_m;
            circles += u64::from(n);
            let load_on_leg_kg = on_board;
            on_board -= site.seed_kg * n as f64;
            visit(&RouteStep {
                from: self.at(at),
                to: site.pos,
                from_place: at,
                to_place: Place::Site(s),
                stop: Some(IndexedStop::new(s, n)),
                load_on_leg_kg,
                leg_m: d,
                flight_j_per_m,
                load_after_kg: on_board,
                length_m: length,
                energy_after_flight_j,
                energy_after_task_j: energy,
                pattern_m,
            });
            at = Place::Site(s);
        }
        if !any {
            return RouteCost::default();
        }
        let d = self.leg_m(at, Place::Landing);
        let flight_j_per_m = self.flight_j_per_m(0.0);
        energy += d * flight_j_per_m + descent;
        length += d;
        visit(&RouteStep {
            from: self.at(at),
            to: self.landing,
            from_place: at,
            to_place: Place::Landing,
            stop: None,
            load_on_leg_kg: 0.0,
            leg_m: d,
            flight_j_per_m,
            load_after_kg: 0.0,
            length_m: length,
            energy_after_flight_j: energy,
            energy_after_task_j: energy,
            pattern_m: 0.0,
        });
        RouteCost {
            energy_j: energy,
            task_j: task,
            load_kg,
            length_m: length,
            pattern_m: pattern_total,
            circles,
        }
    }

    /// A lower bound on the energy each circle of `site` costs in any route: its task
    /// energy, and its seed carried at least `d(depot, site)` at no less than `f'(0)` per
    /// kilogram and metre (the upper bound and the area allocation's pruning rest on it).
    pub fn min_energy_per_circle(&self, site: usize) -> f64 {
        let s = &self.sites[site];
        s.least_j_per_circle
            + self.flight_slope(0.0) * s.seed_kg * self.leg_m(Place::Depot, Place::Site(site))
    }

    /// Whether a route satisfies the energy and payload limits.
    pub fn route_feasible(&self, stops: &[IndexedStop]) -> bool {
        let c = self.route_cost(stops);
        self.payload_fits(c.load_kg) && self.energy_fits(c.energy_j)
    }

    /// Whether some eligible region holds more than one circle, so that a route's circles
    /// can be divided among its stops in more than one way (not so in the
    /// team-orienteering files, one circle a region). The searches choose their designs
    /// by it (`planner::sisr::runs`, `planner::best`).
    pub fn shares_circles(&self) -> bool {
        self.sites.iter().any(|s| s.eligible && s.circles > 1)
    }

    /// Objective of a route: `sum w_j sigma_j`.
    pub fn route_objective(&self, stops: &[IndexedStop]) -> f64 {
        stops
            .iter()
            .map(
                |&IndexedStop {
                     region: s,
                     circles: n,
                 }| self.sites[s].weight * n as f64,
            )
            .sum()
    }
}

/// Bars the sites the airspace keeps routes from (in a zone, outside the boundary, joined
/// to neither the depot nor the landing site) and tables the legs of the others.
fn bar_sites(instance: &Instance, sites: &mut [Site]) -> Arc<LegTable> {
    let obstacles = Obstacles::new(&instance.airspace);
    for site in sites.iter_mut() {
        site.barred = match obstacles.zone_holding(site.pos) {
            Some(z) => Some(Barred::InZone(z)),
            None if obstacles.outside_boundary(site.pos) => Some(Barred::OutsideBoundary),
            None => None,
        };
        site.eligible &= site.barred.is_none();
    }
    let n = sites.len();
    let mut points: Vec<Point> = sites.iter().map(|s| s.pos).collect();
    points.push(Point::ORIGIN);
    points.push(instance.landing_point());
    let mut tabled: Vec<bool> = sites.iter().map(|s| s.eligible).collect();
    tabled.extend([true, true]);
    let table = LegTable::new(obstacles, points, &tabled);
    for (k, site) in sites.iter_mut().enumerate() {
        if site.eligible && !(table.leg_m(n, k).is_finite() && table.leg_m(k, n + 1).is_finite()) {
            site.barred = Some(Barred::Unreachable);
            site.eligible = false;
        }
    }
    Arc::new(table)
}

/// A UAV's mission time for a route of `length_m` metres and `circles` circles seeded:
/// flight `d / v` plus `σ t_c` hover (docs/MODEL.md's metric; the evaluator uses this too).
pub fn mission_seconds(physics: &Physics, length_m: f64, circles: u64) -> f64 {
    length_m / physics.speed_mps + circles as f64 * physics.seconds_per_circle
}

/// The first `count` circle centres of site `site` ([`pattern`]'s rule), outside the
/// no-fly zones and inside the boundary where `legs` holds them.
fn centres(instance: &Instance, legs: Option<&LegTable>, site: usize, count: usize) -> Vec<Point> {
    let region = &instance.regions[site];
    let r = instance.physics.circle_radius_m;
    match legs {
        None => pattern::circle_centres(region, r, count),
        Some(table) => {
            let free = |p: Point| table.obstacles().is_free(p);
            pattern::circle_centres_where(region, r, count, &free)
        }
    }
}

/// Per site, [`pattern::path_lengths`] of the circles a stop there could seed: all of
/// them, or as many as the hopper holds and one more (a stop of more never fits).
fn stop_patterns(instance: &Instance, legs: Option<&LegTable>, sites: &[Site]) -> Vec<Vec<f64>> {
    instance
        .regions
        .iter()
        .zip(sites)
        .enumerate()
        .map(|(k, (region, site))| {
            if !site.eligible {
                return Vec::new();
            }
            let hopper = if site.seed_kg > 0.0 {
                (instance.fleet.payload_kg / site.seed_kg).floor() + 1.0
            } else {
                f64::INFINITY
            };
            let count = f64::from(site.circles)
                .min(hopper)
                .min(MAX_PATTERN_CIRCLES as f64) as usize;
            let points = centres(instance, legs, k, count);
            pattern::path_lengths(region.position(), &points)
        })
        .collect()
}

/// The most circles of a stop whose path is laid out point by point; a stop of more (one
/// of more than 100 hectares) is costed by [`Problem::pattern_m`]'s extrapolation.
const MAX_PATTERN_CIRCLES: u32 = 10_000;

/// A route's energy leg by leg, to cost a rearranged route by the legs it changes alone
/// (the loads on the other legs stay): 2-opt's reversals and or-opt's segment moves use
/// it, and a test checks both against [`Problem::route_cost`]. Leg `k` flies into stop
/// `k`; leg `n` flies home.
#[derive(Debug, Clone)]
pub struct RouteLegs {
    /// `prefix[k]`: flight energy of the legs before leg `k` (`prefix[n + 1]`: all of it).
    prefix: Vec<f64>,
    /// Seed on board on leg `k` (0 on leg `n`).
    load: Vec<f64>,
    /// Seed dropped at stop `k`.
    drop: Vec<f64>,
    /// Stop `k`'s node.
    pos: Vec<Place>,
    /// [`Problem::dwell_m`] of stop `k` (0 for `k = n`, home): the leg into a stop costs
    /// its length and these metres at its load.
    dwell: Vec<f64>,
    /// What no reordering changes: the stops' task energy less their hover credit, and
    /// the climb (the take-off load is the same in every order).
    task: f64,
}

impl RouteLegs {
    /// The legs of `route`.
    pub fn of(problem: &Problem, route: &[IndexedStop]) -> Self {
        let n = route.len();
        let drop: Vec<f64> = route
            .iter()
            .map(
                |&IndexedStop {
                     region: s,
                     circles: c,
                 }| problem.sites[s].seed_kg * c as f64,
            )
            .collect();
        let pos: Vec<Place> = route
            .iter()
            .map(|&IndexedStop { region: s, .. }| Place::Site(s))
            .collect();
        let mut dwell: Vec<f64> = route.iter().map(|&stop| problem.dwell_m(stop)).collect();
        dwell.push(0.0);
        let mut load = vec![0.0; n + 1];
        for k in (0..n).rev() {
            load[k] = load[k + 1] + drop[k];
        }
        let mut prefix = vec![0.0; n + 2];
        let mut at = Place::Depot;
        for k in 0..=n {
            let to = pos.get(k).copied().unwrap_or(Place::Landing);
            prefix[k + 1] =
                prefix[k] + (problem.leg_m(at, to) + dwell[k]) * problem.flight_j_per_m(load[k]);
            at = to;
        }
        let task = route
            .iter()
            .map(
                |&IndexedStop {
                     region: s,
                     circles: c,
                 }| problem.sites[s].task_j * c as f64 - problem.hover_credit_j(c),
            )
            .sum::<f64>()
            + if n > 0 { problem.climb_j(load[0]) } else { 0.0 };
        RouteLegs {
            prefix,
            load,
            drop,
            pos,
            dwell,
            task,
        }
    }

    /// Flight energy of legs `from` to `n`.
    fn legs_from(&self, from: usize) -> f64 {
        self.prefix[self.prefix.len() - 1] - self.prefix[from]
    }

    /// The route's energy.
    pub fn total(&self) -> f64 {
        self.legs_from(0) + self.task
    }

    /// Where the leg into stop `k` starts: the depot or stop `k - 1`.
    fn before(&self, k: usize) -> Place {
        if k == 0 {
            Place::Depot
        } else {
            self.pos[k - 1]
        }
    }

    /// Where the leg out of stop `k` ends: stop `k + 1` or the landing site.
    fn after(&self, k: usize) -> Place {
        self.pos.get(k + 1).copied().unwrap_or(Place::Landing)
    }

    /// The flight energy of the legs that reversing stops `i..=j` changes, before and
    /// after the reversal: `before(i) -> i -> ... -> j -> after(j)` against
    /// `before(i) -> j -> ... -> i -> after(j)` (the reversed legs carry the loads of the
    /// new order).
    pub fn reversal(&self, problem: &Problem, i: usize, j: usize) -> (f64, f64) {
        let (pos, load, dwell) = (&self.pos, &self.load, &self.dwell);
        let f = |load: f64| problem.flight_j_per_m(load);
        let leg = |a: Place, b: Place| problem.leg_m(a, b);
        let mut old = (leg(self.before(i), pos[i]) + dwell[i]) * f(load[i]);
        for k in i..j {
            old += (leg(pos[k], pos[k + 1]) + dwell[k + 1]) * f(load[k + 1]);
        }
        let out = dwell[j + 1];
        old += (leg(pos[j], self.after(j)) + out) * f(load[j + 1]);
        let mut carried = load[i];
        let mut new = (leg(self.before(i), pos[j]) + dwell[j]) * f(carried);
        for k in (i + 1..=j).rev() {
            carried -= self.drop[k];
            new += (leg(pos[k], pos[k - 1]) + dwell[k - 1]) * f(carried);
        }
        new += (leg(pos[i], self.after(j)) + out) * f(load[j + 1]);
        (old, new)
    }

    /// The energy of `route` (the one these were taken of) with its segment `[i, i + len)`
    /// moved to position `pos` of the rest (the order or-opt builds).
    pub fn moved(
        &self,
        problem: &Problem,
        route: &[IndexedStop],
        i: usize,
        len: usize,
        pos: usize,
    ) -> f64 {
        let n = route.len();
        // Stops before `a` and from `b` on keep their places.
        let (a, b) = (i.min(pos), i.max(pos) + len);
        let stop = |t: usize| -> IndexedStop {
            if pos < i {
                if t < pos + len {
                    route[i + t - pos]
                } else {
                    route[t - len]
                }
            } else if t < pos {
                route[t + len]
            } else {
                route[i + t - pos]
            }
        };
        let mut carried = self.load[b];
        let mut to = if b == n {
            Place::Landing
        } else {
            Place::Site(route[b].region)
        };
        let mut to_dwell = self.dwell[b];
        let mut flight = 0.0;
        for t in (a..b).rev() {
            let here_stop = stop(t);
            let IndexedStop {
                region: s,
                circles: c,
            } = here_stop;
            let here = Place::Site(s);
            flight += (problem.leg_m(here, to) + to_dwell) * problem.flight_j_per_m(carried);
            carried += problem.sites[s].seed_kg * c as f64;
            to = here;
            to_dwell = problem.dwell_m(here_stop);
        }
        let from = if a == 0 {
            Place::Depot
        } else {
            Place::Site(route[a - 1].region)
        };
        flight += (problem.leg_m(from, to) + to_dwell) * problem.flight_j_per_m(carried);
        self.prefix[a] + flight + self.legs_from(b + 1) + self.task
    }
}
