//! Draws a [`Chart`] on an HTML canvas with plotters: one line per UAV in its colour, a
//! legend, the time axis as a mission clock, and a vertical line at the playback time.

use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use sward_core::timeline::UavTimeline;
use web_sys::HtmlCanvasElement;

use crate::state::mission::clock;
use crate::state::plots::{energy_chart, payload_chart, rgb, Chart, LegendCorner};

/// The energy-left chart of `timelines` at playback time `now_s`, drawn on `canvas` at
/// the canvas' own pixel size.
pub fn draw_energy(
    canvas: &HtmlCanvasElement,
    timelines: &[UavTimeline],
    now_s: f64,
) -> Result<(), String> {
    draw_chart(canvas, &energy_chart(timelines, now_s))
}

/// The seed-on-board chart of `timelines` at playback time `now_s`, drawn on `canvas`.
pub fn draw_payload(
    canvas: &HtmlCanvasElement,
    timelines: &[UavTimeline],
    now_s: f64,
) -> Result<(), String> {
    draw_chart(canvas, &payload_chart(timelines, now_s))
}

/// Draws `chart` over the whole of `canvas`.
pub fn draw_chart(canvas: &HtmlCanvasElement, chart: &Chart) -> Result<(), String> {
    let backend = CanvasBackend::with_canvas_object(canvas.clone())
        .ok_or_else(|| "the plot canvas has no 2D context".to_string())?;
    let root = backend.into_drawing_area();
    let failed =
        |error: &dyn std::fmt::Display| format!("drawing the {} plot: {error}", chart.caption);
    root.fill(&WHITE).map_err(|e| failed(&e))?;
    let mut plot = ChartBuilder::on(&root)
        .caption(chart.caption, ("sans-serif", 14))
        .margin(8)
        .x_label_area_size(36)
        .y_label_area_size(52)
        .build_cartesian_2d(0.0..chart.x_max_s / 60.0, chart.y_min..chart.y_max)
        .map_err(|e| failed(&e))?;
    // The time axis runs in minutes so that its ticks fall on round minutes; the labels
    // read as the mission clock.
    let time_label = |minutes: &f64| clock(*minutes * 60.0);
    plot.configure_mesh()
        .x_labels(6)
        .y_labels(5)
        .x_label_formatter(&time_label)
        .x_desc("mission time")
        .y_desc(chart.y_label.as_str())
        .light_line_style(RGBColor(235, 235, 235))
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(|e| failed(&e))?;
    for line in &chart.series {
        let (r, g, b) = rgb(line.colour);
        let colour = RGBColor(r, g, b);
        plot.draw_series(LineSeries::new(
            line.points.iter().map(|&(t_s, value)| (t_s / 60.0, value)),
            colour.stroke_width(2),
        ))
        .map_err(|e| failed(&e))?
        .label(format!("UAV {}", line.uav))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2)));
    }
    // The playback time, across the whole value axis.
    plot.draw_series(LineSeries::new(
        [
            (chart.now_s / 60.0, chart.y_min),
            (chart.now_s / 60.0, chart.y_max),
        ],
        BLACK.stroke_width(1),
    ))
    .map_err(|e| failed(&e))?;
    if !chart.series.is_empty() {
        let position = match chart.legend {
            LegendCorner::LowerLeft => SeriesLabelPosition::LowerLeft,
            LegendCorner::UpperRight => SeriesLabelPosition::UpperRight,
        };
        plot.configure_series_labels()
            .position(position)
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(200, 200, 200))
            .label_font(("sans-serif", 11))
            .draw()
            .map_err(|e| failed(&e))?;
    }
    root.present().map_err(|e| failed(&e))
}

#[cfg(test)]
mod tests {
    /// The charts drawn by plotters on a real canvas in headless Chromium (run-in-browser
    /// is configured once for the binary, in `autosave::browser_tests`).
    #[cfg(target_arch = "wasm32")]
    mod in_browser {
        use super::super::{draw_energy, draw_payload};
        use sward_core::planner::{self, PlanContext};
        use sward_core::timeline::{timeline, UavTimeline};
        use sward_core::{Problem, Scenario};
        use wasm_bindgen::JsCast;
        use wasm_bindgen_test::wasm_bindgen_test;
        use web_sys::HtmlCanvasElement;

        fn canvas() -> HtmlCanvasElement {
            let document = web_sys::window()
                .and_then(|window| window.document())
                .expect("a document");
            let canvas: HtmlCanvasElement = document
                .create_element("canvas")
                .expect("a canvas element")
                .dyn_into()
                .expect("an HTML canvas");
            canvas.set_width(480);
            canvas.set_height(240);
            canvas
        }

        fn timelines(routes: Option<usize>) -> Vec<UavTimeline> {
            let instance = Scenario {
                uavs: 4,
                regions: 60,
            }
            .generate(Some(20), 7);
            let problem = Problem::new(&instance);
            let routes = match routes {
                Some(count) => vec![Vec::new(); count],
                None => planner::Registry::core()
                    .solve("greedy", &problem, &PlanContext::default())
                    .expect("known planner"),
            };
            timeline(&problem, &routes)
        }

        #[wasm_bindgen_test]
        fn both_charts_draw_on_a_canvas() {
            let timelines = timelines(None);
            for draw in [draw_energy, draw_payload] {
                let canvas = canvas();
                let blank = canvas.to_data_url().expect("a data URL");
                draw(&canvas, &timelines, 300.0).expect("the chart draws");
                assert_ne!(canvas.to_data_url().expect("a data URL"), blank);
            }
        }

        #[wasm_bindgen_test]
        fn an_empty_plan_draws_empty_axes() {
            let timelines = timelines(Some(4));
            let canvas = canvas();
            draw_energy(&canvas, &timelines, 0.0).expect("the chart draws");
            draw_payload(&canvas, &timelines, 0.0).expect("the chart draws");
        }
    }
}
