//! CAMP (Hua, Berto et al., AAMAS 2025) adapted to RAMP, a fleet model
//! (`crate::fleet_contract`), and its planner `camp`.

use sward_core::planner::PlannerInfo;

use super::spec::{Kind, LearnedModel, LearnedPlanner, Method};
use crate::fleet_contract::FleetModel;

/// CAMP's fleet model: conflicts wait, best of the square's symmetric decodings, agent
/// tokens.
pub const FLEET: FleetModel = FleetModel {
    name: "camp",
    conflicts: sward_core::env::fleet::ConflictRule::Wait,
    augmentations: sward_core::env::fleet::SYMMETRIES,
    agent_tokens: true,
};

/// `camp`: CAMP's fleet model, every UAV deciding at once.
pub const CAMP: PlannerInfo = PlannerInfo {
    name: "camp",
    description: "the CAMP baseline: a fleet model of agent and node tokens with attention between UAVs at every step, all deciding at once, best of eight symmetric decodings (trained by REINFORCE with a symmetric baseline)",
    needs_model: true,
    searches: false,
};

/// CAMP, in `camp/`.
pub const MODEL: LearnedModel = LearnedModel {
    name: FLEET.name,
    folder: FLEET.name,
    kind: Kind::Fleet(FLEET),
    planners: &[LearnedPlanner {
        info: &CAMP,
        method: Method::Fleet,
    }],
};
