//! The legs of a field with no-fly zones or a boundary (docs/AIRSPACE.md): the shortest
//! path between two nodes that enters no zone and stays inside the boundary, over the
//! visibility graph of the free space's corners, tabled once per instance so that every
//! planner, the evaluator, the bound and the clock read the same lengths.
//!
//! A shortest path bends only at corners it is tangent to (a zone's convex vertex, a
//! reflex vertex of the boundary), so the graph joins two corners only where the segment
//! between them is tangent at both ends and clear; a node sees the corners it is tangent
//! to. The corners' distances come from one Dijkstra each; a pair of nodes that sees each
//! other is joined straight, else through the best pair of corners in their sight.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::airspace::{Corner, Obstacles};
use crate::planner::order::Total;
use crate::point::Point;

/// No corner (a path's start, an untabled node).
const NONE: u32 = u32::MAX;

/// Every node's legs: the table of the nodes that routes join, and what a leg between
/// any two points needs.
#[derive(Debug, Clone)]
pub struct LegTable {
    obstacles: Obstacles,
    corners: Vec<Corner>,
    /// Shortest distance between corners `u` and `v` at `u * V + v` (infinite apart).
    between: Vec<f64>,
    /// The corner before `v` on the shortest path from `u`, at `u * V + v`.
    previous: Vec<u32>,
    /// Every node's position.
    points: Vec<Point>,
    /// Each node's row in the table, [`NONE`] for a node left out of it.
    slot: Vec<u32>,
    /// Per tabled node, the corners it is tangent to and sees, with their distances.
    sight: Vec<Vec<(u32, f64)>>,
    /// The lengths between tabled nodes: row `a`, column `b < a` at `a (a - 1) / 2 + b`.
    lengths: Vec<f64>,
}

impl LegTable {
    /// The legs between `points` around `obstacles`, tabled for the nodes marked in
    /// `tabled` (the others are computed when asked).
    pub fn new(obstacles: Obstacles, points: Vec<Point>, tabled: &[bool]) -> LegTable {
        let corners = obstacles.corners();
        let (between, previous) = corner_distances(&obstacles, &corners);
        let mut slot = vec![NONE; points.len()];
        let mut rows: Vec<usize> = Vec::new();
        for (node, &keep) in tabled.iter().enumerate() {
            if keep {
                slot[node] = rows.len() as u32;
                rows.push(node);
            }
        }
        let mut table = LegTable {
            obstacles,
            corners,
            between,
            previous,
            points,
            slot,
            sight: Vec::new(),
            lengths: Vec::new(),
        };
        table.sight = rows
            .iter()
            .map(|&n| table.sight_of(table.points[n]))
            .collect();
        table.lengths = table.tabulate(&rows);
        table
    }

    /// The corners `p` is tangent to and sees, with their distances.
    fn sight_of(&self, p: Point) -> Vec<(u32, f64)> {
        self.corners
            .iter()
            .enumerate()
            .filter(|(_, c)| c.is_tangent_from(p) && self.obstacles.is_clear(p, c.at))
            .map(|(k, c)| (k as u32, p.distance(c.at)))
            .collect()
    }

    /// The lengths of every pair of tabled nodes.
    fn tabulate(&self, rows: &[usize]) -> Vec<f64> {
        let v = self.corners.len();
        let mut lengths = Vec::with_capacity(rows.len() * rows.len().saturating_sub(1) / 2);
        // The shortest distance from row `a`'s node to each corner, through its sight.
        let mut reach = vec![f64::INFINITY; v];
        for (a, &node_a) in rows.iter().enumerate() {
            let pa = self.points[node_a];
            let mut reach_ready = false;
            for &node_b in &rows[..a] {
                let pb = self.points[node_b];
                if self.obstacles.is_clear(pa, pb) {
                    lengths.push(pa.distance(pb));
                    continue;
                }
                if !reach_ready {
                    self.reach_from(&self.sight[a], &mut reach);
                    reach_ready = true;
                }
                let b = self.slot[node_b] as usize;
                let best = self.sight[b]
                    .iter()
                    .map(|&(corner, d)| reach[corner as usize] + d)
                    .fold(f64::INFINITY, f64::min);
                lengths.push(best);
            }
        }
        lengths
    }

