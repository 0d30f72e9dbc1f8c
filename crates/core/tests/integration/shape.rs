//! Polygon geometry of drawn regions: areas, centroids, orientation, the checks that
//! refuse a polygon, the circles a region offers and the split of large regions into cells.
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use sward_core::shape;
use sward_core::shape::{
    area_m2, centroid, circle_area_m2, circles_for_area, counter_clockwise, dedup_ring,
    is_counter_clockwise, signed_area2, split_into_cells, validate, CellRule, ShapeError,
    DEFAULT_MAX_CIRCLES_PER_CELL,
};

const R: f64 = 5.0;

fn rect(x0: f64, y0: f64, w: f64, h: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h]]
}

/// An L: the 80 x 80 square without its top-right 40 x 40 quarter (area 4800 m²).
fn ell() -> Vec<[f64; 2]> {
    vec![
        [0.0, 0.0],
        [80.0, 0.0],
        [80.0, 40.0],
        [40.0, 40.0],
        [40.0, 80.0],
        [0.0, 80.0],
    ]
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Areas of a rectangle, a triangle and an L, in either orientation.
#[test]
fn areas_of_simple_shapes() {
    assert_eq!(area_m2(&rect(3.0, -2.0, 10.0, 4.0)), 40.0);
    assert_eq!(area_m2(&[[0.0, 0.0], [6.0, 0.0], [0.0, 3.0]]), 9.0);
    assert_eq!(area_m2(&ell()), 4800.0);
    let mut clockwise = ell();
    clockwise.reverse();
    assert_eq!(area_m2(&clockwise), 4800.0);
    assert_eq!(signed_area2(&clockwise), -9600.0);
    assert_eq!(area_m2(&[]), 0.0);
}

/// A small square 10 km from the depot keeps its area to the last digits.
#[test]
fn area_far_from_the_depot_is_precise() {
    let far = rect(10_000.123, -9_999.877, 0.5, 0.25);
    assert!(close(area_m2(&far), 0.125, 1e-12), "{}", area_m2(&far));
}

/// A region drawn clockwise leaves the GeoJSON export counter-clockwise and closed (RFC
/// 7946 3.1.6): its exterior ring's orientation by a shoelace sum over longitude and
/// latitude computed here, not by `shape`'s own.
#[test]
fn the_export_turns_a_clockwise_ring_counter_clockwise() {
    let mut clockwise = ell();
    clockwise.reverse();
    let field = serde_json::json!({
        "format": "sward-instance/1", "name": "one L", "origin": {"lon": 119.7, "lat": 49.2},
        "fleet": {"uavs": 1, "energy_j": 2e6, "payload_kg": 20},
        "regions": [{"id": "L", "x": 30, "y": 30, "degradation": 0.5, "circles": 6,
                     "polygon": clockwise}],
    });
    let instance = sward_core::Instance::from_json(&field.to_string())
        .expect("the field loads")
        .instance;
    let plan = sward_core::Plan {
        format: sward_core::plan::PLAN_FORMAT.to_string(),
        instance: instance.name.clone(),
        planner: "none".to_string(),
        routes: vec![sward_core::Route::new(0, vec![])],
        metrics: None,
    };
    let text = sward_core::geojson_export::export_string(&instance, &plan, None).expect("exports");
    let collection: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let features = collection["features"].as_array().expect("features");
    let region = features
        .iter()
        .find(|f| f["properties"]["kind"] == "region")
        .expect("the region");
    assert_eq!(region["geometry"]["type"], "Polygon");
    let ring: Vec<[f64; 2]> = region["geometry"]["coordinates"][0]
        .as_array()
        .expect("an exterior ring")
        .iter()
        .map(|p| [p[0].as_f64().expect("lon"), p[1].as_f64().expect("lat")])
        .collect();
    assert_eq!(ring.len(), clockwise.len() + 1, "every vertex, and closed");
    assert_eq!(ring.first(), ring.last(), "closed");
    // About the first vertex, so that the products stay small beside the degrees.
    let [x0, y0] = ring[0];
    let twice_area: f64 = ring
        .windows(2)
        .map(|w| (w[0][0] - x0) * (w[1][1] - y0) - (w[1][0] - x0) * (w[0][1] - y0))
        .sum();
    assert!(twice_area > 0.0, "counter-clockwise: {twice_area}");
}

/// Orientation: counter-clockwise is positive, and `counter_clockwise` reverses only a
/// clockwise ring.
#[test]
fn orientation_helpers() {
    let ccw = rect(0.0, 0.0, 2.0, 1.0);
    assert!(is_counter_clockwise(&ccw));
    assert_eq!(counter_clockwise(&ccw), ccw);
    let mut cw = ccw.clone();
    cw.reverse();
    assert!(!is_counter_clockwise(&cw));
    assert_eq!(
        counter_clockwise(&cw),
        ccw,
        "reversing a reversed ring restores it"
    );
    assert!(is_counter_clockwise(&counter_clockwise(&cw)));
}

/// Centroids: the middle of a rectangle, the mean of a triangle's vertices, and the
/// L's area centroid, which is not the mean of its vertices.
#[test]
fn centroids() {
    assert_eq!(centroid(&rect(10.0, 20.0, 4.0, 6.0)), [12.0, 23.0]);
    let [x, y] = centroid(&[[0.0, 0.0], [6.0, 0.0], [0.0, 3.0]]);
    assert!(close(x, 2.0, 1e-12) && close(y, 1.0, 1e-12));
    // Three 40 x 40 squares at (20, 20), (60, 20), (20, 60): the mean is (100/3, 100/3).
    let [x, y] = centroid(&ell());
    assert!(
        close(x, 100.0 / 3.0, 1e-9) && close(y, 100.0 / 3.0, 1e-9),
        "{x} {y}"
    );
    let mut cw = ell();
    cw.reverse();
    let [xc, yc] = centroid(&cw);
    assert!(close(xc, x, 1e-9) && close(yc, y, 1e-9));
}

/// A polygon of zero area gets the mean of its vertices; an empty one gets NaN.
#[test]
fn degenerate_centroid_falls_back_to_the_vertex_mean() {
    assert_eq!(centroid(&[[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]]), [2.0, 0.0]);
    assert!(centroid(&[]).iter().all(|v| v.is_nan()));
}

/// Repeated and closing vertices collapse.
#[test]
fn dedup_ring_drops_repeats_and_the_closing_vertex() {
    let ring = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]];
    assert_eq!(dedup_ring(&ring), vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]);
}

