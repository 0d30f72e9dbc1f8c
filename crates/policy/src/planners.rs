//! The learned planners as the registry describes them ([`PlannerInfo`]): what a page or a
//! command line can list and check without the runtime (so without tract), e.g. the web
//! page, whose worker runs them. Each is described with its model in `crate::learned`;
//! they run in `decode` (with the `runtime` feature), registered by `decode::registry`.

use sward_core::planner::{PlannerInfo, Registry};

use crate::fleet_contract::FleetModel;
use crate::learned::{self, LearnedModel};

/// The learned planners, in the order they are listed after the core's: model by model,
/// as `learned::MODELS` lists them.
pub fn learned() -> impl Iterator<Item = &'static PlannerInfo> {
    learned::planners().map(|p| p.info)
}

/// The fleet model each fleet-level planner needs (the others need the BFPRL policy, or
/// no model).
pub fn fleet_model_of(name: &str) -> Option<FleetModel> {
    LearnedModel::serving(name).and_then(|m| m.fleet())
}

/// Every planner a program can offer, the core's then the learned ones, whether or not
/// this build can run the learned ones.
pub fn catalog() -> Vec<&'static PlannerInfo> {
    Registry::core().infos().chain(learned()).collect()
}

/// The planner called `name` in [`catalog`].
pub fn find(name: &str) -> Option<&'static PlannerInfo> {
    catalog().into_iter().find(|i| i.name == name)
}

/// Whether `name` is a planner that needs the learned policy.
pub fn is_learned(name: &str) -> bool {
    find(name).is_some_and(|i| i.needs_model)
}

/// Every planner name, comma-separated, for messages.
pub fn names_line() -> String {
    catalog()
        .iter()
        .map(|i| i.name)
        .collect::<Vec<_>>()
        .join(", ")
}
