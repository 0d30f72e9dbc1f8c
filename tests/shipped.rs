//! The shipped learned models (`web/assets/policy/`), loaded as the worker and the command
//! line load them: every model of `sward_policy::learned::MODELS`, from the files its
//! description names. Shared by the policy's tests and the worker's through `#[path]`.

use std::path::PathBuf;

use sward_policy::learned::MODELS;
use sward_policy::Models;

/// `web/assets/`, found above the crate whose test runs (the policy's or the worker's).
fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .map(|dir| dir.join("web/assets"))
        .find(|assets| assets.is_dir())
        .expect("web/assets lies above the crate")
}

/// Every shipped model; panics (in a test) if one does not load.
pub fn shipped() -> Models {
    let assets = assets();
    let mut models = Models::default();
    for &model in MODELS {
        let graphs: Vec<Vec<u8>> = model
            .asset_paths()
            .iter()
            .map(|path| std::fs::read(assets.join(path)).expect("the shipped graph reads"))
            .collect();
        let graphs: Vec<&[u8]> = graphs.iter().map(Vec::as_slice).collect();
        models
            .load(model, &graphs)
            .expect("the shipped model loads");
    }
    models
}
