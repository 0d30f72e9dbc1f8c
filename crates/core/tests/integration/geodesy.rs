//! The local tangent plane against Karney's geodesics (geographiclib): a point at distance
//! `s` and azimuth `a` on the plane lands within 0.1 m of the geodesic's end, up to 10 km.
#![cfg(not(target_arch = "wasm32"))]

use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};
use sward_core::geo::LocalFrame;
use sward_core::{GeoOrigin, Point};

#[test]
fn tangent_plane_matches_geodesic_to_a_decimetre_over_10_km() {
    let g = Geodesic::wgs84();
    let mut worst: f64 = 0.0;
    for &(lon, lat) in &[(103.85, 36.05), (-60.0, -35.0), (10.0, 65.0), (0.0, 0.0)] {
        let frame = LocalFrame::new(GeoOrigin { lon, lat });
        for s in [10.0, 1000.0, 5000.0, 10_000.0] {
            for k in 0..16 {
                let azi = k as f64 * 22.5;
                let p = Point::new(s * azi.to_radians().sin(), s * azi.to_radians().cos());
                let [lon2, lat2] = frame.to_lon_lat(p);
                let (lat_ref, lon_ref): (f64, f64) = g.direct(lat, lon, azi, s);
                let err: f64 = g.inverse(lat2, lon2, lat_ref, lon_ref);
                worst = worst.max(err);
            }
        }
    }
    eprintln!("worst distance to the geodesic reference: {worst:.4} m");
    assert!(
        worst < 0.1,
        "worst distance to the geodesic reference {worst} m"
    );
}
