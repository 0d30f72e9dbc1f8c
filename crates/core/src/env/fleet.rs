//! The multi-UAV MDP of the fleet-level learned planners (MAPDP, CAMP): every UAV is an
//! agent, all agents act at every step (parallel decoding), and the conflicts of agents
//! that choose the same region are resolved by a [`ConflictRule`] here, so that training
//! and inference resolve them alike.
//!
//! **State.** One [`SingleUavEnv`] per UAV over every region of the instance (ineligible
//! ones are masked), all with the same observation scale. A region one UAV seeds is
//! *excluded* from the others' environments (each region appears in at most one stop of
//! the plan, `docs/MODEL.md`), so every agent's mask is exact: energy with a safe return to the
//! landing site, payload and eligibility come from the single-UAV environment, and a
//! finished episode is a plan the evaluator accepts.
//!
//! **Steps.** Each step takes one [`Move`] per UAV: go to a region with an amount level,
//! go home (land, the agent's episode ends), or wait (a conflict's loser; waiting costs
//! nothing because the flown plan has no waits: each UAV flies its own route, the wait is
//! an artefact of decoding). Every step at least one running agent lands or claims a
//! region, so an episode takes at most `n + m` steps.
//!
//! **Observation** ([`FleetObservation`]): the static node features (shared by all
//! agents), each agent's dynamic node features and mask, and each agent's context: the
//! single-UAV context, whether it has landed, and the fleet's share of the prize collected
//! so far. An optional symmetry ([`FleetEnv::set_symmetry`], one of the square's eight)
//! maps every position in the observation, never the physics: the augmentations of
//! SymNCO and CAMP.

use super::{Action, EnvConfig, SingleUavEnv, StepError, CONTEXT_FEATURES, DYNAMIC_FEATURES};
use super::{NODE_FEATURES, STATIC_FEATURES};
use crate::planner::context::Solution;
use crate::problem::{IndexedStop, Problem};

/// Context features per agent: the single-UAV context, the landed flag, the fleet's share
/// of the prize collected.
pub const FLEET_CONTEXT_FEATURES: usize = CONTEXT_FEATURES + 2;

/// The eight symmetries of the square (rotations by quarter turns, with or without a
/// mirror), as maps of an observation's `(x, y)`.
pub const SYMMETRIES: usize = 8;

/// Symmetry `s` (taken modulo [`SYMMETRIES`]) of the point `(x, y)`; 0 is the identity.
pub fn symmetric(s: usize, x: f32, y: f32) -> (f32, f32) {
    let (x, y) = if s % SYMMETRIES >= 4 { (y, x) } else { (x, y) };
    match s % 4 {
        0 => (x, y),
        1 => (-y, x),
        2 => (-x, -y),
        _ => (y, -x),
    }
}

/// What one agent does in a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Move {
    /// A joint action of the single-UAV environment (node 0 lands).
    Go(Action),
    /// Stay where it is for this step (a conflict's loser, or a landed agent).
    Wait,
}

/// Why a fleet step was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FleetStepError {
    /// One move per UAV is needed.
    Moves { expected: usize, got: usize },
    /// Two agents chose the same region in one step.
    Conflict { node: usize },
    /// An agent's move was refused by its environment.
    Agent { uav: usize, error: StepError },
}

/// The fleet's environment.
#[derive(Debug, Clone)]
pub struct FleetEnv<'p> {
    problem: &'p Problem<'p>,
    agents: Vec<SingleUavEnv<'p>>,
    /// Per region node `1..=n` (index `node - 1`): the UAV that seeds it.
    claimed_by: Vec<Option<usize>>,
    collected: f64,
    prize: f64,
    symmetry: usize,
}

impl<'p> FleetEnv<'p> {
    /// A fresh episode: every UAV at the depot, full, every region open.
    pub fn new(problem: &'p Problem<'p>, config: EnvConfig) -> Self {
        let candidates: Vec<usize> = (0..problem.sites.len()).collect();
        let agent = SingleUavEnv::new(problem, &candidates, config);
        let prize = problem
            .sites
            .iter()
            .filter(|s| s.eligible)
            .map(|s| s.weight * s.circles as f64)
            .sum();
        FleetEnv {
            problem,
            agents: vec![agent; problem.uavs],
            claimed_by: vec![None; candidates.len()],
            collected: 0.0,
            prize,
            symmetry: 0,
        }
    }

