//! The map's geometry, free of the DOM: the bounds of everything a scenario shows, the
//! fitted view that maps metres (x east, y north) to canvas pixels (y down), route
//! polylines and the scale bar's length. Unit-tested natively.

use sward_core::planner::Solution;
use sward_core::{Instance, Physics, Point, Region};

/// An axis-aligned box in the local metric frame; empty until something is included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min_x: f64,
    pub min_y: f64,
    pub max_x: f64,
    pub max_y: f64,
}

impl Bounds {
    /// The box that contains nothing.
    pub const EMPTY: Bounds = Bounds {
        min_x: f64::INFINITY,
        min_y: f64::INFINITY,
        max_x: f64::NEG_INFINITY,
        max_y: f64::NEG_INFINITY,
    };

    pub fn is_empty(&self) -> bool {
        !(self.min_x <= self.max_x && self.min_y <= self.max_y)
    }

    /// Grows the box to contain `p` (non-finite points are ignored).
    pub fn include(&mut self, p: Point) {
        if p.x.is_finite() && p.y.is_finite() {
            self.min_x = self.min_x.min(p.x);
            self.min_y = self.min_y.min(p.y);
            self.max_x = self.max_x.max(p.x);
            self.max_y = self.max_y.max(p.y);
        }
    }

    /// Grows the box to contain the disc of `radius` around `centre`.
    pub fn include_disc(&mut self, centre: Point, radius: f64) {
        self.include(Point::new(centre.x - radius, centre.y - radius));
        self.include(Point::new(centre.x + radius, centre.y + radius));
    }

    pub fn width(&self) -> f64 {
        self.max_x - self.min_x
    }

    pub fn height(&self) -> f64 {
        self.max_y - self.min_y
    }

    pub fn centre(&self) -> Point {
        Point::new(
            (self.min_x + self.max_x) / 2.0,
            (self.min_y + self.max_y) / 2.0,
        )
    }
}

/// A rectangle of the canvas, in CSS pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenRect {
    pub left: f64,
    pub top: f64,
    pub width: f64,
    pub height: f64,
}

/// The smallest extent, in metres, that a view shows (so a lone depot is not a singularity).
pub const MIN_VIEW_SPAN_M: f64 = 50.0;

/// A uniform-scale mapping from the local frame to canvas pixels, north up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// Pixels per metre.
    pub pixels_per_metre: f64,
    /// Canvas x of the world's x = 0.
    pub origin_left: f64,
    /// Canvas y of the world's y = 0.
    pub origin_top: f64,
}

impl View {
    /// The view that shows all of `bounds` centred in `area`, inset by `margin` pixels on
    /// every side, at one scale for both axes.
    pub fn fit(bounds: &Bounds, area: ScreenRect, margin: f64) -> View {
        let (centre, span_x, span_y) = if bounds.is_empty() {
            (Point::ORIGIN, MIN_VIEW_SPAN_M, MIN_VIEW_SPAN_M)
        } else {
            (
                bounds.centre(),
                bounds.width().max(MIN_VIEW_SPAN_M),
                bounds.height().max(MIN_VIEW_SPAN_M),
            )
        };
        let usable_width = (area.width - 2.0 * margin).max(1.0);
        let usable_height = (area.height - 2.0 * margin).max(1.0);
        let pixels_per_metre = (usable_width / span_x).min(usable_height / span_y);
        let area_centre_left = area.left + area.width / 2.0;
        let area_centre_top = area.top + area.height / 2.0;
        View {
            pixels_per_metre,
            origin_left: area_centre_left - centre.x * pixels_per_metre,
            origin_top: area_centre_top + centre.y * pixels_per_metre,
        }
    }

    /// Canvas position `(left, top)` of a point of the local frame.
    pub fn to_screen(self, p: Point) -> (f64, f64) {
        (
            self.origin_left + p.x * self.pixels_per_metre,
            self.origin_top - p.y * self.pixels_per_metre,
        )
    }

