//! MAPDP (Zong et al., AAAI 2022) adapted to RAMP, a fleet model (`crate::fleet_contract`),
//! and its planners `mapdp` (the model alone) and `mapdp+ls` (its plan as the local
//! search's start).

use sward_core::env::fleet::ConflictRule;
use sward_core::planner::PlannerInfo;

use super::spec::{Kind, LearnedModel, LearnedPlanner, Method};
use crate::fleet_contract::FleetModel;

/// MAPDP's fleet model: conflicts rechosen, one decoding, no agent tokens.
pub const FLEET: FleetModel = FleetModel {
    name: "mapdp",
    conflicts: ConflictRule::Rechoose,
    augmentations: 1,
    agent_tokens: false,
};

/// `mapdp`: MAPDP's fleet model, every UAV deciding at once.
pub const MAPDP: PlannerInfo = PlannerInfo {
    name: "mapdp",
    description: "the MAPDP baseline: a fleet model of paired embeddings and a pooled communication embedding, all UAVs deciding at once, conflicts to the likelier (trained by cooperative A2C)",
    needs_model: true,
    searches: false,
};

/// `mapdp+ls`: the MAPDP plan as the local search's start.
pub const MAPDP_LS: PlannerInfo = PlannerInfo {
    name: "mapdp+ls",
    description: "the MAPDP fleet model's plan as the start of kc+ls's iterated local search, in place of the KC schedule",
    needs_model: true,
    searches: true,
};

/// MAPDP, in `mapdp/`.
pub const MODEL: LearnedModel = LearnedModel {
    name: FLEET.name,
    folder: FLEET.name,
    kind: Kind::Fleet(FLEET),
    planners: &[
        LearnedPlanner {
            info: &MAPDP,
            method: Method::Fleet,
        },
        LearnedPlanner {
            info: &MAPDP_LS,
            method: Method::FleetSearched,
        },
    ],
};
