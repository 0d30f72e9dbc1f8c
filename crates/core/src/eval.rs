//! The evaluator and validator: every metric of docs/MODEL.md for a plan, and every violated
//! constraint (not only the first), computed with [`Problem::route_cost`].

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

pub use crate::metrics::{Metrics, UavMetrics};
use crate::model::{Instance, Point};
use crate::plan::Plan;
use crate::problem::{IndexedStop, Place, Problem};
use crate::sum::ExactSum;

/// One violated constraint of a plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Violation {
    RouteCount {
        expected: usize,
        found: usize,
    },
    UavIndex {
        position: usize,
        uav: usize,
    },
    UnknownRegion {
        uav: usize,
        region: String,
    },
    RepeatedRegion {
        region: String,
        first_uav: usize,
        uav: usize,
    },
    CirclesOutOfRange {
        uav: usize,
        region: String,
        circles: u32,
        max: u32,
    },
    IneligibleRegion {
        uav: usize,
        region: String,
        degradation: f64,
    },
    Payload {
        uav: usize,
        load_kg: f64,
        capacity_kg: f64,
    },
    Energy {
        uav: usize,
        energy_j: f64,
        capacity_j: f64,
    },
    /// A stop's `points` break docs/FIELD.md's rules (how many, where, how far apart).
    Points {
        uav: usize,
        region: String,
        reason: String,
    },
    /// A stop at a region the airspace bars (docs/AIRSPACE.md): inside a no-fly zone,
    /// outside the boundary, or joined to the depot and the landing site by no path.
    Airspace {
        uav: usize,
        region: String,
        reason: String,
    },
    /// A route's `legs` disagree with the shortest legs (how many, their lengths, a piece
    /// through a zone or out of the boundary).
    Legs {
        uav: usize,
        reason: String,
    },
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::RouteCount { expected, found } => {
                write!(f, "the plan has {found} routes, the fleet {expected} UAVs")
            }
            Violation::UavIndex { position, uav } => write!(
                f,
                "routes[{position}] is for uav {uav}: each uav 0..m needs exactly one route"
            ),
            Violation::UnknownRegion { uav, region } => {
                write!(f, "uav {uav} visits unknown region {region:?}")
            }
            Violation::RepeatedRegion { region, first_uav, uav } => write!(
                f,
                "region {region:?} is visited again by uav {uav} (first by uav {first_uav})"
            ),
            Violation::CirclesOutOfRange { uav, region, circles, max } => write!(
                f,
                "uav {uav} seeds {circles} circles in region {region:?}, which allows 1 to {max}"
            ),
            Violation::IneligibleRegion { uav, region, degradation } => write!(
                f,
                "uav {uav} serves region {region:?} of degradation {degradation}, outside [0.3, 0.8]"
            ),
            Violation::Payload { uav, load_kg, capacity_kg } => write!(
                f,
                "uav {uav} takes off with {load_kg} kg of seed, over its {capacity_kg} kg payload"
            ),
            Violation::Energy { uav, energy_j, capacity_j } => write!(
                f,
                "uav {uav} needs {energy_j} J, over its {capacity_j} J battery"
            ),
            Violation::Points { uav, region, reason }
            | Violation::Airspace { uav, region, reason } => {
                write!(f, "uav {uav} at region {region:?}: {reason}")
            }
            Violation::Legs { uav, reason } => write!(f, "uav {uav}'s legs: {reason}"),
        }
    }
}

/// What the evaluator found: metrics (over the stops it could resolve) and violations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    pub feasible: bool,
    pub violations: Vec<Violation>,
    pub metrics: Metrics,
}

/// Resolves a plan's stops to site indices, recording what cannot be resolved.
pub fn index_plan(instance: &Instance, plan: &Plan) -> (Vec<Vec<IndexedStop>>, Vec<Violation>) {
    let m = instance.fleet.uavs;
    let by_id: BTreeMap<&str, usize> = instance
        .regions
        .iter()
        .enumerate()
        .map(|(i, r)| (r.id.as_str(), i))
        .collect();
    let mut violations = Vec::new();
    if plan.routes.len() != m {
        violations.push(Violation::RouteCount {
            expected: m,
            found: plan.routes.len(),
        });
    }
    let mut routes: Vec<Vec<IndexedStop>> = vec![Vec::new(); m];
    let mut seen_uav = vec![false; m];
    let mut served_by: BTreeMap<usize, usize> = BTreeMap::new();
    for (position, route) in plan.routes.iter().enumerate() {
        let uav = route.uav;
        if uav >= m || seen_uav[uav] {
            violations.push(Violation::UavIndex { position, uav });
            continue;
        }
        seen_uav[uav] = true;
        for stop in &route.stops {
            let Some(&site) = by_id.get(stop.region.as_str()) else {
                violations.push(Violation::UnknownRegion {
                    uav,
                    region: stop.region.clone(),
                });
                continue;
            };
            let region = &instance.regions[site];
            if let Some(&first_uav) = served_by.get(&site) {
                violations.push(Violation::RepeatedRegion {
                    region: stop.region.clone(),
                    first_uav,
                    uav,
                });
            } else {
                served_by.insert(site, uav);
            }
            if stop.circles == 0 || stop.circles > region.circles {
                violations.push(Violation::CirclesOutOfRange {
                    uav,
                    region: stop.region.clone(),
                    circles: stop.circles,
                    max: region.circles,
                });
            }
            if !region.is_eligible() {
                violations.push(Violation::IneligibleRegion {
                    uav,
                    region: stop.region.clone(),
                    degradation: region.degradation,
                });
            }
            routes[uav].push(IndexedStop::new(site, stop.circles));
        }
    }
    (routes, violations)
}

