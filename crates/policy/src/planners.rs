//! The learned planners as the registry describes them ([`PlannerInfo`]): what a page or a
//! command line can list and check without the runtime (so without tract), e.g. the web
//! page, whose worker runs them. Their implementations are in `decode` (with the
//! `runtime` feature), registered by `decode::registry`.

use sward_core::planner::{PlannerInfo, Registry};

/// `bfprl`: the policy plans the fleet one UAV after another.
pub const BFPRL: PlannerInfo = PlannerInfo {
    name: "bfprl",
    description: "the learned policy alone: each UAV in turn plans over the regions still open (best of greedy and sampled decodings)",
    needs_model: true,
    searches: false,
};

/// `kc-bfprl`: the policy as KC's route planner, then local search.
pub const KC_BFPRL: PlannerInfo = PlannerInfo {
    name: "kc-bfprl",
    description:
        "the learned policy as the route planner inside the KC scheduler, then local search",
    needs_model: true,
    searches: true,
};

/// `kc-bfprl-raw`: the policy inside KC, without the local search.
pub const KC_BFPRL_RAW: PlannerInfo = PlannerInfo {
    name: "kc-bfprl-raw",
    description:
        "the learned policy inside the KC scheduler, without local search (to compare with kc)",
    needs_model: true,
    searches: false,
};

/// `mapdp`: MAPDP's fleet model, every UAV deciding at once.
pub const MAPDP: PlannerInfo = PlannerInfo {
    name: "mapdp",
    description: "the MAPDP baseline: a fleet model of paired embeddings and a pooled communication embedding, all UAVs deciding at once, conflicts to the likelier (trained by cooperative A2C)",
    needs_model: true,
    searches: false,
};

/// `camp`: CAMP's fleet model, every UAV deciding at once.
pub const CAMP: PlannerInfo = PlannerInfo {
    name: "camp",
    description: "the CAMP baseline: a fleet model of agent and node tokens with attention between UAVs at every step, all deciding at once, best of eight symmetric decodings (trained by REINFORCE with a symmetric baseline)",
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

/// The learned planners, in the order they are listed after the core's.
pub const LEARNED: [&PlannerInfo; 6] = [&BFPRL, &KC_BFPRL_RAW, &KC_BFPRL, &MAPDP, &CAMP, &MAPDP_LS];

/// The fleet model each fleet-level planner needs (the others need the BFPRL policy, or
/// no model).
pub fn fleet_model_of(name: &str) -> Option<crate::fleet_contract::FleetModel> {
    use crate::fleet_contract::{CAMP as CAMP_MODEL, MAPDP as MAPDP_MODEL};
    [
        (MAPDP.name, MAPDP_MODEL),
        (CAMP.name, CAMP_MODEL),
        (MAPDP_LS.name, MAPDP_MODEL),
    ]
    .into_iter()
    .find(|(n, _)| *n == name)
    .map(|(_, m)| m)
}

/// Every planner a program can offer, the core's then the learned ones, whether or not
/// this build can run the learned ones.
pub fn catalog() -> Vec<&'static PlannerInfo> {
    Registry::core().infos().chain(LEARNED).collect()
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
