//! Every learned model described once ([`LearnedModel`]): its name, where its graph files
//! lie (under `web/assets/`, which the command line embeds and reads from `--policy`, and
//! which the worker fetches), what kind of network it is (so how its graphs load), and
//! the planners it serves with the way each plans. The catalog, the runtime's registry
//! and [`crate::Models`], the command line's loading, the worker's fetches and the
//! trainer's `--model` are all read off [`MODELS`]. Tract-free, so the page knows them.
//!
//! A new model is a file here with its `MODEL` (and a fleet model its [`FleetModel`]),
//! and its line in [`MODELS`].

pub mod bfprl;
pub mod camp;
pub mod mapdp;
pub mod spec;

pub use spec::{Kind, LearnedModel, LearnedPlanner, Method, ASSETS};

use crate::fleet_contract::FleetModel;

/// Every learned model, in the order their planners are listed and their graphs load.
pub const MODELS: &[&LearnedModel] = &[&bfprl::MODEL, &mapdp::MODEL, &camp::MODEL];

impl LearnedModel {
    /// The model called `name`.
    pub fn named(name: &str) -> Option<&'static LearnedModel> {
        MODELS.iter().copied().find(|m| m.name == name)
    }

    /// The model that planner `planner` runs, if it runs one.
    pub fn serving(planner: &str) -> Option<&'static LearnedModel> {
        MODELS
            .iter()
            .copied()
            .find(|m| m.planners.iter().any(|p| p.info.name == planner))
    }
}

/// Every learned planner, model by model.
pub fn planners() -> impl Iterator<Item = &'static LearnedPlanner> {
    MODELS.iter().copied().flat_map(|m| m.planners.iter())
}

/// The fleet models among [`MODELS`].
pub fn fleet_models() -> impl Iterator<Item = FleetModel> {
    MODELS.iter().copied().filter_map(|m| m.fleet())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names are unique, models and planners alike, and each planner needs its model.
    #[test]
    fn every_name_is_one_models_or_one_planners() {
        let mut names: Vec<&str> = MODELS.iter().map(|m| m.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), MODELS.len());
        let mut planners: Vec<&str> = planners().map(|p| p.info.name).collect();
        planners.sort_unstable();
        planners.dedup();
        assert_eq!(planners.len(), super::planners().count());
        assert!(super::planners().all(|p| p.info.needs_model));
        for &m in MODELS {
            assert!(m
                .planners
                .iter()
                .all(|p| LearnedModel::serving(p.info.name) == Some(m)));
        }
    }

    /// The shipped layout: the BFPRL policy at the top of `policy/`, each fleet model in
    /// the folder of its name.
    #[test]
    fn the_files_lie_where_the_assets_do() {
        assert_eq!(
            bfprl::MODEL.asset_paths(),
            ["policy/encoder.onnx", "policy/decoder.onnx"]
        );
        assert_eq!(
            camp::MODEL.asset_paths(),
            [
                "policy/camp/encoder.onnx",
                "policy/camp/decoder.onnx",
                "policy/camp/levels.onnx"
            ]
        );
        assert_eq!(mapdp::MODEL.asset_folder(), "policy/mapdp");
    }
}
