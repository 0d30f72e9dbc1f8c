//! Training data: batches of single-UAV sub-instances of one size (so no padding), drawn
//! from the paper's generator by `sward_core::env::generator`, the fixed validation set,
//! and the heuristic teacher whose routes the imitation warm start copies.

use sward_core::env::generator::{sub_instance_of_size, MAX_REGIONS, MIN_REGIONS};
use sward_core::planner::kc_ls::KcLs;
use sward_core::planner::{Budget, PlanContext, Planner};
use sward_core::problem::IndexedStop;
use sward_core::rng::SeededRng;
use sward_core::{Instance, Problem};

/// Seeds of validation instances start here, far from the training seeds.
const VALIDATION_SEEDS: u64 = 1 << 40;
/// Region counts of the validation set's groups.
pub const VALIDATION_SIZES: [usize; 8] = [10, 16, 22, 28, 34, 40, 46, 50];

/// A batch of instances with the same number of regions.
#[derive(Debug, Clone)]
pub struct Batch {
    pub instances: Vec<Instance>,
    pub regions: usize,
}

/// The `index`-th training batch of `size` instances for a run seeded `seed`: a region
/// count uniform in 10..=50, and that many regions per instance.
pub fn training_batch(seed: u64, index: u64, size: usize) -> Batch {
    let mut rng = SeededRng::new(seed ^ index.wrapping_mul(0x9e37_79b9_7f4a_7c15));
    let regions = MIN_REGIONS + rng.index(MAX_REGIONS - MIN_REGIONS + 1);
    let instances = (0..size)
        .map(|_| sub_instance_of_size(rng.next_u64() >> 1, regions))
        .collect();
    Batch { instances, regions }
}

/// The validation set: `per_size` instances for each of [`VALIDATION_SIZES`], one batch
/// per size (32 each gives the paper's 256).
pub fn validation_set(per_size: usize) -> Vec<Batch> {
    VALIDATION_SIZES
        .iter()
        .enumerate()
        .map(|(g, &regions)| Batch {
            instances: (0..per_size)
                .map(|i| sub_instance_of_size(VALIDATION_SEEDS + (g * 1000 + i) as u64, regions))
                .collect(),
            regions,
        })
        .collect()
}

/// The total weight of circles on offer, `sum w_i c_i`: returns are divided by it so that
/// they lie in `[0, 1]` whatever the instance's size.
pub fn weight_on_offer(problem: &Problem) -> f64 {
    problem
        .sites
        .iter()
        .filter(|s| s.eligible)
        .map(|s| s.weight * s.circles as f64)
        .sum::<f64>()
        .max(1e-9)
}

/// Local-search rounds of the teacher: a short search, strong enough to beat the greedy
/// route planner clearly and cheap enough to label tens of thousands of instances.
pub const TEACHER_ITERATIONS: u32 = 40;

/// The teacher's route for a one-UAV instance: `kc+ls` with a short search.
pub fn teacher_route(problem: &Problem, seed: u64) -> Vec<IndexedStop> {
    let options = PlanContext {
        budget: Budget {
            iterations: TEACHER_ITERATIONS,
            restarts: 1,
        },
        ..PlanContext::seeded(seed)
    };
    KcLs.solve(problem, &options)
        .expect("kc+ls runs no model, so it cannot fail")
        .into_iter()
        .next()
        .unwrap_or_default()
}
