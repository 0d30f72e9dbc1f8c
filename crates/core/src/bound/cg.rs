//! The column-generation bound (`sward bound --method cg`): the linear relaxation of a
//! set-packing model over routes, its columns priced by a backward labelling over energy
//! and seed load with ng-route memory, and at every iteration the Lagrangian (Farley)
//! bound, so that the value reported is proven however early the search stops.
//!
//! **The model.** A column is a route `r` with `a_ir` visits of region `i` and objective
//! `c_r`. Any feasible plan is a choice of at most `m` routes visiting every region at most
//! once, so its objective is at most the optimum of `max sum c_r x_r` subject to
//! `sum_r a_ir x_r <= 1` for every region, `sum_r x_r <= m`, `x >= 0`, over any set of
//! routes that holds every feasible route. Ours is the set of ng-routes: routes that meet
//! the battery and the hopper exactly as docs/MODEL.md costs them, but may visit a region again
//! once they have left its `ng` nearest regions (elementary routes are among them).
//! With shared regions ([`Options::shared_regions`], a campaign's sorties) `a_ir` is the
//! circles route `r` restores at region `i` and the row reads `<= c_i`, its circles:
//! below, `b_i` is that right-hand side, 1 or `c_i`.
//!
//! **The bound.** For any duals `pi >= 0` (one a region) and `pi0 >= 0` (the fleet), let
//! `delta` be the most any such route earns at those prices, `c_r - sum_i a_ir pi_i - pi0`.
//! Then every feasible `x` has `sum c_r x_r <= sum_i b_i pi_i + m (pi0 + max(0, delta))`
//! (add `a_ir pi_i + pi0 + delta` over the chosen routes). The duals come from the master
//! problem over the columns found so far (solved by Clarabel, a pure-Rust interior-point
//! solver); the bound holds for whatever values it returns, since they are clamped to
//! `>= 0` and the sum is recomputed here. `delta` comes from the labelling, which is exact
//! over ng-routes: it prunes a partial route only by dominance (another reaches the same
//! region with no more load, energy and memory and no less reduced profit) or by a proven
//! completion bound, so the value it returns is the true maximum, or more. A pricing that
//! runs out of labels or time gives no bound; its routes still enter the master.
//!
//! **The labelling runs backward** from the landing site, where the load is known exactly
//! (the UAV flies home empty): a label is a partial route from its first stop to the
//! landing site, its load the seed its stops dispense, which is what the leg into the
//! first stop carries.

mod master;
mod relaxed;

pub use master::{column_generation, too_large};

use crate::model::Point;
use crate::planner::Deadline;
use crate::problem::{IndexedStop, Place, Problem};

/// The method name the bound reports.
pub const METHOD: &str = "column-generation";

/// How hard the column generation may work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// The size of each region's ng neighbourhood (itself and its nearest regions), at
    /// most 32: a route may not come back to a region before it has left it.
    pub ng_size: usize,
    /// Master iterations at most.
    pub max_iterations: usize,
    /// Labels one pricing may create before it gives up (and gives no bound).
    pub max_labels: usize,
    /// Columns a pricing adds to the master at most.
    pub columns_per_iteration: usize,
    /// Which pricing proves the bound.
    pub pricing: PricingChoice,
    /// Whether routes may share a region's circles, as a campaign's sorties do (one
    /// restores what another left): each region's row then bounds the circles the routes
    /// take there, `sum_r a_ir x_r <= c_i` with `a_ir` circles, instead of its visits.
    pub shared_regions: bool,
    /// A value the caller needs the bound to fall below, and no more: the column
    /// generation stops as soon as it does.
    pub stop_below: Option<f64>,
}

/// Which pricing proves the column generation's bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PricingChoice {
    /// The relaxed programme on fields of many circles a region (more than
    /// `MANY_CIRCLES` on average), the labelling elsewhere, falling back to the relaxed
    /// programme when the labelling runs out of labels.
    #[default]
    Auto,
    /// The labelling alone (no bound from a pricing that runs out of labels).
    Labelling,
    /// The relaxed programme alone (where a circle weighs something; else the labelling).
    Relaxed,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            ng_size: 8,
            max_iterations: 500,
            max_labels: 500_000,
            columns_per_iteration: 100,
            pricing: PricingChoice::Auto,
            shared_regions: false,
            stop_below: None,
        }
    }
}

