//! The metrics of a plan (docs/FORMATS.md's `metrics`): what the evaluator computes and a plan
//! file carries. Their own module, below both `eval` and `plan`, so a plan names them
//! without naming the evaluator, which names plans.

use serde::{Deserialize, Serialize};

/// Per-UAV metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UavMetrics {
    pub energy_j: f64,
    pub energy_left_j: f64,
    pub payload_kg: f64,
    pub mission_s: f64,
    #[serde(default)]
    pub length_m: f64,
    #[serde(default)]
    pub circles: u64,
    #[serde(default)]
    pub objective: f64,
    #[serde(default)]
    pub stops: usize,
}

/// The metrics of a plan (docs/FORMATS.md's `metrics`, plus a few more fields).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    pub objective: f64,
    pub circles: u64,
    #[serde(default)]
    pub area_m2: f64,
    pub length_m: f64,
    pub energy_efficiency: f64,
    #[serde(default)]
    pub task_energy_j: f64,
    #[serde(default)]
    pub total_energy_j: f64,
    #[serde(default)]
    pub regions_served: usize,
    #[serde(default)]
    pub circles_on_offer: u64,
    /// Wall time of planning, filled by whoever ran the planner (the core reads no clock).
    pub planning_ms: f64,
    pub uavs: Vec<UavMetrics>,
}

impl Metrics {
    /// The first metric that is not a finite number, by name: docs/FORMATS.md's numbers are
    /// never NaN or infinite, so a writer refuses such metrics rather than write `null`.
    pub fn non_finite(&self) -> Option<&'static str> {
        let fields = [
            ("objective", self.objective),
            ("area_m2", self.area_m2),
            ("length_m", self.length_m),
            ("energy_efficiency", self.energy_efficiency),
            ("task_energy_j", self.task_energy_j),
            ("total_energy_j", self.total_energy_j),
            ("planning_ms", self.planning_ms),
        ];
        fields
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .map(|(name, _)| name)
    }

    /// The seed the plan sows, kg: every UAV's take-off load.
    pub fn seed_kg(&self) -> f64 {
        self.uavs.iter().map(|u| u.payload_kg).sum()
    }

    /// The longest UAV mission, seconds: how long the plan takes to fly.
    pub fn longest_mission_s(&self) -> f64 {
        self.uavs.iter().map(|u| u.mission_s).fold(0.0, f64::max)
    }
}
