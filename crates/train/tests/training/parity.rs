//! The burn network and its ONNX export agree: after a few training-mode passes (so that
//! the batch norms' running statistics are not the initial ones), burn's inference-mode
//! encoder and decoder step and tract's run of the exported graphs give the same outputs
//! to 1e-4 on fixed inputs; and a short imitation run over the core's environment
//! lowers its loss.

use burn::module::Module;
use burn::tensor::{Bool, Device, Tensor, TensorData};
use sward_core::env::{demonstrate, EnvConfig, SingleUavEnv};
use sward_policy::contract::{CONTEXT_FEATURES, DYNAMIC_FEATURES, STATIC_FEATURES};
use sward_policy::Policy;
use sward_train::data;
use sward_train::export::policy::{decoder_bytes, encoder_bytes};
use sward_train::model::PolicyNet;
use sward_train::rollout::{self, Decode};
use sward_train::training;

use crate::common::SMALL as SHAPE;

fn values(len: usize, salt: u64) -> Vec<f32> {
    let mut x = salt.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1;
    (0..len)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 40) as f32 / (1u64 << 24) as f32
        })
        .collect()
}

fn t3(data: Vec<f32>, dims: [usize; 3], device: &Device) -> Tensor<3> {
    Tensor::from_data(TensorData::new(data, dims), device)
}

fn t2(data: Vec<f32>, dims: [usize; 2], device: &Device) -> Tensor<2> {
    Tensor::from_data(TensorData::new(data, dims), device)
}

fn plain(t: Tensor<2>) -> Vec<f32> {
    t.into_data().try_to_vec::<f32>().expect("f32")
}

fn assert_close(what: &str, burn: &[f32], tract: &[f32], skip: impl Fn(usize) -> bool) {
    assert_eq!(burn.len(), tract.len(), "{what}: lengths");
    for (i, (a, b)) in burn.iter().zip(tract).enumerate() {
        if skip(i) {
            continue;
        }
        assert!((a - b).abs() < 1e-4, "{what}[{i}]: burn {a} tract {b}");
    }
}

/// burn's inference forward and tract's run of the export agree to 1e-4.
#[test]
fn burn_and_tract_agree() {
    let autodiff = Device::flex().autodiff();
    autodiff.seed(3);
    let net = PolicyNet::new(&SHAPE, &autodiff);
    // Training-mode passes move the batch norms' running statistics.
    for k in 0..3 {
        let x = t3(
            values(4 * 9 * STATIC_FEATURES, 10 + k),
            [4, 9, STATIC_FEATURES],
            &autodiff,
        );
        let _ = net.encode(x);
    }
    let net = net.valid();
    let w = net.to_weights();
    let policy = Policy::from_onnx(
        &encoder_bytes(&w).expect("encoder exports"),
        &decoder_bytes(&w).expect("decoder exports"),
    )
    .expect("the export loads");
    let device = Device::flex();
    for (b, n) in [(1usize, 2usize), (3, 11), (2, 30)] {
        let statics = values(b * n * STATIC_FEATURES, 1 + n as u64);
        let (emb, graph) = net.encode(t3(statics.clone(), [b, n, STATIC_FEATURES], &device));
        let encoded = policy.encode(b, n, &statics).expect("tract encodes");
        let [_, _, d] = emb.dims();
        assert_close(
            "embeddings",
            &emb.clone()
                .reshape([b * n, d])
                .into_data()
                .try_to_vec::<f32>()
                .expect("f32"),
            encoded.embeddings(),
            |_| false,
        );
        assert_close(
            "graph",
            &plain(graph.clone()),
            &encoded.graph_embedding,
            |_| false,
        );
        let dynamic = values(b * n * DYNAMIC_FEATURES, 50 + n as u64);
        let context = values(b * CONTEXT_FEATURES, 70 + n as u64);
        let mut last = vec![0.0f32; b * n];
        for row in 0..b {
            last[row * n + (row * 7) % n] = 1.0;
        }
        let mask: Vec<bool> = (0..b * n).map(|i| i % n == 0 || i % 3 != 1).collect();
        let out = net.step(
            emb,
            t3(dynamic.clone(), [b, n, DYNAMIC_FEATURES], &device),
            t2(context.clone(), [b, CONTEXT_FEATURES], &device),
            t2(last.clone(), [b, n], &device),
            graph,
            Tensor::<2, Bool>::from_data(TensorData::new(mask.clone(), [b, n]), &device),
        );
        let step = policy
            .step(
                &encoded,
                &dynamic,
                &context,
                &last,
                &encoded.graph_embedding,
                &mask,
            )
            .expect("tract steps");
        assert_close(
            "node log-probs",
            &plain(out.node_log_probs),
            &step.node_log_probs,
            |i| !mask[i],
        );
        let k = SHAPE.levels;
        assert_close(
            "level log-probs",
            &out.level_log_probs
                .reshape([b * n, k])
                .into_data()
                .try_to_vec::<f32>()
                .expect("f32"),
            &step.level_log_probs,
            |_| false,
        );
        assert_close("hidden", &plain(out.hidden), &step.hidden, |_| false);
    }
}

/// Behaviour cloning of the teacher on one fixed batch lowers the imitation loss: the
/// rollout, the log-probabilities and the optimizer are wired together.
#[test]
fn imitation_lowers_its_loss() {
    use burn::optim::{AdamConfig, GradientsParams};
    let autodiff = Device::flex().autodiff();
    autodiff.seed(5);
    let mut net = PolicyNet::new(&SHAPE, &autodiff);
    let mut optim = AdamConfig::new().init();
    let batch = data::training_batch(9, 0, 4);
    let problems: Vec<_> = batch
        .instances
        .iter()
        .map(sward_core::Problem::new)
        .collect();
    let config = EnvConfig::default();
    let demos: Vec<Vec<_>> = problems
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let sites: Vec<usize> = (0..p.sites.len()).collect();
            let mut env = SingleUavEnv::new(p, &sites, config);
            let route = data::teacher_route(p, i as u64);
            demonstrate(&mut env, &route)
                .into_iter()
                .map(|(_, a)| a)
                .collect()
        })
        .collect();
    let mut losses = Vec::new();
    for _ in 0..8 {
        let mut envs = training::envs_for(&problems, config);
        let ep = rollout::run(&net, &mut envs, Decode::Teacher(&demos), &autodiff);
        let decisions: usize = ep.decisions.iter().sum();
        assert!(decisions > 0);
        let loss = ep.log_prob.sum().neg().div_scalar(decisions as f32);
        losses.push(loss.clone().into_data().try_to_vec::<f32>().expect("f32")[0]);
        let grads = GradientsParams::from_grads(loss.backward(), &net);
        net = optim.step(1e-3, net, grads);
    }
    assert!(
        losses[losses.len() - 1] < losses[0],
        "imitation loss did not fall: {losses:?}"
    );
}