/// A rectangle, an L, and a closed ring with a repeated vertex all pass.
#[test]
fn good_polygons_validate() {
    validate(&rect(0.0, 0.0, 20.0, 20.0), R).expect("a square");
    validate(&ell(), R).expect("an L");
    let mut closed = rect(0.0, 0.0, 20.0, 20.0);
    closed.insert(1, closed[0]);
    closed.push(closed[0]);
    validate(&closed, R).expect("repeats are tolerated");
}

/// Fewer than three distinct vertices are refused, even when more are listed.
#[test]
fn too_few_vertices_are_refused() {
    let e = validate(&[[0.0, 0.0], [50.0, 0.0], [0.0, 0.0], [50.0, 0.0]], R).expect_err("2");
    assert_eq!(e, ShapeError::TooFewVertices { distinct: 2 });
    assert_eq!(
        e.to_string(),
        "the polygon has 2 distinct vertices; a region needs at least 3"
    );
}

/// A NaN or infinite coordinate is refused, naming the vertex from 1.
#[test]
fn non_finite_coordinates_are_refused() {
    let mut poly = rect(0.0, 0.0, 20.0, 20.0);
    poly[2][1] = f64::NAN;
    assert_eq!(validate(&poly, R), Err(ShapeError::NotFinite { vertex: 3 }));
    poly[2][1] = f64::INFINITY;
    assert_eq!(
        validate(&poly, R).expect_err("inf").to_string(),
        "vertex 3 has a coordinate that is not a finite number"
    );
}

