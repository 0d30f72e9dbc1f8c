//! Drawn regions as polygons in the depot's local frame (x east, y north, metres): area,
//! centroid and orientation, the checks that refuse a polygon no operator could mean,
//! the number of seeding circles a region offers, and the split of a large region into
//! cells that one stop can serve.
//!
//! A polygon is a slice of `[x, y]` vertices, not closed (the last vertex does not repeat
//! the first), in either orientation. Everything here is pure arithmetic on `f64`.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Twice the signed area of a ring (positive when counter-clockwise), by the shoelace
/// formula on coordinates taken relative to the first vertex, so that a small polygon far
/// from the depot loses no digits to cancellation.
pub fn signed_area2(ring: &[[f64; 2]]) -> f64 {
    let Some(&[x0, y0]) = ring.first() else {
        return 0.0;
    };
    let n = ring.len();
    (0..n)
        .map(|i| {
            let [xa, ya] = ring[i];
            let [xb, yb] = ring[(i + 1) % n];
            (xa - x0) * (yb - y0) - (xb - x0) * (ya - y0)
        })
        .sum()
}

/// The area in m² of a simple polygon, whatever its orientation.
pub fn area_m2(polygon: &[[f64; 2]]) -> f64 {
    signed_area2(polygon).abs() / 2.0
}

/// Whether the vertices run counter-clockwise (the orientation RFC 7946 asks of exterior
/// rings). A degenerate polygon of zero area is neither and gives `false`.
pub fn is_counter_clockwise(polygon: &[[f64; 2]]) -> bool {
    signed_area2(polygon) > 0.0
}

/// The polygon with its vertices counter-clockwise: a copy, reversed when it was clockwise.
pub fn counter_clockwise(polygon: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut ring = polygon.to_vec();
    if signed_area2(&ring) < 0.0 {
        ring.reverse();
    }
    ring
}

/// The area centroid of a simple polygon. A polygon of zero area (all vertices on one
/// line) has none; it gets the mean of its vertices instead. An empty slice gives NaN.
pub fn centroid(polygon: &[[f64; 2]]) -> [f64; 2] {
    let Some(&[x0, y0]) = polygon.first() else {
        return [f64::NAN, f64::NAN];
    };
    let n = polygon.len();
    let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let [xa, ya] = polygon[i];
        let [xb, yb] = polygon[(i + 1) % n];
        let (xa, ya, xb, yb) = (xa - x0, ya - y0, xb - x0, yb - y0);
        let cross = xa * yb - xb * ya;
        a2 += cross;
        cx += (xa + xb) * cross;
        cy += (ya + yb) * cross;
    }
    if a2 != 0.0 && a2.is_finite() {
        [x0 + cx / (3.0 * a2), y0 + cy / (3.0 * a2)]
    } else {
        let k = n as f64;
        let sx: f64 = polygon.iter().map(|p| p[0]).sum();
        let sy: f64 = polygon.iter().map(|p| p[1]).sum();
        [sx / k, sy / k]
    }
}

/// The polygon without repeated vertices: consecutive duplicates collapse to one, and a
/// last vertex equal to the first (a closed ring, as GeoJSON writes it) is dropped.
pub fn dedup_ring(polygon: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut ring: Vec<[f64; 2]> = Vec::with_capacity(polygon.len());
    for &p in polygon {
        if ring.last() != Some(&p) {
            ring.push(p);
        }
    }
    while ring.len() > 1 && ring.last() == ring.first() {
        ring.pop();
    }
    ring
}

/// The area of one seeding circle of radius `circle_radius_m`, `π r²`.
pub fn circle_area_m2(circle_radius_m: f64) -> f64 {
    std::f64::consts::PI * circle_radius_m * circle_radius_m
}

/// The number of unit circles `c_i` that a region of `area_m2` offers.
///
/// docs/MODEL.md says only that "a drawn polygon's `c_i` comes from its area"; the rule chosen
/// here is `floor(area / (π r²))`, at least 1: the number of circles whose total area fits
/// in the region, since seeding cells are laid side by side without overlap, and never 0,
/// since the model requires `c_i >= 1`. A negative or non-finite area, or a radius that is
/// not a positive number, gives 1 (there is nothing to count); an area of more than
/// `u32::MAX` circles counts `u32::MAX`.
pub fn circles_for_area(area_m2: f64, circle_radius_m: f64) -> u32 {
    let countable = area_m2.is_finite()
        && area_m2 >= 0.0
        && circle_radius_m.is_finite()
        && circle_radius_m > 0.0;
    if !countable {
        return 1;
    }
    // A float-to-int `as` saturates, which is the cap documented above.
    ((area_m2 / circle_area_m2(circle_radius_m)).floor() as u32).max(1)
}

