//! An instance prepared for planning: regions indexed, per-circle seed mass, task energy
//! and weight precomputed, and the route energy that both planners and the evaluator use,
//! so that what a planner reasons and what the evaluator checks cannot drift apart.

use serde::{Deserialize, Serialize};

use crate::energy::flight_j_per_m;
use crate::model::{Instance, Point};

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
    /// Circles on offer `c_i`.
    pub circles: u32,
    pub eligible: bool,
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
    pub length_m: f64,
}

/// One leg of a route as [`Problem::walk_route`] visits it: the flight from `from` to
/// `to` and, unless it is the leg home, the stop's task there; the running totals are the
/// route cost's own, so the last step's equal [`RouteCost`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RouteStep {
    pub from: Point,
    pub to: Point,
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
}

/// An instance indexed for planning.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    pub instance: &'a Instance,
    pub sites: Vec<Site>,
    pub depot: Point,
    pub landing: Point,
    pub uavs: usize,
    pub energy_j: f64,
    pub payload_kg: f64,
    tare_kg: f64,
    flight_factor: f64,
}

/// Relative slack on the energy comparison that docs/MODEL.md allows for rounding.
pub const ENERGY_RTOL: f64 = 1e-9;

impl<'a> Problem<'a> {
    pub fn new(instance: &'a Instance) -> Self {
        let p = &instance.physics;
        let sites = instance
            .regions
            .iter()
            .map(|r| {
                let seed_kg = p.seed_kg_per_circle_at(r.degradation);
                Site {
                    pos: r.position(),
                    seed_kg,
                    task_j: p.task_j_for_seed(seed_kg),
                    weight: r.weight(),
                    circles: r.circles,
                    eligible: r.is_eligible(),
                }
            })
            .collect();
        Problem {
            instance,
            sites,
            depot: Point::ORIGIN,
            landing: instance.landing_point(),
            uavs: instance.fleet.uavs,
            energy_j: instance.fleet.energy_j,
            payload_kg: instance.fleet.payload_kg,
            tare_kg: p.tare_kg,
            flight_factor: p.flight_factor(),
        }
    }

    /// `f(L)` in J/m.
    #[inline]
    pub fn flight_j_per_m(&self, load_kg: f64) -> f64 {
        flight_j_per_m(self.tare_kg, self.flight_factor, load_kg)
    }

    /// `f'(L)` in J per metre and kilogram: `1.5 sqrt(M + L)` times the flight factor.
    #[inline]
    pub fn flight_slope(&self, load_kg: f64) -> f64 {
        1.5 * (self.tare_kg + load_kg).sqrt() * self.flight_factor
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
    pub fn walk_route<I, F>(&self, stops: I, mut visit: F) -> RouteCost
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
        let mut energy = 0.0;
        let mut task = 0.0;
        let mut length = 0.0;
        let mut at = self.depot;
        let mut on_board = load_kg;
        let mut any = false;
        for IndexedStop {
            region: s,
            circles: n,
        } in stops
        {
            any = true;
            let site = &self.sites[s];
            let d = at.distance(site.pos);
            let flight_j_per_m = self.flight_j_per_m(on_board);
            energy += d * flight_j_per_m;
            length += d;
            let energy_after_flight_j = energy;
            let t = site.task_j * n as f64;
            energy += t;
            task += t;
            let load_on_leg_kg = on_board;
            on_board -= site.seed_kg * n as f64;
            visit(&RouteStep {
                from: at,
                to: site.pos,
                stop: Some(IndexedStop::new(s, n)),
                load_on_leg_kg,
                leg_m: d,
                flight_j_per_m,
                load_after_kg: on_board,
                length_m: length,
                energy_after_flight_j,
                energy_after_task_j: energy,
            });
            at = site.pos;
        }
        if !any {
            return RouteCost::default();
        }
        let d = at.distance(self.landing);
        let flight_j_per_m = self.flight_j_per_m(0.0);
        energy += d * flight_j_per_m;
        length += d;
        visit(&RouteStep {
            from: at,
            to: self.landing,
            stop: None,
            load_on_leg_kg: 0.0,
            leg_m: d,
            flight_j_per_m,
            load_after_kg: 0.0,
            length_m: length,
            energy_after_flight_j: energy,
            energy_after_task_j: energy,
        });
        RouteCost {
            energy_j: energy,
            task_j: task,
            load_kg,
            length_m: length,
        }
    }

