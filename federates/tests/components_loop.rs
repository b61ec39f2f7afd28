//! Closed-loop runs of all the components on a tiny in-test message bus: everything sent in
//! a step is delivered to its subscribers at the start of the next, in component order
//! (the runner's contract, without any middleware).
#![allow(clippy::unwrap_used)]

use std::path::Path;

use cb3a_federates::component::{Component, LogLine, Outcome, SimTime};
use cb3a_federates::components::{self, AircraftComponent, SbedComponent};
use cb3a_federates::messages::{Message, MessageKind};
use cb3a_federates::scenario::Scenario;

struct Bus {
    components: Vec<Box<dyn Component>>,
    subscriptions: Vec<Vec<MessageKind>>,
    pending: Vec<Message>,
    /// Every message ever sent, with the time it was sent.
    sent: Vec<(SimTime, Message)>,
    log: Vec<LogLine>,
    now: SimTime,
    dt: SimTime,
}

impl Bus {
    fn new(scenario: &Scenario) -> Bus {
        let components = components::build(scenario).unwrap();
        let subscriptions = components.iter().map(|c| c.subscribes()).collect();
        Bus {
            components,
            subscriptions,
            pending: Vec::new(),
            sent: Vec::new(),
            log: Vec::new(),
            now: SimTime::ZERO,
            dt: SimTime::from_secs_f64(scenario.run.step),
        }
    }

    fn step(&mut self) {
        let delivered = std::mem::take(&mut self.pending);
        let mut next = Vec::new();
        for (c, subs) in self.components.iter_mut().zip(&self.subscriptions) {
            let start = next.len();
            for m in delivered.iter().filter(|m| subs.contains(&m.kind())) {
                c.handle(m, self.now, &mut next);
            }
            c.step(self.now, &mut next);
            for m in &next[start..] {
                assert!(c.publishes().contains(&m.kind()), "{} sent undeclared {:?}", c.name(), m.kind());
            }
            let lines = c.drain_log();
            if std::env::var_os("CB3A_TEST_LOG").is_some() {
                for l in &lines {
                    eprintln!("{} {}: {}", l.time, l.source, l.text);
                }
            }
            self.log.extend(lines);
        }
        self.sent.extend(next.iter().map(|m| (self.now, m.clone())));
        self.pending = next;
        self.now = SimTime(self.now.0 + self.dt.0);
    }

    /// Steps until `done` or the outcome is known or `max_s` passes.
    fn run_until(&mut self, max_s: f64, mut done: impl FnMut(&Bus) -> bool) {
        while self.now.as_secs_f64() < max_s && !done(self) && self.outcome().is_none() {
            self.step();
        }
    }

    fn outcome(&self) -> Option<Outcome> {
        self.components.iter().find_map(|c| c.outcome())
    }

    fn get<T: 'static>(&self, name: &str) -> &T {
        let c = self.components.iter().find(|c| c.name() == name).unwrap();
        c.as_any().downcast_ref::<T>().unwrap()
    }

    fn sbed(&self) -> &SbedComponent {
        self.get("sbed")
    }

    fn aircraft(&self) -> &AircraftComponent {
        self.get("aircraft")
    }

    /// Targets of the sequencer's transitions, in order, consecutive repeats removed.
    fn states_entered(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        for r in self.sbed().state_log() {
            for s in &r.entered {
                if v.last() != Some(s) {
                    v.push(s.clone());
                }
            }
        }
        v
    }

    fn reached(&self) -> Vec<i32> {
        self.sent
            .iter()
            .filter_map(|(_, m)| match m {
                Message::WaypointReached(w) => Some(w.waypoint_id),
                _ => None,
            })
            .collect()
    }
}

fn chart() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../federations/uavsim/geosurv2.scxml");
    p.to_string_lossy().replace('\\', "/")
}

fn scenario(body: &str) -> Scenario {
    scenario_with("", body)
}

