//! Where a stop's seeds land (docs/FIELD.md, "Missions flown as seeded"): the circle
//! centres a stop of `sigma` circles seeds, in flight order, and the length of the path
//! over them (centre, its points, centre) that the physical model charges.
//!
//! A region's centres follow one order, and a stop of `sigma` circles seeds the first
//! `sigma` of them, so that the points of every stop and their path lengths come from one
//! list. Inside a polygon: a square grid clipped to it, in serpentine (boustrophedon)
//! rows from the south, its spacing the largest of `2 r`, `0.9 * 2 r`, ... (down to `r`)
//! that holds all the region's circles. A region known as a point, or a polygon too thin
//! for its circles at spacing `r`: a square grid of spacing `2 r` around the position,
//! nearest first (ties by bearing). No two centres are closer than `r`.

use crate::model::{Point, Region};

/// The centres of the first `count` circles of `region` in flight order.
pub fn circle_centres(region: &Region, circle_radius_m: f64, count: usize) -> Vec<Point> {
    circle_centres_where(region, circle_radius_m, count, &|_| true)
}

/// [`circle_centres`] among the points `free` keeps (outside the no-fly zones, inside the
/// boundary: docs/AIRSPACE.md): the grids skip the others, and the grid around a point
/// reaches farther out for them.
pub fn circle_centres_where(
    region: &Region,
    circle_radius_m: f64,
    count: usize,
    free: &dyn Fn(Point) -> bool,
) -> Vec<Point> {
    let centre = region.position();
    if count == 0 {
        return Vec::new();
    }
    if let Some(polygon) = region.polygon.as_deref() {
        if let Some(points) = clipped_grid(polygon, circle_radius_m, region.circles, count, free) {
            return points;
        }
    }
    grid_around(centre, 2.0 * circle_radius_m, count, free)
}

/// The length of the path centre, `points` in order, centre, m.
pub fn path_m(centre: Point, points: &[Point]) -> f64 {
    path_lengths(centre, points).last().copied().unwrap_or(0.0)
}

/// `lengths[k]`: the path centre, `points[0..=k]`, centre, m (a stop of `k + 1` circles).
pub fn path_lengths(centre: Point, points: &[Point]) -> Vec<f64> {
    let mut out = Vec::with_capacity(points.len());
    let mut outbound = 0.0;
    let mut at = centre;
    for &p in points {
        outbound += at.distance(p);
        out.push(outbound + p.distance(centre));
        at = p;
    }
    out
}

/// The grid's spacings tried, from `2 r` down by a tenth each time; the last is `r`.
fn spacings(r: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut s = 2.0 * r;
    while s > r {
        out.push(s);
        s *= 0.9;
    }
    out.push(r);
    out
}

/// The serpentine grid inside `polygon` at the largest spacing that holds `circles`
/// centres, cut to its first `count`; `None` when no spacing down to `r` does.
fn clipped_grid(
    polygon: &[[f64; 2]],
    r: f64,
    circles: u32,
    count: usize,
    free: &dyn Fn(Point) -> bool,
) -> Option<Vec<Point>> {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for v in polygon {
        for a in 0..2 {
            lo[a] = lo[a].min(v[a]);
            hi[a] = hi[a].max(v[a]);
        }
    }
    let need = (circles as usize).max(count);
    for s in spacings(r) {
        let columns = ((hi[0] - lo[0]) / s).floor() as usize + 1;
        let rows = ((hi[1] - lo[1]) / s).floor() as usize + 1;
        // Too many cells for the need means a spacing this fine is never reached; a
        // field of this size and radius would hold them at `2 r` already.
        if columns.saturating_mul(rows) > 4 * need + 1024 && s < 2.0 * r {
            break;
        }
        // The grid centred in the bounding box, so that a small polygon's centre is a point.
        let x0 = lo[0] + 0.5 * (hi[0] - lo[0] - (columns - 1) as f64 * s);
        let y0 = lo[1] + 0.5 * (hi[1] - lo[1] - (rows - 1) as f64 * s);
        let mut points = Vec::new();
        for row in 0..rows {
            let y = y0 + row as f64 * s;
            let mut line: Vec<Point> = (0..columns)
                .map(|c| Point::new(x0 + c as f64 * s, y))
                .filter(|p| inside(polygon, *p) && free(*p))
                .collect();
            if row % 2 == 1 {
                line.reverse();
            }
            points.extend(line);
        }
        if points.len() >= need {
            points.truncate(count);
            return Some(points);
        }
    }
    None
}

/// `count` points of the square grid of spacing `s` around `centre` that `free` keeps,
/// nearest first, ties by bearing counter-clockwise from east. Where `free` leaves too few
/// within four times the reach a free field needs, the nearest others make up the count
/// (the stop's region then lies almost wholly in a zone, which bars its position first).
fn grid_around(centre: Point, s: f64, count: usize, free: &dyn Fn(Point) -> bool) -> Vec<Point> {
    let at = |i: i64, j: i64| Point::new(centre.x + i as f64 * s, centre.y + j as f64 * s);
    // Every cell within `k` of the centre, where `pi k^2` well exceeds `count`.
    let mut k = (count as f64).sqrt().ceil() as i64 + 1;
    let most = 4 * k;
    loop {
        let cells = cells_by_distance(k);
        let kept: Vec<Point> = cells
            .iter()
            .map(|&(i, j)| at(i, j))
            .filter(|&p| free(p))
            .take(count)
            .collect();
        if kept.len() == count {
            return kept;
        }
        if k >= most {
            let mut out = kept;
            out.extend(
                cells
                    .iter()
                    .map(|&(i, j)| at(i, j))
                    .filter(|&p| !free(p))
                    .take(count - out.len()),
            );
            return out;
        }
        k = (2 * k).min(most);
    }
}

