//! The single-UAV MDP of the paper's BFPRL (section "Modeling RAMP via BFPRL"), shared by
//! training and inference so that the two cannot drift apart: reset, the joint action
//! (next region, amount), the feasibility mask with a safe return, deterministic
//! transitions, the reward with `alpha_r` and the energy penalty `alpha_p`, the solution
//! check, and the observation encoding (features and their normalization).
//!
//! **Amounts as levels.** A drawn region can hold hundreds of circles, far more than the
//! training regions, so the amount is not an absolute count: the policy picks one of
//! `K` levels of the *feasible range* `1..=sigma_max(j)`, where `sigma_max(j)` is the most
//! circles of region `j` that the UAV can still seed and return safely. Level `k` (0-based)
//! seeds `ceil((k + 1) / K * sigma_max(j))` circles, so the top level is "as many as fit".
//!
//! **Energy.** Appending a stop adds its seed to the take-off load, which makes every
//! earlier leg heavier; the environment costs the whole route with
//! [`Problem::route_cost`], so what the mask allows is exactly what the evaluator accepts.
//! The remaining energy in the state is `E_max` minus the cost of the route so far,
//! including the flight to the landing site.
//!
//! **Nodes.** Node 0 is "go home" (the landing site): always allowed, it ends the episode,
//! as does having no other allowed action. Nodes `1..=n` are the candidate regions, so a
//! batch pads regions at the end and node 0 means the same in every row.

pub mod batch;
pub mod fleet;
pub mod generator;

use crate::planner::insertion::most_circles_at;
use crate::problem::{IndexedStop, Place, Problem};

/// Number of static features per node: x, y (normalized), degradation, circles on offer
/// (normalized); the paper's `d_in = 4`.
pub const STATIC_FEATURES: usize = 4;
/// Number of dynamic features per node: remaining share of its circles, visited flag,
/// feasible share (`sigma_max / c`), distance from the UAV (normalized).
pub const DYNAMIC_FEATURES: usize = 4;
/// Features per node given to the encoder.
pub const NODE_FEATURES: usize = STATIC_FEATURES + DYNAMIC_FEATURES;
/// Context features: energy left (share of `E_max`), payload left (share of `Q`), the
/// UAV's position (x, y normalized), the landing site (x, y normalized), the step (share of `n`).
pub const CONTEXT_FEATURES: usize = 7;
/// Default number of amount levels `K`.
pub const DEFAULT_AMOUNT_LEVELS: usize = 8;
/// Circles at which the "circles on offer" feature is 1 (the paper's largest workload).
pub const CIRCLES_SCALE: f64 = 35.0;

/// Reward weights and the amount discretization.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvConfig {
    /// `alpha_r`: weight of the restoration term.
    pub alpha_r: f64,
    /// `alpha_p`: weight of the energy penalty (the route length when energy is violated).
    pub alpha_p: f64,
    /// `K`, the number of amount levels.
    pub amount_levels: usize,
}

impl Default for EnvConfig {
    fn default() -> Self {
        // The paper's Appendix: alpha_r = 1, alpha_p = 10.
        EnvConfig {
            alpha_r: 1.0,
            alpha_p: 10.0,
            amount_levels: DEFAULT_AMOUNT_LEVELS,
        }
    }
}

/// A joint action: a node (0 "go home", `1..=n` the candidate regions) and a level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Action {
    pub node: usize,
    pub level: usize,
}

/// What a step returned.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// Restoration gained by this step, `alpha_r w sigma`.
    pub reward: f64,
    /// Circles seeded by this step (0 for "go home").
    pub circles: u32,
    pub done: bool,
}

/// Why a step was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepError {
    /// The episode has ended.
    Done,
    /// The node is out of range, visited, ineligible or cannot take one circle.
    Masked { node: usize },
    /// The level is not below `K`.
    Level { level: usize },
}

/// The environment of one UAV over its candidate regions.
#[derive(Debug, Clone)]
pub struct SingleUavEnv<'p> {
    problem: &'p Problem<'p>,
    config: EnvConfig,
    /// Candidate site indices (into `problem.sites`), the policy's nodes `0..n`.
    candidates: Vec<usize>,
    /// Spatial scale of the observation (metres per unit).
    scale: f64,
    route: Vec<IndexedStop>,
    visited: Vec<bool>,
    /// `sigma_max` per candidate for the current state (0: masked).
    feasible: Vec<u32>,
    energy_used: f64,
    load: f64,
    done: bool,
    scratch: Vec<IndexedStop>,
}

