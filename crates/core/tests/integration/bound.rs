//! The proven upper bound against an exact solver (every partition of the regions between
//! two UAVs, every visiting order, the exact area allocation), and against every planner.
#![cfg(not(target_arch = "wasm32"))]

use crate::common;

use common::instance;
use proptest::prelude::*;
use sward_core::bound::upper_bound;
use sward_core::planner::allocation::{allocate, Search};
use sward_core::{Point, Problem};

/// The best objective of one UAV over the regions of `mask`: every order of every subset
/// (the orders of `mask` itself with a circle at every stop, and the subsets by recursion).
fn best_route(problem: &Problem, sites: &[usize], mask: u32, memo: &mut [Option<f64>]) -> f64 {
    if let Some(v) = memo[mask as usize] {
        return v;
    }
    let mut best = 0.0f64;
    for k in 0..sites.len() {
        if mask & (1 << k) != 0 {
            best = best.max(best_route(problem, sites, mask & !(1 << k), memo));
        }
    }
    let mut items: Vec<usize> = (0..sites.len())
        .filter(|&k| mask & (1 << k) != 0)
        .map(|k| sites[k])
        .collect();
    // Heap's algorithm over the permutations of `items`.
    let n = items.len();
    let mut c = vec![0usize; n];
    best = best.max(allocate(problem, &items, &[], Search::EXACT).objective);
    let mut i = 0;
    while i < n {
        if c[i] < i {
            if i % 2 == 0 {
                items.swap(0, i);
            } else {
                items.swap(c[i], i);
            }
            best = best.max(allocate(problem, &items, &[], Search::EXACT).objective);
            c[i] += 1;
            i = 0;
        } else {
            c[i] = 0;
            i += 1;
        }
    }
    memo[mask as usize] = Some(best);
    best
}

/// The exact optimum for one or two UAVs.
fn exact(problem: &Problem) -> f64 {
    let sites: Vec<usize> = (0..problem.sites.len()).collect();
    let full = (1u32 << sites.len()) - 1;
    let mut memo = vec![None; 1 << sites.len()];
    match problem.uavs {
        1 => best_route(problem, &sites, full, &mut memo),
        2 => (0..=full)
            .map(|s| {
                best_route(problem, &sites, s, &mut memo)
                    + best_route(problem, &sites, full & !s, &mut memo)
            })
            .fold(0.0, f64::max),
        m => panic!("the exact solver handles 1 or 2 UAVs, not {m}"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The bound is never below the exact optimum (up to 5 regions, 1 or 2 UAVs).
    #[test]
    fn bound_is_at_least_the_exact_optimum(
        uavs in 1usize..3,
        regions in prop::collection::vec((0.0..500.0f64, 0.0..500.0f64, 0.0..1.0f64, 1u32..4), 1..6),
        energy_j in 5.0e4..8.0e5f64,
        payload_kg in 0.2..4.0f64,
        landing in prop::option::of((0.0..500.0f64, 0.0..500.0f64)),
    ) {
        let inst = instance(uavs, &regions, energy_j, payload_kg, landing.map(|(x, y)| Point::new(x, y)));
        let problem = Problem::new(&inst);
        let b = upper_bound(&problem).bound;
        let opt = exact(&problem);
        prop_assert!(b >= opt * (1.0 - 1e-9), "bound {} below the optimum {}", b, opt);
    }
}

/// Eight regions and two UAVs, the largest case the issue names: bound >= optimum, and the
/// gap is reported so that a bound grown slack shows.
#[test]
fn bound_holds_on_eight_regions_and_two_uavs() {
    let regions = [
        (120.0, 40.0, 0.55, 2),
        (300.0, 410.0, 0.71, 3),
        (60.0, 250.0, 0.32, 2),
        (410.0, 90.0, 0.78, 1),
        (220.0, 220.0, 0.45, 3),
        (35.0, 80.0, 0.6, 2),
        (480.0, 470.0, 0.5, 2),
        (150.0, 330.0, 0.9, 3),
    ];
    let inst = instance(2, &regions, 4.0e5, 2.0, None);
    let problem = Problem::new(&inst);
    let b = upper_bound(&problem).bound;
    let opt = exact(&problem);
    assert!(opt > 0.0);
    assert!(b >= opt * (1.0 - 1e-9), "bound {b} below the optimum {opt}");
    eprintln!(
        "8 regions, 2 UAVs: optimum {opt:.4}, bound {b:.4}, gap {:.1} %",
        100.0 * (b - opt) / b
    );
}
