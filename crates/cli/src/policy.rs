//! The learned planners' models for `sward solve` and `sward bench`: the shipped ones,
//! embedded in the binary from `web/assets/policy/`, or those in a directory given with
//! `--policy`, laid out as `web/assets/policy/` is (the BFPRL policy's `encoder.onnx` and
//! `decoder.onnx` at the top, each fleet model's three graphs under its name: `mapdp/`,
//! `camp/`).
//! Only the models that the planners asked for are loaded (tract's optimization of a
//! graph takes a while).

use std::path::Path;

use anyhow::{Context, Result};
use sward_policy::fleet_contract::{FleetModel, CAMP, FILES, MAPDP};
use sward_policy::{FleetPolicy, Models, Policy};

/// The shipped policy's encoder graph.
const SHIPPED_ENCODER: &[u8] = include_bytes!("../../../web/assets/policy/encoder.onnx");
/// The shipped policy's decoder-step graph.
const SHIPPED_DECODER: &[u8] = include_bytes!("../../../web/assets/policy/decoder.onnx");

/// The shipped fleet models' graphs: (model, the graphs of `fleet_contract::FILES`).
const SHIPPED_FLEET: [(FleetModel, [&[u8]; 3]); 2] = [
    (
        MAPDP,
        [
            include_bytes!("../../../web/assets/policy/mapdp/encoder.onnx"),
            include_bytes!("../../../web/assets/policy/mapdp/decoder.onnx"),
            include_bytes!("../../../web/assets/policy/mapdp/levels.onnx"),
        ],
    ),
    (
        CAMP,
        [
            include_bytes!("../../../web/assets/policy/camp/encoder.onnx"),
            include_bytes!("../../../web/assets/policy/camp/decoder.onnx"),
            include_bytes!("../../../web/assets/policy/camp/levels.onnx"),
        ],
    ),
];

/// The graph files `names` in `dir`.
fn read_graphs<const K: usize>(dir: &Path, names: [&str; K]) -> Result<[Vec<u8>; K]> {
    let mut graphs: [Vec<u8>; K] = std::array::from_fn(|_| Vec::new());
    for (graph, name) in graphs.iter_mut().zip(names) {
        let path = dir.join(name);
        *graph = std::fs::read(&path).with_context(|| format!("--policy: {}", path.display()))?;
    }
    Ok(graphs)
}

/// The BFPRL policy in `dir`, or the shipped one.
fn load_policy(dir: Option<&Path>) -> Result<Policy> {
    match dir {
        None => Policy::from_onnx(SHIPPED_ENCODER, SHIPPED_DECODER)
            .context("the shipped policy (web/assets/policy)"),
        Some(dir) => {
            let [encoder, decoder] = read_graphs(dir, ["encoder.onnx", "decoder.onnx"])?;
            Policy::from_onnx(&encoder, &decoder)
                .with_context(|| format!("--policy {}", dir.display()))
        }
    }
}

/// Fleet model `model` in `dir/NAME/`, or the shipped one.
fn load_fleet(model: FleetModel, dir: Option<&Path>) -> Result<FleetPolicy> {
    match dir {
        None => {
            let (_, [encoder, decoder, levels]) = SHIPPED_FLEET
                .into_iter()
                .find(|(m, _)| *m == model)
                .with_context(|| format!("no {} model is shipped", model.name))?;
            FleetPolicy::from_onnx(model, encoder, decoder, levels).with_context(|| {
                format!("the shipped {0} model (web/assets/policy/{0})", model.name)
            })
        }
        Some(dir) => {
            let dir = dir.join(model.name);
            let [encoder, decoder, levels] = read_graphs(&dir, FILES)?;
            FleetPolicy::from_onnx(model, &encoder, &decoder, &levels)
                .with_context(|| format!("--policy {}", dir.display()))
        }
    }
}

/// The models the planners `names` need, from `dir` or the shipped ones. A model that
/// fails to load is its error, with the others' already loaded kept in `partial`.
pub fn load(dir: Option<&Path>, names: &[&str]) -> (Models, Vec<anyhow::Error>) {
    let mut models = Models::default();
    let mut errors = Vec::new();
    let fleet_of = sward_policy::planners::fleet_model_of;
    let needs_policy = names
        .iter()
        .any(|n| sward_policy::planners::is_learned(n) && fleet_of(n).is_none());
    if needs_policy {
        match load_policy(dir) {
            Ok(p) => models.policy = Some(p),
            Err(e) => errors.push(e),
        }
    }
    for (model, _) in SHIPPED_FLEET {
        if names.iter().any(|n| fleet_of(n) == Some(model)) {
            match load_fleet(model, dir) {
                Ok(p) => models.fleet.push(p),
                Err(e) => errors.push(e),
            }
        }
    }
    (models, errors)
}