impl<'p> SingleUavEnv<'p> {
    /// A fresh episode at the depot with a full battery and an empty route (reset).
    pub fn new(problem: &'p Problem<'p>, candidates: &[usize], config: EnvConfig) -> Self {
        let scale = observation_scale(problem, candidates);
        let mut env = SingleUavEnv {
            problem,
            config,
            candidates: candidates.to_vec(),
            scale,
            route: Vec::new(),
            visited: vec![false; candidates.len()],
            feasible: vec![0; candidates.len()],
            energy_used: 0.0,
            load: 0.0,
            done: false,
            scratch: Vec::new(),
        };
        env.refresh();
        env
    }

    /// Back to the initial state.
    pub fn reset(&mut self) {
        self.route.clear();
        self.visited.iter_mut().for_each(|v| *v = false);
        self.energy_used = 0.0;
        self.load = 0.0;
        self.done = false;
        self.refresh();
    }

    pub fn config(&self) -> EnvConfig {
        self.config
    }

    /// Number of candidate regions `n` (nodes `1..=n`; node 0 is "go home").
    pub fn len(&self) -> usize {
        self.candidates.len()
    }

    pub fn is_empty(&self) -> bool {
        self.candidates.is_empty()
    }

    pub fn is_done(&self) -> bool {
        self.done
    }

    pub fn candidates(&self) -> &[usize] {
        &self.candidates
    }

    /// The route so far (site indices into the problem, circles).
    pub fn route(&self) -> &[IndexedStop] {
        &self.route
    }

    /// Most circles node `node` (a region, `1..=n`) can take now (0 when masked).
    pub fn sigma_max(&self, node: usize) -> u32 {
        node.checked_sub(1)
            .and_then(|j| self.feasible.get(j).copied())
            .unwrap_or(0)
    }

    /// The node mask: "go home" first, then the `n` regions.
    pub fn node_mask(&self) -> Vec<bool> {
        std::iter::once(!self.done)
            .chain(self.feasible.iter().map(|&s| s > 0 && !self.done))
            .collect()
    }

    /// The node of site `site` (a problem site index), if it is a candidate.
    pub fn node_of_site(&self, site: usize) -> Option<usize> {
        self.candidates
            .iter()
            .position(|&c| c == site)
            .map(|j| j + 1)
    }

    /// Circles seeded at `level` of a feasible range `1..=sigma_max`.
    pub fn circles_at_level(&self, sigma_max: u32, level: usize) -> u32 {
        let k = self.config.amount_levels.max(1) as u64;
        let level = (level as u64).min(k - 1);
        (((level + 1) * sigma_max as u64).div_ceil(k)).max(1) as u32
    }

    /// The level whose amount is the least at or above `circles` (for imitation: the
    /// demonstrated amount, rounded up to what a level expresses, capped at `sigma_max`).
    pub fn level_for(&self, sigma_max: u32, circles: u32) -> usize {
        let k = self.config.amount_levels.max(1);
        (0..k)
            .find(|&l| self.circles_at_level(sigma_max, l) >= circles)
            .unwrap_or(k - 1)
    }

    /// Applies a joint action (transition). Masked actions are refused, not clipped.
    pub fn step(&mut self, action: Action) -> Result<StepOutcome, StepError> {
        if self.done {
            return Err(StepError::Done);
        }
        if action.level >= self.config.amount_levels.max(1) {
            return Err(StepError::Level {
                level: action.level,
            });
        }
        if action.node == 0 {
            self.done = true;
            self.refresh();
            return Ok(StepOutcome {
                reward: 0.0,
                circles: 0,
                done: true,
            });
        }
        let sigma_max = self.sigma_max(action.node);
        if sigma_max == 0 {
            return Err(StepError::Masked { node: action.node });
        }
        let circles = self.circles_at_level(sigma_max, action.level);
        let j = action.node - 1;
        let site = self.candidates[j];
        self.route.push(IndexedStop::new(site, circles));
        let cost = self.problem.route_cost(&self.route);
        self.energy_used = cost.energy_j;
        self.load = cost.load_kg;
        self.visited[j] = true;
        self.refresh();
        if self.feasible.iter().all(|&s| s == 0) {
            self.done = true;
        }
        Ok(StepOutcome {
            reward: self.config.alpha_r * self.problem.sites[site].weight * circles as f64,
            circles,
            done: self.done,
        })
    }

