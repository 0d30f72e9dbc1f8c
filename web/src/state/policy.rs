//! What the page knows of the learned policy, which the planning worker loads and runs:
//! whether it is still loading, ready, or failed and why, and how the controls say so.

pub use sward_worker::solve::PolicyPhase;
use sward_worker::solve::FALLBACK_PLANNER;

/// What the page knows of the learned policy, as the planning worker reported it.
#[derive(Debug, Clone, PartialEq)]
pub enum PolicyState {
    Loading,
    Loaded,
    /// Why it could not be loaded, as a clause (no capital, no full stop).
    Failed(String),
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
