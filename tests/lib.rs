//! Shared helpers for Sward's cross-crate and end-to-end tests: an RFC 7946 checker for
//! exported GeoJSON, written apart from the exporter so that it checks, not repeats, it.

// Tests may be long: `too_many_lines` (clippy.toml) binds the code they test.
#![cfg_attr(test, allow(clippy::too_many_lines))]

use serde_json::Value;

/// What a checked GeoJSON file holds.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct GeoJsonSummary {
    pub points: usize,
    pub polygons: usize,
    pub line_strings: usize,
    pub routes: usize,
    pub stops: usize,
    pub regions: usize,
}

fn decimals(v: f64) -> usize {
    let s = serde_json::to_string(&v).unwrap_or_default();
    s.split_once('.').map_or(0, |(_, d)| {
        d.trim_end_matches(|c: char| !c.is_ascii_digit()).len()
    })
}

fn position(p: &Value) -> Result<(f64, f64), String> {
    let a = p.as_array().ok_or("a position is not an array")?;
    if a.len() < 2 || a.len() > 3 {
        return Err(format!("a position has {} numbers", a.len()));
    }
    let lon = a[0].as_f64().ok_or("longitude is not a number")?;
    let lat = a[1].as_f64().ok_or("latitude is not a number")?;
    if !(-180.0..=180.0).contains(&lon) || !(-90.0..=90.0).contains(&lat) {
        return Err(format!("position [{lon}, {lat}] is out of lon/lat range"));
    }
    if decimals(lon) > 7 || decimals(lat) > 7 {
        return Err(format!("position [{lon}, {lat}] has more than 7 decimals"));
    }
    Ok((lon, lat))
}

fn ring_area2(ring: &[(f64, f64)]) -> f64 {
    ring.windows(2)
        .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
        .sum()
}

/// Checks a GeoJSON text against RFC 7946 as far as Sward's export uses it: a
/// FeatureCollection, WGS84 lon/lat ranges, at most 7 decimals, closed rings of at least
/// four positions, exterior rings counter-clockwise and holes clockwise.
pub fn check_geojson(text: &str) -> Result<GeoJsonSummary, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    if v["type"] != "FeatureCollection" {
        return Err("not a FeatureCollection".into());
    }
    let features = v["features"].as_array().ok_or("features is not an array")?;
    let mut s = GeoJsonSummary::default();
    for f in features {
        if f["type"] != "Feature" {
            return Err("a member of features is not a Feature".into());
        }
        if !f
            .get("properties")
            .is_some_and(|p| p.is_object() || p.is_null())
        {
            return Err("a feature lacks properties".into());
        }
        match f["properties"]["kind"].as_str() {
            Some("route") => s.routes += 1,
            Some("stop") => s.stops += 1,
            Some("region") => s.regions += 1,
            _ => {}
        }
        let g = &f["geometry"];
        let coords = &g["coordinates"];
        match g["type"].as_str() {
            Some("Point") => {
                position(coords)?;
                s.points += 1;
            }
            Some("LineString") => {
                let line = coords.as_array().ok_or("LineString coordinates")?;
                if line.len() < 2 {
                    return Err("a LineString has fewer than 2 positions".into());
                }
                for p in line {
                    position(p)?;
                }
                s.line_strings += 1;
            }
            Some("Polygon") => {
                let rings = coords.as_array().ok_or("Polygon coordinates")?;
                if rings.is_empty() {
                    return Err("a Polygon has no ring".into());
                }
                for (k, ring) in rings.iter().enumerate() {
                    let pts: Vec<(f64, f64)> = ring
                        .as_array()
                        .ok_or("a ring is not an array")?
                        .iter()
                        .map(position)
                        .collect::<Result<_, _>>()?;
                    if pts.len() < 4 {
                        return Err("a ring has fewer than 4 positions".into());
                    }
                    if pts.first() != pts.last() {
                        return Err("a ring is not closed".into());
                    }
                    let area = ring_area2(&pts);
                    if k == 0 && area <= 0.0 {
                        return Err("an exterior ring is not counter-clockwise".into());
                    }
                    if k > 0 && area >= 0.0 {
                        return Err("a hole is not clockwise".into());
                    }
                }
                s.polygons += 1;
            }
            other => return Err(format!("unexpected geometry {other:?}")),
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clockwise_ring_is_refused() {
        let cw = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},
            "geometry":{"type":"Polygon","coordinates":[[[0,0],[0,1],[1,1],[1,0],[0,0]]]}}]}"#;
        assert!(check_geojson(cw)
            .expect_err("refused")
            .contains("counter-clockwise"));
    }

    #[test]
    fn open_ring_and_bad_latitude_are_refused() {
        let open = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},
            "geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,1]]]}}]}"#;
        assert!(check_geojson(open).is_err());
        let lat = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},
            "geometry":{"type":"Point","coordinates":[0,91]}}]}"#;
        assert!(check_geojson(lat).expect_err("refused").contains("range"));
        let prec = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{},
            "geometry":{"type":"Point","coordinates":[0.123456789,1]}}]}"#;
        assert!(check_geojson(prec)
            .expect_err("refused")
            .contains("decimals"));
    }
}
