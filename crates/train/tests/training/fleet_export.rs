//! The fleet models' exported graphs: tract's run of the encoder and the decoder step
//! equals the burn network they were exported from (to 1e-4) for MAPDP and CAMP at
//! several batch, fleet and node counts; swapped or mismatched files are one-line errors;
//! a missing weight refuses the export; a planner run through the exported files plans as
//! the burn network's greedy rollout does; and the files pass the `onnx` checker.

use std::process::Command;

use burn::module::Module;
use burn::tensor::{Bool, Device, Tensor, TensorData};
use sward_core::env::fleet::FleetEnv;
use sward_core::env::EnvConfig;
use sward_core::planner::Progress;
use sward_core::{Problem, Scenario};
use sward_policy::fleet_contract::{
    FleetModel, CAMP, DYNAMIC_FEATURES, FLEET_CONTEXT_FEATURES, MAPDP, STATIC_FEATURES,
};
use sward_policy::{FleetPolicy, PolicyError};
use sward_train::fleet::camp::CampNet;
use sward_train::fleet::export::{decoder_bytes, encoder_bytes, levels_bytes};
use sward_train::fleet::mapdp::MapdpNet;
use sward_train::fleet::model::FleetNet;
use sward_train::fleet::rollout::{self, Decode};

use crate::common::{Inputs, SMALL};

fn device() -> Device {
    Device::flex()
}

fn to_vec<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().expect("f32")
}

fn loaded<N: FleetNet>(net: &N) -> FleetPolicy {
    let w = net.to_weights();
    let model = net.model();
    FleetPolicy::from_onnx(
        model,
        &encoder_bytes(&w, model).expect("encoder exports"),
        &decoder_bytes(&w, model).expect("decoder exports"),
        &levels_bytes(&w, model).expect("levels export"),
    )
    .expect("loads")
}

fn assert_close(what: &str, got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!((g - w).abs() < 1e-4, "{what}[{i}]: tract {g}, burn {w}");
    }
}

/// Encoder, two decoder steps and their levels steps, burn against tract, at a few
/// sizes.
fn check_parity<N: FleetNet>(net: N, seed: u64) {
    let net = net.valid();
    let policy = loaded(&net);
    let dev = device();
    let mut rng = Inputs(seed);
    for (b, m, n) in [(1, 1, 2), (2, 3, 9), (3, 4, 17)] {
        let at = format!("{} B={b} M={m} N={n}", net.model().name);
        let s = rng.values(b * n * STATIC_FEATURES);
        let keys = net.encode(
            Tensor::from_data(TensorData::new(s.clone(), [b, n, STATIC_FEATURES]), &dev),
            m,
        );
        let encoded = policy.encode(b, m, n, &s).expect("encodes");
        let mut session = policy.session().expect("session");
        for step in 0..2 {
            let at = format!("{at} step {step}");
            let dynamic = rng.values(b * m * n * DYNAMIC_FEATURES);
            let context = rng.values(b * m * FLEET_CONTEXT_FEATURES);
            let mut last = vec![0.0; b * m * n];
            let mut mask = vec![false; b * m * n];
            for row in 0..b * m {
                last[row * n + (rng.next() * n as f32) as usize % n] = 1.0;
                for j in 0..n {
                    // Some rows fully masked (a landed agent), most partly.
                    mask[row * n + j] = row % 5 != 4 && (j == 0 || rng.next() > 0.3);
                }
            }
            let got = session
                .step(&encoded, &dynamic, &context, &last, &mask)
                .expect("steps");
            let want = net.step(
                &keys,
                Tensor::from_data(TensorData::new(dynamic, [b, m, n, DYNAMIC_FEATURES]), &dev),
                Tensor::from_data(
                    TensorData::new(context, [b, m, FLEET_CONTEXT_FEATURES]),
                    &dev,
                ),
                Tensor::from_data(TensorData::new(last, [b, m, n]), &dev),
                Tensor::<3, Bool>::from_data(TensorData::new(mask.clone(), [b, m, n]), &dev),
            );
            let nodes_want = to_vec(want.node_log_probs);
            for (i, &allowed) in mask.iter().enumerate() {
                let (g, r) = (got.node_log_probs[i], nodes_want[i]);
                if allowed {
                    assert!((g - r).abs() < 1e-4, "{at} node[{i}]: tract {g}, burn {r}");
                }
            }
            // The levels step at a node chosen for each agent (none for every fourth),
            // against the network's levels at every node.
            let k = net.shape().levels;
            let levels_want = to_vec(want.level_log_probs);
            let mut chosen = vec![0.0; b * m * n];
            let picks: Vec<Option<usize>> = (0..b * m)
                .map(|row| (row % 4 != 3).then(|| (rng.next() * n as f32) as usize % n))
                .collect();
            for (row, pick) in picks.iter().enumerate() {
                if let Some(j) = pick {
                    chosen[row * n + j] = 1.0;
                }
            }
            let levels = session
                .levels(&encoded, &got, &chosen)
                .expect("levels step");
            for (row, pick) in picks.iter().enumerate() {
                if let Some(j) = pick {
                    let at_node = (row * n + j) * k;
                    assert_close(
                        &format!("{at} levels of row {row} at node {j}"),
                        &levels[row * k..(row + 1) * k],
                        &levels_want[at_node..at_node + k],
                    );
                }
            }
        }
    }
}