/// Why a drawn polygon was refused. Each message is one line an operator understands;
/// vertex numbers count from 1 in the order the polygon was given.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ShapeError {
    #[error("vertex {vertex} has a coordinate that is not a finite number")]
    NotFinite { vertex: usize },
    #[error("the polygon has {distinct} distinct vertices; a region needs at least 3")]
    TooFewVertices { distinct: usize },
    #[error(
        "the polygon {} itself between vertices {}–{} and {}–{}",
        if *touching { "touches" } else { "crosses" },
        first[0], first[1], second[0], second[1]
    )]
    SelfIntersecting {
        /// The first edge, as its two vertex numbers.
        first: [usize; 2],
        /// The second edge, as its two vertex numbers.
        second: [usize; 2],
        /// The edges meet without crossing (a vertex on an edge, or overlapping edges).
        touching: bool,
    },
    #[error("the polygon folds back on itself at vertex {vertex}")]
    FoldsBack { vertex: usize },
    #[error(
        "the polygon covers {area_m2:.1} m², less than one seeding circle ({circle_m2:.1} m² at radius {radius_m} m)"
    )]
    TooSmall {
        area_m2: f64,
        circle_m2: f64,
        radius_m: f64,
    },
    #[error("the seeding circle radius {radius_m} m is not a positive number")]
    BadRadius { radius_m: f64 },
}

/// The sign of the turn `a → b → c`: positive left, negative right, zero collinear.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `p`, collinear with segment `a b`, lies within its bounding box.
fn within(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    a[0].min(b[0]) <= p[0]
        && p[0] <= a[0].max(b[0])
        && a[1].min(b[1]) <= p[1]
        && p[1] <= a[1].max(b[1])
}

/// How two closed segments meet: `None` when apart, `Some(false)` when they cross at an
/// interior point of both, `Some(true)` when they only touch or overlap.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> Option<bool> {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return Some(false);
    }
    let touches = (o1 == 0.0 && within(a, b, c))
        || (o2 == 0.0 && within(a, b, d))
        || (o3 == 0.0 && within(c, d, a))
        || (o4 == 0.0 && within(c, d, b));
    touches.then_some(true)
}

/// Checks that `polygon` is a region an operator could have meant: finite coordinates, at
/// least 3 distinct vertices, a simple ring (no two non-adjacent edges cross or touch, no
/// edge folds back along the previous one) and room for one seeding circle of radius
/// `circle_radius_m` (area at least `π r²`). Repeated consecutive vertices, and a last
/// vertex that repeats the first, are tolerated. The edge test is O(n²).
pub fn validate(polygon: &[[f64; 2]], circle_radius_m: f64) -> Result<(), ShapeError> {
    if !(circle_radius_m.is_finite() && circle_radius_m > 0.0) {
        return Err(ShapeError::BadRadius {
            radius_m: circle_radius_m,
        });
    }
    if let Some(k) = polygon
        .iter()
        .position(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(ShapeError::NotFinite { vertex: k + 1 });
    }
    let mut sorted = polygon.to_vec();
    sorted.sort_by(|p, q| p[0].total_cmp(&q[0]).then(p[1].total_cmp(&q[1])));
    sorted.dedup();
    if sorted.len() < 3 {
        return Err(ShapeError::TooFewVertices {
            distinct: sorted.len(),
        });
    }

    // The ring without repeated vertices, each kept vertex with its number in the input,
    // so that messages point at the vertices the operator drew.
    let mut kept: Vec<usize> = Vec::with_capacity(polygon.len());
    for (k, p) in polygon.iter().enumerate() {
        if kept.last().map(|&j| polygon[j]) != Some(*p) {
            kept.push(k);
        }
    }
    while kept.len() > 1 && kept.last().map(|&j| polygon[j]) == Some(polygon[kept[0]]) {
        kept.pop();
    }
    let m = kept.len();
    let vertex = |j: usize| polygon[kept[j % m]];
    let number = |j: usize| kept[j % m] + 1;

    for j in 0..m {
        let (prev, here, next) = (vertex(j + m - 1), vertex(j), vertex(j + 1));
        let (d1, d2) = (
            [here[0] - prev[0], here[1] - prev[1]],
            [next[0] - here[0], next[1] - here[1]],
        );
        let cross = d1[0] * d2[1] - d1[1] * d2[0];
        let dot = d1[0] * d2[0] + d1[1] * d2[1];
        if cross == 0.0 && dot < 0.0 {
            return Err(ShapeError::FoldsBack { vertex: number(j) });
        }
    }
    for j in 0..m {
        for l in j + 2..m {
            if j == 0 && l == m - 1 {
                continue; // the closing edge is adjacent to the first
            }
            if let Some(touching) =
                segments_meet(vertex(j), vertex(j + 1), vertex(l), vertex(l + 1))
            {
                return Err(ShapeError::SelfIntersecting {
                    first: [number(j), number(j + 1)],
                    second: [number(l), number(l + 1)],
                    touching,
                });
            }
        }
    }

    let area = area_m2(polygon);
    let circle_m2 = circle_area_m2(circle_radius_m);
    if area < circle_m2 {
        return Err(ShapeError::TooSmall {
            area_m2: area,
            circle_m2,
            radius_m: circle_radius_m,
        });
    }
    Ok(())
}