    /// Takes region node `node` (`1..=n`) off this UAV's candidates without visiting it:
    /// another UAV of the fleet seeds it (`fleet`). Masks cannot widen, so nothing else
    /// is recomputed.
    pub(crate) fn exclude(&mut self, node: usize) {
        if let Some(j) = node.checked_sub(1).filter(|&j| j < self.candidates.len()) {
            self.visited[j] = true;
            self.feasible[j] = 0;
        }
    }

    /// The episode's return `R = alpha_r sum w sigma - alpha_p p_e`, where `p_e` is the
    /// route's length when it breaks the battery (never, under the mask) and 0 otherwise.
    pub fn episode_return(&self) -> f64 {
        let cost = self.problem.route_cost(&self.route);
        let penalty = if self.problem.energy_fits(cost.energy_j) {
            0.0
        } else {
            cost.length_m
        };
        self.config.alpha_r * self.problem.route_objective(&self.route)
            - self.config.alpha_p * penalty
    }

    /// The solution check: the route passes payload and energy, visits each region once.
    pub fn route_is_feasible(&self) -> bool {
        let mut seen = std::collections::BTreeSet::new();
        self.route.iter().all(
            |&IndexedStop {
                 region: s,
                 circles: n,
             }| {
                seen.insert(s)
                    && n >= 1
                    && n <= self.problem.sites[s].circles
                    && self.problem.sites[s].eligible
            },
        ) && self.problem.route_feasible(&self.route)
    }

    /// Recomputes `sigma_max` of every candidate for the current route.
    fn refresh(&mut self) {
        for node in 0..self.candidates.len() {
            let site = self.candidates[node];
            let s = &self.problem.sites[site];
            self.feasible[node] = if self.done || self.visited[node] || !s.eligible {
                0
            } else {
                self.scratch.clear();
                self.scratch.extend_from_slice(&self.route);
                self.scratch.push(IndexedStop::new(site, 1));
                let pos = self.scratch.len() - 1;
                most_circles_at(self.problem, &mut self.scratch, pos, s.circles)
                    .map_or(0, |(n, _)| n)
            };
        }
    }

    /// How far the UAV at `at` is from `site`, for the observation: the leg round the
    /// no-fly zones to a site a route may serve, the straight line to one it may not
    /// (barred: in a zone, outside the boundary or cut off, where no leg is finite; its
    /// node is masked, and the network must never read an infinity).
    fn distance_feature_m(&self, at: Place, site: usize) -> f64 {
        let p = self.problem;
        if p.sites[site].eligible {
            p.leg_m(at, Place::Site(site))
        } else {
            p.at(at).distance(p.sites[site].pos)
        }
    }

    /// The observation: `n + 1` node rows of [`NODE_FEATURES`] (the landing site as the
    /// "go home" node, then the regions), the context, and the node mask.
    pub fn observe(&self) -> Observation {
        let p = self.problem;
        let at = self
            .route
            .last()
            .map_or(Place::Depot, |&IndexedStop { region: s, .. }| {
                Place::Site(s)
            });
        let mut nodes = Vec::with_capacity((self.candidates.len() + 1) * NODE_FEATURES);
        nodes.extend_from_slice(&[
            (p.landing.x / self.scale) as f32,
            (p.landing.y / self.scale) as f32,
            0.0,
            0.0,
            1.0,
            0.0,
            1.0,
            (p.leg_m(at, Place::Landing) / self.scale) as f32,
        ]);
        for (node, &site) in self.candidates.iter().enumerate() {
            let s = &p.sites[site];
            let region = &p.instance.regions[site];
            let remaining = if self.visited[node] { 0.0 } else { 1.0 };
            nodes.extend_from_slice(&[
                (s.pos.x / self.scale) as f32,
                (s.pos.y / self.scale) as f32,
                region.degradation as f32,
                (s.circles as f64 / CIRCLES_SCALE) as f32,
                remaining,
                if self.visited[node] { 1.0 } else { 0.0 },
                (self.feasible[node] as f64 / s.circles.max(1) as f64) as f32,
                (self.distance_feature_m(at, site) / self.scale) as f32,
            ]);
        }
        let energy_left = if p.energy_j > 0.0 {
            ((p.energy_j - self.energy_used) / p.energy_j).max(0.0)
        } else {
            0.0
        };
        let payload_left = if p.payload_kg > 0.0 {
            ((p.payload_kg - self.load) / p.payload_kg).max(0.0)
        } else {
            0.0
        };
        let context = [
            energy_left as f32,
            payload_left as f32,
            (p.at(at).x / self.scale) as f32,
            (p.at(at).y / self.scale) as f32,
            (p.landing.x / self.scale) as f32,
            (p.landing.y / self.scale) as f32,
            (self.route.len() as f64 / self.candidates.len().max(1) as f64) as f32,
        ];
        Observation {
            nodes,
            context,
            mask: self.node_mask(),
        }
    }
}

