//! The training curves as SVG (plotters), against training minutes, one line per run, the
//! phase change marked: the greedy validation return (share of the weight on offer), and
//! the paper's U4-R60 curve of restored circles with the heuristics as reference lines.

use std::path::Path;

use plotters::prelude::*;

use crate::log::LogRow;

/// Plots the validation curves of `runs` (label, log) into `path`.
pub fn plot(runs: &[(&str, &[LogRow])], path: &Path) -> Result<(), String> {
    plot_metric(
        runs,
        &Chart {
            title: "Greedy validation return (256 instances)",
            y_desc: "share of the weight on offer",
            metric: |r| r.validation_return,
            references: &[],
        },
        path,
    )
}

/// Plots the paper's U4-R60 curve of `runs` into `path`: mean circles restored (by the
/// BFPRL policy inside KC, by a fleet model alone), the heuristics' figures on the same
/// instances as flat lines.
pub fn plot_field(
    runs: &[(&str, &[LogRow])],
    references: &[(&str, f64)],
    path: &Path,
) -> Result<(), String> {
    plot_metric(
        runs,
        &Chart {
            title: "U4-R60: circles restored (4 instances; BFPRL inside KC, fleet models alone)",
            y_desc: "restored circles (mean per instance)",
            metric: |r| r.u4r60_circles,
            references,
        },
        path,
    )
}

/// What one plot shows.
struct Chart<'a> {
    title: &'a str,
    y_desc: &'a str,
    metric: fn(&LogRow) -> Option<f64>,
    references: &'a [(&'a str, f64)],
}

fn plot_metric(runs: &[(&str, &[LogRow])], chart: &Chart, path: &Path) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let points = |rows: &[LogRow]| -> Vec<(f64, f64)> {
        rows.iter()
            .filter_map(|r| (chart.metric)(r).map(|v| (r.seconds / 60.0, v)))
            .collect()
    };
    let all: Vec<(f64, f64)> = runs.iter().flat_map(|(_, r)| points(r)).collect();
    let x_max = all.iter().map(|p| p.0).fold(1.0, f64::max);
    let ys = all
        .iter()
        .map(|p| p.1)
        .chain(chart.references.iter().map(|r| r.1));
    let (y_min, y_max) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    });
    let (y_min, y_max) = if y_min.is_finite() && y_max > y_min {
        let pad = 0.05 * (y_max - y_min);
        (y_min - pad, y_max + pad)
    } else {
        (0.0, 1.0)
    };
    let root = SVGBackend::new(path, (800, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut plot = ChartBuilder::on(&root)
        .caption(chart.title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max, y_min..y_max)
        .map_err(|e| err(&e))?;
    plot.configure_mesh()
        .x_desc("training minutes")
        .y_desc(chart.y_desc)
        .draw()
        .map_err(|e| err(&e))?;
    let colours = [BLUE, RED, GREEN, MAGENTA];
    for (i, (label, rows)) in runs.iter().enumerate() {
        let colour = colours[i % colours.len()];
        plot.draw_series(LineSeries::new(points(rows), colour.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label(*label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
        // The switch from imitation to actor-critic, where there is one.
        if let Some(r) = rows.iter().find(|r| r.phase == "reinforce") {
            let x = r.seconds / 60.0;
            plot.draw_series(LineSeries::new(
                vec![(x, y_min), (x, y_max)],
                colour.mix(0.3).stroke_width(1),
            ))
            .map_err(|e| err(&e))?;
        }
    }
    let greys = [RGBColor(90, 90, 90), RGBColor(160, 120, 40)];
    for (i, &(name, value)) in chart.references.iter().enumerate() {
        let colour = greys[i % greys.len()];
        plot.draw_series(DashedLineSeries::new(
            vec![(0.0, value), (x_max, value)],
            6,
            4,
            colour.stroke_width(1),
        ))
        .map_err(|e| err(&e))?
        .label(format!("{name} (heuristic): {value:.1}"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    plot.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::read_log;

    /// A log, read back, plots as both curves.
    #[test]
    fn logs_plot() {
        let text = crate::log::tests::SAMPLE;
        let rows = read_log(text).expect("reads");
        let path = std::env::temp_dir().join(format!("sward-curve-{}.svg", std::process::id()));
        plot(&[("run", &rows)], &path).expect("plots");
        plot_field(&[("run", &rows)], &[("kc", 600.0)], &path).expect("plots the field curve");
        assert!(std::fs::read_to_string(&path)
            .expect("svg")
            .contains("<svg"));
    }
}
