//! The GeoSurv II behaviour (`federations/uavsim/geosurv2.scxml`) against a scripted fake host
//! that keeps the flight plan and registers the `plan.*` functions the chart calls.
#![allow(clippy::unwrap_used)]

use std::cell::RefCell;
use std::path::PathBuf;
use std::rc::Rc;

use cb3a_sbed::{Event, Interpreter, Output, Time, Value, load_file};

#[derive(Clone)]
struct Waypoint {
    id: i64,
    kind: &'static str,
    temporary: bool,
}

fn wp(id: i64, kind: &'static str) -> Waypoint {
    Waypoint { id, kind, temporary: false }
}

/// The host side of the flight plan, as a real host federate would keep it.
struct Plan {
    waypoints: Vec<Waypoint>,
    current: usize,
    /// Waypoints of the last updateRoute, inserted only if the chart accepts it.
    pending: Vec<Waypoint>,
    inserts: usize,
}

impl Plan {
    fn current_id(&self) -> i64 {
        self.waypoints.get(self.current).map_or(-1, |w| w.id)
    }
    fn find(&self, id: f64) -> Option<&Waypoint> {
        self.waypoints.iter().find(|w| w.id as f64 == id)
    }
}

fn number(args: &[Value]) -> Result<f64, String> {
    match args {
        [Value::Number(n)] => Ok(*n),
        _ => Err("expected one waypoint id".into()),
    }
}

fn register(sbed: &mut Interpreter, plan: &Rc<RefCell<Plan>>) {
    let p = plan.clone();
    sbed.register_function("plan.currentId", Box::new(move |_| Ok(Value::from(p.borrow().current_id()))));
    let p = plan.clone();
    sbed.register_function(
        "plan.kindOf",
        Box::new(move |args| {
            let id = number(args)?;
            Ok(Value::from(p.borrow().find(id).map_or("end", |w| w.kind)))
        }),
    );
    let p = plan.clone();
    sbed.register_function(
        "plan.isTemporary",
        Box::new(move |args| {
            let id = number(args)?;
            Ok(Value::from(p.borrow().find(id).is_some_and(|w| w.temporary)))
        }),
    );
    let advance = |p: Rc<RefCell<Plan>>| {
        Box::new(move |_: &[Value]| {
            let mut plan = p.borrow_mut();
            plan.current += 1;
            Ok(Value::from(plan.current_id()))
        })
    };
    sbed.register_function("plan.advance", advance(plan.clone()));
    // The fake's release point is simply the next waypoint of the plan.
    sbed.register_function("plan.releasePoint", advance(plan.clone()));
    let p = plan.clone();
    sbed.register_function(
        "plan.insertTemporary",
        Box::new(move |_| {
            let mut plan = p.borrow_mut();
            let at = plan.current;
            let temps = std::mem::take(&mut plan.pending);
            plan.waypoints.splice(at..at, temps);
            plan.inserts += 1;
            Ok(Value::from(plan.current_id()))
        }),
    );
    let p = plan.clone();
    sbed.register_function(
        "plan.returnHome",
        Box::new(move |_| {
            let mut plan = p.borrow_mut();
            let home = plan.waypoints.iter().position(|w| w.kind == "home").unwrap_or(plan.waypoints.len());
            plan.current = home;
            Ok(Value::from(plan.current_id()))
        }),
    );
}

struct Sim {
    sbed: Interpreter,
    plan: Rc<RefCell<Plan>>,
    now: Time,
    out: Vec<Output>,
}

/// The targets the GeoSurv II host maps to messages (docs/sbed.md; the SBED component declares
/// the same list).
const HOST_TARGETS: [&str; 4] = ["#autopilot", "#obstacleDetector", "#parachute", "#surveySensors"];

#[test]
fn every_send_target_of_the_chart_is_one_the_host_declares() {
    // A send to an undeclared target raises error.execution and ends its block: a new target
    // in the chart must be declared by the host (federates/src/components/sbed.rs) too.
    let chart = load_file(chart_path()).unwrap();
    assert_eq!(chart.send_targets(), HOST_TARGETS);
}

fn chart_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../federations/uavsim/geosurv2.scxml")
}

fn obj(pairs: &[(&str, Value)]) -> Value {
    Value::object(pairs.iter().cloned())
}

