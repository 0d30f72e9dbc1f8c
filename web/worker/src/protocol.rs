//! The messages between the page and its planning worker, as JSON strings (one
//! `postMessage` each): the page asks for plans, the worker says where its learned policy
//! stands, how far a plan is, and what it planned. Both sides encode and decode here, so
//! they cannot drift apart.

use serde::{Deserialize, Serialize};

use crate::solve::{CampaignSolved, Proved, Solved};
use sward_core::planner::Solution;

/// What the page asks of the worker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ToWorker {
    /// Plan `instance` (a `sward-instance/1` document, fleet size included) with the
    /// `planner` chosen; the answer carries the same `id`. With `time_limit_s` a
    /// searching planner searches until then (the worker's clock), with no round limit.
    Plan {
        id: u64,
        instance: String,
        planner: String,
        #[serde(default)]
        time_limit_s: Option<f64>,
    },
    /// Plan a campaign of `instance` (fleet included) with the `planner` chosen: sorties
    /// until every eligible circle is restored, `turnaround_s` apart; `time_limit_s` is
    /// each sortie's, as for a plan.
    Campaign {
        id: u64,
        instance: String,
        planner: String,
        #[serde(default)]
        time_limit_s: Option<f64>,
        turnaround_s: f64,
    },
    /// Prove a bound on `instance` by column generation, seeded with the routes of
    /// `solution` (the plan shown), for at most `time_limit_s` on the worker's clock.
    Bound {
        id: u64,
        instance: String,
        solution: Solution,
        time_limit_s: f64,
    },
}

/// What the worker tells the page.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum FromWorker {
    /// The worker runs and takes requests (the policy may still be loading).
    Started,
    /// The learned policy is ready, after `took_ms` of fetching and building it.
    PolicyLoaded { took_ms: f64 },
    /// The learned policy could not be loaded: why, as a clause.
    PolicyFailed { reason: String },
    /// Plan `id` is `done` (0 to 1) of the way.
    Progress { id: u64, done: f64 },
    /// Plan `id` is made.
    Planned { id: u64, solved: Solved },
    /// Campaign `id` is planned.
    Campaigned { id: u64, solved: CampaignSolved },
    /// Bound `id` is proved.
    Bounded { id: u64, proved: Proved },
    /// Plan, campaign or bound `id` could not be made: why, as one line.
    Failed { id: u64, error: String },
}

/// Encodes a message for `postMessage`.
pub fn encode<T: Serialize>(message: &T) -> String {
    // The messages hold only strings, numbers and sequences: encoding cannot fail.
    serde_json::to_string(message).unwrap_or_default()
}

/// Decodes a message, or says in one line why it is not one.
pub fn decode<T: for<'de> Deserialize<'de>>(text: &str) -> Result<T, String> {
    serde_json::from_str(text).map_err(|error| format!("a garbled worker message: {error}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use sward_core::problem::IndexedStop;

    #[test]
    fn every_message_survives_the_round_trip() {
        let plan = ToWorker::Plan {
            id: 7,
            instance: "{\"format\":\"sward-instance/1\"}".to_string(),
            planner: "kc+ls".to_string(),
            time_limit_s: Some(1.5),
        };
        assert_eq!(decode::<ToWorker>(&encode(&plan)), Ok(plan));
        let bound = ToWorker::Bound {
            id: 8,
            instance: "{\"format\":\"sward-instance/1\"}".to_string(),
            solution: vec![vec![IndexedStop::new(2, 5)]],
            time_limit_s: 30.0,
        };
        assert_eq!(decode::<ToWorker>(&encode(&bound)), Ok(bound));
        let campaign = ToWorker::Campaign {
            id: 9,
            instance: "{\"format\":\"sward-instance/1\"}".to_string(),
            planner: "best".to_string(),
            time_limit_s: Some(1.0),
            turnaround_s: 600.0,
        };
        assert_eq!(decode::<ToWorker>(&encode(&campaign)), Ok(campaign));
        let replies = [
            FromWorker::Started,
            FromWorker::PolicyLoaded { took_ms: 412.5 },
            FromWorker::PolicyFailed {
                reason: "HTTP 404".to_string(),
            },
            FromWorker::Progress { id: 3, done: 0.25 },
            FromWorker::Planned {
                id: 3,
                solved: Solved {
                    planner: "kc".to_string(),
                    fell_back_from: Some("kc-bfprl".to_string()),
                    solution: vec![vec![IndexedStop::new(0, 3), IndexedStop::new(4, 1)], vec![]],
                    planning_ms: 0.1 + 0.2,
                },
            },
            FromWorker::Bounded {
                id: 4,
                proved: Proved {
                    bound: 1005.5,
                    method: "column-generation".to_string(),
                    converged: false,
                    too_large: false,
                    ms: 30000.25,
                },
            },
            FromWorker::Campaigned {
                id: 5,
                solved: CampaignSolved {
                    campaign: sward_core::campaign::Campaign {
                        format: sward_core::campaign::CAMPAIGN_FORMAT.to_string(),
                        instance: "demo".to_string(),
                        planner: "greedy".to_string(),
                        turnaround_s: 600.0,
                        sorties: Vec::new(),
                        metrics: None,
                    },
                    goal: "seed".to_string(),
                    fell_back_from: None,
                    planning_ms: 12.5,
                    fewest_sorties: 3,
                },
            },
            FromWorker::Failed {
                id: 3,
                error: "Cannot plan: no UAV".to_string(),
            },
        ];
        for reply in replies {
            assert_eq!(decode::<FromWorker>(&encode(&reply)), Ok(reply));
        }
    }

    #[test]
    fn a_garbled_message_is_an_error_not_a_panic() {
        let error = decode::<FromWorker>("{\"Planned\":").expect_err("refused");
        assert!(error.starts_with("a garbled worker message: "), "{error}");
    }
}
