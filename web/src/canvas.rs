//! Drawing the map on the `<canvas>`: regions filled by degradation (ineligible ones
//! hatched with a dashed outline), depot and landing site, each flying UAV's route with
//! numbered stops, a north arrow, a scale bar and the degradation legend. The geometry
//! comes from [`crate::view`]; this module only paints.

use sward_core::planner::Solution;
use sward_core::style::{degradation_colour, uav_colour};
use sward_core::{Instance, Point, Region};
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::format::text_colour_on;
use crate::view::{
    content_bounds, region_disc_radius_m, route_polylines, scale_bar_metres, serving_uavs,
    ScreenRect, View,
};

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
const FONT: &str = "system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif";

/// What the map shows: the scenario and, once planned, its solution.
#[derive(Debug, Clone, Copy)]
pub struct MapScene<'a> {
    pub instance: &'a Instance,
    pub solution: Option<&'a Solution>,
}

/// Redraws the whole map at `device_pixel_ratio` and returns how many route polylines
/// it drew (one per UAV with at least one stop).
pub fn draw_map(
    canvas: &HtmlCanvasElement,
    scene: MapScene<'_>,
    device_pixel_ratio: f64,
) -> Result<usize, String> {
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
        view: View::fit(
            &content_bounds(scene.instance),
            ScreenRect {
                left: 0.0,
                top: 0.0,
                width: MAP_SIZE_CSS_PX,
                height: MAP_SIZE_CSS_PX - LEGEND_HEIGHT,
            },
            MAP_MARGIN,
        ),
    };
    painter.background();
    let serving = scene
        .solution
        .map(|solution| serving_uavs(scene.instance.regions.len(), solution))
        .unwrap_or_default();
    for (index, region) in scene.instance.regions.iter().enumerate() {
        let served_by = serving.get(index).copied().flatten();
        painter.region(region, scene.instance, served_by)?;
    }
    let polylines = scene
        .solution
        .map(|solution| route_polylines(scene.instance, solution))
        .unwrap_or_default();
    for polyline in &polylines {
        painter.route_line(uav_colour(polyline.uav), &polyline.points);
    }
    for polyline in &polylines {
        painter.stop_markers(uav_colour(polyline.uav), polyline.stops())?;
    }
    painter.depot()?;
    if let Some(landing) = scene.instance.landing {
        painter.landing(landing)?;
    }
    painter.north_arrow()?;
    painter.legend()?;
    Ok(polylines.len())
}

/// Turns a JavaScript exception into a one-line message.
fn js_error(what: &'static str) -> impl Fn(JsValue) -> String {
    move |error| match error.as_string() {
        Some(detail) => format!("{what}: {detail}"),
        None => format!("{what}: {error:?}"),
    }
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
    fn background(&self) {
        let c = self.context;
        c.set_fill_style_str(BACKGROUND);
        c.fill_rect(0.0, 0.0, MAP_SIZE_CSS_PX, MAP_SIZE_CSS_PX);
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
        let c = self.context;
        let (left, top) = self.view.to_screen(Point::ORIGIN);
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
