//! The map's geometry, free of the DOM: the bounds of everything a scenario shows, the
//! view that maps metres (x east, y north) to canvas pixels (y down) and back, with
//! fit-to-content, pan and zoom around a screen point within limits, route polylines, the
//! scale bar's length and the metre grid's spacing. Unit-tested natively.

use sward_core::planner::Solution;
use sward_core::problem::IndexedStop;
use sward_core::{Instance, Physics, Point, Problem, Region};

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

    /// The point of the local frame at canvas position `(left, top)`: the inverse of
    /// [`View::to_screen`].
    pub fn to_world(self, left: f64, top: f64) -> Point {
        Point::new(
            (left - self.origin_left) / self.pixels_per_metre,
            (self.origin_top - top) / self.pixels_per_metre,
        )
    }

    /// A length in pixels as metres (a pick tolerance, say).
    pub fn metres(self, pixels: f64) -> f64 {
        pixels / self.pixels_per_metre
    }

    /// The view moved by `(by_left, by_top)` pixels: what was drawn at a canvas position is
    /// drawn that far right and down, as when the map is dragged by the pointer.
    pub fn panned(self, by_left: f64, by_top: f64) -> View {
        if !(by_left.is_finite() && by_top.is_finite()) {
            return self;
        }
        View {
            origin_left: self.origin_left + by_left,
            origin_top: self.origin_top + by_top,
            ..self
        }
    }

    /// The view magnified by `factor` (above 1 zooms in) around the canvas position
    /// `(left, top)`, which keeps showing the same point of the ground. The scale stays
    /// within [`MIN_PIXELS_PER_METRE`]..=[`MAX_PIXELS_PER_METRE`], so a zoom at a limit
    /// changes nothing; a factor that is not a positive number changes nothing either.
    pub fn zoomed_around(self, factor: f64, left: f64, top: f64) -> View {
        if !(factor.is_finite() && factor > 0.0 && left.is_finite() && top.is_finite()) {
            return self;
        }
        let anchor = self.to_world(left, top);
        let pixels_per_metre =
            (self.pixels_per_metre * factor).clamp(MIN_PIXELS_PER_METRE, MAX_PIXELS_PER_METRE);
        View {
            pixels_per_metre,
            origin_left: left - anchor.x * pixels_per_metre,
            origin_top: top + anchor.y * pixels_per_metre,
        }
    }

    /// The part of the ground that `area` shows.
    pub fn visible_bounds(self, area: ScreenRect) -> Bounds {
        let mut bounds = Bounds::EMPTY;
        bounds.include(self.to_world(area.left, area.top));
        bounds.include(self.to_world(area.left + area.width, area.top + area.height));
        bounds
    }
}

/// The closest a view may zoom out, in pixels per metre: 1 km a pixel, several hundred
/// kilometres across the canvas, far beyond any field campaign.
pub const MIN_PIXELS_PER_METRE: f64 = 1e-3;
/// The closest a view may zoom in, in pixels per metre: 1 cm a pixel, far below a drone's
/// positioning accuracy, and still far from where `f64` pixels lose precision.
pub const MAX_PIXELS_PER_METRE: f64 = 100.0;

/// The magnification of one zoom button press (two presses double the scale).
pub const ZOOM_STEP: f64 = std::f64::consts::SQRT_2;

/// The magnification for a wheel event that scrolled `delta_pixels` (the DOM's `deltaY`
/// in pixel mode, positive away from the user): scrolling away zooms out, and 300 pixels
/// of scrolling halve or double the scale, so a notched wheel (about 100 a notch) and a
/// touchpad (many small deltas) zoom at the same rate per distance scrolled.
pub fn wheel_zoom_factor(delta_pixels: f64) -> f64 {
    if !delta_pixels.is_finite() {
        return 1.0;
    }
    // Clamped so that one enormous delta (line mode misread as pixels) cannot jump far.
    2f64.powf(-delta_pixels.clamp(-600.0, 600.0) / 300.0)
}

/// The fewest pixels between neighbouring grid lines; the 1-2-5 steps grow by at most 2.5,
/// so lines end up between 50 and 125 pixels apart.
pub const MIN_GRID_SPACING_PX: f64 = 50.0;

/// The metre grid's spacing at `pixels_per_metre`: the smallest round length (1, 2 or 5
/// times a power of ten metres) that is at least [`MIN_GRID_SPACING_PX`] pixels long.
pub fn grid_spacing_m(pixels_per_metre: f64) -> f64 {
    if !(pixels_per_metre.is_finite() && pixels_per_metre > 0.0) {
        return 1.0;
    }
    let least = MIN_GRID_SPACING_PX / pixels_per_metre;
    let power = 10f64.powf(least.log10().floor());
    // Steps up to 10 (the next power) cover a `floor` that rounded one power low.
    [1.0, 2.0, 5.0, 10.0, 20.0]
        .into_iter()
        .map(|step| step * power)
        .find(|&spacing| spacing >= least)
        .unwrap_or(10.0 * power)
}

