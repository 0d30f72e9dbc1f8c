//! The exported policy graphs: tract's run of the encoder and the decoder step equals the
//! plain-Rust reference to 1e-4, malformed or mismatched files and inputs are one-line
//! errors, `Weights::check` guards the contract's weight set, and the files pass the
//! `onnx` package's checker (skipped, saying so, only where Python is absent).

use std::process::Command;

use crate::common::{Inputs, SMALL};
use sward_policy::contract::{
    decoder, encoder, weights as names, Shape, CONTEXT_FEATURES, DYNAMIC_FEATURES, STATIC_FEATURES,
};
use sward_policy::{Policy, PolicyError};
use sward_train::export::policy::{decoder_bytes, encoder_bytes, Weights};
use sward_train::export::reference;

/// A network of another width than [`SMALL`].
const NARROW: Shape = Shape {
    width: 8,
    heads: 2,
    ..SMALL
};

fn policy(w: &Weights) -> Policy {
    let encoder = encoder_bytes(w).expect("encoder exports");
    let decoder = decoder_bytes(w).expect("decoder exports");
    Policy::from_onnx(&encoder, &decoder).expect("loads")
}

fn assert_close(what: &str, got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() < 1e-4,
            "{what}[{i}]: tract {g}, reference {w}"
        );
    }
}

/// Runs the encoder and two decoder steps with tract and the reference and compares them.
fn check_parity(shape: Shape, seed: u64) {
    let w = Weights::random(shape, seed);
    let p = policy(&w);
    assert_eq!((p.width(), p.levels()), (shape.width, shape.levels));
    let mut rng = Inputs(seed);
    for (batch, nodes) in [(1, 2), (3, 11), (2, 51)] {
        let at = format!("B={batch} N={nodes}");
        let s = rng.values(batch * nodes * STATIC_FEATURES);
        let encoded = p.encode(batch, nodes, &s).expect("encodes");
        assert_eq!((encoded.batch(), encoded.nodes()), (batch, nodes));
        let (embeddings, graph) = reference::encode(&w, batch, nodes, &s);
        assert_close(
            &format!("{at} embeddings"),
            encoded.embeddings(),
            &embeddings,
        );
        assert_close(&format!("{at} graph"), &encoded.graph_embedding, &graph);

        // Each graph is checked on its own: the reference step gets tract's embeddings.
        let mut hidden = encoded.graph_embedding.clone();
        for step in 0..2 {
            let at = format!("{at} step {step}");
            let dynamic = rng.values(batch * nodes * DYNAMIC_FEATURES);
            let context = rng.values(batch * CONTEXT_FEATURES);
            let last = rng.one_hot(batch, nodes);
            let mask = rng.mask(batch, nodes);
            let got = p
                .step(&encoded, &dynamic, &context, &last, &hidden, &mask)
                .expect("steps");
            let (nodes_want, levels_want, hidden_want) = reference::decode_step(
                &w,
                batch,
                nodes,
                encoded.embeddings(),
                &dynamic,
                &context,
                &last,
                &hidden,
                &mask,
            );
            for (i, &allowed) in mask.iter().enumerate() {
                let (g, r) = (got.node_log_probs[i], nodes_want[i]);
                if allowed {
                    assert!(
                        (g - r).abs() < 1e-4,
                        "{at} node[{i}]: tract {g}, reference {r}"
                    );
                } else {
                    assert!(g < -1e8 && r < -1e8, "{at} masked node[{i}]: {g}, {r}");
                }
            }
            assert_close(&format!("{at} levels"), &got.level_log_probs, &levels_want);
            assert_close(&format!("{at} hidden"), &got.hidden, &hidden_want);
            hidden = got.hidden;
        }
    }
}

/// tract's run of both exported graphs of a small network equals the reference.
#[test]
fn small_policy_parity_with_reference() {
    check_parity(SMALL, 7);
}

