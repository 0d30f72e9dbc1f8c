//! The training curve as SVG (plotters): the greedy validation return (share of the
//! weight on offer) against training minutes, one line per run, the phase change marked.

use std::path::Path;

use plotters::prelude::*;

use crate::training::LogRow;

/// Plots the validation curves of `runs` (label, log) into `path`.
pub fn plot(runs: &[(&str, &[LogRow])], path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let points = |rows: &[LogRow]| -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|r| r.validation_return.map(|v| (r.seconds / 60.0, v)))
            .collect()
    };
    let all: Vec<(f64, f64)> = runs.iter().flat_map(|(_, r)| points(r)).collect();
    let x_max = all.iter().map(|p| p.0).fold(1.0, f64::max);
    let y_min = all.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let y_max = all.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
    let (y_min, y_max) = if y_min.is_finite() && y_max > y_min {
        let pad = 0.05 * (y_max - y_min);
        (y_min - pad, y_max + pad)
    } else {
        (0.0, 1.0)
    };
    let root = SVGBackend::new(path, (800, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Greedy validation return (256 instances)",
            ("sans-serif", 20),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max, y_min..y_max)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc("training minutes")
        .y_desc("share of the weight on offer")
        .draw()
        .map_err(|e| err(&e))?;
    let colours = [BLUE, RED, GREEN, MAGENTA];
    for (i, (label, rows)) in runs.iter().enumerate() {
        let colour = colours[i % colours.len()];
        chart
            .draw_series(LineSeries::new(points(rows), colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(*label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        // The switch from imitation to actor-critic, where there is one.
        if let Some(r) = rows.iter().find(|r| r.phase == "reinforce") {
            let x = r.seconds / 60.0;
            chart
                .draw_series(LineSeries::new(
                    vec![(x, y_min), (x, y_max)],
                    colour.mix(0.3).stroke_width(1),
                ))
                .map_err(|e| err(&e))?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}
