//! The learned models a program has loaded, handed to the planners in one value through
//! `PlanContext::with_models`: the BFPRL policy and the fleet models, each optional (a
//! program may load only some; a planner whose model is absent is a typed error).

use sward_core::planner::PlanError;

use crate::fleet_contract::FleetModel;
use crate::fleet_runtime::FleetPolicy;
use crate::runtime::Policy;

/// Every learned model loaded.
#[derive(Debug, Default)]
pub struct Models {
    /// The BFPRL policy (`bfprl`, `kc-bfprl`, `kc-bfprl-raw`).
    pub policy: Option<Policy>,
    /// The fleet models (`mapdp`, `camp`), at most one of each.
    pub fleet: Vec<FleetPolicy>,
}

impl Models {
    /// The BFPRL policy, or the error that `planner` needs it.
    pub fn policy(&self, planner: &'static str) -> Result<&Policy, PlanError> {
        self.policy
            .as_ref()
            .ok_or(PlanError::NeedsModel { planner })
    }

    /// The fleet model `model`, or the error that `planner` needs it.
    pub fn fleet(
        &self,
        model: FleetModel,
        planner: &'static str,
    ) -> Result<&FleetPolicy, PlanError> {
        self.fleet
            .iter()
            .find(|p| p.model() == model)
            .ok_or(PlanError::NeedsModel { planner })
    }

    /// Whether this holds what planner `name` needs (always, for a planner that needs
    /// no model).
    pub fn serves(&self, name: &str) -> bool {
        if !crate::planners::is_learned(name) {
            return true;
        }
        match crate::planners::fleet_model_of(name) {
            Some(m) => self.fleet.iter().any(|p| p.model() == m),
            None => self.policy.is_some(),
        }
    }
}
