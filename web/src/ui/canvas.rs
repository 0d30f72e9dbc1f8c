//! Drawing the map on the `<canvas>`: the optional background of map tiles under a light
//! wash, with its attribution, the metre grid, regions filled by degradation
//! (ineligible ones hatched with a dashed outline), the outline of each region split into
//! cells, depot and landing site, each flying UAV's route with numbered stops, the selected
//! region with its vertex and edge-midpoint handles, the editing tools' preview, a north
//! arrow, a scale bar and the degradation legend. The geometry comes from [`crate::state::view`]
//! and [`crate::state::tools`]; this module only paints, from plain data.

use sward_core::planner::Solution;
use sward_core::style::{degradation_colour, uav_colour};
use sward_core::{Instance, Point, Region};
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlImageElement};

use crate::state::format::text_colour_on;
use crate::state::mission::{battery_colour, Marker};
use crate::state::tools::{edge_midpoints, ToolPreview};
use crate::state::view::{
    content_bounds, grid_lines, region_disc_radius_m, scale_bar_metres, serving_uavs,
    RoutePolyline, ScreenRect, View,
};
use sward_worker::browser::describe;

/// Width and height of the map, in CSS pixels.
pub const MAP_SIZE_CSS_PX: f64 = 720.0;
/// Height of the legend strip along the bottom of the canvas.
const LEGEND_HEIGHT: f64 = 44.0;
/// Space kept free around the content, in CSS pixels.
const MAP_MARGIN: f64 = 30.0;

const BACKGROUND: &str = "#fbfaf4";
const INK: &str = "#1f2421";
const UNSERVED_OUTLINE: &str = "#666666";
const INELIGIBLE_FILL: &str = "#dcdcdc";
const INELIGIBLE_HATCH: &str = "#8a8a8a";
const INELIGIBLE_OUTLINE: &str = "#616161";
const LANDING_FILL: &str = "#555555";
/// No-fly zones: a red wash under red hatching and outline (docs/AIRSPACE.md).
const NO_FLY: &str = "#c0392b";
const NO_FLY_FILL: &str = "rgba(192, 57, 43, 0.14)";
/// The field's boundary: a dark dashed line.
const BOUNDARY: &str = "#2b302c";
const GRID_LINE: &str = "#e6e3d8";
/// Laid over the background tiles so the regions and routes stay readable on them.
const TILE_WASH: &str = "rgba(251, 250, 244, 0.45)";
/// The outline of a region drawn as several cells, over the cells' own thin outlines.
const SPLIT_OUTLINE: &str = "#2b302c";
/// Selection and tool previews: a crimson no UAV colour comes near.
const EDIT_ACCENT: &str = "#e8175d";
const EDIT_FILL: &str = "rgba(232, 23, 93, 0.12)";
/// Radius of a vertex handle (half the side of its square) and of a midpoint handle.
const VERTEX_HANDLE_PX: f64 = 4.5;
const MIDPOINT_HANDLE_PX: f64 = 3.5;
const FONT: &str = "system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif";

/// The part of the canvas the map itself uses: all but the legend strip.
pub const MAP_AREA: ScreenRect = ScreenRect {
    left: 0.0,
    top: 0.0,
    width: MAP_SIZE_CSS_PX,
    height: MAP_SIZE_CSS_PX - LEGEND_HEIGHT,
};

/// What the map shows: the scenario and, once planned, its solution.
#[derive(Debug, Clone, Copy)]
pub struct MapScene<'a> {
    pub instance: &'a Instance,
    pub solution: Option<&'a Solution>,
    /// The solution's lines, round the no-fly zones.
    pub routes: &'a [RoutePolyline],
}

/// What the workbench draws over the scenario: where the map is looking, the grid, the
/// outlines of regions split into cells, the selection and the editing tools' preview.
/// Apart from [`MapScene`]: the scene is what is planned, the overlay how it is edited.
#[derive(Debug, Clone, Copy)]
pub struct MapOverlay<'a> {
    /// The view the user navigated to; `None` fits the content ([`fitted_view`]).
    pub view: Option<View>,
    /// Whether to draw the metre grid.
    pub grid: bool,
    /// The polygons of the edited regions that the scene shows as several cells, drawn
    /// over their cells so the region stays recognisable.
    pub split_outlines: &'a [&'a [[f64; 2]]],
    pub selection: Option<MapSelection<'a>>,
    pub preview: Option<&'a ToolPreview>,
    /// The UAVs at the mission animation's time, drawn over everything but the legend
    /// (empty without a plan).
    pub markers: &'a [Marker],
    /// The background tiles, while that layer is on and can show.
    pub background: Option<MapBackground<'a>>,
}

/// The map tiles under everything: each loaded image with the canvas rectangle it fills,
/// and the provider's attribution for the map's corner.
#[derive(Debug, Clone, Copy)]
pub struct MapBackground<'a> {
    pub tiles: &'a [(HtmlImageElement, ScreenRect)],
    pub attribution: &'a str,
}

/// What one redraw drew, for the canvas's `data-` attributes.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct MapDrawn {
    /// Route polylines.
    pub routes: usize,
    /// Background tiles.
    pub tiles: usize,
}

