//! Where a fleet model's planning time goes on one instance: the decoder and levels steps
//! (tract) against the observations and the environment's work, per model. `cargo run
//! --release -p sward-policy --example fleet_timing -- [UAVS REGIONS SEED]`.

use std::time::Instant;

use sward_core::planner::Progress;
use sward_core::{Problem, Scenario};
use sward_policy::fleet_contract::{CAMP, MAPDP};
use sward_policy::fleet_decode::plan_timed;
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
    let epoch = Instant::now();
    let now_ms = || epoch.elapsed().as_secs_f64() * 1e3;
    for (model, encoder, decoder, levels) in [
        (
            MAPDP,
            &include_bytes!("../../../web/assets/policy/mapdp/encoder.onnx")[..],
            &include_bytes!("../../../web/assets/policy/mapdp/decoder.onnx")[..],
            &include_bytes!("../../../web/assets/policy/mapdp/levels.onnx")[..],
        ),
        (
            CAMP,
            &include_bytes!("../../../web/assets/policy/camp/encoder.onnx")[..],
            &include_bytes!("../../../web/assets/policy/camp/decoder.onnx")[..],
            &include_bytes!("../../../web/assets/policy/camp/levels.onnx")[..],
        ),
    ] {
        let policy = FleetPolicy::from_onnx(model, encoder, decoder, levels).expect("loads");
        let start = now_ms();
        let (_, t) = plan_timed(&policy, &problem, Progress::NONE, &now_ms).expect("plans");
        println!(
            "{}: {:.1} ms in all, {} steps: encoder {:.1} ms, observations {:.1} ms, decoder steps {:.1} ms, levels steps {:.1} ms, decisions and environment {:.1} ms",
            model.name,
            now_ms() - start,
            t.steps,
            t.encoder_ms,
            t.observations_ms,
            t.decoder_steps_ms,
            t.levels_steps_ms,
            t.environment_ms,
        );
    }
}
