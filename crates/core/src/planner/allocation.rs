//! Area allocation for a fixed visiting order: the circles per stop that maximize the
//! objective under the payload and energy limits, with load-dependent flight energy,
//! every stop of the order keeping at least one circle. Exact method: branch and bound.
//!
//! **Relaxation.** With the circles `x` relaxed to reals in a box `lo <= x <= hi`, the
//! route energy `E(x) = sum_k D_k f(L_k) + sum_j t_j x_j`, `L_k = sum_{j >= k} q_j x_j` the
//! load on the leg into stop `k`, is convex (`f` is convex and each `L_k` is linear), so
//! for any point `x^` the tangent `E(x^) + g . (x - x^)`, `g = grad E(x^)`, is below it
//! everywhere. Every allocation of the box that fits the battery therefore satisfies the
//! linear cut `g . x <= E_max - E(x^) + g . x^`, and the payload row `q . x <= Q`. The
//! linear programme over the box with these two rows bounds the node. Its value is
//! `min_{mu >= 0} mu Q + K(mu)`, `K(mu)` the fractional knapsack of profits `w - mu q`
//! under the energy row; every `mu` gives a valid bound, and a golden-section search finds
//! a near-minimal one. The tangent is taken again at the programme's own solution a few
//! times, keeping the least bound, since the tangent at the relaxation's optimum gives the
//! relaxation's exact value.
//!
//! **Branching.** A fractional circle count `v` of the relaxed solution splits the box into
//! `x_j <= floor(v)` and `x_j >= ceil(v)`; with none fractional, the widest variable is
//! split at its middle. Every split shrinks the box, so the search ends. A node whose
//! bound does not beat the incumbent by the requested gap is pruned; the incumbent starts
//! from the caller's own allocation and improves by rounding each node's relaxed solution
//! down and growing it. Every incumbent is checked with the evaluator's own route cost.
//!
//! **Budget.** With gap 0 and no node limit the result is optimal (tested against
//! exhaustive search). Routes of 30 stops with 35 circles each hold near-ties that make a
//! proof of optimality slow, so the planners pass a relative gap and a node limit
//! ([`Search::POLISH`]); the result carries the best bound proven, so every allocation
//! says how far from optimal it can be.

use crate::problem::{IndexedStop, Place, Problem, ENERGY_RTOL};

/// How hard the search tries: it stops proving once every open box's bound is within a
/// relative `gap` of the incumbent, or after `nodes` boxes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Search {
    pub gap: f64,
    pub nodes: usize,
}

impl Search {
    /// Optimal (to rounding), however long it takes.
    pub const EXACT: Search = Search {
        gap: 1e-9,
        nodes: usize::MAX,
    };
    /// The planners' final polish: within 0.01 % of optimal, or the best of 400 boxes.
    pub const POLISH: Search = Search {
        gap: 1e-4,
        nodes: 400,
    };
}

/// What the allocation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Allocation {
    /// The stops in the given order (empty when no allocation with a circle per stop fits).
    pub stops: Vec<IndexedStop>,
    pub objective: f64,
    /// A proven upper bound on the objective of any allocation of this order.
    pub bound: f64,
}

impl Allocation {
    /// Whether the allocation is proven optimal (to rounding).
    pub fn is_optimal(&self) -> bool {
        self.bound <= self.objective + 1e-9 * self.objective.abs().max(1.0)
    }
}

/// Tangents taken per node.
const TANGENTS: usize = 3;
/// Golden-section steps on the payload multiplier.
const MULTIPLIER_STEPS: usize = 40;

/// One route's data in order: per stop seed, task energy, weight, circles on offer; the
/// legs `D_0` (depot to the first stop) to `D_n` (the last stop to the landing site).
struct Route<'p, 'a> {
    problem: &'p Problem<'a>,
    order: &'p [usize],
    seed: Vec<f64>,
    task: Vec<f64>,
    weight: Vec<f64>,
    legs: Vec<f64>,
    energy_budget: f64,
}

/// A node's relaxed solution.
struct Relaxed {
    bound: f64,
    x: Vec<f64>,
    /// The energy row's coefficients at the last tangent, to order items when rounding.
    gradient: Vec<f64>,
}