/// A scenario with extra `[sbed]` keys (the section also names the chart).
fn scenario_with(sbed: &str, body: &str) -> Scenario {
    let text = format!("name = \"test\"\nseed = 3\n[sbed]\nchart = \"{}\"\n{sbed}\n{body}", chart());
    Scenario::parse(&text, Path::new("inline.toml")).unwrap()
}

/// Index of the first occurrence of each name, in order, or a panic naming the missing one.
fn in_order(states: &[String], names: &[&str]) {
    let mut from = 0;
    for n in names {
        match states[from..].iter().position(|s| s == n) {
            Some(i) => from += i + 1,
            None => panic!("{n} not entered after position {from} in {states:?}"),
        }
    }
}

const LAUNCH: &str = "[[gcs]]\nat = 1.0\ncommand = \"launch\"\n";

#[test]
fn launch_climb_regular_operations_and_the_first_waypoint() {
    let s = scenario(&format!(
        "{LAUNCH}
[[plan]]
id = 1
leg = \"route\"
east = 300.0
north = 1500.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"recovery\"
east = 0.0
north = 0.0
altitude = 60.0
speed = 30.0
"
    ));
    let mut bus = Bus::new(&s);
    bus.run_until(150.0, |b| b.sbed().plan().current_id() != Some(1));
    assert_eq!(bus.reached(), vec![1], "log: {:#?}", bus.log);
    in_order(&bus.states_entered(), &["SelfTest", "Ready", "Launch", "RegularOperations", "FlyRoute"]);
    // It climbed to the operational altitude before Regular Operations and passed the waypoint.
    let end = bus.aircraft().trajectory().last().unwrap().clone();
    assert!(end.up > 55.0, "altitude {}", end.up);
    assert!((end.east - 300.0).hypot(end.north - 1500.0) < 60.0, "at {},{}", end.east, end.north);
    assert_eq!(bus.sbed().plan().current_id(), Some(2));
    assert!(bus.outcome().is_none());
}

fn tower(id: u32, name: &str, east: f64, north: f64, height: f64) -> String {
    format!(
        "[[world.obstacles]]\nid = {id}\nname = \"{name}\"\nkind = \"cylinder\"\ncentre = [{east}, {north}]\nradius = 8.0\nheight = {height}\n"
    )
}

#[test]
fn an_obstacle_inside_the_oaz_makes_sbed_orbit_climb_over_and_resume() {
    // The planner is made too late (thesis scenario 2, group 3), so only the orbit can help.
    let s = scenario(&format!(
        "{LAUNCH}
[planner]
planning_delay_s = 500.0
{}
[[plan]]
id = 1
leg = \"route\"
east = 0.0
north = 2500.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"recovery\"
east = 0.0
north = 0.0
altitude = 60.0
speed = 30.0
",
        tower(7, "radio mast", 0.0, 1200.0, 80.0)
    ));
    let mut bus = Bus::new(&s);
    bus.run_until(300.0, |b| b.reached().contains(&1));
    assert_eq!(bus.outcome(), None, "log: {:#?}", bus.log);
    assert!(bus.reached().contains(&1), "never reached the waypoint; states {:?}", bus.states_entered());
    in_order(&bus.states_entered(), &["Launch", "FlyRoute", "Orbit", "FlyRoute"]);
    let ac = bus.aircraft();
    let clearance = ac.min_clearance()[&7];
    assert!(clearance > 10.0, "came within {clearance} m of the mast");
    // It flew over the mast's top, not around it at its original altitude.
    let near: Vec<_> =
        ac.trajectory().iter().filter(|p| (p.north - 1200.0).abs() < 20.0 && p.east.abs() < 40.0).collect();
    assert!(!near.is_empty(), "did not pass over the mast");
    assert!(near.iter().all(|p| p.up > 80.0), "passed the mast below its top");
    // The orbit was flown: a flyOrbit command went to the autopilot.
    assert!(bus.sent.iter().any(|(_, m)| m.kind() == MessageKind::FlyOrbit));
}

