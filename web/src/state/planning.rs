//! Planning runs as the page holds them: the planners on offer (the core's and the learned
//! ones), the fleet-size input rules, a run on the page's thread where the planning worker
//! could not start (the run itself is `sward_worker::solve`'s, as in the worker), the
//! finished run with everything shown of it, and the file name its GeoJSON export is saved
//! under. Pure logic, so it is unit-tested natively; the clock is passed in.

use sward_core::bound::upper_bound;
use sward_core::campaign::{
    campaign_metrics, makespan_bound_given_s, sortie_instances, Campaign, CampaignMetrics,
};
use sward_core::eval::evaluate_on;
use sward_core::eval::index_plan;
use sward_core::planner::{self, Deadline, PlannerInfo, Solution};
use sward_core::timeline::{timeline, unserved_reasons, UavTimeline, UnservedReason};
use sward_core::units;
use sward_core::{Evaluation, Instance, Plan, Problem};
use sward_policy::planners::catalog;
use sward_worker::solve::{
    clock_from_first_reading, core_planners, solve_campaign, solve_instance, CampaignSolved,
    PolicyPhase, Proved, Solved, CAMPAIGN_PROOF_S,
};

use crate::state::format::{file_name_safe, grouped};
use crate::state::view::{route_polylines, RoutePolyline};
use sward_core::problem::IndexedStop;

/// The smallest fleet the page plans for.
pub const MIN_FLEET_SIZE: usize = 1;
/// The largest fleet the page plans for.
pub const MAX_FLEET_SIZE: usize = 32;

/// The planner a fresh page has chosen: `best`, the core's strongest search at a time
/// limit (the learned planners are a choice away, and wait for their policy).
pub const DEFAULT_PLANNER: &str = planner::best::INFO.name;

/// How long a fresh page lets the searching planners think when Plan is pressed.
pub const DEFAULT_THINK_FOR_S: f64 = 1.0;

/// The longest "think for" the page takes.
pub const MOST_THINK_FOR_S: f64 = 600.0;

/// Reads the "think for" field: seconds from 0 to [`MOST_THINK_FOR_S`], where 0 leaves
/// the searching planners their own budget.
pub fn parse_think_for(text: &str) -> Result<f64, String> {
    parse_seconds(
        text,
        0.0,
        MOST_THINK_FOR_S,
        "Think for",
        " (0: the planner's own budget)",
    )
}

/// Reads a field of seconds from `least` to `most`; a refusal names the field, `label`,
/// and ends with `hint`.
fn parse_seconds(
    text: &str,
    least: f64,
    most: f64,
    label: &str,
    hint: &str,
) -> Result<f64, String> {
    let refuse = || {
        format!(
            "{label}: {:?} is not a number of seconds from {least} to {most:.0}{hint}",
            text.trim()
        )
    };
    let seconds: f64 = text.trim().parse().map_err(|_| refuse())?;
    if seconds.is_finite() && (least..=most).contains(&seconds) {
        Ok(seconds)
    } else {
        Err(refuse())
    }
}

/// What the status line says when "think for" is set to `seconds`.
pub fn think_for_message(seconds: f64) -> String {
    if seconds > 0.0 {
        format!("The searching planners now think for {seconds} s when Plan is pressed.")
    } else {
        "The searching planners now search for their own budget when Plan is pressed.".to_string()
    }
}

/// Whether the planner `name` searches, so that "think for" applies to it.
pub fn searches(name: &str) -> bool {
    planner_entries().any(|entry| entry.name == name && entry.searches)
}

/// The time limit a plan with `planner` runs under: "think for" for a searching planner
/// (none at 0, its own budget), capped at `AUTO_REPLAN_LIMIT_S` for a re-plan after an
/// edit, so that those stay quick; none for the planners that do not search.
pub fn time_limit_for(planner: &str, think_for_s: f64, automatic: bool) -> Option<f64> {
    if !searches(planner) || think_for_s <= 0.0 {
        return None;
    }
    Some(if automatic {
        think_for_s.min(AUTO_REPLAN_LIMIT_S)
    } else {
        think_for_s
    })
}

