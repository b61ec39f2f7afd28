//! Aircraft and autopilot behaviour in closed loop, on logical time.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    Aircraft, AircraftCommand, AircraftEvent, AircraftParams, Autopilot, AutopilotError, AutopilotParams,
    Mode, OrbitDirection, Phase, Vertical, Waypoint, WindConfig, World, WorldConfig, min_turn_radius,
};
use nalgebra::{Matrix3, Point3, Vector3};

fn empty_world() -> World {
    World::new(&WorldConfig::default(), 1).unwrap()
}

/// Least-squares circle through points (Kasa fit): returns (centre, radius).
fn fit_circle(pts: &[Point3<f64>]) -> ((f64, f64), f64) {
    let (mut m, mut v) = (Matrix3::zeros(), Vector3::zeros());
    for p in pts {
        let row = Vector3::new(p.x, p.y, 1.0);
        m += row * row.transpose();
        v += row * -(p.x * p.x + p.y * p.y);
    }
    let s = m.lu().solve(&v).unwrap();
    let (cx, cy) = (-s.x / 2.0, -s.y / 2.0);
    ((cx, cy), (cx * cx + cy * cy - s.z).sqrt())
}

/// Flies aircraft + autopilot for `seconds`, calling `each` with the aircraft after every step.
fn fly(
    ac: &mut Aircraft,
    ap: &mut Autopilot,
    world: &World,
    seconds: f64,
    mut each: impl FnMut(&Aircraft, Option<u32>),
) {
    let steps = (seconds / ac.dt()).round() as usize;
    for _ in 0..steps {
        let out = ap.update(ac.state());
        ac.command(out.command);
        let ev = ac.step(world);
        assert!(!matches!(ev, Some(AircraftEvent::Crashed(_))), "crashed: {ev:?}");
        each(ac, out.reached);
    }
}

#[test]
fn steady_max_bank_turn_flies_the_minimum_turn_radius_within_2_percent() {
    let world = empty_world();
    let params = AircraftParams::default();
    let bank_max = params.bank_max_deg.to_radians();
    let v = 35.0;
    let mut ac = Aircraft::new_flying(params, Point3::new(0.0, 0.0, 300.0), 0.0, v).unwrap();
    ac.command(AircraftCommand { bank: 1.0, airspeed: v, vertical: Vertical::Altitude(300.0) });
    for _ in 0..(20.0 / ac.dt()) as usize {
        ac.step(&world);
    }
    let expected = min_turn_radius(v, bank_max);
    let revolution = std::f64::consts::TAU * expected / v;
    let mut pts = Vec::new();
    for _ in 0..(revolution / ac.dt()) as usize {
        ac.step(&world);
        pts.push(ac.state().position);
    }
    let (_, r) = fit_circle(&pts);
    assert!((r - expected).abs() / expected < 0.02, "radius {r:.2} vs {expected:.2}");
}

#[test]
fn fly_leg_converges_from_500_m_offset_without_looping() {
    let world = empty_world();
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(500.0, 0.0, 200.0), 0.0, 35.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    let end = Waypoint { id: 7, position: Point3::new(0.0, 20_000.0, 200.0) };
    ap.engage(Mode::FlyLeg { start: Point3::origin(), end }, ac.state()).unwrap();
    let mut last_cross = f64::MAX;
    let mut min_north_speed = f64::MAX;
    let mut t = 0.0;
    fly(&mut ac, &mut ap, &world, 240.0, |a, _| {
        t += a.dt();
        min_north_speed = min_north_speed.min(a.state().ground_velocity.y);
        if t > 180.0 {
            assert!(
                a.state().position.x.abs() < 3.0,
                "cross-track {:.2} m at t={t:.1}",
                a.state().position.x
            );
        }
        last_cross = a.state().position.x;
    });
    // Never turned back against the track direction: no loop.
    assert!(min_north_speed > 0.0, "flew south at {min_north_speed}");
    assert!(last_cross.abs() < 3.0);
}

