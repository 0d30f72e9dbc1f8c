//! No-fly zones and the boundary (docs/AIRSPACE.md): the leg table against an independent
//! shortest-path computation, a leg worked out by hand, every planner's plans clear of
//! the zones, the barred regions and their reasons, and the refusals of bad airspace.

use sward_core::airspace::{Airspace, NoFlyZone};
use sward_core::eval::Violation;
use sward_core::planner::{self, PlanContext};
use sward_core::problem::{Barred, Place};
use sward_core::rng::SeededRng;
use sward_core::timeline::{timeline, SegmentKind};
use sward_core::{evaluate, Instance, Point, Problem};

use crate::common::instance;

fn zone(id: &str, polygon: &[[f64; 2]]) -> NoFlyZone {
    NoFlyZone {
        id: id.into(),
        name: None,
        margin_m: None,
        polygon: polygon.to_vec(),
    }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

/// An independent reference: every vertex of every polygon a path may bend at (convex or
/// not, tangent or not), a segment clear when no piece between its meetings with the
/// polygons' edges has its middle inside a zone or outside the boundary, and
/// Floyd–Warshall over them.
mod reference {
    use sward_core::Point;

    fn inside(poly: &[Point], p: Point) -> bool {
        // Winding by crossings; a point within 1e-9 m of an edge is on it, not inside.
        let n = poly.len();
        let mut odd = false;
        for k in 0..n {
            let (a, b) = (poly[k], poly[(k + 1) % n]);
            if on_segment(p, a, b) {
                return false;
            }
            if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x) {
                odd = !odd;
            }
        }
        odd
    }

    fn on_segment(p: Point, a: Point, b: Point) -> bool {
        let (dx, dy) = (b.x - a.x, b.y - a.y);
        let l2 = dx * dx + dy * dy;
        let t = (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0);
        p.distance(Point::new(a.x + t * dx, a.y + t * dy)) <= 1e-9
    }

    /// Where segment `a b` meets the lines of the polygon's edges within both, as
    /// parameters along `a b`.
    fn meetings(poly: &[Point], a: Point, b: Point, out: &mut Vec<f64>) {
        let n = poly.len();
        let (rx, ry) = (b.x - a.x, b.y - a.y);
        for k in 0..n {
            let (c, d) = (poly[k], poly[(k + 1) % n]);
            let (sx, sy) = (d.x - c.x, d.y - c.y);
            let denom = rx * sy - ry * sx;
            if denom.abs() < 1e-12 {
                // Parallel: the edge's ends, where they lie on the segment.
                for e in [c, d] {
                    if on_segment(e, a, b) {
                        out.push(((e.x - a.x) * rx + (e.y - a.y) * ry) / (rx * rx + ry * ry));
                    }
                }
                continue;
            }
            let t = ((c.x - a.x) * sy - (c.y - a.y) * sx) / denom;
            let u = ((c.x - a.x) * ry - (c.y - a.y) * rx) / denom;
            if (-1e-12..=1.0 + 1e-12).contains(&t) && (-1e-12..=1.0 + 1e-12).contains(&u) {
                out.push(t.clamp(0.0, 1.0));
            }
        }
    }

    pub fn clear(zones: &[Vec<Point>], boundary: Option<&[Point]>, a: Point, b: Point) -> bool {
        let mut ts = vec![0.0, 1.0];
        for z in zones {
            meetings(z, a, b, &mut ts);
        }
        if let Some(bd) = boundary {
            meetings(bd, a, b, &mut ts);
        }
        ts.sort_by(f64::total_cmp);
        ts.windows(2).all(|w| {
            let t = 0.5 * (w[0] + w[1]);
            let m = Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            !zones.iter().any(|z| inside(z, m))
                && boundary.is_none_or(|bd| {
                    inside(bd, m)
                        || bd
                            .iter()
                            .enumerate()
                            .any(|(k, &c)| on_segment(m, c, bd[(k + 1) % bd.len()]))
                })
        })
    }

    /// The shortest clear path lengths between every pair of `ends`.
    pub fn lengths(
        zones: &[Vec<Point>],
        boundary: Option<&[Point]>,
        ends: &[Point],
    ) -> Vec<Vec<f64>> {
        let mut nodes: Vec<Point> = ends.to_vec();
        let free = |p: Point| {
            !zones.iter().any(|z| inside(z, p))
                && boundary.is_none_or(|bd| {
                    inside(bd, p)
                        || bd
                            .iter()
                            .enumerate()
                            .any(|(k, &c)| on_segment(p, c, bd[(k + 1) % bd.len()]))
                })
        };
        for z in zones.iter().map(Vec::as_slice).chain(boundary) {
            nodes.extend(z.iter().copied().filter(|&p| free(p)));
        }
        let n = nodes.len();
        let mut d = vec![vec![f64::INFINITY; n]; n];
        for i in 0..n {
            d[i][i] = 0.0;
            for j in i + 1..n {
                if clear(zones, boundary, nodes[i], nodes[j]) {
                    d[i][j] = nodes[i].distance(nodes[j]);
                    d[j][i] = d[i][j];
                }
            }
        }
        for k in 0..n {
            for i in 0..n {
                for j in 0..n {
                    let through = d[i][k] + d[k][j];
                    if through < d[i][j] {
                        d[i][j] = through;
                    }
                }
            }
        }
        d.truncate(ends.len());
        for row in &mut d {
            row.truncate(ends.len());
        }
        d
    }
}