/// Evaluates a plan against an instance: every metric, every violated constraint.
pub fn evaluate(instance: &Instance, plan: &Plan) -> Evaluation {
    evaluate_on(&Problem::new(instance), plan)
}

/// [`evaluate`] on an instance already indexed, for a caller that needs the problem
/// for more than the evaluation (the page's planning result).
pub fn evaluate_on(problem: &Problem, plan: &Plan) -> Evaluation {
    let (routes, mut violations) = index_plan(problem.instance, plan);
    let planning_ms = plan.metrics.as_ref().map_or(0.0, |m| m.planning_ms);
    let points = plan_points(problem, plan, &routes, &mut violations);
    if violations.is_empty() {
        violations.extend(leg_problems(problem, plan, &routes));
    }
    evaluate_over(problem, &routes, &points, violations, planning_ms)
}

/// The relative difference a plan's leg may have from the shortest one's length
/// (docs/AIRSPACE.md).
pub const LEG_RTOL: f64 = 1e-6;

/// What is wrong with the `legs` the plan's routes carry, if any: one entry per leg and a
/// corner list per leg, each leg as long as the shortest (to [`LEG_RTOL`]) and clear of
/// the zones and the boundary.
fn leg_problems(problem: &Problem, plan: &Plan, routes: &[Vec<IndexedStop>]) -> Vec<Violation> {
    let mut out = Vec::new();
    for route in &plan.routes {
        let (Some(legs), Some(stops)) = (&route.legs, routes.get(route.uav)) else {
            continue;
        };
        let uav = route.uav;
        let want = if stops.is_empty() { 0 } else { stops.len() + 1 };
        if legs.len() != want {
            out.push(Violation::Legs {
                uav,
                reason: format!("{} legs given, the route has {want}", legs.len()),
            });
            continue;
        }
        let places: Vec<Place> = std::iter::once(Place::Depot)
            .chain(stops.iter().map(|s| Place::Site(s.region)))
            .chain(std::iter::once(Place::Landing))
            .collect();
        for (k, (ends, corners)) in places.windows(2).zip(legs).enumerate() {
            let mut path = vec![problem.at(ends[0])];
            path.extend(corners.iter().map(|&[x, y]| Point::new(x, y)));
            path.push(problem.at(ends[1]));
            let given: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
            let shortest = problem.leg_m(ends[0], ends[1]);
            let clear = problem
                .leg_table()
                .is_none_or(|t| path.windows(2).all(|w| t.obstacles().is_clear(w[0], w[1])));
            let reason = if !clear {
                Some("crosses a no-fly zone or leaves the boundary".to_string())
            } else if (given - shortest).abs() > LEG_RTOL * shortest.max(1.0) {
                Some(format!(
                    "is {} m long, the shortest {} m",
                    crate::error::short_number(given),
                    crate::error::short_number(shortest)
                ))
            } else {
                None
            };
            if let Some(reason) = reason {
                out.push(Violation::Legs {
                    uav,
                    reason: format!("leg {k} {reason}"),
                });
            }
        }
    }
    out
}

/// [`crate::stop_points::of_plan`], its bad points as [`Violation::Points`].
pub fn plan_points(
    problem: &Problem,
    plan: &Plan,
    routes: &[Vec<IndexedStop>],
    violations: &mut Vec<Violation>,
) -> crate::stop_points::StopPoints {
    let mut bad = Vec::new();
    let points = crate::stop_points::of_plan(problem, plan, routes, &mut bad);
    violations.extend(bad.into_iter().map(|b| Violation::Points {
        uav: b.uav,
        region: b.region,
        reason: b.reason,
    }));
    points
}

