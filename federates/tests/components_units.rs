//! One component at a time, driven by hand with the messages it would receive.
#![allow(clippy::unwrap_used)]

use std::path::Path;

use cb3a_federates::component::{Component, Outcome, SimTime};
use cb3a_federates::components::{
    self, AutopilotComponent, BuildError, DetectorComponent, GcsComponent, GpsComponent, RecoveryComponent,
};
use cb3a_federates::messages::{Message, MessageKind, interactions, objects, types};
use cb3a_federates::models::{GeoFrame, Geodetic, Mode, OrbitDirection};
use cb3a_federates::scenario::Scenario;

fn chart() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../federations/uavsim/geosurv2.scxml");
    p.to_string_lossy().replace('\\', "/")
}

const PLAN: &str =
    "[[plan]]\nid = 1\nleg = \"route\"\neast = 0.0\nnorth = 2000.0\naltitude = 60.0\nspeed = 30.0\n";

fn scenario_with_chart(chart: &str, body: &str) -> Scenario {
    let text = format!("name = \"unit\"\nseed = 9\n[sbed]\nchart = \"{chart}\"\n{body}\n{PLAN}");
    Scenario::parse(&text, Path::new("unit.toml")).unwrap()
}

fn scenario(body: &str) -> Scenario {
    scenario_with_chart(&chart(), body)
}

/// A state message: flying at `speed` on `heading_deg` at `(east, north, up)`.
fn flying(east: f64, north: f64, up: f64, heading_deg: f64, speed: f64) -> Message {
    Message::AircraftState(objects::AircraftState {
        position: types::LocalPosition { east, north, up },
        heading: heading_deg,
        track: heading_deg,
        airspeed: speed,
        ground_speed: speed,
        phase: types::FlightPhaseEnum::Flying,
        engine_on: true,
        ..Default::default()
    })
}

fn t(s: f64) -> SimTime {
    SimTime::from_secs_f64(s)
}

#[test]
fn build_makes_every_component_in_the_fixed_order_and_names_unknown_ones() {
    let s = scenario("");
    let all = components::build(&s).unwrap();
    let names: Vec<&str> = all.iter().map(|c| c.name()).collect();
    assert_eq!(names, components::NAMES);
    for c in &all {
        assert!(!c.publishes().is_empty(), "{} publishes nothing", c.name());
    }
    assert_eq!(components::build_one(&s, "autopilot").unwrap().name(), "autopilot");
    let err = components::build_one(&s, "xplane").err().unwrap();
    assert!(matches!(err, BuildError::Unknown { .. }));
    assert!(err.to_string().contains("xplane") && err.to_string().contains("aircraft"), "{err}");
}

#[test]
fn a_broken_chart_is_reported_with_file_line_and_column() {
    let path = std::env::temp_dir().join(format!("cb3a-components-bad-{}.scxml", std::process::id()));
    std::fs::write(&path, "<scxml xmlns=\"http://www.w3.org/2005/07/scxml\" version=\"1.0\" initial=\"A\">\n  <state id=\"A\">\n    <transition target=\"Nowhere\"/>\n  </state>\n</scxml>\n").unwrap();
    let s = scenario_with_chart(&path.to_string_lossy().replace('\\', "/"), "");
    let err = components::build_one(&s, "sbed").err().unwrap();
    let _ = std::fs::remove_file(&path);
    let text = err.to_string();
    assert!(matches!(err, BuildError::Chart(_)), "{text}");
    assert!(text.contains(".scxml:3:"), "no file:line in {text}");

    let missing = scenario_with_chart("no/such/chart.scxml", "");
    let text = components::build_one(&missing, "sbed").err().unwrap().to_string();
    assert!(text.contains("no/such/chart.scxml"), "{text}");
}

#[test]
fn bad_model_parameters_name_the_component() {
    let s = scenario("[gps]\nrate_hz = 0.0\n");
    let err = components::build(&s).err().unwrap();
    assert!(err.to_string().starts_with("component gps:"), "{err}");
}