/// A random field of 250 m with 1 to 6 zones of 10 to 40 m (overlapping ones too) and,
/// every other seed, an L-shaped boundary; seeds whose depot falls in a zone are skipped.
fn random_field(seed: u64) -> Option<Instance> {
    let mut rng = SeededRng::new(seed);
    let regions: Vec<(f64, f64, f64, u32)> = (0..12)
        .map(|_| (rng.uniform(0.0, 250.0), rng.uniform(0.0, 250.0), 0.5, 3))
        .collect();
    let mut inst = instance(2, &regions, 1e9, 1e3, Some(Point::new(240.0, 10.0)));
    let zones = 1 + rng.index(6);
    for k in 0..zones {
        let (cx, cy) = (rng.uniform(20.0, 230.0), rng.uniform(20.0, 230.0));
        let radius = rng.uniform(10.0, 40.0);
        let count = 3 + rng.index(6);
        let mut angles: Vec<f64> = (0..count)
            .map(|_| rng.uniform(0.0, std::f64::consts::TAU))
            .collect();
        angles.sort_by(f64::total_cmp);
        let polygon: Vec<[f64; 2]> = angles
            .iter()
            .map(|a| {
                let r = radius * rng.uniform(0.5, 1.0);
                [cx + r * a.cos(), cy + r * a.sin()]
            })
            .collect();
        inst.airspace.no_fly.push(zone(&format!("z{k}"), &polygon));
    }
    if seed % 2 == 1 {
        inst.airspace.boundary = Some(vec![
            [-5.0, -5.0],
            [255.0, -5.0],
            [255.0, 120.0],
            [140.0, 120.0],
            [140.0, 255.0],
            [-5.0, 255.0],
        ]);
    }
    inst.check().ok()?;
    Some(inst)
}

