//! The depot's local frame on the Earth: a local tangent plane (east, north) on the
//! WGS84 ellipsoid at the georeferenced origin, mapped to longitude and latitude
//! through Earth-centred coordinates and back.

use crate::model::{GeoOrigin, Point};

const WGS84_A: f64 = 6_378_137.0;
const WGS84_F: f64 = 1.0 / 298.257_223_563;

/// A local east-north tangent plane at a WGS84 origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    origin: GeoOrigin,
    ecef0: [f64; 3],
    sin_lat: f64,
    cos_lat: f64,
    sin_lon: f64,
    cos_lon: f64,
}

fn e2() -> f64 {
    WGS84_F * (2.0 - WGS84_F)
}

/// Geodetic (degrees, height in metres) to Earth-centred, Earth-fixed metres.
fn to_ecef(lat_deg: f64, lon_deg: f64, h: f64) -> [f64; 3] {
    let (sl, cl) = libm::sincos(lat_deg.to_radians());
    let (so, co) = libm::sincos(lon_deg.to_radians());
    let n = WGS84_A / (1.0 - e2() * sl * sl).sqrt();
    [
        (n + h) * cl * co,
        (n + h) * cl * so,
        (n * (1.0 - e2()) + h) * sl,
    ]
}

/// Earth-centred, Earth-fixed metres to geodetic (lat, lon in degrees, height).
fn from_ecef([x, y, z]: [f64; 3]) -> (f64, f64, f64) {
    let lon = libm::atan2(y, x);
    let p = libm::hypot(x, y);
    let mut lat = libm::atan2(z, p * (1.0 - e2()));
    let mut h = 0.0;
    for _ in 0..8 {
        let s = libm::sin(lat);
        let n = WGS84_A / (1.0 - e2() * s * s).sqrt();
        h = p / libm::cos(lat) - n;
        lat = libm::atan2(z, p * (1.0 - e2() * n / (n + h)));
    }
    (lat.to_degrees(), lon.to_degrees(), h)
}

impl LocalFrame {
    pub fn new(origin: GeoOrigin) -> Self {
        let (sin_lat, cos_lat) = libm::sincos(origin.lat.to_radians());
        let (sin_lon, cos_lon) = libm::sincos(origin.lon.to_radians());
        LocalFrame {
            origin,
            ecef0: to_ecef(origin.lat, origin.lon, 0.0),
            sin_lat,
            cos_lat,
            sin_lon,
            cos_lon,
        }
    }

    pub fn origin(&self) -> GeoOrigin {
        self.origin
    }

    /// The distance over the ground from the origin to `[lon, lat]`, in metres (the
    /// great circle of a sphere of the Earth's mean radius: within 0.5 % of the
    /// ellipsoid's). Unlike the tangent plane's, it grows all the way to the antipode,
    /// which the plane would put close to the origin.
    pub fn ground_distance_m(&self, [lon, lat]: [f64; 2]) -> f64 {
        const MEAN_RADIUS_M: f64 = 6_371_008.8;
        let (lat0, lat1) = (self.origin.lat.to_radians(), lat.to_radians());
        let half_dlat = (lat1 - lat0) / 2.0;
        let half_dlon = (lon - self.origin.lon).to_radians() / 2.0;
        let h = libm::sin(half_dlat).powi(2)
            + libm::cos(lat0) * libm::cos(lat1) * libm::sin(half_dlon).powi(2);
        2.0 * MEAN_RADIUS_M * libm::asin(h.clamp(0.0, 1.0).sqrt())
    }

    /// A point of the tangent plane (height 0 above the origin's plane) to `[lon, lat]`.
    pub fn to_lon_lat(&self, p: Point) -> [f64; 2] {
        let (e, n) = (p.x, p.y);
        let ecef = [
            self.ecef0[0] - self.sin_lon * e - self.sin_lat * self.cos_lon * n,
            self.ecef0[1] + self.cos_lon * e - self.sin_lat * self.sin_lon * n,
            self.ecef0[2] + self.cos_lat * n,
        ];
        let (lat, lon, _) = from_ecef(ecef);
        [lon, lat]
    }

    /// `[lon, lat]` back to the tangent plane: the inverse of [`Self::to_lon_lat`],
    /// refined by fixed-point steps so that a round trip returns the same point.
    pub fn to_local(&self, lon_lat: [f64; 2]) -> Point {
        let guess = |lon: f64, lat: f64| {
            let q = to_ecef(lat, lon, 0.0);
            let d = [
                q[0] - self.ecef0[0],
                q[1] - self.ecef0[1],
                q[2] - self.ecef0[2],
            ];
            let e = -self.sin_lon * d[0] + self.cos_lon * d[1];
            let n = -self.sin_lat * self.cos_lon * d[0] - self.sin_lat * self.sin_lon * d[1]
                + self.cos_lat * d[2];
            Point::new(e, n)
        };
        let target = guess(lon_lat[0], lon_lat[1]);
        let mut p = target;
        for _ in 0..4 {
            let [lon, lat] = self.to_lon_lat(p);
            let back = guess(lon, lat);
            p = Point::new(p.x + target.x - back.x, p.y + target.y - back.y);
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn origin_maps_to_itself() {
        let f = LocalFrame::new(GeoOrigin {
            lon: 103.85,
            lat: 36.05,
        });
        let [lon, lat] = f.to_lon_lat(Point::ORIGIN);
        assert!((lon - 103.85).abs() < 1e-12 && (lat - 36.05).abs() < 1e-12);
    }

    #[test]
    fn round_trip_is_exact_to_a_millimetre() {
        let f = LocalFrame::new(GeoOrigin {
            lon: -70.5,
            lat: -45.2,
        });
        for &(x, y) in &[
            (0.0, 0.0),
            (1000.0, -250.0),
            (-7000.0, 7000.0),
            (9999.0, 1.0),
        ] {
            let p = f.to_local(f.to_lon_lat(Point::new(x, y)));
            assert!(
                (p.x - x).abs() < 1e-3 && (p.y - y).abs() < 1e-3,
                "{x},{y} -> {p:?}"
            );
        }
    }

    #[test]
    fn east_is_east_and_north_is_north() {
        let f = LocalFrame::new(GeoOrigin {
            lon: 10.0,
            lat: 50.0,
        });
        let [lon_e, lat_e] = f.to_lon_lat(Point::new(100.0, 0.0));
        let [lon_n, lat_n] = f.to_lon_lat(Point::new(0.0, 100.0));
        assert!(lon_e > 10.0 && (lat_e - 50.0).abs() < 1e-5);
        assert!(lat_n > 50.0 && (lon_n - 10.0).abs() < 1e-9);
    }
}