    /// Maps the observation's positions by symmetry `s` (see [`symmetric`]).
    pub fn set_symmetry(&mut self, s: usize) {
        self.symmetry = s % SYMMETRIES;
    }

    pub fn problem(&self) -> &'p Problem<'p> {
        self.problem
    }

    /// Number of agents `m`.
    pub fn uavs(&self) -> usize {
        self.agents.len()
    }

    /// Nodes per agent, `n + 1` (node 0 is "go home").
    pub fn nodes(&self) -> usize {
        self.claimed_by.len() + 1
    }

    pub fn agent(&self, uav: usize) -> &SingleUavEnv<'p> {
        &self.agents[uav]
    }

    /// Whether every agent has landed.
    pub fn is_done(&self) -> bool {
        self.agents.iter().all(SingleUavEnv::is_done)
    }

    /// Objective collected so far, `sum w sigma`.
    pub fn collected(&self) -> f64 {
        self.collected
    }

    /// Applies one move per agent. A landed agent may only wait; two agents may not
    /// choose one region (resolve conflicts first, [`resolve`]). On an error nothing
    /// changes.
    pub fn step(&mut self, moves: &[Move]) -> Result<f64, FleetStepError> {
        if moves.len() != self.agents.len() {
            return Err(FleetStepError::Moves {
                expected: self.agents.len(),
                got: moves.len(),
            });
        }
        for (uav, m) in moves.iter().enumerate() {
            let Move::Go(action) = *m else { continue };
            if moves[..uav]
                .iter()
                .any(|o| matches!(o, Move::Go(a) if a.node == action.node && a.node != 0))
            {
                return Err(FleetStepError::Conflict { node: action.node });
            }
            let agent = &self.agents[uav];
            let error = if agent.is_done() {
                Some(StepError::Done)
            } else if action.level >= agent.config().amount_levels.max(1) {
                Some(StepError::Level {
                    level: action.level,
                })
            } else if action.node != 0 && agent.sigma_max(action.node) == 0 {
                Some(StepError::Masked { node: action.node })
            } else {
                None
            };
            if let Some(error) = error {
                return Err(FleetStepError::Agent { uav, error });
            }
        }
        let mut reward = 0.0;
        for (uav, m) in moves.iter().enumerate() {
            let Move::Go(action) = *m else { continue };
            let outcome = self.agents[uav]
                .step(action)
                .map_err(|error| FleetStepError::Agent { uav, error })?;
            reward += outcome.reward;
            if action.node != 0 {
                self.claimed_by[action.node - 1] = Some(uav);
                for (other, agent) in self.agents.iter_mut().enumerate() {
                    if other != uav {
                        agent.exclude(action.node);
                    }
                }
            }
        }
        self.collected += reward;
        Ok(reward)
    }

    /// The plan so far: each agent's route.
    pub fn solution(&self) -> Solution {
        self.agents.iter().map(|a| a.route().to_vec()).collect()
    }

    /// The observation of every agent.
    pub fn observe(&self) -> FleetObservation {
        let m = self.agents.len();
        let n = self.nodes();
        let mut obs = FleetObservation {
            uavs: m,
            nodes: n,
            static_features: Vec::with_capacity(n * STATIC_FEATURES),
            dynamic: Vec::with_capacity(m * n * DYNAMIC_FEATURES),
            context: Vec::with_capacity(m * FLEET_CONTEXT_FEATURES),
            at: Vec::with_capacity(m),
            mask: Vec::with_capacity(m * n),
        };
        let share = if self.prize > 0.0 {
            (self.collected / self.prize) as f32
        } else {
            0.0
        };
        let s = self.symmetry;
        for (uav, agent) in self.agents.iter().enumerate() {
            let o = agent.observe();
            for row in o.nodes.chunks(NODE_FEATURES) {
                if uav == 0 {
                    let (x, y) = symmetric(s, row[0], row[1]);
                    obs.static_features.extend_from_slice(&[x, y]);
                    obs.static_features
                        .extend_from_slice(&row[2..STATIC_FEATURES]);
                }
                obs.dynamic.extend_from_slice(&row[STATIC_FEATURES..]);
            }
            let mut c = o.context;
            (c[2], c[3]) = symmetric(s, c[2], c[3]);
            (c[4], c[5]) = symmetric(s, c[4], c[5]);
            obs.context.extend_from_slice(&c);
            obs.context.push(if agent.is_done() { 1.0 } else { 0.0 });
            obs.context.push(share);
            let at = agent
                .route()
                .last()
                .and_then(|&IndexedStop { region: site, .. }| agent.node_of_site(site))
                .unwrap_or(0);
            obs.at.push(at);
            obs.mask.extend_from_slice(&o.mask);
        }
        obs
    }
}

