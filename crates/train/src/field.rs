//! The paper's training-curve scenario (its figures of restored area against training
//! epochs, in U4-R60): at each validation the policy plans, as the KC scheduler's route
//! planner with greedy decoding, a few fixed U4-R60 instances, scored by the circles
//! restored; the heuristics' figures on the same instances are the reference lines.

use sward_core::eval::metrics_of;
use sward_core::planner::kc::{self, KcParams};
use sward_core::planner::{PlanContext, PlanError, Progress, Registry};
use sward_core::scenario::Scenario;
use sward_core::{Instance, Problem};
use sward_policy::decode::PolicyRoute;
use sward_policy::runtime::Policy;

use crate::export::policy::{decoder_bytes, encoder_bytes, Weights};

/// U4-R60 instances of the curve (seeds 1..=this, circles drawn per region).
pub const FIELD_INSTANCES: u64 = 4;
/// The scenario of the paper's curves.
pub const FIELD_SCENARIO: Scenario = Scenario {
    uavs: 4,
    regions: 60,
};
/// Heuristics drawn as reference lines beside the learned curve.
const REFERENCES: [&str; 2] = ["kc", "kc+ls"];

/// The fixed U4-R60 instances and the heuristics' mean restored circles on them.
#[derive(Debug, Clone)]
pub struct FieldCheck {
    instances: Vec<Instance>,
    /// (planner, mean restored circles) of the heuristics.
    pub references: Vec<(&'static str, f64)>,
}

impl FieldCheck {
    /// The instances of seeds `1..=count`, with the heuristics run on them once.
    pub fn new(count: u64) -> Self {
        let instances: Vec<Instance> = (1..=count)
            .map(|seed| FIELD_SCENARIO.generate(None, seed))
            .collect();
        let references = REFERENCES
            .iter()
            .map(|&name| {
                let circles = mean_circles(&instances, |problem, seed| {
                    Registry::core().solve(name, problem, &PlanContext::seeded(seed))
                })?;
                Ok((name, circles))
            })
            .collect::<Result<_, PlanError>>()
            .expect("the reference planners are the core's, which run no model and cannot fail");
        FieldCheck {
            instances,
            references,
        }
    }

    /// Mean restored circles with the policy of `weights` as KC's route planner (greedy
    /// decoding, each route finished as the greedy route planner's is), run through the
    /// exported ONNX files as the planners run it.
    pub fn restored(&self, weights: &Weights) -> Result<f64, String> {
        let policy = Policy::from_onnx(&encoder_bytes(weights)?, &decoder_bytes(weights)?)
            .map_err(|e| e.to_string())?;
        let route = PolicyRoute::new(&policy, 0);
        mean_circles(&self.instances, |problem, seed| {
            kc::plan(problem, &route, &KcParams::default(), seed, Progress::NONE)
        })
        .map_err(|e| e.to_string())
    }
}

fn mean_circles(
    instances: &[Instance],
    plan: impl Fn(&Problem, u64) -> Result<sward_core::planner::Solution, PlanError>,
) -> Result<f64, PlanError> {
    let mut total = 0u64;
    for (instance, seed) in instances.iter().zip(1u64..) {
        let problem = Problem::new(instance);
        total += metrics_of(&problem, &plan(&problem, seed)?, 0.0).circles;
    }
    Ok(total as f64 / instances.len().max(1) as f64)
}