#[test]
fn orbit_radius_is_held_within_5_percent() {
    let world = empty_world();
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, -600.0, 200.0), 0.0, 35.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    let radius = ap.min_turn_radius() * 1.2;
    let mode = Mode::FlyOrbit {
        centre: Point3::origin(),
        radius,
        direction: OrbitDirection::CounterClockwise,
        vertical: Vertical::ClimbRate(2.0),
    };
    ap.engage(mode, ac.state()).unwrap();
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    fly(&mut ac, &mut ap, &world, 200.0, |a, _| {
        t += a.dt();
        if t > 80.0 {
            let d = a.state().position.xy().coords.norm();
            worst = worst.max((d - radius).abs() / radius);
        }
    });
    assert!(worst < 0.05, "radius error {:.1} %", worst * 100.0);
    // It climbed while circling: 200 s at 2 m/s.
    assert!((ac.state().altitude() - 600.0).abs() < 5.0, "altitude {}", ac.state().altitude());
}

#[test]
fn orbit_radius_is_held_within_5_percent_in_a_crosswind() {
    let cfg = WorldConfig {
        wind: WindConfig { speed: 5.0, from_deg: 300.0, gust: None },
        ..WorldConfig::default()
    };
    let world = World::new(&cfg, 1).unwrap();
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, -700.0, 200.0), 0.0, 35.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    // Downwind the ground speed is 40 m/s: leave room above R_min for it.
    let radius = ap.min_turn_radius() * 1.5;
    let mode = Mode::FlyOrbit {
        centre: Point3::origin(),
        radius,
        direction: OrbitDirection::Clockwise,
        vertical: Vertical::Altitude(200.0),
    };
    ap.engage(mode, ac.state()).unwrap();
    let mut t = 0.0;
    let mut worst: f64 = 0.0;
    fly(&mut ac, &mut ap, &world, 300.0, |a, _| {
        t += a.dt();
        if t > 100.0 {
            let d = a.state().position.xy().coords.norm();
            worst = worst.max((d - radius).abs() / radius);
        }
    });
    assert!(worst < 0.05, "radius error {:.1} % in wind", worst * 100.0);
}

#[test]
fn orbit_tighter_than_turn_radius_is_refused() {
    let ac = Aircraft::new_flying(AircraftParams::default(), Point3::origin(), 0.0, 35.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    let mode = Mode::FlyOrbit {
        centre: Point3::origin(),
        radius: 50.0,
        direction: OrbitDirection::Clockwise,
        vertical: Vertical::ClimbRate(0.0),
    };
    assert!(matches!(ap.engage(mode, ac.state()), Err(AutopilotError::OrbitTooTight { .. })));
}

#[test]
fn fly_direct_reaches_a_waypoint_behind_and_reports_it_once() {
    let world = empty_world();
    let mut ac =
        Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, 0.0, 100.0), 0.0, 35.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    let wp = Waypoint { id: 42, position: Point3::new(-1500.0, -2000.0, 150.0) };
    ap.engage(Mode::FlyDirect { waypoint: wp }, ac.state()).unwrap();
    let mut reports = Vec::new();
    let mut closest = f64::MAX;
    fly(&mut ac, &mut ap, &world, 150.0, |a, r| {
        closest = closest.min((a.state().position.xy() - wp.position.xy()).norm());
        reports.extend(r);
    });
    assert_eq!(reports, vec![42]);
    assert!(closest < 30.0, "closest approach {closest}");
    assert!((ac.state().altitude() - 150.0).abs() < 1.0);
}