/// One observation of the fleet.
#[derive(Debug, Clone, PartialEq)]
pub struct FleetObservation {
    /// `m`.
    pub uavs: usize,
    /// `N = n + 1`.
    pub nodes: usize,
    /// Row-major `[N x STATIC_FEATURES]`, node 0 the landing site.
    pub static_features: Vec<f32>,
    /// `[m x N x DYNAMIC_FEATURES]`.
    pub dynamic: Vec<f32>,
    /// `[m x FLEET_CONTEXT_FEATURES]`.
    pub context: Vec<f32>,
    /// `[m]`: the node each agent is at (0 before its first region).
    pub at: Vec<usize>,
    /// `[m x N]`: may the agent choose the node now (all false once it has landed).
    pub mask: Vec<bool>,
}

/// Observations of one shape (`m` agents, `N` nodes) stacked along a batch, row-major,
/// with each agent's node as a one-hot row: the decoder's inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Stacked {
    /// `[B x N x STATIC_FEATURES]`.
    pub static_features: Vec<f32>,
    /// `[B x m x N x DYNAMIC_FEATURES]`.
    pub dynamic: Vec<f32>,
    /// `[B x m x FLEET_CONTEXT_FEATURES]`.
    pub context: Vec<f32>,
    /// `[B x m x N]`, one-hot of the node each agent is at.
    pub last: Vec<f32>,
    /// `[B x m x N]`.
    pub mask: Vec<bool>,
}

/// Stacks observations of one shape.
pub fn stack(observations: &[FleetObservation]) -> Stacked {
    let mut s = Stacked {
        static_features: Vec::new(),
        dynamic: Vec::new(),
        context: Vec::new(),
        last: Vec::new(),
        mask: Vec::new(),
    };
    for o in observations {
        s.static_features.extend_from_slice(&o.static_features);
        s.dynamic.extend_from_slice(&o.dynamic);
        s.context.extend_from_slice(&o.context);
        s.mask.extend_from_slice(&o.mask);
        for &at in &o.at {
            s.last
                .extend((0..o.nodes).map(|j| if j == at { 1.0 } else { 0.0 }));
        }
    }
    s
}

/// How agents that chose the same region in one step are reconciled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConflictRule {
    /// CAMP's `highprob` handler: the agent whose choice is the most probable wins; the
    /// others wait this step.
    Wait,
    /// The fleet handler of MAPDP, as written down in `docs/BASELINES.md`: agents are
    /// served in order of the probability of their choice, and an agent whose region is
    /// taken chooses again from its own distribution with the taken regions masked.
    Rechoose,
}

/// An agent's resolved decision.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The node it goes to, or `None` to wait (landed agents, and [`ConflictRule::Wait`]'s
    /// losers).
    pub node: Option<usize>,
    /// Where it chose again ([`ConflictRule::Rechoose`]): the mask it chose from.
    pub rechosen_from: Option<Vec<bool>>,
}

/// How a conflict's loser chooses again: `(agent, log_probs_row, allowed_row) -> node`.
pub type Rechooser<'a> = dyn FnMut(usize, &[f32], &[bool]) -> usize + 'a;

