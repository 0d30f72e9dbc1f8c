//! Where a fleet model's planning time goes on one instance: the decoder steps (tract)
//! against the environment's work, per model. `cargo run --release -p sward-policy
//! --example fleet_timing -- [UAVS REGIONS SEED]`.

use std::time::Instant;

use sward_core::env::fleet::{decide, stack, AgentDecision, FleetEnv, Move};
use sward_core::env::EnvConfig;
use sward_core::{Problem, Scenario};
use sward_policy::decode::argmax;
use sward_policy::fleet_contract::{CAMP, MAPDP};
use sward_policy::FleetPolicy;

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let (uavs, regions, seed) = match args.as_slice() {
        [u, r, s] => (*u, *r, *s as u64),
        _ => (8, 160, 1),
    };
    let instance = Scenario { uavs, regions }.generate(None, seed);
    let problem = Problem::new(&instance);
    for (model, encoder, decoder) in [
        (
            MAPDP,
            &include_bytes!("../../../web/assets/policy/mapdp/encoder.onnx")[..],
            &include_bytes!("../../../web/assets/policy/mapdp/decoder.onnx")[..],
        ),
        (
            CAMP,
            &include_bytes!("../../../web/assets/policy/camp/encoder.onnx")[..],
            &include_bytes!("../../../web/assets/policy/camp/decoder.onnx")[..],
        ),
    ] {
        let policy = FleetPolicy::from_onnx(model, encoder, decoder).expect("loads");
        let config = EnvConfig {
            amount_levels: policy.levels(),
            ..EnvConfig::default()
        };
        let start = Instant::now();
        let mut envs: Vec<FleetEnv> = (0..model.augmentations)
            .map(|s| {
                let mut e = FleetEnv::new(&problem, config);
                e.set_symmetry(s);
                e
            })
            .collect();
        let (b, n, m) = (envs.len(), envs[0].nodes(), problem.uavs);
        let first = stack(&envs.iter().map(FleetEnv::observe).collect::<Vec<_>>());
        let t = Instant::now();
        let encoded = policy
            .encode(b, m, n, &first.static_features)
            .expect("encodes");
        let encode_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut session = policy.session().expect("session");
        let (mut observe_ms, mut step_ms, mut env_ms, mut steps) = (0.0, 0.0, 0.0, 0);
        while !envs.iter().all(FleetEnv::is_done) {
            let t = Instant::now();
            let s = stack(&envs.iter().map(FleetEnv::observe).collect::<Vec<_>>());
            observe_ms += t.elapsed().as_secs_f64() * 1e3;
            let t = Instant::now();
            let out = session
                .step(&encoded, &s.dynamic, &s.context, &s.last, &s.mask)
                .expect("steps");
            step_ms += t.elapsed().as_secs_f64() * 1e3;
            let t = Instant::now();
            for (e, env) in envs.iter_mut().enumerate() {
                if env.is_done() {
                    continue;
                }
                let k = policy.levels();
                let rows = e * m * n..(e + 1) * m * n;
                let d = decide(
                    model.conflicts,
                    &out.node_log_probs[rows.clone()],
                    &out.level_log_probs[e * m * n * k..(e + 1) * m * n * k],
                    &s.mask[rows],
                    m,
                    k,
                    &mut |row, allowed| argmax(row, allowed),
                );
                let moves: Vec<Move> = d.iter().map(AgentDecision::to_move).collect();
                env.step(&moves).expect("allowed");
            }
            env_ms += t.elapsed().as_secs_f64() * 1e3;
            steps += 1;
        }
        println!(
            "{}: {:.1} ms in all, {steps} steps: encoder {encode_ms:.1} ms, observations {observe_ms:.1} ms, decoder steps {step_ms:.1} ms, environment {env_ms:.1} ms",
            model.name,
            start.elapsed().as_secs_f64() * 1e3
        );
    }
}