    /// A lower bound on the energy each circle of `site` costs in any route: its task
    /// energy, and its seed carried at least `d(depot, site)` at no less than `f'(0)` per
    /// kilogram and metre (the upper bound and the area allocation's pruning rest on it).
    pub fn min_energy_per_circle(&self, site: usize) -> f64 {
        let s = &self.sites[site];
        s.task_j
            + self.instance.physics.flight_slope_empty() * s.seed_kg * self.depot.distance(s.pos)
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
    /// Where stop `k` is.
    pos: Vec<Point>,
    /// Task energy of the stops, which no reordering changes.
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
        let pos: Vec<Point> = route
            .iter()
            .map(|&IndexedStop { region: s, .. }| problem.pos(s))
            .collect();
        let mut load = vec![0.0; n + 1];
        for k in (0..n).rev() {
            load[k] = load[k + 1] + drop[k];
        }
        let mut prefix = vec![0.0; n + 2];
        let mut at = problem.depot;
        for k in 0..=n {
            let to = pos.get(k).copied().unwrap_or(problem.landing);
            prefix[k + 1] = prefix[k] + at.distance(to) * problem.flight_j_per_m(load[k]);
            at = to;
        }
        let task = route
            .iter()
            .map(
                |&IndexedStop {
                     region: s,
                     circles: c,
                 }| problem.sites[s].task_j * c as f64,
            )
            .sum();
        RouteLegs {
            prefix,
            load,
            drop,
            pos,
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
    fn before(&self, problem: &Problem, k: usize) -> Point {
        if k == 0 {
            problem.depot
        } else {
            self.pos[k - 1]
        }
    }

    /// Where the leg out of stop `k` ends: stop `k + 1` or the landing site.
    fn after(&self, problem: &Problem, k: usize) -> Point {
        self.pos.get(k + 1).copied().unwrap_or(problem.landing)
    }

    /// The flight energy of the legs that reversing stops `i..=j` changes, before and
    /// after the reversal: `before(i) -> i -> ... -> j -> after(j)` against
    /// `before(i) -> j -> ... -> i -> after(j)` (the reversed legs carry the loads of the
    /// new order).
    pub fn reversal(&self, problem: &Problem, i: usize, j: usize) -> (f64, f64) {
        let (pos, load) = (&self.pos, &self.load);
        let mut old = self.before(problem, i).distance(pos[i]) * problem.flight_j_per_m(load[i]);
        for k in i..j {
            old += pos[k].distance(pos[k + 1]) * problem.flight_j_per_m(load[k + 1]);
        }
        old += pos[j].distance(self.after(problem, j)) * problem.flight_j_per_m(load[j + 1]);
        let mut carried = load[i];
        let mut new = self.before(problem, i).distance(pos[j]) * problem.flight_j_per_m(carried);
        for k in (i + 1..=j).rev() {
            carried -= self.drop[k];
            new += pos[k].distance(pos[k - 1]) * problem.flight_j_per_m(carried);
        }
        new += pos[i].distance(self.after(problem, j)) * problem.flight_j_per_m(load[j + 1]);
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
            problem.landing
        } else {
            problem.pos(route[b].region)
        };
        let mut flight = 0.0;
        for t in (a..b).rev() {
            let IndexedStop {
                region: s,
                circles: c,
            } = stop(t);
            let here = problem.pos(s);
            flight += here.distance(to) * problem.flight_j_per_m(carried);
            carried += problem.sites[s].seed_kg * c as f64;
            to = here;
        }
        let from = if a == 0 {
            problem.depot
        } else {
            problem.pos(route[a - 1].region)
        };
        flight += from.distance(to) * problem.flight_j_per_m(carried);
        self.prefix[a] + flight + self.legs_from(b + 1) + self.task
    }
}