/// The cells `(i, j)` within `k` of the origin, nearest first, ties by bearing
/// counter-clockwise from east.
fn cells_by_distance(k: i64) -> Vec<(i64, i64)> {
    let mut cells: Vec<(i64, f64, i64, i64)> =
        Vec::with_capacity(((2 * k + 1) * (2 * k + 1)) as usize);
    for i in -k..=k {
        for j in -k..=k {
            let bearing = libm::atan2(j as f64, i as f64);
            let bearing = if bearing < 0.0 {
                bearing + 2.0 * std::f64::consts::PI
            } else {
                bearing
            };
            cells.push((i * i + j * j, bearing, i, j));
        }
    }
    cells.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    cells.into_iter().map(|(_, _, i, j)| (i, j)).collect()
}

/// Whether `p` lies inside the ring `polygon` (even-odd rule; a point on an edge may fall
/// either way, which the grid's spacing from the edge makes harmless).
pub fn inside(polygon: &[[f64; 2]], p: Point) -> bool {
    let mut odd = false;
    let n = polygon.len();
    for a in 0..n {
        let [xa, ya] = polygon[a];
        let [xb, yb] = polygon[(a + 1) % n];
        if (ya > p.y) != (yb > p.y) {
            let x = xa + (p.y - ya) / (yb - ya) * (xb - xa);
            if p.x < x {
                odd = !odd;
            }
        }
    }
    odd
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region(polygon: Option<Vec<[f64; 2]>>, circles: u32) -> Region {
        Region {
            id: "a".into(),
            x: 20.0,
            y: 20.0,
            degradation: 0.5,
            circles,
            priority: None,
            polygon,
        }
    }

    fn min_spacing(points: &[Point]) -> f64 {
        let mut least = f64::INFINITY;
        for (a, p) in points.iter().enumerate() {
            for q in &points[a + 1..] {
                least = least.min(p.distance(*q));
            }
        }
        least
    }

    /// A 40 m square of 20 circles (the stop) is seeded over its whole area, on a
    /// grid inside it, in serpentine rows, no two circles closer than the radius.
    #[test]
    fn a_square_is_seeded_over_its_area() {
        let square = vec![[0.0, 0.0], [40.0, 0.0], [40.0, 40.0], [0.0, 40.0]];
        let points = circle_centres(&region(Some(square.clone()), 20), 5.0, 20);
        assert_eq!(points.len(), 20);
        assert!(points.iter().all(|p| inside(&square, *p)));
        assert!(min_spacing(&points) >= 5.0);
        let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p.x, p.y)).unzip();
        let spread = |v: &[f64]| {
            v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - v.iter().copied().fold(f64::INFINITY, f64::min)
        };
        assert!(spread(&xs) > 25.0 && spread(&ys) > 25.0, "{points:?}");
        // Serpentine: the first row runs east, the second west.
        assert!(points[0].x < points[1].x);
    }

    /// A stop of fewer circles seeds a prefix of the same order, so its path is a prefix.
    #[test]
    fn fewer_circles_seed_a_prefix() {
        let square = vec![[0.0, 0.0], [40.0, 0.0], [40.0, 40.0], [0.0, 40.0]];
        let all = circle_centres(&region(Some(square.clone()), 20), 5.0, 20);
        let some = circle_centres(&region(Some(square), 20), 5.0, 7);
        assert_eq!(&all[..7], &some[..]);
        let lengths = path_lengths(Point::new(20.0, 20.0), &all);
        assert_eq!(lengths[6], path_m(Point::new(20.0, 20.0), &some));
    }

    /// A point region's circles lie on a grid of spacing 2 r around it, nearest first.
    #[test]
    fn a_point_region_is_seeded_around_its_position() {
        let points = circle_centres(&region(None, 9), 5.0, 9);
        assert_eq!(points[0], Point::new(20.0, 20.0));
        assert!(points
            .iter()
            .all(|p| p.distance(Point::new(20.0, 20.0)) <= 10.0 * 2f64.sqrt() + 1e-9));
        assert_eq!(min_spacing(&points), 10.0);
        // The path of one circle at the centre is nothing.
        assert_eq!(path_m(Point::new(20.0, 20.0), &points[..1]), 0.0);
    }

    /// A sliver too thin for its circles falls back to the grid around its position.
    #[test]
    fn a_sliver_falls_back_to_the_point_rule() {
        let sliver = vec![[0.0, 19.9], [40.0, 19.9], [40.0, 20.1], [0.0, 20.1]];
        let points = circle_centres(&region(Some(sliver), 30), 5.0, 30);
        assert_eq!(points.len(), 30);
        assert!(min_spacing(&points) >= 5.0);
    }
}