#[test]
fn an_orbit_without_a_centre_circles_the_point_abeam_on_the_turn_side() {
    let mut ap = AutopilotComponent::new(&scenario("")).unwrap();
    let mut out = Vec::new();
    ap.handle(&flying(100.0, 500.0, 60.0, 0.0, 30.0), t(0.0), &mut out);
    let orbit = interactions::FlyOrbit {
        radius: 300.0,
        direction: types::OrbitDirectionEnum::CounterClockwise,
        climb_rate: 3.0,
        target_altitude: 90.0,
        ..Default::default()
    };
    ap.handle(&Message::FlyOrbit(orbit.clone()), t(0.0), &mut out);
    match *ap.autopilot().mode() {
        Mode::FlyOrbit { centre, radius, direction, .. } => {
            assert_eq!(direction, OrbitDirection::CounterClockwise);
            assert!((radius - 300.0).abs() < 1e-9);
            assert!((centre.x - (100.0 - 300.0)).abs() < 1e-6 && (centre.y - 500.0).abs() < 1e-6, "{centre}");
        }
        ref m => panic!("not orbiting: {m:?}"),
    }
    ap.step(t(0.0), &mut out);
    let Some(Message::AutopilotOutput(cmd)) = out.iter().find(|m| m.kind() == MessageKind::AutopilotOutput)
    else {
        panic!("no output in {out:?}")
    };
    assert!(cmd.bank_command < 0.0, "a left orbit banks left: {}", cmd.bank_command);
    assert!(cmd.altitude_command > 90.0 && (cmd.climb_rate_limit - 3.0).abs() < 1e-9, "{cmd:?}");

    // Too tight for the airframe: flown at the turn limit instead of refused.
    ap.handle(&Message::FlyOrbit(interactions::FlyOrbit { radius: 10.0, ..orbit }), t(0.02), &mut out);
    let Mode::FlyOrbit { radius, .. } = *ap.autopilot().mode() else { panic!() };
    assert!(radius >= ap.autopilot().min_turn_radius(), "{radius}");
}

#[test]
fn a_waypoint_passed_during_an_orbit_is_reported_once() {
    let s = scenario("");
    let home = s.home;
    let frame = GeoFrame::new(Geodetic::new(home.latitude, home.longitude, home.altitude)).unwrap();
    let frame_wp = |id: i32, north: f64| {
        let g = frame.to_geodetic(&nalgebra::Point3::new(0.0, north, 60.0));
        let start = frame.to_geodetic(&nalgebra::Point3::new(0.0, 0.0, 60.0));
        types::Waypoint {
            id,
            latitude: g.lat_deg,
            longitude: g.lon_deg,
            altitude: 60.0,
            speed: 30.0,
            start_latitude: start.lat_deg,
            start_longitude: start.lon_deg,
            ..Default::default()
        }
    };
    let mut ap = AutopilotComponent::new(&s).unwrap();
    let mut out = Vec::new();
    ap.handle(&flying(0.0, 0.0, 60.0, 0.0, 30.0), t(0.0), &mut out);
    ap.handle(&Message::FlyLeg(interactions::FlyLeg { target: frame_wp(5, 400.0) }), t(0.0), &mut out);
    let orbit = interactions::FlyOrbit {
        radius: 150.0,
        climb_rate: 3.0,
        target_altitude: 90.0,
        ..Default::default()
    };
    ap.handle(&Message::FlyOrbit(orbit), t(0.0), &mut out);
    ap.step(t(0.0), &mut out);
    assert!(!out.iter().any(|m| m.kind() == MessageKind::WaypointReached));
    // The orbit carries the aircraft over the leg's end.
    ap.handle(&flying(5.0, 390.0, 70.0, 90.0, 30.0), t(1.0), &mut out);
    ap.step(t(1.0), &mut out);
    ap.handle(&flying(12.0, 392.0, 70.0, 95.0, 30.0), t(1.02), &mut out);
    ap.step(t(1.02), &mut out);
    let reached: Vec<_> = out
        .iter()
        .filter_map(|m| match m {
            Message::WaypointReached(w) => Some(w.waypoint_id),
            _ => None,
        })
        .collect();
    assert_eq!(reached, vec![5]);
    assert!(matches!(ap.autopilot().mode(), Mode::FlyOrbit { .. }), "the orbit was broken");
}

