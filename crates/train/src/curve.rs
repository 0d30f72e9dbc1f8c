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

/// Reads a `train.csv` written by the trainer back into its rows.
pub fn read_log(text: &str) -> Result<Vec<LogRow>, String> {
    let opt = |v: &str| -> Result<Option<f64>, String> {
        if v.is_empty() {
            Ok(None)
        } else {
            v.parse()
                .map(Some)
                .map_err(|_| format!("{v:?} is not a number"))
        }
    };
    text.lines()
        .skip(1)
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, line)| {
            let f: Vec<&str> = line.split(',').collect();
            let bad = |what: &str| format!("line {}: {what}", i + 2);
            if f.len() != 8 {
                return Err(bad("expected 8 fields"));
            }
            let num = |k: usize| f[k].parse::<f64>().map_err(|_| bad("not a number"));
            Ok(LogRow {
                phase: f[0].to_string(),
                step: f[1]
                    .parse()
                    .map_err(|_| bad("step is not a whole number"))?,
                seconds: num(2)?,
                instances: f[3]
                    .parse()
                    .map_err(|_| bad("instances is not a whole number"))?,
                loss: num(4)?,
                train_return: num(5)?,
                validation_return: opt(f[6]).map_err(|e| bad(&e))?,
                validation_vs_greedy: opt(f[7]).map_err(|e| bad(&e))?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A log reads back with its optional validation columns, and a broken line is refused.
    #[test]
    fn logs_read_back() {
        let text = "phase,step,seconds,instances,loss,train_return,validation_return,validation_vs_greedy\n\
                    imitation,1,0.6,32,5.1,0.5,,\n\
                    reinforce,2,1.2,64,-1.0,0.4,0.41,0.87\n";
        let rows = read_log(text).expect("reads");
        assert_eq!(rows.len(), 2);
        assert_eq!(rows[0].validation_return, None);
        assert_eq!(rows[1].validation_vs_greedy, Some(0.87));
        assert!(read_log("header\nimitation,1,2\n").is_err());
        let path = std::env::temp_dir().join(format!("sward-curve-{}.svg", std::process::id()));
        plot(&[("run", &rows)], &path).expect("plots");
        assert!(std::fs::read_to_string(&path)
            .expect("svg")
            .contains("<svg"));
    }
}
