//! Training instances for the single-UAV policy, apart from the dynamics: sub-instances
//! shaped like the KC scheduler's partitions (10 to 50 regions, varied battery and hopper),
//! cut from the paper's generator.

use nalgebra::Vector2;

use crate::kmeans::kmeans;
use crate::model::Instance;
use crate::rng::SeededRng;
use crate::scenario::{Scenario, PAPER_REGIONS, PAPER_UAVS, WORKLOADS};

/// Fewest regions of a training sub-instance.
pub const MIN_REGIONS: usize = 10;
/// Most regions of a training sub-instance.
pub const MAX_REGIONS: usize = 50;

/// A one-UAV instance holding only the regions of one KC-like cluster.
///
/// Draw: a paper scenario (fleet, scale, workload level or mixed, seed); its K-means
/// partition into one cluster per UAV; one cluster, grown or trimmed to 10..=50 regions
/// by distance to its centre; the scenario's battery and hopper each scaled by a factor
/// uniform in `[0.7, 1.3]`, so the policy sees binding energy, binding payload and both.
pub fn sub_instance(seed: u64) -> Instance {
    cut(seed, None)
}

/// [`sub_instance`] with exactly `regions` regions (clamped to what the scenario holds),
/// so that a training batch of one size needs no padding.
pub fn sub_instance_of_size(seed: u64, regions: usize) -> Instance {
    cut(seed, Some(regions))
}

fn cut(seed: u64, size: Option<usize>) -> Instance {
    let mut rng = SeededRng::new(seed ^ 0x7a11_5e5e_0000_0001);
    let uavs = PAPER_UAVS[rng.index(PAPER_UAVS.len())];
    let regions = PAPER_REGIONS[rng.index(PAPER_REGIONS.len())];
    let workload = match rng.index(WORKLOADS.len() + 1) {
        k if k < WORKLOADS.len() => Some(WORKLOADS[k]),
        _ => None,
    };
    let mut instance = Scenario { uavs, regions }.generate(workload, rng.next_u64());
    let points: Vec<Vector2<f64>> = instance
        .regions
        .iter()
        .map(|r| Vector2::new(r.x, r.y))
        .collect();
    let clusters = kmeans(&points, uavs, rng.next_u64());
    let pick = rng.index(uavs);
    let members: Vec<usize> = (0..points.len()).filter(|&i| clusters[i] == pick).collect();
    let centre = members
        .iter()
        .fold(Vector2::zeros(), |acc, &i| acc + points[i])
        / members.len().max(1) as f64;
    let target = size
        .unwrap_or_else(|| members.len().clamp(MIN_REGIONS, MAX_REGIONS))
        .min(points.len());
    let mut by_distance: Vec<usize> = (0..points.len()).collect();
    by_distance.sort_by(|&a, &b| {
        (points[a] - centre)
            .norm_squared()
            .total_cmp(&(points[b] - centre).norm_squared())
    });
    let mut keep: Vec<usize> = by_distance.into_iter().take(target).collect();
    keep.sort_unstable();
    instance.regions = keep
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            let mut r = instance.regions[i].clone();
            r.id = format!("r{}", k + 1);
            r
        })
        .collect();
    instance.fleet.uavs = 1;
    instance.fleet.energy_j = (instance.fleet.energy_j * rng.uniform(0.7, 1.3) / 1e3).round() * 1e3;
    instance.fleet.payload_kg =
        (instance.fleet.payload_kg * rng.uniform(0.7, 1.3) * 10.0).round() / 10.0;
    instance.name = format!("train-{seed}");
    instance
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sub_instances_are_sized_and_valid() {
        for seed in 0..20 {
            let inst = sub_instance(seed);
            assert!(
                (MIN_REGIONS..=MAX_REGIONS).contains(&inst.regions.len()),
                "{}",
                inst.regions.len()
            );
            assert_eq!(inst.fleet.uavs, 1);
            assert!(inst.check().is_ok());
        }
        assert_eq!(sub_instance(3), sub_instance(3));
        for size in [MIN_REGIONS, 27, MAX_REGIONS] {
            assert_eq!(sub_instance_of_size(5, size).regions.len(), size);
        }
    }
}
