//! The learned models a program has loaded, handed to the planners in one value through
//! `PlanContext::with_models`: each model of `crate::learned::MODELS` that was loaded,
//! by its description (a program may load only some; a planner whose model is absent is
//! a typed error).

use sward_core::planner::PlanError;

use crate::fleet_runtime::FleetPolicy;
use crate::learned::{Kind, LearnedModel};
use crate::runtime::{Policy, PolicyError};

/// One model, loaded: the runtime of its kind.
#[derive(Debug)]
pub enum Loaded {
    Route(Policy),
    Fleet(FleetPolicy),
}

impl Loaded {
    /// Loads `model` from its graphs' ONNX bytes, in the order of
    /// [`LearnedModel::files`].
    pub fn from_onnx(model: &LearnedModel, graphs: &[&[u8]]) -> Result<Loaded, PolicyError> {
        match (model.kind, graphs) {
            (Kind::Route, [encoder, decoder]) => {
                Policy::from_onnx(encoder, decoder).map(Loaded::Route)
            }
            (Kind::Fleet(fleet), [encoder, decoder, levels]) => {
                FleetPolicy::from_onnx(fleet, encoder, decoder, levels).map(Loaded::Fleet)
            }
            _ => Err(PolicyError::Load(format!(
                "{} has {} graphs, {} given",
                model.name,
                model.kind.graphs().len(),
                graphs.len()
            ))),
        }
    }
}

/// Every learned model loaded.
#[derive(Debug, Default)]
pub struct Models {
    loaded: Vec<(&'static LearnedModel, Loaded)>,
}

impl Models {
    /// Adds `model`, loaded, in place of any it had.
    pub fn insert(&mut self, model: &'static LearnedModel, loaded: Loaded) {
        self.remove(model.name);
        self.loaded.push((model, loaded));
    }

    /// Loads `model` from its graphs' bytes ([`Loaded::from_onnx`]) and adds it.
    pub fn load(
        &mut self,
        model: &'static LearnedModel,
        graphs: &[&[u8]],
    ) -> Result<(), PolicyError> {
        let loaded = Loaded::from_onnx(model, graphs)?;
        self.insert(model, loaded);
        Ok(())
    }

    /// Drops the model called `name`, if it has it.
    pub fn remove(&mut self, name: &str) {
        self.loaded.retain(|(m, _)| m.name != name);
    }

    /// The model called `name`, if loaded.
    pub fn get(&self, name: &str) -> Option<&Loaded> {
        self.loaded
            .iter()
            .find(|(m, _)| m.name == name)
            .map(|(_, l)| l)
    }

    /// The loaded model that `planner` runs.
    fn of(&self, planner: &str) -> Option<&Loaded> {
        LearnedModel::serving(planner).and_then(|m| self.get(m.name))
    }

    /// The route policy that `planner` runs, or the error that it needs it.
    pub fn route(&self, planner: &'static str) -> Result<&Policy, PlanError> {
        match self.of(planner) {
            Some(Loaded::Route(p)) => Ok(p),
            _ => Err(PlanError::NeedsModel { planner }),
        }
    }

    /// The fleet model that `planner` runs, or the error that it needs it.
    pub fn fleet(&self, planner: &'static str) -> Result<&FleetPolicy, PlanError> {
        match self.of(planner) {
            Some(Loaded::Fleet(p)) => Ok(p),
            _ => Err(PlanError::NeedsModel { planner }),
        }
    }

    /// Whether this holds what planner `name` needs (always, for a planner that needs
    /// no model).
    pub fn serves(&self, name: &str) -> bool {
        LearnedModel::serving(name).is_none_or(|m| self.get(m.name).is_some())
    }
}