/// The largest angle one piece of a rounded corner of [`grown`] turns through: 22.5°, so
/// that the arc stays within 2 % of the margin of the true circle.
const ARC_STEP_RAD: f64 = std::f64::consts::PI / 8.0;

/// `polygon` grown outward by `margin_m` (a no-fly zone's safety margin, docs/AIRSPACE.md):
/// each edge pushed out by the margin, convex corners rounded by arcs of at most 22.5°,
/// concave ones mitred. Counter-clockwise, not closed; the polygon itself for a margin
/// that is not positive. A margin wide against the polygon's concave notches can make
/// the ring cross itself: callers check it with [`validate`].
pub fn grown(polygon: &[[f64; 2]], margin_m: f64) -> Vec<[f64; 2]> {
    let ring = counter_clockwise(&dedup_ring(polygon));
    let n = ring.len();
    if !(margin_m > 0.0 && margin_m.is_finite()) || n < 3 {
        return ring;
    }
    // The outward normal of the edge from vertex `k` (to the right of a counter-clockwise
    // edge).
    let normal = |k: usize| {
        let ([xa, ya], [xb, yb]) = (ring[k % n], ring[(k + 1) % n]);
        let (dx, dy) = (xb - xa, yb - ya);
        let length = (dx * dx + dy * dy).sqrt();
        [dy / length, -dx / length]
    };
    let mut out = Vec::with_capacity(2 * n);
    for (k, &[x, y]) in ring.iter().enumerate() {
        let (before, after) = (normal(k + n - 1), normal(k));
        let turn = before[0] * after[1] - before[1] * after[0];
        let dot = before[0] * after[0] + before[1] * after[1];
        if turn > 1e-12 {
            // A convex corner: the arc from one edge's offset to the next one's.
            let start = libm::atan2(before[1], before[0]);
            let sweep = libm::atan2(turn, dot);
            let pieces = (sweep / ARC_STEP_RAD).ceil().max(1.0) as usize;
            for j in 0..=pieces {
                let (sin, cos) = libm::sincos(start + sweep * j as f64 / pieces as f64);
                out.push([x + margin_m * cos, y + margin_m * sin]);
            }
        } else if 1.0 + dot > 1e-9 {
            // A concave (or straight) corner: where the two offset edges meet.
            let scale = margin_m / (1.0 + dot);
            out.push([
                x + scale * (before[0] + after[0]),
                y + scale * (before[1] + after[1]),
            ]);
        }
    }
    dedup_ring(&out)
}

/// The default of [`CellRule::max_circles_per_cell`]: the largest workload of the paper's
/// scenarios (10 to 35 circles per region), so a generated region is never split and a
/// drawn one is cut into cells of the size the planners were tuned on.
pub const DEFAULT_MAX_CIRCLES_PER_CELL: u32 = 35;

/// The rule that splits a region too large for one stop into cells: a region offering more
/// than `max_circles_per_cell` circles ([`circles_for_area`]) is cut into the fewest
/// equal-area cells that each offer at most that many. Shown to and adjustable by the user.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CellRule {
    pub max_circles_per_cell: u32,
}

impl Default for CellRule {
    fn default() -> Self {
        CellRule {
            max_circles_per_cell: DEFAULT_MAX_CIRCLES_PER_CELL,
        }
    }
}

impl CellRule {
    /// The rule in one line, for the page.
    pub fn describe(&self) -> String {
        let max = self.max_circles_per_cell.max(1);
        format!(
            "a region offering more than {max} seeding circle{} is split into equal-area cells of at most {max} circle{} each, by straight cuts across its longer side",
            if max == 1 { "" } else { "s" },
            if max == 1 { "" } else { "s" },
        )
    }

    /// How many cells the rule makes of a region of `area_m2` (1 when it is not split).
    pub fn cells_for_area(&self, area_m2: f64, circle_radius_m: f64) -> u32 {
        circles_for_area(area_m2, circle_radius_m).div_ceil(self.max_circles_per_cell.max(1))
    }

