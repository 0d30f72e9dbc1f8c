//! Campaigns (docs/FIELD.md, `sward-campaign/1`): a field that one sortie of the fleet cannot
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
use crate::problem::{IndexedStop, Place, Problem};

mod fold;

/// The `format` tag of a campaign file.
pub const CAMPAIGN_FORMAT: &str = "sward-campaign/1";
/// The time between two sorties that docs/FIELD.md takes by default, seconds.
pub const DEFAULT_TURNAROUND_S: f64 = 600.0;
/// The longest time between two sorties a campaign is planned with, seconds: a day.
/// Longer ones would make a makespan that a file cannot hold (beyond f64 at 1e308 s).
pub const MOST_TURNAROUND_S: f64 = 86_400.0;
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

impl CampaignMetrics {
    /// How much of the field the campaign restores, for people: "every eligible circle
    /// restored", or "1,200 of 2,100 eligible circles restored (57.1 %)".
    pub fn restored(&self) -> String {
        if self.circles >= self.eligible_circles {
            return "every eligible circle restored".to_string();
        }
        format!(
            "{} of {} eligible circles restored ({})",
            crate::units::grouped(self.circles as f64, 0),
            crate::units::grouped(self.eligible_circles as f64, 0),
            crate::units::percent(self.circles as f64 / self.eligible_circles.max(1) as f64)
        )
    }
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
    for &IndexedStop {
        region: site,
        circles,
    } in routes.iter().flatten()
    {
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

/// What a sortie maximises where it cannot restore all that is left. Every eligible
/// circle is restored in the end, so the weights only decide the order; which order ends
/// in the fewest sorties depends on the field, so a campaign tries several
/// ([`CampaignOptions::goals`]) and keeps the best.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SortieGoal {
    /// The instance's own objective: the most valuable regions first.
    Objective,
    /// Every circle alike: the most grassland each sortie.
    Circles,
    /// Seed sown: the fullest hoppers, since a sortie carries at most the fleet's payload.
    Seed,
}

impl SortieGoal {
    /// Every goal, in the order a campaign tries them.
    pub const ALL: [SortieGoal; 3] = [SortieGoal::Objective, SortieGoal::Circles, SortieGoal::Seed];

    pub fn name(self) -> &'static str {
        match self {
            SortieGoal::Objective => "objective",
            SortieGoal::Circles => "circles",
            SortieGoal::Seed => "seed",
        }
    }

    /// The goal called `name`, or a one-line refusal that lists them.
    pub fn from_name(name: &str) -> Result<SortieGoal, InputError> {
        SortieGoal::ALL
            .into_iter()
            .find(|goal| goal.name() == name)
            .ok_or_else(|| {
                InputError::Other(format!(
                    "unknown sortie goal {name:?}: choose objective, circles or seed"
                ))
            })
    }

    /// `left` with this goal as its objective: each region's weight replaced (the ids, the
    /// circles and everything else kept, so a plan of one is a plan of the other).
    pub fn weighted(self, left: &Instance) -> Instance {
        let mut weighted = left.clone();
        let physics = &left.physics;
        for region in &mut weighted.regions {
            region.priority = match self {
                SortieGoal::Objective => region.priority,
                SortieGoal::Circles => Some(1.0),
                // Seed relative to the least degraded eligible region's, so that weights
                // stay near 1; without the seed constant, which may be 0.
                SortieGoal::Seed => Some(libm::pow(
                    (1.0 + region.degradation) / (1.0 + crate::model::ELIGIBLE_MIN),
                    physics.gamma,
                )),
            };
        }
        weighted
    }
}

/// How a campaign is planned.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignOptions {
    pub max_sorties: usize,
    pub turnaround_s: f64,
    /// The goals tried, each a whole campaign; the one with the fewest sorties, then the
    /// shortest makespan, is kept (the first of equals).
    pub goals: Vec<SortieGoal>,
    /// Whether each sortie's stops are spread over the fleet for the shortest longest
    /// mission ([`crate::makespan::balance`]); on by default, off to measure what it
    /// brings.
    pub balance: bool,
    /// Whether the last sortie's circles are served by the sorties before it where their
    /// hoppers and batteries hold them all, for one sortie fewer (again while it folds);
    /// on by default, off to measure what it brings.
    pub fold: bool,
}