/// A bow-tie crosses itself; the message names both edges by their vertices.
#[test]
fn bow_tie_is_refused() {
    let bow = [[0.0, 0.0], [40.0, 40.0], [40.0, 0.0], [0.0, 40.0]];
    let e = validate(&bow, R).expect_err("bow-tie");
    assert_eq!(
        e.to_string(),
        "the polygon crosses itself between vertices 1–2 and 3–4"
    );
}

/// The crossing of the closing edge names it as "n–1".
#[test]
fn crossing_of_the_closing_edge_is_named() {
    let poly = [
        [0.0, 0.0],
        [40.0, 0.0],
        [40.0, 40.0],
        [20.0, -10.0],
        [0.0, 40.0],
    ];
    let e = validate(&poly, R).expect_err("crossing");
    assert!(e.to_string().contains("crosses itself"), "{e}");
    let zig = [
        [0.0, 0.0],
        [40.0, 0.0],
        [0.0, 20.0],
        [40.0, 40.0],
        [0.0, 40.0],
        [30.0, 20.0],
    ];
    let e = validate(&zig, R).expect_err("crossing");
    assert!(e.to_string().contains("6–1"), "{e}");
}

/// A vertex that lands on another edge touches it, which is refused as well.
#[test]
fn touching_edges_are_refused() {
    // Vertex 4 (40, 0) lies on the edge 1–2.
    let poly = [
        [0.0, 0.0],
        [80.0, 0.0],
        [80.0, 40.0],
        [40.0, 0.0],
        [0.0, 40.0],
    ];
    let e = validate(&poly, R).expect_err("touching");
    assert!(
        matches!(e, ShapeError::SelfIntersecting { touching: true, .. }),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .starts_with("the polygon touches itself between vertices"),
        "{e}"
    );
}

/// An edge that runs back along the previous one is refused as folding back.
#[test]
fn folding_back_is_refused() {
    let spike = [
        [0.0, 0.0],
        [40.0, 0.0],
        [80.0, 0.0],
        [60.0, 0.0],
        [40.0, 40.0],
    ];
    assert_eq!(
        validate(&spike, R),
        Err(ShapeError::FoldsBack { vertex: 3 })
    );
}

/// A polygon with less area than one circle is refused, with both areas in the message.
#[test]
fn too_small_polygons_are_refused() {
    let e = validate(&rect(0.0, 0.0, 8.0, 8.0), R).expect_err("64 m²");
    assert_eq!(
        e.to_string(),
        "the polygon covers 64.0 m², less than one seeding circle (78.5 m² at radius 5 m)"
    );
    validate(&rect(0.0, 0.0, 9.0, 9.0), R).expect("81 m² holds one circle");
    assert!(matches!(
        validate(&rect(0.0, 0.0, 9.0, 9.0), 0.0),
        Err(ShapeError::BadRadius { .. })
    ));
}

/// Circles are the floor of area over circle area, at least 1, saturating.
#[test]
fn circles_for_area_floors_and_saturates() {
    let a = circle_area_m2(R);
    assert_eq!(circles_for_area(20.0 * a, R), 20);
    assert_eq!(circles_for_area(20.999 * a, R), 20);
    assert_eq!(circles_for_area(1600.0, R), 20); // 1600 / 78.54 = 20.4
    assert_eq!(circles_for_area(10.0, R), 1, "never 0");
    assert_eq!(circles_for_area(0.0, R), 1);
    assert_eq!(circles_for_area(f64::NAN, R), 1);
    assert_eq!(circles_for_area(-5.0, R), 1);
    assert_eq!(circles_for_area(1600.0, 0.0), 1);
    assert_eq!(circles_for_area(1e30, R), u32::MAX);
}