    /// A length in metres as pixels.
    pub fn pixels(self, metres: f64) -> f64 {
        metres * self.pixels_per_metre
    }
}

/// The radius of the disc drawn for a region without a polygon: a disc with the area of
/// its `circles` seeding circles.
pub fn region_disc_radius_m(region: &Region, physics: &Physics) -> f64 {
    physics.circle_radius_m * f64::from(region.circles).sqrt()
}

/// The bounds of everything the map shows: depot, landing site and every region.
pub fn content_bounds(instance: &Instance) -> Bounds {
    let mut bounds = Bounds::EMPTY;
    bounds.include(Point::ORIGIN);
    if let Some(landing) = instance.landing {
        bounds.include(landing);
    }
    for region in &instance.regions {
        match &region.polygon {
            Some(polygon) if polygon.len() >= 3 => {
                for &[x, y] in polygon {
                    bounds.include(Point::new(x, y));
                }
            }
            _ => bounds.include_disc(
                region.position(),
                region_disc_radius_m(region, &instance.physics),
            ),
        }
    }
    bounds
}

/// One UAV's flight as drawn: depot, its stops in order, landing site.
#[derive(Debug, Clone, PartialEq)]
pub struct RoutePolyline {
    pub uav: usize,
    /// Depot first, landing site last, the stops between.
    pub points: Vec<Point>,
}

impl RoutePolyline {
    /// The stops, without the depot and the landing site.
    pub fn stops(&self) -> &[Point] {
        match self.points.len() {
            0..=2 => &[],
            n => &self.points[1..n - 1],
        }
    }
}

/// The polylines of every UAV that flies (empty routes are skipped).
pub fn route_polylines(instance: &Instance, solution: &Solution) -> Vec<RoutePolyline> {
    solution
        .iter()
        .enumerate()
        .filter(|(_, route)| !route.is_empty())
        .map(|(uav, route)| {
            let mut points = Vec::with_capacity(route.len() + 2);
            points.push(Point::ORIGIN);
            points.extend(
                route
                    .iter()
                    .filter_map(|&(region, _)| instance.regions.get(region))
                    .map(Region::position),
            );
            points.push(instance.landing_point());
            RoutePolyline { uav, points }
        })
        .collect()
}

/// For each region, the UAV that serves it (the first, if a plan repeats one).
pub fn serving_uavs(region_count: usize, solution: &Solution) -> Vec<Option<usize>> {
    let mut served = vec![None; region_count];
    for (uav, route) in solution.iter().enumerate() {
        for &(region, _) in route {
            if let Some(slot) = served.get_mut(region) {
                slot.get_or_insert(uav);
            }
        }
    }
    served
}

/// A round scale-bar length (1, 2 or 5 times a power of ten metres) no longer than
/// `max_metres`.
pub fn scale_bar_metres(max_metres: f64) -> f64 {
    if !(max_metres.is_finite() && max_metres > 0.0) {
        return 1.0;
    }
    let power = 10f64.powf(max_metres.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|step| step * power)
        .find(|&length| length <= max_metres)
        .unwrap_or(power)
}

#[cfg(test)]
mod tests {
    use super::*;

    const AREA: ScreenRect = ScreenRect {
        left: 0.0,
        top: 0.0,
        width: 720.0,
        height: 680.0,
    };

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    fn square_bounds(min: f64, max: f64) -> Bounds {
        let mut b = Bounds::EMPTY;
        b.include(Point::new(min, min));
        b.include(Point::new(max, max));
        b
    }

