//! The column generation's loop: the master problem over the columns found so far, its
//! duals priced (by the labelling of the parent module, or the relaxed programme of
//! `relaxed`) at each iteration, and the least Farley bound proved. Below the module's
//! top, beside `relaxed`, as both use the parent's pricer and the loop uses both.

use super::relaxed::{self, LoadGrid};
use super::{
    row_coefficient, Column, Options, Outcome, Pricer, Pricing, PricingChoice, MAX_REGIONS,
};
use crate::bound::common::{servable, ROUND_UP};
use crate::planner::Deadline;
use crate::problem::{IndexedStop, Problem};

/// The master problem, `max sum c_r x_r` subject to `sum_r a_ir x_r <= b_i`, `sum_r x_r
/// <= m`, `x >= 0`, solved from scratch at each iteration by Clarabel's interior-point
/// method. Its duals are the centre of the optimal face rather than a vertex, which
/// steadies the column generation (a vertex simplex cycled on this degenerate problem).
#[derive(Debug)]
struct Master {
    regions: usize,
    uavs: usize,
    /// Each region's row limit ([`Pricer::row_limits`]).
    limits: Vec<f64>,
    /// Whether a column's coefficient in a region's row is its circles there (shared
    /// regions) or its visits.
    shared: bool,
    columns: Vec<(Vec<u32>, f64)>,
    /// The columns' routes, in the same order.
    stops: Vec<Vec<IndexedStop>>,
    known: std::collections::BTreeSet<Vec<IndexedStop>>,
}

impl Master {
    fn new(limits: Vec<f64>, uavs: usize, shared: bool) -> Self {
        Master {
            regions: limits.len(),
            uavs,
            limits,
            shared,
            columns: Vec::new(),
            stops: Vec::new(),
            known: std::collections::BTreeSet::new(),
        }
    }

    fn has(&self, column: &Column) -> bool {
        self.known.contains(&column.stops)
    }

    fn add(&mut self, column: &Column) {
        if self.known.insert(column.stops.clone()) {
            self.columns.push((column.nodes.clone(), column.objective));
            self.stops.push(column.stops.clone());
        }
    }

    /// Column `k`'s coefficients, by region row: its visits there, or its circles there
    /// with shared regions (an ng-route may stop at a region twice: both count).
    fn coefficients(&self, k: usize) -> Vec<(usize, f64)> {
        let mut rows: Vec<(usize, f64)> = self.columns[k]
            .0
            .iter()
            .zip(&self.stops[k])
            .map(|(&node, &IndexedStop { circles, .. })| {
                (node as usize, row_coefficient(self.shared, circles))
            })
            .collect();
        rows.sort_by_key(|&(row, _)| row);
        let mut merged: Vec<(usize, f64)> = Vec::with_capacity(rows.len());
        for (row, a) in rows {
            match merged.last_mut() {
                Some((last, sum)) if *last == row => *sum += a,
                _ => merged.push((row, a)),
            }
        }
        merged
    }

    /// The master's dual objective at `duals` and `fleet`: `sum_i b_i pi_i + m pi0`.
    fn dual_value(&self, duals: &[f64], fleet: f64) -> f64 {
        self.limits
            .iter()
            .zip(duals)
            .map(|(b, pi)| b * pi)
            .sum::<f64>()
            + self.uavs as f64 * fleet
    }

    /// Drops all but the `keep` columns of highest reduced profit at the duals, once there
    /// are twice as many: the master's solve grows with its columns, and those far below
    /// zero are not in its solution. A dropped column may come back from a pricing.
    fn prune(&mut self, duals: &[f64], fleet: f64, keep: usize) {
        if self.columns.len() <= 2 * keep {
            return;
        }
        // Summed in route order, as the pricings sum a column's duals.
        let reduced = |k: usize| {
            let (nodes, objective) = &self.columns[k];
            let paid: f64 = nodes
                .iter()
                .zip(&self.stops[k])
                .map(|(&node, &IndexedStop { circles, .. })| {
                    row_coefficient(self.shared, circles) * duals[node as usize]
                })
                .sum();
            objective - paid - fleet
        };
        let reduced: Vec<f64> = (0..self.columns.len()).map(reduced).collect();
        let mut order: Vec<usize> = (0..self.columns.len()).collect();
        order.sort_by(|&a, &b| reduced[b].total_cmp(&reduced[a]));
        let mut kept = vec![false; self.columns.len()];
        for &k in order.iter().take(keep) {
            kept[k] = true;
        }
        let mut k = 0;
        self.columns.retain(|_| {
            k += 1;
            kept[k - 1]
        });
        let mut k = 0;
        self.stops.retain(|_| {
            k += 1;
            kept[k - 1]
        });
        self.known = self.stops.iter().cloned().collect();
    }