/// Each cell offers at most `max` circles, there are as few as the rule allows, and their
/// areas sum to the region's.
fn assert_cells(polygon: &[[f64; 2]], max: u32, cells: &[Vec<[f64; 2]>]) {
    let whole = area_m2(polygon);
    let sum: f64 = cells.iter().map(|c| area_m2(c)).sum();
    assert!(close(sum, whole, 1e-9 * whole), "{sum} vs {whole}");
    let expected = CellRule {
        max_circles_per_cell: max,
    }
    .cells_for_area(whole, R);
    assert_eq!(cells.len() as u32, expected);
    for cell in cells {
        assert!(circles_for_area(area_m2(cell), R) <= max, "{cell:?}");
        assert_eq!(
            signed_area2(cell) > 0.0,
            signed_area2(polygon) > 0.0,
            "orientation kept"
        );
    }
}

/// A region within the maximum comes back whole, as given.
#[test]
fn a_small_region_is_not_split() {
    let poly = rect(0.0, 0.0, 40.0, 40.0); // 20 circles
    assert_eq!(split_into_cells(&poly, 35, R), vec![poly.clone()]);
    assert_eq!(split_into_cells(&poly, 20, R), vec![poly]);
}

/// A 100 x 100 m square (127 circles) becomes 4 valid cells of at most 35 circles.
#[test]
fn a_large_square_splits_into_equal_cells() {
    let poly = rect(0.0, 0.0, 100.0, 100.0);
    let cells = split_into_cells(&poly, 35, R);
    assert_cells(&poly, 35, &cells);
    assert_eq!(cells.len(), 4);
    for cell in &cells {
        assert!(close(area_m2(cell), 2500.0, 1e-6), "{}", area_m2(cell));
        validate(cell, R).expect("convex cells are simple");
    }
}

/// A long strip is cut across its length, into an odd number of cells.
#[test]
fn a_strip_is_cut_across_its_longer_side() {
    let poly = rect(0.0, 0.0, 1000.0, 20.0); // 20000 m², 254 circles: 8 cells of <= 35
    let cells = split_into_cells(&poly, 35, R);
    assert_cells(&poly, 35, &cells);
    for cell in &cells {
        let ys: Vec<f64> = cell.iter().map(|p| p[1]).collect();
        assert!(
            ys.contains(&0.0) && ys.contains(&20.0),
            "each cell spans the strip"
        );
    }
    let cells = split_into_cells(&poly, 100, R); // 3 cells
    assert_cells(&poly, 100, &cells);
}

/// A concave L splits with areas summing to the whole, clockwise input included.
#[test]
fn a_concave_region_splits_with_areas_summing_up() {
    for max in [1, 7, 20, 35] {
        assert_cells(&ell(), max, &split_into_cells(&ell(), max, R));
        let mut cw = ell();
        cw.reverse();
        assert_cells(&cw, max, &split_into_cells(&cw, max, R));
    }
}

/// A maximum of 0 counts as 1 circle per cell.
#[test]
fn a_zero_maximum_counts_as_one() {
    let poly = rect(0.0, 0.0, 20.0, 20.0); // 5 circles
    assert_eq!(split_into_cells(&poly, 0, R).len(), 5);
}

/// The default rule is the paper's largest workload, described in one line.
#[test]
fn cell_rule_default_and_description() {
    let rule = CellRule::default();
    assert_eq!(rule.max_circles_per_cell, DEFAULT_MAX_CIRCLES_PER_CELL);
    assert_eq!(rule.max_circles_per_cell, 35);
    let text = rule.describe();
    assert!(text.contains("more than 35 seeding circles"), "{text}");
    assert!(!text.contains('\n'));
    assert!(CellRule {
        max_circles_per_cell: 1
    }
    .describe()
    .contains("at most 1 circle each"));
    assert_eq!(rule.split(&ell(), R), split_into_cells(&ell(), 35, R));
}

