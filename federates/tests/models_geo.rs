//! Geodetic <-> ENU conversion: exact WGS-84, round trips below a centimetre.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{GeoFrame, Geodetic};
use nalgebra::Point3;
use proptest::prelude::*;

#[test]
fn ecef_matches_wgs84_reference_points() {
    let eq = Geodetic::new(0.0, 0.0, 0.0).to_ecef();
    assert!((eq.x - 6_378_137.0).abs() < 1e-6 && eq.y.abs() < 1e-6 && eq.z.abs() < 1e-6);
    let pole = Geodetic::new(90.0, 0.0, 0.0).to_ecef();
    assert!((pole.z - 6_356_752.314_245).abs() < 1e-3, "{pole}");
    let back = Geodetic::from_ecef(&pole);
    assert!((back.lat_deg - 90.0).abs() < 1e-9 && back.alt_m.abs() < 1e-3);
}

#[test]
fn fifty_km_east_is_not_flat_earth() {
    // 50 km east along the tangent plane the ground curves away: the ENU point at
    // the same ellipsoid height as home lies ~196 m below the plane.
    let f = GeoFrame::new(Geodetic::new(45.0, -75.0, 0.0)).unwrap();
    let far = f.to_geodetic(&Point3::new(50_000.0, 0.0, 0.0));
    assert!((far.alt_m - 196.0).abs() < 2.0, "{far:?}");
    let p = f.to_enu(&Geodetic::new(45.0, far.lon_deg, 0.0));
    assert!(p.z < -190.0, "{p}");
}

proptest! {
    #[test]
    fn enu_round_trip_is_below_1_cm_within_50_km(
        lat in -85.0f64..85.0, lon in -180.0f64..180.0, alt in -100.0f64..3000.0,
        e in -50_000.0f64..50_000.0, n in -50_000.0f64..50_000.0, u in -500.0f64..5000.0,
    ) {
        let frame = GeoFrame::new(Geodetic::new(lat, lon, alt)).unwrap();
        let p = Point3::new(e, n, u);
        let g = frame.to_geodetic(&p);
        let back = frame.to_enu(&g);
        prop_assert!((back - p).norm() < 0.01, "{p} -> {g:?} -> {back}");
        // And the other way: geodetic -> ENU -> geodetic, measured in metres.
        let g2 = frame.to_geodetic(&frame.to_enu(&g));
        let err = (g2.to_ecef() - g.to_ecef()).norm();
        prop_assert!(err < 0.01, "{err}");
    }
}