/// tract's run of both exported graphs of the default-sized network equals the reference.
#[test]
fn default_policy_parity_with_reference() {
    check_parity(Shape::default(), 11);
}

/// One encoding tiled three times equals the encoder's run over three copies of the
/// instance: what lets best-of-K decoding run the encoder once.
#[test]
fn tiled_encoding_equals_encoding_the_copies() {
    let w = Weights::random(SMALL, 5);
    let p = policy(&w);
    let nodes = 9;
    let one = Inputs(5).values(nodes * STATIC_FEATURES);
    let three: Vec<f32> = one.repeat(3);
    let tiled = p
        .encode(1, nodes, &one)
        .expect("encodes")
        .tiled(3)
        .expect("tiles");
    let copies = p.encode(3, nodes, &three).expect("encodes");
    assert_eq!((tiled.batch(), tiled.nodes()), (3, nodes));
    assert_close("embeddings", tiled.embeddings(), copies.embeddings());
    assert_close("graph", &tiled.graph_embedding, &copies.graph_embedding);
}

fn assert_one_line(e: &PolicyError) {
    assert!(!e.to_string().contains('\n'), "not one line: {e}");
}

/// Garbage, truncated, swapped and mismatched files are refused with one-line errors.
#[test]
fn malformed_and_mismatched_files_are_refused() {
    let w = Weights::random(SMALL, 1);
    let (encoder, decoder) = (
        encoder_bytes(&w).expect("exports"),
        decoder_bytes(&w).expect("exports"),
    );

    let e = Policy::from_onnx(b"not an onnx file", &decoder).expect_err("garbage encoder");
    assert!(matches!(e, PolicyError::Load(_)), "{e}");
    assert_one_line(&e);
    let e = Policy::from_onnx(&encoder, &decoder[..decoder.len() / 2]).expect_err("truncated");
    assert!(matches!(e, PolicyError::Load(_)), "{e}");
    assert_one_line(&e);

    let e = Policy::from_onnx(&decoder, &encoder).expect_err("swapped files");
    assert!(matches!(e, PolicyError::Contract(_)), "{e}");
    assert!(e.to_string().contains("encoder"), "{e}");
    assert_one_line(&e);
    let e = Policy::from_onnx(&encoder, &encoder).expect_err("encoder as decoder");
    assert!(matches!(e, PolicyError::Contract(_)), "{e}");
    assert!(e.to_string().contains("decoder"), "{e}");
    assert_one_line(&e);

    let narrow = Weights::random(NARROW, 2);
    let e = Policy::from_onnx(&encoder, &decoder_bytes(&narrow).expect("exports"))
        .expect_err("widths differ");
    assert!(matches!(e, PolicyError::Contract(_)), "{e}");
    assert!(e.to_string().contains("width"), "{e}");
    assert_one_line(&e);
}

/// Inputs of the wrong length, or another policy's encoding, are refused with a one-line
/// error naming the input.
#[test]
fn wrong_length_inputs_are_refused() {
    let p = policy(&Weights::random(SMALL, 3));
    let (b, n, d) = (2, 5, SMALL.width);
    let e = p
        .encode(b, n, &vec![0.0; b * n * STATIC_FEATURES - 1])
        .expect_err("short");
    assert!(e.to_string().contains(encoder::STATIC), "{e}");
    assert_one_line(&e);
    let e = p.encode(0, n, &[]).expect_err("empty batch");
    assert_one_line(&e);

    let encoded = p
        .encode(b, n, &vec![0.5; b * n * STATIC_FEATURES])
        .expect("encodes");
    let dynamic = vec![0.0; b * n * DYNAMIC_FEATURES];
    let context = vec![0.0; b * CONTEXT_FEATURES];
    let last = vec![0.0; b * n];
    let hidden = vec![0.0; b * d];
    let mask = vec![true; b * n];
    p.step(&encoded, &dynamic, &context, &last, &hidden, &mask)
        .expect("the right lengths run");
    // Each input in turn one value short.
    let one_short = |short: &str| {
        let len = |name: &str, full: usize| if name == short { full - 1 } else { full };
        p.step(
            &encoded,
            &dynamic[..len(decoder::DYNAMIC, dynamic.len())],
            &context[..len(decoder::CONTEXT, context.len())],
            &last[..len(decoder::LAST, last.len())],
            &hidden[..len(decoder::HIDDEN, hidden.len())],
            &mask[..len(decoder::MASK, mask.len())],
        )
        .expect_err(short)
    };
    let cases = decoder::INPUTS[1..]
        .iter()
        .map(|&name| (name, one_short(name)));
    let narrow = policy(&Weights::random(NARROW, 6));
    let foreign = narrow
        .encode(b, n, &vec![0.5; b * n * STATIC_FEATURES])
        .expect("encodes");
    let e = p
        .step(&foreign, &dynamic, &context, &last, &hidden, &mask)
        .expect_err("another policy's encoding");
    for (name, e) in cases.chain([(decoder::EMBEDDINGS, e)]) {
        assert!(matches!(e, PolicyError::Run(_)), "{e}");
        assert!(e.to_string().contains(name), "{name}: {e}");
        assert_one_line(&e);
    }
}

