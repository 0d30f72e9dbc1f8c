//! The scenario grid: one configuration's instances planned by every planner, each plan
//! checked by the evaluator, and the means per configuration and per planner.

use std::time::Instant;

use anyhow::{anyhow, bail, Result};
use indicatif::ProgressBar;
use sward_core::planner::{self, Budget, Deadline, PlanContext};
use sward_core::{evaluate, Instance, Problem};
use sward_policy::decode::registry;
use sward_policy::Models;

/// One configuration of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Config {
    pub(super) uavs: usize,
    pub(super) regions: usize,
    pub(super) workload: Option<u32>,
}

impl Config {
    pub(super) fn name(&self) -> String {
        match self.workload {
            Some(w) => format!("U{}-R{}-w{w}", self.uavs, self.regions),
            None => format!("U{}-R{}-wmix", self.uavs, self.regions),
        }
    }
}

/// One column of the report: a planner, at a time limit where one is given (searching
/// planners only: the others do the same work at any limit).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    pub(super) planner: String,
    pub(super) time_limit_s: Option<f64>,
}

impl Entry {
    /// The column's name: the planner's, with `@SECONDS s` for a time limit (`kc+ls@1s`).
    pub(super) fn label(&self) -> String {
        match self.time_limit_s {
            Some(t) => format!("{}@{t}s", self.planner),
            None => self.planner.clone(),
        }
    }
}

/// The report's columns: each planner once, and each searching planner once per time
/// limit where `limits` are given.
pub(super) fn entries(planners: &[String], limits: &[f64]) -> Result<Vec<Entry>> {
    let registry = registry();
    let mut out = Vec::new();
    for name in planners {
        let searches = registry.get(name)?.info().searches;
        if searches && !limits.is_empty() {
            out.extend(limits.iter().map(|&t| Entry {
                planner: name.clone(),
                time_limit_s: Some(t),
            }));
        } else {
            out.push(Entry {
                planner: name.clone(),
                time_limit_s: None,
            });
        }
    }
    Ok(out)
}

/// One planner run on one instance.
#[derive(Debug, Clone)]
pub(super) struct Run {
    pub(super) objective: f64,
    pub(super) circles: u64,
    pub(super) regions_served: usize,
    pub(super) time_ms: f64,
    pub(super) energy_efficiency: f64,
    pub(super) length_m: f64,
}

/// Every planner's run on one instance, with the instance's bound.
#[derive(Debug, Clone)]
pub(super) struct InstanceResult {
    pub(super) name: String,
    pub(super) seed: u64,
    pub(super) circles_on_offer: u64,
    pub(super) bound: f64,
    pub(super) bound_method: String,
    /// In the order of the planners.
    pub(super) runs: Vec<Run>,
}

/// A planner's means over the instances of one configuration.
#[derive(Debug, Clone, Default)]
pub(super) struct Agg {
    pub(super) objective: f64,
    pub(super) circles: f64,
    pub(super) time_ms: f64,
    /// (best mean objective − mean objective) / best mean objective, %.
    pub(super) gap_best_pct: f64,
    /// Mean over instances of (bound − objective) / bound, %.
    pub(super) gap_bound_pct: f64,
    pub(super) energy_efficiency: f64,
    pub(super) length_m: f64,
    pub(super) best: bool,
}

#[derive(Debug, Clone)]
pub(super) struct ConfigResult {
    pub(super) config: Config,
    pub(super) bound: f64,
    pub(super) aggs: Vec<Agg>,
    pub(super) instances: Vec<InstanceResult>,
}

/// A planner's summary over all configurations.
#[derive(Debug, Clone, Default)]
pub(super) struct Summary {
    pub(super) objective: f64,
    pub(super) gap_best_pct: f64,
    pub(super) gap_bound_pct: f64,
    pub(super) time_ms: f64,
    pub(super) wins: usize,
}