impl Default for CampaignOptions {
    fn default() -> Self {
        CampaignOptions {
            max_sorties: DEFAULT_MAX_SORTIES,
            turnaround_s: DEFAULT_TURNAROUND_S,
            goals: SortieGoal::ALL.to_vec(),
            balance: true,
            fold: true,
        }
    }
}

/// A planned campaign, with the goal it was planned for and what every goal tried came to.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedCampaign {
    pub campaign: Campaign,
    pub goal: SortieGoal,
    pub tried: Vec<(SortieGoal, CampaignMetrics)>,
}

/// The fewest sorties any campaign of `instance` can take to restore every circle that
/// some route reaches ([`reachable_regions`]; no campaign restores the others). A
/// sortie carries at most the fleet's payload of seed. And each UAV's battery pays, in any route (`f` convex:
/// `f(L) >= f(0) + f'(0) L`), for its flight empty over the route's length, at least the
/// shortest depot-region-landing tour, plus per circle served its task and its seed
/// carried from the depot ([`Problem::min_energy_per_circle`]): what is left of a battery
/// after that tour bounds the circles' energy a UAV serves in a sortie.
pub fn fewest_sorties_bound(instance: &Instance) -> usize {
    let problem = Problem::new(instance);
    let reachable = reachable_regions(&problem);
    let (mut seed_kg, mut circles_j, mut shortest_tour_m) = (0.0, 0.0, f64::INFINITY);
    for (site, region) in instance.regions.iter().enumerate() {
        // Circles that no route can reach count for no sortie: the bound is on the
        // sorties that restore all the others (no campaign restores those).
        if !reachable[site] {
            continue;
        }
        let circles = f64::from(region.circles);
        seed_kg += circles * problem.sites[site].seed_kg;
        circles_j += circles * problem.min_energy_per_circle(site);
        let at = Place::Site(site);
        shortest_tour_m = shortest_tour_m
            .min(problem.leg_m(Place::Depot, at) + problem.leg_m(at, Place::Landing));
    }
    if seed_kg == 0.0 && circles_j == 0.0 {
        return 0;
    }
    let uavs = instance.fleet.uavs as f64;
    // The battery less its reserve, as the evaluator takes it, with docs/MODEL.md's
    // rounding slack.
    let energy_j = problem.energy_j * (1.0 + crate::problem::ENERGY_RTOL);
    let battery_j = energy_j - problem.flight_j_per_m(0.0) * shortest_tour_m;
    let by = |need: f64, each: f64| {
        if each > 0.0 {
            // A share within rounding of a whole number of sorties needs no more.
            (need / (uavs * each) - 1e-9).ceil().max(1.0) as usize
        } else {
            usize::MAX
        }
    };
    by(seed_kg, instance.fleet.payload_kg).max(by(circles_j, battery_j))
}

/// Whether each region of `problem` is eligible and some route reaches it: a UAV can fly
/// from the depot to one of its circles and on to the landing site within its battery
/// and payload. No campaign restores the circles of the others.
pub fn reachable_regions(problem: &Problem) -> Vec<bool> {
    problem
        .instance
        .regions
        .iter()
        .enumerate()
        .map(|(i, r)| r.is_eligible() && problem.route_feasible(&[IndexedStop::new(i, 1)]))
        .collect()
}

/// The eligible circles that no route reaches ([`reachable_regions`]), and their regions'
/// ids.
pub fn unreachable_circles(instance: &Instance) -> (u64, Vec<&str>) {
    let reachable = reachable_regions(&Problem::new(instance));
    let mut circles = 0;
    let mut ids = Vec::new();
    for (region, &reached) in instance.regions.iter().zip(&reachable) {
        if region.is_eligible() && !reached {
            circles += u64::from(region.circles);
            ids.push(region.id.as_str());
        }
    }
    (circles, ids)
}