/// Resolves the parallel choices of a step. `proposals[u]` is agent `u`'s choice (`None`
/// when it has landed), `log_probs` and `mask` its rows (`[m x N]`), and
/// `choose(u, log_probs_row, allowed_row)` chooses again (greedily or by sampling) for
/// [`ConflictRule::Rechoose`]. Agents are ranked by the probability of their choice, ties
/// (within 1e-4 in log-probability) to the lower index. "Go home" (node 0) never conflicts.
pub fn resolve(
    rule: ConflictRule,
    proposals: &[Option<usize>],
    log_probs: &[f32],
    mask: &[bool],
    choose: &mut Rechooser<'_>,
) -> Vec<Resolved> {
    let m = proposals.len();
    let n = mask.len().checked_div(m).unwrap_or(0);
    let mut order: Vec<usize> = (0..m).filter(|&u| proposals[u].is_some()).collect();
    // Log-probabilities on a grid of 1e-4: identical agents score alike up to the last
    // bits, which differ between inference engines (and their SIMD lanes); such near
    // ties go to the lower index everywhere.
    let rank = |u: usize| {
        proposals[u].map_or(i64::MIN, |j| {
            (f64::from(log_probs[u * n + j]) * 1e4).round() as i64
        })
    };
    order.sort_by(|&a, &b| rank(b).cmp(&rank(a)).then(a.cmp(&b)));
    let mut taken = vec![false; n];
    let mut out = vec![
        Resolved {
            node: None,
            rechosen_from: None,
        };
        m
    ];
    for u in order {
        let Some(mut node) = proposals[u] else {
            continue;
        };
        if node != 0 && taken[node] {
            match rule {
                ConflictRule::Wait => continue,
                ConflictRule::Rechoose => {
                    let allowed: Vec<bool> = (0..n)
                        .map(|j| mask[u * n + j] && (j == 0 || !taken[j]))
                        .collect();
                    node = choose(u, &log_probs[u * n..(u + 1) * n], &allowed);
                    out[u].rechosen_from = Some(allowed);
                }
            }
        }
        if node != 0 {
            taken[node] = true;
        }
        out[u].node = Some(node);
    }
    out
}

/// One agent's part of a fleet decision.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentDecision {
    /// The node it proposed (`None`: it has landed).
    pub proposal: Option<usize>,
    /// What the conflict rule made of it.
    pub resolved: Resolved,
    /// The amount level, where it moves to a region.
    pub level: Option<usize>,
}

impl AgentDecision {
    /// The move it makes.
    pub fn to_move(&self) -> Move {
        match self.resolved.node {
            Some(node) => Move::Go(Action {
                node,
                level: self.level.unwrap_or(0),
            }),
            None => Move::Wait,
        }
    }
}

/// A fleet decision from one decoder step's scores, the same in training and inference:
/// each agent with an allowed node proposes one with `pick(log_probs_row, allowed_row)`
/// (greedy or sampled), the rule resolves the proposals (losers choose again through
/// `pick` under [`ConflictRule::Rechoose`]), and each agent moving to a region picks its
/// amount level from `level_log_probs` (`[m x N x K]`, every node's levels; see
/// [`decide_nodes`] and [`pick_levels`] where the levels are scored after the nodes).
pub fn decide(
    rule: ConflictRule,
    log_probs: &[f32],
    level_log_probs: &[f32],
    mask: &[bool],
    agents: usize,
    levels: usize,
    pick: &mut dyn FnMut(&[f32], &[bool]) -> usize,
) -> Vec<AgentDecision> {
    let n = mask.len().checked_div(agents).unwrap_or(0);
    let nodes = decide_nodes(rule, log_probs, mask, agents, pick);
    let mut rows = vec![0.0; agents * levels];
    for (u, node) in nodes.iter().enumerate() {
        if let Some(j) = node.region() {
            let at = (u * n + j) * levels;
            rows[u * levels..(u + 1) * levels].copy_from_slice(&level_log_probs[at..at + levels]);
        }
    }
    pick_levels(nodes, &rows, levels, pick)
}

/// One agent's node in a fleet decision: what it proposed and what the rule made of it.
#[derive(Debug, Clone, PartialEq)]
pub struct NodeDecision {
    /// The node it proposed (`None`: it has landed).
    pub proposal: Option<usize>,
    /// What the conflict rule made of it.
    pub resolved: Resolved,
}

impl NodeDecision {
    /// The region node it goes to, if it goes to one (not the landing site, not waiting).
    pub fn region(&self) -> Option<usize> {
        self.resolved.node.filter(|&j| j != 0)
    }
}