/// `Weights::check`, and so the export, refuses missing, mis-shaped and extra tensors.
#[test]
fn weight_check_refuses_bad_sets() {
    let w = Weights::random(SMALL, 4);
    assert_eq!(w.check(), Ok(()));
    assert_eq!(Weights::expected(SMALL).len(), w.tensors.len());

    let mut missing = w.clone();
    missing.tensors.remove(names::GLIMPSE_K);
    let e = missing.check().expect_err("missing");
    assert!(e.contains(names::GLIMPSE_K), "{e}");
    assert!(encoder_bytes(&missing).is_err() && decoder_bytes(&missing).is_err());

    let mut misshaped = w.clone();
    let wq = names::layer(1, "wq");
    misshaped
        .tensors
        .insert(wq.clone(), (vec![16, 8], vec![0.0; 128]));
    let e = misshaped.check().expect_err("mis-shaped");
    assert!(e.contains(&wq), "{e}");

    let mut short = w.clone();
    short
        .tensors
        .get_mut(names::EMBED_B)
        .expect("there")
        .1
        .pop();
    let e = short.check().expect_err("short data");
    assert!(e.contains(names::EMBED_B), "{e}");

    let mut extra = w.clone();
    extra.tensors.insert("stray".into(), (vec![1], vec![0.0]));
    assert!(extra.check().expect_err("extra").contains("stray"));

    let mut heads = w;
    heads.shape.heads = 3;
    assert!(heads.check().is_err(), "3 heads do not divide 16");
}

/// The `onnx` package's full checker accepts both exported files. Python and its `onnx`
/// package are test tools that `cargo xtask test` installs: without them this fails.
#[test]
fn exported_files_pass_the_onnx_checker() {
    let python = ["python3", "python"].into_iter().find(|p| {
        Command::new(p)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    let Some(python) = python else {
        panic!("no Python here to run onnx.checker: install python3 and `pip install onnx` (cargo xtask install does)");
    };
    let w = Weights::random(SMALL, 5);
    let files = [
        ("encoder", encoder_bytes(&w).expect("exports")),
        ("decoder", decoder_bytes(&w).expect("exports")),
    ];
    for (what, bytes) in files {
        let path = std::env::temp_dir().join(format!("sward-{what}-{}.onnx", std::process::id()));
        std::fs::write(&path, bytes).expect("write");
        let out = Command::new(python)
            .arg("-c")
            .arg("import sys, onnx; onnx.checker.check_model(onnx.load(sys.argv[1]), full_check=True); print('ok')")
            .arg(&path)
            .output()
            .expect("python runs");
        let _ = std::fs::remove_file(&path);
        assert!(
            out.status.success(),
            "onnx.checker refused the {what} (or the onnx package is missing: `cargo xtask install` installs it): {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
