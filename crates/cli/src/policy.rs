//! The learned planners' models for `sward solve` and `sward bench`: the shipped ones,
//! embedded in the binary from `web/assets/policy/` (by `build.rs`), or those in a
//! directory given with `--policy`, laid out as `web/assets/policy/` is (each model's
//! files where its description in `sward_policy::learned` puts them: the BFPRL policy's
//! `encoder.onnx` and `decoder.onnx` at the top, each fleet model's three graphs under
//! its name: `mapdp/`, `camp/`).
//! Only the models that the planners asked for are loaded (tract's optimization of a
//! graph takes a while).

use std::path::Path;

use anyhow::{Context, Result};
use sward_policy::learned::{LearnedModel, MODELS};
use sward_policy::{Loaded, Models};

/// Every shipped graph, by its path under `web/assets/` (`policy/mapdp/encoder.onnx`).
const SHIPPED: &[(&str, &[u8])] = include!(concat!(env!("OUT_DIR"), "/shipped.rs"));

/// The graph files of `model` in `dir`.
fn read_graphs(model: &LearnedModel, dir: &Path) -> Result<Vec<Vec<u8>>> {
    model
        .files()
        .iter()
        .map(|file| {
            let path = dir.join(file);
            std::fs::read(&path).with_context(|| format!("--policy: {}", path.display()))
        })
        .collect()
}

/// The shipped graphs of `model`.
fn shipped_graphs(model: &LearnedModel) -> Result<Vec<&'static [u8]>> {
    model
        .asset_paths()
        .iter()
        .map(|path| {
            SHIPPED
                .iter()
                .find(|(p, _)| p == path)
                .map(|(_, bytes)| *bytes)
                .with_context(|| format!("no {} model is shipped ({path})", model.name))
        })
        .collect()
}

/// Model `model` in `dir` (its files where the description puts them), or the shipped one.
fn load_model(model: &LearnedModel, dir: Option<&Path>) -> Result<Loaded> {
    match dir {
        None => {
            let graphs = shipped_graphs(model)?;
            Loaded::from_onnx(model, &graphs).with_context(|| {
                format!(
                    "the shipped {} model (web/assets/{})",
                    model.name,
                    model.asset_folder()
                )
            })
        }
        Some(dir) => {
            let graphs = read_graphs(model, dir)?;
            let graphs: Vec<&[u8]> = graphs.iter().map(Vec::as_slice).collect();
            let folder = match model.folder {
                "" => dir.to_path_buf(),
                folder => dir.join(folder),
            };
            Loaded::from_onnx(model, &graphs)
                .with_context(|| format!("--policy {}", folder.display()))
        }
    }
}

/// The models the planners `names` need, from `dir` or the shipped ones. A model that
/// fails to load is its error, with the others' already loaded kept in `partial`.
pub fn load(dir: Option<&Path>, names: &[&str]) -> (Models, Vec<anyhow::Error>) {
    let mut models = Models::default();
    let mut errors = Vec::new();
    for &model in MODELS {
        if names
            .iter()
            .any(|n| LearnedModel::serving(n) == Some(model))
        {
            match load_model(model, dir) {
                Ok(loaded) => models.insert(model, loaded),
                Err(e) => errors.push(e),
            }
        }
    }
    (models, errors)
}