impl Sim {
    fn new(presets: &[(&str, Value)]) -> Sim {
        let chart = load_file(chart_path()).unwrap();
        let mut sbed = Interpreter::new(chart);
        let plan = Rc::new(RefCell::new(Plan {
            // route to the survey, three survey legs, route home, landing zone, release point
            waypoints: vec![
                wp(1, "route"),
                wp(2, "survey"),
                wp(3, "survey"),
                wp(4, "survey"),
                wp(5, "home"),
                wp(6, "recovery"),
                wp(7, "recovery"),
            ],
            current: 0,
            pending: Vec::new(),
            inserts: 0,
        }));
        register(&mut sbed, &plan);
        for target in HOST_TARGETS {
            sbed.declare_target(target);
        }
        for (name, value) in presets {
            sbed.set_var(*name, value.clone());
        }
        let out = sbed.start(Time::ZERO);
        Sim { sbed, plan, now: Time::ZERO, out }
    }

    /// Delivers one event 100 ms after the previous one; keeps only this event's outputs.
    fn send(&mut self, name: &str, data: Value) {
        self.now = self.now.saturating_add(Time::from_millis(100));
        self.out = self.sbed.send_external(Event::new(name, data), self.now);
    }

    fn pos(&mut self, altitude: f64, heading: f64, speed: f64) {
        let data = obj(&[
            ("latitude", Value::from(45.0)),
            ("longitude", Value::from(-75.0)),
            ("altitude", Value::from(altitude)),
            ("heading", Value::from(heading)),
            ("groundSpeed", Value::from(speed)),
            ("track", Value::from(heading)),
            ("east", Value::from(0.0)),
            ("north", Value::from(0.0)),
        ]);
        self.send("positionUpdate", data);
    }

    fn reached(&mut self, id: i64) {
        self.send("waypointReached", obj(&[("waypointID", Value::from(id))]));
    }

    fn obstacle(&mut self, distance: f64, height: f64) {
        let data = obj(&[
            ("distance", Value::from(distance)),
            ("direction", Value::from(0.0)),
            ("height", Value::from(height)),
        ]);
        self.send("obstacleDetected", data);
    }

    /// The data of the command `event` sent to `target` by the last event, if it was sent.
    fn sent(&self, event: &str, target: &str) -> Option<Value> {
        self.out.iter().find_map(|o| match o {
            Output::Send { event: e, target: t, data } if e == event && t == target => Some(data.clone()),
            _ => None,
        })
    }

    fn sends(&self) -> Vec<String> {
        self.out
            .iter()
            .filter_map(|o| match o {
                Output::Send { event, .. } => Some(event.clone()),
                Output::Log { .. } => None,
            })
            .collect()
    }

    fn leaf(&self) -> String {
        let config = self.sbed.configuration();
        config.last().cloned().unwrap_or_default()
    }

    /// Launches and climbs to operational altitude: ends in Fly Route toward waypoint 1.
    fn airborne(&mut self) {
        self.send("systemReady", Value::Undefined);
        self.send("launch", Value::Undefined);
        self.pos(120.0, 0.0, 30.0);
    }

    /// Airborne, then flies to the survey start: ends in Fly Survey toward waypoint 2.
    fn surveying(&mut self) {
        self.airborne();
        self.reached(1);
        assert_eq!(self.leaf(), "FlySurvey");
    }
}

fn waypoint(id: i64) -> Value {
    obj(&[("waypointID", Value::from(id))])
}