/// How long "Prove bound" lets the worker's column generation run on a fresh page, at
/// most, in seconds: `sward bound`'s default. It ends sooner where it converges.
pub const DEFAULT_PROVE_FOR_S: f64 = 30.0;

/// The shortest and the longest "prove for" the page takes, in seconds.
pub const PROVE_FOR_RANGE_S: (f64, f64) = (0.5, 600.0);

/// Reads the "prove for" field: seconds within [`PROVE_FOR_RANGE_S`].
pub fn parse_prove_for(text: &str) -> Result<f64, String> {
    let (least, most) = PROVE_FOR_RANGE_S;
    parse_seconds(text, least, most, "Prove for", "")
}

/// How the page names a bound's method (`sward_core::bound::Bound::method`).
pub fn bound_method_label(method: &str) -> &'static str {
    match method {
        sward_core::bound::LAGRANGIAN_METHOD => "Lagrangian",
        sward_core::bound::cg::METHOD => "column generation",
        _ => "another method",
    }
}

/// The longest an automatic re-plan of a searching planner thinks, in seconds.
pub const AUTO_REPLAN_LIMIT_S: f64 = 1.0;

/// Every planner the page offers, from the registry's catalog: the core's first, then the
/// learned ones (which the worker runs).
pub fn planner_entries() -> impl Iterator<Item = &'static PlannerInfo> {
    catalog().into_iter()
}

/// One finished planning run, with everything the page shows and exports of it, all
/// computed once, from one indexed problem, when the run arrives: the evaluator's verdict,
/// the proven bound, the mission timelines and why each unserved region is unserved.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedRun {
    /// The scenario as planned: a copy of the loaded one with the chosen fleet size.
    pub instance: Instance,
    /// The planner that ran.
    pub planner: String,
    /// The learned planner that was chosen, where the fallback planner
    /// (`sward_worker::solve::FALLBACK_PLANNER`) ran instead.
    pub fell_back_from: Option<String>,
    /// One route of (region index, circles) per UAV.
    pub solution: Solution,
    pub plan: Plan,
    pub planning_ms: f64,
    /// The evaluator's verdict on `plan` (the page shows only what the core computes).
    pub evaluation: Evaluation,
    /// The proven upper bound on the objective of `instance`: the Lagrangian one, or the
    /// column generation's once "Prove bound" has run.
    pub bound: f64,
    /// How `bound` was proved (`sward_core::bound::Bound::method`).
    pub bound_method: String,
    /// Each UAV's mission clock, for the animation and the plots.
    pub timelines: Vec<UavTimeline>,
    /// The regions no route serves, with why.
    pub unserved: Vec<(usize, UnservedReason)>,
    /// Each flying UAV's line as the map draws it, round the no-fly zones.
    pub routes: Vec<RoutePolyline>,
    /// Where this run is a sortie of a campaign: which, of how many (its `instance` is
    /// then what the sorties before it left).
    pub sortie: Option<Sortie>,
}

/// A sortie as the campaign panel's tab shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct SortieTab {
    /// From 0.
    pub index: usize,
    pub label: String,
    /// Its circles and longest mission, for people.
    pub detail: String,
    pub objective: f64,
    pub circles: u64,
    pub selected: bool,
}

/// A sortie's place in its campaign: `k` (from 1) of `of`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sortie {
    pub k: usize,
    pub of: usize,
}

/// The mission timelines of the plan shown, none without one: what the animation and
/// the plots read straight from the run (no copy of them is kept).
pub fn timelines_of(run: &Option<PlannedRun>) -> &[UavTimeline] {
    run.as_ref().map_or(&[], |run| &run.timelines)
}

impl PlannedRun {
    /// The run of `solved` on `instance` (the copy that was planned), with its
    /// `sward-plan/1`, its evaluation, bound, timelines and unserved regions.
    pub fn new(instance: Instance, solved: Solved) -> Self {
        let problem = Problem::new(&instance);
        let plan = planner::to_plan(
            &problem,
            &solved.planner,
            &solved.solution,
            solved.planning_ms,
        );
        let evaluation = evaluate_on(&problem, &plan);
        let bound = upper_bound(&problem);
        let timelines = timeline(&problem, &solved.solution);
        let unserved = unserved_reasons(&problem, &solved.solution);
        let routes = route_polylines(&problem, &solved.solution);
        PlannedRun {
            instance,
            planner: solved.planner,
            fell_back_from: solved.fell_back_from,
            solution: solved.solution,
            plan,
            planning_ms: solved.planning_ms,
            evaluation,
            bound: bound.bound,
            bound_method: bound.method.to_string(),
            timelines,
            unserved,
            routes,
            sortie: None,
        }
    }