/// The leg table's length of every pair of places (depot, landing, regions in reach)
/// matches the reference's all-vertex visibility graph to 1e-9, over 60 random fields
/// with overlapping zones and a boundary with a reflex corner.
#[test]
fn legs_match_an_independent_shortest_path_computation() {
    let (mut checked, mut bent, mut apart) = (0, 0, 0);
    for seed in 0..60 {
        let Some(inst) = random_field(seed) else {
            continue;
        };
        let problem = Problem::new(&inst);
        let p = |q: &[[f64; 2]]| q.iter().map(|&[x, y]| Point::new(x, y)).collect::<Vec<_>>();
        let zones: Vec<Vec<Point>> = inst.airspace.no_fly.iter().map(|z| p(&z.polygon)).collect();
        let boundary = inst.airspace.boundary.as_deref().map(p);
        let mut places = vec![Place::Depot, Place::Landing];
        places.extend(
            (0..inst.regions.len())
                .filter(|&s| {
                    problem.sites[s].barred.is_none()
                        || problem.sites[s].barred == Some(Barred::Unreachable)
                })
                .map(Place::Site),
        );
        let ends: Vec<Point> = places.iter().map(|&q| problem.at(q)).collect();
        let want = reference::lengths(&zones, boundary.as_deref(), &ends);
        for (i, &a) in places.iter().enumerate() {
            for (j, &b) in places.iter().enumerate() {
                let got = problem.leg_m(a, b);
                let w = want[i][j];
                assert!(
                    (got.is_infinite() && w.is_infinite()) || (got - w).abs() <= 1e-9 * w.max(1.0),
                    "seed {seed}: {a:?} -> {b:?}: table {got}, reference {w}"
                );
                // The corners the table gives make a clear path of that length.
                if got.is_finite() {
                    let mut path = vec![ends[i]];
                    path.extend(problem.leg_path(a, b));
                    path.push(ends[j]);
                    let length: f64 = path.windows(2).map(|w| w[0].distance(w[1])).sum();
                    assert!(
                        (length - got).abs() <= 1e-9 * got.max(1.0),
                        "seed {seed}: path {length}, leg {got}"
                    );
                    assert!(
                        path.windows(2).all(|w| reference::clear(
                            &zones,
                            boundary.as_deref(),
                            w[0],
                            w[1]
                        )),
                        "seed {seed}: {a:?} -> {b:?} crosses"
                    );
                }
                checked += 1;
                if got.is_infinite() {
                    apart += 1;
                } else if got > ends[i].distance(ends[j]) + 1e-6 {
                    bent += 1;
                }
            }
        }
    }
    // The fields test something: thousands of pairs, hundreds of them bent (the pocket
    // of `regions_the_airspace_bars_say_why` tests pairs no path joins).
    assert!(
        checked > 5_000 && bent > 300,
        "{checked} pairs, {bent} bent, {apart} apart"
    );
}

/// A wall from (100, -50) to (116, 600) between the depot and a region at (200, 0): the
/// leg goes round its two lower corners, `|(0,0)-(100,-50)| + 16 + |(116,-50)-(200,0)|`.
#[test]
fn a_leg_goes_round_a_wall_by_its_corners() {
    let mut inst = instance(1, &[(200.0, 0.0, 0.5, 1)], 1e9, 100.0, None);
    inst.airspace
        .no_fly
        .push(zone("wall", &rect(100.0, -50.0, 116.0, 600.0)));
    let problem = Problem::new(&inst);
    let want = Point::ORIGIN.distance(Point::new(100.0, -50.0))
        + 16.0
        + Point::new(116.0, -50.0).distance(Point::new(200.0, 0.0));
    assert!((problem.leg_m(Place::Depot, Place::Site(0)) - want).abs() < 1e-9);
    assert_eq!(
        problem.leg_path(Place::Depot, Place::Site(0)),
        vec![Point::new(100.0, -50.0), Point::new(116.0, -50.0)]
    );
    assert_eq!(problem.leg_path(Place::Site(0), Place::Landing).len(), 2);
    // The route's cost flies it both ways.
    let cost = problem.route_cost(&[sward_core::problem::IndexedStop::new(0, 1)]);
    assert!((cost.length_m - 2.0 * want).abs() < 1e-9);
}

