//! Campaigns (FIELD.md, `sward-campaign/1`): a field that one sortie of the fleet cannot
//! restore is flown in several. Each sortie is a RAMP plan on the instance whose regions
//! keep only the circles that earlier sorties left unrestored; between two sorties every
//! UAV is back, its battery swapped and its hopper refilled, in `turnaround_s`. Planning
//! a campaign runs a planner sortie after sortie (the caller passes it in, with its own
//! clock); checking one replays the sorties against their reduced instances.

use serde::{Deserialize, Serialize};

use crate::error::{parse_json, InputError};
use crate::eval::{evaluate, index_plan, Evaluation};
use crate::model::Instance;
use crate::plan::Plan;

/// The `format` tag of a campaign file.
pub const CAMPAIGN_FORMAT: &str = "sward-campaign/1";
/// The time between two sorties that FIELD.md takes by default, seconds.
pub const DEFAULT_TURNAROUND_S: f64 = 600.0;
/// The most sorties a campaign is planned for by default.
pub const DEFAULT_MAX_SORTIES: usize = 20;

/// A campaign's totals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignMetrics {
    pub sorties: usize,
    pub objective: f64,
    pub circles: u64,
    /// The circles of the instance's eligible regions: what a complete campaign restores.
    pub eligible_circles: u64,
    /// The longest mission of each sortie, summed, with the turnarounds between them.
    pub makespan_s: f64,
}

/// A `sward-campaign/1` document.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Campaign {
    pub format: String,
    pub instance: String,
    pub planner: String,
    pub turnaround_s: f64,
    pub sorties: Vec<Plan>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<CampaignMetrics>,
}

/// Whether `text` is a campaign file (by its `format`), for readers that take plans and
/// campaigns alike (`sward eval`, `sward export`).
pub fn is_campaign(text: &str) -> bool {
    /// Only the tag: the rest of the document is read by whichever reader it names.
    #[derive(Deserialize)]
    struct Tag {
        format: Option<String>,
    }
    parse_json::<Tag>(text)
        .ok()
        .and_then(|tag| tag.format)
        .is_some_and(|f| f.starts_with("sward-campaign/"))
}

impl Campaign {
    /// Parses a campaign file (its sorties are checked by [`evaluate_campaign`]).
    pub fn from_json(text: &str) -> Result<Campaign, InputError> {
        let campaign: Campaign = parse_json(text)?;
        if campaign.format != CAMPAIGN_FORMAT {
            return Err(InputError::Format {
                expected: CAMPAIGN_FORMAT,
                found: format!("{:?}", campaign.format),
            });
        }
        if !(campaign.turnaround_s.is_finite() && campaign.turnaround_s >= 0.0) {
            return Err(InputError::Other(format!(
                "turnaround_s {} is not a time of 0 s or more",
                campaign.turnaround_s
            )));
        }
        Ok(campaign)
    }

    pub fn to_json(&self) -> String {
        // Plans and metrics hold finite numbers and strings only.
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// Adds to `restored` (circles by region index) what `plan` restores; stops of unknown
/// regions count nothing (the evaluator reports them). Returns the circles it added.
fn add_restored(restored: &mut [u32], instance: &Instance, plan: &Plan) -> u64 {
    let (routes, _) = index_plan(instance, plan);
    let mut added = 0;
    for &(site, circles) in routes.iter().flatten() {
        restored[site] = restored[site].saturating_add(circles);
        added += u64::from(circles);
    }
    added
}

/// `instance` with `restored[i]` circles taken from region `i` (region ids kept); the
/// regions with none left are dropped.
pub fn remaining(instance: &Instance, restored: &[u32]) -> Instance {
    let mut left = instance.clone();
    left.regions = instance
        .regions
        .iter()
        .zip(restored)
        .filter(|(r, &done)| done < r.circles)
        .map(|(r, &done)| {
            let mut r = r.clone();
            r.circles -= done;
            r
        })
        .collect();
    left
}

/// The circles on offer in the eligible regions of `instance`.
pub fn eligible_circles(instance: &Instance) -> u64 {
    instance
        .regions
        .iter()
        .filter(|r| r.is_eligible())
        .map(|r| u64::from(r.circles))
        .sum()
}

/// Plans a campaign: `plan_sortie` plans each sortie on the instance of what is left,
/// until every eligible circle is restored, a sortie restores nothing more, or
/// `max_sorties` sorties. A sortie's error ends the planning with it.
pub fn plan_campaign<E>(
    instance: &Instance,
    planner: &str,
    max_sorties: usize,
    turnaround_s: f64,
    mut plan_sortie: impl FnMut(&Instance) -> Result<Plan, E>,
) -> Result<Campaign, E> {
    let mut restored = vec![0u32; instance.regions.len()];
    let mut sorties = Vec::new();
    while sorties.len() < max_sorties {
        let left = remaining(instance, &restored);
        if eligible_circles(&left) == 0 {
            break;
        }
        let plan = plan_sortie(&left)?;
        if add_restored(&mut restored, instance, &plan) == 0 {
            break;
        }
        sorties.push(plan);
    }
    let mut campaign = Campaign {
        format: CAMPAIGN_FORMAT.to_string(),
        instance: instance.name.clone(),
        planner: planner.to_string(),
        turnaround_s,
        sorties,
        metrics: None,
    };
    campaign.metrics = Some(evaluate_campaign(instance, &campaign).metrics);
    Ok(campaign)
}

/// Sortie `k` (from 1) of `campaign` with the instance it plans: what the sorties before
/// it left of `instance`.
pub fn sortie<'c>(
    instance: &Instance,
    campaign: &'c Campaign,
    k: usize,
) -> Result<(Instance, &'c Plan), InputError> {
    let n = campaign.sorties.len();
    if k == 0 || k > n {
        return Err(InputError::Other(format!(
            "sortie {k} is not one of the campaign's 1 to {n}"
        )));
    }
    let mut restored = vec![0u32; instance.regions.len()];
    for earlier in &campaign.sorties[..k - 1] {
        add_restored(&mut restored, instance, earlier);
    }
    Ok((remaining(instance, &restored), &campaign.sorties[k - 1]))
}

/// What checking a campaign found: each sortie's evaluation against its reduced instance,
/// and the totals.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignEvaluation {
    pub feasible: bool,
    pub sorties: Vec<Evaluation>,
    pub metrics: CampaignMetrics,
}