fn inverted_v(orbit: bool) -> Scenario {
    // Tips 120 m apart at 1100 m north, the arms closing to the apex at 1400 m.
    let mut obstacles = String::new();
    let mut id = 1;
    for k in 0..4 {
        let f = f64::from(k) / 3.0;
        let north = 1100.0 + 300.0 * f;
        let half = 60.0 * (1.0 - f);
        if k == 3 {
            obstacles += &tower(id, "apex tower", 0.0, north, 90.0);
        } else {
            obstacles += &tower(id, &format!("left tower {k}"), -half, north, 90.0);
            id += 1;
            obstacles += &tower(id, &format!("right tower {k}"), half, north, 90.0);
        }
        id += 1;
    }
    scenario_with(
        &format!("orbit_enabled = {orbit}"),
        &format!(
            "{LAUNCH}
[planner]
planning_delay_s = 500.0
{obstacles}
[[plan]]
id = 1
leg = \"route\"
east = 0.0
north = 2500.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"recovery\"
east = 0.0
north = 0.0
altitude = 60.0
speed = 30.0
"
        ),
    )
}

#[test]
fn the_inverted_v_without_the_orbit_ends_in_a_crash_into_a_named_tower() {
    let mut bus = Bus::new(&inverted_v(false));
    bus.run_until(200.0, |_| false);
    match bus.outcome() {
        Some(Outcome::Crashed { detail, .. }) => {
            assert!(detail.starts_with("hit ") && detail.contains("tower (id "), "{detail}");
        }
        other => panic!("expected a crash, got {other:?}; states {:?}", bus.states_entered()),
    }
    assert!(!bus.states_entered().iter().any(|s| s == "Orbit"));
}

#[test]
fn the_inverted_v_with_the_orbit_is_flown_over() {
    let mut bus = Bus::new(&inverted_v(true));
    bus.run_until(300.0, |b| b.reached().contains(&1));
    assert_eq!(bus.outcome(), None, "log: {:#?}", bus.log);
    assert!(bus.reached().contains(&1));
    in_order(&bus.states_entered(), &["FlyRoute", "Orbit", "FlyRoute"]);
    assert!(
        bus.aircraft().min_clearance().values().all(|d| *d > 5.0),
        "{:?}",
        bus.aircraft().min_clearance()
    );
}

fn small_mission(wind: &str) -> Bus {
    let s = scenario(&format!(
        "{LAUNCH}
{wind}
[[plan]]
id = 1
leg = \"route\"
east = 0.0
north = 900.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"survey\"
east = 0.0
north = 1800.0
altitude = 60.0
speed = 30.0
start = [0.0, 900.0]
[[plan]]
id = 3
leg = \"home\"
east = 400.0
north = 900.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 4
leg = \"recovery\"
east = 400.0
north = 200.0
altitude = 60.0
speed = 30.0
"
    ));
    let mut bus = Bus::new(&s);
    bus.run_until(600.0, |_| false);
    bus
}

/// Where the aircraft came to rest, as distance from the landing zone of [`small_mission`].
fn miss_distance(bus: &Bus) -> f64 {
    let end = bus.aircraft().trajectory().last().unwrap().clone();
    assert_eq!(end.phase, cb3a_federates::messages::types::FlightPhaseEnum::Landed);
    (end.east - 400.0).hypot(end.north - 200.0)
}

#[test]
fn a_small_mission_runs_to_completion() {
    let bus = small_mission("");
    match bus.outcome() {
        Some(Outcome::Completed { .. }) => {}
        other => panic!("expected completion, got {other:?}; states {:?}", bus.states_entered()),
    }
    in_order(
        &bus.states_entered(),
        &[
            "Launch",
            "FlyRoute",
            "FlySurvey",
            "FlyRoute",
            "WindEstimationPass",
            "ReleasePass",
            "Release",
            "SystemShutdown",
        ],
    );
    assert_eq!(&bus.reached()[..4], &[1, 2, 3, 4]);
    // Landed under the canopy on the landing zone.
    assert!(miss_distance(&bus) < 10.0, "landed {} m from the zone", miss_distance(&bus));
    // Every targeted transition went to the mission log as text and JSON.
    let lines: Vec<_> = bus.log.iter().filter(|l| l.source == "sbed" && l.json.is_some()).collect();
    assert!(lines.iter().any(|l| l.text.contains("-> SystemShutdown")), "{lines:#?}");
}