    /// The region duals and the fleet dual (clamped to be non-negative), or `None` when
    /// the solver fails.
    fn solve(&self) -> Option<(Vec<f64>, f64)> {
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::{
            DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
        };
        let (n, r) = (self.regions, self.columns.len());
        let rows = n + 1 + r;
        let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
        for k in 0..r {
            for (row, a) in self.coefficients(k) {
                rowval.push(row);
                nzval.push(a);
            }
            rowval.extend([n, n + 1 + k]);
            nzval.extend([1.0, -1.0]);
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(rows, r, colptr, rowval, nzval);
        let p = CscMatrix::<f64>::zeros((r, r));
        let q: Vec<f64> = self.columns.iter().map(|(_, c)| -c).collect();
        let mut b = self.limits.clone();
        b.push(self.uavs as f64);
        b.extend(std::iter::repeat_n(0.0, r));
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .build()
            .ok()?;
        let cones = [NonnegativeConeT(rows)];
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
        solver.solve();
        let sol = &solver.solution;
        if !matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            return None;
        }
        let duals: Vec<f64> = sol.z[..n].iter().map(|&v| v.max(0.0)).collect();
        let fleet = sol.z[n].max(0.0);
        let finite = fleet.is_finite() && duals.iter().all(|v| v.is_finite());
        finite.then_some((duals, fleet))
    }
}

/// Whether `problem` has more regions in reach than the column generation takes
/// ([`MAX_REGIONS`]): a caller can then skip what it would seed it with.
pub fn too_large(problem: &Problem) -> bool {
    servable(problem).len() > MAX_REGIONS
}

/// The column generation from the routes of `plans` (any feasible plans; the better they
/// are, the sooner the duals are good), until it converges, runs `options.max_iterations`
/// or the `deadline` is over.
pub fn column_generation(
    problem: &Problem,
    plans: &[Vec<Vec<IndexedStop>>],
    options: &Options,
    deadline: &Deadline,
) -> Outcome {
    if too_large(problem) {
        return Outcome {
            bound: None,
            master: 0.0,
            iterations: 0,
            columns: 0,
            converged: false,
            too_large: true,
        };
    }
    let pricer = Pricer::new(problem, options.ng_size, options.shared_regions);
    let n = pricer.nodes.len();
    let m = problem.uavs as f64;
    if n == 0 {
        return Outcome {
            bound: Some(0.0),
            master: 0.0,
            iterations: 0,
            columns: 0,
            converged: true,
            too_large: false,
        };
    }
    let mut master = Master::new(pricer.row_limits(), problem.uavs, options.shared_regions);
    for k in 0..n {
        if let Some(c) = pricer.single(k) {
            master.add(&c);
        }
    }
    for route in plans.iter().flatten() {
        if let Some(c) = pricer.column_of(route) {
            master.add(&c);
        }
    }
    let mut outcome = Outcome {
        bound: None,
        master: 0.0,
        iterations: 0,
        columns: master.columns.len(),
        converged: false,
        too_large: false,
    };
    let load_grid = LoadGrid::new(&pricer);
    // Many circles a region make the exact labelling's labels too many (each visit
    // offers every count): such fields go to the relaxed programme at once.
    let circles: usize = pricer.nodes.iter().map(|n| n.most as usize).sum();
    let mut mode = match (load_grid, options.pricing) {
        (None, _) | (Some(_), PricingChoice::Labelling) => Mode::Exact { fallback: false },
        (Some(_), PricingChoice::Relaxed) => Mode::Relaxed,
        (Some(_), PricingChoice::Auto) if circles > MANY_CIRCLES * n => Mode::Relaxed,
        (Some(_), PricingChoice::Auto) => Mode::Exact { fallback: true },
    };
    let mut theta = None;
    // The duals of the least bound so far: pricing at a point between them and the
    // master's duals (Wentges' smoothing) keeps the duals from swinging.
    let mut centre: Option<(Vec<f64>, f64)> = None;
    while outcome.iterations < options.max_iterations && !deadline.is_over() {
        let Some((duals, fleet)) = master.solve() else {
            break;
        };
        // The master's duals prove nothing until priced: past the deadline, stop here.
        if deadline.is_over() {
            break;
        }
        outcome.iterations += 1;
        let value: f64 = master.dual_value(&duals, fleet);
        outcome.master = value;
        if outcome
            .bound
            .is_some_and(|b| b <= value * (1.0 + 1e-9) + 1e-9)
        {
            outcome.converged = true;
            break;
        }
        let mut added = 0;
        for smoothed in [true, false] {
            let (at, at_fleet) = match (&centre, smoothed) {
                (Some((c, c0)), true) => (
                    c.iter()
                        .zip(&duals)
                        .map(|(a, b)| SMOOTHING * a + (1.0 - SMOOTHING) * b)
                        .collect::<Vec<f64>>(),
                    SMOOTHING * c0 + (1.0 - SMOOTHING) * fleet,
                ),
                (_, true) => continue,
                (_, false) => (duals.clone(), fleet),
            };
            let pricing = price_at(
                &pricer, &at, at_fleet, options, deadline, &mut mode, load_grid, &mut theta,
                &master,
            );
            if let Some(most) = pricing.most {
                let at_value: f64 = master.dual_value(&at, at_fleet);
                let farley = (at_value + m * most.max(0.0)) * (1.0 + ROUND_UP);
                if outcome.bound.is_none_or(|b| farley < b) {
                    outcome.bound = Some(farley);
                    centre = Some((at.clone(), at_fleet));
                }
                if options.stop_below.is_some_and(|enough| farley < enough) {
                    outcome.columns = master.columns.len();
                    return outcome;
                }
                if matches!(mode, Mode::Exact { .. })
                    && most <= 1e-9 * at_value.max(1.0)
                    && !smoothed
                {
                    outcome.converged = true;
                }
            }
            // The routes that improve the master at its own duals.
            for c in &pricing.columns {
                let reduced = pricer.reduced(c, &duals, fleet);
                if reduced > 1e-9 * (1.0 + c.objective) && !master.has(c) {
                    master.add(c);
                    added += 1;
                }
            }
            if added > 0 || outcome.converged {
                break;
            }
        }
        master.prune(&duals, fleet, KEPT_COLUMNS);
        outcome.columns = master.columns.len();
        if added == 0 {
            // Converged, or nothing new to price against: the duals would not move.
            break;
        }
    }
    outcome
}

