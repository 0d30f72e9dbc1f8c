//! No-fly zones and the field's boundary (docs/AIRSPACE.md): how an instance states them,
//! their checks, and the geometry a leg needs of them (where a point lies, whether a
//! segment stays clear). The shortest legs around them are [`crate::legs`]'.

use serde::{Deserialize, Serialize};

use crate::point::Point;

/// A place the fleet must not fly over: a simple polygon in the local frame, its safety
/// margin already in it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NoFlyZone {
    pub id: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The safety margin the polygon was grown by, m (for information: the polygon as
    /// written is the zone).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin_m: Option<f64>,
    /// Vertices `[x, y]`, not closed, either orientation.
    pub polygon: Vec<[f64; 2]>,
}

impl NoFlyZone {
    /// The zone's name, else its id, as messages name it.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.id)
    }
}

/// The airspace of an instance: its no-fly zones and its boundary, both optional.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Airspace {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub no_fly: Vec<NoFlyZone>,
    /// The one polygon the fleet may fly in (its closure), not closed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary: Option<Vec<[f64; 2]>>,
}

impl Airspace {
    /// Whether nothing constrains a leg: every leg is the straight segment.
    pub fn is_open(&self) -> bool {
        self.no_fly.is_empty() && self.boundary.is_none()
    }
}

/// How far from a polygon's edge a point still counts as on it, m: the paths run through
/// the polygons' vertices, and a point computed on an edge lies within rounding of it.
pub const ON_EDGE_M: f64 = 1e-7;

/// Where a point lies with respect to a polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    Inside,
    OnEdge,
    Outside,
}

/// A polygon prepared for the leg geometry: counter-clockwise, its bounding box.
#[derive(Debug, Clone)]
pub struct Ring {
    pub points: Vec<Point>,
    lo: Point,
    hi: Point,
}