#[test]
fn the_planner_climbs_over_a_low_mast_before_sbed_needs_to_orbit() {
    // A long-range detector lets the planner answer first (thesis scenario 2, groups 1 and 2).
    let s = scenario(&format!(
        "{LAUNCH}
[detector]
range_m = 800.0
{}
[[plan]]
id = 1
leg = \"route\"
east = 0.0
north = 3000.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"recovery\"
east = 0.0
north = 0.0
altitude = 60.0
speed = 30.0
",
        tower(3, "low mast", 0.0, 1800.0, 75.0)
    ));
    let mut bus = Bus::new(&s);
    bus.run_until(300.0, |b| b.reached().contains(&1));
    assert_eq!(bus.outcome(), None, "log: {:#?}", bus.log);
    let routes: Vec<_> = bus.sent.iter().filter(|(_, m)| m.kind() == MessageKind::UpdateRoute).collect();
    assert!(!routes.is_empty(), "the planner never answered");
    let accepted = bus.sbed().state_log().iter().any(|r| r.event.as_deref() == Some("updateRoute"));
    assert!(accepted, "SBED did not take the planner's route");
    assert!(bus.sbed().plan().waypoints().iter().any(|w| w.temporary));
    assert!(!bus.states_entered().iter().any(|s| s == "Orbit"), "{:?}", bus.states_entered());
    assert!(bus.reached().contains(&1));
    assert!(bus.aircraft().min_clearance()[&3] > 10.0);
}

#[test]
fn the_same_scenario_and_seed_give_the_same_messages_to_the_last_bit() {
    let run = || {
        let s = scenario(&format!(
            "{LAUNCH}
[gps.noise]
horizontal_m = 2.0
[world.wind]
speed = 4.0
from_deg = 250.0
gust = {{ intensity = 1.5, min_period = 2.0, max_period = 9.0, components = 3 }}
[[plan]]
id = 1
leg = \"route\"
east = 500.0
north = 900.0
altitude = 60.0
speed = 30.0
"
        ));
        let mut bus = Bus::new(&s);
        bus.run_until(40.0, |_| false);
        bus.sent
    };
    let (a, b) = (run(), run());
    assert!(a.len() > 1000);
    assert!(a.iter().any(|(_, m)| m.kind() == MessageKind::Gps));
    assert!(a == b, "two runs of one scenario differ");
}

#[test]
fn the_release_point_allows_for_the_wind_measured_on_the_first_pass() {
    // 6 m/s from the west: a release over the zone itself would drift ~100 m east.
    let bus = small_mission("[world.wind]\nspeed = 6.0\nfrom_deg = 270.0\n");
    assert!(matches!(bus.outcome(), Some(Outcome::Completed { .. })), "{:?}", bus.outcome());
    assert!(miss_distance(&bus) < 30.0, "landed {} m from the zone", miss_distance(&bus));
}

#[test]
fn a_waypoint_reached_during_the_orbit_advances_the_plan_without_breaking_the_orbit() {
    // Thesis scenario 5: the mast stands just past the end of a leg, so the orbit begins
    // before the leg's end waypoint and carries the aircraft over it.
    let s = scenario(&format!(
        "{LAUNCH}
[planner]
planning_delay_s = 500.0
{}
[[plan]]
id = 1
leg = \"route\"
east = 0.0
north = 1400.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"route\"
east = 0.0
north = 3000.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 3
leg = \"recovery\"
east = 0.0
north = 0.0
altitude = 60.0
speed = 30.0
",
        tower(5, "end-of-leg mast", 0.0, 1650.0, 85.0)
    ));
    let mut bus = Bus::new(&s);
    bus.run_until(300.0, |b| b.reached().contains(&2));
    assert_eq!(bus.outcome(), None, "log: {:#?}", bus.log);
    let log = bus.sbed().state_log();
    let in_orbit = log
        .iter()
        .position(|r| r.event.as_deref() == Some("waypointReached") && r.source == "Orbit")
        .unwrap_or_else(|| panic!("waypoint 1 not reached during the orbit: {:?}", bus.states_entered()));
    assert!(log[in_orbit].targets.is_empty() && log[in_orbit].exited.is_empty(), "the orbit was left");
    // The orbit ended by its own rule, through the junction to the next waypoint.
    let exit = log[in_orbit..].iter().find(|r| r.exited.iter().any(|s| s == "Orbit")).unwrap();
    assert_eq!(exit.event, None);
    assert_eq!(exit.targets, vec!["Dispatch".to_string()]);
    assert_eq!(bus.reached(), vec![1, 2]);
    assert!(bus.aircraft().min_clearance()[&5] > 10.0);
}