impl<'p, 'a> Route<'p, 'a> {
    fn new(problem: &'p Problem<'a>, order: &'p [usize]) -> Self {
        let sites: Vec<_> = order.iter().map(|&s| problem.sites[s]).collect();
        let mut legs = Vec::with_capacity(order.len() + 1);
        let mut at = Place::Depot;
        for &s in order {
            legs.push(problem.leg_m(at, Place::Site(s)));
            at = Place::Site(s);
        }
        legs.push(problem.leg_m(at, Place::Landing));
        Route {
            problem,
            order,
            seed: sites.iter().map(|s| s.seed_kg).collect(),
            // The least energy a circle adds (its task, and in the physical model an empty
            // hover): with it `E(x)` stays convex and below the route's energy, so every
            // bound holds; incumbents are costed exactly.
            task: sites.iter().map(|s| s.least_j_per_circle).collect(),
            weight: sites.iter().map(|s| s.weight).collect(),
            legs,
            energy_budget: problem.energy_j * (1.0 + ENERGY_RTOL),
        }
    }

    fn len(&self) -> usize {
        self.order.len()
    }

    /// `E(x)` and its gradient, for real circle counts.
    fn energy_and_gradient(&self, x: &[f64]) -> (f64, Vec<f64>) {
        let n = self.len();
        let mut load = vec![0.0; n];
        let mut on_board = 0.0;
        for j in (0..n).rev() {
            on_board += self.seed[j] * x[j];
            load[j] = on_board;
        }
        let mut energy = self.legs[n] * self.problem.flight_j_per_m(0.0);
        let mut carried = 0.0; // sum over legs k <= j of D_k f'(L_k)
        let mut gradient = vec![0.0; n];
        for j in 0..n {
            energy += self.legs[j] * self.problem.flight_j_per_m(load[j]) + self.task[j] * x[j];
            carried += self.legs[j] * self.problem.flight_slope(load[j]);
            gradient[j] = self.task[j] + self.seed[j] * carried;
        }
        (energy, gradient)
    }

    fn stops(&self, x: &[u32]) -> Vec<IndexedStop> {
        self.order
            .iter()
            .zip(x)
            .map(|(&region, &circles)| IndexedStop::new(region, circles))
            .collect()
    }

    /// Whether integral circles fit, by the evaluator's own cost.
    fn fits(&self, x: &[u32]) -> bool {
        let cost = self.problem.cost_of(
            self.order
                .iter()
                .zip(x)
                .map(|(&region, &circles)| IndexedStop::new(region, circles)),
        );
        self.problem.payload_fits(cost.load_kg) && self.problem.energy_fits(cost.energy_j)
    }

    fn objective(&self, x: &[u32]) -> f64 {
        x.iter().zip(&self.weight).map(|(&n, w)| w * n as f64).sum()
    }

    /// The relaxation of the box `lo..=hi` from the tangent point `start`, or `None` when
    /// no allocation of the box can fit.
    fn relax(&self, lo: &[u32], hi: &[u32], start: &[f64]) -> Option<Relaxed> {
        let n = self.len();
        let mut at: Vec<f64> = (0..n)
            .map(|j| start[j].clamp(lo[j] as f64, hi[j] as f64))
            .collect();
        let seed_budget =
            self.problem.payload_kg - (0..n).map(|j| self.seed[j] * lo[j] as f64).sum::<f64>();
        if seed_budget < -1e-12 * self.problem.payload_kg.max(1.0) {
            return None;
        }
        let base: f64 = (0..n).map(|j| self.weight[j] * lo[j] as f64).sum();
        let mut best: Option<Relaxed> = None;
        for _ in 0..TANGENTS {
            let (energy, g) = self.energy_and_gradient(&at);
            let tangent_rhs = self.energy_budget - energy
                + (0..n).map(|j| g[j] * (at[j] - lo[j] as f64)).sum::<f64>();
            if tangent_rhs < -1e-9 * self.energy_budget {
                return None;
            }
            let (value, y) =
                self.linear_programme(lo, hi, &g, tangent_rhs.max(0.0), seed_budget.max(0.0));
            let x: Vec<f64> = (0..n).map(|j| lo[j] as f64 + y[j]).collect();
            let moved = x.iter().zip(&at).any(|(a, b)| (a - b).abs() > 1e-9);
            let bound = base + value;
            if best.as_ref().is_none_or(|b| bound < b.bound) {
                best = Some(Relaxed {
                    bound,
                    x: x.clone(),
                    gradient: g,
                });
            }
            if !moved {
                break;
            }
            at = x;
        }
        best
    }

