//! What the page knows of the learned policy, which the planning worker loads and runs:
//! whether it is still loading, ready, or failed and why, and how the controls say so.

use crate::state::planning::FALLBACK_PLANNER;

/// What the page knows of the learned policy, as the planning worker reported it.
#[derive(Debug, Clone, PartialEq)]
pub enum PolicyState {
    Loading,
    Loaded,
    /// Why it could not be loaded, as a clause (no capital, no full stop).
    Failed(String),
}

/// [`PolicyState`] without its payload: what the controls show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolicyPhase {
    Loading,
    Loaded,
    Failed,
}

impl PolicyPhase {
    /// The value of the `data-policy` attribute that tests wait on.
    pub fn data_value(self) -> &'static str {
        match self {
            PolicyPhase::Loading => "loading",
            PolicyPhase::Loaded => "loaded",
            PolicyPhase::Failed => "failed",
        }
    }

    /// The planner select's label for `name`, with a hint where a learned planner cannot
    /// run as itself.
    pub fn planner_label(self, name: &str, learned: bool) -> String {
        match self {
            _ if !learned => name.to_string(),
            PolicyPhase::Loaded => name.to_string(),
            PolicyPhase::Loading => format!("{name} (loading…)"),
            // Short, so the select keeps its width; the paragraph under it says more.
            PolicyPhase::Failed => format!("{name} (unavailable)"),
        }
    }
}

impl PolicyState {
    pub fn phase(&self) -> PolicyPhase {
        match self {
            PolicyState::Loading => PolicyPhase::Loading,
            PolicyState::Loaded => PolicyPhase::Loaded,
            PolicyState::Failed(_) => PolicyPhase::Failed,
        }
    }

    /// Why the policy could not be loaded, once that is known.
    pub fn failure(&self) -> Option<&str> {
        match self {
            PolicyState::Failed(reason) => Some(reason),
            PolicyState::Loading | PolicyState::Loaded => None,
        }
    }
}

/// The status-line sentence for a policy that failed to load.
pub fn failure_message(reason: &str) -> String {
    format!(
        "The learned policy could not be loaded ({reason}); the learned planners are unavailable, planning with {FALLBACK_PLANNER} instead"
    )
}
