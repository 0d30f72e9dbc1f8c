//! The relaxed pricing for fields of many circles a region, where the exact labelling has
//! too many labels: a dynamic programme over each region and the load on board (rounded
//! down to a grid), with the battery's limit priced by a multiplier `theta` instead of
//! kept.
//!
//! **Why it bounds.** Take any feasible route. Walk it backward from the landing site,
//! rounding the load down to the grid after each stop: every leg is costed at no more than
//! its true load, so the programme holds a path with the same reduced profit and no more
//! energy `E <= E_max`, and the hopper's limit still holds. Its value, reduced profit
//! `- theta E + theta E_max`, is at least the route's reduced profit for every `theta >= 0`.
//! The programme allows more (revisits, though never straight back: i, j, i; the
//! battery overrun), so its best value is an
//! upper bound on what any route earns: every evaluated `theta` gives one, and the least
//! is kept. The value is convex in `theta`, with slope `E_max` less the energy of the best
//! path, which the search below follows.

use super::{Column, Pricer, NONE};
use crate::planner::Deadline;
use crate::problem::IndexedStop;

/// The finest grid: at most this many load steps.
const MOST_STEPS: usize = 2000;

/// Regions times steps at most.
const MOST_STATES: usize = 400_000;

/// Evaluations of the multiplier at most per pricing.
const EVALUATIONS: usize = 10;

/// Evaluations when starting from the last pricing's multiplier.
const WARM_EVALUATIONS: usize = 5;

/// The load grid: `step` kilograms, `steps` of them up to the hopper.
#[derive(Debug, Clone, Copy)]
pub(super) struct LoadGrid {
    step: f64,
    steps: usize,
}

impl LoadGrid {
    /// The grid for `pricer`'s regions: a step no larger than a whole number of steps of
    /// the lightest circle, so every stop moves up the grid (the programme needs no
    /// cycles). `None` when a circle weighs nothing (the load cannot order the stops).
    pub(super) fn new(pricer: &Pricer) -> Option<Self> {
        let lightest = pricer
            .nodes
            .iter()
            .map(|n| n.seed)
            .fold(f64::INFINITY, f64::min);
        let q = pricer.problem.payload_kg;
        if lightest.is_nan() || lightest <= 0.0 || !q.is_finite() || q <= 0.0 {
            return None;
        }
        // Fewer steps on big fields: the programme holds two entries a region and step.
        let most = (MOST_STATES / pricer.nodes.len().max(1)).clamp(MOST_STEPS / 10, MOST_STEPS);
        let per_circle = ((most as f64 * lightest / q).floor() as usize).max(1);
        let step = lightest / per_circle as f64;
        let steps = (q / step).floor() as usize + 1;
        (steps <= 4 * MOST_STEPS).then_some(LoadGrid { step, steps })
    }
}

/// One of a state's two best partial routes: its value, the stop it flies to next
/// (`NONE`: the landing site), and where it came from (for a stop: the load step before
/// its circles, their count, and which arrival; for an arrival: which of the next stop's
/// two).
#[derive(Debug, Clone, Copy)]
struct Entry {
    value: f64,
    next: u32,
    via: u32,
    from_step: u32,
    circles: u32,
}

impl Entry {
    /// No route (its `next` matches no stop and not the landing site).
    const EMPTY: Entry = Entry {
        value: f64::NEG_INFINITY,
        next: NONE - 1,
        via: 0,
        from_step: 0,
        circles: 0,
    };
}

/// Keeps in `slots` the two best entries with different next stops.
fn offer(slots: &mut [Entry; 2], e: Entry) {
    if e.next == slots[0].next {
        if e.value > slots[0].value {
            slots[0] = e;
        }
    } else if e.next == slots[1].next {
        if e.value > slots[1].value {
            slots[1] = e;
            if slots[1].value > slots[0].value {
                slots.swap(0, 1);
            }
        }
    } else if e.value > slots[0].value {
        slots[1] = slots[0];
        slots[0] = e;
    } else if e.value > slots[1].value {
        slots[1] = e;
    }
}

/// One evaluation: the best value over paths at `theta` (with `theta E_max` and less the
/// fleet dual: a bound on any route's reduced profit), the energy of the best path, and
/// the best feasible routes met.
struct Evaluation {
    bound: f64,
    energy: f64,
    columns: Vec<Column>,
}