    /// This run with the bound `proved` by the worker, where it is tighter than the one
    /// shown (a bound is kept only if it proves more).
    pub fn with_proved(mut self, proved: &Proved) -> Self {
        if proved.bound < self.bound {
            self.bound = proved.bound;
            self.bound_method = proved.method.clone();
        }
        self
    }

    /// What the status line says once the bound of this run has been `proved`.
    pub fn proved_summary(&self, proved: &Proved) -> String {
        let verdict = sward_core::bound::Bound {
            bound: self.bound,
            method: bound_method_label(&self.bound_method),
        }
        .verdict(self.evaluation.metrics.objective);
        if proved.too_large {
            return format!(
                "Column generation takes at most {} regions in reach, and this field has more: the plan is {verdict}",
                grouped(sward_core::bound::cg::MAX_REGIONS as f64, 0)
            );
        }
        let how = if proved.converged {
            "converged"
        } else {
            "stopped before converging"
        };
        format!(
            "Column generation {how} after {} ms: the plan is {verdict}",
            grouped(proved.ms, 0)
        )
    }

    /// Whether the plan meets the bound, which proves it optimal.
    pub fn proven_optimal(&self) -> bool {
        sward_core::bound::meets(self.bound, self.evaluation.metrics.objective)
    }

    /// The gap between the plan and the bound: the share of the bound it falls short of.
    pub fn gap_to_bound(&self) -> f64 {
        sward_core::bound::gap(self.bound, self.evaluation.metrics.objective)
    }

    /// The status-line sentence for this run, e.g. "Planned with greedy in 3.2 ms", saying
    /// so where a fallback planner ran.
    pub fn summary(&self) -> String {
        let done = match self.sortie {
            Some(Sortie { k, of }) => format!(
                "Sortie {k} of {of}, planned with {} in {} ms",
                self.planner,
                grouped(self.planning_ms, 1)
            ),
            None => format!(
                "Planned with {} in {} ms",
                self.planner,
                grouped(self.planning_ms, 1)
            ),
        };
        match &self.fell_back_from {
            None => done,
            Some(chosen) => {
                format!("{done}, instead of {chosen}: the learned policy could not be loaded")
            }
        }
    }

    /// What this run's files are named after: `<instance name>-<planner>`, and
    /// `-sortie<k>` for a sortie of a campaign.
    pub fn file_stem(&self) -> String {
        let stem = format!(
            "{}-{}",
            file_name_safe(&self.instance.name),
            file_name_safe(&self.planner)
        );
        match self.sortie {
            Some(sortie) => format!("{stem}-sortie{}", sortie.k),
            None => stem,
        }
    }

    /// The file name of this run's GeoJSON export: `<file stem>.geojson`.
    pub fn export_file_name(&self) -> String {
        format!("{}.geojson", self.file_stem())
    }

    /// The routes with each stop's region as an index of `built` (the document's
    /// instance): the same as [`PlannedRun::solution`] for a plan of it, found by id for a
    /// later sortie of a campaign, whose instance lacks the regions finished before.
    pub fn solution_in(&self, built: &Instance) -> Solution {
        if self.instance.regions == built.regions {
            return self.solution.clone();
        }
        let index: std::collections::BTreeMap<&str, usize> = built
            .regions
            .iter()
            .enumerate()
            .map(|(i, r)| (r.id.as_str(), i))
            .collect();
        self.solution
            .iter()
            .map(|route| {
                route
                    .iter()
                    .filter_map(|stop| {
                        let id = self.instance.regions.get(stop.region)?.id.as_str();
                        Some(IndexedStop::new(*index.get(id)?, stop.circles))
                    })
                    .collect()
            })
            .collect()
    }

    /// How many UAVs fly (have at least one stop).
    pub fn flying_uavs(&self) -> usize {
        self.solution
            .iter()
            .filter(|route| !route.is_empty())
            .count()
    }
}