/// Runs every entry's planner on one instance (a time-limited one searching until its
/// limit, on this thread's clock), checks each plan and records its metrics.
pub(super) fn run_instance(
    instance: &Instance,
    planners: &[Entry],
    seed: u64,
    budget: Budget,
    bound_time_limit: Option<f64>,
    policy: Option<&Models>,
    progress: &ProgressBar,
) -> Result<InstanceResult> {
    let problem = Problem::new(instance);
    let mut bound = sward_core::bound::upper_bound(&problem);
    let mut plans = Vec::new();
    let mut options = PlanContext {
        budget,
        ..PlanContext::seeded(seed)
    };
    if let Some(policy) = policy {
        options = options.with_models(policy);
    }
    let registry = registry();
    let mut runs = Vec::with_capacity(planners.len());
    for entry in planners {
        let name = &entry.planner;
        let start = Instant::now();
        // The core reads no clock: the deadline is the share of the limit spent.
        let spent = |limit: f64| move || start.elapsed().as_secs_f64() / limit;
        let clock = entry.time_limit_s.map(spent);
        let mut ctx = options;
        if let Some(clock) = &clock {
            ctx.deadline = Deadline::new(clock);
            ctx.budget.iterations = Budget::UNTIL_DEADLINE;
        }
        let solution = registry
            .solve(name, &problem, &ctx)
            .map_err(|e| anyhow!("planner {name} on instance {}: {e}", instance.name))?;
        let time_ms = start.elapsed().as_secs_f64() * 1e3;
        let plan = planner::to_plan(&problem, name, &solution, time_ms);
        let evaluation = evaluate(instance, &plan);
        if !evaluation.feasible {
            bail!(
                "planner {name} produced an infeasible plan on instance {} ({}); please report this",
                instance.name,
                evaluation
                    .violations
                    .first()
                    .map_or_else(String::new, |v| v.to_string())
            );
        }
        plans.push(solution);
        let m = evaluation.metrics;
        if m.objective > bound.bound * (1.0 + 1e-9) + 1e-9 {
            progress.suspend(|| {
                eprintln!(
                    "sward: note: bench: planner {name} on {} scores {} over the proven bound {} ({}); please report this",
                    instance.name, m.objective, bound.bound, bound.method
                )
            });
        }
        runs.push(Run {
            objective: m.objective,
            circles: m.circles,
            regions_served: m.regions_served,
            time_ms,
            energy_efficiency: m.energy_efficiency,
            length_m: m.length_m,
        });
        progress.inc(1);
    }
    if let Some(limit) = bound_time_limit {
        // The column generation, seeded with every plan of the run, on this thread's clock.
        let start = Instant::now();
        let clock = move || start.elapsed().as_secs_f64() / limit;
        bound = sward_core::bound::column_generation_bound(
            &problem,
            &plans,
            &sward_core::bound::cg::Options::default(),
            &Deadline::new(&clock),
        )
        .0;
        for run in &runs {
            if run.objective > bound.bound * (1.0 + 1e-9) + 1e-9 {
                bail!(
                    "a plan on instance {} scores {} over the column-generation bound {}; please report this",
                    instance.name,
                    run.objective,
                    bound.bound
                );
            }
        }
    }
    let circles_on_offer = instance.regions.iter().map(|r| r.circles as u64).sum();
    Ok(InstanceResult {
        name: instance.name.clone(),
        seed,
        circles_on_offer,
        bound: bound.bound,
        bound_method: bound.method.to_string(),
        runs,
    })
}

pub(super) fn gap_pct(reference: f64, value: f64) -> f64 {
    sward_core::bound::gap(reference, value) * 100.0
}

pub(super) fn is_best(value: f64, best: f64) -> bool {
    value >= best - 1e-9 * best.abs().max(1.0)
}

pub(super) fn mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 {
        0.0
    } else {
        sum / n as f64
    }
}

pub(super) fn aggregate(
    config: Config,
    instances: Vec<InstanceResult>,
    planners: usize,
) -> ConfigResult {
    let mut aggs: Vec<Agg> = (0..planners)
        .map(|p| {
            let runs = || instances.iter().map(move |i| (&i.runs[p], i.bound));
            Agg {
                objective: mean(runs().map(|(r, _)| r.objective)),
                circles: mean(runs().map(|(r, _)| r.circles as f64)),
                time_ms: mean(runs().map(|(r, _)| r.time_ms)),
                gap_bound_pct: mean(runs().map(|(r, b)| gap_pct(b, r.objective))),
                energy_efficiency: mean(runs().map(|(r, _)| r.energy_efficiency)),
                length_m: mean(runs().map(|(r, _)| r.length_m)),
                ..Agg::default()
            }
        })
        .collect();
    let best = aggs
        .iter()
        .map(|a| a.objective)
        .fold(f64::NEG_INFINITY, f64::max);
    for a in &mut aggs {
        a.gap_best_pct = gap_pct(best, a.objective).max(0.0);
        a.best = is_best(a.objective, best);
    }
    ConfigResult {
        config,
        bound: mean(instances.iter().map(|i| i.bound)),
        aggs,
        instances,
    }
}

pub(super) fn summarize(results: &[ConfigResult], planners: usize) -> Vec<Summary> {
    (0..planners)
        .map(|p| Summary {
            objective: mean(results.iter().map(|r| r.aggs[p].objective)),
            gap_best_pct: mean(results.iter().map(|r| r.aggs[p].gap_best_pct)),
            gap_bound_pct: mean(results.iter().map(|r| r.aggs[p].gap_bound_pct)),
            time_ms: mean(results.iter().map(|r| r.aggs[p].time_ms)),
            wins: results.iter().filter(|r| r.aggs[p].best).count(),
        })
        .collect()
}