/// Circles a region on average above which the relaxed programme proves the bound.
const MANY_CIRCLES: usize = 4;

/// Columns the master keeps when it prunes (at twice as many).
const KEPT_COLUMNS: usize = 2000;

/// The share of the centre in the smoothed duals.
const SMOOTHING: f64 = 0.5;

/// Which pricing proves the bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// The labelling, exact over ng-routes; with a fallback to the relaxed programme
    /// when it runs out of labels.
    Exact { fallback: bool },
    /// The relaxed programme over the load.
    Relaxed,
}

/// One pricing at the duals `duals` and `fleet`: a heuristic labelling, and when it finds
/// nothing new, the proving one (the labelling, or the relaxed programme once the
/// labelling has run out of labels).
#[allow(clippy::too_many_arguments)]
fn price_at(
    pricer: &Pricer,
    duals: &[f64],
    fleet: f64,
    options: &Options,
    deadline: &Deadline,
    mode: &mut Mode,
    load_grid: Option<LoadGrid>,
    theta: &mut Option<f64>,
    master: &Master,
) -> Pricing {
    let mut pricing = pricer.price(duals, fleet, options, deadline, true);
    if *mode == Mode::Relaxed {
        if let Some(grid) = load_grid.filter(|_| !deadline.is_over()) {
            let (most, columns, best_theta) = relaxed::price(
                pricer,
                grid,
                duals,
                fleet,
                *theta,
                options.columns_per_iteration,
                deadline,
            );
            *theta = Some(best_theta);
            pricing.columns.extend(columns);
            pricing.most = Some(most);
        }
        return pricing;
    }
    if pricing.columns.iter().any(|c| !master.has(c)) {
        return pricing;
    }
    let exact = pricer.price(duals, fleet, options, deadline, false);
    if exact.most.is_none() && *mode == (Mode::Exact { fallback: true }) && !deadline.is_over() {
        *mode = Mode::Relaxed;
        let mut relaxed = price_at(
            pricer, duals, fleet, options, deadline, mode, load_grid, theta, master,
        );
        relaxed.columns.extend(exact.columns);
        return relaxed;
    }
    exact
}