/// A campaign as the page holds it: the instance planned (the document's, with the
/// fleet), the `sward-campaign/1` the worker planned, and each sortie as a run of its own
/// on what the sorties before it left, so that the map, the animation, the plots, the
/// metrics and the exports show the sortie chosen as they show a plan. Built once, when
/// the campaign arrives.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignRun {
    pub instance: Instance,
    pub campaign: Campaign,
    /// The totals, from the sorties' evaluations.
    pub metrics: CampaignMetrics,
    /// Whether every sortie passed the evaluator.
    pub feasible: bool,
    /// The sortie goal kept (`campaign::SortieGoal::name`).
    pub goal: String,
    pub planning_ms: f64,
    pub sorties: Vec<PlannedRun>,
    /// The sortie shown, from 0.
    pub selected: usize,
    /// No campaign of `instance` takes fewer sorties, or less time.
    pub fewest_sorties: usize,
    pub makespan_bound_s: f64,
}

impl CampaignRun {
    /// The campaign `solved` of `instance` (the copy that was planned), its sorties
    /// rebuilt as runs and checked; the first is selected.
    pub fn new(instance: Instance, solved: CampaignSolved) -> Self {
        let of = solved.campaign.sorties.len();
        let sorties = sortie_instances(&instance, &solved.campaign)
            .into_iter()
            .zip(&solved.campaign.sorties)
            .enumerate()
            .map(|(k, (left, plan))| {
                let (solution, _) = index_plan(&left, plan);
                let planning_ms = plan.metrics.as_ref().map_or(0.0, |m| m.planning_ms);
                let run = PlannedRun::new(
                    left,
                    Solved {
                        planner: solved.campaign.planner.clone(),
                        fell_back_from: solved.fell_back_from.clone(),
                        solution,
                        planning_ms,
                    },
                );
                PlannedRun {
                    sortie: Some(Sortie { k: k + 1, of }),
                    ..run
                }
            })
            .collect::<Vec<PlannedRun>>();
        // The totals from the sorties' own evaluations: each is checked once.
        let evaluations = sorties.iter().map(|run| &run.evaluation);
        CampaignRun {
            fewest_sorties: solved.fewest_sorties,
            makespan_bound_s: makespan_bound_given_s(
                &instance,
                solved.campaign.turnaround_s,
                solved.fewest_sorties,
            ),
            metrics: campaign_metrics(&instance, solved.campaign.turnaround_s, evaluations),
            feasible: sorties.iter().all(|run| run.evaluation.feasible),
            goal: solved.goal,
            planning_ms: solved.planning_ms,
            sorties,
            selected: 0,
            campaign: solved.campaign,
            instance,
        }
    }

    /// The sortie shown.
    pub fn shown(&self) -> Option<&PlannedRun> {
        self.sorties.get(self.selected)
    }

    /// The status-line sentence once the campaign is planned.
    pub fn summary(&self) -> String {
        let m = &self.metrics;
        let done = m.restored();
        let fell_back = match self.sorties.first().and_then(|s| s.fell_back_from.as_ref()) {
            Some(chosen) => {
                format!(", instead of {chosen}: the learned policy could not be loaded")
            }
            None => String::new(),
        };
        format!(
            "Campaign of {} sorties with {} in {} ms: {done}, makespan {}{fell_back}",
            m.sorties,
            self.campaign.planner,
            grouped(self.planning_ms, 0),
            units::duration(m.makespan_s)
        )
    }

    /// What the campaign panel says of the bounds: how near the fewest sorties and the
    /// shortest makespan it is.
    pub fn bounds_line(&self) -> String {
        let complete = self.metrics.circles >= self.metrics.eligible_circles;
        let sorties = match self.fewest_sorties {
            usize::MAX => {
                return "No sortie can restore anything with this fleet's battery and payload."
                    .to_string()
            }
            n if n == self.metrics.sorties && complete => {
                format!("The fewest sorties possible ({n})")
            }
            n => format!("No campaign takes fewer than {n} sorties"),
        };
        format!(
            "{sorties}; none takes less than {} (the fleet's share of the hover, with the turnarounds).",
            units::duration(self.makespan_bound_s)
        )
    }