/// [`evaluate_indexed`] with each stop's points ([`crate::stop_points::of_plan`]): in the
/// physical model a plan's own points are charged as given.
pub fn evaluate_over(
    problem: &Problem,
    routes: &[Vec<IndexedStop>],
    points: &crate::stop_points::StopPoints,
    violations: Vec<Violation>,
    planning_ms: f64,
) -> Evaluation {
    let metrics = metrics_over(problem, routes, points.patterns(), planning_ms);
    judge(problem, routes, metrics, violations)
}

/// [`evaluate_on`] of a plan already indexed ([`index_plan`]'s routes and violations),
/// for a caller that needs the routes too (the exports).
pub fn evaluate_indexed(
    problem: &Problem,
    routes: &[Vec<IndexedStop>],
    violations: Vec<Violation>,
    planning_ms: f64,
) -> Evaluation {
    let metrics = metrics_of(problem, routes, planning_ms);
    judge(problem, routes, metrics, violations)
}

/// The evaluation of routes whose metrics are known: the payload and energy limits.
fn judge(
    problem: &Problem,
    routes: &[Vec<IndexedStop>],
    metrics: Metrics,
    mut violations: Vec<Violation>,
) -> Evaluation {
    for (uav, (route, um)) in routes.iter().zip(&metrics.uavs).enumerate() {
        if route.is_empty() {
            continue;
        }
        for stop in route {
            if let Some(barred) = problem.sites[stop.region].barred {
                violations.push(Violation::Airspace {
                    uav,
                    region: problem.instance.regions[stop.region].id.clone(),
                    reason: barred.reason(problem.instance),
                });
            }
        }
        if !problem.payload_fits(um.payload_kg) {
            violations.push(Violation::Payload {
                uav,
                load_kg: um.payload_kg,
                capacity_kg: problem.payload_kg,
            });
        }
        if !problem.energy_fits(um.energy_j) {
            violations.push(Violation::Energy {
                uav,
                energy_j: um.energy_j,
                capacity_j: problem.energy_j,
            });
        }
    }
    Evaluation {
        feasible: violations.is_empty(),
        violations,
        metrics,
    }
}

/// The metrics of indexed routes (one per UAV).
pub fn metrics_of(problem: &Problem, routes: &[Vec<IndexedStop>], planning_ms: f64) -> Metrics {
    metrics_over(problem, routes, None, planning_ms)
}

/// [`metrics_of`] with each stop's path over its circles given (`patterns[uav][k]`,
/// metres), where a plan's own points differ from the rule's.
fn metrics_over(
    problem: &Problem,
    routes: &[Vec<IndexedStop>],
    patterns: Option<&[Vec<f64>]>,
    planning_ms: f64,
) -> Metrics {
    let physics = &problem.instance.physics;
    let mut uavs = Vec::with_capacity(routes.len());
    // Compensated sums: a feasible plan's objective never exceeds a proven bound for
    // want of the rounding of a running sum (crate::sum).
    let [mut objective, mut length, mut task, mut total] = [ExactSum::default(); 4];
    let mut circles = 0u64;
    let mut served = 0;
    for (uav, route) in routes.iter().enumerate() {
        let given = patterns.and_then(|p| p.get(uav)).map(Vec::as_slice);
        let cost = problem.walk_route_over(route.iter().copied(), given, |_| ());
        let route_circles = cost.circles;
        let mut route_sum = ExactSum::default();
        for &IndexedStop { region, circles: n } in route {
            let term = problem.sites[region].weight * f64::from(n);
            route_sum.add(term);
            objective.add(term);
        }
        let route_objective = route_sum.value();
        circles += route_circles;
        length.add(cost.length_m);
        task.add(cost.task_j);
        total.add(cost.energy_j);
        served += route.len();
        uavs.push(UavMetrics {
            energy_j: cost.energy_j,
            energy_left_j: problem.energy_j - cost.energy_j,
            payload_kg: cost.load_kg,
            mission_s: problem.mission_s(&cost),
            length_m: cost.length_m,
            circles: route_circles,
            objective: route_objective,
            stops: route.len(),
        });
    }
    let r = physics.circle_radius_m;
    let (objective, length, task, total) = (
        objective.value(),
        length.value(),
        task.value(),
        total.value(),
    );
    Metrics {
        objective,
        circles,
        area_m2: circles as f64 * std::f64::consts::PI * r * r,
        length_m: length,
        energy_efficiency: if total > 0.0 { task / total } else { 0.0 },
        task_energy_j: task,
        total_energy_j: total,
        regions_served: served,
        circles_on_offer: problem
            .instance
            .regions
            .iter()
            .filter(|r| r.is_eligible())
            .map(|r| r.circles as u64)
            .sum(),
        planning_ms,
        uavs,
    }
}