/// The fewest sorties any campaign of `instance` can take, proven by column generation,
/// and at most `campaign`'s where it is feasible and restores every eligible circle (one
/// of its campaigns, planned: nothing to prove beyond it). The sorties of a campaign of `k`
/// sorties are `k` times the fleet's routes, which share the regions' circles (a sortie
/// restores what the ones before it left): where the column generation's bound on what
/// that many such routes restore, every circle weighing one, falls short of the eligible
/// circles, no campaign of `k` sorties restores them all. Unlike [`fewest_sorties_bound`]
/// it prices the load on every leg. It counts up from that bound, while `deadline`
/// lasts; the campaign's routes seed the column generation.
pub fn fewest_sorties_proven(
    instance: &Instance,
    campaign: &Campaign,
    options: &crate::bound::cg::Options,
    deadline: &crate::planner::Deadline,
) -> ProvenSorties {
    let eligible = eligible_circles(instance);
    let checked = evaluate_campaign(instance, campaign);
    // A campaign that does not finish the field, or fails its check, caps nothing.
    let flown = if checked.feasible && checked.metrics.circles >= eligible {
        campaign.sorties.len()
    } else {
        usize::MAX
    };
    let mut proven = ProvenSorties {
        at_least: fewest_sorties_bound(instance).min(flown),
        most_circles: None,
    };
    if proven.at_least >= flown || eligible == 0 {
        return proven;
    }
    let mut joint = SortieGoal::Circles.weighted(instance);
    // Each sortie's routes, indexed on the whole field (a plan names regions by id).
    let routes: Vec<Vec<crate::problem::IndexedStop>> = campaign
        .sorties
        .iter()
        .flat_map(|sortie| index_plan(instance, sortie).0)
        .filter(|route| !route.is_empty())
        .collect();
    // The circles some route can reach: where k sorties cannot restore those, they
    // cannot restore every eligible one; and enough sorties can, so the count stops.
    let reached = reachable_regions(&Problem::new(instance));
    let reachable: u64 = instance
        .regions
        .iter()
        .zip(&reached)
        .filter(|(_, &reached)| reached)
        .map(|(r, _)| u64::from(r.circles))
        .sum();
    let options = crate::bound::cg::Options {
        shared_regions: true,
        stop_below: Some(reachable as f64),
        ..*options
    };
    while proven.at_least < flown && !deadline.is_over() {
        joint.fleet.uavs = instance.fleet.uavs * proven.at_least;
        let problem = Problem::new(&joint);
        let outcome = crate::bound::cg::column_generation(
            &problem,
            std::slice::from_ref(&routes),
            &options,
            deadline,
        );
        match outcome.bound {
            // Circles are whole: a bound below the reachable ones proves the count too few.
            Some(most) if most < reachable as f64 => {
                proven.at_least += 1;
                proven.most_circles = None;
            }
            most => {
                proven.most_circles = most;
                break;
            }
        }
    }
    proven
}

/// What [`fewest_sorties_proven`] proved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProvenSorties {
    /// No campaign takes fewer sorties.
    pub at_least: usize,
    /// Where the column generation stopped short of the campaign's sorties: the most
    /// circles it proved that `at_least` sorties restore (at least the reachable ones, or
    /// it would have proved more sorties); `None` where it proved nothing for that count.
    pub most_circles: Option<f64>,
}

/// The shortest makespan any campaign of `instance` that restores every circle in reach
/// ([`reachable_regions`]) can have: their hover shared evenly by the fleet, plus a
/// turnaround between each two of the fewest sorties ([`fewest_sorties_bound`]). A
/// sortie lasts its longest mission, which is at least the fleet's mean, and the hover
/// alone is fixed by the circles. Infinite where the circles in reach need more sorties
/// than any count.
pub fn makespan_bound_s(instance: &Instance, turnaround_s: f64) -> f64 {
    makespan_bound_given_s(instance, turnaround_s, fewest_sorties_bound(instance))
}

/// [`makespan_bound_s`] where no campaign takes fewer than `sorties` sorties (a count
/// proven otherwise, such as by [`fewest_sorties_proven`]).
pub fn makespan_bound_given_s(instance: &Instance, turnaround_s: f64, sorties: usize) -> f64 {
    // The circles in reach: no campaign restores the others.
    let in_reach = eligible_circles(instance) - unreachable_circles(instance).0;
    let hover_s = in_reach as f64 * instance.physics.seconds_per_circle;
    if sorties == usize::MAX {
        return f64::INFINITY;
    }
    hover_s / instance.fleet.uavs.max(1) as f64 + turnaround_s * sorties.saturating_sub(1) as f64
}

