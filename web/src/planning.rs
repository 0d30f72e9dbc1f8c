//! Running a planner in the page: the fleet-size input rules, one planning run on a copy
//! of the scenario, and the file name its GeoJSON export is saved under. Pure logic, so it
//! is unit-tested natively; the clock is passed in.

use sward_core::planner::{self, PlanOptions, Solution};
use sward_core::{Instance, Plan, Problem};

use crate::format::grouped;

/// The smallest fleet the page plans for.
pub const MIN_FLEET_SIZE: usize = 1;
/// The largest fleet the page plans for.
pub const MAX_FLEET_SIZE: usize = 32;

/// One finished planning run, with everything needed to show and export it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRun {
    /// The scenario as planned: a copy of the loaded one with the chosen fleet size.
    pub instance: Instance,
    pub planner: String,
    /// One route of (region index, circles) per UAV.
    pub solution: Solution,
    pub plan: Plan,
    pub planning_ms: f64,
}

impl PlannedRun {
    /// The status-line sentence for this run, e.g. "Planned with greedy in 3.2 ms".
    pub fn summary(&self) -> String {
        format!(
            "Planned with {} in {} ms",
            self.planner,
            grouped(self.planning_ms, 1)
        )
    }

    /// The file name of this run's GeoJSON export: `<instance name>-<planner>.geojson`.
    pub fn export_file_name(&self) -> String {
        format!(
            "{}-{}.geojson",
            file_name_safe(&self.instance.name),
            file_name_safe(&self.planner)
        )
    }

    /// How many UAVs fly (have at least one stop).
    pub fn flying_uavs(&self) -> usize {
        self.solution
            .iter()
            .filter(|route| !route.is_empty())
            .count()
    }
}

/// Reads the fleet-size input: a whole number from [`MIN_FLEET_SIZE`] to [`MAX_FLEET_SIZE`].
pub fn parse_fleet_size(text: &str) -> Result<usize, String> {
    let out_of_range = || {
        format!(
            "Fleet size must be a whole number from {MIN_FLEET_SIZE} to {MAX_FLEET_SIZE}, got {:?}",
            text.trim()
        )
    };
    let size: usize = text.trim().parse().map_err(|_| out_of_range())?;
    if (MIN_FLEET_SIZE..=MAX_FLEET_SIZE).contains(&size) {
        Ok(size)
    } else {
        Err(out_of_range())
    }
}

/// Plans `scenario` with `fleet_size` UAVs and the named planner, timing the planner with
/// `now_ms` (a millisecond clock, e.g. `performance.now()`).
pub fn plan_fleet(
    scenario: &Instance,
    fleet_size: usize,
    planner_name: &str,
    now_ms: &dyn Fn() -> f64,
) -> Result<PlannedRun, String> {
    let mut instance = scenario.clone();
    instance.fleet.uavs = fleet_size;
    instance.check().map_err(|e| format!("Cannot plan: {e}"))?;
    let problem = Problem::new(&instance);
    let started_ms = now_ms();
    let solution = planner::solve(planner_name, &problem, PlanOptions::default())
        .map_err(|e| format!("Planning failed: {e}"))?;
    let planning_ms = (now_ms() - started_ms).max(0.0);
    let plan = planner::to_plan(&problem, planner_name, &solution, planning_ms);
    Ok(PlannedRun {
        instance,
        planner: planner_name.to_string(),
        solution,
        plan,
        planning_ms,
    })
}

/// Replaces every character that is awkward in a file name by `_`.
fn file_name_safe(text: &str) -> String {
    let safe: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '+') {
                c
            } else {
                '_'
            }
        })
        .collect();
    if safe.is_empty() {
        "sward".to_string()
    } else {
        safe
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEMO: &str = include_str!("../assets/demo.sward.json");

    fn demo() -> Instance {
        Instance::from_json(DEMO)
            .expect("the demo scenario loads")
            .instance
    }

    #[test]
    fn fleet_size_accepts_the_range_and_refuses_the_rest() {
        assert_eq!(parse_fleet_size("1"), Ok(1));
        assert_eq!(parse_fleet_size(" 32 "), Ok(32));
        assert!(parse_fleet_size("0").is_err());
        assert!(parse_fleet_size("33").is_err());
        assert!(parse_fleet_size("").is_err());
        assert!(parse_fleet_size("2.5").is_err());
        assert!(parse_fleet_size("-1").is_err());
    }

    #[test]
    fn planning_uses_the_chosen_fleet_size_and_the_clock() {
        let ticks = std::cell::Cell::new(10.0);
        let clock = || {
            let now = ticks.get();
            ticks.set(now + 2.5);
            now
        };
        let run = plan_fleet(&demo(), 3, "greedy", &clock).expect("plans");
        assert_eq!(run.instance.fleet.uavs, 3);
        assert_eq!(run.solution.len(), 3);
        assert_eq!(run.plan.routes.len(), 3);
        assert_eq!(run.planning_ms, 2.5);
        assert_eq!(run.summary(), "Planned with greedy in 2.5 ms");
        let slow = PlannedRun {
            planning_ms: 19_061.66,
            ..run.clone()
        };
        assert_eq!(slow.summary(), "Planned with greedy in 19,061.7 ms");
        let metrics = run.plan.metrics.as_ref().expect("metrics");
        assert_eq!(metrics.planning_ms, 2.5);
        assert!(metrics.objective > 0.0);
        assert!(sward_core::evaluate(&run.instance, &run.plan).feasible);
    }

    #[test]
    fn an_unknown_planner_is_an_error_not_a_panic() {
        let err = plan_fleet(&demo(), 2, "nonesuch", &|| 0.0).expect_err("refused");
        assert!(err.contains("unknown planner"), "{err}");
    }

    #[test]
    fn export_file_name_joins_instance_and_planner() {
        let mut run = plan_fleet(&demo(), 1, "greedy", &|| 0.0).expect("plans");
        assert_eq!(run.export_file_name(), "U4-R60-wmix-s7-greedy.geojson");
        run.instance.name = "field 7/north".to_string();
        assert_eq!(run.export_file_name(), "field_7_north-greedy.geojson");
        run.planner = "greedy+ls".to_string();
        assert_eq!(run.export_file_name(), "field_7_north-greedy+ls.geojson");
    }
}