fn evaluate(
    pricer: &Pricer,
    grid: LoadGrid,
    duals: &[f64],
    fleet_dual: f64,
    theta: f64,
    want: usize,
) -> Evaluation {
    let problem = pricer.problem;
    let (tables, mut ends) = Tables::fill(pricer, grid, duals, theta);
    ends.sort_by(|a, b| b.0.total_cmp(&a.0));
    let best = ends.first().map_or(0.0, |e| e.0);
    let mut columns = Vec::new();
    let mut energy = 0.0;
    for (rank, &(_, j, b)) in ends.iter().take(want.max(1) * 4).enumerate() {
        let (stops, path, relaxed_energy) = tables.backtrack(pricer, j as usize, b as usize);
        if rank == 0 {
            energy = relaxed_energy;
        }
        if columns.len() < want && problem.route_feasible(&stops) {
            let column = Column {
                objective: problem.route_objective(&stops),
                stops,
                nodes: path,
            };
            let reduced = pricer.reduced(&column, duals, fleet_dual);
            if reduced > 1e-9 * (1.0 + column.objective)
                && !columns.iter().any(|c: &Column| c.stops == column.stops)
            {
                columns.push(column);
            }
        }
    }
    Evaluation {
        bound: best + theta * pricer.energy_cap - fleet_dual,
        energy,
        columns,
    }
}

/// The programme's states, a region and a load step each: `value`, the best two partial
/// routes (with different next stops, so that no path turns straight back: i, j, i) from
/// a stop at the region (circles counted) with that load; `arrive`, the same before the
/// stop's circles and its dual.
struct Tables {
    grid: LoadGrid,
    value: Vec<[Entry; 2]>,
    arrive: Vec<[Entry; 2]>,
}

impl Tables {
    fn at(&self, node: usize, step: usize) -> usize {
        node * self.grid.steps + step
    }

    /// The programme at `theta`, load step by load step; with every whole route (taking
    /// off from the depot into a stop) as (value, stop, step).
    fn fill(
        pricer: &Pricer,
        grid: LoadGrid,
        duals: &[f64],
        theta: f64,
    ) -> (Tables, Vec<(f64, u32, u32)>) {
        let nodes = &pricer.nodes;
        let n = nodes.len();
        let mut tables = Tables {
            grid,
            value: vec![[Entry::EMPTY; 2]; n * grid.steps],
            arrive: vec![[Entry::EMPTY; 2]; n * grid.steps],
        };
        let f0 = pricer.flight_empty;
        for (i, node) in nodes.iter().enumerate() {
            let k = tables.at(i, 0);
            tables.arrive[k][0] = Entry {
                value: -theta * f0 * node.to_landing,
                next: NONE,
                ..Entry::EMPTY
            };
        }
        let mut ends: Vec<(f64, u32, u32)> = Vec::new();
        for b in 0..grid.steps {
            let load = b as f64 * grid.step;
            if b > 0 {
                let per_m = theta * pricer.problem.flight_j_per_m(load);
                tables.fly_legs(pricer, b, per_m, &mut ends);
            }
            tables.make_stops(pricer, duals, theta, b, load);
        }
        (tables, ends)
    }

    /// At load step `b`: every stop's best partial routes flown back along each leg into
    /// the stop before it, and taken off from the depot as whole routes.
    fn fly_legs(&mut self, pricer: &Pricer, b: usize, per_m: f64, ends: &mut Vec<(f64, u32, u32)>) {
        let n = pricer.nodes.len();
        for j in 0..n {
            let here = self.value[self.at(j, b)];
            if here[0].value == f64::NEG_INFINITY {
                continue;
            }
            // The whole route: take off from the depot into `j`.
            ends.push((
                here[0].value - per_m * pricer.nodes[j].from_depot,
                j as u32,
                b as u32,
            ));
            let row = &pricer.distance[j * n..(j + 1) * n];
            for (i, &d) in row.iter().enumerate() {
                if i == j {
                    continue;
                }
                // Not back to `i` straight after `j`.
                let via = usize::from(here[0].next == i as u32);
                let v = here[via].value;
                if v == f64::NEG_INFINITY {
                    continue;
                }
                let k = self.at(i, b);
                offer(
                    &mut self.arrive[k],
                    Entry {
                        value: v - per_m * d,
                        next: j as u32,
                        via: via as u32,
                        ..Entry::EMPTY
                    },
                );
            }
        }
    }

    /// At load step `b`: every arrival's stop made with each number of circles that fits,
    /// up the grid to the load it leaves with.
    fn make_stops(&mut self, pricer: &Pricer, duals: &[f64], theta: f64, b: usize, load: f64) {
        let grid = self.grid;
        for (i, node) in pricer.nodes.iter().enumerate() {
            // A region's dual is paid per visit, or per circle with shared regions.
            let (per_visit, per_circle) = if pricer.shared {
                (0.0, duals[i])
            } else {
                (duals[i], 0.0)
            };
            let gain = node.weight - per_circle - theta * node.task;
            for (via, a) in self.arrive[self.at(i, b)].into_iter().enumerate() {
                if a.value == f64::NEG_INFINITY {
                    continue;
                }
                let base = a.value - per_visit;
                for circles in 1..=node.most {
                    let l = load + node.seed * circles as f64;
                    if l > pricer.payload_cap {
                        break;
                    }
                    let nb = ((l / grid.step).floor() as usize).min(grid.steps - 1);
                    let k = self.at(i, nb);
                    offer(
                        &mut self.value[k],
                        Entry {
                            value: base + gain * circles as f64,
                            next: a.next,
                            via: via as u32,
                            from_step: b as u32,
                            circles,
                        },
                    );
                }
            }
        }
    }

