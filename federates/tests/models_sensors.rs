//! GPS sampling and the forward obstacle detector (including the inverted-V trap).
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    Aircraft, AircraftParams, Detector, DetectorConfig, GeoFrame, Geodetic, Gps, GpsConfig, GpsError,
    GpsNoise, ObstacleConfig, ObstacleShape, WindConfig, World, WorldConfig,
};
use nalgebra::Point3;

fn mast(id: u32, e: f64, n: f64, radius: f64, height: f64) -> ObstacleConfig {
    ObstacleConfig {
        id,
        name: String::new(),
        shape: ObstacleShape::Cylinder { centre: [e, n], radius, height },
    }
}

fn world(obstacles: Vec<ObstacleConfig>) -> World {
    World::new(&WorldConfig { obstacles, ..WorldConfig::default() }, 1).unwrap()
}

#[test]
fn noiseless_gps_reports_the_true_state_in_gpsensor_fields() {
    let cfg = WorldConfig {
        wind: WindConfig { speed: 10.0, from_deg: 270.0, gust: None },
        ..WorldConfig::default()
    };
    let w = World::new(&cfg, 1).unwrap();
    let frame = GeoFrame::new(Geodetic::new(45.35, -75.9, 90.0)).unwrap();
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(1000.0, -2000.0, 150.0), 0.0, 35.0)
            .unwrap();
    ac.step(&w);
    let mut gps = Gps::new(GpsConfig::default(), 3).unwrap();
    let s = gps.update(0.0, ac.state(), &frame).unwrap();
    let back = frame.to_enu(&Geodetic::new(s.latitude, s.longitude, s.altitude));
    assert!((back - ac.state().position).norm() < 1e-3);
    assert!(s.heading.abs() < 1e-9);
    // North at 35 m/s with a 10 m/s wind from the west: track east of north.
    let expect_track = (10.0f64).atan2(35.0).to_degrees();
    assert!((s.track - expect_track).abs() < 0.01, "track {}", s.track);
    assert!((s.ground_speed - (35.0f64.powi(2) + 100.0).sqrt()).abs() < 0.01);
}

#[test]
fn gps_samples_on_its_own_rate_whatever_the_polling() {
    let frame = GeoFrame::new(Geodetic::new(0.0, 0.0, 0.0)).unwrap();
    let ac = Aircraft::new_flying(AircraftParams::default(), Point3::origin(), 0.0, 35.0).unwrap();
    let mut gps = Gps::new(GpsConfig { rate_hz: 4.0, noise: GpsNoise::default() }, 1).unwrap();
    let times: Vec<f64> =
        (0..=500).filter_map(|i| gps.update(i as f64 * 0.02, ac.state(), &frame)).map(|s| s.time).collect();
    assert_eq!(times.len(), 41);
    assert!(times.iter().enumerate().all(|(k, t)| (t - k as f64 * 0.25).abs() < 1e-12));
    // A late poll yields only the latest fix, not a backlog.
    let mut slow = Gps::new(GpsConfig { rate_hz: 4.0, noise: GpsNoise::default() }, 1).unwrap();
    assert_eq!(slow.update(1.1, ac.state(), &frame).unwrap().time, 1.0);
    assert!(slow.update(1.2, ac.state(), &frame).is_none());
    // A poll far in the future answers at once with the fix due then.
    assert_eq!(slow.update(1e9 + 0.3, ac.state(), &frame).unwrap().time, 1e9 + 0.25);
    assert!(matches!(
        Gps::new(GpsConfig { rate_hz: 0.0, noise: GpsNoise::default() }, 1),
        Err(GpsError::BadRate(_))
    ));
}

#[test]
fn gps_noise_is_seeded_with_the_configured_spread() {
    let frame = GeoFrame::new(Geodetic::new(10.0, 20.0, 0.0)).unwrap();
    let ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, 0.0, 100.0), 0.0, 35.0).unwrap();
    let cfg = GpsConfig {
        rate_hz: 10.0,
        noise: GpsNoise { horizontal_m: 2.0, vertical_m: 4.0, speed_mps: 0.1, angle_deg: 0.5 },
    };
    let alts = |seed| {
        let mut g = Gps::new(cfg.clone(), seed).unwrap();
        (0..2000)
            .filter_map(|i| g.update(i as f64 * 0.1, ac.state(), &frame))
            .map(|s| s.altitude)
            .collect::<Vec<_>>()
    };
    let (a, b, c) = (alts(5), alts(5), alts(6));
    assert_eq!(a, b);
    assert_ne!(a, c);
    let truth = frame.to_geodetic(&ac.state().position).alt_m;
    let sd = (a.iter().map(|x| (x - truth).powi(2)).sum::<f64>() / a.len() as f64).sqrt();
    assert!((sd - 4.0).abs() < 0.4, "altitude sd {sd}");
}