    /// `max w . y` over `0 <= y <= hi - lo`, `g . y <= energy`, `q . y <= seed`, bounded from
    /// above through the payload multiplier; returns the bound and the knapsack solution at
    /// the best multiplier found.
    fn linear_programme(
        &self,
        lo: &[u32],
        hi: &[u32],
        g: &[f64],
        energy: f64,
        seed: f64,
    ) -> (f64, Vec<f64>) {
        let n = self.len();
        let free: Vec<usize> = (0..n).filter(|&j| hi[j] > lo[j]).collect();
        let mut order = free.clone();
        let mut knapsack = |mu: f64| -> (f64, Vec<f64>, f64) {
            order.sort_by(|&a, &b| {
                let ra = (self.weight[a] - mu * self.seed[a]) / g[a];
                let rb = (self.weight[b] - mu * self.seed[b]) / g[b];
                rb.total_cmp(&ra)
            });
            let mut y = vec![0.0; n];
            let mut left = energy;
            let mut value = mu * seed;
            let mut used_seed = 0.0;
            for &j in &order {
                let profit = self.weight[j] - mu * self.seed[j];
                if profit <= 0.0 || left <= 0.0 {
                    break;
                }
                let room = (hi[j] - lo[j]) as f64;
                let take = room.min(left / g[j]);
                y[j] = take;
                left -= take * g[j];
                value += profit * take;
                used_seed += take * self.seed[j];
            }
            (value, y, used_seed)
        };
        let (v0, y0, s0) = knapsack(0.0);
        if s0 <= seed {
            return (v0, y0); // the payload row holds at mu = 0: this is the programme's optimum
        }
        let mu_max = free
            .iter()
            .map(|&j| self.weight[j] / self.seed[j])
            .fold(0.0, f64::max);
        let (mut best_v, mut best_y) = (v0, y0);
        let (mut a, mut b) = (0.0, mu_max);
        let ratio = 0.5 * (5f64.sqrt() - 1.0);
        let mut c = b - ratio * (b - a);
        let mut d = a + ratio * (b - a);
        let (mut vc, yc, _) = knapsack(c);
        let (mut vd, yd, _) = knapsack(d);
        let (mut yc, mut yd) = (yc, yd);
        for _ in 0..MULTIPLIER_STEPS {
            if vc < vd {
                b = d;
                d = c;
                vd = vc;
                yd = std::mem::take(&mut yc);
                c = b - ratio * (b - a);
                let r = knapsack(c);
                vc = r.0;
                yc = r.1;
            } else {
                a = c;
                c = d;
                vc = vd;
                yc = std::mem::take(&mut yd);
                d = a + ratio * (b - a);
                let r = knapsack(d);
                vd = r.0;
                yd = r.1;
            }
        }
        for (v, y) in [(vc, yc), (vd, yd)] {
            if v < best_v {
                best_v = v;
                best_y = y;
            }
        }
        (best_v, best_y)
    }

    /// An integral allocation near the relaxed `x`: rounded down, then grown a circle at a
    /// time in order of weight per joule of the tangent, while it fits. `None` when even
    /// the rounded-down allocation does not fit.
    fn round(&self, lo: &[u32], hi: &[u32], relaxed: &Relaxed) -> Option<Vec<u32>> {
        let n = self.len();
        let mut x: Vec<u32> = (0..n)
            .map(|j| {
                (relaxed.x[j] + 1e-9)
                    .floor()
                    .clamp(lo[j] as f64, hi[j] as f64) as u32
            })
            .collect();
        if !self.fits(&x) {
            return None;
        }
        let mut by_ratio: Vec<usize> = (0..n).collect();
        by_ratio.sort_by(|&a, &b| {
            (self.weight[b] / relaxed.gradient[b])
                .total_cmp(&(self.weight[a] / relaxed.gradient[a]))
        });
        for j in by_ratio {
            while x[j] < hi[j] {
                x[j] += 1;
                if !self.fits(&x) {
                    x[j] -= 1;
                    break;
                }
            }
        }
        Some(x)
    }
}