    /// The polygon's cells under this rule; see [`split_into_cells`].
    pub fn split(&self, polygon: &[[f64; 2]], circle_radius_m: f64) -> Vec<Vec<[f64; 2]>> {
        split_into_cells(polygon, self.max_circles_per_cell, circle_radius_m)
    }
}

/// Splits a polygon that offers more than `max_circles_per_cell` circles into the fewest
/// cells of equal area that each offer at most that many (a maximum of 0 counts as 1); a
/// polygon within the maximum comes back whole, as given.
///
/// Cuts are straight lines across the piece's longer side (perpendicular to the longer
/// side of its bounding box), placed by bisection so that each side holds its share of
/// the cells, applied recursively (halving the cell count each time). Each cut clips the
/// ring against the two half-planes (Sutherland–Hodgman), so the cells keep the input's
/// orientation and their areas sum to the polygon's area up to rounding. With equal-area
/// cells of `A / n` and `n = ceil(c / max)`, each cell offers `floor(A / (n π r²)) <= max`.
///
/// Limits: for a convex polygon every cell is a convex polygon. For a concave one, a cut
/// that meets the boundary more than twice leaves a cell made of several pieces joined by
/// zero-width bridges along the cut line: its area is right, but it is not a simple
/// polygon and [`validate`] refuses it. The number of cells grows with the area; the caller
/// bounds the area (a km² at `r = 5` m is a few hundred cells).
pub fn split_into_cells(
    polygon: &[[f64; 2]],
    max_circles_per_cell: u32,
    circle_radius_m: f64,
) -> Vec<Vec<[f64; 2]>> {
    let ring = dedup_ring(polygon);
    let rule = CellRule {
        max_circles_per_cell,
    };
    let cells = rule.cells_for_area(area_m2(&ring), circle_radius_m);
    if ring.len() < 3 || cells <= 1 {
        return vec![polygon.to_vec()];
    }
    let mut out = Vec::with_capacity(cells as usize);
    split_recursive(ring, cells, &mut out);
    out
}

fn split_recursive(ring: Vec<[f64; 2]>, cells: u32, out: &mut Vec<Vec<[f64; 2]>>) {
    if cells <= 1 {
        out.push(ring);
        return;
    }
    let (lo_cells, hi_cells) = (cells / 2, cells - cells / 2);
    let (lo, hi) = cut(&ring, f64::from(lo_cells) / f64::from(cells));
    // A cut that left a side empty (a degenerate piece) cannot be split further.
    if lo.len() < 3 || hi.len() < 3 {
        out.push(ring);
        return;
    }
    split_recursive(lo, lo_cells, out);
    split_recursive(hi, hi_cells, out);
}

/// Cuts `ring` across its longer side into the part below the cut, holding `fraction` of
/// the area, and the part above.
fn cut(ring: &[[f64; 2]], fraction: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let (mut min, mut max) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in ring {
        for a in 0..2 {
            min[a] = min[a].min(p[a]);
            max[a] = max[a].max(p[a]);
        }
    }
    let axis = if max[0] - min[0] >= max[1] - min[1] {
        0
    } else {
        1
    };
    let target = area_m2(ring) * fraction;
    // The area below the cut grows monotonically with its position, so bisection finds it.
    let (mut lo, mut hi) = (min[axis], max[axis]);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if area_m2(&clip(ring, axis, mid, true)) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let at = 0.5 * (lo + hi);
    (
        dedup_ring(&clip(ring, axis, at, true)),
        dedup_ring(&clip(ring, axis, at, false)),
    )
}

/// Sutherland–Hodgman clipping of `ring` against the half-plane `p[axis] <= at` (`below`)
/// or `p[axis] >= at`. Points on the cut get the cut coordinate exactly, so the two sides
/// share their cut edges and their areas add up.
fn clip(ring: &[[f64; 2]], axis: usize, at: f64, below: bool) -> Vec<[f64; 2]> {
    let inside = |p: &[f64; 2]| if below { p[axis] <= at } else { p[axis] >= at };
    let crossing = |a: [f64; 2], b: [f64; 2]| {
        let t = (at - a[axis]) / (b[axis] - a[axis]);
        let mut p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
        p[axis] = at;
        p
    };
    let n = ring.len();
    let mut out = Vec::with_capacity(n + 4);
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        match (inside(&a), inside(&b)) {
            (true, true) => out.push(b),
            (true, false) => out.push(crossing(a, b)),
            (false, true) => {
                out.push(crossing(a, b));
                out.push(b);
            }
            (false, false) => {}
        }
    }
    out
}