/// The first half of [`decide`]: the proposals, resolved by `rule` (`log_probs` and
/// `mask` are `[m x N]`).
pub fn decide_nodes(
    rule: ConflictRule,
    log_probs: &[f32],
    mask: &[bool],
    agents: usize,
    pick: &mut dyn FnMut(&[f32], &[bool]) -> usize,
) -> Vec<NodeDecision> {
    let n = mask.len().checked_div(agents).unwrap_or(0);
    let proposals: Vec<Option<usize>> = (0..agents)
        .map(|u| {
            let allowed = &mask[u * n..(u + 1) * n];
            allowed
                .iter()
                .any(|&a| a)
                .then(|| pick(&log_probs[u * n..(u + 1) * n], allowed))
        })
        .collect();
    let resolved = resolve(rule, &proposals, log_probs, mask, &mut |_, row, allowed| {
        pick(row, allowed)
    });
    proposals
        .into_iter()
        .zip(resolved)
        .map(|(proposal, resolved)| NodeDecision { proposal, resolved })
        .collect()
}

/// The one-hot `[m x N]` of the region node each agent goes to (a zero row for one that
/// waits, lands or has landed): the levels step's `chosen`.
pub fn chosen_one_hot(nodes: &[NodeDecision], n: usize) -> Vec<f32> {
    let mut chosen = vec![0.0; nodes.len() * n];
    for (u, node) in nodes.iter().enumerate() {
        if let Some(j) = node.region() {
            chosen[u * n + j] = 1.0;
        }
    }
    chosen
}