#[test]
fn full_mission_without_operator_input() {
    let mut sim = Sim::new(&[]);
    assert_eq!(sim.sbed.configuration(), ["Mission", "SystemInitialization", "SelfTest"]);
    sim.send("launch", Value::Undefined);
    assert_eq!(sim.leaf(), "SelfTest", "no launch before the self tests report ready");
    sim.send("systemReady", Value::Undefined);
    sim.send("launch", Value::Undefined);
    assert_eq!(sim.leaf(), "Launch");
    let climb = sim.sent("wingsLevel", "#autopilot").unwrap();
    assert_eq!(climb.field("targetAltitude"), Value::from(120.0));
    sim.pos(80.0, 0.0, 25.0);
    assert_eq!(sim.leaf(), "Launch");
    sim.pos(121.0, 0.0, 25.0);
    assert_eq!(sim.sbed.configuration(), ["Mission", "Airborne", "RegularOperations", "FlyRoute"]);
    assert_eq!(sim.sent("flyDirect", "#autopilot"), Some(waypoint(1)));

    sim.reached(1);
    assert_eq!(sim.leaf(), "FlySurvey");
    assert_eq!(sim.sent("flyLeg", "#autopilot"), Some(waypoint(2)));
    assert_eq!(sim.sent("gatherData", "#surveySensors"), Some(obj(&[("on", Value::Bool(true))])));
    for (reached, next) in [(2, 3), (3, 4)] {
        sim.reached(reached);
        assert_eq!(sim.leaf(), "FlySurvey");
        assert_eq!(sim.sent("flyLeg", "#autopilot"), Some(waypoint(next)));
    }
    sim.reached(4);
    assert_eq!(sim.leaf(), "FlyRoute");
    assert_eq!(sim.sent("flyDirect", "#autopilot"), Some(waypoint(5)));
    assert_eq!(sim.sent("gatherData", "#surveySensors"), Some(obj(&[("on", Value::Bool(false))])));

    sim.reached(5);
    assert_eq!(sim.leaf(), "WindEstimationPass");
    assert_eq!(sim.sent("flyDirect", "#autopilot"), Some(waypoint(6)));
    sim.reached(6);
    assert_eq!(sim.leaf(), "ReleasePass");
    assert_eq!(sim.sent("flyDirect", "#autopilot"), Some(waypoint(7)));
    sim.reached(7);
    assert_eq!(sim.leaf(), "Release");
    assert_eq!(sim.sends(), ["engineOff", "deployParachute"]);
    sim.send("landed", Value::Undefined);
    assert!(sim.sbed.is_in_final());
    assert_eq!(sim.sbed.configuration(), ["SystemShutdown"]);

    // The state log tells the mission's story in order.
    let visited: Vec<String> = sim
        .sbed
        .state_log()
        .iter()
        .flat_map(|r| r.entered.iter().cloned())
        .filter(|s| !s.starts_with("Dispatch"))
        .collect();
    let expected = [
        "Mission",
        "SystemInitialization",
        "SelfTest",
        "Ready",
        "Airborne",
        "Launch",
        "RegularOperations",
        "FlyRoute",
        "RegularOperations",
        "FlySurvey",
        "RegularOperations",
        "FlySurvey",
        "RegularOperations",
        "FlySurvey",
        "RegularOperations",
        "FlyRoute",
        "RegularOperations",
        "Recovery",
        "WindEstimationPass",
        "ReleasePass",
        "Release",
        "SystemShutdown",
    ];
    assert_eq!(visited, expected);
}

#[test]
fn obstacle_inside_the_oaz_orbits_then_resumes_the_survey_through_history() {
    let mut sim = Sim::new(&[]);
    sim.surveying();
    sim.pos(120.0, 0.0, 30.0);
    // R_min = 30^2 / (9.81 tan 30deg) = 158.9 m; OFZ = 317.8 m; OAZ = OFZ + 30 m/s * 2 s = 377.8 m.
    let oaz = sim.sbed.get_var("oaz").unwrap().as_f64().unwrap();
    assert!((oaz - 377.8).abs() < 0.1, "oaz {oaz}");
    sim.obstacle(400.0, 150.0);
    assert_eq!(sim.leaf(), "FlySurvey", "outside the OAZ the planner has time to answer");
    sim.obstacle(370.0, 150.0);
    assert_eq!(sim.leaf(), "Orbit");
    let orbit = sim.sent("flyOrbit", "#autopilot").unwrap();
    assert!((orbit.field("radius").as_f64().unwrap() - 158.9).abs() < 0.1);
    assert_eq!(orbit.field("climbRate"), Value::from(3.0));
    assert_eq!(orbit.field("targetAltitude"), Value::from(165.0));
    assert_eq!(sim.sent("gatherData", "#surveySensors"), Some(obj(&[("on", Value::Bool(false))])));

    sim.pos(140.0, 120.0, 30.0);
    sim.pos(166.0, 200.0, 30.0);
    assert_eq!(sim.leaf(), "Orbit", "above the obstacle but not back on the entry heading");
    sim.pos(166.0, 355.0, 30.0);
    assert_eq!(sim.leaf(), "FlySurvey");
    assert_eq!(sim.sent("flyLeg", "#autopilot"), Some(waypoint(2)), "resumes the same leg");
    let exit = sim.sbed.state_log().iter().rev().find(|r| r.source == "Orbit").unwrap();
    assert_eq!(exit.targets, ["H"]);
    assert_eq!(exit.event, None);
}

#[test]
fn the_oaz_follows_the_live_ground_speed() {
    let mut sim = Sim::new(&[]);
    sim.surveying();
    // At 20 m/s: R_min = 70.6 m, OAZ = 141.2 + 40 = 181.2 m, so 370 m is no threat yet.
    sim.pos(120.0, 0.0, 20.0);
    sim.obstacle(370.0, 150.0);
    assert_eq!(sim.leaf(), "FlySurvey");
    sim.obstacle(180.0, 150.0);
    assert_eq!(sim.leaf(), "Orbit");
}