#[test]
fn catapult_launch_then_wings_level_climb() {
    let world = empty_world();
    let params = AircraftParams::default();
    let mut ac = Aircraft::new(params.clone(), Point3::new(0.0, 0.0, 3.0), 1.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    ap.engage(Mode::WingsLevel { heading: None, vertical: Vertical::Altitude(120.0) }, ac.state()).unwrap();
    // Nothing moves before the launch command.
    ac.step(&world);
    assert_eq!(ac.state().position, Point3::new(0.0, 0.0, 3.0));
    ac.launch();
    let mut launched_at = None;
    for i in 0..(60.0 / ac.dt()) as usize {
        let out = ap.update(ac.state());
        ac.command(out.command);
        if let Some(AircraftEvent::LaunchComplete) = ac.step(&world) {
            launched_at = Some(i);
            let off_rail = ac.state().position.xy().coords.norm();
            assert!((off_rail - params.rail_length).abs() < 1.0, "left the rail after {off_rail} m");
            assert!((ac.state().airspeed - params.launch_speed).abs() < 1e-9);
        }
    }
    assert!(launched_at.is_some());
    assert_eq!(ac.state().phase, Phase::Flying);
    assert!((ac.state().altitude() - 120.0).abs() < 1.0);
    assert!((ac.state().heading - 1.0).abs() < 1e-3, "heading held: {}", ac.state().heading);
}

#[test]
fn parachute_descends_at_canopy_rate_drifting_with_the_wind_and_lands() {
    let cfg = WorldConfig {
        wind: WindConfig { speed: 6.0, from_deg: 270.0, gust: None },
        ..WorldConfig::default()
    };
    let world = World::new(&cfg, 1).unwrap();
    let params = AircraftParams::default();
    let mut ac = Aircraft::new_flying(params.clone(), Point3::new(0.0, 0.0, 100.0), 0.0, 35.0).unwrap();
    ac.deploy_parachute();
    assert!(!ac.state().engine_on);
    let mut landed = false;
    for _ in 0..(60.0 / ac.dt()) as usize {
        let before = ac.state().clone();
        match ac.step(&world) {
            Some(AircraftEvent::Landed) => {
                landed = true;
                break;
            }
            Some(other) => panic!("unexpected {other:?}"),
            None => {}
        }
        if before.altitude() < 40.0 {
            let v = ac.state().ground_velocity;
            assert!((v.z + params.chute_descent_rate).abs() < 0.05, "descent {}", v.z);
            assert!((v.x - 6.0).abs() < 0.05 && v.y.abs() < 0.05, "drift {v}");
        }
    }
    assert!(landed);
    assert_eq!(ac.state().phase, Phase::Landed);
}

#[test]
fn fuel_burns_and_the_engine_stops_when_empty() {
    let world = empty_world();
    let params = AircraftParams { fuel_capacity: 0.1, fuel_burn: 0.01, ..AircraftParams::default() };
    let mut ac = Aircraft::new_flying(params, Point3::new(0.0, 0.0, 500.0), 0.0, 35.0).unwrap();
    let mut events = Vec::new();
    for _ in 0..(12.0 / ac.dt()) as usize {
        events.extend(ac.step(&world));
    }
    assert_eq!(events, vec![AircraftEvent::FuelExhausted]);
    assert!(!ac.state().engine_on);
    assert!(ac.state().ground_velocity.z < -2.9, "glides down");
}

#[test]
fn same_inputs_give_bit_identical_trajectories_in_gusts() {
    let cfg = WorldConfig {
        wind: WindConfig { speed: 4.0, from_deg: 30.0, gust: Some(Default::default()) },
        ..WorldConfig::default()
    };
    let run = |seed| {
        let world = World::new(&cfg, seed).unwrap();
        let mut ac =
            Aircraft::new_flying(AircraftParams::default(), Point3::new(0.0, 0.0, 100.0), 0.0, 35.0).unwrap();
        let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
        let end = Waypoint { id: 1, position: Point3::new(3000.0, 3000.0, 100.0) };
        ap.engage(Mode::FlyLeg { start: Point3::new(0.0, 100.0, 0.0), end }, ac.state()).unwrap();
        fly(&mut ac, &mut ap, &world, 60.0, |_, _| {});
        ac.state().position
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}
