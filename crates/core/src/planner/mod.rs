//! Planners: each turns a [`Problem`] into one indexed route per UAV. [`Registry`] lists
//! them by name; [`context`] holds what they are given and give back.
//!
//! Layers, bottom up: `context` (solution, budget, deadline, errors), `progress`, `api`
//! (the [`Planner`] trait and its [`PlannerInfo`]); the route-level pieces (`insertion`,
//! `allocation`, `route_moves`, `polish`, `route`); the fleet-wide iterated search
//! (`local_search`); the planners (`greedy`, `kc`, `chapbilm`, `kc_ls`, `sisr`, `best`),
//! each a [`Planner`]; `registry` on top, the list of them. No module names one above it.

pub mod allocation;
pub mod api;
pub mod best;
pub mod chapbilm;
pub mod context;
pub mod greedy;
pub mod insertion;
pub mod kc;
pub mod kc_ls;
pub mod local_search;
pub(crate) mod order;
pub mod polish;
pub mod progress;
pub mod registry;
pub mod route;
pub mod route_moves;
pub mod sisr;

use crate::eval::{metrics_of, Metrics};
use crate::plan::{Plan, Route, Stop, PLAN_FORMAT};
use crate::problem::{IndexedStop, Problem};
pub use api::{Planner, PlannerInfo};
pub use context::{Budget, Deadline, PlanContext, PlanError, Solution};
pub use progress::Progress;
pub use registry::Registry;

/// Turns a solution into a `sward-plan/1` with its metrics.
pub fn to_plan(problem: &Problem, planner: &str, solution: &Solution, planning_ms: f64) -> Plan {
    let regions = &problem.instance.regions;
    let routes = solution
        .iter()
        .enumerate()
        .map(|(uav, stops)| Route {
            uav,
            legs: problem.leg_table().map(|_| {
                problem
                    .route_paths(stops)
                    .into_iter()
                    .map(|path| path.into_iter().map(|p| [p.x, p.y]).collect())
                    .collect()
            }),
            stops: stops
                .iter()
                .map(
                    |&IndexedStop {
                         region: s,
                         circles: n,
                     }| Stop {
                        region: regions[s].id.clone(),
                        circles: n,
                        points: problem
                            .stop_points(s, n)
                            .into_iter()
                            .map(|p| [p.x, p.y])
                            .collect(),
                    },
                )
                .collect(),
        })
        .collect();
    let metrics: Metrics = metrics_of(problem, solution, planning_ms);
    Plan {
        format: PLAN_FORMAT.to_string(),
        instance: problem.instance.name.clone(),
        planner: planner.to_string(),
        routes,
        metrics: Some(metrics),
    }
}