/// The selected region as the map highlights it. The workbench selects a region of the
/// document, which the scene may show as several cells, so the selection carries its own
/// outline rather than an index into the scene.
#[derive(Debug, Clone, Copy)]
pub struct MapSelection<'a> {
    /// The region's number in the editing tools (its document index), which a
    /// [`ToolPreview::Reshaped`] names when it reshapes this region.
    pub region: usize,
    /// The selected vertex, drawn filled.
    pub vertex: Option<usize>,
    /// The region's polygon, with handles; `None` for a region known by its position.
    pub ring: Option<&'a [[f64; 2]]>,
    /// The scene's regions that stand for it (its cells), outlined when there is no ring.
    pub cells: &'a [usize],
}

/// How far around the depot the map shows a field with nothing drawn yet: a field's
/// scale, where a drawn square is tens of metres across.
pub const EMPTY_FIELD_HALF_SPAN_M: f64 = 200.0;

/// The view that shows the whole scenario in [`MAP_AREA`]: what the map opens with and
/// what a "fit to content" button returns to. A field with no region yet shows
/// [`EMPTY_FIELD_HALF_SPAN_M`] around the depot, ready for drawing.
pub fn fitted_view(instance: &Instance) -> View {
    let mut bounds = content_bounds(instance);
    if instance.regions.is_empty() {
        let half = EMPTY_FIELD_HALF_SPAN_M;
        bounds.include(Point::new(-half, -half));
        bounds.include(Point::new(half, half));
    }
    View::fit(&bounds, MAP_AREA, MAP_MARGIN)
}

/// Redraws the whole map through `overlay`'s view, with its background, grid, selection
/// and preview, at `device_pixel_ratio`, and returns how many route polylines and tiles
/// it drew.
pub fn draw_map_with(
    canvas: &HtmlCanvasElement,
    scene: MapScene<'_>,
    overlay: MapOverlay<'_>,
    device_pixel_ratio: f64,
) -> Result<MapDrawn, String> {
    let ratio = if device_pixel_ratio.is_finite() && device_pixel_ratio > 0.0 {
        device_pixel_ratio.clamp(1.0, 4.0)
    } else {
        1.0
    };
    let backing_size = (MAP_SIZE_CSS_PX * ratio).round() as u32;
    canvas.set_width(backing_size);
    canvas.set_height(backing_size);
    let context: CanvasRenderingContext2d = canvas
        .get_context("2d")
        .map_err(js_error("the canvas refused a 2D context"))?
        .ok_or("the canvas has no 2D context")?
        .dyn_into()
        .map_err(|_| "the canvas context is not 2D".to_string())?;
    context
        .set_transform(ratio, 0.0, 0.0, ratio, 0.0, 0.0)
        .map_err(js_error("cannot scale the canvas"))?;

    let painter = Painter {
        context: &context,
        view: overlay.view.unwrap_or_else(|| fitted_view(scene.instance)),
    };
    painter.background();
    let tiles = match overlay.background {
        Some(background) => painter.tiles(background.tiles),
        None => 0,
    };
    if overlay.grid {
        painter.grid();
    }
    let serving = scene
        .solution
        .map(|solution| serving_uavs(scene.instance.regions.len(), solution))
        .unwrap_or_default();
    for (index, region) in scene.instance.regions.iter().enumerate() {
        let served_by = serving.get(index).copied().flatten();
        painter.region(region, scene.instance, served_by)?;
    }
    for outline in overlay.split_outlines {
        painter.split_outline(outline);
    }
    painter.airspace(&scene.instance.airspace)?;
    let polylines = scene.routes;
    for polyline in polylines {
        painter.route_line(uav_colour(polyline.uav), &polyline.points);
    }
    for polyline in polylines {
        painter.stop_markers(uav_colour(polyline.uav), polyline.stops())?;
    }
    painter.depot()?;
    if let Some(landing) = scene.instance.landing {
        painter.landing(landing)?;
    }
    if let Some(selection) = overlay.selection {
        painter.selection(selection, scene.instance, overlay.preview)?;
    }
    if let Some(preview) = overlay.preview {
        painter.preview(preview)?;
    }
    for marker in overlay.markers {
        painter.uav_marker(marker)?;
    }
    if let Some(background) = overlay.background {
        painter.attribution(background.attribution)?;
    }
    painter.north_arrow()?;
    painter.legend()?;
    Ok(MapDrawn {
        routes: polylines.len(),
        tiles,
    })
}

/// Turns a JavaScript exception into a one-line message.
fn js_error(what: &'static str) -> impl Fn(JsValue) -> String {
    move |error| format!("{what}: {}", describe(&error))
}

fn dashes(pattern: &[f64]) -> JsValue {
    pattern
        .iter()
        .map(|&length| JsValue::from_f64(length))
        .collect::<js_sys::Array>()
        .into()
}

/// The 2D context and the view it paints through.
struct Painter<'a> {
    context: &'a CanvasRenderingContext2d,
    view: View,
}