    /// The route of the best state at stop `j` with load step `b`, followed to the
    /// landing site: its stops, its regions, and its energy at the grid's loads.
    fn backtrack(&self, pricer: &Pricer, j: usize, b: usize) -> (Vec<IndexedStop>, Vec<u32>, f64) {
        let (problem, nodes, step_kg) = (pricer.problem, &pricer.nodes, self.grid.step);
        let (mut node, mut step, mut entry) = (j, b, 0usize);
        let mut stops = Vec::new();
        let mut path = Vec::new();
        let mut relaxed_energy = 0.0;
        let mut first = true;
        loop {
            let v = self.value[self.at(node, step)][entry];
            stops.push(IndexedStop::new(nodes[node].site, v.circles));
            path.push(node as u32);
            let load = step as f64 * step_kg;
            if first {
                relaxed_energy += nodes[node].from_depot * problem.flight_j_per_m(load);
                first = false;
            }
            relaxed_energy += nodes[node].task * v.circles as f64;
            let a = self.arrive[self.at(node, v.from_step as usize)][v.via as usize];
            let from_load = v.from_step as f64 * step_kg;
            if a.next == NONE {
                relaxed_energy += pricer.flight_empty * nodes[node].to_landing;
                break;
            }
            relaxed_energy += pricer.d(node as u32, a.next) * problem.flight_j_per_m(from_load);
            node = a.next as usize;
            step = v.from_step as usize;
            entry = a.via as usize;
        }
        (stops, path, relaxed_energy)
    }
}

/// The least bound on a route's reduced profit over the multipliers tried, searching from
/// `theta` (the last pricing's best, or `None`), with the routes met; the best multiplier
/// for the next pricing.
pub(super) fn price(
    pricer: &Pricer,
    grid: LoadGrid,
    duals: &[f64],
    fleet_dual: f64,
    theta: Option<f64>,
    want: usize,
    deadline: &Deadline,
) -> (f64, Vec<Column>, f64) {
    // A first guess: objective per joule of task energy, the scale of the trade.
    let guess = theta.unwrap_or_else(|| {
        let (w, t): (f64, f64) = pricer
            .nodes
            .iter()
            .map(|n| (n.weight, n.task))
            .fold((0.0, 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
        if t > 0.0 {
            w / t
        } else {
            1.0 / pricer.energy_cap.max(1.0)
        }
    });
    let mut columns: Vec<Column> = Vec::new();
    let mut best = (f64::INFINITY, guess);
    let mut run = |theta: f64, columns: &mut Vec<Column>| {
        let e = evaluate(pricer, grid, duals, fleet_dual, theta, want);
        for c in e.columns {
            if columns.len() < want && !columns.iter().any(|o| o.stops == c.stops) {
                columns.push(c);
            }
        }
        if e.bound < best.0 {
            best = (e.bound, theta);
        }
        // The slope: positive when the best path uses less than the battery.
        pricer.energy_cap - e.energy
    };
    // Bracket the minimum by doubling or halving (by a smaller factor from the last
    // pricing's multiplier, which moves little), then bisect on the slope's sign.
    let (factor, evaluations) = if theta.is_some() {
        (1.25, WARM_EVALUATIONS)
    } else {
        (2.0, EVALUATIONS)
    };
    let (mut lo, mut hi);
    let slope = run(guess, &mut columns);
    let mut used = 1;
    if slope > 0.0 {
        hi = guess;
        lo = guess / factor;
        while used < evaluations / 2 && !deadline.is_over() && run(lo, &mut columns) > 0.0 {
            hi = lo;
            lo /= factor;
            used += 1;
        }
    } else {
        lo = guess;
        hi = guess * factor;
        while used < evaluations / 2 && !deadline.is_over() && run(hi, &mut columns) <= 0.0 {
            lo = hi;
            hi *= factor;
            used += 1;
        }
    }
    // Every multiplier's value is a bound, so the search may stop at the deadline.
    while used < evaluations && !deadline.is_over() {
        let mid = (lo * hi).sqrt();
        if run(mid, &mut columns) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        used += 1;
    }
    (best.0, columns, best.1)
}
