//! Progress reports of every registered planner: within [0, 1], never going back, the last
//! one 1, and the plan the same as without progress.

use std::cell::RefCell;

use sward_core::planner::{Budget, PlanContext, Progress, Registry};
use sward_core::{Instance, Problem, Scenario};

/// A small generated instance, and the same with a battery too small to fly anywhere.
fn instances() -> Vec<Instance> {
    let inst = Scenario {
        uavs: 3,
        regions: 24,
    }
    .generate(Some(15), 5);
    let mut flat = inst.clone();
    flat.fleet.energy_j = 10.0;
    vec![inst, flat]
}

/// The default options, several short restarts, and a search with no iterations.
fn options() -> [PlanContext<'static>; 3] {
    [
        PlanContext::default(),
        PlanContext {
            budget: Budget {
                iterations: 20,
                restarts: 3,
            },
            ..PlanContext::seeded(9)
        },
        PlanContext {
            budget: Budget {
                iterations: 0,
                restarts: 1,
            },
            ..PlanContext::seeded(2)
        },
    ]
}

#[test]
fn every_planner_reports_monotone_progress_to_1_without_changing_its_plan() {
    for inst in instances() {
        let problem = Problem::new(&inst);
        for planner in Registry::core().iter() {
            let name = planner.info().name;
            for options in options() {
                let seen = RefCell::new(Vec::new());
                let sink = |p: f64| seen.borrow_mut().push(p);
                let with = planner
                    .solve(&problem, &options.with_progress(Progress::new(&sink)))
                    .expect("a core planner never fails");
                let without = planner.solve(&problem, &options).expect("never fails");
                let seen = seen.into_inner();
                let what = format!("{name}, {options:?}, energy {}", inst.fleet.energy_j);
                assert_eq!(with, without, "{what}: progress changed the plan");
                assert!(
                    seen.iter().all(|p| (0.0..=1.0).contains(p)),
                    "{what}: {seen:?}"
                );
                assert!(
                    seen.windows(2).all(|w| w[0] <= w[1]),
                    "{what}: went back: {seen:?}"
                );
                assert_eq!(seen.last(), Some(&1.0), "{what}: {seen:?}");
                // The search reports once per iteration of every restart (it stops early
                // when nothing is served).
                if planner.info().searches && with.iter().any(|r| !r.is_empty()) {
                    let iterations = (options.budget.iterations * options.budget.restarts) as usize;
                    assert!(seen.len() > iterations, "{what}: {} reports", seen.len());
                }
            }
        }
    }
}

#[test]
fn an_unknown_planner_reports_nothing() {
    let inst = &instances()[0];
    let problem = Problem::new(inst);
    let seen = RefCell::new(Vec::new());
    let sink = |p: f64| seen.borrow_mut().push(p);
    let r = Registry::core().solve(
        "nope",
        &problem,
        &PlanContext::default().with_progress(Progress::new(&sink)),
    );
    assert!(r.is_err());
    assert!(seen.into_inner().is_empty());
}
