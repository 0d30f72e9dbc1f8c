//! Where a plan's stops seed (docs/FIELD.md, "Missions flown as seeded"): each stop's
//! `points` as the plan gives them, checked (as many as its circles, inside its region, no
//! two closer than a circle's radius), or laid out by [`crate::pattern`]'s rule where the
//! plan gives none; and, in the physical model, the path lengths over a plan's own points
//! where they differ from the rule's, which the evaluator then charges.

use crate::model::Point;
use crate::pattern;
use crate::plan::Plan;
use crate::problem::{IndexedStop, Problem};

/// Every stop's points, per UAV and stop (in the indexed routes' order).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StopPoints {
    pub points: Vec<Vec<Vec<Point>>>,
    /// The paths over them where some differ from the rule's (physical model only).
    patterns: Option<Vec<Vec<f64>>>,
}

impl StopPoints {
    /// The rule's points of every stop of `routes`.
    pub fn by_rule(problem: &Problem, routes: &[Vec<IndexedStop>]) -> Self {
        StopPoints {
            points: routes
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|s| problem.stop_points(s.region, s.circles))
                        .collect()
                })
                .collect(),
            patterns: None,
        }
    }

    /// The paths over each stop's points, `None` when they are the rule's.
    pub fn patterns(&self) -> Option<&[Vec<f64>]> {
        self.patterns.as_deref()
    }
}

/// A stop whose given points break a rule: its UAV, its region's id and why.
#[derive(Debug, Clone, PartialEq)]
pub struct BadPoints {
    pub uav: usize,
    pub region: String,
    pub reason: String,
}

/// The points of `plan`'s stops, aligned with `routes` (`index_plan`'s, which skips stops
/// of unknown regions); a given stop's points that break a rule are reported in
/// `bad` and replaced by the rule's.
pub fn of_plan(
    problem: &Problem,
    plan: &Plan,
    routes: &[Vec<IndexedStop>],
    bad: &mut Vec<BadPoints>,
) -> StopPoints {
    let mut out = StopPoints::by_rule(problem, routes);
    let mut lengths: Vec<Vec<f64>> = Vec::new();
    let mut differ = false;
    for route in &plan.routes {
        let Some(indexed) = routes.get(route.uav) else {
            continue;
        };
        let known = route
            .stops
            .iter()
            .filter(|s| problem.instance.region(&s.region).is_some());
        for (k, (stop, &at)) in known.zip(indexed).enumerate() {
            if stop.points.is_empty() {
                continue;
            }
            let given: Vec<Point> = stop.points.iter().map(|&[x, y]| Point::new(x, y)).collect();
            // The rule's own points are the rule's, even where a polygon too small for its
            // circles sends them around its position (docs/FIELD.md).
            let ruled = &out.points[route.uav][k];
            let by_rule = given.len() == ruled.len()
                && given.iter().zip(ruled).all(|(a, b)| a.distance(*b) <= 1e-6);
            if by_rule {
                continue;
            }
            if let Some(reason) = problem_of(problem, at, &given) {
                bad.push(BadPoints {
                    uav: route.uav,
                    region: stop.region.clone(),
                    reason,
                });
                continue;
            }
            let centre = problem.pos(at.region);
            let length = pattern::path_m(centre, &given);
            if problem.is_physical() {
                let rule = problem.pattern_m(at.region, at.circles);
                if (length - rule).abs() > 1e-9 * rule.max(1.0) {
                    if lengths.is_empty() {
                        lengths = routes
                            .iter()
                            .map(|r| {
                                r.iter()
                                    .map(|s| problem.pattern_m(s.region, s.circles))
                                    .collect()
                            })
                            .collect();
                    }
                    lengths[route.uav][k] = length;
                    differ = true;
                }
            }
            out.points[route.uav][k] = given;
        }
    }
    if differ {
        out.patterns = Some(lengths);
    }
    out
}

/// What is wrong with `points` for `stop`, if anything.
fn problem_of(problem: &Problem, stop: IndexedStop, points: &[Point]) -> Option<String> {
    let r = problem.instance.physics.circle_radius_m;
    if points.len() != stop.circles as usize {
        return Some(format!(
            "{} points for its {} circles",
            points.len(),
            stop.circles
        ));
    }
    if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Some("a point is not two finite numbers".to_string());
    }
    let region = &problem.instance.regions[stop.region];
    let outside = match region.polygon.as_deref() {
        Some(polygon) => points
            .iter()
            .position(|&p| !pattern::inside(polygon, p) && distance_to_ring(polygon, p) > 1e-6),
        None => {
            // The rule's grid of spacing 2 r reaches no farther than this.
            let reach =
                2.0 * r * ((points.len() as f64).sqrt().ceil() + 1.0) * std::f64::consts::SQRT_2;
            points
                .iter()
                .position(|p| p.distance(region.position()) > reach)
        }
    };
    if let Some(k) = outside {
        return Some(format!("points[{k}] lies outside the region"));
    }
    if let Some(table) = problem.leg_table() {
        let obstacles = table.obstacles();
        if let Some(k) = points.iter().position(|&p| !obstacles.is_free(p)) {
            let zone = obstacles
                .zone_holding(points[k])
                .and_then(|z| problem.instance.airspace.no_fly.get(z));
            return Some(match zone {
                Some(zone) => format!("points[{k}] lies in no-fly zone {:?}", zone.label()),
                None => format!("points[{k}] lies outside the field's boundary"),
            });
        }
    }
    closest_pair_below(points, r * (1.0 - 1e-9)).map(|(a, b)| {
        format!("points[{a}] and points[{b}] are closer than the circle radius {r} m")
    })
}

/// Two points closer than `least`, if any: a sweep over the points sorted by x.
fn closest_pair_below(points: &[Point], least: f64) -> Option<(usize, usize)> {
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| points[a].x.total_cmp(&points[b].x));
    for (i, &a) in order.iter().enumerate() {
        for &b in &order[i + 1..] {
            if points[b].x - points[a].x >= least {
                break;
            }
            if points[a].distance(points[b]) < least {
                return Some((a.min(b), a.max(b)));
            }
        }
    }
    None
}

/// The distance from `p` to the ring's nearest edge.
fn distance_to_ring(ring: &[[f64; 2]], p: Point) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|k| {
            let a = Point::new(ring[k][0], ring[k][1]);
            let b = Point::new(ring[(k + 1) % n][0], ring[(k + 1) % n][1]);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let len2 = dx * dx + dy * dy;
            let t = if len2 > 0.0 {
                (((p.x - a.x) * dx + (p.y - a.y) * dy) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.distance(Point::new(a.x + t * dx, a.y + t * dy))
        })
        .fold(f64::INFINITY, f64::min)
}