/// A box of the search, the bound its parent proved, and the tangent point it found.
struct Node {
    lo: Vec<u32>,
    hi: Vec<u32>,
    bound: f64,
    start: Vec<f64>,
}

/// The best circles per stop for visiting `order` with every stop kept, given the caller's
/// own allocation of that order (`incumbent`, possibly empty) to beat; when nothing beats
/// it, it is returned.
pub fn allocate(
    problem: &Problem,
    order: &[usize],
    incumbent: &[IndexedStop],
    search: Search,
) -> Allocation {
    let route = Route::new(problem, order);
    let n = order.len();
    let hi: Vec<u32> = order
        .iter()
        .map(|&s| {
            let site = &problem.sites[s];
            if site.eligible {
                site.circles
            } else {
                0
            }
        })
        .collect();
    let lo = vec![1u32; n];
    let mut best: Vec<u32> = Vec::new();
    let mut best_objective = 0.0;
    let same_order =
        incumbent.len() == n && incumbent.iter().zip(order).all(|(s, &o)| s.region == o);
    if same_order {
        let x: Vec<u32> = incumbent.iter().map(|s| s.circles).collect();
        if x.iter()
            .zip(&lo)
            .zip(&hi)
            .all(|((v, l), h)| v >= l && v <= h)
            && route.fits(&x)
        {
            best_objective = route.objective(&x);
            best = x;
        }
    }
    // The greatest bound of a box closed without proving it holds nothing better.
    let mut proven = best_objective;
    let beats = |bound: f64, incumbent: f64, gap: f64| bound > incumbent + gap * incumbent.max(1.0);
    let mut stack = Vec::new();
    if n > 0 && hi.iter().all(|&h| h >= 1) {
        stack.push(Node {
            start: hi.iter().map(|&h| h as f64).collect(),
            bound: f64::INFINITY,
            lo,
            hi,
        });
    }
    let mut nodes = 0usize;
    while let Some(node) = stack.pop() {
        if nodes >= search.nodes {
            stack.push(node);
            break;
        }
        nodes += 1;
        let Some(relaxed) = route.relax(&node.lo, &node.hi, &node.start) else {
            continue;
        };
        let bound = relaxed.bound.min(node.bound);
        if let Some(x) = route.round(&node.lo, &node.hi, &relaxed) {
            let o = route.objective(&x);
            if o > best_objective || best.is_empty() {
                best_objective = o;
                best = x;
            }
        }
        if !beats(bound, best_objective, search.gap) {
            proven = proven.max(bound);
            continue;
        }
        // Split on the most fractional count, else the widest variable at its middle.
        let fractional = (0..n)
            .filter(|&j| node.hi[j] > node.lo[j])
            .map(|j| (j, relaxed.x[j] - relaxed.x[j].floor()))
            .filter(|&(_, f)| f > 1e-9 && f < 1.0 - 1e-9)
            .max_by(|a, b| (0.5 - (a.1 - 0.5).abs()).total_cmp(&(0.5 - (b.1 - 0.5).abs())));
        let (j, split) = match fractional {
            Some((j, _)) => (j, relaxed.x[j].floor() as u32),
            None => {
                let j = (0..n).max_by_key(|&j| node.hi[j] - node.lo[j]).unwrap_or(0);
                if node.hi[j] == node.lo[j] {
                    // A single allocation: its rounding above settled it.
                    continue;
                }
                (j, node.lo[j] + (node.hi[j] - node.lo[j] - 1) / 2)
            }
        };
        let split = split.clamp(node.lo[j], node.hi[j] - 1);
        let mut down = Node {
            lo: node.lo.clone(),
            hi: node.hi.clone(),
            bound,
            start: relaxed.x.clone(),
        };
        down.hi[j] = split;
        let mut up = Node {
            lo: node.lo,
            hi: node.hi,
            bound,
            start: relaxed.x,
        };
        up.lo[j] = split + 1;
        // Depth first, more circles first: it finds full allocations early.
        stack.push(down);
        stack.push(up);
    }
    // Boxes left open by the node limit keep their parents' bounds.
    for node in &stack {
        proven = proven.max(node.bound);
    }
    let stops = if best.is_empty() {
        Vec::new()
    } else {
        route.stops(&best)
    };
    let objective = problem.route_objective(&stops);
    Allocation {
        bound: proven.max(objective),
        objective,
        stops,
    }
}