fn four_leg_plan() -> &'static str {
    "[[plan]]
id = 1
leg = \"route\"
east = 0.0
north = 900.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 2
leg = \"survey\"
east = 0.0
north = 3000.0
altitude = 60.0
speed = 30.0
start = [0.0, 900.0]
[[plan]]
id = 3
leg = \"home\"
east = 400.0
north = 900.0
altitude = 60.0
speed = 30.0
[[plan]]
id = 4
leg = \"recovery\"
east = 400.0
north = 200.0
altitude = 60.0
speed = 30.0
"
}

#[test]
fn return_home_from_the_ground_station_skips_the_rest_of_the_survey() {
    let s = scenario(&format!("{LAUNCH}[[gcs]]\nat = 40.0\ncommand = \"return_home\"\n{}", four_leg_plan()));
    let mut bus = Bus::new(&s);
    bus.run_until(600.0, |_| false);
    assert!(matches!(bus.outcome(), Some(Outcome::Completed { .. })), "{:?}", bus.outcome());
    let reached = bus.reached();
    assert_eq!(&reached[..3], &[1, 3, 4], "{reached:?}");
    in_order(&bus.states_entered(), &["FlySurvey", "Dispatch", "FlyRoute", "WindEstimationPass", "Release"]);
}

#[test]
fn an_operator_abort_ends_in_emergency_recovery_and_an_aborted_mission() {
    let s = scenario(&format!("{LAUNCH}[[gcs]]\nat = 40.0\ncommand = \"abort\"\n{}", four_leg_plan()));
    let mut bus = Bus::new(&s);
    bus.run_until(200.0, |_| false);
    match bus.outcome() {
        Some(Outcome::Aborted { at, detail }) => {
            assert!(detail.contains("abort"), "{detail}");
            assert!(at.as_secs_f64() > 40.0 && at.as_secs_f64() < 70.0, "{at}");
        }
        other => panic!("expected an abort, got {other:?}"),
    }
    in_order(&bus.states_entered(), &["FlySurvey", "EmergencyRecovery", "SystemShutdown"]);
    // Down under the canopy near where the abort came, not at the landing zone.
    let end = bus.aircraft().trajectory().last().unwrap().clone();
    assert_eq!(end.phase, cb3a_federates::messages::types::FlightPhaseEnum::Landed);
    assert!(!bus.reached().contains(&2));
}

#[test]
fn a_critical_failure_before_launch_shuts_down_without_flying() {
    let s = scenario(&format!(
        "[[gcs]]\nat = 0.2\ncommand = \"critical_failure\"\nreason = \"IMU self test\"\n{LAUNCH}{}",
        four_leg_plan()
    ));
    let mut bus = Bus::new(&s);
    bus.run_until(30.0, |_| false);
    match bus.outcome() {
        Some(Outcome::Aborted { detail, .. }) => assert!(detail.contains("IMU self test"), "{detail}"),
        other => panic!("expected an abort, got {other:?}"),
    }
    in_order(&bus.states_entered(), &["SelfTest", "SystemShutdown"]);
    assert!(!bus.states_entered().iter().any(|s| s == "Launch"));
}
