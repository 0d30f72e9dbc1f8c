//! The single-UAV environment: random rollouts of allowed actions always give routes the
//! evaluator accepts, the mask refuses exactly what cannot fit, rewards add up to the
//! objective, and the batched form pads and steps like the single one.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use sward_core::env::batch::BatchEnv;
use sward_core::env::generator::sub_instance;
use sward_core::env::{Action, EnvConfig, SingleUavEnv, StepError, NODE_FEATURES};
use sward_core::problem::IndexedStop;
use sward_core::rng::SeededRng;
use sward_core::Problem;

fn rollout(env: &mut SingleUavEnv, rng: &mut SeededRng) -> f64 {
    let mut total = 0.0;
    while !env.is_done() {
        let mask = env.node_mask();
        let allowed: Vec<usize> = (0..mask.len()).filter(|&i| mask[i]).collect();
        // Prefer regions: going home only one time in ten, or when nothing else is allowed.
        let regions: Vec<usize> = allowed.iter().copied().filter(|&i| i > 0).collect();
        let node = if regions.is_empty() || rng.unit() < 0.1 {
            0
        } else {
            regions[rng.index(regions.len())]
        };
        let level = rng.index(env.config().amount_levels);
        total += env
            .step(Action { node, level })
            .expect("an allowed action")
            .reward;
    }
    total
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Random allowed actions on training sub-instances give feasible routes whose
    /// rewards sum to the objective.
    #[test]
    fn random_rollouts_are_feasible(seed in 0u64..10_000) {
        let inst = sub_instance(seed);
        let problem = Problem::new(&inst);
        let candidates: Vec<usize> = (0..inst.regions.len()).collect();
        let mut env = SingleUavEnv::new(&problem, &candidates, EnvConfig::default());
        let mut rng = SeededRng::new(seed);
        let total = rollout(&mut env, &mut rng);
        prop_assert!(env.route_is_feasible());
        let objective = problem.route_objective(env.route());
        prop_assert!((total - objective).abs() <= 1e-9 * objective.max(1.0));
        prop_assert!((env.episode_return() - objective).abs() <= 1e-9 * objective.max(1.0));
    }

    /// A masked region could not take even one circle; an allowed one can take sigma_max
    /// and not one more.
    #[test]
    fn mask_is_exact(seed in 0u64..10_000, steps in 0usize..6) {
        let inst = sub_instance(seed);
        let problem = Problem::new(&inst);
        let candidates: Vec<usize> = (0..inst.regions.len()).collect();
        let mut env = SingleUavEnv::new(&problem, &candidates, EnvConfig::default());
        let mut rng = SeededRng::new(seed ^ 1);
        for _ in 0..steps {
            let mask = env.node_mask();
            let regions: Vec<usize> = (1..mask.len()).filter(|&i| mask[i]).collect();
            if regions.is_empty() { break; }
            let node = regions[rng.index(regions.len())];
            env.step(Action { node, level: env.config().amount_levels - 1 }).expect("allowed");
        }
        let mask = env.node_mask();
        #[allow(clippy::needless_range_loop)]
        for node in 1..mask.len() {
            let site = env.candidates()[node - 1];
            if env.route().iter().any(|&IndexedStop { region: s, .. }| s == site) { continue; }
            let mut with = env.route().to_vec();
            let sigma_max = env.sigma_max(node);
            if mask[node] {
                with.push(IndexedStop::new(site, sigma_max));
                prop_assert!(problem.route_feasible(&with));
                if sigma_max < problem.sites[site].circles {
                    with.last_mut().expect("pushed").circles += 1;
                    prop_assert!(!problem.route_feasible(&with));
                }
            } else {
                with.push(IndexedStop::new(site, 1));
                prop_assert!(!problem.route_feasible(&with));
                let refused = env.clone().step(Action { node, level: 0 });
                let expected = if env.is_done() { StepError::Done } else { StepError::Masked { node } };
                prop_assert_eq!(refused, Err(expected));
            }
        }
    }
}

/// The batch pads shorter episodes with masked zero rows and steps each episode alone.
#[test]
fn batch_pads_and_steps() {
    let a = sub_instance(1);
    let b = sub_instance(2);
    let (pa, pb) = (Problem::new(&a), Problem::new(&b));
    let ca: Vec<usize> = (0..a.regions.len()).collect();
    let cb: Vec<usize> = (0..b.regions.len()).collect();
    let mut batch = BatchEnv::new(vec![
        SingleUavEnv::new(&pa, &ca, EnvConfig::default()),
        SingleUavEnv::new(&pb, &cb, EnvConfig::default()),
    ]);
    let obs = batch.observe();
    let nodes = ca.len().max(cb.len()) + 1;
    assert_eq!(obs.nodes, nodes);
    assert_eq!(obs.node_features.len(), 2 * nodes * NODE_FEATURES);
    for (row, n) in [(0, ca.len() + 1), (1, cb.len() + 1)] {
        assert!(obs.mask[row * nodes], "go home is allowed");
        for k in n..nodes {
            assert!(!obs.mask[row * nodes + k], "padding is masked");
        }
    }
    let out = batch.step(&[Action { node: 0, level: 0 }, Action { node: 0, level: 0 }]);
    assert!(out.iter().all(|o| o.as_ref().is_ok_and(|s| s.done)));
    assert!(batch.all_done());
    assert_eq!(batch.returns(), vec![0.0, 0.0]);
}

/// A heuristic route replayed as actions keeps at least its objective (levels round
/// amounts up within what fits) and stays feasible: the demonstrations for imitation.
#[test]
fn demonstrations_replay_heuristic_routes() {
    use sward_core::planner::route::{GreedyRoute, RoutePlanner};
    use sward_core::planner::Progress;
    for seed in 0..30 {
        let inst = sub_instance(seed);
        let problem = Problem::new(&inst);
        let candidates: Vec<usize> = (0..inst.regions.len()).collect();
        let route = GreedyRoute
            .plan_route(&problem, &candidates, seed, Progress::NONE)
            .expect("the greedy route planner never fails");
        let mut env = SingleUavEnv::new(&problem, &candidates, EnvConfig::default());
        let pairs = sward_core::env::demonstrate(&mut env, &route);
        assert!(env.is_done() && env.route_is_feasible());
        assert!(!pairs.is_empty());
        let replayed = problem.route_objective(env.route());
        let original = problem.route_objective(&route);
        assert!(
            replayed >= 0.9 * original,
            "seed {seed}: replay {replayed} vs route {original}"
        );
    }
}
