//! Folding a campaign's last sortie into the sorties before it. Planned one at a time,
//! each sortie fills its hoppers from what is left, and the last often flies a remnant
//! that the earlier sorties' hoppers and batteries would have held between them: served
//! there, the campaign takes one sortie fewer (the fewest sorties rank first).

use crate::eval::index_plan;
use crate::model::Instance;
use crate::plan::Plan;
use crate::planner::insertion::{most_circles, most_circles_at};
use crate::planner::Solution;
use crate::problem::{IndexedStop, Problem};

/// The sorties of a campaign of `instance` (each a plan of what the sorties before it
/// left, by region id), indexed on `instance` itself, with the last sortie's circles
/// served by the sorties before it wherever they all fit, and again while a last sortie
/// folds. `None` where the last sortie does not fold (or a sortie cannot be indexed).
///
/// A circle is served first where an earlier sortie already stops at its region (more
/// circles there cost only their load and task), then at a region inserted where it
/// costs the least energy, in a sortie that does not visit it yet. Every route keeps its
/// battery and hopper, and no region gets more circles than it has, so each folded
/// sortie is a feasible plan of what the sorties before it leave.
pub(super) fn fold_sorties(instance: &Instance, sorties: &[Plan]) -> Option<Vec<Solution>> {
    let problem = Problem::new(instance);
    let mut indexed = Vec::with_capacity(sorties.len());
    for sortie in sorties {
        let (routes, violations) = index_plan(instance, sortie);
        if !violations.is_empty() {
            return None;
        }
        indexed.push(routes);
    }
    let mut folded = false;
    while indexed.len() > 1 {
        let Some(shorter) = fold_last(&problem, &indexed) else {
            break;
        };
        indexed = shorter;
        folded = true;
    }
    folded.then_some(indexed)
}

/// `sorties` without the last, which the others now serve; `None` where they cannot.
fn fold_last(problem: &Problem, sorties: &[Solution]) -> Option<Vec<Solution>> {
    let (last, earlier) = sorties.split_last()?;
    let mut earlier = earlier.to_vec();
    let mut demands: Vec<IndexedStop> = last.iter().flatten().copied().collect();
    // The largest loads first, while the routes have the most room; remnants fill gaps.
    demands.sort_by(|a, b| {
        let load = |&IndexedStop {
                        region: site,
                        circles: n,
                    }: &IndexedStop| problem.sites[site].seed_kg * f64::from(n);
        load(b).total_cmp(&load(a)).then(a.region.cmp(&b.region))
    });
    for IndexedStop {
        region: site,
        circles,
    } in demands
    {
        if !serve(problem, &mut earlier, site, circles) {
            return None;
        }
    }
    Some(earlier)
}

/// Serves `circles` of `site` in `sorties`: more circles at their stops there, then new
/// stops where they cost the least energy. Whether all of them are served (on `false`,
/// `sorties` holds what was served; the caller drops it).
fn serve(problem: &Problem, sorties: &mut [Solution], site: usize, mut circles: u32) -> bool {
    for route in sorties.iter_mut().flatten() {
        if circles == 0 {
            break;
        }
        if let Some(k) = route
            .iter()
            .position(|&IndexedStop { region: s, .. }| s == site)
        {
            // The stop's own circles fit already: the answer is at least those.
            let before = route[k].circles;
            let most = most_circles_at(problem, route, k, before + circles).map_or(before, |m| m.0);
            route[k].circles = most;
            circles -= most - before;
        }
    }
    let mut scratch = Vec::new();
    while circles > 0 {
        // The insertion that serves the most circles, the least energy added among those.
        let mut best: Option<(u32, f64, usize, usize, usize)> = None;
        for (j, sortie) in sorties.iter().enumerate() {
            if sortie
                .iter()
                .flatten()
                .any(|&IndexedStop { region: s, .. }| s == site)
            {
                continue;
            }
            for (u, route) in sortie.iter().enumerate() {
                let base_j = problem.route_cost(route).energy_j;
                for p in 0..=route.len() {
                    if let Some((fits, energy_j)) =
                        most_circles(problem, route, p, site, circles, &mut scratch)
                    {
                        let added_j = energy_j - base_j;
                        let better =
                            best.is_none_or(|(n, e, ..)| fits > n || (fits == n && added_j < e));
                        if better {
                            best = Some((fits, added_j, j, u, p));
                        }
                    }
                }
            }
        }
        let Some((fits, _, j, u, p)) = best else {
            return false;
        };
        sorties[j][u].insert(p, IndexedStop::new(site, fits));
        circles -= fits;
    }
    true
}