/// Where the metre grid's lines cross `area`: the world coordinates that are multiples of
/// `spacing_m`, as canvas positions.
#[derive(Debug, Clone, PartialEq)]
pub struct GridLines {
    pub spacing_m: f64,
    /// Canvas x of each vertical line (a constant world x), left to right.
    pub lefts: Vec<f64>,
    /// Canvas y of each horizontal line (a constant world y), top to bottom.
    pub tops: Vec<f64>,
}

/// The grid lines `view` shows across `area`.
pub fn grid_lines(view: View, area: ScreenRect) -> GridLines {
    let spacing_m = grid_spacing_m(view.pixels_per_metre);
    let visible = view.visible_bounds(area);
    // At most a few dozen lines: the spacing is at least 50 px, whatever the zoom.
    let multiples = |min: f64, max: f64| -> Vec<f64> {
        if !(min.is_finite() && max.is_finite()) {
            return Vec::new();
        }
        let first = (min / spacing_m).ceil() as i64;
        let last = (max / spacing_m).floor() as i64;
        (first..=last).map(|k| k as f64 * spacing_m).collect()
    };
    let lefts = multiples(visible.min_x, visible.max_x)
        .into_iter()
        .map(|x| view.to_screen(Point::new(x, 0.0)).0)
        .collect();
    let mut tops: Vec<f64> = multiples(visible.min_y, visible.max_y)
        .into_iter()
        .map(|y| view.to_screen(Point::new(0.0, y)).1)
        .collect();
    tops.reverse();
    GridLines {
        spacing_m,
        lefts,
        tops,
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

/// One UAV's flight as drawn: depot, its stops in order (and each leg's corners round
/// the no-fly zones), landing site.
#[derive(Debug, Clone, PartialEq)]
pub struct RoutePolyline {
    pub uav: usize,
    /// The line flown: depot first, landing site last, the stops and corners between.
    pub points: Vec<Point>,
    /// The stops, in order.
    pub stops: Vec<Point>,
}

impl RoutePolyline {
    /// The stops, without the depot and the landing site.
    pub fn stops(&self) -> &[Point] {
        &self.stops
    }
}

/// The polylines of every UAV that flies (empty routes are skipped), through the legs'
/// corners ([`Problem::route_line`]).
pub fn route_polylines(problem: &Problem, solution: &Solution) -> Vec<RoutePolyline> {
    solution
        .iter()
        .enumerate()
        .filter(|(_, route)| !route.is_empty())
        .map(|(uav, route)| {
            let route: Vec<IndexedStop> = route
                .iter()
                .copied()
                .filter(|s| s.region < problem.sites.len())
                .collect();
            RoutePolyline {
                uav,
                points: problem.route_line(&route),
                stops: route.iter().map(|s| problem.pos(s.region)).collect(),
            }
        })
        .collect()
}

/// For each region, the UAV that serves it (the first, if a plan repeats one).
pub fn serving_uavs(region_count: usize, solution: &Solution) -> Vec<Option<usize>> {
    let mut served = vec![None; region_count];
    for (uav, route) in solution.iter().enumerate() {
        for &IndexedStop { region, .. } in route {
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
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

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
        let text = include_str!("../../assets/demo.sward.json");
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
        let text = include_str!("../../assets/demo.sward.json");
        let instance = sward_core::Instance::from_json(text)
            .expect("demo loads")
            .instance;
        let solution = vec![
            vec![IndexedStop::new(0, 3), IndexedStop::new(1, 2)],
            vec![],
            vec![IndexedStop::new(2, 1)],
        ];
        let lines = route_polylines(&sward_core::Problem::new(&instance), &solution);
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

    fn sample_view() -> View {
        View {
            pixels_per_metre: 1.7,
            origin_left: 123.0,
            origin_top: 456.0,
        }
    }

    fn close_points(a: Point, b: Point) -> bool {
        (a.x - b.x).abs() < 1e-9 && (a.y - b.y).abs() < 1e-9
    }

    #[test]
    fn to_world_inverts_to_screen() {
        let view = sample_view();
        for p in [
            Point::ORIGIN,
            Point::new(-250.5, 310.25),
            Point::new(1e4, -7e3),
        ] {
            let (left, top) = view.to_screen(p);
            assert!(close_points(view.to_world(left, top), p));
        }
        let p = view.to_world(10.0, 20.0);
        let (left, top) = view.to_screen(p);
        assert!(close(left, 10.0) && close(top, 20.0));
        assert!(close(view.metres(view.pixels(42.0)), 42.0));
    }

    #[test]
    fn zooming_keeps_the_point_under_the_cursor_in_place() {
        let view = sample_view();
        let (left, top) = (300.0, 200.0);
        let under_cursor = view.to_world(left, top);
        for factor in [2.0, 0.5, ZOOM_STEP, wheel_zoom_factor(120.0)] {
            let zoomed = view.zoomed_around(factor, left, top);
            assert!(close(
                zoomed.pixels_per_metre,
                view.pixels_per_metre * factor
            ));
            assert!(close_points(zoomed.to_world(left, top), under_cursor));
        }
        // Zooming in then out by the same factor comes back to the same view.
        let back = view
            .zoomed_around(3.0, left, top)
            .zoomed_around(1.0 / 3.0, left, top);
        assert!(close(back.pixels_per_metre, view.pixels_per_metre));
        assert!(close(back.origin_left, view.origin_left));
        assert!(close(back.origin_top, view.origin_top));
    }

    #[test]
    fn zoom_stays_within_its_limits_and_ignores_bad_factors() {
        let view = sample_view();
        let far_in = view.zoomed_around(1e9, 50.0, 50.0);
        assert_eq!(far_in.pixels_per_metre, MAX_PIXELS_PER_METRE);
        assert_eq!(far_in.zoomed_around(2.0, 50.0, 50.0), far_in);
        let far_out = view.zoomed_around(1e-9, 50.0, 50.0);
        assert_eq!(far_out.pixels_per_metre, MIN_PIXELS_PER_METRE);
        // Even clamped, the point under the cursor stays put.
        assert!(close_points(
            far_out.to_world(50.0, 50.0),
            view.to_world(50.0, 50.0)
        ));
        for factor in [0.0, -2.0, f64::NAN, f64::INFINITY] {
            assert_eq!(view.zoomed_around(factor, 50.0, 50.0), view);
        }
    }

    #[test]
    fn wheel_zoom_goes_out_when_scrolling_away_and_cancels_out() {
        assert!(wheel_zoom_factor(100.0) < 1.0);
        assert!(wheel_zoom_factor(-100.0) > 1.0);
        assert!(close(wheel_zoom_factor(300.0), 0.5));
        assert!(close(
            wheel_zoom_factor(40.0) * wheel_zoom_factor(-40.0),
            1.0
        ));
        assert_eq!(wheel_zoom_factor(f64::NAN), 1.0);
        assert!(close(wheel_zoom_factor(1e6), 0.25));
    }

    #[test]
    fn panning_moves_everything_by_the_drag() {
        let view = sample_view();
        let p = Point::new(12.0, -34.0);
        let (left, top) = view.to_screen(p);
        let panned = view.panned(15.0, -40.0);
        let (moved_left, moved_top) = panned.to_screen(p);
        assert!(close(moved_left, left + 15.0) && close(moved_top, top - 40.0));
        assert_eq!(panned.pixels_per_metre, view.pixels_per_metre);
        assert_eq!(view.panned(f64::NAN, 1.0), view);
    }

    #[test]
    fn grid_steps_are_round_and_50_to_125_pixels_apart() {
        let mut pixels_per_metre = MIN_PIXELS_PER_METRE;
        while pixels_per_metre <= MAX_PIXELS_PER_METRE {
            let spacing = grid_spacing_m(pixels_per_metre);
            let pixels = spacing * pixels_per_metre;
            assert!(
                (MIN_GRID_SPACING_PX - 1e-9..=125.0 + 1e-9).contains(&pixels),
                "{spacing} m at {pixels_per_metre} px/m is {pixels} px"
            );
            let mantissa = spacing / 10f64.powf(spacing.log10().floor());
            assert!(
                [1.0, 2.0, 5.0, 10.0]
                    .iter()
                    .any(|&m| (mantissa - m).abs() < 1e-9),
                "{spacing} is not a 1-2-5 step"
            );
            pixels_per_metre *= 1.07;
        }
        assert_eq!(grid_spacing_m(1.0), 50.0);
        assert_eq!(grid_spacing_m(0.9), 100.0);
        assert_eq!(grid_spacing_m(0.3), 200.0);
        assert_eq!(grid_spacing_m(2.0), 50.0);
        assert_eq!(grid_spacing_m(2.1), 50.0);
        assert_eq!(grid_spacing_m(f64::NAN), 1.0);
    }

    #[test]
    fn grid_lines_fall_on_multiples_of_the_spacing_inside_the_area() {
        let view = View {
            pixels_per_metre: 1.0,
            origin_left: 360.0,
            origin_top: 340.0,
        };
        let grid = grid_lines(view, AREA);
        assert_eq!(grid.spacing_m, 50.0);
        // x from -360 to 360 m: multiples of 50 from -350 to 350.
        assert_eq!(grid.lefts.len(), 15);
        assert!(close(grid.lefts[0], 10.0));
        assert!(grid.lefts.windows(2).all(|w| close(w[1] - w[0], 50.0)));
        // y from -340 to 340 m, top to bottom: 300 m north first.
        assert_eq!(grid.tops.len(), 13);
        assert!(close(grid.tops[0], 40.0));
        assert!(grid.tops.windows(2).all(|w| close(w[1] - w[0], 50.0)));
    }
}
