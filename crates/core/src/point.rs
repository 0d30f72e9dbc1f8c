//! A point of the depot's local metric frame and its distance, below everything that
//! places things on a field (the model, the airspace, the legs).

use serde::{Deserialize, Serialize};

/// A point of the depot's local metric frame (x east, y north, metres).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub const ORIGIN: Point = Point { x: 0.0, y: 0.0 };

    pub fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }

    /// Euclidean distance in metres, in `f64` as docs/MODEL.md fixes: `sqrt(dx^2 + dy^2)`,
    /// correctly rounded on every target (unlike `hypot`, which differs between libms).
    #[inline]
    pub fn distance(self, other: Point) -> f64 {
        let (dx, dy) = (self.x - other.x, self.y - other.y);
        (dx * dx + dy * dy).sqrt()
    }
}