proptest! {
    /// Random rectangles, rotated and placed anywhere, split into valid cells within the
    /// maximum whose areas sum to the rectangle's.
    #[test]
    fn random_rectangles_split_into_valid_cells(
        w in 10.0f64..400.0,
        h in 10.0f64..400.0,
        x0 in -5000.0f64..5000.0,
        y0 in -5000.0f64..5000.0,
        turn in 0.0f64..std::f64::consts::PI,
        max in 1u32..60,
    ) {
        let (s, c) = turn.sin_cos();
        let poly: Vec<[f64; 2]> = [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
            .iter()
            .map(|&[x, y]| [x0 + c * x - s * y, y0 + s * x + c * y])
            .collect();
        prop_assume!(area_m2(&poly) >= circle_area_m2(R));
        let cells = split_into_cells(&poly, max, R);
        let whole = area_m2(&poly);
        let sum: f64 = cells.iter().map(|c| area_m2(c)).sum();
        prop_assert!((sum - whole).abs() <= 1e-9 * whole, "{} vs {}", sum, whole);
        let expected = CellRule { max_circles_per_cell: max }.cells_for_area(whole, R);
        prop_assert_eq!(cells.len() as u32, expected);
        for cell in &cells {
            prop_assert!(circles_for_area(area_m2(cell), R) <= max);
            prop_assert!(validate(cell, R).is_ok(), "{:?}: {:?}", cell, validate(cell, R));
        }
    }
}

/// An instance's region polygon of less than 0.01 m² (here about 5e-19 m², whose
/// vertices met in the exports' coordinates) is refused with its area; 0.04 m² is taken.
#[test]
fn a_degenerate_region_polygon_is_refused_by_the_reader() {
    let field = |polygon: Vec<[f64; 2]>| {
        serde_json::json!({
            "format": "sward-instance/1", "name": "speck",
            "fleet": {"uavs": 1, "energy_j": 2e6, "payload_kg": 20},
            "regions": [{"id": "s", "x": 0, "y": 0, "degradation": 0.5, "circles": 1,
                         "polygon": polygon}],
        })
        .to_string()
    };
    let speck = rect(0.0, 0.0, 1e-9, 5e-10);
    let error = sward_core::Instance::from_json(&field(speck))
        .expect_err("a speck of a polygon")
        .to_string();
    assert!(
        error.contains("the polygon's area 5e-19 m² is under the 0.01 m² a region's polygon needs"),
        "{error}"
    );
    assert!(sward_core::Instance::from_json(&field(rect(0.0, 0.0, 0.2, 0.2))).is_ok());
}

/// A zone's safety margin grows its polygon: a 10 m square by 2 m has the area of the
/// square, its four edges pushed out and a disc of 2 m at its corners (within the 2 % the
/// 22.5° arcs lose), and every new vertex lies 2 m out; an L-shape keeps its notch
/// mitred and stays simple; no margin leaves the polygon as it is.
#[test]
fn a_margin_grows_a_polygon_by_its_width() {
    let square = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let grown = shape::grown(&square, 2.0);
    let want = 100.0 + 4.0 * 10.0 * 2.0 + std::f64::consts::PI * 4.0;
    let area = shape::area_m2(&grown);
    assert!(area < want && area > 0.98 * want, "{area} against {want}");
    for [x, y] in &grown {
        let outside = (x.clamp(0.0, 10.0) - x).hypot(y.clamp(0.0, 10.0) - y);
        assert!(
            (outside - 2.0).abs() < 1e-9,
            "({x}, {y}) lies {outside} m out"
        );
    }
    shape::validate(&grown, 0.1).expect("simple");
    let notched = [
        [0.0, 0.0],
        [20.0, 0.0],
        [20.0, 10.0],
        [10.0, 10.0],
        [10.0, 20.0],
        [0.0, 20.0],
    ];
    let grown = shape::grown(&notched, 1.0);
    shape::validate(&grown, 0.1).expect("simple");
    assert!(grown.contains(&[11.0, 11.0]), "the notch's corner mitred");
    assert_eq!(shape::grown(&square, 0.0), square.to_vec());
}