/// What the column generation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The least Farley bound over the iterations (raised by the rounding margin);
    /// `None` when no pricing finished.
    pub bound: Option<f64>,
    /// The last master problem's value (the LP relaxation over the columns found: a
    /// lower estimate of the LP optimum, not a bound).
    pub master: f64,
    /// Master iterations run.
    pub iterations: usize,
    /// Columns in the master.
    pub columns: usize,
    /// Whether a pricing proved that no route improves the master: the bound is then the
    /// LP optimum over ng-routes.
    pub converged: bool,
    /// Whether the field has more regions in reach than [`MAX_REGIONS`], so that the
    /// column generation did not start (and proved nothing).
    pub too_large: bool,
}

/// The most regions in reach that the column generation takes: its pricing keeps a
/// table of their distances, which grows with their square (200 MB at 5,000; 80 GB at
/// 100,000), and orders every region's neighbours. A larger field keeps its Lagrangian
/// bound.
pub const MAX_REGIONS: usize = 5_000;

/// One region the labelling may visit.
#[derive(Debug, Clone)]
struct Node {
    site: usize,
    seed: f64,
    task: f64,
    weight: f64,
    /// Distance from the depot (where every route takes off).
    from_depot: f64,
    /// Distance to the landing site.
    to_landing: f64,
    /// Half the two shortest legs any visit has (to another region, the depot or the
    /// landing site): a lower bound on the route length a visit adds.
    half_legs: f64,
    /// Circles one visit can hold at most (the region's, and what the hopper takes).
    most: u32,
    /// The region and its nearest regions, itself first.
    ng: Vec<u32>,
}

/// A partial route from its first stop, `node`, to the landing site.
#[derive(Debug, Clone, Copy)]
struct Label {
    node: u32,
    /// The label of the rest of the route, `NONE` at the last stop.
    parent: u32,
    circles: u32,
    load: f64,
    energy: f64,
    /// Objective less the region duals of its stops.
    profit: f64,
    /// Which of `node`'s ng neighbourhood the route may not visit before this stop.
    memory: u32,
}

impl Label {
    /// Whether every completion of `other` (a label at the same region) is matched by one
    /// of this label: no more load and energy, no less reduced profit, and no region
    /// remembered that `other` does not remember.
    fn dominates(&self, other: &Label) -> bool {
        self.load <= other.load
            && self.energy <= other.energy
            && self.profit >= other.profit
            && self.memory & !other.memory == 0
    }
}

const NONE: u32 = u32::MAX;

/// The `choice`-th (from 1) circle count a visit of at most `most` circles is offered:
/// fewest first (a count that does not fit ends the list); for a heuristic pricing, most
/// first (the first that fits is taken).
fn circle_choice(most: u32, choice: u32, heuristic: bool) -> u32 {
    if heuristic {
        most + 1 - choice
    } else {
        choice
    }
}

/// A pricing's labels: all made (the parents of live ones stay for the routes), which are
/// alive (not dominated), each region's live ones, those still to extend, and the best
/// reduced profit and the labels that have one.
#[derive(Debug)]
struct Labelling {
    labels: Vec<Label>,
    alive: Vec<bool>,
    at_node: Vec<Vec<u32>>,
    queue: Queue,
    best: f64,
    found: Vec<(f64, u32)>,
    heuristic: bool,
    fleet_dual: f64,
    tolerance: f64,
}

impl Labelling {
    /// Adds `label` unless a label of its region dominates it, to its region and the
    /// queue (least energy first), and drops the ones it dominates; a heuristic pricing
    /// keeps at most `HEURISTIC_LABELS` a region.
    fn offer(&mut self, label: Label) {
        let bucket = &mut self.at_node[label.node as usize];
        if self.heuristic && bucket.len() >= HEURISTIC_LABELS {
            return;
        }
        let labels = &self.labels;
        if bucket.iter().any(|&j| labels[j as usize].dominates(&label)) {
            return;
        }
        let alive = &mut self.alive;
        bucket.retain(|&j| {
            let dominated = label.dominates(&labels[j as usize]);
            if dominated {
                alive[j as usize] = false;
            }
            !dominated
        });
        let id = self.labels.len() as u32;
        self.labels.push(label);
        self.alive.push(true);
        bucket.push(id);
        let reduced = label.profit - self.fleet_dual;
        if reduced > self.tolerance {
            self.best = self.best.max(reduced);
            self.found.push((reduced, id));
        }
        self.queue
            .push(std::cmp::Reverse((label.energy.to_bits(), id)));
    }
}