/// A region in a zone, one outside the boundary and one sealed in a pocket of two
/// overlapping zones are barred with their reasons; the plans leave them out.
#[test]
fn regions_the_airspace_bars_say_why() {
    let mut inst = instance(
        1,
        &[
            (50.0, 50.0, 0.5, 2),
            (500.0, 50.0, 0.5, 2),
            (205.0, 205.0, 0.5, 2),
            (30.0, 80.0, 0.5, 2),
        ],
        1e9,
        100.0,
        None,
    );
    inst.airspace.no_fly.push(NoFlyZone {
        name: Some("110 kV line".into()),
        ..zone("powerline", &rect(40.0, 40.0, 60.0, 60.0))
    });
    // A cup and its lid, overlapping: the pocket at (205, 205) has no way out.
    inst.airspace.no_fly.push(zone(
        "cup",
        &[
            [180.0, 180.0],
            [230.0, 180.0],
            [230.0, 220.0],
            [225.0, 220.0],
            [225.0, 185.0],
            [185.0, 185.0],
            [185.0, 220.0],
            [180.0, 220.0],
        ],
    ));
    inst.airspace
        .no_fly
        .push(zone("lid", &rect(178.0, 218.0, 232.0, 226.0)));
    inst.airspace.boundary = Some(rect(-10.0, -10.0, 300.0, 300.0));
    let problem = Problem::new(&inst);
    let barred: Vec<_> = problem.sites.iter().map(|s| s.barred).collect();
    assert_eq!(
        barred,
        [
            Some(Barred::InZone(0)),
            Some(Barred::OutsideBoundary),
            Some(Barred::Unreachable),
            None
        ]
    );
    assert_eq!(
        Barred::InZone(0).reason(&inst),
        "in no-fly zone \"110 kV line\""
    );
    let solution = planner::Registry::core()
        .solve("greedy", &problem, &PlanContext::default())
        .expect("greedy plans");
    let served: Vec<usize> = solution.iter().flatten().map(|s| s.region).collect();
    assert_eq!(served, [3]);
    let unserved = sward_core::timeline::unserved_reasons(&problem, &solution);
    assert_eq!(unserved.len(), 3);
    assert!(unserved[0].1.describe(&inst).contains("110 kV line"));
    // A plan that serves the zone's region is refused with the reason.
    let mut plan = planner::to_plan(&problem, "hand", &solution, 0.0);
    plan.routes[0]
        .stops
        .insert(0, sward_core::Stop::new("r0", 1));
    plan.routes[0].legs = None;
    let e = evaluate(&inst, &plan);
    assert!(
        e.violations
            .iter()
            .any(|v| matches!(v, Violation::Airspace { region, .. } if region == "r0")),
        "{:?}",
        e.violations
    );
}

/// Every core planner's plan on a field with 10 zones is feasible, carries legs that the
/// evaluator accepts, and no piece of any leg enters a zone; a plan whose legs cut
/// through a zone, or miss one, is refused.
#[test]
fn every_planner_flies_around_the_zones() {
    let mut inst = sward_core::Scenario {
        uavs: 4,
        regions: 60,
    }
    .generate(None, 3);
    sward_core::scenario::add_no_fly(&mut inst, 10, 3);
    inst.check().expect("a generated field is sound");
    let problem = Problem::new(&inst);
    let table = problem.leg_table().expect("zones");
    let mut bends = 0;
    let mut bent_plan = None;
    for planner in planner::Registry::core().iter() {
        let name = planner.info().name;
        let solution = planner
            .solve(&problem, &PlanContext::default())
            .expect("plans");
        let plan = planner::to_plan(&problem, name, &solution, 0.0);
        let e = evaluate(&inst, &plan);
        assert!(e.feasible, "{name}: {:?}", e.violations);
        for (route, stops) in plan.routes.iter().zip(&solution) {
            let legs = route.legs.as_ref().expect("legs on a field with zones");
            assert_eq!(
                legs.len(),
                if stops.is_empty() { 0 } else { stops.len() + 1 }
            );
            bends += legs.iter().map(Vec::len).sum::<usize>();
            if bent_plan.is_none() && legs.iter().any(|c| !c.is_empty()) {
                bent_plan = Some((plan.clone(), route.uav));
            }
            for (k, stop) in stops.iter().enumerate() {
                assert!(
                    problem.sites[stop.region].barred.is_none(),
                    "{name} serves a barred region"
                );
                let from = if k == 0 {
                    Place::Depot
                } else {
                    Place::Site(stops[k - 1].region)
                };
                let mut path = vec![problem.at(from)];
                path.extend(problem.leg_path(from, Place::Site(stop.region)));
                path.push(problem.at(Place::Site(stop.region)));
                assert!(path
                    .windows(2)
                    .all(|w| table.obstacles().is_clear(w[0], w[1])));
            }
        }
    }
    assert!(
        bends > 0,
        "no leg of any plan bends: the field tests nothing"
    );
    // Legs cut straight, and one leg short.
    let (mut plan, bent) = bent_plan.expect("a bent leg");
    let mut cut = plan.clone();
    for leg in cut.routes[bent].legs.as_mut().expect("legs") {
        leg.clear();
    }
    let e = evaluate(&inst, &cut);
    assert!(
        e.violations
            .iter()
            .any(|v| matches!(v, Violation::Legs { reason, .. } if reason.contains("crosses"))),
        "{:?}",
        e.violations
    );
    plan.routes[bent].legs.as_mut().expect("legs").pop();
    let e = evaluate(&inst, &plan);
    assert!(
        e.violations
            .iter()
            .any(|v| matches!(v, Violation::Legs { reason, .. } if reason.contains("legs given"))),
        "{:?}",
        e.violations
    );
}

