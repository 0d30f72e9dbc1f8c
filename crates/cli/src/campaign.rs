//! `sward campaign`: sorties planned until every eligible circle is restored (docs/FIELD.md's
//! campaign, a `sward-campaign/1`), each goal tried as a whole campaign, then how few
//! sorties any campaign could take, proven within `--bound-time-limit`.

use std::time::Instant;

use anyhow::{bail, Result};
use sward_core::campaign::{
    fewest_sorties_bound, fewest_sorties_proven, makespan_bound_given_s, plan_campaign,
    unreachable_circles, CampaignMetrics, CampaignOptions, PlannedCampaign, SortieGoal,
    MOST_TURNAROUND_S,
};
use sward_core::planner::Deadline;
use sward_core::{units, Instance};

use crate::args::parse_time_limit;
use crate::io::{read_instance, write_text};
use crate::planning::{PlanArgs, Planning};

#[derive(clap::Args, Debug)]
pub struct Args {
    instance: String,
    #[command(flatten)]
    planning: PlanArgs,
    /// Stop after this many sorties, done or not.
    #[arg(long, default_value_t = sward_core::campaign::DEFAULT_MAX_SORTIES)]
    max_sorties: usize,
    /// Seconds between two sorties (batteries swapped, hoppers refilled).
    #[arg(long, value_name = "SECONDS", default_value_t = sward_core::campaign::DEFAULT_TURNAROUND_S, allow_hyphen_values = true)]
    turnaround: f64,
    /// What each sortie maximises while it cannot finish the field: objective (the
    /// ecological weights), circles, seed, or all (each tried as a whole campaign, the
    /// one with the fewest sorties, then the shortest makespan, kept).
    #[arg(long, default_value = "all")]
    goal: String,
    /// Where the payload and batteries allow fewer sorties than the campaign takes,
    /// prove for at most SECONDS by column generation over the sorties' routes how
    /// many no campaign can do without.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0, value_parser = parse_time_limit, allow_hyphen_values = true)]
    bound_time_limit: f64,
    #[arg(short, long, default_value = "-")]
    output: String,
}

/// The goals `--goal` names: one, or every goal.
fn goals(goal: &str) -> Result<Vec<SortieGoal>> {
    Ok(match goal {
        "all" => SortieGoal::ALL.to_vec(),
        one => vec![SortieGoal::from_name(one).map_err(|_| {
            anyhow::anyhow!("--goal {one:?} is not a goal: choose objective, circles, seed or all")
        })?],
    })
}

pub fn run(args: Args) -> Result<()> {
    if !(args.turnaround.is_finite() && (0.0..=MOST_TURNAROUND_S).contains(&args.turnaround)) {
        bail!(
            "--turnaround {} is not a time from 0 to {MOST_TURNAROUND_S} s (a day)",
            sward_core::error::short_number(args.turnaround)
        );
    }
    if args.max_sorties == 0 {
        bail!("--max-sorties 0 plans nothing: give at least 1");
    }
    let goals = goals(&args.goal)?;
    let planning = Planning::new(args.planning)?;
    let instance = read_instance(&args.instance)?;
    let options = CampaignOptions {
        max_sorties: args.max_sorties,
        turnaround_s: args.turnaround,
        goals,
        ..CampaignOptions::default()
    };
    let planned = plan_campaign(&instance, &planning.args.planner, &options, |left, _| {
        planning.plan(left).map(|(plan, _)| plan)
    })?;
    write_text(&args.output, &planned.campaign.to_json())?;
    report_goals(&planned);
    if let Some(m) = &planned.campaign.metrics {
        eprintln!(
            "sward: campaign of {} sorties with {}: {}, objective {:.2}, makespan {}",
            m.sorties,
            planning.args.planner,
            m.restored(),
            m.objective,
            units::duration(m.makespan_s)
        );
        report_fewest(
            &instance,
            &planned,
            m,
            args.bound_time_limit,
            args.turnaround,
        );
    }
    Ok(())
}

/// Each goal's campaign, where more than one was tried, and which was kept.
fn report_goals(planned: &PlannedCampaign) {
    if planned.tried.len() < 2 {
        return;
    }
    for (tried, m) in &planned.tried {
        eprintln!(
            "sward: goal {}: {} sorties, {} of {} circles, makespan {}{}",
            tried.name(),
            m.sorties,
            units::grouped(m.circles as f64, 0),
            units::grouped(m.eligible_circles as f64, 0),
            units::duration(m.makespan_s),
            if *tried == planned.goal {
                " (kept)"
            } else {
                ""
            }
        );
    }
}

/// How few sorties any campaign takes: the payload-and-batteries bound, raised by column
/// generation within `limit` seconds (`--bound-time-limit`) where it falls short of the
/// campaign.
fn report_fewest(
    instance: &Instance,
    planned: &PlannedCampaign,
    m: &CampaignMetrics,
    limit: f64,
    turnaround: f64,
) {
    let (unreachable, regions) = unreachable_circles(instance);
    if unreachable > 0 {
        let shown: Vec<&str> = regions.iter().copied().take(5).collect();
        eprintln!(
            "sward: {unreachable} eligible circles in {} region{} ({}{}) lie beyond every UAV's reach (a flight to one of their circles and on to the landing takes more than a battery or the payload): no campaign restores them",
            regions.len(),
            if regions.len() == 1 { "" } else { "s" },
            shown.join(", "),
            if regions.len() > shown.len() { ", ..." } else { "" }
        );
    }
    let simple = fewest_sorties_bound(instance);
    if !(1..usize::MAX).contains(&simple) {
        return;
    }
    if simple < m.sorties || m.circles < m.eligible_circles {
        eprintln!(
            "sward: proving how few sorties any campaign takes, by column generation for up to {limit} s (--bound-time-limit)"
        );
    }
    let start = Instant::now();
    let clock = move || start.elapsed().as_secs_f64() / limit;
    let proven = fewest_sorties_proven(
        instance,
        &planned.campaign,
        &sward_core::bound::cg::Options::default(),
        &Deadline::new(&clock),
    );
    let fewest = proven.at_least;
    let seconds = start.elapsed().as_secs_f64();
    let complete = m.circles >= m.eligible_circles;
    let how = if fewest > simple {
        format!("column generation over the sorties' routes, {seconds:.1} s")
    } else if fewest < m.sorties || !complete {
        format!("payload and batteries; column generation proved no more in {seconds:.1} s")
    } else {
        "payload and batteries".to_string()
    };
    let verdict = if fewest == m.sorties && complete {
        ": this campaign takes the fewest"
    } else {
        ""
    };
    let what = if unreachable > 0 {
        "restores every circle in reach in"
    } else {
        "takes"
    };
    eprintln!(
        "sward: no campaign {what} fewer than {fewest} sorties ({how}) or less than {} (hover shared by the fleet){verdict}",
        units::duration(makespan_bound_given_s(instance, turnaround, fewest))
    );
}