/// MAPDP's exported graphs compute what its burn network computes.
#[test]
fn mapdp_parity_with_the_network() {
    let dev = device();
    dev.seed(3);
    check_parity(MapdpNet::new(&SMALL, &dev), 3);
}

/// CAMP's exported graphs (agent tokens, communication layer) compute what its burn
/// network computes.
#[test]
fn camp_parity_with_the_network() {
    let dev = device();
    dev.seed(4);
    check_parity(CampNet::new(&SMALL, &dev), 4);
}

/// The planner through the exported files plans what the burn network's greedy rollout
/// plans (the same decisions from the same scores), on a small U3-R12 instance.
#[test]
fn the_planner_plans_as_the_network_decodes() {
    let dev = device();
    dev.seed(9);
    let net = MapdpNet::new(&SMALL, &dev).valid();
    let policy = loaded(&net);
    let instance = Scenario {
        uavs: 3,
        regions: 12,
    }
    .generate(None, 5);
    let problem = Problem::new(&instance);
    let config = EnvConfig {
        amount_levels: SMALL.levels,
        ..EnvConfig::default()
    };
    let mut envs = vec![FleetEnv::new(&problem, config)];
    rollout::run(&net, &mut envs, Decode::Greedy, &dev);
    let planned =
        sward_policy::fleet_decode::plan(&policy, &problem, Progress::NONE).expect("plans");
    assert_eq!(planned, envs[0].solution());
}

fn one_line(e: &PolicyError) {
    assert!(!e.to_string().contains('\n'), "not one line: {e}");
}

/// One model's files are not the other's; swapped files are refused; a weight set that
/// lacks a weight is refused at export.
#[test]
fn mismatched_files_are_refused() {
    let dev = device();
    let mapdp = MapdpNet::new(&SMALL, &dev).to_weights();
    let camp = CampNet::new(&SMALL, &dev).to_weights();
    let (me, md, ml) = (
        encoder_bytes(&mapdp, MAPDP).expect("exports"),
        decoder_bytes(&mapdp, MAPDP).expect("exports"),
        levels_bytes(&mapdp, MAPDP).expect("exports"),
    );
    let (ce, cd, cl) = (
        encoder_bytes(&camp, CAMP).expect("exports"),
        decoder_bytes(&camp, CAMP).expect("exports"),
        levels_bytes(&camp, CAMP).expect("exports"),
    );
    FleetPolicy::from_onnx(MAPDP, &me, &md, &ml).expect("MAPDP's own files load");
    FleetPolicy::from_onnx(CAMP, &ce, &cd, &cl).expect("CAMP's own files load");
    for (model, e, d, l, why) in [
        (CAMP, &me, &md, &ml, "MAPDP's files as CAMP"),
        (MAPDP, &ce, &cd, &cl, "CAMP's files as MAPDP"),
        (MAPDP, &md, &me, &ml, "swapped"),
        (MAPDP, &me, &cd, &ml, "a decoder of another model"),
        (MAPDP, &me, &md, &md, "a decoder as the levels step"),
    ] {
        let err = FleetPolicy::from_onnx(model, e, d, l).expect_err(why);
        assert!(matches!(err, PolicyError::Contract(_)), "{why}: {err}");
        one_line(&err);
    }
    let err = FleetPolicy::from_onnx(MAPDP, b"garbage", &md, &ml).expect_err("garbage");
    assert!(matches!(err, PolicyError::Load(_)), "{err}");
    one_line(&err);
    let mut lacking = mapdp.clone();
    lacking.tensors.remove("head.pointer_q.weight");
    let err = decoder_bytes(&lacking, MAPDP).expect_err("a weight is missing");
    assert!(err.contains("head.pointer_q.weight"), "{err}");
}

/// The `onnx` package's checker with `full_check` accepts both models' graphs. Without
/// Python's `onnx` this fails, saying how to install it (`cargo xtask install` does).
#[test]
fn the_onnx_checker_accepts_the_graphs() {
    let dir = std::env::temp_dir().join(format!("sward-fleet-onnx-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let dev = device();
    let models: [(FleetModel, sward_train::export::policy::Weights); 2] = [
        (MAPDP, MapdpNet::new(&SMALL, &dev).to_weights()),
        (CAMP, CampNet::new(&SMALL, &dev).to_weights()),
    ];
    let mut paths = Vec::new();
    for (model, w) in &models {
        for (graph, bytes) in [
            ("encoder", encoder_bytes(w, *model).expect("exports")),
            ("decoder", decoder_bytes(w, *model).expect("exports")),
            ("levels", levels_bytes(w, *model).expect("exports")),
        ] {
            let p = dir.join(format!("{}-{graph}.onnx", model.name));
            std::fs::write(&p, bytes).expect("writes");
            paths.push(p.display().to_string());
        }
    }
    let script = "import onnx, sys\nfor p in sys.argv[1:]:\n    onnx.checker.check_model(onnx.load(p), full_check=True)\nprint('ok')";
    let out = Command::new("python3")
        .arg("-c")
        .arg(script)
        .args(&paths)
        .output()
        .expect("python3 runs (cargo xtask install provides it and onnx)");
    assert!(
        out.status.success(),
        "onnx.checker refused a graph (pip install onnx if it is missing): {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