/// The labels still to extend, least energy first (the energy's bits order as the
/// energy, which is not negative).
type Queue = std::collections::BinaryHeap<std::cmp::Reverse<(u64, u32)>>;

/// How much the pricings raise the battery and the hopper: more than the rounding of a
/// route's sums in another order, so that no route the evaluator accepts is lost to it.
const SUM_SLACK: f64 = 1e-12;

/// Labels a region keeps at most in a heuristic pricing.
const HEURISTIC_LABELS: usize = 64;

/// A fractional knapsack over whole visits, as a piecewise-linear function of capacity:
/// the most reduced objective visits can add within a capacity of one resource.
#[derive(Debug, Default)]
struct Knapsack {
    /// Value of the visits that take none of the resource.
    free: f64,
    /// Cumulative weights and values of the others, best ratio first.
    weights: Vec<f64>,
    values: Vec<f64>,
}

impl Knapsack {
    fn new(mut items: Vec<(f64, f64)>) -> Self {
        let mut k = Knapsack::default();
        items.retain(|&(v, _)| v > 0.0);
        k.free = items
            .iter()
            .filter(|&&(_, w)| w <= 0.0)
            .map(|&(v, _)| v)
            .sum();
        items.retain(|&(_, w)| w > 0.0);
        items.sort_by(|a, b| (b.0 / b.1).total_cmp(&(a.0 / a.1)));
        let (mut w, mut v) = (0.0, 0.0);
        for (value, weight) in items {
            w += weight;
            v += value;
            k.weights.push(w);
            k.values.push(v);
        }
        k
    }

    /// The most value within `capacity`: a bound, since a visit with fewer circles is worth
    /// no more than its share of the whole visit (the duals are not negative).
    fn at(&self, capacity: f64) -> f64 {
        if capacity <= 0.0 {
            return self.free;
        }
        let k = self.weights.partition_point(|&w| w <= capacity);
        let (w0, v0) = if k == 0 {
            (0.0, 0.0)
        } else {
            (self.weights[k - 1], self.values[k - 1])
        };
        match self.weights.get(k) {
            None => self.free + v0,
            Some(&w1) => {
                let v1 = self.values[k];
                self.free + v0 + (v1 - v0) * (capacity - w0) / (w1 - w0)
            }
        }
    }
}

/// A route the pricing found, in flight order, with its objective.
#[derive(Debug, Clone)]
struct Column {
    stops: Vec<IndexedStop>,
    objective: f64,
    /// Node indices of the stops.
    nodes: Vec<u32>,
}

/// What one pricing found: the most a route earns at the prices (`None`: it gave up),
/// and the best feasible elementary routes it met.
#[derive(Debug)]
struct Pricing {
    most: Option<f64>,
    columns: Vec<Column>,
}

/// The labelling's fixed data.
#[derive(Debug)]
struct Pricer<'p, 'a> {
    problem: &'p Problem<'a>,
    nodes: Vec<Node>,
    /// Distances between nodes, row-major.
    distance: Vec<f64>,
    /// The battery and the hopper as the pricings hold them: the evaluator's limits, a
    /// little raised, as the pricings sum a route's legs in another order.
    energy_cap: f64,
    payload_cap: f64,
    flight_empty: f64,
    /// [`Options::shared_regions`]: a region's dual is a price per circle, not per visit.
    shared: bool,
}