/// Replays a route (for instance a heuristic's plan, for imitation) as joint actions from
/// the current state: each stop becomes its node with the level whose amount is the least
/// at or above the stop's circles; stops the environment no longer allows are skipped;
/// the episode ends with "go home". Returns the (observation, action) pairs taken.
pub fn demonstrate(env: &mut SingleUavEnv, route: &[IndexedStop]) -> Vec<(Observation, Action)> {
    let mut pairs = Vec::new();
    for &IndexedStop {
        region: site,
        circles,
    } in route
    {
        if env.is_done() {
            break;
        }
        let Some(node) = env.node_of_site(site) else {
            continue;
        };
        let sigma_max = env.sigma_max(node);
        if sigma_max == 0 {
            continue;
        }
        let action = Action {
            node,
            level: env.level_for(sigma_max, circles),
        };
        let observation = env.observe();
        if env.step(action).is_ok() {
            pairs.push((observation, action));
        }
    }
    if !env.is_done() {
        let action = Action { node: 0, level: 0 };
        let observation = env.observe();
        if env.step(action).is_ok() {
            pairs.push((observation, action));
        }
    }
    pairs
}

/// The spatial scale of observations: the largest coordinate magnitude among the depot,
/// the landing site and the candidates, so that positions fall in `[-1, 1]`.
fn observation_scale(problem: &Problem, candidates: &[usize]) -> f64 {
    let mut scale = problem.landing.x.abs().max(problem.landing.y.abs());
    for &c in candidates {
        let p = problem.pos(c);
        scale = scale.max(p.x.abs()).max(p.y.abs());
    }
    if scale > 0.0 {
        scale
    } else {
        1.0
    }
}

/// The static columns (the encoder's input) of row-major node rows of [`NODE_FEATURES`].
pub fn static_columns(rows: &[f32]) -> Vec<f32> {
    columns(rows, 0, STATIC_FEATURES)
}

/// The dynamic columns (the decoder step's input) of row-major node rows.
pub fn dynamic_columns(rows: &[f32]) -> Vec<f32> {
    columns(rows, STATIC_FEATURES, DYNAMIC_FEATURES)
}

fn columns(rows: &[f32], from: usize, width: usize) -> Vec<f32> {
    rows.chunks(NODE_FEATURES)
        .flat_map(|row| row[from..from + width].iter().copied())
        .collect()
}

/// One observation of the environment.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Row-major `[(n + 1) x NODE_FEATURES]`, node 0 the landing site ("go home").
    pub nodes: Vec<f32>,
    pub context: [f32; CONTEXT_FEATURES],
    /// `n + 1` entries (node 0 first): may the node be chosen now.
    pub mask: Vec<bool>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    #[test]
    fn levels_cover_the_feasible_range() {
        let inst = Scenario {
            uavs: 1,
            regions: 5,
        }
        .generate(Some(10), 1);
        let problem = Problem::new(&inst);
        let env = SingleUavEnv::new(&problem, &[0, 1], EnvConfig::default());
        assert_eq!(env.circles_at_level(300, 7), 300);
        assert_eq!(env.circles_at_level(300, 0), 38);
        assert_eq!(env.circles_at_level(1, 0), 1);
        assert_eq!(env.circles_at_level(5, 3), 3);
        for sigma_max in 1..50 {
            for circles in 1..=sigma_max {
                let l = env.level_for(sigma_max, circles);
                assert!(env.circles_at_level(sigma_max, l) >= circles);
            }
        }
    }

    #[test]
    fn going_home_ends_the_episode() {
        let inst = Scenario {
            uavs: 1,
            regions: 5,
        }
        .generate(Some(10), 1);
        let problem = Problem::new(&inst);
        let mut env = SingleUavEnv::new(&problem, &[0, 1, 2], EnvConfig::default());
        assert!(env.node_mask()[0]);
        let out = env
            .step(Action { node: 0, level: 0 })
            .expect("home is always allowed");
        assert!(out.done && env.is_done());
        assert_eq!(env.step(Action { node: 1, level: 0 }), Err(StepError::Done));
    }
}