/// The second half of [`decide`]: each agent going to a region picks its amount level
/// from its row of `level_rows` (`[m x K]`, the levels at the node it goes to), in agent
/// order, after every node was picked.
pub fn pick_levels(
    nodes: Vec<NodeDecision>,
    level_rows: &[f32],
    levels: usize,
    pick: &mut dyn FnMut(&[f32], &[bool]) -> usize,
) -> Vec<AgentDecision> {
    let any_level = vec![true; levels];
    nodes
        .into_iter()
        .enumerate()
        .map(|(u, node)| {
            let level = node
                .region()
                .map(|_| pick(&level_rows[u * levels..(u + 1) * levels], &any_level));
            AgentDecision {
                proposal: node.proposal,
                resolved: node.resolved,
                level,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::evaluate_on;
    use crate::planner::to_plan;
    use crate::rng::SeededRng;
    use crate::scenario::Scenario;

    /// A random masked choice, for episodes that explore the whole state space.
    fn random_choice(rng: &mut SeededRng, allowed: &[bool]) -> usize {
        let open: Vec<usize> = (0..allowed.len()).filter(|&j| allowed[j]).collect();
        open[rng.index(open.len())]
    }

    /// Plays random episodes under both rules: every plan passes the evaluator, every
    /// region is seeded by one UAV, the episode ends within `n + m` steps, and the
    /// collected objective is the plan's.
    #[test]
    fn random_fleet_episodes_give_feasible_plans() {
        for seed in 0..12u64 {
            let inst = Scenario {
                uavs: 2 + (seed as usize % 4),
                regions: 10 + 5 * (seed as usize % 5),
            }
            .generate(None, seed);
            let problem = Problem::new(&inst);
            for rule in [ConflictRule::Wait, ConflictRule::Rechoose] {
                let mut env = FleetEnv::new(&problem, EnvConfig::default());
                env.set_symmetry(seed as usize);
                let mut rng = SeededRng::new(seed);
                let mut steps = 0;
                while !env.is_done() {
                    let obs = env.observe();
                    let (m, n) = (obs.uavs, obs.nodes);
                    // Uniform log-probabilities over the allowed nodes, with noise so
                    // that the ranking is not all ties.
                    let log_probs: Vec<f32> = (0..m * n).map(|_| rng.unit() as f32).collect();
                    let proposals: Vec<Option<usize>> = (0..m)
                        .map(|u| {
                            let row = &obs.mask[u * n..(u + 1) * n];
                            row.iter().any(|&a| a).then(|| {
                                // Mostly regions, so that conflicts happen.
                                let regions: Vec<bool> =
                                    row.iter().enumerate().map(|(j, &a)| a && j > 0).collect();
                                if regions.iter().any(|&a| a) && rng.unit() < 0.9 {
                                    random_choice(&mut rng, &regions)
                                } else {
                                    0
                                }
                            })
                        })
                        .collect();
                    let mut choose_rng = SeededRng::new(seed + 100);
                    let resolved = resolve(
                        rule,
                        &proposals,
                        &log_probs,
                        &obs.mask,
                        &mut |_, _, allowed| random_choice(&mut choose_rng, allowed),
                    );
                    let moves: Vec<Move> = resolved
                        .iter()
                        .map(|r| match r.node {
                            Some(node) => Move::Go(Action {
                                node,
                                level: rng.index(EnvConfig::default().amount_levels),
                            }),
                            None => Move::Wait,
                        })
                        .collect();
                    env.step(&moves).expect("resolved moves are allowed");
                    steps += 1;
                    assert!(steps <= n + m, "seed {seed}: the episode must end");
                }
                let plan = env.solution();
                let eval = evaluate_on(&problem, &to_plan(&problem, "fleet", &plan, 0.0));
                assert!(eval.violations.is_empty(), "seed {seed} {rule:?}: {eval:?}");
                let metrics = eval.metrics;
                let mut seen = std::collections::BTreeSet::new();
                assert!(plan
                    .iter()
                    .flatten()
                    .all(|&IndexedStop { region: s, .. }| seen.insert(s)));
                assert!((metrics.objective - env.collected()).abs() < 1e-6);
            }
        }
    }

    /// Two agents on one region: under `Wait` the more probable one goes and the other
    /// waits; under `Rechoose` the other takes its next allowed node, from a mask without
    /// the taken region.
    #[test]
    fn conflicts_go_to_the_most_probable_agent() {
        let log_probs = [-5.0, -0.1, -2.0, -5.0, -0.5, -1.0];
        let mask = [true; 6];
        let proposals = [Some(1), Some(1)];
        let mut greedy = |_: usize, row: &[f32], allowed: &[bool]| {
            (0..row.len())
                .filter(|&j| allowed[j])
                .max_by(|&a, &b| row[a].total_cmp(&row[b]))
                .unwrap_or(0)
        };
        let wait = resolve(
            ConflictRule::Wait,
            &proposals,
            &log_probs,
            &mask,
            &mut greedy,
        );
        assert_eq!(wait[0].node, Some(1));
        assert_eq!(wait[1].node, None);
        let again = resolve(
            ConflictRule::Rechoose,
            &proposals,
            &log_probs,
            &mask,
            &mut greedy,
        );
        assert_eq!(again[0].node, Some(1));
        assert_eq!(again[1].node, Some(2));
        assert_eq!(again[1].rechosen_from, Some(vec![true, false, true]));
        // Ties go to the lower index; "go home" never conflicts.
        let home = resolve(
            ConflictRule::Wait,
            &[Some(0), Some(0)],
            &[0.0; 6],
            &mask,
            &mut greedy,
        );
        assert_eq!(home[0].node, Some(0));
        assert_eq!(home[1].node, Some(0));
    }

    /// A step with two agents on one region, a wrong number of moves, or a landed agent
    /// moving is refused and changes nothing.
    #[test]
    fn bad_steps_are_refused_and_change_nothing() {
        let inst = Scenario {
            uavs: 2,
            regions: 8,
        }
        .generate(None, 3);
        let problem = Problem::new(&inst);
        let mut env = FleetEnv::new(&problem, EnvConfig::default());
        let go = |node| Move::Go(Action { node, level: 0 });
        let before = env.observe();
        assert_eq!(
            env.step(&[go(1), go(1)]),
            Err(FleetStepError::Conflict { node: 1 })
        );
        assert!(matches!(
            env.step(&[go(1)]),
            Err(FleetStepError::Moves { .. })
        ));
        assert_eq!(env.observe(), before);
        env.step(&[go(0), go(1)]).expect("allowed");
        assert!(matches!(
            env.step(&[go(2), Move::Wait]),
            Err(FleetStepError::Agent {
                uav: 0,
                error: StepError::Done
            })
        ));
        // The region UAV 1 took is masked for UAV 0's observation rows too.
        let obs = env.observe();
        assert!(!obs.mask[1] && !obs.mask[obs.nodes + 1]);
    }

    /// The symmetries are the square's eight: distinct, norm-preserving, 0 the identity.
    #[test]
    fn symmetries_are_the_squares() {
        let images: Vec<(f32, f32)> = (0..SYMMETRIES).map(|s| symmetric(s, 0.3, 0.7)).collect();
        assert_eq!(images[0], (0.3, 0.7));
        for (i, a) in images.iter().enumerate() {
            assert!((a.0 * a.0 + a.1 * a.1 - 0.58).abs() < 1e-6);
            assert!(images[..i].iter().all(|b| b != a));
        }
    }
}