impl<'p, 'a> Pricer<'p, 'a> {
    fn new(problem: &'p Problem<'a>, ng_size: usize, shared: bool) -> Self {
        let sites = super::common::servable(problem);
        let positions: Vec<Point> = sites.iter().map(|&i| problem.sites[i].pos).collect();
        let nearest = super::common::two_nearest(&positions);
        let n = sites.len();
        let mut distance = vec![0.0; n * n];
        for a in 0..n {
            for b in 0..n {
                distance[a * n + b] = problem.leg_m(Place::Site(sites[a]), Place::Site(sites[b]));
            }
        }
        // At least three: a region a route comes back to from `k` without `k` remembering it
        // lies beyond `k`'s two nearest, which the length bound `half_legs` rests on.
        let ng_size = ng_size.clamp(3, 32).min(n.max(1));
        let nodes = sites
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let s = &problem.sites[i];
                let (mut e1, mut e2) = nearest[k];
                for d in [
                    problem.leg_m(Place::Depot, Place::Site(i)),
                    problem.leg_m(Place::Site(i), Place::Landing),
                ] {
                    if d < e1 {
                        e2 = e1;
                        e1 = d;
                    } else if d < e2 {
                        e2 = d;
                    }
                }
                let mut most = s.circles;
                if s.seed_kg > 0.0 {
                    most = most.min((problem.payload_kg / s.seed_kg).floor() as u32);
                }
                // The ng-set: `k` and its nearest others (ties to the lower index), chosen
                // by selection rather than by sorting all of them (which made the pricer's
                // set-up n^2 log n: 1.4 s of a 1 s limit at 5,000 regions).
                let closer = |a: &u32, b: &u32| {
                    distance[k * n + *a as usize]
                        .total_cmp(&distance[k * n + *b as usize])
                        .then(a.cmp(b))
                };
                let mut order: Vec<u32> = (0..n as u32).filter(|&j| j as usize != k).collect();
                let take = (ng_size - 1).min(order.len());
                if take > 0 && take < order.len() {
                    order.select_nth_unstable_by(take - 1, closer);
                }
                order.truncate(take);
                order.sort_by(closer);
                let mut ng = vec![k as u32];
                ng.extend(order);
                Node {
                    site: i,
                    seed: s.seed_kg,
                    // A visit's least energy per circle (its task, and in the physical
                    // model an empty hover): the labels under-cost every route.
                    task: s.least_j_per_circle,
                    weight: s.weight,
                    from_depot: problem.leg_m(Place::Depot, Place::Site(i)),
                    to_landing: problem.leg_m(Place::Site(i), Place::Landing),
                    half_legs: (e1 + e2) / 2.0,
                    most,
                    ng,
                }
            })
            .collect();
        Pricer {
            problem,
            nodes,
            distance,
            energy_cap: problem.energy_j * (1.0 + crate::problem::ENERGY_RTOL) * (1.0 + SUM_SLACK),
            payload_cap: problem.payload_kg * (1.0 + SUM_SLACK),
            flight_empty: problem.flight_j_per_m(0.0),
            shared,
        }
    }

    /// What a visit of `circles` circles to node `k` pays at the duals: the region's dual,
    /// or with shared regions its dual per circle.
    fn visit_dual(&self, k: usize, circles: u32, duals: &[f64]) -> f64 {
        duals[k] * row_coefficient(self.shared, circles)
    }

    /// A column's objective less what its visits and the fleet pay at the duals.
    fn reduced(&self, column: &Column, duals: &[f64], fleet: f64) -> f64 {
        let paid: f64 = column
            .nodes
            .iter()
            .zip(&column.stops)
            .map(|(&k, &IndexedStop { circles, .. })| self.visit_dual(k as usize, circles, duals))
            .sum();
        column.objective - paid - fleet
    }

    /// Each region's row limit in the master: one visit, or with shared regions its
    /// circles.
    fn row_limits(&self) -> Vec<f64> {
        self.nodes
            .iter()
            .map(|node| {
                if self.shared {
                    self.problem.sites[node.site].circles as f64
                } else {
                    1.0
                }
            })
            .collect()
    }

    fn d(&self, a: u32, b: u32) -> f64 {
        self.distance[a as usize * self.nodes.len() + b as usize]
    }

    /// The column of the single stop `k` with as many circles as fit, if any fit.
    fn single(&self, k: usize) -> Option<Column> {
        let node = &self.nodes[k];
        (1..=node.most).rev().find_map(|circles| {
            let stops = vec![IndexedStop::new(node.site, circles)];
            self.problem.route_feasible(&stops).then(|| Column {
                objective: self.problem.route_objective(&stops),
                stops,
                nodes: vec![k as u32],
            })
        })
    }

    /// The column of a planned route, when every stop is a node.
    fn column_of(&self, route: &[IndexedStop]) -> Option<Column> {
        if route.is_empty() || !self.problem.route_feasible(route) {
            return None;
        }
        let nodes = route
            .iter()
            .map(|&IndexedStop { region: site, .. }| {
                self.nodes
                    .iter()
                    .position(|n| n.site == site)
                    .map(|k| k as u32)
            })
            .collect::<Option<Vec<u32>>>()?;
        Some(Column {
            objective: self.problem.route_objective(route),
            stops: route.to_vec(),
            nodes,
        })
    }

    /// The labelling at prices `duals` (a region each) and `fleet_dual`.
    ///
    /// A `heuristic` pricing offers each visit only the most circles that fit and keeps
    /// at most `HEURISTIC_LABELS` labels a region: it finds good routes fast but proves
    /// nothing, so it returns no `most`.
    fn price(
        &self,
        duals: &[f64],
        fleet_dual: f64,
        options: &Options,
        deadline: &Deadline,
        heuristic: bool,
    ) -> Pricing {
        let bounds = self.completion_bounds(duals);
        let tolerance = 1e-9 * (1.0 + duals.iter().sum::<f64>() + fleet_dual);
        let mut lab = Labelling {
            labels: Vec::new(),
            alive: Vec::new(),
            at_node: vec![Vec::new(); self.nodes.len()],
            queue: std::collections::BinaryHeap::new(),
            best: 0.0,
            found: Vec::new(),
            heuristic,
            fleet_dual,
            tolerance,
        };
        self.offer_last_stops(&mut lab, &bounds, duals);
        let mut popped = 0usize;
        while let Some(std::cmp::Reverse((_, id))) = lab.queue.pop() {
            if !lab.alive[id as usize] {
                continue;
            }
            popped += 1;
            if lab.labels.len() > options.max_labels || (popped % 256 == 0 && deadline.is_over()) {
                return Pricing {
                    most: None,
                    columns: self.columns(&lab.labels, lab.found, options.columns_per_iteration),
                };
            }
            self.extend(&mut lab, id, &bounds, duals);
        }
        Pricing {
            most: (!heuristic).then_some(lab.best + tolerance),
            columns: self.columns(&lab.labels, lab.found, options.columns_per_iteration),
        }
    }

    /// The completion bounds' knapsacks: the most the stops before a label can add, by
    /// the hopper's room and by the battery's.
    fn completion_bounds(&self, duals: &[f64]) -> [Knapsack; 2] {
        let visit_value = |k: usize| {
            let node = &self.nodes[k];
            node.weight * node.most as f64 - self.visit_dual(k, node.most, duals)
        };
        let by_payload = Knapsack::new(
            (0..self.nodes.len())
                .map(|k| {
                    (
                        visit_value(k),
                        self.nodes[k].seed * self.nodes[k].most as f64,
                    )
                })
                .collect(),
        );
        let by_energy = Knapsack::new(
            (0..self.nodes.len())
                .map(|k| {
                    let node = &self.nodes[k];
                    (
                        visit_value(k),
                        node.task * node.most as f64 + self.flight_empty * node.half_legs,
                    )
                })
                .collect(),
        );
        [by_payload, by_energy]
    }

    /// The most the stops before a label at `node` with `load` and `energy` can add.
    fn completion(&self, bounds: &[Knapsack; 2], load: f64, energy: f64, node: &Node) -> f64 {
        let room = self.energy_cap
            - energy
            - (self.problem.flight_j_per_m(load) - self.flight_empty) * node.from_depot;
        bounds[0]
            .at(self.payload_cap - load)
            .min(bounds[1].at(room))
    }

    /// The first labels: each region as the last stop, flying home empty.
    fn offer_last_stops(&self, lab: &mut Labelling, bounds: &[Knapsack; 2], duals: &[f64]) {
        let heuristic = lab.heuristic;
        for (k, node) in self.nodes.iter().enumerate() {
            let flight = node.to_landing * self.flight_empty;
            for choice in 1..=node.most {
                let circles = circle_choice(node.most, choice, heuristic);
                let load = node.seed * circles as f64;
                let energy = flight + node.task * circles as f64;
                if energy + node.from_depot * self.problem.flight_j_per_m(load) > self.energy_cap {
                    if heuristic {
                        continue;
                    }
                    break;
                }
                let label = Label {
                    node: k as u32,
                    parent: NONE,
                    circles,
                    load,
                    energy,
                    profit: node.weight * circles as f64 - self.visit_dual(k, circles, duals),
                    memory: 1,
                };
                if label.profit + self.completion(bounds, load, energy, node) - lab.fleet_dual
                    <= lab.best + lab.tolerance
                {
                    continue;
                }
                lab.offer(label);
            }
        }
    }

    /// Label `id` extended by one stop before it, at every region its ng-memory allows.
    fn extend(&self, lab: &mut Labelling, id: u32, bounds: &[Knapsack; 2], duals: &[f64]) {
        let heuristic = lab.heuristic;
        let from = lab.labels[id as usize];
        let here = &self.nodes[from.node as usize];
        let flight_per_m = self.problem.flight_j_per_m(from.load);
        // The ng neighbours the route may not visit next: those it remembers.
        let forbidden: Vec<u32> = here
            .ng
            .iter()
            .enumerate()
            .filter(|&(b, _)| from.memory & (1 << b) != 0)
            .map(|(_, &j)| j)
            .collect();
        for (k, node) in self.nodes.iter().enumerate() {
            let k32 = k as u32;
            if forbidden.contains(&k32) {
                continue;
            }
            // The new memory: what it remembers that is in `k`'s neighbourhood, and `k`.
            let mut memory = 1u32;
            for (b, &j) in node.ng.iter().enumerate().skip(1) {
                if forbidden.contains(&j) {
                    memory |= 1 << b;
                }
            }
            let base = from.energy + self.d(k32, from.node) * flight_per_m;
            for choice in 1..=node.most {
                let circles = circle_choice(node.most, choice, heuristic);
                let load = from.load + node.seed * circles as f64;
                let energy = base + node.task * circles as f64;
                if load > self.payload_cap
                    || energy + node.from_depot * self.problem.flight_j_per_m(load)
                        > self.energy_cap
                {
                    if heuristic {
                        continue;
                    }
                    break;
                }
                let profit =
                    from.profit + node.weight * circles as f64 - self.visit_dual(k, circles, duals);
                if profit + self.completion(bounds, load, energy, node) - lab.fleet_dual
                    <= lab.best + lab.tolerance
                {
                    continue;
                }
                let label = Label {
                    node: k32,
                    parent: id,
                    circles,
                    load,
                    energy,
                    profit,
                    memory,
                };
                lab.offer(label);
                if heuristic {
                    break;
                }
            }
        }
    }

    /// The best `want` distinct feasible routes among the labels `found`.
    fn columns(&self, labels: &[Label], mut found: Vec<(f64, u32)>, want: usize) -> Vec<Column> {
        found.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut out: Vec<Column> = Vec::new();
        for (_, id) in found {
            if out.len() >= want {
                break;
            }
            let mut nodes = Vec::new();
            let mut stops = Vec::new();
            let mut at = id;
            while at != NONE {
                let l = &labels[at as usize];
                nodes.push(l.node);
                stops.push(IndexedStop::new(
                    self.nodes[l.node as usize].site,
                    l.circles,
                ));
                at = l.parent;
            }
            // An ng-route may visit a region twice; the master counts both visits.
            if !self.problem.route_feasible(&stops) {
                continue;
            }
            if out.iter().any(|c| c.stops == stops) {
                continue;
            }
            out.push(Column {
                objective: self.problem.route_objective(&stops),
                stops,
                nodes,
            });
        }
        out
    }
}

/// A visit's coefficient in its region's master row: one visit, or with shared regions
/// its circles.
fn row_coefficient(shared: bool, circles: u32) -> f64 {
    if shared {
        circles as f64
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The knapsack's value grows with capacity, counts free visits in full and never
    /// exceeds the sum of the visits' values.
    #[test]
    fn the_completion_knapsack_is_monotone_and_capped() {
        let k = Knapsack::new(vec![(4.0, 2.0), (3.0, 3.0), (1.0, 0.0), (-2.0, 1.0)]);
        assert_eq!(k.at(0.0), 1.0);
        assert_eq!(k.at(2.0), 5.0);
        assert_eq!(k.at(3.5), 6.5);
        assert_eq!(k.at(100.0), 8.0);
    }
}