impl Ring {
    /// The ring of a polygon's vertices, turned counter-clockwise, repeated vertices
    /// dropped.
    pub fn new(polygon: &[[f64; 2]]) -> Ring {
        let ccw = crate::shape::counter_clockwise(&crate::shape::dedup_ring(polygon));
        let points: Vec<Point> = ccw.iter().map(|&[x, y]| Point::new(x, y)).collect();
        let mut lo = Point::new(f64::INFINITY, f64::INFINITY);
        let mut hi = Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
        for p in &points {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        Ring { points, lo, hi }
    }

    /// Vertex `k` (cyclic).
    #[inline]
    pub fn at(&self, k: usize) -> Point {
        let n = self.points.len();
        self.points[k % n]
    }

    /// Whether `p` lies inside, on (within [`ON_EDGE_M`]) or outside the polygon.
    pub fn locate(&self, p: Point) -> Location {
        if p.x < self.lo.x - ON_EDGE_M
            || p.x > self.hi.x + ON_EDGE_M
            || p.y < self.lo.y - ON_EDGE_M
            || p.y > self.hi.y + ON_EDGE_M
        {
            return Location::Outside;
        }
        let n = self.points.len();
        let mut inside = false;
        for k in 0..n {
            let (a, b) = (self.points[k], self.points[(k + 1) % n]);
            if segment_distance(p, a, b) <= ON_EDGE_M {
                return Location::OnEdge;
            }
            if (a.y > p.y) != (b.y > p.y) {
                let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
                if p.x < x {
                    inside = !inside;
                }
            }
        }
        if inside {
            Location::Inside
        } else {
            Location::Outside
        }
    }

    /// Whether segment `a b` may meet the polygon (their bounding boxes overlap).
    #[inline]
    fn may_meet(&self, a: Point, b: Point) -> bool {
        a.x.max(b.x) >= self.lo.x - ON_EDGE_M
            && a.x.min(b.x) <= self.hi.x + ON_EDGE_M
            && a.y.max(b.y) >= self.lo.y - ON_EDGE_M
            && a.y.min(b.y) <= self.hi.y + ON_EDGE_M
    }

    /// Whether the open segment `a b` passes through the polygon's interior (`interior`)
    /// or its exterior (`!interior`): a proper crossing of an edge, or a piece between
    /// the points where the segment touches the polygon whose middle lies on that side.
    fn segment_enters(&self, a: Point, b: Point, interior: bool) -> bool {
        let n = self.points.len();
        let length = a.distance(b);
        if length == 0.0 {
            return false;
        }
        let mut touches: Vec<f64> = vec![0.0, 1.0];
        for k in 0..n {
            let (c, d) = (self.points[k], self.points[(k + 1) % n]);
            if crosses(a, b, c, d) {
                return true;
            }
            // A vertex on the segment cuts it into pieces that each lie on one side.
            let off = orient(a, b, c) / length;
            if off.abs() <= ON_EDGE_M {
                let t = ((c.x - a.x) * (b.x - a.x) + (c.y - a.y) * (b.y - a.y)) / (length * length);
                if t > 0.0 && t < 1.0 {
                    touches.push(t);
                }
            }
        }
        touches.sort_by(f64::total_cmp);
        let wrong = if interior {
            Location::Inside
        } else {
            Location::Outside
        };
        touches.windows(2).any(|w| {
            if (w[1] - w[0]) * length <= ON_EDGE_M {
                return false;
            }
            let t = 0.5 * (w[0] + w[1]);
            let m = Point::new(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
            self.locate(m) == wrong
        })
    }

    /// Whether the polygon's interior angle at vertex `k` is under 180° (a zone's corner a
    /// path can bend around); over 180° on the boundary is where a path bends inside it.
    fn is_convex_at(&self, k: usize) -> bool {
        let n = self.points.len();
        orient(self.at(k + n - 1), self.at(k), self.at(k + 1)) > 0.0
    }

    fn is_reflex_at(&self, k: usize) -> bool {
        let n = self.points.len();
        orient(self.at(k + n - 1), self.at(k), self.at(k + 1)) < 0.0
    }
}

/// The sign of the turn `a → b → c`, twice the triangle's area: positive left.
#[inline]
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Whether segments `a b` and `c d` cross at a point inside both (touching is not).
#[inline]
fn crosses(a: Point, b: Point, c: Point, d: Point) -> bool {
    let (o1, o2) = (orient(a, b, c), orient(a, b, d));
    if !((o1 > 0.0 && o2 < 0.0) || (o1 < 0.0 && o2 > 0.0)) {
        return false;
    }
    let (o3, o4) = (orient(c, d, a), orient(c, d, b));
    (o3 > 0.0 && o4 < 0.0) || (o3 < 0.0 && o4 > 0.0)
}

/// The distance from `p` to segment `a b`.
pub fn segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let length2 = dx * dx + dy * dy;
    let t = if length2 == 0.0 {
        0.0
    } else {
        (((p.x - a.x) * dx + (p.y - a.y) * dy) / length2).clamp(0.0, 1.0)
    };
    p.distance(Point::new(a.x + t * dx, a.y + t * dy))
}

/// A corner a shortest leg may bend at: a zone's convex vertex, or a reflex vertex of the
/// boundary, with its neighbours on its polygon (a leg bends there only if it is tangent
/// to the polygon).
#[derive(Debug, Clone, Copy)]
pub struct Corner {
    pub at: Point,
    prev: Point,
    next: Point,
}

impl Corner {
    /// Whether the line from `from` through this corner leaves both of its polygon's edges
    /// on one side (a shortest path only bends at a corner it is tangent to).
    #[inline]
    pub fn is_tangent_from(&self, from: Point) -> bool {
        let (p, n) = (
            orient(from, self.at, self.prev),
            orient(from, self.at, self.next),
        );
        !((p > 0.0 && n < 0.0) || (p < 0.0 && n > 0.0))
    }
}

/// The zones and the boundary as the leg geometry reads them.
#[derive(Debug, Clone)]
pub struct Obstacles {
    pub zones: Vec<Ring>,
    pub boundary: Option<Ring>,
}

impl Obstacles {
    pub fn new(airspace: &Airspace) -> Obstacles {
        Obstacles {
            zones: airspace
                .no_fly
                .iter()
                .map(|z| Ring::new(&z.polygon))
                .collect(),
            boundary: airspace.boundary.as_deref().map(Ring::new),
        }
    }

    /// The first zone whose interior holds `p`.
    pub fn zone_holding(&self, p: Point) -> Option<usize> {
        self.zones
            .iter()
            .position(|z| z.locate(p) == Location::Inside)
    }

    /// Whether `p` lies outside the boundary's closure.
    pub fn outside_boundary(&self, p: Point) -> bool {
        self.boundary
            .as_ref()
            .is_some_and(|b| b.locate(p) == Location::Outside)
    }