/// Plans a campaign once for each of `options.goals` and keeps the best (fewest
/// sorties, then shortest makespan; a campaign that restores more beats both): each
/// goal's sorties are planned by `plan_sortie` on the instance of what is left, weighted
/// by the goal ([`SortieGoal::weighted`]), until every eligible circle is restored, a
/// sortie restores nothing more, or `options.max_sorties`. `plan_sortie` is also told
/// how far the whole planning is, 0 to 1. Each sortie's stops are then spread over the
/// fleet for the shortest longest mission ([`crate::makespan::balance`]). A sortie's
/// error ends the planning with it.
pub fn plan_campaign<E>(
    instance: &Instance,
    planner: &str,
    options: &CampaignOptions,
    mut plan_sortie: impl FnMut(&Instance, f64) -> Result<Plan, E>,
) -> Result<PlannedCampaign, E> {
    let (first, others) = match options.goals.split_first() {
        Some((first, others)) => (*first, others),
        None => (SortieGoal::Objective, &[][..]),
    };
    let goals = 1 + others.len();
    let mut plan_for = |g: usize, goal: SortieGoal| {
        plan_goal(instance, planner, options, goal, |left, done| {
            plan_sortie(left, (g as f64 + done) / goals as f64)
        })
    };
    let (mut campaign, mut kept_metrics) = plan_for(0, first)?;
    let mut kept_goal = first;
    let mut tried = vec![(first, kept_metrics.clone())];
    for (g, &goal) in others.iter().enumerate() {
        let (other, metrics) = plan_for(g + 1, goal)?;
        tried.push((goal, metrics.clone()));
        if campaign_key(&metrics) < campaign_key(&kept_metrics) {
            (campaign, kept_metrics, kept_goal) = (other, metrics, goal);
        }
    }
    Ok(PlannedCampaign {
        campaign,
        goal: kept_goal,
        tried,
    })
}

/// One goal's campaign, with its metrics (also stored in it): `plan_sortie` is told how
/// far this goal is.
fn plan_goal<E>(
    instance: &Instance,
    planner: &str,
    options: &CampaignOptions,
    goal: SortieGoal,
    mut plan_sortie: impl FnMut(&Instance, f64) -> Result<Plan, E>,
) -> Result<(Campaign, CampaignMetrics), E> {
    let eligible = eligible_circles(instance).max(1) as f64;
    let mut restored = vec![0u32; instance.regions.len()];
    let mut done_circles = 0u64;
    let mut sorties = Vec::new();
    while sorties.len() < options.max_sorties {
        let left = remaining(instance, &restored);
        if eligible_circles(&left) == 0 {
            break;
        }
        let planned = plan_sortie(&goal.weighted(&left), done_circles as f64 / eligible)?;
        let plan = sortie_of(&left, planner, planned, options.balance);
        let added = add_restored(&mut restored, instance, &plan);
        if added == 0 {
            break;
        }
        done_circles += added;
        sorties.push(plan);
    }
    if options.fold {
        if let Some(folded) = fold::fold_sorties(instance, &sorties) {
            sorties = replan_folded(instance, planner, &sorties, &folded, options.balance);
        }
    }
    let mut campaign = Campaign {
        format: CAMPAIGN_FORMAT.to_string(),
        instance: instance.name.clone(),
        planner: planner.to_string(),
        turnaround_s: options.turnaround_s,
        sorties,
        metrics: None,
    };
    let metrics = evaluate_campaign(instance, &campaign).metrics;
    campaign.metrics = Some(metrics.clone());
    Ok((campaign, metrics))
}

/// What ranks campaigns, least first: circles left unrestored, sorties, makespan.
fn campaign_key(m: &CampaignMetrics) -> (u64, usize, f64) {
    (
        m.eligible_circles.saturating_sub(m.circles),
        m.sorties,
        m.makespan_s,
    )
}

