//! Waypoint acceptance includes altitude: passing under (or over) a waypoint is not
//! reaching it; the autopilot comes back round until it is at the waypoint's height, and
//! the aircraft never climbs past its ceiling.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    Aircraft, AircraftParams, Autopilot, AutopilotParams, Mode, Waypoint, World, WorldConfig,
};
use nalgebra::Point3;

/// Flies `mode` for `seconds`; returns (time reached, altitude then, highest altitude,
/// farthest from home before reaching it: after that the autopilot flies on by design).
fn fly(
    mode: impl Fn(&Waypoint) -> Mode,
    target: Waypoint,
    params: AircraftParams,
    seconds: f64,
) -> (Option<f64>, f64, f64, f64) {
    let world = World::new(&WorldConfig::default(), 1).unwrap();
    let mut ac = Aircraft::new_flying(params, Point3::new(0.0, 0.0, 100.0), 0.0, 30.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    ap.engage(mode(&target), ac.state()).unwrap();
    let (mut reached, mut at, mut top, mut far) = (None, 0.0, 0.0f64, 0.0f64);
    for tick in 0..(seconds / ac.dt()) as u64 {
        let out = ap.update(ac.state());
        ac.command(out.command);
        ac.step(&world);
        let p = ac.state().position;
        top = top.max(p.z);
        if reached.is_none() {
            far = far.max(p.xy().coords.norm());
        }
        if out.reached == Some(target.id) && reached.is_none() {
            reached = Some(tick as f64 * ac.dt());
            at = p.z;
        }
    }
    (reached, at, top, far)
}

#[test]
fn a_high_waypoint_is_not_reached_by_passing_under_it() {
    // 500 m north, 400 m up: at 4 m/s the climb takes 100 s, the distance 17 s.
    let target = Waypoint { id: 1, position: Point3::new(0.0, 500.0, 500.0) };
    let (reached, at, _, far) =
        fly(|w| Mode::FlyDirect { waypoint: *w }, target, AircraftParams::default(), 300.0);
    let t = reached.expect("reached once at its height");
    assert!(t > 90.0, "reached after the climb, not when passing under at {t} s");
    assert!((at - 500.0).abs() <= AutopilotParams::default().acceptance_height, "{at}");
    assert!(far < 1500.0, "it circled back instead of flying on: {far} m");
}

#[test]
fn a_leg_end_is_not_reached_below_its_altitude_and_the_aircraft_comes_back_to_it() {
    let end = Waypoint { id: 2, position: Point3::new(0.0, 600.0, 400.0) };
    let start = Point3::new(0.0, 0.0, 400.0);
    let (reached, at, _, far) =
        fly(|w| Mode::FlyLeg { start, end: *w }, end, AircraftParams::default(), 300.0);
    assert!(reached.is_some_and(|t| t > 60.0), "{reached:?}");
    assert!((at - 400.0).abs() <= 20.0, "{at}");
    assert!(far < 1500.0, "{far}");
}

#[test]
fn the_aircraft_never_climbs_past_its_ceiling_and_never_reaches_a_waypoint_above_it() {
    let params = AircraftParams { ceiling: 300.0, ..AircraftParams::default() };
    let target = Waypoint { id: 3, position: Point3::new(0.0, 500.0, 6000.0) };
    let (reached, _, top, far) = fly(|w| Mode::FlyDirect { waypoint: *w }, target, params, 300.0);
    assert_eq!(reached, None, "a 6,000 m waypoint is not reached at 300 m");
    assert!(top <= 300.0 + 1e-6, "{top}");
    assert!(far < 1500.0, "it stays round the waypoint: {far}");
}