    /// One tab per sortie, as the campaign panel lists them.
    pub fn tabs(&self) -> Vec<SortieTab> {
        self.sorties
            .iter()
            .enumerate()
            .map(|(index, run)| {
                let m = &run.evaluation.metrics;
                SortieTab {
                    index,
                    label: format!("Sortie {}", index + 1),
                    detail: format!(
                        "{} circles, longest mission {}",
                        grouped(m.circles as f64, 0),
                        units::duration(m.longest_mission_s())
                    ),
                    objective: m.objective,
                    circles: m.circles,
                    selected: index == self.selected,
                }
            })
            .collect()
    }

    /// The file name of the campaign's `sward-campaign/1` export.
    pub fn file_name(&self) -> String {
        format!(
            "{}-{}.campaign.json",
            file_name_safe(&self.instance.name),
            file_name_safe(&self.campaign.planner)
        )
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

/// `scenario` as it is planned: a copy with `fleet_size` UAVs, checked.
pub fn fleet_instance(scenario: &Instance, fleet_size: usize) -> Result<Instance, String> {
    let mut instance = scenario.clone();
    instance.fleet.uavs = fleet_size;
    instance.check().map_err(|e| format!("Cannot plan: {e}"))?;
    Ok(instance)
}

/// Plans `scenario` with `fleet_size` UAVs on this thread, with the core's planners (a
/// learned choice falls back as without its policy): where the planning worker could not
/// start.
pub fn plan_here(
    scenario: &Instance,
    fleet_size: usize,
    requested: &str,
    now_ms: &dyn Fn() -> f64,
) -> Result<PlannedRun, String> {
    let instance = fleet_instance(scenario, fleet_size)?;
    let solved = solve_instance(
        &instance,
        requested,
        PolicyPhase::Failed,
        &core_planners,
        now_ms,
    )?;
    Ok(PlannedRun::new(instance, solved))
}

/// Plans a campaign of `scenario` with `fleet_size` UAVs on this thread, with the core's
/// planners at their own budgets: where the planning worker could not start.
pub fn plan_campaign_here(
    scenario: &Instance,
    fleet_size: usize,
    requested: &str,
    turnaround_s: f64,
    now_ms: &dyn Fn() -> f64,
) -> Result<CampaignRun, String> {
    let instance = fleet_instance(scenario, fleet_size)?;
    // The proof of the fewest sorties kept short: this thread is the page's.
    let proof_spent = clock_from_first_reading(now_ms, CAMPAIGN_PROOF_S);
    let solved = solve_campaign(
        &instance,
        requested,
        PolicyPhase::Failed,
        turnaround_s,
        &core_planners,
        now_ms,
        &|_| {},
        &Deadline::new(&proof_spent),
    )?;
    Ok(CampaignRun::new(instance, solved))
}

/// A test clock a millisecond on at each reading, so that the campaign proof's time ends
/// whatever the machine.
#[cfg(test)]
pub(crate) fn ticking_ms() -> impl Fn() -> f64 {
    let ms = std::cell::Cell::new(0.0);
    move || {
        ms.set(ms.get() + 1.0);
        ms.get()
    }
}

/// The longest turnaround the page takes between two sorties, in minutes.
pub const MOST_TURNAROUND_MIN: f64 = sward_core::campaign::MOST_TURNAROUND_S / 60.0;

/// Reads the "Turnaround (min)" field: minutes from 0 to [`MOST_TURNAROUND_MIN`], as
/// seconds.
pub fn parse_turnaround_min(text: &str) -> Result<f64, String> {
    let minutes: f64 = text
        .trim()
        .parse()
        .map_err(|_| ())
        .and_then(|m: f64| {
            if m.is_finite() && (0.0..=MOST_TURNAROUND_MIN).contains(&m) {
                Ok(m)
            } else {
                Err(())
            }
        })
        .map_err(|_| {
            format!(
                "Turnaround: {:?} is not a number of minutes from 0 to {MOST_TURNAROUND_MIN:.0}",
                text.trim()
            )
        })?;
    Ok(minutes * 60.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use sward_policy::planners::is_learned;
    use sward_worker::solve::FALLBACK_PLANNER;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use crate::state::commands::demo_instance as demo;

    /// A campaign of the demo arrives as one run per sortie, each a feasible plan of what
    /// the sorties before it left; the first is shown, and the sentences and file names
    /// say which sortie a run is.
    #[test]
    fn a_campaign_arrives_as_a_run_per_sortie() {
        let campaign =
            plan_campaign_here(&demo(), 4, "greedy", 600.0, &ticking_ms()).expect("plans");
        assert!(campaign.feasible);
        let n = campaign.sorties.len();
        assert!(n >= 2 && n == campaign.metrics.sorties, "{n} sorties");
        for (k, run) in campaign.sorties.iter().enumerate() {
            assert_eq!(run.sortie, Some(Sortie { k: k + 1, of: n }));
            assert!(run.evaluation.feasible, "sortie {}", k + 1);
            assert!(sward_core::evaluate(&run.instance, &run.plan).feasible);
        }
        assert_eq!(campaign.sorties[0].instance, campaign.instance);
        let first_regions = campaign.instance.regions.len();
        assert!(campaign.sorties[n - 1].instance.regions.len() < first_regions);
        let circles: u64 = campaign
            .sorties
            .iter()
            .map(|run| run.evaluation.metrics.circles)
            .sum();
        assert_eq!(circles, campaign.metrics.circles);
        assert_eq!(campaign.metrics.circles, campaign.metrics.eligible_circles);
        assert_eq!(campaign.shown(), campaign.sorties.first());
        let summary = campaign.summary();
        assert!(
            summary.starts_with(&format!("Campaign of {n} sorties with greedy in "))
                && summary.contains(" ms: every eligible circle restored, makespan "),
            "{summary}"
        );
        assert!(campaign.sorties[1]
            .summary()
            .starts_with(&format!("Sortie 2 of {n}, planned with greedy in ")));
        assert_eq!(
            campaign.sorties[1].export_file_name(),
            "U4-R60-wmix-s7-agras-t40-greedy-sortie2.geojson"
        );
        assert_eq!(
            campaign.file_name(),
            "U4-R60-wmix-s7-agras-t40-greedy.campaign.json"
        );
        assert!(campaign.metrics.makespan_s >= campaign.makespan_bound_s);
        assert!(campaign.metrics.sorties >= campaign.fewest_sorties);
        assert!(campaign.bounds_line().contains("none takes less than "));
        let last = &campaign.sorties[n - 1];
        let in_built = last.solution_in(&campaign.instance);
        for (route, built_route) in last.solution.iter().zip(&in_built) {
            assert_eq!(route.len(), built_route.len(), "no stop is lost");
            for (stop, built) in route.iter().zip(built_route) {
                let (site, circles) = (stop.region, stop.circles);
                let (built_site, built_circles) = (built.region, built.circles);
                assert_eq!(
                    last.instance.regions[site].id,
                    campaign.instance.regions[built_site].id
                );
                assert_eq!(circles, built_circles);
            }
        }
        assert_eq!(
            campaign.sorties[0].solution_in(&campaign.instance),
            campaign.sorties[0].solution
        );
        let tabs = campaign.tabs();
        assert_eq!(tabs.len(), n);
        assert_eq!(
            (tabs[0].label.as_str(), tabs[0].selected),
            ("Sortie 1", true)
        );
        assert!(!tabs[1].selected && tabs[1].detail.contains(" circles, longest mission "));
        assert_eq!(tabs.iter().map(|t| t.circles).sum::<u64>(), circles);
    }

    /// "Turnaround (min)" takes minutes from 0 to a day, as seconds, and refuses the rest
    /// in one line.
    #[test]
    fn turnaround_takes_minutes_and_refuses_the_rest() {
        assert_eq!(parse_turnaround_min(" 10 "), Ok(600.0));
        assert_eq!(parse_turnaround_min("0"), Ok(0.0));
        for bad in ["", "x", "-1", "1441", "NaN"] {
            let error = parse_turnaround_min(bad).expect_err(bad);
            assert!(
                error.starts_with("Turnaround: ") && !error.contains('\n'),
                "{error}"
            );
        }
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
        let run = plan_here(&demo(), 3, "greedy", &clock).expect("plans");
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
    fn the_page_offers_the_core_planners_then_the_learned_ones() {
        let entries: Vec<&PlannerInfo> = planner_entries().collect();
        let names: Vec<&str> = entries.iter().map(|e| e.name).collect();
        assert_eq!(
            names,
            [
                "greedy",
                "chapbilm",
                "kc",
                "kc+ls",
                "sisr",
                "best",
                "bfprl",
                "kc-bfprl-raw",
                "kc-bfprl",
                "mapdp",
                "mapdp+ls",
                "camp"
            ]
        );
        assert!(entries.iter().all(|e| e.needs_model == is_learned(e.name)));
        assert!(names.contains(&FALLBACK_PLANNER) && !is_learned(FALLBACK_PLANNER));
        assert!(names.contains(&DEFAULT_PLANNER) && !is_learned(DEFAULT_PLANNER));
        assert!(searches(DEFAULT_PLANNER) && searches("kc+ls") && !searches("greedy"));
    }

    /// "Think for" takes seconds from 0 to the most, and refuses the rest in one line.
    #[test]
    fn think_for_takes_seconds_and_refuses_the_rest() {
        assert_eq!(parse_think_for(" 2.5 "), Ok(2.5));
        assert_eq!(parse_think_for("0"), Ok(0.0));
        for bad in ["", "abc", "-1", "601", "NaN", "inf"] {
            let error = parse_think_for(bad).expect_err(bad);
            assert!(
                error.starts_with("Think for: ") && !error.contains('\n'),
                "{error}"
            );
        }
    }

    /// "Prove for" takes seconds within its range, and refuses the rest in one line.
    #[test]
    fn prove_for_takes_seconds_and_refuses_the_rest() {
        assert_eq!(parse_prove_for(" 2 "), Ok(2.0));
        assert_eq!(parse_prove_for("600"), Ok(600.0));
        for bad in ["", "0", "0.1", "-1", "601", "NaN", "inf", "ten"] {
            let error = parse_prove_for(bad).expect_err(bad);
            assert!(
                error.starts_with("Prove for: ")
                    && error.ends_with("from 0.5 to 600")
                    && !error.contains('\n'),
                "{error}"
            );
        }
    }

    /// A Plan with a searching planner thinks for the time set; a re-plan after an edit
    /// for at most a second; a planner that does not search, or "think for" 0, gets no
    /// limit (its own budget).
    #[test]
    fn the_time_limit_follows_think_for_and_the_planner() {
        assert_eq!(time_limit_for("best", 3.0, false), Some(3.0));
        assert_eq!(time_limit_for("best", 3.0, true), Some(AUTO_REPLAN_LIMIT_S));
        assert_eq!(time_limit_for("kc+ls", 0.5, true), Some(0.5));
        assert_eq!(time_limit_for("best", 0.0, false), None);
        assert_eq!(time_limit_for("greedy", 3.0, false), None);
    }

    #[test]
    fn a_learned_choice_without_its_policy_falls_back_and_says_so() {
        let run = plan_here(&demo(), 2, "kc-bfprl", &|| 0.0).expect("falls back");
        assert_eq!(run.planner, FALLBACK_PLANNER);
        assert_eq!(run.fell_back_from.as_deref(), Some("kc-bfprl"));
        assert_eq!(
            run.summary(),
            "Planned with kc+ls in 0.0 ms, instead of kc-bfprl: the learned policy could not be loaded"
        );
        assert_eq!(
            run.export_file_name(),
            "U4-R60-wmix-s7-agras-t40-kc+ls.geojson"
        );
        assert!(sward_core::evaluate(&run.instance, &run.plan).feasible);
    }

    #[test]
    fn a_run_rebuilt_from_what_the_worker_sends_is_the_same_run() {
        let instance = fleet_instance(&demo(), 2).expect("checks");
        let solved = solve_instance(
            &instance,
            "kc",
            PolicyPhase::Loaded,
            &core_planners,
            &|| 0.0,
        )
        .expect("plans");
        let sent = sward_worker::protocol::encode(&solved);
        let received: Solved = sward_worker::protocol::decode(&sent).expect("decodes");
        let here = plan_here(&demo(), 2, "kc", &|| 0.0).expect("plans");
        assert_eq!(PlannedRun::new(instance, received), here);
    }

    /// A plan that meets the proven bound is marked optimal; the demo's is not.
    #[test]
    fn a_run_that_meets_the_bound_is_proven_optimal() {
        let text = r#"{"format":"sward-instance/1","name":"two","fleet":{"uavs":1,"energy_j":1e6,"payload_kg":5},
            "regions":[{"id":"a","x":30,"y":0,"degradation":0.5,"circles":1},
                       {"id":"b","x":0,"y":30,"degradation":0.7,"circles":1}]}"#;
        let small = Instance::from_json(text).expect("loads").instance;
        let run = plan_here(&small, 1, "greedy", &|| 0.0).expect("plans");
        assert_eq!(run.plan.routes[0].stops.len(), 2, "both regions are served");
        assert!(run.proven_optimal(), "bound {}", run.bound);
        let demo_run = plan_here(&demo(), 2, "greedy", &|| 0.0).expect("plans");
        assert!(!demo_run.proven_optimal());
    }

    /// A bound the worker proved replaces the Lagrangian one only where it proves more,
    /// and the status line says how it ended and where the plan stands against it.
    #[test]
    fn a_proved_bound_is_kept_only_where_it_proves_more() {
        let run = plan_here(&demo(), 2, "greedy", &|| 0.0).expect("plans");
        assert_eq!(bound_method_label(&run.bound_method), "Lagrangian");
        let objective = run.evaluation.metrics.objective;
        let proved = |bound: f64, converged: bool| Proved {
            bound,
            method: sward_core::bound::cg::METHOD.to_string(),
            converged,
            too_large: false,
            ms: 1234.4,
        };
        let looser = run.clone().with_proved(&proved(run.bound + 1.0, false));
        assert_eq!(
            (looser.bound, looser.bound_method.as_str()),
            (run.bound, "lagrangian-lp")
        );
        let tighter = run.clone().with_proved(&proved(objective * 1.01, false));
        assert_eq!(tighter.bound, objective * 1.01);
        assert_eq!(
            bound_method_label(&tighter.bound_method),
            "column generation"
        );
        assert_eq!(
            tighter.proved_summary(&proved(objective * 1.01, false)),
            format!(
                "Column generation stopped before converging after 1,234 ms: the plan is 0.99 % below the bound {:.2} (column generation)",
                objective * 1.01
            )
        );
        let met = run.clone().with_proved(&proved(objective, true));
        assert!(met.proven_optimal());
        assert!(met
            .proved_summary(&proved(objective, true))
            .starts_with("Column generation converged after 1,234 ms: the plan is proven optimal"));
        // A field beyond the column generation's size keeps its Lagrangian bound, and
        // the line says why rather than "stopped before converging after 0 ms".
        let skipped = Proved {
            too_large: true,
            method: sward_core::bound::LAGRANGIAN_METHOD.to_string(),
            ..proved(run.bound, false)
        };
        assert!(run
            .clone()
            .with_proved(&skipped)
            .proved_summary(&skipped)
            .starts_with("Column generation takes at most 5,000 regions in reach, and this field has more: the plan is "));
    }

    #[test]
    fn a_bad_fleet_is_refused_before_planning() {
        let mut scenario = demo();
        scenario.fleet.energy_j = -1.0;
        let error = fleet_instance(&scenario, 2).expect_err("refused");
        assert!(error.starts_with("Cannot plan: "), "{error}");
    }

    #[test]
    fn an_unknown_planner_is_an_error_not_a_panic() {
        let err = plan_here(&demo(), 2, "nonesuch", &|| 0.0).expect_err("refused");
        assert!(err.contains("unknown planner"), "{err}");
    }

    #[test]
    fn export_file_name_joins_instance_and_planner() {
        let mut run = plan_here(&demo(), 1, "greedy", &|| 0.0).expect("plans");
        assert_eq!(
            run.export_file_name(),
            "U4-R60-wmix-s7-agras-t40-greedy.geojson"
        );
        run.instance.name = "field 7/north".to_string();
        assert_eq!(run.export_file_name(), "field_7_north-greedy.geojson");
        run.planner = "greedy+ls".to_string();
        assert_eq!(run.export_file_name(), "field_7_north-greedy+ls.geojson");
    }
}
