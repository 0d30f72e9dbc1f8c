//! Value parsers the subcommands share: number pairs, origins, points and time limits,
//! each refusing bad text in one line.

use sward_core::{GeoOrigin, Point};

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("expected two numbers A,B, got {s:?}"))?;
    let a: f64 = a
        .trim()
        .parse()
        .map_err(|_| format!("{a:?} is not a number"))?;
    let b: f64 = b
        .trim()
        .parse()
        .map_err(|_| format!("{b:?} is not a number"))?;
    if !(a.is_finite() && b.is_finite()) {
        return Err(format!("{s:?} has a number that is not finite"));
    }
    Ok((a, b))
}

pub fn parse_origin(s: &str) -> Result<GeoOrigin, String> {
    let (lon, lat) = parse_pair(s)?;
    GeoOrigin { lon, lat }.check()
}

/// The longest time limit taken: a day.
const MAX_TIME_LIMIT_S: f64 = 86_400.0;

pub fn parse_time_limit(s: &str) -> Result<f64, String> {
    let t: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of seconds"))?;
    if !(t > 0.0 && t <= MAX_TIME_LIMIT_S) {
        return Err(format!(
            "{s:?} is not a time limit between 0 and {MAX_TIME_LIMIT_S} seconds"
        ));
    }
    Ok(t)
}

pub fn parse_point(s: &str) -> Result<Point, String> {
    parse_pair(s).map(|(x, y)| Point::new(x, y))
}
