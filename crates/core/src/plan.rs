//! The `sward-plan/1` file: one route of stops per UAV, and the metrics its planner computed.

use serde::{Deserialize, Serialize};

use crate::error::InputError;
use crate::metrics::Metrics;

/// The `format` tag of a plan file.
pub const PLAN_FORMAT: &str = "sward-plan/1";

/// One stop of a route: a region, the circles seeded there and where (docs/FIELD.md,
/// "Missions flown as seeded").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Stop {
    pub region: String,
    pub circles: u32,
    /// The centres `[x, y]` of the circles seeded, in flight order: as many as `circles`.
    /// A plan written before them has none; the evaluator and the exports then lay them
    /// out by the rule of [`crate::pattern`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<[f64; 2]>,
}

impl Stop {
    /// A stop with no points given (they follow the rule).
    pub fn new(region: impl Into<String>, circles: u32) -> Self {
        Stop {
            region: region.into(),
            circles,
            points: Vec::new(),
        }
    }
}

/// The ordered stops of one UAV, from the depot to the landing site.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Route {
    pub uav: usize,
    pub stops: Vec<Stop>,
    /// On a field with no-fly zones or a boundary (docs/AIRSPACE.md), each leg's inner
    /// corners `[x, y]` in flight order, from the depot to the first stop to the landing
    /// site (empty for a straight leg). For information: the evaluator recomputes them
    /// and compares the lengths.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub legs: Option<Vec<Vec<[f64; 2]>>>,
}

impl Route {
    /// A route of `stops` with no legs given.
    pub fn new(uav: usize, stops: Vec<Stop>) -> Self {
        Route {
            uav,
            stops,
            legs: None,
        }
    }
}

/// A whole plan as stored in a `sward-plan/1` file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plan {
    pub format: String,
    pub instance: String,
    pub planner: String,
    pub routes: Vec<Route>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<Metrics>,
}

impl Plan {
    /// Parses a `sward-plan/1` document (its stops are checked against an instance by
    /// [`crate::eval::evaluate`], not here).
    pub fn from_json(text: &str) -> Result<Plan, InputError> {
        let plan: Plan = crate::error::parse_json(text)?;
        if plan.format != PLAN_FORMAT {
            return Err(InputError::Format {
                expected: PLAN_FORMAT,
                found: plan.format,
            });
        }
        Ok(plan)
    }

    /// The plan as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}