#[test]
fn detector_reports_distance_direction_and_height_of_what_is_ahead() {
    let w = world(vec![mast(1, 100.0, 100.0, 5.0, 40.0)]);
    let det = Detector::new(DetectorConfig::default()).unwrap();
    let seen = det.scan(&w, &Point3::new(0.0, 0.0, 20.0), 0.0);
    assert_eq!(seen.len(), 1);
    let d = &seen[0];
    assert_eq!(d.obstacle_id, 1);
    assert!((d.distance - (2.0f64.sqrt() * 100.0 - 5.0)).abs() < 0.5, "{d:?}");
    assert!((d.direction_deg - 45.0).abs() <= 1.0, "{d:?}");
    assert_eq!(d.height, 40.0);
    // Heading east the same mast is 45° to the left.
    let left = det.scan(&w, &Point3::new(0.0, 0.0, 20.0), std::f64::consts::FRAC_PI_2);
    assert!((left[0].direction_deg + 45.0).abs() <= 1.0, "{left:?}");
}

#[test]
fn obstacles_behind_beyond_range_above_or_hidden_are_not_seen() {
    let w = world(vec![
        mast(1, 0.0, -100.0, 5.0, 50.0),  // behind
        mast(2, 100.0, -5.0, 3.0, 50.0),  // abeam, just behind the wing line
        mast(3, -50.0, 400.0, 5.0, 50.0), // beyond 300 m
        mast(4, 0.0, 100.0, 10.0, 50.0),  // ahead
        mast(5, 0.0, 200.0, 5.0, 50.0),   // behind mast 4
        mast(6, 60.0, 60.0, 5.0, 10.0),   // below the fan
    ]);
    let det = Detector::new(DetectorConfig::default()).unwrap();
    let ids: Vec<u32> =
        det.scan(&w, &Point3::new(0.0, 0.0, 20.0), 0.0).iter().map(|d| d.obstacle_id).collect();
    assert_eq!(ids, vec![4]);
    // A layer tilted down sees the low one.
    let tilted =
        Detector::new(DetectorConfig { elevations_deg: vec![0.0, -10.0], ..DetectorConfig::default() })
            .unwrap();
    let ids: Vec<u32> =
        tilted.scan(&w, &Point3::new(0.0, 0.0, 20.0), 0.0).iter().map(|d| d.obstacle_id).collect();
    assert_eq!(ids, vec![6, 4]);
}

/// The thesis's inverted V: two tips wide apart, arms closing to an apex deep
/// along the track. From far away only the tips are in range and the track
/// between them looks clear; the deep obstacles appear only when it is too late.
#[test]
fn inverted_v_deep_obstacles_appear_only_when_close() {
    let mut obs = Vec::new();
    for (k, (e, n)) in [(150.0, 250.0), (100.0, 350.0), (50.0, 450.0)].into_iter().enumerate() {
        obs.push(mast(10 + k as u32, -e, n, 8.0, 60.0));
        obs.push(mast(20 + k as u32, e, n, 8.0, 60.0));
    }
    obs.push(mast(30, 0.0, 550.0, 8.0, 60.0));
    let w = world(obs);
    let det = Detector::new(DetectorConfig::default()).unwrap();
    let far = det.scan(&w, &Point3::new(0.0, 0.0, 30.0), 0.0);
    let mut ids: Vec<u32> = far.iter().map(|d| d.obstacle_id).collect();
    ids.sort();
    assert_eq!(ids, vec![10, 20], "far away only the tips are seen");
    assert!(far.iter().all(|d| d.direction_deg.abs() > 20.0), "straight ahead looks clear: {far:?}");
    let near = det.scan(&w, &Point3::new(0.0, 300.0, 30.0), 0.0);
    let mut ids: Vec<u32> = near.iter().map(|d| d.obstacle_id).collect();
    ids.sort();
    assert_eq!(ids, vec![11, 12, 21, 22, 30], "deep in the V the arms and apex are seen");
}

#[test]
fn bad_detector_config_is_a_typed_error() {
    assert!(Detector::new(DetectorConfig { ray_count: 1, ..DetectorConfig::default() }).is_err());
    let e = Detector::new(DetectorConfig { range_m: -1.0, ..DetectorConfig::default() }).unwrap_err();
    assert!(e.to_string().contains("range_m"));
}
