//! The BFPRL policy (`crate::contract`): a single-UAV route policy, and its planners
//! `bfprl` (the policy alone, UAV after UAV), `kc-bfprl-raw` (inside the KC scheduler)
//! and `kc-bfprl` (inside KC, then local search).

use sward_core::planner::PlannerInfo;

use super::spec::{Kind, LearnedModel, LearnedPlanner, Method};

/// Sampled episodes per route besides the greedy one, when the policy plans the fleet on
/// its own (`bfprl`).
pub const DEFAULT_SAMPLES: usize = 7;
/// Sampled episodes per route inside KC, which replans each UAV several times while it
/// reallocates regions: fewer samples keep `kc-bfprl` within its time target (the
/// measured trade: docs/TRAINING.md, "Samples inside KC").
pub const KC_SAMPLES: usize = 1;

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

/// The BFPRL policy, at the top of the models folder.
pub const MODEL: LearnedModel = LearnedModel {
    name: "bfprl",
    folder: "",
    kind: Kind::Route,
    planners: &[
        LearnedPlanner {
            info: &BFPRL,
            method: Method::RouteEachUav {
                samples: DEFAULT_SAMPLES,
            },
        },
        LearnedPlanner {
            info: &KC_BFPRL_RAW,
            method: Method::RouteInKc {
                samples: KC_SAMPLES,
                searched: false,
            },
        },
        LearnedPlanner {
            info: &KC_BFPRL,
            method: Method::RouteInKc {
                samples: KC_SAMPLES,
                searched: true,
            },
        },
    ],
};
