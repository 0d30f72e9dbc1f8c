//! The training log: one [`LogRow`] per step, written as `train.csv` ([`write_log`]) and
//! read back ([`read_log`]) for plots of finished runs. Below the training loops and the
//! curves, which both read it.

use std::fs;
use std::path::Path;

use serde::{Deserialize, Serialize};

/// One line of `train.csv`.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct LogRow {
    pub phase: String,
    pub step: u64,
    pub seconds: f64,
    pub instances: u64,
    pub loss: f64,
    /// Mean return of the step's episodes (share of the weight on offer).
    pub train_return: f64,
    /// Mean greedy return on the validation set, when validated at this step.
    pub validation_return: Option<f64>,
    /// The policy's validation objective over the greedy route planner's.
    pub validation_vs_greedy: Option<f64>,
    /// Mean circles restored on the paper's U4-R60 curve instances with the policy inside
    /// KC ([`crate::field`]), when validated at this step.
    pub u4r60_circles: Option<f64>,
}

/// Writes `rows` as `train.csv` at `path`.
pub fn write_log(rows: &[LogRow], path: &Path) -> Result<(), String> {
    let mut out = String::from(
        "phase,step,seconds,instances,loss,train_return,validation_return,validation_vs_greedy,u4r60_circles\n",
    );
    for r in rows {
        let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6}"));
        out.push_str(&format!(
            "{},{},{:.1},{},{:.6},{:.6},{},{},{}\n",
            r.phase,
            r.step,
            r.seconds,
            r.instances,
            r.loss,
            r.train_return,
            opt(r.validation_return),
            opt(r.validation_vs_greedy),
            opt(r.u4r60_circles)
        ));
    }
    fs::write(path, out).map_err(|e| format!("{}: {e}", path.display()))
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
            // Logs written before the U4-R60 column have 8 fields.
            if f.len() != 8 && f.len() != 9 {
                return Err(bad("expected 9 fields"));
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
                u4r60_circles: f.get(8).map_or(Ok(None), |v| opt(v)).map_err(|e| bad(&e))?,
            })
        })
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A log of three rows: one not validated, then two validated, the first of them
    /// without the U4-R60 column (as older logs are).
    pub(crate) const SAMPLE: &str =
        "phase,step,seconds,instances,loss,train_return,validation_return,validation_vs_greedy\n\
                    imitation,1,0.6,32,5.1,0.5,,\n\
                    reinforce,2,1.2,64,-1.0,0.4,0.41,0.87\n\
                    reinforce,3,1.8,96,-1.0,0.4,0.42,0.88,612.5\n";

    /// A log reads back with its optional validation columns, and a broken line is refused.
    #[test]
    fn logs_read_back() {
        let text = SAMPLE;
        let rows = read_log(text).expect("reads");
        assert_eq!(rows.len(), 3);
        assert_eq!(rows[1].u4r60_circles, None);
        assert_eq!(rows[2].u4r60_circles, Some(612.5));
        assert_eq!(rows[0].validation_return, None);
        assert_eq!(rows[1].validation_vs_greedy, Some(0.87));
        assert!(read_log("header\nimitation,1,2\n").is_err());
    }
}