#[test]
fn waypoint_reached_during_orbit_keeps_orbiting_and_updates_the_plan() {
    let mut sim = Sim::new(&[]);
    sim.surveying();
    sim.reached(2);
    sim.reached(3);
    assert_eq!(sim.sent("flyLeg", "#autopilot"), Some(waypoint(4)));
    sim.pos(120.0, 90.0, 30.0);
    sim.obstacle(300.0, 140.0);
    assert_eq!(sim.leaf(), "Orbit");
    sim.reached(4);
    assert_eq!(sim.leaf(), "Orbit", "the leg end must not break the orbit");
    assert!(sim.sends().is_empty(), "no navigation command while orbiting: {:?}", sim.sends());
    assert_eq!(sim.sbed.get_var("waypointID"), Some(&Value::from(5.0)));
    sim.pos(160.0, 92.0, 30.0);
    assert_eq!(sim.leaf(), "FlyRoute", "after the orbit, the plan's next waypoint decides the mode");
    assert_eq!(sim.sent("flyDirect", "#autopilot"), Some(waypoint(5)));
}

#[test]
fn update_route_is_accepted_only_for_the_current_waypoint() {
    let mut sim = Sim::new(&[]);
    sim.surveying();
    sim.reached(2);
    let temps = vec![
        Waypoint { id: 101, kind: "survey", temporary: true },
        Waypoint { id: 102, kind: "survey", temporary: true },
    ];
    sim.plan.borrow_mut().pending = temps.clone();
    sim.send("updateRoute", obj(&[("curID", Value::from(2.0)), ("count", Value::from(2.0))]));
    assert!(sim.out.is_empty(), "a stale answer is ignored: {:?}", sim.out);
    assert_eq!(sim.plan.borrow().inserts, 0);
    assert_eq!(sim.sbed.get_var("waypointID"), Some(&Value::from(3.0)));

    sim.send("updateRoute", obj(&[("curID", Value::from(3.0)), ("count", Value::from(2.0))]));
    assert_eq!(sim.plan.borrow().inserts, 1);
    assert_eq!(sim.leaf(), "FlySurvey");
    assert_eq!(
        sim.sent("flyLeg", "#autopilot"),
        Some(waypoint(101)),
        "flyLeg goes to the first temporary waypoint"
    );
    sim.reached(101);
    assert_eq!(sim.sent("flyLeg", "#autopilot"), Some(waypoint(102)));
    sim.reached(102);
    assert_eq!(sim.leaf(), "FlySurvey");
    assert_eq!(sim.sent("flyLeg", "#autopilot"), Some(waypoint(3)), "back on the original leg");
}

#[test]
fn operator_abort_and_critical_failure_go_to_emergency_recovery() {
    let mut sim = Sim::new(&[]);
    sim.surveying();
    sim.send("operatorOverride", obj(&[("command", Value::from("abort"))]));
    assert_eq!(sim.leaf(), "EmergencyRecovery");
    let sends = sim.sends();
    assert!(
        sends.contains(&"engineOff".to_string()) && sends.contains(&"deployParachute".to_string()),
        "{sends:?}"
    );
    sim.send("landed", Value::Undefined);
    assert!(sim.sbed.is_in_final());

    let mut sim = Sim::new(&[]);
    sim.airborne();
    sim.send("criticalFailure", obj(&[("reason", Value::from("engine"))]));
    assert_eq!(sim.leaf(), "EmergencyRecovery");
    assert!(
        sim.out
            .iter()
            .any(|o| matches!(o, Output::Log { message, .. } if message == "emergency recovery: engine"))
    );
}

#[test]
fn return_home_override_flies_the_route_home() {
    let mut sim = Sim::new(&[]);
    sim.surveying();
    sim.send("operatorOverride", obj(&[("command", Value::from("returnHome"))]));
    assert_eq!(sim.leaf(), "FlyRoute");
    assert_eq!(sim.sent("flyDirect", "#autopilot"), Some(waypoint(5)));
}

#[test]
fn orbit_disabled_never_orbits() {
    let mut sim = Sim::new(&[("OrbitEnabled", Value::Bool(false))]);
    sim.surveying();
    sim.pos(120.0, 0.0, 30.0);
    sim.obstacle(100.0, 200.0);
    assert_eq!(sim.leaf(), "FlySurvey");
}