#[test]
fn the_recovery_cuts_the_engine_then_releases_the_canopy_after_the_delay() {
    let s = scenario("");
    let mut r = RecoveryComponent::new(&s).unwrap();
    let mut out = Vec::new();
    r.handle(&flying(0.0, 0.0, 60.0, 0.0, 30.0), t(10.0), &mut out);
    r.handle(&Message::EngineCommand(interactions::EngineCommand { on: false }), t(10.0), &mut out);
    r.handle(&Message::ParachuteCommand(interactions::ParachuteCommand { deploy: true }), t(10.0), &mut out);
    r.step(t(10.0), &mut out);
    let actuation = |out: &[Message]| -> Vec<(bool, bool)> {
        out.iter()
            .filter_map(|m| match m {
                Message::RecoveryActuation(a) => Some((a.engine_cut, a.parachute_deployed)),
                _ => None,
            })
            .collect()
    };
    assert_eq!(actuation(&out), vec![(true, false)]);
    let mut later = Vec::new();
    r.step(t(10.5), &mut later);
    assert!(actuation(&later).is_empty());
    r.step(t(11.0), &mut later);
    assert_eq!(actuation(&later), vec![(true, true)]);

    // A parachute command on an armed system is the emergency: both at once.
    let mut r = RecoveryComponent::new(&s).unwrap();
    let mut out = Vec::new();
    r.handle(&Message::ParachuteCommand(interactions::ParachuteCommand { deploy: true }), t(3.0), &mut out);
    assert_eq!(actuation(&out), vec![(true, true)]);
}

fn gcs_with(actions: &str) -> GcsComponent {
    GcsComponent::new(&scenario(actions)).unwrap()
}

fn event(kind: types::MissionEventEnum, detail: &str) -> Message {
    Message::MissionEvent(interactions::MissionEvent { kind, detail: detail.into() })
}

fn status(state: &str) -> Message {
    Message::UavStatus(objects::UavStatus { sequencer_state: state.into(), ..Default::default() })
}

#[test]
fn the_ground_station_sends_its_script_on_time() {
    let mut g = gcs_with(
        "[[gcs]]\nat = 2.0\ncommand = \"return_home\"\n[[gcs]]\nat = 1.0\ncommand = \"launch\"\n[[gcs]]\nat = 3.0\ncommand = \"critical_failure\"\nreason = \"alternator\"\n",
    );
    let mut sent = Vec::new();
    for k in 0..200 {
        let mut out = Vec::new();
        g.step(t(f64::from(k) * 0.02), &mut out);
        sent.extend(out.into_iter().map(|m| (k, m)));
    }
    let kinds: Vec<(i32, MessageKind)> = sent.iter().map(|(k, m)| (*k, m.kind())).collect();
    assert_eq!(
        kinds,
        vec![
            (50, MessageKind::Launch),
            (100, MessageKind::OperatorOverride),
            (150, MessageKind::CriticalFailure)
        ]
    );
    let Message::CriticalFailure(f) = &sent[2].1 else { panic!() };
    assert_eq!(f.reason, "alternator");
}