/// The mission clock flies a bent leg as one segment per straight piece, each ending
/// where the next begins, at the corners.
#[test]
fn the_clock_flies_round_the_corners() {
    let mut inst = instance(1, &[(200.0, 0.0, 0.5, 1)], 1e9, 100.0, None);
    inst.airspace
        .no_fly
        .push(zone("wall", &rect(100.0, -50.0, 116.0, 600.0)));
    let problem = Problem::new(&inst);
    let route = vec![sward_core::problem::IndexedStop::new(0, 1)];
    let clock = timeline(&problem, &[route]);
    let flights: Vec<_> = clock[0]
        .segments
        .iter()
        .filter(|s| s.kind == SegmentKind::Fly)
        .collect();
    assert_eq!(flights.len(), 6, "three pieces out, three home");
    assert_eq!(flights[0].to, Point::new(100.0, -50.0));
    assert_eq!(flights[1].to, Point::new(116.0, -50.0));
    for w in clock[0].segments.windows(2) {
        assert_eq!(w[0].end_s, w[1].start_s);
        assert_eq!(w[0].to, w[1].from);
    }
    let metrics = sward_core::eval::metrics_of(
        &problem,
        &[vec![sward_core::problem::IndexedStop::new(0, 1)]],
        0.0,
    );
    assert!((clock[0].end_s - metrics.uavs[0].mission_s).abs() < 1e-9);
}

/// Bad airspace is refused in one line that names the zone: a crossing ring, no area, a
/// repeated id, the depot inside a zone, a boundary that leaves the landing site out.
#[test]
fn bad_airspace_is_refused_naming_the_zone() {
    let base = instance(
        1,
        &[(50.0, 50.0, 0.5, 2)],
        1e9,
        100.0,
        Some(Point::new(80.0, 0.0)),
    );
    let cases: Vec<(Airspace, &str)> = vec![
        (
            Airspace {
                no_fly: vec![zone(
                    "bow",
                    &[[10.0, 10.0], [20.0, 20.0], [20.0, 10.0], [10.0, 20.0]],
                )],
                boundary: None,
            },
            "no-fly zone \"bow\": the polygon crosses itself",
        ),
        (
            Airspace {
                no_fly: vec![zone("flat", &[[10.0, 10.0], [20.0, 10.0], [30.0, 10.0]])],
                boundary: None,
            },
            "no-fly zone \"flat\"",
        ),
        (
            Airspace {
                no_fly: vec![
                    zone("a", &rect(10.0, 10.0, 20.0, 20.0)),
                    zone("a", &rect(30.0, 10.0, 40.0, 20.0)),
                ],
                boundary: None,
            },
            "no_fly[1]: id \"a\" is used twice",
        ),
        (
            Airspace {
                no_fly: vec![zone("home", &rect(-5.0, -5.0, 5.0, 5.0))],
                boundary: None,
            },
            "the depot (0, 0) lies inside no-fly zone \"home\"",
        ),
        (
            Airspace {
                no_fly: vec![],
                boundary: Some(rect(-10.0, -10.0, 60.0, 60.0)),
            },
            "the landing site (80, 0) lies outside the boundary",
        ),
    ];
    for (airspace, want) in cases {
        let mut inst = base.clone();
        inst.airspace = airspace;
        let err = inst.check().expect_err("refused").to_string();
        assert!(err.contains(want), "{err:?} should say {want:?}");
        assert!(!err.contains('\n'), "one line: {err:?}");
        // The reader refuses the same file.
        let text = inst.to_json();
        let read = Instance::from_json(&text).expect_err("refused").to_string();
        assert_eq!(read, err);
    }
}

