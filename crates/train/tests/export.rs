//! The exported ONNX graphs: tract reproduces the reference computation to 1e-4, a
//! malformed or mismatched file is a clear error, and the files pass the `onnx` package's
//! checker (skipped, saying so, only where Python is absent).

use std::process::Command;

use sward_policy::{PointerHead, PolicyError};
use sward_train::export::pointer;

fn weights(d: usize, salt: u32) -> Vec<f32> {
    (0..d * d)
        .map(|i| (((i as u32).wrapping_mul(2654435761u32) ^ salt) % 1000) as f32 / 500.0 - 1.0)
        .collect()
}

/// tract's run of the exported pointer head equals the reference, masked nodes excluded.
#[test]
fn pointer_head_parity_with_reference() {
    let d = 16;
    let w = weights(d, 7);
    let head = PointerHead::from_onnx(&pointer::export(&w, d)).expect("loads");
    assert_eq!(head.dim(), d);
    for (batch, nodes) in [(1, 3), (4, 11), (2, 51)] {
        let query: Vec<f32> = (0..batch * d).map(|i| (i as f32 * 0.37).sin()).collect();
        let keys: Vec<f32> = (0..batch * nodes * d)
            .map(|i| (i as f32 * 0.11).cos())
            .collect();
        let mask: Vec<bool> = (0..batch * nodes)
            .map(|i| i % 5 != 2 || i % nodes == 0)
            .collect();
        let got = head
            .log_probs(batch, nodes, &query, &keys, &mask)
            .expect("runs");
        let want = pointer::reference(&w, d, batch, nodes, &query, &keys, &mask);
        for i in 0..batch * nodes {
            if mask[i] {
                assert!(
                    (got[i] - want[i]).abs() < 1e-4,
                    "[{i}] tract {} reference {}",
                    got[i],
                    want[i]
                );
            } else {
                assert!(got[i] < -1e8, "a masked node must stay out: {}", got[i]);
            }
        }
    }
}

/// Garbage bytes and a graph of another contract are refused with a one-line error.
#[test]
fn malformed_and_mismatched_files_are_refused() {
    let e = PointerHead::from_onnx(b"not an onnx file").expect_err("garbage");
    assert!(matches!(e, PolicyError::Load(_)), "{e}");
    assert!(!e.to_string().contains('\n'), "{e}");
    let head = PointerHead::from_onnx(&pointer::export(&weights(4, 1), 4)).expect("loads");
    let e = head
        .log_probs(1, 2, &[0.0; 3], &[0.0; 8], &[true, true])
        .expect_err("short query");
    assert!(e.to_string().contains("query"), "{e}");
}

/// The `onnx` package's full checker accepts the exported file.
#[test]
fn exported_files_pass_the_onnx_checker() {
    let python = ["python3", "python"].into_iter().find(|p| {
        Command::new(p)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    });
    let Some(python) = python else {
        eprintln!("skipping: no Python here to run onnx.checker");
        return;
    };
    let path = std::env::temp_dir().join(format!("sward-pointer-{}.onnx", std::process::id()));
    std::fs::write(&path, pointer::export(&weights(8, 3), 8)).expect("write");
    let out = Command::new(python)
        .arg("-c")
        .arg("import sys, onnx; onnx.checker.check_model(onnx.load(sys.argv[1]), full_check=True); print('ok')")
        .arg(&path)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "onnx.checker refused the file (or the onnx package is missing: `cargo xtask install` installs it): {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