#[test]
fn the_ground_station_judges_the_outcome() {
    let mut out = Vec::new();
    // Normal recovery: landed, then shutdown.
    let mut g = gcs_with("");
    g.handle(&status("Release"), t(100.0), &mut out);
    g.handle(&event(types::MissionEventEnum::Landed, "landed"), t(110.0), &mut out);
    assert_eq!(g.outcome(), None, "not complete before the shutdown");
    g.handle(&event(types::MissionEventEnum::Shutdown, ""), t(110.02), &mut out);
    assert_eq!(g.outcome(), Some(Outcome::Completed { at: t(110.02) }));

    // Emergency recovery ends as aborted, with the reason.
    let mut g = gcs_with("[[gcs]]\nat = 5.0\ncommand = \"abort\"\n");
    g.step(t(5.0), &mut out);
    g.handle(&status("EmergencyRecovery"), t(5.1), &mut out);
    g.handle(&event(types::MissionEventEnum::Landed, "landed"), t(20.0), &mut out);
    g.handle(&event(types::MissionEventEnum::Shutdown, ""), t(20.02), &mut out);
    match g.outcome() {
        Some(Outcome::Aborted { detail, .. }) => assert!(detail.contains("abort"), "{detail}"),
        other => panic!("{other:?}"),
    }

    // A crash report is final.
    let mut g = gcs_with("");
    g.handle(&status("FlySurvey"), t(50.0), &mut out);
    g.handle(&event(types::MissionEventEnum::Crashed, "hit mast (id 2) at 1.0,2.0,3.0"), t(51.0), &mut out);
    g.handle(&event(types::MissionEventEnum::Landed, ""), t(52.0), &mut out);
    assert_eq!(
        g.outcome(),
        Some(Outcome::Crashed { at: t(51.0), detail: "hit mast (id 2) at 1.0,2.0,3.0".into() })
    );
}

#[test]
fn the_detector_reports_what_is_ahead_only_while_switched_on() {
    let s = scenario(
        "[[world.obstacles]]\nid = 4\nname = \"silo\"\nkind = \"cylinder\"\ncentre = [0.0, 200.0]\nradius = 10.0\nheight = 50.0\n",
    );
    let mut d = DetectorComponent::new(&s).unwrap();
    let detections = |d: &mut DetectorComponent, from: f64, to: f64| {
        let mut out = Vec::new();
        let mut k = from;
        while k < to - 1e-9 {
            d.step(t(k), &mut out);
            k += 0.02;
        }
        out
    };
    let mut out = Vec::new();
    d.handle(&flying(0.0, 0.0, 30.0, 0.0, 30.0), t(0.0), &mut out);
    let seen = detections(&mut d, 0.0, 1.0);
    assert_eq!(seen.len(), 5, "5 Hz scans: {seen:?}");
    let Message::ObstacleDetected(o) = &seen[0] else { panic!() };
    assert!(
        (o.distance - 190.0).abs() < 1.0 && o.direction.abs() < 1.0 && (o.height - 50.0).abs() < 1e-9,
        "{o:?}"
    );

    // Heading away: the silo is behind and unseen.
    d.handle(&flying(0.0, 0.0, 30.0, 180.0, 30.0), t(1.0), &mut out);
    assert!(detections(&mut d, 1.0, 2.0).is_empty());

    let off = interactions::SensorCommand { sensor: types::SensorEnum::ObstacleSensors, on: false };
    d.handle(&flying(0.0, 0.0, 30.0, 0.0, 30.0), t(2.0), &mut out);
    d.handle(&Message::SensorCommand(off), t(2.0), &mut out);
    assert!(!d.is_on());
    assert!(detections(&mut d, 2.0, 3.0).is_empty());
}

#[test]
fn the_gps_publishes_at_its_rate_with_seeded_noise() {
    let run = |seed_body: &str| {
        let mut g = GpsComponent::new(&scenario(seed_body)).unwrap();
        let mut out = Vec::new();
        g.handle(&flying(10.0, 20.0, 60.0, 45.0, 30.0), t(0.0), &mut out);
        for k in 0..100 {
            g.step(t(f64::from(k) * 0.02), &mut out);
        }
        out
    };
    let noisy = "[gps]\nrate_hz = 5.0\n[gps.noise]\nhorizontal_m = 3.0\n";
    let a = run(noisy);
    assert_eq!(a.len(), 10, "5 Hz over 2 s");
    assert_eq!(a, run(noisy), "same seed, same fixes");
    let exact = run("[gps]\nrate_hz = 5.0\n");
    assert_ne!(a, exact);
    let Message::Gps(fix) = &exact[0] else { panic!() };
    assert!((fix.heading - 45.0).abs() < 1e-9 && (fix.ground_speed - 30.0).abs() < 1e-9);
}
