//! What describes a learned model ([`LearnedModel`]): its name and folder, its kind of
//! network (so its graph files), and its planners with the way each plans.

use sward_core::planner::PlannerInfo;

use crate::fleet_contract::FleetModel;

/// The folder under `web/assets/` (and the root of a `--policy` directory) in which every
/// model's graphs lie.
pub const ASSETS: &str = "policy";

/// A learned model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LearnedModel {
    /// Its name (`bfprl`, `mapdp`, `camp`): `sward-train --model NAME`.
    pub name: &'static str,
    /// Its graphs' folder inside [`ASSETS`] (`""`: [`ASSETS`] itself).
    pub folder: &'static str,
    /// The kind of network, which says which graphs it has and how they run.
    pub kind: Kind,
    /// The planners that run it, in the order they are listed.
    pub planners: &'static [LearnedPlanner],
}

/// The kinds of learned network, each with its contract.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A single-UAV route policy (`crate::contract`): an encoder and a decoder step.
    Route,
    /// A fleet model (`crate::fleet_contract`): an encoder, a decoder step and a levels
    /// step, every UAV deciding at once.
    Fleet(FleetModel),
}

/// A planner that runs a learned model, and how it plans with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LearnedPlanner {
    pub info: &'static PlannerInfo,
    pub method: Method,
}

/// The ways a learned planner plans with its model (`crate::decode` runs each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// A route policy plans the UAVs one after another, each over the regions still open,
    /// best of a greedy and `samples` sampled decodings.
    RouteEachUav { samples: usize },
    /// A route policy as the KC scheduler's route planner (`samples` sampled decodings
    /// besides the greedy one), then, if `searched`, the local search.
    RouteInKc { samples: usize, searched: bool },
    /// A fleet model decodes the plan alone.
    Fleet,
    /// A fleet model's plan as the start of `kc+ls`'s iterated local search.
    FleetSearched,
}

impl Kind {
    /// The graph files, in the order the runtime takes them.
    pub fn graphs(&self) -> &'static [&'static str] {
        match self {
            Kind::Route => &crate::contract::FILES,
            Kind::Fleet(_) => &crate::fleet_contract::FILES,
        }
    }
}

impl LearnedModel {
    /// Its fleet model, if it is one.
    pub fn fleet(&self) -> Option<FleetModel> {
        match self.kind {
            Kind::Fleet(m) => Some(m),
            Kind::Route => None,
        }
    }

    /// Its graph files' paths inside a models folder laid out as [`ASSETS`] (`--policy`):
    /// `encoder.onnx`, `mapdp/encoder.onnx`.
    pub fn files(&self) -> Vec<String> {
        self.kind
            .graphs()
            .iter()
            .map(|g| match self.folder {
                "" => g.to_string(),
                folder => format!("{folder}/{g}"),
            })
            .collect()
    }

    /// Its graph files' paths under `web/assets/` (the shipped models, and the site's
    /// `assets/` folder): `policy/encoder.onnx`, `policy/mapdp/encoder.onnx`.
    pub fn asset_paths(&self) -> Vec<String> {
        self.files()
            .iter()
            .map(|f| format!("{ASSETS}/{f}"))
            .collect()
    }

    /// Its folder under `web/assets/`: `policy`, `policy/mapdp`.
    pub fn asset_folder(&self) -> String {
        match self.folder {
            "" => ASSETS.to_string(),
            folder => format!("{ASSETS}/{folder}"),
        }
    }
}
