//! What a planner is: the [`Planner`] trait and its [`PlannerInfo`]. It sits below both
//! the planners, which implement it, and the [`Registry`](super::Registry), which lists
//! them, so neither names the other both ways.

use super::context::{PlanContext, PlanError, Solution};
use crate::problem::Problem;

/// What a planner is, known without running it (a page lists planners it cannot run
/// itself).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PlannerInfo {
    /// The name of `sward solve --planner`, of the plan's `planner` field and of the
    /// page's menu.
    pub name: &'static str,
    /// One line for `sward planners` and the page.
    pub description: &'static str,
    /// Whether it needs a learned model ([`PlanContext::model`]).
    pub needs_model: bool,
    /// Whether it searches: its result improves with the [`Budget`](super::Budget) or
    /// the time given.
    pub searches: bool,
}

/// A multi-UAV planner.
pub trait Planner {
    /// Its name, line and needs.
    fn info(&self) -> &'static PlannerInfo;

    /// One feasible route per UAV for `problem`, within `ctx`'s budget and deadline,
    /// reporting to `ctx.progress` (the last report of a run is 1; an error reports
    /// nothing more). Progress and an absent deadline change nothing in the plan.
    fn solve(&self, problem: &Problem, ctx: &PlanContext<'_>) -> Result<Solution, PlanError>;
}