    #[test]
    fn fit_keeps_every_corner_inside_the_margin_and_north_up() {
        let mut bounds = Bounds::EMPTY;
        bounds.include(Point::new(-100.0, 20.0));
        bounds.include(Point::new(900.0, 400.0));
        let view = View::fit(&bounds, AREA, 24.0);
        for p in [
            Point::new(bounds.min_x, bounds.min_y),
            Point::new(bounds.max_x, bounds.max_y),
        ] {
            let (left, top) = view.to_screen(p);
            assert!(
                (24.0 - 1e-9..=AREA.width - 24.0 + 1e-9).contains(&left),
                "{left}"
            );
            assert!(
                (24.0 - 1e-9..=AREA.height - 24.0 + 1e-9).contains(&top),
                "{top}"
            );
        }
        // North is up: a larger y is a smaller canvas top.
        let (_, low) = view.to_screen(Point::new(0.0, 0.0));
        let (_, high) = view.to_screen(Point::new(0.0, 100.0));
        assert!(high < low);
        // The wide side fills the usable width exactly.
        assert!(close(view.pixels(1000.0), 720.0 - 48.0));
    }

    #[test]
    fn fit_centres_the_content() {
        let view = View::fit(&square_bounds(0.0, 100.0), AREA, 10.0);
        let (left, top) = view.to_screen(Point::new(50.0, 50.0));
        assert!(close(left, 360.0));
        assert!(close(top, 340.0));
    }

    #[test]
    fn an_empty_or_single_point_scene_still_has_a_finite_view() {
        for bounds in [Bounds::EMPTY, square_bounds(5.0, 5.0)] {
            let view = View::fit(&bounds, AREA, 24.0);
            assert!(view.pixels_per_metre.is_finite() && view.pixels_per_metre > 0.0);
            let (left, top) = view.to_screen(Point::ORIGIN);
            assert!(left.is_finite() && top.is_finite());
        }
    }

    #[test]
    fn content_bounds_cover_depot_landing_polygons_and_discs() {
        let text = include_str!("../assets/demo.sward.json");
        let mut instance = sward_core::Instance::from_json(text)
            .expect("demo loads")
            .instance;
        let bounds = content_bounds(&instance);
        assert!(bounds.min_x <= 0.0 && bounds.min_y <= 0.0);
        assert!(bounds.max_x >= 520.0 && bounds.max_y >= 260.0);

        instance.landing = None;
        instance.regions.truncate(1);
        instance.regions[0].polygon = None;
        instance.regions[0].x = 1000.0;
        instance.regions[0].y = -200.0;
        instance.regions[0].circles = 4;
        let radius = region_disc_radius_m(&instance.regions[0], &instance.physics);
        assert!(close(radius, instance.physics.circle_radius_m * 2.0));
        let bounds = content_bounds(&instance);
        assert!(close(bounds.max_x, 1000.0 + radius));
        assert!(close(bounds.min_y, -200.0 - radius));
        assert!(close(bounds.max_y, 0.0));
    }

    #[test]
    fn polylines_run_depot_stops_landing_and_skip_idle_uavs() {
        let text = include_str!("../assets/demo.sward.json");
        let instance = sward_core::Instance::from_json(text)
            .expect("demo loads")
            .instance;
        let solution = vec![vec![(0, 3), (1, 2)], vec![], vec![(2, 1)]];
        let lines = route_polylines(&instance, &solution);
        assert_eq!(lines.len(), 2);
        assert_eq!(lines[0].uav, 0);
        assert_eq!(lines[1].uav, 2);
        assert_eq!(lines[0].points.len(), 4);
        assert_eq!(lines[0].points[0], Point::ORIGIN);
        assert_eq!(lines[0].points[3], instance.landing_point());
        assert_eq!(
            lines[0].stops(),
            &[
                instance.regions[0].position(),
                instance.regions[1].position()
            ]
        );

        let served = serving_uavs(instance.regions.len(), &solution);
        assert_eq!(&served[..4], &[Some(0), Some(0), Some(2), None]);
    }

    #[test]
    fn scale_bar_lengths_are_round() {
        assert_eq!(scale_bar_metres(180.0), 100.0);
        assert_eq!(scale_bar_metres(250.0), 200.0);
        assert_eq!(scale_bar_metres(999.0), 500.0);
        assert_eq!(scale_bar_metres(1000.0), 1000.0);
        assert!(close(scale_bar_metres(0.37), 0.2));
        assert_eq!(scale_bar_metres(0.0), 1.0);
    }
}