/// Checks a campaign sortie by sortie: sortie `k` against the instance of what sorties
/// before it left, and totals the campaign.
pub fn evaluate_campaign(instance: &Instance, campaign: &Campaign) -> CampaignEvaluation {
    let mut restored = vec![0u32; instance.regions.len()];
    let mut sorties = Vec::with_capacity(campaign.sorties.len());
    let (mut objective, mut circles, mut makespan_s) = (0.0, 0u64, 0.0);
    for (k, sortie) in campaign.sorties.iter().enumerate() {
        let left = remaining(instance, &restored);
        let evaluation = evaluate(&left, sortie);
        objective += evaluation.metrics.objective;
        circles += evaluation.metrics.circles;
        let turnaround = if k > 0 { campaign.turnaround_s } else { 0.0 };
        makespan_s += evaluation.metrics.longest_mission_s() + turnaround;
        add_restored(&mut restored, instance, sortie);
        sorties.push(evaluation);
    }
    CampaignEvaluation {
        feasible: sorties.iter().all(|e| e.feasible),
        metrics: CampaignMetrics {
            sorties: sorties.len(),
            objective,
            circles,
            eligible_circles: eligible_circles(instance),
            makespan_s,
        },
        sorties,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{self, PlanContext, Registry};
    use crate::problem::Problem;
    use crate::scenario::Scenario;

    /// A paper scenario that one sortie cannot finish: U4-R60 with 35 circles a region.
    fn big() -> Instance {
        Scenario {
            uavs: 4,
            regions: 60,
        }
        .generate(Some(35), 1)
    }

    fn greedy(left: &Instance) -> Result<Plan, crate::planner::PlanError> {
        let problem = Problem::new(left);
        let solution = Registry::core().solve("greedy", &problem, &PlanContext::seeded(1))?;
        Ok(planner::to_plan(&problem, "greedy", &solution, 0.0))
    }

    /// Sorties go on until every eligible circle is restored, each on what the earlier
    /// ones left; the check replays them feasible, and the totals add up.
    #[test]
    fn a_campaign_restores_every_eligible_circle() {
        let instance = big();
        let campaign = plan_campaign(&instance, "greedy", 50, 600.0, greedy).expect("plans");
        let m = campaign.metrics.clone().expect("metrics");
        assert!(m.sorties >= 2, "one sortie finished it: {m:?}");
        assert_eq!(m.circles, m.eligible_circles, "{m:?}");
        let checked = evaluate_campaign(&instance, &campaign);
        assert!(
            checked.feasible,
            "{:?}",
            checked
                .sorties
                .iter()
                .map(|e| &e.violations)
                .collect::<Vec<_>>()
        );
        assert_eq!(checked.metrics, m);
        let longest: f64 = checked
            .sorties
            .iter()
            .map(|e| {
                e.metrics
                    .uavs
                    .iter()
                    .map(|u| u.mission_s)
                    .fold(0.0, f64::max)
            })
            .sum();
        assert!((m.makespan_s - (longest + 600.0 * (m.sorties - 1) as f64)).abs() < 1e-6);
        let back = Campaign::from_json(&campaign.to_json()).expect("reads back");
        assert_eq!(back, campaign);
        assert!(is_campaign(&campaign.to_json()));
        let (left, first) = sortie(&instance, &campaign, 1).expect("sortie 1");
        assert_eq!(
            (left.regions.len(), first),
            (instance.regions.len(), &campaign.sorties[0])
        );
        let (left, _) = sortie(&instance, &campaign, m.sorties).expect("the last");
        assert!(eligible_circles(&left) > 0 && eligible_circles(&left) < m.eligible_circles);
        assert!(sortie(&instance, &campaign, m.sorties + 1).is_err());
        assert!(sortie(&instance, &campaign, 0).is_err());
    }

    /// A sortie that restores circles an earlier one already restored is refused.
    #[test]
    fn a_sortie_that_restores_too_much_is_infeasible() {
        let instance = big();
        let mut campaign = plan_campaign(&instance, "greedy", 2, 0.0, greedy).expect("plans");
        let first = campaign.sorties[0].clone();
        campaign.sorties[1] = first;
        let checked = evaluate_campaign(&instance, &campaign);
        assert!(checked.sorties[0].feasible && !checked.sorties[1].feasible);
        assert!(!checked.feasible);
    }

    #[test]
    fn remaining_drops_what_is_done_and_keeps_the_ids() {
        let instance = big();
        let mut restored = vec![0; instance.regions.len()];
        restored[0] = instance.regions[0].circles;
        restored[1] = 5;
        let left = remaining(&instance, &restored);
        assert_eq!(left.regions.len(), instance.regions.len() - 1);
        assert_eq!(left.regions[0].id, instance.regions[1].id);
        assert_eq!(left.regions[0].circles, instance.regions[1].circles - 5);
        assert!(Campaign::from_json("{\"format\":\"sward-plan/1\"}").is_err());
    }
}