/// A zone and a boundary survive the file: written only where there are any, read back
/// the same.
#[test]
fn airspace_round_trips_through_the_instance_file() {
    let mut inst = instance(1, &[(50.0, 50.0, 0.5, 2)], 1e9, 100.0, None);
    assert!(
        !inst.to_json().contains("no_fly"),
        "an open field writes no airspace"
    );
    inst.airspace.no_fly.push(NoFlyZone {
        name: Some("tree row".into()),
        margin_m: Some(5.0),
        ..zone("trees", &rect(10.0, 10.0, 20.0, 90.0))
    });
    inst.airspace.boundary = Some(rect(-10.0, -10.0, 100.0, 100.0));
    let back = Instance::from_json(&inst.to_json())
        .expect("reads")
        .instance;
    assert_eq!(back, inst);
}

/// The learned planners' observation stays finite on a field whose regions the airspace
/// bars (no leg reaches a region inside a zone: its distance feature is the straight
/// line, and its node is masked), and it reads the legs round the zones for the others.
#[test]
fn the_observation_is_finite_where_no_leg_reaches() {
    let mut inst = instance(
        2,
        &[(50.0, 50.0, 0.5, 2), (200.0, 0.0, 0.5, 2)],
        1e9,
        100.0,
        None,
    );
    inst.airspace
        .no_fly
        .push(zone("pond", &rect(40.0, 40.0, 60.0, 60.0)));
    inst.airspace
        .no_fly
        .push(zone("wall", &rect(100.0, -50.0, 116.0, 600.0)));
    let problem = Problem::new(&inst);
    assert_eq!(problem.sites[0].barred, Some(Barred::InZone(0)));
    let fleet = sward_core::env::fleet::FleetEnv::new(&problem, Default::default());
    let o = fleet.observe();
    assert!(o
        .static_features
        .iter()
        .chain(&o.dynamic)
        .chain(&o.context)
        .all(|v| v.is_finite()));
    let single = sward_core::env::SingleUavEnv::new(&problem, &[0, 1], Default::default());
    let o = single.observe();
    assert!(o.nodes.iter().all(|v| v.is_finite()));
    // Node 2 (region 1): its distance is the leg round the wall, not the straight line.
    let features = sward_core::env::NODE_FEATURES;
    let scale = 200.0;
    let leg = problem.leg_m(Place::Depot, Place::Site(1));
    assert!(leg > 200.0 + 1.0);
    assert!((f64::from(o.nodes[2 * features + features - 1]) - leg / scale).abs() < 1e-5);
    assert!(!o.mask[1], "the barred region is masked");
}

/// A stop seeds no circle inside a no-fly zone: the rule's points of a region half under
/// a zone all lie outside it (docs/FIELD.md's points, docs/AIRSPACE.md), and a plan whose
/// own point lies inside is refused with the zone's name.
#[test]
fn no_circle_is_seeded_inside_a_zone() {
    let square = rect(0.0, 100.0, 60.0, 160.0);
    let mut inst = instance(1, &[(30.0, 130.0, 0.5, 12)], 1e9, 100.0, None);
    inst.regions[0].polygon = Some(square);
    // The zone covers the region's eastern half, its position (30, 130) on the edge.
    inst.airspace.no_fly.push(NoFlyZone {
        name: Some("orchard".into()),
        ..zone("orchard", &rect(30.0, 90.0, 80.0, 170.0))
    });
    let problem = Problem::new(&inst);
    assert_eq!(problem.sites[0].barred, None);
    let points = problem.stop_points(0, 12);
    assert_eq!(points.len(), 12);
    let obstacles = problem.leg_table().expect("zones").obstacles();
    assert!(points.iter().all(|&p| obstacles.is_free(p)), "{points:?}");
    let solution = vec![vec![sward_core::problem::IndexedStop::new(0, 12)]];
    let mut plan = planner::to_plan(&problem, "hand", &solution, 0.0);
    assert!(evaluate(&inst, &plan).feasible);
    plan.routes[0].stops[0].points[0] = [50.0, 130.0];
    let e = evaluate(&inst, &plan);
    assert!(
        e.violations.iter().any(|v| matches!(v, Violation::Points { reason, .. } if reason.contains("no-fly zone \"orchard\""))),
        "{:?}",
        e.violations
    );
}
