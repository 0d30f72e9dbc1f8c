//! The area allocation's branch and bound against exhaustive search over every choice of
//! circles on small routes.
#![cfg(not(target_arch = "wasm32"))]

use crate::common;

use common::instance;
use proptest::prelude::*;
use sward_core::planner::allocation::{allocate, Search};
use sward_core::problem::IndexedStop;
use sward_core::Problem;

/// The best objective over every choice of circles with at least one at every stop (or
/// the empty route).
fn exhaustive(problem: &Problem, order: &[usize]) -> f64 {
    let caps: Vec<u32> = order.iter().map(|&s| problem.sites[s].circles).collect();
    let lowest = 1;
    let mut sigma = vec![lowest; order.len()];
    let mut best = 0.0f64;
    loop {
        let stops: Vec<IndexedStop> = order
            .iter()
            .zip(&sigma)
            .filter(|(_, &n)| n > 0)
            .map(|(&s, &n)| IndexedStop::new(s, n))
            .collect();
        if problem.route_feasible(&stops) {
            best = best.max(problem.route_objective(&stops));
        }
        // Next vector, odometer style.
        let mut i = 0;
        loop {
            if i == sigma.len() {
                return best;
            }
            if sigma[i] < caps[i] {
                sigma[i] += 1;
                break;
            }
            sigma[i] = lowest;
            i += 1;
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// The branch and bound finds the exhaustive optimum with a circle at every stop,
    /// proves it, and its stops are feasible; started from any feasible incumbent too.
    #[test]
    fn allocation_is_optimal_on_small_routes(
        regions in prop::collection::vec((0.0..600.0f64, 0.0..600.0f64, 0.3..0.8f64, 1u32..7), 1..6),
        energy_j in 1.0e5..1.5e6f64,
        payload_kg in 0.2..8.0f64,
    ) {
        let inst = instance(1, &regions, energy_j, payload_kg, None);
        let problem = Problem::new(&inst);
        let order: Vec<usize> = (0..inst.regions.len()).collect();
        let best = exhaustive(&problem, &order);
        let a = allocate(&problem, &order, &[], Search::EXACT);
        prop_assert!(a.is_optimal(), "{:?}", a);
        prop_assert!(problem.route_feasible(&a.stops));
        prop_assert!(a.stops.is_empty() || a.stops.len() == order.len());
        prop_assert!((a.objective - best).abs() <= 1e-9 * best.max(1.0), "b&b {} exhaustive {}", a.objective, best);
        prop_assert!(a.bound >= best - 1e-9 * best.max(1.0));
        // From a feasible incumbent (one circle a stop, when that fits) the result is the same.
        let ones: Vec<IndexedStop> = order.iter().map(|&s| IndexedStop::new(s, 1)).collect();
        if problem.route_feasible(&ones) {
            let b = allocate(&problem, &order, &ones, Search::EXACT);
            prop_assert!((b.objective - best).abs() <= 1e-9 * best.max(1.0), "from ones {} vs {}", b.objective, best);
        }
    }

    /// With a node limit the result is still feasible, never below the incumbent, and its
    /// bound is no lower than the true optimum.
    #[test]
    fn a_budgeted_search_keeps_a_valid_bound(
        regions in prop::collection::vec((0.0..600.0f64, 0.0..600.0f64, 0.3..0.8f64, 1u32..7), 1..6),
        energy_j in 1.0e5..1.5e6f64,
        payload_kg in 0.2..8.0f64,
        nodes in 1usize..6,
    ) {
        let inst = instance(1, &regions, energy_j, payload_kg, None);
        let problem = Problem::new(&inst);
        let order: Vec<usize> = (0..inst.regions.len()).collect();
        let best = exhaustive(&problem, &order);
        let a = allocate(&problem, &order, &[], Search { gap: 0.0, nodes });
        prop_assert!(problem.route_feasible(&a.stops));
        prop_assert!(a.objective <= best + 1e-9 * best.max(1.0));
        prop_assert!(a.bound >= best - 1e-9 * best.max(1.0), "bound {} below optimum {}", a.bound, best);
    }
}

/// With a generous battery and hopper every circle is allocated.
#[test]
fn everything_fits_when_nothing_binds() {
    let inst = instance(
        1,
        &[(10.0, 0.0, 0.5, 5), (20.0, 0.0, 0.6, 7)],
        1e9,
        1e3,
        None,
    );
    let problem = Problem::new(&inst);
    let a = allocate(&problem, &[0, 1], &[], Search::EXACT);
    assert_eq!(
        a.stops,
        vec![IndexedStop::new(0, 5), IndexedStop::new(1, 7)]
    );
}

/// A payload limit is met exactly by the highest-weight circles per kilogram.
#[test]
fn payload_binds_on_the_better_region() {
    // q(0.3) = 0.15 * 1.3^1.5 = 0.2223 kg, weight 1.0; q(0.8) = 0.3622 kg, weight 1.5.
    let inst = instance(
        1,
        &[(10.0, 0.0, 0.3, 10), (20.0, 0.0, 0.8, 10)],
        1e9,
        1.0,
        None,
    );
    let problem = Problem::new(&inst);
    let a = allocate(&problem, &[0, 1], &[], Search::EXACT);
    let load: f64 = a
        .stops
        .iter()
        .map(
            |&IndexedStop {
                 region: s,
                 circles: n,
             }| problem.sites[s].seed_kg * n as f64,
        )
        .sum();
    assert!(load <= 1.0);
    assert_eq!(a.objective, problem.route_objective(&a.stops));
    // Best: 2 circles of the 0.8 region (0.724 kg, 3.0) plus 1 of the 0.3 (0.946 kg, 4.0).
    assert!((a.objective - 4.0).abs() < 1e-9, "{:?}", a);
}
