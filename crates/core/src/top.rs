//! Chao, Golden and Wasil's team-orienteering files (`n`, `m`, `tmax`, then `x y score`
//! lines) as RAMP instances, per `tests/data/top/README.md`: one circle per node,
//! priority = score, no seed or task energy, battery = `tmax f(0)`.

use crate::error::{quote, InputError};
use crate::model::{limits, Fleet, Instance, Physics, Point, Region, INSTANCE_FORMAT};

/// Converts the text of a TOP file into an instance named `name`.
pub fn import_top(name: &str, text: &str) -> Result<Instance, InputError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let mut header = |key: &str| -> Result<f64, InputError> {
        let (no, line) = lines
            .next()
            .ok_or_else(|| InputError::Other(format!("TOP file ends before its {key:?} line")))?;
        let mut parts = line.split_whitespace();
        match (
            parts.next(),
            parts.next().and_then(|v| v.parse::<f64>().ok()),
        ) {
            (Some(k), Some(v)) if k == key && v.is_finite() => Ok(v),
            _ => Err(InputError::Other(format!(
                "line {no}: expected `{key} <number>`, found {}",
                quote(line)
            ))),
        }
    };
    let n = header("n")?;
    let m = header("m")?;
    let tmax = header("tmax")?;
    if n < 2.0 || n.fract() != 0.0 {
        return Err(InputError::Other(format!(
            "n must be a whole number of at least 2 (start and end), got {n}"
        )));
    }
    if m < 1.0 || m.fract() != 0.0 || m > limits::MAX_UAVS as f64 {
        return Err(InputError::Other(format!(
            "m must be a whole number from 1 to {}, got {}",
            limits::MAX_UAVS,
            crate::error::short_number(m)
        )));
    }
    if n > limits::MAX_REGIONS as f64 + 2.0 {
        return Err(InputError::Other(format!(
            "n must be at most {} (start and end besides the regions), got {}",
            limits::MAX_REGIONS + 2,
            crate::error::short_number(n)
        )));
    }
    if tmax < 0.0 {
        return Err(InputError::Other(format!(
            "tmax must be non-negative, got {tmax}"
        )));
    }
    let mut nodes = Vec::new();
    for (no, line) in lines {
        let vals: Vec<f64> = line
            .split_whitespace()
            .map(|v| v.parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| {
                InputError::Other(format!(
                    "line {no}: expected `x y score`, found {}",
                    quote(line)
                ))
            })?;
        if vals.len() != 3 || vals.iter().any(|v| !v.is_finite()) {
            return Err(InputError::Other(format!(
                "line {no}: expected `x y score`, found {}",
                quote(line)
            )));
        }
        if vals[2] < 0.0 {
            return Err(InputError::Other(format!(
                "line {no}: negative score {}",
                vals[2]
            )));
        }
        nodes.push((vals[0], vals[1], vals[2]));
    }
    if nodes.len() != n as usize {
        return Err(InputError::Other(format!(
            "the header says n {n}, the file has {} nodes",
            nodes.len()
        )));
    }
    let (sx, sy, _) = nodes[0];
    let (ex, ey, _) = nodes[nodes.len() - 1];
    let physics = Physics {
        seed_kg_per_circle: 0.0,
        seeding_j_per_kg: 0.0,
        photo_j_per_circle: 0.0,
        ..Physics::default()
    };
    let regions = nodes[1..nodes.len() - 1]
        .iter()
        .enumerate()
        .map(|(i, &(x, y, score))| Region {
            id: format!("n{}", i + 1),
            x: x - sx,
            y: y - sy,
            degradation: 0.5,
            circles: 1,
            priority: Some(score),
            polygon: None,
        })
        .collect();
    let instance = Instance {
        airspace: Default::default(),
        format: INSTANCE_FORMAT.to_string(),
        name: name.to_string(),
        origin: None,
        landing: Some(Point::new(ex - sx, ey - sy)),
        fleet: Fleet {
            uavs: m as usize,
            energy_j: tmax * physics.flight_j_per_m(0.0),
            payload_kg: 0.0,
            reserve: 0.0,
            airframe: None,
        },
        physics,
        regions,
    };
    instance.check()?;
    Ok(instance)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: &str = "n 4\nm 2\ntmax 10.0\n1.0 1.0 0\n2.0 1.0 5\n1.0 3.0 7\n4.0 1.0 0\n";

    #[test]
    fn tiny_file_converts() {
        let inst = import_top("tiny", TINY).expect("valid");
        assert_eq!(inst.fleet.uavs, 2);
        assert_eq!(inst.regions.len(), 2);
        assert_eq!(inst.regions[1].priority, Some(7.0));
        assert_eq!((inst.regions[0].x, inst.regions[0].y), (1.0, 0.0));
        assert_eq!(inst.landing, Some(Point::new(3.0, 0.0)));
        let f0 = inst.physics.flight_j_per_m(0.0);
        assert!((inst.fleet.energy_j - 10.0 * f0).abs() < 1e-9);
    }

    #[test]
    fn bad_files_name_the_line() {
        let e = import_top("x", "n 3\nm 1\ntmax 5\n0 0 0\n1 x 3\n2 2 0\n").expect_err("refused");
        assert!(e.to_string().contains("line 5"), "{e}");
        let e = import_top("x", "n 5\nm 1\ntmax 5\n0 0 0\n2 2 0\n").expect_err("refused");
        assert!(e.to_string().contains("n 5"), "{e}");
        let e = import_top("x", "m 1\n").expect_err("refused");
        assert!(e.to_string().contains("`n <number>`"), "{e}");
    }
}
