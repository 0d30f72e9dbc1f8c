//! Nearest points on the plane by a uniform grid of about one point a cell, searched in
//! growing rings of cells: near-linear in the number of points for any spread, where the
//! pairwise scan is quadratic (ten billion distances at 100,000 regions). Exact: the same
//! points and distances that the pairwise scan finds, ties broken by the lower index.

use crate::model::Point;

/// The most cells along an axis (16.7 million cells in all): beyond it a cell holds more
/// than one point on average, which keeps the search exact and the table bounded.
const MAX_PER_AXIS: usize = 4096;

/// A grid over a set of points, for nearest-point queries.
#[derive(Debug, Clone)]
pub struct Grid<'a> {
    points: &'a [Point],
    lo: Point,
    cell: f64,
    per_axis: usize,
    /// The points of each cell (row after row): `members[starts[c]..starts[c + 1]]`.
    starts: Vec<u32>,
    members: Vec<u32>,
}

impl<'a> Grid<'a> {
    pub fn new(points: &'a [Point]) -> Self {
        let (mut lo, mut hi) = (Point::ORIGIN, Point::ORIGIN);
        if let Some(first) = points.first() {
            (lo, hi) = (*first, *first);
        }
        for p in points {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        let side = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
        let per_axis = ((points.len() as f64).sqrt().ceil() as usize).clamp(1, MAX_PER_AXIS);
        let mut grid = Grid {
            points,
            lo,
            cell: side / per_axis as f64,
            per_axis,
            starts: vec![0; per_axis * per_axis + 1],
            members: vec![0; points.len()],
        };
        // Counting sort of the points by cell.
        let cells: Vec<usize> = points.iter().map(|&p| grid.cell_of(p)).collect();
        for &c in &cells {
            grid.starts[c + 1] += 1;
        }
        for c in 0..per_axis * per_axis {
            grid.starts[c + 1] += grid.starts[c];
        }
        let mut next = grid.starts.clone();
        for (k, &c) in cells.iter().enumerate() {
            grid.members[next[c] as usize] = k as u32;
            next[c] += 1;
        }
        grid
    }

    fn axis_index(&self, v: f64, from: f64) -> usize {
        // `as` saturates: a point below the grid is in its first cell, NaN too.
        (((v - from) / self.cell) as usize).min(self.per_axis - 1)
    }

    fn cell_of(&self, p: Point) -> usize {
        self.axis_index(p.y, self.lo.y) * self.per_axis + self.axis_index(p.x, self.lo.x)
    }

    /// The `k` points nearest `p` that `keep` accepts (index into the grid's points, and
    /// distance), nearest first, ties by the lower index. `p` may lie anywhere.
    pub fn nearest(&self, p: Point, k: usize, keep: impl Fn(usize) -> bool) -> Vec<(f64, usize)> {
        let mut found: Vec<(f64, usize)> = Vec::new();
        if k == 0 || self.points.is_empty() {
            return found;
        }
        let side = self.per_axis as i64;
        let cx = self.axis_index(p.x, self.lo.x) as i64;
        let cy = self.axis_index(p.y, self.lo.y) as i64;
        let nearer = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        for r in 0..side {
            let mut visit = |x: i64, y: i64| {
                if !(0..side).contains(&x) || !(0..side).contains(&y) {
                    return;
                }
                let c = (y * side + x) as usize;
                for &j in &self.members[self.starts[c] as usize..self.starts[c + 1] as usize] {
                    let j = j as usize;
                    if keep(j) {
                        found.push((self.points[j].distance(p), j));
                    }
                }
            };
            if r == 0 {
                visit(cx, cy);
            } else {
                for x in cx - r..=cx + r {
                    visit(x, cy - r);
                    visit(x, cy + r);
                }
                for y in cy - r + 1..cy + r {
                    visit(cx - r, y);
                    visit(cx + r, y);
                }
            }
            // Every point not yet visited lies beyond one of the searched square's sides
            // that are inside the grid: at least `outside` away.
            let outside = self.distance_outside(p, cx, cy, r);
            if outside.is_infinite() {
                break;
            }
            if found.len() >= k {
                found.select_nth_unstable_by(k - 1, nearer);
                found.truncate(k);
                // Strictly nearer: a point at the same distance beyond may have a lower index.
                if found.iter().all(|&(d, _)| d < outside) {
                    break;
                }
            }
        }
        found.sort_by(nearer);
        found.truncate(k);
        found
    }

    /// The least distance from `p` to a cell outside the square of rings `0..=r` around
    /// the cell `(cx, cy)`: infinite when that square covers the grid.
    fn distance_outside(&self, p: Point, cx: i64, cy: i64, r: i64) -> f64 {
        let side = self.per_axis as i64;
        let edge = |i: i64, from: f64| from + i as f64 * self.cell;
        let mut least = f64::INFINITY;
        if cx - r > 0 {
            least = least.min((p.x - edge(cx - r, self.lo.x)).max(0.0));
        }
        if cx + r + 1 < side {
            least = least.min((edge(cx + r + 1, self.lo.x) - p.x).max(0.0));
        }
        if cy - r > 0 {
            least = least.min((p.y - edge(cy - r, self.lo.y)).max(0.0));
        }
        if cy + r + 1 < side {
            least = least.min((edge(cy + r + 1, self.lo.y) - p.y).max(0.0));
        }
        least
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SeededRng;

    /// The pairwise scan the grid replaces.
    fn scan(
        points: &[Point],
        p: Point,
        k: usize,
        keep: impl Fn(usize) -> bool,
    ) -> Vec<(f64, usize)> {
        let mut all: Vec<(f64, usize)> = (0..points.len())
            .filter(|&j| keep(j))
            .map(|j| (points[j].distance(p), j))
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all
    }

    /// For clustered, spread, collinear, coincident and lattice points, queries inside
    /// and far outside the grid, and any k, the grid finds what the scan finds.
    #[test]
    fn the_grid_finds_what_the_pairwise_scan_finds() {
        let mut rng = SeededRng::new(11);
        let mut sets: Vec<Vec<Point>> = vec![Vec::new(), vec![Point::new(3.0, 4.0)]];
        for n in [2usize, 3, 10, 200, 1500] {
            sets.push(
                (0..n)
                    .map(|_| Point::new(rng.unit() * 1000.0, rng.unit() * 50.0))
                    .collect(),
            );
        }
        sets.push((0..300).map(|k| Point::new(k as f64, 0.0)).collect());
        sets.push(vec![Point::new(5.0, 5.0); 6]);
        // A lattice: many ties at equal distances.
        sets.push(
            (0..400)
                .map(|k| Point::new((k % 20) as f64, (k / 20) as f64))
                .collect(),
        );
        let mut clustered: Vec<Point> = (0..500)
            .map(|_| Point::new(rng.unit(), rng.unit()))
            .collect();
        clustered.push(Point::new(1e6, -1e6));
        sets.push(clustered);
        for points in &sets {
            let grid = Grid::new(points);
            let mut queries: Vec<Point> = points.iter().copied().take(60).collect();
            queries.extend([
                Point::new(-5e5, 3.0),
                Point::new(2e6, 2e6),
                Point::new(0.5, 0.5),
            ]);
            for (q, &p) in queries.iter().enumerate() {
                for k in [1, 2, 7, 10, 50] {
                    let not_self = |j: usize| j != q;
                    assert_eq!(
                        grid.nearest(p, k, not_self),
                        scan(points, p, k, not_self),
                        "{} points, query {q} at {p:?}, k {k}",
                        points.len()
                    );
                }
            }
        }
    }
}
