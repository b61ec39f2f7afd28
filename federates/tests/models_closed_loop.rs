//! A tiny sans-IO closed loop: world + aircraft + autopilot (+ detector and planner)
//! flying a survey leg across a tower, on logical time only.
#![allow(clippy::unwrap_used)]

use std::collections::VecDeque;

use cb3a_federates::models::{
    Aircraft, AircraftEvent, AircraftParams, Autopilot, AutopilotParams, Detector, DetectorConfig, HitTarget,
    Mode, ObstacleConfig, ObstacleShape, PlannerParams, RouteKind, RoutePlanner, RrtParams, Waypoint, World,
    WorldConfig, min_turn_radius,
};
use nalgebra::Point3;

const ALT: f64 = 60.0;

fn world(height: f64) -> World {
    let tower = ObstacleConfig {
        id: 7,
        name: "radio tower".into(),
        shape: ObstacleShape::Cylinder { centre: [0.0, 2000.0], radius: 10.0, height },
    };
    World::new(&WorldConfig { obstacles: vec![tower], ..WorldConfig::default() }, 1).unwrap()
}

struct Outcome {
    crash: Option<HitTarget>,
    kinds: Vec<RouteKind>,
    max_altitude: f64,
    reached: Vec<u32>,
    min_clearance: f64,
}

/// Flies the leg (0,0) -> (0,4000); with `avoid`, the detector feeds the planner
/// every 0.5 s and its temporary waypoints are flown direct before the leg end.
fn run(avoid: bool, tower_height: f64, sensor_range: f64) -> Outcome {
    let world = world(tower_height);
    let params = AircraftParams::default();
    let bank_max = params.bank_max_deg.to_radians();
    let mut ac = Aircraft::new_flying(params, Point3::new(0.0, 0.0, ALT), 0.0, 35.0).unwrap();
    let mut ap = Autopilot::new(AutopilotParams::default()).unwrap();
    let det = Detector::new(DetectorConfig { range_m: sensor_range, ..DetectorConfig::default() }).unwrap();
    let rrt = RrtParams { turn_radius_m: min_turn_radius(35.0, bank_max) * 1.1, ..RrtParams::default() };
    let mut planner = RoutePlanner::new(PlannerParams { rrt, ..PlannerParams::default() }, 11).unwrap();
    let end = Waypoint { id: 1, position: Point3::new(0.0, 4000.0, ALT) };
    ap.engage(Mode::FlyLeg { start: Point3::origin(), end }, ac.state()).unwrap();
    planner.set_destination(end);
    let mut queue: VecDeque<Waypoint> = VecDeque::new();
    let mut out = Outcome {
        crash: None,
        kinds: Vec::new(),
        max_altitude: 0.0,
        reached: Vec::new(),
        min_clearance: f64::MAX,
    };
    let scan_every = (0.5 / ac.dt()).round() as u64;
    for tick in 0..(200.0 / ac.dt()) as u64 {
        let cmd = ap.update(ac.state());
        ac.command(cmd.command);
        if let Some(AircraftEvent::Crashed(hit)) = ac.step(&world) {
            out.crash = Some(hit.target);
            break;
        }
        out.max_altitude = out.max_altitude.max(ac.state().altitude());
        out.min_clearance =
            out.min_clearance.min(world.clearances_from_point(&ac.state().position)[0].distance);
        if let Some(id) = cmd.reached {
            out.reached.push(id);
            if id == end.id {
                break;
            }
            let next = queue.pop_front().unwrap_or(end);
            ap.engage(Mode::FlyDirect { waypoint: next }, ac.state()).unwrap();
            planner.set_destination(next);
        }
        if avoid && tick % scan_every == 0 {
            let s = ac.state().clone();
            for d in det.scan(&world, &s.position, s.heading) {
                planner.observe(&s.position, s.heading, &d);
            }
            if let Some(route) = planner.update(ac.time(), &s.position, s.course(), s.ground_speed()).unwrap()
            {
                out.kinds.push(route.kind);
                queue = route
                    .waypoints
                    .iter()
                    .enumerate()
                    .map(|(k, p)| Waypoint { id: 100 + k as u32, position: *p })
                    .chain(std::iter::once(end))
                    .collect();
                let first = queue.pop_front().unwrap_or(end);
                ap.engage(Mode::FlyDirect { waypoint: first }, &s).unwrap();
                planner.set_destination(first);
            }
        }
    }
    out
}

#[test]
fn without_avoidance_the_leg_ends_in_the_tower_and_the_crash_names_it() {
    let out = run(false, 150.0, 300.0);
    assert_eq!(out.crash, Some(HitTarget::Obstacle { id: 7, name: "radio tower".into() }));
    assert!(out.reached.is_empty());
}

#[test]
fn with_detector_and_planner_in_the_loop_the_tower_is_avoided() {
    let out = run(true, 150.0, 300.0);
    assert_eq!(out.crash, None);
    assert_eq!(out.kinds.first(), Some(&RouteKind::Detour));
    assert!(out.max_altitude < ALT + 5.0, "went around, not over");
    assert_eq!(out.reached.last(), Some(&1), "reached {:?}", out.reached);
    assert!(out.reached.len() > 1, "flew temporary waypoints: {:?}", out.reached);
    assert!(out.min_clearance > 15.0, "passed {:.1} m from the tower", out.min_clearance);
}

/// Climbing 31 m at the planner's 2.5 m/s takes 12.4 s, about 430 m: a 300 m
/// sensor sees the tower too late for that, a 600 m one in time.
#[test]
fn a_low_tower_seen_in_time_is_climbed_over() {
    let late = run(true, 70.0, 300.0);
    assert_eq!(late.kinds.first(), Some(&RouteKind::Detour));
    let out = run(true, 70.0, 600.0);
    assert_eq!(out.crash, None);
    assert_eq!(out.kinds.first(), Some(&RouteKind::ClimbOver));
    assert_eq!(out.reached.last(), Some(&1), "reached {:?}", out.reached);
    assert!(out.max_altitude > 70.0 + 20.0, "climbed to {:.1} m", out.max_altitude);
}
