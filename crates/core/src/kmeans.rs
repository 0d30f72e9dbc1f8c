//! K-means over region positions (nalgebra vectors), seeded k-means++ initialization and
//! Lloyd iterations: the KC scheduler's initial partition.

use nalgebra::Vector2;

use crate::rng::SeededRng;

/// Partitions `points` into `k` clusters; returns each point's cluster in `0..k`.
/// Deterministic for a seed; no cluster is left empty while there are `k` points or more.
pub fn kmeans(points: &[Vector2<f64>], k: usize, seed: u64) -> Vec<usize> {
    let n = points.len();
    if n == 0 || k == 0 {
        return vec![0; n];
    }
    let k = k.min(n);
    let mut rng = SeededRng::new(seed ^ 0x6b6d_6561_6e73);
    // k-means++: each next centre drawn with probability proportional to squared distance.
    let mut centres = vec![points[rng.index(n)]];
    let mut d2: Vec<f64> = points
        .iter()
        .map(|p| (p - centres[0]).norm_squared())
        .collect();
    while centres.len() < k {
        let total: f64 = d2.iter().sum();
        let next = if total > 0.0 {
            let mut target = rng.unit() * total;
            let mut pick = n - 1;
            for (i, &d) in d2.iter().enumerate() {
                if target < d {
                    pick = i;
                    break;
                }
                target -= d;
            }
            pick
        } else {
            rng.index(n)
        };
        centres.push(points[next]);
        for (i, p) in points.iter().enumerate() {
            d2[i] = d2[i].min((p - points[next]).norm_squared());
        }
    }
    let mut assign = vec![usize::MAX; n];
    for _ in 0..100 {
        let mut changed = false;
        for (i, p) in points.iter().enumerate() {
            let best = (0..k)
                .min_by(|&a, &b| {
                    (p - centres[a])
                        .norm_squared()
                        .total_cmp(&(p - centres[b]).norm_squared())
                })
                .unwrap_or(0);
            if assign[i] != best {
                assign[i] = best;
                changed = true;
            }
        }
        let mut sums = vec![Vector2::zeros(); k];
        let mut counts = vec![0usize; k];
        for (i, &c) in assign.iter().enumerate() {
            sums[c] += points[i];
            counts[c] += 1;
        }
        for c in 0..k {
            if counts[c] > 0 {
                centres[c] = sums[c] / counts[c] as f64;
            } else {
                // An empty cluster takes the point farthest from its own centre.
                let far = (0..n)
                    .max_by(|&a, &b| {
                        (points[a] - centres[assign[a]])
                            .norm_squared()
                            .total_cmp(&(points[b] - centres[assign[b]]).norm_squared())
                    })
                    .unwrap_or(0);
                centres[c] = points[far];
                assign[far] = c;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    assign
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_blobs_split_apart() {
        let mut pts = Vec::new();
        for i in 0..10 {
            pts.push(Vector2::new(i as f64 * 0.1, 0.0));
            pts.push(Vector2::new(100.0 + i as f64 * 0.1, 50.0));
        }
        let a = kmeans(&pts, 2, 1);
        for i in 0..10 {
            assert_eq!(a[2 * i], a[0]);
            assert_eq!(a[2 * i + 1], a[1]);
        }
        assert_ne!(a[0], a[1]);
    }

    #[test]
    fn every_cluster_is_used() {
        let pts: Vec<_> = (0..7)
            .map(|i| Vector2::new(i as f64, (i * i) as f64))
            .collect();
        let a = kmeans(&pts, 7, 3);
        let mut seen = a.clone();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), 7);
    }
}
