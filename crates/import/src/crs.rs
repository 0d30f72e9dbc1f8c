//! A Shapefile's `.prj` (its CRS in WKT) to WGS84 longitudes and latitudes: proj4wkt turns
//! the WKT into a proj string and proj4rs transforms each vertex, as PROJ would.

use proj4rs::proj::Proj;

use crate::error::one_line;

/// How one CRS's coordinates become WGS84's.
#[derive(Debug)]
enum Method {
    /// proj4rs, from the proj string of the WKT.
    Proj { from: Box<Proj>, to: Box<Proj> },
    /// Web Mercator (EPSG:3857, ESRI's "Mercator_Auxiliary_Sphere"), which proj4wkt does
    /// not map: its inverse is exact on a sphere of WGS84's semi-major axis.
    WebMercator,
}

/// WGS84's semi-major axis, the sphere of Web Mercator, m.
const WEB_MERCATOR_RADIUS_M: f64 = 6_378_137.0;

/// The transformation of one CRS to WGS84.
#[derive(Debug)]
pub struct ToWgs84 {
    method: Method,
    /// The CRS's name in its WKT (`PROJCS["..."` or `GEOGCS["..."`).
    pub name: String,
    /// Its proj string.
    pub proj: String,
}

/// WGS84 longitude and latitude.
const WGS84: &str = "+proj=longlat +ellps=WGS84 +datum=WGS84 +no_defs";

impl ToWgs84 {
    /// The transformation of the CRS `prj` names, or why there is none, in one line.
    pub fn from_prj(prj: &str) -> Result<ToWgs84, String> {
        let wkt = prj.trim().trim_start_matches('\u{feff}');
        let name = crs_name(wkt);
        let lower = wkt.to_ascii_lowercase();
        if lower.contains("mercator_auxiliary_sphere")
            || lower.contains("pseudo-mercator")
            || lower.contains("popular visualisation")
        {
            return Ok(ToWgs84 {
                method: Method::WebMercator,
                name,
                proj: "Web Mercator (EPSG:3857), inverted on its sphere".to_string(),
            });
        }
        let proj = proj4wkt::wkt_to_projstring(wkt).map_err(|e| {
            format!(
                "the .prj's CRS {name:?} is not one Sward can reproject ({})",
                one_line(&e.to_string())
            )
        })?;
        let from = Proj::from_proj_string(&proj).map_err(|e| {
            format!(
                "the .prj's CRS {name:?} ({proj}) is not one Sward can reproject ({})",
                one_line(&e.to_string())
            )
        })?;
        let to = Proj::from_proj_string(WGS84).map_err(|e| e.to_string())?;
        Ok(ToWgs84 {
            method: Method::Proj {
                from: Box::new(from),
                to: Box::new(to),
            },
            name,
            proj,
        })
    }

    /// `[x, y]` of the CRS as `[lon, lat]` in degrees.
    pub fn convert(&self, [x, y]: [f64; 2]) -> Result<[f64; 2], String> {
        let (lon, lat) = match &self.method {
            Method::WebMercator => {
                let r = WEB_MERCATOR_RADIUS_M;
                let lat = 2.0 * (y / r).exp().atan() - std::f64::consts::FRAC_PI_2;
                ((x / r).to_degrees(), lat.to_degrees())
            }
            Method::Proj { from, to } => {
                // proj4rs takes and gives angles in radians.
                let mut point = if from.is_latlong() {
                    (x.to_radians(), y.to_radians(), 0.0)
                } else {
                    (x, y, 0.0)
                };
                proj4rs::transform::transform(from, to, &mut point).map_err(|e| {
                    format!(
                        "({x}, {y}) cannot be reprojected from {:?} ({e})",
                        self.name
                    )
                })?;
                (point.0.to_degrees(), point.1.to_degrees())
            }
        };
        if lon.is_finite() && lat.is_finite() && lat.abs() <= 90.0 {
            Ok([lon, lat])
        } else {
            Err(format!(
                "({x}, {y}) lies outside the Earth in {:?}",
                self.name
            ))
        }
    }
}

/// The name a WKT gives its CRS: the first quoted string.
fn crs_name(wkt: &str) -> String {
    wkt.split('"').nth(1).unwrap_or("unnamed").to_string()
}