/// `planned` (a plan of the weighted `left`) as a plan of `left` itself, with the metrics
/// of `left` and, with `balance`, its stops spread for the shortest longest mission. A
/// plan the evaluator cannot index is kept as it is, for the check to report.
fn sortie_of(left: &Instance, planner: &str, planned: Plan, balance: bool) -> Plan {
    let (mut solution, violations) = index_plan(left, &planned);
    if !violations.is_empty() {
        return planned;
    }
    let problem = Problem::new(left);
    if balance {
        crate::makespan::balance(&problem, &mut solution);
    }
    let planning_ms = planned.metrics.as_ref().map_or(0.0, |m| m.planning_ms);
    crate::planner::to_plan(&problem, planner, &solution, planning_ms)
}

/// The `folded` sorties (indexed on `instance`, fewer than `sorties`, whose planning
/// times they keep) as plans, each of what the sorties before it leave, balanced again
/// with `balance` since their missions grew.
fn replan_folded(
    instance: &Instance,
    planner: &str,
    sorties: &[Plan],
    folded: &[crate::planner::Solution],
    balance: bool,
) -> Vec<Plan> {
    let whole = Problem::new(instance);
    let mut restored = vec![0u32; instance.regions.len()];
    folded
        .iter()
        .zip(sorties)
        .map(|(solution, before)| {
            let left = remaining(instance, &restored);
            let planning_ms = before.metrics.as_ref().map_or(0.0, |m| m.planning_ms);
            let plan = crate::planner::to_plan(&whole, planner, solution, planning_ms);
            let plan = sortie_of(&left, planner, plan, balance);
            add_restored(&mut restored, instance, &plan);
            plan
        })
        .collect()
}

/// The instance each sortie of `campaign` plans, in order: what the sorties before it
/// left of `instance`.
pub fn sortie_instances(instance: &Instance, campaign: &Campaign) -> Vec<Instance> {
    let mut restored = vec![0u32; instance.regions.len()];
    campaign
        .sorties
        .iter()
        .map(|sortie| {
            let left = remaining(instance, &restored);
            add_restored(&mut restored, instance, sortie);
            left
        })
        .collect()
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
    let left = sortie_instances(instance, campaign).swap_remove(k - 1);
    Ok((left, &campaign.sorties[k - 1]))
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
    let sorties: Vec<Evaluation> = sortie_instances(instance, campaign)
        .iter()
        .zip(&campaign.sorties)
        .map(|(left, sortie)| evaluate(left, sortie))
        .collect();
    CampaignEvaluation {
        feasible: sorties.iter().all(|e| e.feasible),
        metrics: campaign_metrics(instance, campaign.turnaround_s, &sorties),
        sorties,
    }
}