    /// Whether a point may be flown over: outside every zone's interior, inside the
    /// boundary's closure.
    pub fn is_free(&self, p: Point) -> bool {
        self.zone_holding(p).is_none() && !self.outside_boundary(p)
    }

    /// Whether the segment `a b` enters no zone's interior and does not leave the
    /// boundary. Its ends are free points (nodes, corners).
    pub fn is_clear(&self, a: Point, b: Point) -> bool {
        if self
            .zones
            .iter()
            .any(|z| z.may_meet(a, b) && z.segment_enters(a, b, true))
        {
            return false;
        }
        match &self.boundary {
            None => true,
            Some(ring) => !ring.segment_enters(a, b, false),
        }
    }

    /// The corners of the free space a shortest leg may bend at: the zones' convex
    /// vertices and the boundary's reflex ones, each a free point.
    pub fn corners(&self) -> Vec<Corner> {
        let mut out = Vec::new();
        let push = |ring: &Ring, k: usize, out: &mut Vec<Corner>| {
            let n = ring.points.len();
            let corner = Corner {
                at: ring.at(k),
                prev: ring.at(k + n - 1),
                next: ring.at(k + 1),
            };
            if self.is_free(corner.at) {
                out.push(corner);
            }
        };
        for ring in &self.zones {
            for k in 0..ring.points.len() {
                if ring.is_convex_at(k) {
                    push(ring, k, &mut out);
                }
            }
        }
        if let Some(ring) = &self.boundary {
            for k in 0..ring.points.len() {
                if ring.is_reflex_at(k) {
                    push(ring, k, &mut out);
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, side: f64) -> Vec<[f64; 2]> {
        vec![
            [x0, y0],
            [x0 + side, y0],
            [x0 + side, y0 + side],
            [x0, y0 + side],
        ]
    }

    /// A segment through a square is blocked, one along its edge or past its corner is not.
    #[test]
    fn a_segment_may_touch_a_zone_but_not_cross_it() {
        let o = Obstacles::new(&Airspace {
            no_fly: vec![NoFlyZone {
                id: "z".into(),
                name: None,
                margin_m: None,
                polygon: square(0.0, 0.0, 10.0),
            }],
            boundary: None,
        });
        let p = Point::new;
        assert!(!o.is_clear(p(-5.0, 5.0), p(15.0, 5.0)));
        assert!(o.is_clear(p(-5.0, 0.0), p(15.0, 0.0)), "along an edge");
        assert!(o.is_clear(p(-5.0, -5.0), p(0.0, 0.0)), "to a corner");
        assert!(!o.is_clear(p(0.0, 0.0), p(10.0, 10.0)), "a diagonal");
        assert!(o.is_clear(p(0.0, 0.0), p(10.0, 0.0)), "an edge itself");
        assert!(
            !o.is_clear(p(-10.0, -10.0), p(20.0, 20.0)),
            "through two corners"
        );
        assert_eq!(o.zone_holding(p(5.0, 5.0)), Some(0));
        assert_eq!(o.zone_holding(p(10.0, 5.0)), None, "on the edge is outside");
        assert_eq!(o.corners().len(), 4);
    }

    /// A segment that leaves an L-shaped boundary at its reflex corner is refused.
    #[test]
    fn a_segment_stays_inside_the_boundary() {
        let o = Obstacles::new(&Airspace {
            no_fly: Vec::new(),
            boundary: Some(vec![
                [0.0, 0.0],
                [20.0, 0.0],
                [20.0, 10.0],
                [10.0, 10.0],
                [10.0, 20.0],
                [0.0, 20.0],
            ]),
        });
        let p = Point::new;
        assert!(o.is_clear(p(5.0, 5.0), p(15.0, 5.0)));
        assert!(
            o.is_clear(p(15.0, 5.0), p(5.0, 15.0)),
            "through the reflex corner"
        );
        assert!(
            !o.is_clear(p(18.0, 8.0), p(8.0, 18.0)),
            "cuts the missing square"
        );
        assert!(
            !o.is_clear(p(20.0, 10.0), p(10.0, 20.0)),
            "corner to corner outside"
        );
        assert!(o.outside_boundary(p(15.0, 15.0)));
        let corners = o.corners();
        assert_eq!(corners.len(), 1);
        assert_eq!(corners[0].at, p(10.0, 10.0));
    }
}