    /// Writes into `reach` the shortest distance to every corner from a point whose sight
    /// is `sight`.
    fn reach_from(&self, sight: &[(u32, f64)], reach: &mut [f64]) {
        let v = self.corners.len();
        reach.fill(f64::INFINITY);
        for &(u, d) in sight {
            let row = &self.between[u as usize * v..(u as usize + 1) * v];
            for (r, &b) in reach.iter_mut().zip(row) {
                let through = d + b;
                if through < *r {
                    *r = through;
                }
            }
        }
    }

    /// The length of the leg between nodes `a` and `b`, m (infinite where no path joins
    /// them).
    #[inline]
    pub fn leg_m(&self, a: usize, b: usize) -> f64 {
        let (sa, sb) = (self.slot[a], self.slot[b]);
        if sa == NONE || sb == NONE {
            return self.best_through(a, b).0;
        }
        let (hi, lo) = if sa > sb { (sa, sb) } else { (sb, sa) };
        if hi == lo {
            return 0.0;
        }
        let hi = hi as usize;
        self.lengths[hi * (hi - 1) / 2 + lo as usize]
    }

    /// The sight of node `node`: its row's, or computed for an untabled one.
    fn sight_of_node(&self, node: usize) -> std::borrow::Cow<'_, [(u32, f64)]> {
        match self.slot[node] {
            NONE => std::borrow::Cow::Owned(self.sight_of(self.points[node])),
            s => std::borrow::Cow::Borrowed(&self.sight[s as usize]),
        }
    }

    /// The length of the shortest leg from `a` to `b` and its first and last corners
    /// ([`NONE`] for a straight leg).
    fn best_through(&self, a: usize, b: usize) -> (f64, u32, u32) {
        let (pa, pb) = (self.points[a], self.points[b]);
        if self.obstacles.is_clear(pa, pb) {
            return (pa.distance(pb), NONE, NONE);
        }
        let v = self.corners.len();
        let (from, to) = (self.sight_of_node(a), self.sight_of_node(b));
        let mut best = (f64::INFINITY, NONE, NONE);
        for &(u, du) in from.iter() {
            let row = &self.between[u as usize * v..(u as usize + 1) * v];
            for &(w, dw) in to.iter() {
                let total = du + row[w as usize] + dw;
                if total < best.0 {
                    best = (total, u, w);
                }
            }
        }
        best
    }

    /// The inner vertices of the shortest leg from node `a` to node `b`, in flight order
    /// (empty for a straight leg or where no path joins them).
    pub fn path(&self, a: usize, b: usize) -> Vec<Point> {
        let (length, first, last) = self.best_through(a, b);
        if first == NONE || !length.is_finite() {
            return Vec::new();
        }
        let v = self.corners.len();
        let mut back = vec![self.corners[last as usize].at];
        let mut at = last;
        while at != first {
            at = self.previous[first as usize * v + at as usize];
            if at == NONE {
                return Vec::new();
            }
            back.push(self.corners[at as usize].at);
        }
        back.reverse();
        back
    }

    /// The geometry of the zones and the boundary.
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }
}

/// The visibility graph of the corners (tangent at both ends, clear) and the shortest
/// distances and predecessors between every pair of them (one Dijkstra per corner).
fn corner_distances(obstacles: &Obstacles, corners: &[Corner]) -> (Vec<f64>, Vec<u32>) {
    let v = corners.len();
    let mut edges: Vec<Vec<(u32, f64)>> = vec![Vec::new(); v];
    for a in 0..v {
        for b in a + 1..v {
            let (ca, cb) = (corners[a], corners[b]);
            if ca.is_tangent_from(cb.at)
                && cb.is_tangent_from(ca.at)
                && obstacles.is_clear(ca.at, cb.at)
            {
                let d = ca.at.distance(cb.at);
                edges[a].push((b as u32, d));
                edges[b].push((a as u32, d));
            }
        }
    }
    let mut between = vec![f64::INFINITY; v * v];
    let mut previous = vec![NONE; v * v];
    let mut heap = BinaryHeap::new();
    for source in 0..v {
        let dist = &mut between[source * v..(source + 1) * v];
        let prev = &mut previous[source * v..(source + 1) * v];
        dist[source] = 0.0;
        heap.push(Reverse((Total(0.0), source as u32)));
        while let Some(Reverse((Total(d), u))) = heap.pop() {
            if d > dist[u as usize] {
                continue;
            }
            for &(w, length) in &edges[u as usize] {
                let through = d + length;
                if through < dist[w as usize] {
                    dist[w as usize] = through;
                    prev[w as usize] = u;
                    heap.push(Reverse((Total(through), w)));
                }
            }
        }
    }
    (between, previous)
}