/// The totals of a campaign of `instance` from its sorties' evaluations, in order, with
/// `turnaround_s` between each two.
pub fn campaign_metrics<'e>(
    instance: &Instance,
    turnaround_s: f64,
    sorties: impl IntoIterator<Item = &'e Evaluation>,
) -> CampaignMetrics {
    let (mut count, mut objective, mut circles, mut longest_s) = (0usize, 0.0, 0u64, 0.0);
    for e in sorties {
        count += 1;
        objective += e.metrics.objective;
        circles += e.metrics.circles;
        longest_s += e.metrics.longest_mission_s();
    }
    let turnarounds = turnaround_s * count.saturating_sub(1) as f64;
    CampaignMetrics {
        sorties: count,
        objective,
        circles,
        eligible_circles: eligible_circles(instance),
        makespan_s: longest_s + turnarounds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{self, PlanContext, Registry};
    use crate::scenario::Scenario;

    /// A paper scenario that one sortie cannot finish: U4-R60 with 35 circles a region.
    fn big() -> Instance {
        Scenario {
            uavs: 4,
            regions: 60,
        }
        .generate(Some(35), 1)
    }

    fn options(max_sorties: usize, turnaround_s: f64, goals: &[SortieGoal]) -> CampaignOptions {
        CampaignOptions {
            max_sorties,
            turnaround_s,
            goals: goals.to_vec(),
            balance: true,
            fold: true,
        }
    }

    fn greedy(left: &Instance, _done: f64) -> Result<Plan, crate::planner::PlanError> {
        let problem = Problem::new(left);
        let solution = Registry::core().solve("greedy", &problem, &PlanContext::seeded(1))?;
        Ok(planner::to_plan(&problem, "greedy", &solution, 0.0))
    }

    /// Sorties go on until every eligible circle is restored, each on what the earlier
    /// ones left; the check replays them feasible, and the totals add up.
    #[test]
    fn a_campaign_restores_every_eligible_circle() {
        let instance = big();
        let planned = plan_campaign(
            &instance,
            "greedy",
            &options(50, 600.0, &[SortieGoal::Objective]),
            greedy,
        )
        .expect("plans");
        let campaign = planned.campaign;
        let m = campaign.metrics.clone().expect("metrics");
        assert_eq!(planned.tried, [(SortieGoal::Objective, m.clone())]);
        assert!(m.sorties >= fewest_sorties_bound(&instance), "{m:?}");
        assert!(m.makespan_s >= makespan_bound_s(&instance, 600.0), "{m:?}");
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
        // The totals, summed here from each sortie's own evaluation and the instance.
        let eligible: u64 = instance
            .regions
            .iter()
            .filter(|r| r.is_eligible())
            .map(|r| u64::from(r.circles))
            .sum();
        let sorties_circles: u64 = checked.sorties.iter().map(|e| e.metrics.circles).sum();
        let sorties_objective: f64 = checked.sorties.iter().map(|e| e.metrics.objective).sum();
        assert_eq!(
            (m.sorties, m.circles, m.eligible_circles),
            (campaign.sorties.len(), sorties_circles, eligible)
        );
        assert!((m.objective - sorties_objective).abs() <= 1e-9 * sorties_objective);
        assert_eq!(m.restored(), "every eligible circle restored");
        let partial = CampaignMetrics {
            circles: 1200,
            eligible_circles: 2100,
            ..m.clone()
        };
        assert_eq!(
            partial.restored(),
            "1,200 of 2,100 eligible circles restored (57.1 %)"
        );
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
        let mut campaign = plan_campaign(
            &instance,
            "greedy",
            &options(2, 0.0, &[SortieGoal::Seed]),
            greedy,
        )
        .expect("plans")
        .campaign;
        let first = campaign.sorties[0].clone();
        campaign.sorties[1] = first;
        let checked = evaluate_campaign(&instance, &campaign);
        assert!(checked.sorties[0].feasible && !checked.sorties[1].feasible);
        assert!(!checked.feasible);
    }

    /// Every goal is tried and the campaign kept is the best of them: no other restores
    /// more, or as much in fewer sorties, or in as many in a shorter makespan. Its
    /// sorties are planned on weighted instances but stored and checked on the real ones.
    #[test]
    fn the_best_goal_is_kept_and_every_goal_is_reported() {
        let instance = big();
        let mut progress = Vec::new();
        let planned = plan_campaign(
            &instance,
            "greedy",
            &CampaignOptions::default(),
            |left, done| {
                progress.push(done);
                greedy(left, done)
            },
        )
        .expect("plans");
        let goals: Vec<SortieGoal> = planned.tried.iter().map(|(g, _)| *g).collect();
        assert_eq!(goals, SortieGoal::ALL);
        let kept = planned.campaign.metrics.clone().expect("metrics");
        assert!(planned.tried.contains(&(planned.goal, kept.clone())));
        for (goal, m) in &planned.tried {
            assert!(
                campaign_key(&kept) <= campaign_key(m),
                "{goal:?}: {m:?} beats {kept:?}"
            );
        }
        assert!(progress.windows(2).all(|w| w[0] <= w[1]) && progress[0] == 0.0);
        assert!(
            progress.iter().all(|&d| (0.0..1.0).contains(&d)),
            "{progress:?}"
        );
        let checked = evaluate_campaign(&instance, &planned.campaign);
        assert!(checked.feasible);
        assert_eq!(checked.metrics, kept);
    }

    /// The weighted instances change the weights only, and as each goal says.
    #[test]
    fn goals_reweigh_the_regions_and_nothing_else() {
        let instance = big();
        assert_eq!(SortieGoal::Objective.weighted(&instance), instance);
        let circles = SortieGoal::Circles.weighted(&instance);
        assert!(circles.regions.iter().all(|r| r.weight() == 1.0));
        let seed = SortieGoal::Seed.weighted(&instance);
        let (a, b) = (&seed.regions[0], &seed.regions[1]);
        let kg = |r: &crate::model::Region| instance.physics.seed_kg_per_circle_at(r.degradation);
        assert!((a.weight() / b.weight() - kg(a) / kg(b)).abs() < 1e-12);
        for weighted in [circles, seed] {
            let mut same = weighted.clone();
            for (r, original) in same.regions.iter_mut().zip(&instance.regions) {
                r.priority = original.priority;
            }
            assert_eq!(same, instance);
        }
        for goal in SortieGoal::ALL {
            assert_eq!(SortieGoal::from_name(goal.name()).expect("known"), goal);
        }
        assert!(SortieGoal::from_name("speed").is_err());
        // Without a seed constant the seed goal still weighs by degradation.
        let mut seedless = instance.clone();
        seedless.physics.seed_kg_per_circle = 0.0;
        let weighted = SortieGoal::Seed.weighted(&seedless);
        assert!(weighted
            .regions
            .iter()
            .all(|r| r.weight().is_finite() && r.weight() >= 1.0));
    }

    /// The fewest-sorties bound: the fleet's payload and batteries against the seed and
    /// the task energy of every eligible circle; 0 for a field with nothing to restore.
    #[test]
    fn the_fewest_sorties_bound_counts_payload_and_energy() {
        let mut instance = big();
        let seed_kg: f64 = instance
            .regions
            .iter()
            .filter(|r| r.is_eligible())
            .map(|r| f64::from(r.circles) * instance.physics.seed_kg_per_circle_at(r.degradation))
            .sum();
        let by_payload =
            (seed_kg / (instance.fleet.uavs as f64 * instance.fleet.payload_kg)).ceil();
        assert!(fewest_sorties_bound(&instance) >= by_payload as usize);
        instance.fleet.payload_kg = seed_kg;
        instance.fleet.uavs = 1;
        // The payload alone now allows one sortie; a battery of a third of the circles'
        // task energy (docs/MODEL.md's `eta q + e_ap` each) needs at least three.
        let task_j: f64 = instance
            .regions
            .iter()
            .filter(|r| r.is_eligible())
            .map(|r| {
                let q = instance.physics.seed_kg_per_circle_at(r.degradation);
                f64::from(r.circles)
                    * (instance.physics.seeding_j_per_kg * q + instance.physics.photo_j_per_circle)
            })
            .sum();
        instance.fleet.energy_j = task_j / 3.0;
        let bound = fewest_sorties_bound(&instance);
        assert!((3..usize::MAX).contains(&bound), "{bound}");
        instance.fleet.energy_j = 1e30;
        assert_eq!(fewest_sorties_bound(&instance), 1);
        // A battery that the shortest tour empties reaches no circle: no campaign restores
        // any, and no sortie is owed to the circles in reach (there are none).
        instance.fleet.energy_j = 1.0;
        assert_eq!(
            unreachable_circles(&instance).0,
            eligible_circles(&instance)
        );
        assert_eq!(fewest_sorties_bound(&instance), 0);
        assert_eq!(makespan_bound_s(&instance, 600.0), 0.0);
        instance.regions.clear();
        assert_eq!(fewest_sorties_bound(&instance), 0);
    }

    /// A last sortie that the first's hopper and battery hold is folded into it, into the
    /// stop they share and as new stops: the campaign restores the same circles in one
    /// sortie, feasibly. With a hopper short of them all, nothing folds.
    #[test]
    fn a_last_sortie_that_fits_is_folded_into_the_one_before() {
        let mut instance = big();
        instance.fleet.uavs = 1;
        instance.fleet.energy_j *= 10.0;
        let four: Vec<crate::model::Region> = instance
            .regions
            .iter()
            .filter(|r| r.is_eligible() && r.circles > 2)
            .take(4)
            .cloned()
            .collect();
        let stop =
            |r: &crate::model::Region, circles| crate::plan::Stop::new(r.id.clone(), circles);
        let sortie = |stops| Plan {
            format: crate::plan::PLAN_FORMAT.to_string(),
            instance: instance.name.clone(),
            planner: "t".to_string(),
            routes: vec![crate::plan::Route::new(0, stops)],
            metrics: None,
        };
        let (a, b, c, d) = (&four[0], &four[1], &four[2], &four[3]);
        let campaign = Campaign {
            format: CAMPAIGN_FORMAT.to_string(),
            instance: instance.name.clone(),
            planner: "t".to_string(),
            turnaround_s: 600.0,
            sorties: vec![
                sortie(vec![stop(a, a.circles), stop(b, b.circles), stop(c, 2)]),
                sortie(vec![stop(c, c.circles - 2), stop(d, d.circles)]),
            ],
            metrics: None,
        };
        let seed_kg: f64 = four
            .iter()
            .map(|r| f64::from(r.circles) * instance.physics.seed_kg_per_circle_at(r.degradation))
            .sum();
        instance.fleet.payload_kg = seed_kg;
        let before = evaluate_campaign(&instance, &campaign);
        assert!(before.feasible && before.metrics.sorties == 2);
        let folded = fold::fold_sorties(&instance, &campaign.sorties).expect("folds");
        let sorties = replan_folded(&instance, "t", &campaign.sorties, &folded, true);
        let after = evaluate_campaign(
            &instance,
            &Campaign {
                sorties,
                ..campaign.clone()
            },
        );
        assert!(after.feasible, "{:?}", after.sorties[0].violations);
        assert_eq!(after.metrics.sorties, 1);
        assert_eq!(after.metrics.circles, before.metrics.circles);
        assert!((after.metrics.objective - before.metrics.objective).abs() < 1e-9);
        // Four stops, c's with all its circles.
        let at = |r: &crate::model::Region| {
            instance
                .regions
                .iter()
                .position(|x| x.id == r.id)
                .expect("a region")
        };
        assert_eq!(folded.len(), 1);
        assert_eq!(folded[0][0].len(), 4, "{:?}", folded[0][0]);
        assert!(
            folded[0][0].contains(&IndexedStop::new(at(c), c.circles)),
            "{:?}",
            folded[0][0]
        );
        instance.fleet.payload_kg =
            seed_kg - 0.5 * instance.physics.seed_kg_per_circle_at(d.degradation);
        assert!(evaluate_campaign(&instance, &campaign).feasible);
        assert!(fold::fold_sorties(&instance, &campaign.sorties).is_none());
    }

    /// A far region that one battery flies only three circles of at a time, with seed for
    /// every circle in one hopper: the fewest-sorties bound, which prices a circle's seed
    /// at the empty UAV's slope, allows fewer sorties than the flights take, and the column
    /// generation proves them all, with or without a complete campaign to stop at.
    #[test]
    fn the_column_generation_proves_the_sorties_a_far_region_takes() {
        let mut instance = big();
        instance.regions.truncate(1);
        let region = &mut instance.regions[0];
        (region.x, region.y, region.degradation, region.circles) = (9000.0, 0.0, 0.8, 100);
        instance.landing = None;
        instance.fleet.uavs = 1;
        instance.fleet.payload_kg = 1e6;
        let problem = Problem::new(&instance);
        instance.fleet.energy_j = problem.route_cost(&[IndexedStop::new(0, 3)]).energy_j;
        let problem = Problem::new(&instance);
        assert!(!problem.route_feasible(&[IndexedStop::new(0, 4)]));
        let simple = fewest_sorties_bound(&instance);
        let campaign = plan_campaign(
            &instance,
            "greedy",
            &options(50, 0.0, &[SortieGoal::Circles]),
            greedy,
        )
        .expect("plans")
        .campaign;
        assert_eq!(campaign.sorties.len(), 34, "100 circles, three a sortie");
        assert!(
            simple < 34,
            "the simple bound is {simple}: nothing to prove"
        );
        let proven = fewest_sorties_proven(
            &instance,
            &campaign,
            &crate::bound::cg::Options::default(),
            &crate::planner::Deadline::NONE,
        );
        assert_eq!(
            proven,
            ProvenSorties {
                at_least: 34,
                most_circles: None
            }
        );
        // A campaign cut short (it no longer restores every circle) caps nothing: the
        // proof still reaches 34.
        let mut short = campaign.clone();
        short.sorties.truncate(simple);
        assert_eq!(
            fewest_sorties_proven(
                &instance,
                &short,
                &crate::bound::cg::Options::default(),
                &crate::planner::Deadline::NONE
            )
            .at_least,
            34
        );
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