impl Painter<'_> {
    /// A UAV at the animation's time: a disc in its colour, a red ring when its plan has
    /// overdrawn the battery, and two gauges beside it (battery coloured by charge, with a
    /// line at the reserve it lands with, then the hopper).
    fn uav_marker(&self, marker: &Marker) -> Result<(), String> {
        const RADIUS: f64 = 7.0;
        const GAUGE_W: f64 = 18.0;
        const GAUGE_H: f64 = 4.0;
        let c = self.context;
        let (left, top) = self.view.to_screen(marker.position);
        c.begin_path();
        c.arc(left, top, RADIUS, 0.0, std::f64::consts::TAU)
            .map_err(js_error("cannot draw a UAV marker"))?;
        c.set_fill_style_str(marker.colour);
        c.fill();
        c.set_stroke_style_str("#ffffff");
        c.set_line_width(1.5);
        c.stroke();
        if marker.overdrawn {
            c.begin_path();
            c.arc(left, top, RADIUS + 3.0, 0.0, std::f64::consts::TAU)
                .map_err(js_error("cannot draw a UAV marker"))?;
            c.set_stroke_style_str("#d50000");
            c.set_line_width(2.0);
            c.stroke();
        }
        let gauge_left = left + RADIUS + 3.0;
        let gauges = [
            (
                top - GAUGE_H - 0.5,
                marker.battery,
                battery_colour(marker.battery),
            ),
            (top + 0.5, marker.payload, "#6d4c41"),
        ];
        for (gauge_top, fill, colour) in gauges {
            c.set_fill_style_str("rgba(255, 255, 255, 0.85)");
            c.fill_rect(gauge_left, gauge_top, GAUGE_W, GAUGE_H);
            c.set_fill_style_str(colour);
            c.fill_rect(gauge_left, gauge_top, GAUGE_W * fill, GAUGE_H);
            c.set_stroke_style_str(INK);
            c.set_line_width(0.5);
            c.stroke_rect(gauge_left, gauge_top, GAUGE_W, GAUGE_H);
        }
        if marker.reserve > 0.0 {
            // The reserve: the battery gauge never falls below this line in a feasible plan.
            let x = gauge_left + GAUGE_W * marker.reserve;
            let top_of = top - GAUGE_H - 0.5;
            c.begin_path();
            c.move_to(x, top_of - 1.5);
            c.line_to(x, top_of + GAUGE_H + 1.5);
            c.set_stroke_style_str(INK);
            c.set_line_width(1.0);
            c.stroke();
        }
        Ok(())
    }

    fn background(&self) {
        let c = self.context;
        c.set_fill_style_str(BACKGROUND);
        c.fill_rect(0.0, 0.0, MAP_SIZE_CSS_PX, MAP_SIZE_CSS_PX);
    }

    /// The background tiles, each scaled into its rectangle, under a light wash; returns
    /// how many were drawn (an image the browser cannot draw is skipped).
    fn tiles(&self, tiles: &[(HtmlImageElement, ScreenRect)]) -> usize {
        let c = self.context;
        let drawn = tiles
            .iter()
            .filter(|(image, rect)| {
                // A hair of overlap hides the anti-aliased seam between neighbours.
                let overlap = if rect.width > 8.0 { 0.25 } else { 0.0 };
                c.draw_image_with_html_image_element_and_dw_and_dh(
                    image,
                    rect.left - overlap,
                    rect.top - overlap,
                    rect.width + 2.0 * overlap,
                    rect.height + 2.0 * overlap,
                )
                .is_ok()
            })
            .count();
        if drawn > 0 {
            c.set_fill_style_str(TILE_WASH);
            c.fill_rect(MAP_AREA.left, MAP_AREA.top, MAP_AREA.width, MAP_AREA.height);
        }
        drawn
    }

    /// The tile provider's attribution, one line in the map's bottom-right corner over a
    /// white band (nothing when it is empty).
    fn attribution(&self, text: &str) -> Result<(), String> {
        let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
        if text.is_empty() {
            return Ok(());
        }
        let c = self.context;
        c.set_font(&format!("10px {FONT}"));
        let max_width = MAP_AREA.width - 12.0;
        let width = c
            .measure_text(&text)
            .map_err(js_error("cannot measure the attribution"))?
            .width()
            .min(max_width);
        let (right, bottom) = (
            MAP_AREA.left + MAP_AREA.width,
            MAP_AREA.top + MAP_AREA.height,
        );
        c.set_fill_style_str("rgba(255, 255, 255, 0.8)");
        c.fill_rect(right - width - 8.0, bottom - 15.0, width + 8.0, 15.0);
        c.set_fill_style_str("#333333");
        c.set_text_align("right");
        c.set_text_baseline("middle");
        c.fill_text_with_max_width(&text, right - 4.0, bottom - 7.0, max_width)
            .map_err(js_error("cannot draw the attribution"))
    }

    fn move_to(&self, p: Point) {
        let (left, top) = self.view.to_screen(p);
        self.context.move_to(left, top);
    }

    fn line_to(&self, p: Point) {
        let (left, top) = self.view.to_screen(p);
        self.context.line_to(left, top);
    }

    /// Starts a path along a region's polygon, or its disc when it has none.
    fn trace_region(&self, region: &Region, instance: &Instance) -> Result<(), String> {
        let c = self.context;
        c.begin_path();
        match &region.polygon {
            Some(polygon) if polygon.len() >= 3 => {
                self.move_to(Point::new(polygon[0][0], polygon[0][1]));
                for &[x, y] in &polygon[1..] {
                    self.line_to(Point::new(x, y));
                }
                c.close_path();
            }
            _ => {
                let (left, top) = self.view.to_screen(region.position());
                let radius = self
                    .view
                    .pixels(region_disc_radius_m(region, &instance.physics))
                    .max(2.0);
                c.arc(left, top, radius, 0.0, std::f64::consts::TAU)
                    .map_err(js_error("cannot draw a region disc"))?;
            }
        }
        Ok(())
    }

    fn region(
        &self,
        region: &Region,
        instance: &Instance,
        served_by: Option<usize>,
    ) -> Result<(), String> {
        let c = self.context;
        self.trace_region(region, instance)?;
        if region.is_eligible() {
            c.set_global_alpha(0.85);
            c.set_fill_style_str(&degradation_colour(region.degradation, true));
            c.fill();
            c.set_global_alpha(1.0);
            match served_by {
                Some(uav) => {
                    c.set_stroke_style_str(uav_colour(uav));
                    c.set_line_width(2.0);
                }
                None => {
                    c.set_stroke_style_str(UNSERVED_OUTLINE);
                    c.set_line_width(1.0);
                }
            }
            c.stroke();
        } else {
            c.set_fill_style_str(INELIGIBLE_FILL);
            c.fill();
            c.save();
            c.clip();
            self.cross_hatch(region, instance);
            c.restore();
            self.trace_region(region, instance)?;
            c.set_stroke_style_str(INELIGIBLE_OUTLINE);
            c.set_line_width(1.2);
            c.set_line_dash(&dashes(&[5.0, 4.0]))
                .map_err(js_error("cannot dash a line"))?;
            c.stroke();
            c.set_line_dash(&dashes(&[]))
                .map_err(js_error("cannot dash a line"))?;
        }
        Ok(())
    }

    /// Diagonal lines both ways across the region's screen box (the caller clips).
    fn cross_hatch(&self, region: &Region, instance: &Instance) {
        let c = self.context;
        let (centre_left, centre_top) = self.view.to_screen(region.position());
        let half = match &region.polygon {
            Some(polygon) if polygon.len() >= 3 => polygon
                .iter()
                .map(|&[x, y]| {
                    let (left, top) = self.view.to_screen(Point::new(x, y));
                    (left - centre_left).abs().max((top - centre_top).abs())
                })
                .fold(0.0, f64::max),
            _ => self
                .view
                .pixels(region_disc_radius_m(region, &instance.physics)),
        } + 2.0;
        let spacing = 6.0;
        c.begin_path();
        let mut offset = -2.0 * half;
        while offset <= 2.0 * half {
            c.move_to(centre_left + offset - half, centre_top - half);
            c.line_to(centre_left + offset + half, centre_top + half);
            c.move_to(centre_left + offset - half, centre_top + half);
            c.line_to(centre_left + offset + half, centre_top - half);
            offset += spacing;
        }
        c.set_stroke_style_str(INELIGIBLE_HATCH);
        c.set_line_width(0.8);
        c.stroke();
    }

    fn route_line(&self, colour: &str, points: &[Point]) {
        let Some((first, rest)) = points.split_first() else {
            return;
        };
        let c = self.context;
        c.begin_path();
        self.move_to(*first);
        for &p in rest {
            self.line_to(p);
        }
        c.set_line_join("round");
        c.set_line_cap("round");
        c.set_stroke_style_str("#ffffff");
        c.set_line_width(5.0);
        c.stroke();
        c.set_stroke_style_str(colour);
        c.set_line_width(2.5);
        c.stroke();
    }

    fn stop_markers(&self, colour: &str, stops: &[Point]) -> Result<(), String> {
        let c = self.context;
        c.set_font(&format!("bold 9px {FONT}"));
        c.set_text_align("center");
        c.set_text_baseline("middle");
        for (order, &stop) in stops.iter().enumerate() {
            let (left, top) = self.view.to_screen(stop);
            c.begin_path();
            c.arc(left, top, 7.5, 0.0, std::f64::consts::TAU)
                .map_err(js_error("cannot draw a stop marker"))?;
            c.set_fill_style_str(colour);
            c.fill();
            c.set_stroke_style_str("#ffffff");
            c.set_line_width(1.5);
            c.stroke();
            c.set_fill_style_str(text_colour_on(colour));
            c.fill_text(&(order + 1).to_string(), left, top + 0.5)
                .map_err(js_error("cannot label a stop"))?;
        }
        Ok(())
    }

    /// Writes `text` to the right of `(left, top)`, `gap` pixels away, or to its left
    /// where it would run off the canvas.
    fn label(&self, text: &str, left: f64, top: f64, gap: f64) -> Result<(), String> {
        let c = self.context;
        c.set_font(&format!("600 12px {FONT}"));
        c.set_text_baseline("middle");
        let width = c
            .measure_text(text)
            .map_err(js_error("cannot measure a label"))?
            .width();
        let left = if left + gap + width > MAP_SIZE_CSS_PX - 6.0 {
            left - gap - width
        } else {
            left + gap
        };
        c.set_text_align("left");
        c.set_line_width(3.0);
        c.set_stroke_style_str(BACKGROUND);
        c.stroke_text(text, left, top)
            .map_err(js_error("cannot outline a label"))?;
        c.set_fill_style_str(INK);
        c.fill_text(text, left, top)
            .map_err(js_error("cannot draw a label"))
    }

    fn depot(&self) -> Result<(), String> {
        self.depot_at(Point::ORIGIN)
    }

    fn depot_at(&self, at: Point) -> Result<(), String> {
        let c = self.context;
        let (left, top) = self.view.to_screen(at);
        let half = 6.0;
        c.set_fill_style_str("#000000");
        c.fill_rect(left - half, top - half, 2.0 * half, 2.0 * half);
        c.set_stroke_style_str("#ffffff");
        c.set_line_width(1.5);
        c.stroke_rect(left - half, top - half, 2.0 * half, 2.0 * half);
        self.label("depot", left, top + half + 4.0, half + 4.0)
    }

    fn landing(&self, landing: Point) -> Result<(), String> {
        let c = self.context;
        let (left, top) = self.view.to_screen(landing);
        let size = 8.0;
        c.begin_path();
        c.move_to(left, top - size);
        c.line_to(left + size, top + size * 0.75);
        c.line_to(left - size, top + size * 0.75);
        c.close_path();
        c.set_fill_style_str(LANDING_FILL);
        c.fill();
        c.set_stroke_style_str("#ffffff");
        c.set_line_width(1.5);
        c.stroke();
        self.label("landing", left, top + size * 0.75 + 4.0, size + 4.0)
    }

    /// Light lines at round multiples of metres across the map area, under everything.
    fn grid(&self) {
        let c = self.context;
        let lines = grid_lines(self.view, MAP_AREA);
        c.begin_path();
        // Half-pixel offsets keep one-pixel lines crisp at a ratio of 1.
        for &left in &lines.lefts {
            let left = left.round() + 0.5;
            c.move_to(left, MAP_AREA.top);
            c.line_to(left, MAP_AREA.top + MAP_AREA.height);
        }
        for &top in &lines.tops {
            let top = top.round() + 0.5;
            c.move_to(MAP_AREA.left, top);
            c.line_to(MAP_AREA.left + MAP_AREA.width, top);
        }
        c.set_stroke_style_str(GRID_LINE);
        c.set_line_width(1.0);
        c.stroke();
    }

    /// Starts a closed path along a ring of world vertices.
    fn trace_ring(&self, ring: &[[f64; 2]]) {
        let c = self.context;
        c.begin_path();
        if let Some((&[x, y], rest)) = ring.split_first() {
            self.move_to(Point::new(x, y));
            for &[x, y] in rest {
                self.line_to(Point::new(x, y));
            }
            c.close_path();
        }
    }

    /// A square handle on a vertex, filled with the accent when it is the selected one.
    fn vertex_handle(&self, at: [f64; 2], selected: bool) {
        let c = self.context;
        let (left, top) = self.view.to_screen(Point::new(at[0], at[1]));
        let half = VERTEX_HANDLE_PX;
        c.set_fill_style_str(if selected { EDIT_ACCENT } else { "#ffffff" });
        c.fill_rect(left - half, top - half, 2.0 * half, 2.0 * half);
        c.set_stroke_style_str(EDIT_ACCENT);
        c.set_line_width(1.5);
        c.stroke_rect(left - half, top - half, 2.0 * half, 2.0 * half);
    }

    /// A small round handle on an edge's midpoint, where a vertex can be inserted.
    fn midpoint_handle(&self, at: [f64; 2]) -> Result<(), String> {
        let c = self.context;
        let (left, top) = self.view.to_screen(Point::new(at[0], at[1]));
        c.begin_path();
        c.arc(left, top, MIDPOINT_HANDLE_PX, 0.0, std::f64::consts::TAU)
            .map_err(js_error("cannot draw a midpoint handle"))?;
        c.set_fill_style_str("rgba(255, 255, 255, 0.85)");
        c.fill();
        c.set_stroke_style_str(EDIT_ACCENT);
        c.set_line_width(1.0);
        c.stroke();
        Ok(())
    }

    /// The outline of a region split into cells, over the cells.
    /// The no-fly zones hatched in red, the boundary dashed.
    fn airspace(&self, airspace: &sward_core::airspace::Airspace) -> Result<(), String> {
        let c = self.context;
        for zone in &airspace.no_fly {
            if zone.polygon.len() < 3 {
                continue;
            }
            self.trace_ring(&zone.polygon);
            c.set_fill_style_str(NO_FLY_FILL);
            c.fill();
            c.save();
            c.clip();
            self.hatch(&zone.polygon);
            c.restore();
            self.trace_ring(&zone.polygon);
            c.set_line_join("round");
            c.set_stroke_style_str(NO_FLY);
            c.set_line_width(1.8);
            c.stroke();
        }
        if let Some(ring) = airspace.boundary.as_deref().filter(|r| r.len() >= 3) {
            self.trace_ring(ring);
            c.set_stroke_style_str(BOUNDARY);
            c.set_line_width(2.0);
            c.set_line_dash(&dashes(&[9.0, 5.0]))
                .map_err(js_error("cannot dash a line"))?;
            c.stroke();
            c.set_line_dash(&dashes(&[]))
                .map_err(js_error("cannot dash a line"))?;
        }
        Ok(())
    }

    /// The world point under the canvas point `(left, top)`.
    fn world_of(&self, left: f64, top: f64) -> [f64; 2] {
        let p = self.view.to_world(left, top);
        [p.x, p.y]
    }

    /// Lines rising to the right every 7 pixels across `ring`'s screen box (the caller
    /// clips to the ring).
    fn hatch(&self, ring: &[[f64; 2]]) {
        let c = self.context;
        let corners: Vec<(f64, f64)> = ring
            .iter()
            .map(|&[x, y]| self.view.to_screen(Point::new(x, y)))
            .collect();
        let (mut left, mut top, mut right, mut bottom) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
        for &(x, y) in &corners {
            left = left.min(x);
            right = right.max(x);
            top = top.min(y);
            bottom = bottom.max(y);
        }
        // A zone far larger than the map is hatched over the map alone.
        let (left, right) = (left.max(-10.0), right.min(MAP_SIZE_CSS_PX + 10.0));
        let (top, bottom) = (top.max(-10.0), bottom.min(MAP_SIZE_CSS_PX + 10.0));
        if !(left < right && top < bottom) {
            return;
        }
        let height = bottom - top;
        c.begin_path();
        let mut x = left - height;
        while x <= right {
            c.move_to(x, bottom);
            c.line_to(x + height, top);
            x += 7.0;
        }
        c.set_stroke_style_str(NO_FLY);
        c.set_line_width(0.9);
        c.stroke();
    }

    fn split_outline(&self, ring: &[[f64; 2]]) {
        if ring.len() < 3 {
            return;
        }
        let c = self.context;
        self.trace_ring(ring);
        c.set_line_join("round");
        c.set_stroke_style_str(SPLIT_OUTLINE);
        c.set_line_width(1.6);
        c.stroke();
    }

    /// The selected region outlined in the accent over a white halo, with its handles;
    /// while a drag reshapes it, the handles sit on the reshaped ring.
    fn selection(
        &self,
        selection: MapSelection<'_>,
        instance: &Instance,
        preview: Option<&ToolPreview>,
    ) -> Result<(), String> {
        let c = self.context;
        let (ring, selected_vertex) = match preview {
            Some(ToolPreview::Reshaped {
                region,
                ring,
                vertex,
            }) if *region == selection.region => (Some(ring.as_slice()), *vertex),
            _ => (
                selection.ring.filter(|polygon| polygon.len() >= 3),
                selection.vertex,
            ),
        };
        let mut outlines = Vec::new();
        match ring {
            Some(_) => outlines.push(None),
            // A region without a polygon has a disc (or its cells) and no handles.
            None => outlines.extend(
                selection
                    .cells
                    .iter()
                    .filter_map(|&cell| instance.regions.get(cell))
                    .map(Some),
            ),
        }
        for outline in outlines {
            match (outline, ring) {
                (Some(region), _) => self.trace_region(region, instance)?,
                (None, Some(ring)) => self.trace_ring(ring),
                (None, None) => continue,
            }
            c.set_line_join("round");
            c.set_stroke_style_str("#ffffff");
            c.set_line_width(5.0);
            c.stroke();
            c.set_stroke_style_str(EDIT_ACCENT);
            c.set_line_width(2.0);
            c.stroke();
        }
        if let Some(ring) = ring {
            for midpoint in edge_midpoints(ring) {
                self.midpoint_handle(midpoint)?;
            }
            for (k, &vertex) in ring.iter().enumerate() {
                self.vertex_handle(vertex, selected_vertex == Some(k));
            }
        }
        Ok(())
    }

    /// What a gesture in progress would make: dashed in the accent, translucent inside.
    fn preview(&self, preview: &ToolPreview) -> Result<(), String> {
        let c = self.context;
        match preview {
            ToolPreview::Drawing { vertices, cursor } => {
                let Some((&[x, y], rest)) = vertices.split_first() else {
                    return Ok(());
                };
                let first = Point::new(x, y);
                // The polygon as it would close at the pointer, faintly filled.
                if let Some([cx, cy]) = *cursor {
                    c.begin_path();
                    self.move_to(first);
                    for &[x, y] in rest {
                        self.line_to(Point::new(x, y));
                    }
                    self.line_to(Point::new(cx, cy));
                    c.close_path();
                    c.set_fill_style_str(EDIT_FILL);
                    c.fill();
                }
                // The edges placed so far, solid.
                c.begin_path();
                self.move_to(first);
                for &[x, y] in rest {
                    self.line_to(Point::new(x, y));
                }
                c.set_line_join("round");
                c.set_stroke_style_str(EDIT_ACCENT);
                c.set_line_width(2.0);
                c.stroke();
                // The next edge, to the pointer, dashed.
                if let (Some([cx, cy]), Some(&[lx, ly])) = (*cursor, vertices.last()) {
                    c.begin_path();
                    self.move_to(Point::new(lx, ly));
                    self.line_to(Point::new(cx, cy));
                    c.set_line_dash(&dashes(&[6.0, 4.0]))
                        .map_err(js_error("cannot dash a line"))?;
                    c.set_line_width(1.5);
                    c.stroke();
                    c.set_line_dash(&dashes(&[]))
                        .map_err(js_error("cannot dash a line"))?;
                }
                // The first vertex larger: a click on it closes the polygon.
                let (left, top) = self.view.to_screen(first);
                c.begin_path();
                c.arc(
                    left,
                    top,
                    VERTEX_HANDLE_PX + 1.5,
                    0.0,
                    std::f64::consts::TAU,
                )
                .map_err(js_error("cannot draw the first vertex"))?;
                c.set_fill_style_str("#ffffff");
                c.fill();
                c.set_stroke_style_str(EDIT_ACCENT);
                c.set_line_width(2.0);
                c.stroke();
                for &vertex in rest {
                    self.vertex_handle(vertex, false);
                }
            }
            ToolPreview::Shape { ring } => self.dashed_ring(ring)?,
            ToolPreview::Reshaped { ring, vertex, .. } => {
                self.dashed_ring(ring)?;
                if let Some(&p) = vertex.and_then(|k| ring.get(k)) {
                    self.vertex_handle(p, true);
                }
            }
            ToolPreview::Depot { at } => {
                c.set_global_alpha(0.6);
                let drawn = self.depot_at(*at);
                c.set_global_alpha(1.0);
                drawn?;
            }
            ToolPreview::Landing { at } => {
                c.set_global_alpha(0.6);
                let drawn = self.landing(*at);
                c.set_global_alpha(1.0);
                drawn?;
            }
        }
        Ok(())
    }

    /// A closed ring, translucent inside, with a dashed accent outline.
    fn dashed_ring(&self, ring: &[[f64; 2]]) -> Result<(), String> {
        let c = self.context;
        self.trace_ring(ring);
        c.set_fill_style_str(EDIT_FILL);
        c.fill();
        c.set_line_join("round");
        c.set_stroke_style_str(EDIT_ACCENT);
        c.set_line_width(2.0);
        c.set_line_dash(&dashes(&[6.0, 4.0]))
            .map_err(js_error("cannot dash a line"))?;
        c.stroke();
        c.set_line_dash(&dashes(&[]))
            .map_err(js_error("cannot dash a line"))
    }

    fn north_arrow(&self) -> Result<(), String> {
        let c = self.context;
        let (left, top) = (MAP_SIZE_CSS_PX - 22.0, 16.0);
        c.begin_path();
        c.move_to(left, top);
        c.line_to(left + 6.0, top + 16.0);
        c.line_to(left, top + 12.0);
        c.line_to(left - 6.0, top + 16.0);
        c.close_path();
        c.set_fill_style_str(INK);
        c.fill();
        c.set_font(&format!("600 11px {FONT}"));
        c.set_text_align("center");
        c.set_text_baseline("top");
        c.fill_text("N", left, top + 19.0)
            .map_err(js_error("cannot draw the north arrow"))
    }

    fn legend(&self) -> Result<(), String> {
        let c = self.context;
        let strip_top = MAP_SIZE_CSS_PX - LEGEND_HEIGHT;
        c.set_fill_style_str("#ffffff");
        c.fill_rect(0.0, strip_top, MAP_SIZE_CSS_PX, LEGEND_HEIGHT);
        c.set_fill_style_str("#d9d6cc");
        c.fill_rect(0.0, strip_top, MAP_SIZE_CSS_PX, 1.0);

        let bar_top = strip_top + 10.0;
        let text_top = bar_top + 20.0;
        c.set_font(&format!("600 12px {FONT}"));
        c.set_text_align("left");
        c.set_text_baseline("middle");
        c.set_fill_style_str(INK);
        c.fill_text("Degradation", 14.0, bar_top + 6.0)
            .map_err(js_error("cannot draw the legend"))?;

        // The restorable band 0.3..0.8, in slices of the shared palette.
        let (bar_left, bar_width, slices) = (104.0, 160.0, 40);
        for k in 0..slices {
            let t = (f64::from(k) + 0.5) / f64::from(slices);
            c.set_fill_style_str(&degradation_colour(0.3 + 0.5 * t, true));
            let slice = bar_width / f64::from(slices);
            c.fill_rect(bar_left + f64::from(k) * slice, bar_top, slice + 0.5, 12.0);
        }
        c.set_stroke_style_str(UNSERVED_OUTLINE);
        c.set_line_width(1.0);
        c.stroke_rect(bar_left, bar_top, bar_width, 12.0);
        c.set_font(&format!("10px {FONT}"));
        c.set_fill_style_str("#4a4f4b");
        c.fill_text("0.3 light", bar_left, text_top)
            .map_err(js_error("cannot draw the legend"))?;
        c.set_text_align("right");
        c.fill_text("0.8 severe", bar_left + bar_width, text_top)
            .map_err(js_error("cannot draw the legend"))?;

        // The ineligible swatch: the same hatch and dashed outline as on the map.
        let (swatch_left, swatch_width) = (290.0, 22.0);
        c.set_fill_style_str(INELIGIBLE_FILL);
        c.fill_rect(swatch_left, bar_top, swatch_width, 12.0);
        c.save();
        c.begin_path();
        c.rect(swatch_left, bar_top, swatch_width, 12.0);
        c.clip();
        c.begin_path();
        let mut offset = -12.0;
        while offset <= swatch_width {
            c.move_to(swatch_left + offset, bar_top);
            c.line_to(swatch_left + offset + 12.0, bar_top + 12.0);
            c.move_to(swatch_left + offset, bar_top + 12.0);
            c.line_to(swatch_left + offset + 12.0, bar_top);
            offset += 6.0;
        }
        c.set_stroke_style_str(INELIGIBLE_HATCH);
        c.set_line_width(0.8);
        c.stroke();
        c.restore();
        c.set_stroke_style_str(INELIGIBLE_OUTLINE);
        c.set_line_dash(&dashes(&[4.0, 3.0]))
            .map_err(js_error("cannot dash a line"))?;
        c.stroke_rect(swatch_left, bar_top, swatch_width, 12.0);
        c.set_line_dash(&dashes(&[]))
            .map_err(js_error("cannot dash a line"))?;
        c.set_text_align("left");
        c.set_font(&format!("12px {FONT}"));
        c.set_fill_style_str(INK);
        c.fill_text(
            "not restorable (< 0.3 or > 0.8)",
            swatch_left + swatch_width + 8.0,
            bar_top + 6.0,
        )
        .map_err(js_error("cannot draw the legend"))?;

        // The no-fly swatch under it, hatched as the zones are.
        let zone_top = text_top - 6.0;
        c.set_fill_style_str(NO_FLY_FILL);
        c.fill_rect(swatch_left, zone_top, swatch_width, 12.0);
        c.save();
        c.begin_path();
        c.rect(swatch_left, zone_top, swatch_width, 12.0);
        c.clip();
        self.hatch(&[
            self.world_of(swatch_left, zone_top + 12.0),
            self.world_of(swatch_left + swatch_width, zone_top),
        ]);
        c.restore();
        c.set_stroke_style_str(NO_FLY);
        c.set_line_width(1.0);
        c.stroke_rect(swatch_left, zone_top, swatch_width, 12.0);
        c.set_fill_style_str(INK);
        c.set_text_align("left");
        c.fill_text("no-fly zone", swatch_left + swatch_width + 8.0, text_top)
            .map_err(js_error("cannot draw the legend"))?;

        // The scale bar, at most 140 px long, flush right.
        let metres = scale_bar_metres(140.0 / self.view.pixels_per_metre);
        let length = self.view.pixels(metres);
        let right = MAP_SIZE_CSS_PX - 16.0;
        let bar_middle = bar_top + 6.0;
        c.begin_path();
        c.move_to(right - length, bar_middle - 4.0);
        c.line_to(right - length, bar_middle + 4.0);
        c.move_to(right - length, bar_middle);
        c.line_to(right, bar_middle);
        c.move_to(right, bar_middle - 4.0);
        c.line_to(right, bar_middle + 4.0);
        c.set_stroke_style_str(INK);
        c.set_line_width(1.5);
        c.stroke();
        c.set_text_align("center");
        c.set_font(&format!("10px {FONT}"));
        c.fill_text(&format!("{metres} m"), right - length / 2.0, text_top)
            .map_err(js_error("cannot draw the scale bar"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::document::Document;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    /// A field with nothing drawn opens at field scale, the depot in the middle, so a
    /// region drawn with a few clicks is tens of metres across, not a few.
    #[test]
    fn an_empty_field_opens_at_field_scale_around_the_depot() {
        let instance = Document::default().build().instance;
        let view = fitted_view(&instance);
        let (left, top) = view.to_screen(Point::ORIGIN);
        assert!((left - (MAP_AREA.left + MAP_AREA.width / 2.0)).abs() < 1e-9);
        assert!((top - (MAP_AREA.top + MAP_AREA.height / 2.0)).abs() < 1e-9);
        let shown_m = MAP_AREA.height.min(MAP_AREA.width) / view.pixels_per_metre;
        assert!(shown_m >= 2.0 * EMPTY_FIELD_HALF_SPAN_M, "{shown_m} m");
        assert!(shown_m < 4.0 * EMPTY_FIELD_HALF_SPAN_M, "{shown_m} m");
    }
}
