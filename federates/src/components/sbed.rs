//! The SBED sequencer (Sequencer layer): the GeoSurv II statechart hosted on the flight plan.
//!
//! Messages become chart events (`positionUpdate`, `obstacleDetected`, …), the chart's
//! `<send>`s become flight, recovery and sensor commands, and the `plan.*` functions the chart
//! calls work on the [`FlightPlan`] this component owns (see `sbed_host`). This component
//! also measures the wind on the wind-estimation pass, for the release point, and flies the
//! release pass as a run-in track. Every transition goes to the state log; those with a
//! target also to the mission log.

use std::any::Any;
use std::cell::RefCell;
use std::rc::Rc;

use cb3a_sbed::{Event, Interpreter, Output, Snapshot, Time, TransitionRecord, Value};

use super::sbed_host::{Host, HostMemory, RUN_IN_ID, id_arg, register};
use super::{BuildError, fom_waypoint, geo_frame, to_east_north};
use crate::component::{Component, Layer, LogLine, SimTime};
use crate::flight_plan::FlightPlan;
use crate::messages::{Message, MessageKind, interactions, objects, types};
use crate::models::{G, GeoFrame, RecoveryParams};
use crate::scenario::Scenario;
use crate::state::{self, SavedMessage, SavedWaypoint, StateError};

const NAME: &str = "sbed";

/// Time the self tests take before `systemReady` (s of logical time after start).
pub const SELF_TEST_S: f64 = 0.5;

/// Progress to the waypoint is judged over windows of this length (s) ...
pub const PROGRESS_WINDOW_S: f64 = 30.0;
/// ... and less than this mean speed towards it (m/s) is no progress (`noProgress`).
pub const MIN_PROGRESS_SPEED: f64 = 3.0;

/// States in which the aircraft flies straight for its waypoint (on the release pass: first
/// the run-in start, then the release point), so getting no nearer means the wind is
/// winning. Orbits and the launch climb are not judged.
const PROGRESS_STATES: &[&str] = &["FlyRoute", "FlySurvey", "WindEstimationPass", "ReleasePass"];

/// Where a progress window started.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct ProgressWindow {
    waypoint: i32,
    state: String,
    since: SimTime,
    distance: f64,
}

/// Sequencer component hosting the statechart.
pub struct SbedComponent {
    interp: Interpreter,
    host: Rc<RefCell<Host>>,
    frame: GeoFrame,
    status_period: i64,
    started: bool,
    ready_sent: bool,
    shutdown_sent: bool,
    next_status: i64,
    leaf: String,
    position: objects::PositionUpdate,
    fuel: f64,
    health: types::HealthEnum,
    /// The release track, flown once the run-in start is reached.
    release_leg: Option<types::Waypoint>,
    /// Lowest altitude for flight commands after an orbit, until the waypoint is reached:
    /// the orbit climbed above the obstacle, and going back down to the waypoint's altitude
    /// before passing it would fly into it (or straight back into the orbit).
    altitude_floor: Option<f64>,
    /// Side of the last obstacle that triggered or fed the orbit (degrees, right positive).
    obstacle_side: f64,
    state_log: Vec<TransitionRecord>,
    log: Vec<LogLine>,
    /// The engine was running at the last aircraft state.
    engine_running: bool,
    /// The chart commanded the engine off: a stop after that is no failure.
    engine_off_commanded: bool,
    progress: Option<ProgressWindow>,
}

impl SbedComponent {
    pub fn new(scenario: &Scenario) -> Result<Self, BuildError> {
        let chart = cb3a_sbed::load_file(scenario.resolve(&scenario.sbed.chart))?;
        let plan = scenario.flight_plan().map_err(|e| BuildError::invalid(NAME, e))?;
        let mut interp = Interpreter::new(chart);
        // The chart's `<send>` targets this component maps to messages (see `command`).
        for target in ["#autopilot", "#parachute", "#surveySensors", "#obstacleDetector"] {
            interp.declare_target(target);
        }
        let c = &scenario.sbed;
        for (name, value) in [
            ("OperationalAltitude", Value::from(c.operational_altitude)),
            ("OrbitEnabled", Value::from(c.orbit_enabled)),
            ("ResponseTime", Value::from(c.response_time)),
            ("OrbitClimbRate", Value::from(c.orbit_climb_rate)),
            ("ObstacleClearance", Value::from(c.obstacle_margin)),
            ("BankMax", Value::from(scenario.aircraft.bank_max_deg)),
            ("LaunchClimbRate", Value::from(scenario.aircraft.max_climb_rate)),
            ("G", Value::from(G)),
        ] {
            interp.set_var(name, value);
        }
        if !(c.status_period.is_finite() && c.status_period > 0.0) {
            return Err(BuildError::invalid(
                NAME,
                format!("sbed.status_period {} must be > 0", c.status_period),
            ));
        }
        let recovery = RecoveryParams::default();
        let frame = geo_frame(scenario, NAME)?;
        // Until the first position update the aircraft is known to be on the catapult.
        let site = scenario.launch;
        let (latitude, longitude) = super::to_lat_lon(&frame, site.east, site.north, 0.0);
        let position = objects::PositionUpdate {
            latitude,
            longitude,
            heading: site.heading,
            track: site.heading,
            east: site.east,
            north: site.north,
            ..Default::default()
        };
        let host = Rc::new(RefCell::new(Host {
            plan,
            route: Vec::new(),
            wind: (0.0, 0.0, 0),
            position: (scenario.launch.east, scenario.launch.north),
            track: scenario.launch.heading.to_radians(),
            airspeed: scenario.autopilot.cruise_airspeed,
            bank_max: scenario.aircraft.bank_max_deg.to_radians(),
            descent_rate: scenario.aircraft.chute_descent_rate.max(0.1),
            chute_tau: scenario.aircraft.chute_tau.max(0.0),
            chute_delay: recovery.chute_delay_s,
            run_in: None,
            acceptance: scenario.autopilot.acceptance_radius,
        }));
        register(&mut interp, &host);
        Ok(SbedComponent {
            interp,
            host,
            frame,
            status_period: SimTime::from_secs_f64(c.status_period).micros().max(1),
            started: false,
            ready_sent: false,
            shutdown_sent: false,
            next_status: 0,
            leaf: String::new(),
            position,
            fuel: scenario.aircraft.fuel_capacity,
            health: types::HealthEnum::Nominal,
            release_leg: None,
            altitude_floor: None,
            obstacle_side: 0.0,
            state_log: Vec::new(),
            log: Vec::new(),
            engine_running: true,
            engine_off_commanded: false,
            progress: None,
        })
    }

    /// Every transition taken so far, targetless ones included.
    pub fn state_log(&self) -> &[TransitionRecord] {
        &self.state_log
    }

    /// The interpreter (configuration, variables).
    pub fn interpreter(&self) -> &Interpreter {
        &self.interp
    }

    /// The flight plan as it stands (temporary waypoints included).
    pub fn plan(&self) -> FlightPlan {
        self.host.borrow().plan.clone()
    }

    /// The active leaf state.
    pub fn active_state(&self) -> &str {
        &self.leaf
    }

    fn note(&mut self, now: SimTime, text: String) {
        self.log.push(LogLine { time: now, source: NAME.into(), text, json: None });
    }

    fn ensure_started(&mut self, now: SimTime, out: &mut Vec<Message>) {
        if !self.started {
            self.started = true;
            let outputs = self.interp.start(Time::from_micros(now.micros()));
            self.process(outputs, now, out);
        }
    }

    fn deliver(&mut self, name: &str, data: Value, now: SimTime, out: &mut Vec<Message>) {
        self.ensure_started(now, out);
        let outputs = self.interp.send_external(Event::new(name, data), Time::from_micros(now.micros()));
        self.process(outputs, now, out);
    }

    fn process(&mut self, outputs: Vec<Output>, now: SimTime, out: &mut Vec<Message>) {
        // Before mapping the commands: the resume command leaving an orbit must carry the floor.
        if self.leaf == "Orbit" && !self.interp.is_in("Orbit") {
            let top =
                self.interp.get_var("orbitTargetAltitude").and_then(Value::as_f64).filter(|t| t.is_finite());
            if let Some(t) = top {
                self.altitude_floor = Some(self.altitude_floor.map_or(t + 1.0, |f| f.max(t + 1.0)));
            }
        }
        for o in outputs {
            match o {
                Output::Send { event, target, data } => self.command(&event, &target, &data, now, out),
                Output::Log { label, message } => {
                    let text = match label {
                        Some(l) => format!("[{l}] {message}"),
                        None => message,
                    };
                    self.note(now, text);
                }
            }
        }
        for rec in self.interp.take_state_log() {
            if !rec.targets.is_empty() {
                let time = SimTime(rec.time.as_micros());
                self.log.push(LogLine {
                    time,
                    source: NAME.into(),
                    text: rec.to_line(),
                    json: Some(rec.to_json_line()),
                });
            }
            self.state_log.push(rec);
        }
        // Asked after every event: compared in place, copied only when it changed.
        let leaf = self.interp.leaf().unwrap_or_default();
        if leaf != self.leaf {
            let leaf = leaf.to_string();
            if leaf == "EmergencyRecovery" {
                let reason =
                    self.interp.get_var("failureReason").and_then(|v| v.as_str().map(str::to_string));
                out.push(Message::MissionEvent(interactions::MissionEvent {
                    kind: types::MissionEventEnum::Aborted,
                    detail: reason.unwrap_or_default(),
                }));
            }
            self.leaf = leaf;
            // A state change is reported at once, so the ground station sees every state.
            self.next_status = now.micros();
        }
        if !self.shutdown_sent && self.interp.is_in_final() {
            self.shutdown_sent = true;
            out.push(Message::MissionEvent(interactions::MissionEvent {
                kind: types::MissionEventEnum::Shutdown,
                detail: "system shutdown".into(),
            }));
        }
    }

    /// Maps one chart `<send>` to the message it stands for.
    fn command(&mut self, event: &str, target: &str, data: &Value, now: SimTime, out: &mut Vec<Message>) {
        let num = |field: &str| data.field(field).as_f64().filter(|v| v.is_finite());
        let msg = match event {
            "flyDirect" | "flyLeg" => {
                let host = self.host.borrow();
                let Some(w) = id_arg(&[data.field("waypointID")]).and_then(|id| host.plan.get(id)) else {
                    drop(host);
                    self.note(
                        now,
                        format!("{event}: waypoint {:?} is not in the plan", data.field("waypointID")),
                    );
                    return;
                };
                let mut target = fom_waypoint(&self.frame, w);
                if let Some(floor) = self.altitude_floor {
                    target.altitude = target.altitude.max(floor);
                }
                // The release pass: out to the run-in start, then the track to the release point.
                let run_in = host.run_in.filter(|(id, _)| *id == w.id).map(|(_, p)| p);
                drop(host);
                if let Some((e, n)) = run_in {
                    // Out to the run-in start first; the track follows when it is reached.
                    let (lat, lon) = super::to_lat_lon(&self.frame, e, n, target.altitude);
                    let start = types::Waypoint {
                        id: RUN_IN_ID,
                        latitude: lat,
                        longitude: lon,
                        start_latitude: lat,
                        start_longitude: lon,
                        ..target.clone()
                    };
                    (target.start_latitude, target.start_longitude) = (lat, lon);
                    self.release_leg = Some(target);
                    Message::FlyDirect(interactions::FlyDirect { target: start })
                } else if event == "flyDirect" {
                    Message::FlyDirect(interactions::FlyDirect { target })
                } else {
                    Message::FlyLeg(interactions::FlyLeg { target })
                }
            }
            "flyOrbit" => {
                let (Some(radius), Some(climb_rate), Some(target_altitude)) =
                    (num("radius"), num("climbRate"), num("targetAltitude"))
                else {
                    self.note(now, format!("flyOrbit with bad data {data:?}"));
                    return;
                };
                // Turn away from the obstacle; the centre is left to the autopilot (0/0).
                let direction = if self.obstacle_side >= 0.0 {
                    types::OrbitDirectionEnum::CounterClockwise
                } else {
                    types::OrbitDirectionEnum::Clockwise
                };
                Message::FlyOrbit(interactions::FlyOrbit {
                    center_latitude: 0.0,
                    center_longitude: 0.0,
                    radius,
                    direction,
                    climb_rate,
                    target_altitude,
                })
            }
            "wingsLevel" => Message::WingsLevel(interactions::WingsLevel {
                climb_rate: num("climbRate").unwrap_or(0.0),
                target_altitude: num("targetAltitude").unwrap_or(self.position.altitude),
            }),
            "engineOff" => {
                self.engine_off_commanded = true;
                Message::EngineCommand(interactions::EngineCommand { on: false })
            }
            "deployParachute" => Message::ParachuteCommand(interactions::ParachuteCommand { deploy: true }),
            "gatherData" | "obstacleSensors" => Message::SensorCommand(interactions::SensorCommand {
                sensor: if event == "gatherData" {
                    types::SensorEnum::SurveySensors
                } else {
                    types::SensorEnum::ObstacleSensors
                },
                on: data.field("on").truthy(),
            }),
            _ => {
                self.note(now, format!("unknown command {event} to {target}"));
                return;
            }
        };
        out.push(msg);
    }

    /// Ends a progress window when it is over; `noProgress` if the aircraft got less than
    /// [`MIN_PROGRESS_SPEED`] nearer its waypoint on average.
    fn watch_progress(&mut self, now: SimTime, out: &mut Vec<Message>) {
        let host = self.host.borrow();
        let target = match (self.leaf.as_str(), self.release_leg.is_some(), host.run_in) {
            ("ReleasePass", true, Some((_, (e, n)))) => Some((RUN_IN_ID, e, n)),
            _ => host.plan.current().map(|w| (w.id, w.east, w.north)),
        };
        drop(host);
        let (Some((id, e, n)), true) = (target, PROGRESS_STATES.contains(&self.leaf.as_str())) else {
            self.progress = None;
            return;
        };
        let distance = (e - self.position.east).hypot(n - self.position.north);
        let fresh = ProgressWindow { waypoint: id, state: self.leaf.clone(), since: now, distance };
        let Some(w) = &self.progress else {
            self.progress = Some(fresh);
            return;
        };
        if w.waypoint != id || w.state != self.leaf {
            self.progress = Some(fresh);
            return;
        }
        let elapsed = now.as_secs_f64() - w.since.as_secs_f64();
        if elapsed < PROGRESS_WINDOW_S {
            return;
        }
        let progress = w.distance - distance;
        self.progress = Some(fresh);
        if progress < MIN_PROGRESS_SPEED * elapsed {
            let data = Value::object([
                ("waypointID", Value::from(f64::from(id))),
                ("progress", Value::from(progress)),
            ]);
            self.note(now, format!("no progress: {progress:.0} m nearer waypoint {id} in {elapsed:.0} s"));
            self.deliver("noProgress", data, now, out);
        }
    }

    fn status(&self) -> objects::UavStatus {
        let p = &self.position;
        objects::UavStatus {
            latitude: p.latitude,
            longitude: p.longitude,
            altitude: p.altitude,
            ground_speed: p.ground_speed,
            track: p.track,
            fuel: self.fuel,
            health: self.health,
            sequencer_state: self.leaf.clone(),
            current_waypoint: self.host.borrow().plan.current_id().unwrap_or(-1),
            ..Default::default()
        }
    }
}

impl Component for SbedComponent {
    fn name(&self) -> &str {
        NAME
    }

    fn layer(&self) -> Layer {
        Layer::Sequencer
    }

    fn publishes(&self) -> Vec<MessageKind> {
        vec![
            MessageKind::FlyDirect,
            MessageKind::FlyLeg,
            MessageKind::FlyOrbit,
            MessageKind::WingsLevel,
            MessageKind::EngineCommand,
            MessageKind::ParachuteCommand,
            MessageKind::SensorCommand,
            MessageKind::UavStatus,
            MessageKind::MissionEvent,
        ]
    }

    fn subscribes(&self) -> Vec<MessageKind> {
        vec![
            MessageKind::Launch,
            MessageKind::PositionUpdate,
            MessageKind::AircraftState,
            MessageKind::WaypointReached,
            MessageKind::ObstacleDetected,
            MessageKind::UpdateRoute,
            MessageKind::OperatorOverride,
            MessageKind::CriticalFailure,
            MessageKind::MissionEvent,
        ]
    }

    fn handle(&mut self, msg: &Message, now: SimTime, out: &mut Vec<Message>) {
        match msg {
            Message::Launch(_) => self.deliver("launch", Value::Undefined, now, out),
            Message::PositionUpdate(p) => {
                // In key order: `refill_object` then checks the keys in one walk.
                let fields = [
                    ("altitude", p.altitude),
                    ("east", p.east),
                    ("groundSpeed", p.ground_speed),
                    ("heading", p.heading),
                    ("latitude", p.latitude),
                    ("longitude", p.longitude),
                    ("north", p.north),
                    ("track", p.track),
                ];
                if !fields.iter().all(|(_, v)| v.is_finite()) {
                    self.note(now, "ignored position update with non-finite values".into());
                    return;
                }
                self.position = p.clone();
                {
                    let mut host = self.host.borrow_mut();
                    host.position = (p.east, p.north);
                    host.track = p.track.to_radians();
                    if self.leaf == "WindEstimationPass" {
                        // Wind = ground velocity − air velocity (airspeed along the nose).
                        let (trk, hdg) = (p.track.to_radians(), p.heading.to_radians());
                        let v = host.airspeed;
                        host.wind.0 += p.ground_speed * trk.sin() - v * hdg.sin();
                        host.wind.1 += p.ground_speed * trk.cos() - v * hdg.cos();
                        host.wind.2 += 1;
                    }
                }
                // Sent every step: the data refills the last one's map rather than building one.
                self.ensure_started(now, out);
                let outputs = self.interp.send_external_with(
                    "positionUpdate",
                    Time::from_micros(now.micros()),
                    |data| data.refill_object(fields.map(|(k, v)| (k, Value::from(v)))),
                );
                self.process(outputs, now, out);
                self.watch_progress(now, out);
            }
            Message::AircraftState(s) => {
                if s.fuel.is_finite() {
                    self.fuel = s.fuel;
                }
                let stopped = self.engine_running && !s.engine_on;
                self.engine_running = s.engine_on;
                // On the ground (landed, crashed) a stopped engine is no news.
                if stopped && !self.engine_off_commanded && s.phase == types::FlightPhaseEnum::Flying {
                    let reason = if s.fuel <= 0.0 { "fuel exhausted" } else { "engine out" };
                    self.health = types::HealthEnum::Critical;
                    self.note(now, format!("{reason}: the engine stopped without a command"));
                    self.deliver("engineOut", Value::object([("reason", Value::from(reason))]), now, out);
                }
                if s.airspeed.is_finite() && s.airspeed > 0.0 {
                    self.host.borrow_mut().airspeed = s.airspeed;
                    // The chart's R_min needs it: the positionUpdate message carries no airspeed.
                    self.interp.set_var("airspeed", Value::from(s.airspeed));
                }
            }
            Message::WaypointReached(w) if w.waypoint_id == RUN_IN_ID => {
                if let Some(target) = self.release_leg.take() {
                    self.note(now, format!("run-in start reached: release track to waypoint {}", target.id));
                    out.push(Message::FlyLeg(interactions::FlyLeg { target }));
                }
            }
            Message::WaypointReached(w) => {
                let before = self.host.borrow().plan.current_id();
                let data = Value::object([("waypointID", Value::from(f64::from(w.waypoint_id)))]);
                self.deliver("waypointReached", data, now, out);
                if self.host.borrow().plan.current_id() != before && !self.interp.is_in("Orbit") {
                    self.altitude_floor = None;
                }
            }
            Message::ObstacleDetected(d) => {
                if ![d.distance, d.direction, d.height].iter().all(|v| v.is_finite()) {
                    return;
                }
                if !self.interp.is_in("Orbit") {
                    self.obstacle_side = d.direction;
                }
                let data = Value::object([
                    ("distance", Value::from(d.distance)),
                    ("direction", Value::from(d.direction)),
                    ("height", Value::from(d.height)),
                ]);
                self.deliver("obstacleDetected", data, now, out);
            }
            Message::UpdateRoute(r) => {
                let route: Vec<(f64, f64, f64)> = r
                    .waypoints
                    .iter()
                    .filter(|w| [w.latitude, w.longitude, w.altitude].iter().all(|v| v.is_finite()))
                    .map(|w| {
                        let (e, n) = to_east_north(&self.frame, w.latitude, w.longitude, w.altitude);
                        (e, n, w.altitude)
                    })
                    .collect();
                let count = route.len();
                self.host.borrow_mut().route = route;
                let data = Value::object([
                    ("curID", Value::from(f64::from(r.cur_id))),
                    ("count", Value::from(count as f64)),
                ]);
                self.deliver("updateRoute", data, now, out);
            }
            Message::OperatorOverride(o) => {
                let command = match o.command {
                    types::OverrideCommandEnum::Abort => "abort",
                    types::OverrideCommandEnum::ReturnHome => "returnHome",
                    types::OverrideCommandEnum::Unknown(_) => {
                        self.note(now, "ignored unknown operator override".into());
                        return;
                    }
                };
                self.deliver(
                    "operatorOverride",
                    Value::object([("command", Value::from(command))]),
                    now,
                    out,
                );
            }
            Message::CriticalFailure(f) => {
                self.health = types::HealthEnum::Critical;
                self.deliver(
                    "criticalFailure",
                    Value::object([("reason", Value::from(f.reason.as_str()))]),
                    now,
                    out,
                );
            }
            Message::MissionEvent(e) if e.kind == types::MissionEventEnum::Landed => {
                self.deliver("landed", Value::Undefined, now, out)
            }
            _ => {}
        }
    }

    fn step(&mut self, now: SimTime, out: &mut Vec<Message>) {
        self.ensure_started(now, out);
        let outputs = self.interp.advance_to(Time::from_micros(now.micros()));
        self.process(outputs, now, out);
        if !self.ready_sent && now.as_secs_f64() + 1e-9 >= SELF_TEST_S {
            self.ready_sent = true;
            self.deliver("systemReady", Value::Undefined, now, out);
        }
        if now.micros() >= self.next_status {
            self.next_status = (now.micros() / self.status_period + 1) * self.status_period;
            out.push(Message::UavStatus(self.status()));
        }
    }

    fn drain_log(&mut self) -> Vec<LogLine> {
        std::mem::take(&mut self.log)
    }

    fn save_state(&self) -> Result<Vec<u8>, StateError> {
        let interp = self
            .interp
            .snapshot()
            .map_err(|e| StateError::Unsaveable { component: NAME.into(), reason: e.to_string() })?;
        let saved = Saved {
            interp,
            host: self.host.borrow().memory(),
            started: self.started,
            ready_sent: self.ready_sent,
            shutdown_sent: self.shutdown_sent,
            next_status: self.next_status,
            leaf: self.leaf.clone(),
            position: SavedMessage::of(&Message::PositionUpdate(self.position.clone())),
            fuel: self.fuel,
            health: self.health.to_raw(),
            release_leg: self.release_leg.as_ref().map(SavedWaypoint::of),
            altitude_floor: self.altitude_floor,
            obstacle_side: self.obstacle_side,
            state_log: self.state_log.clone(),
            log: self.log.clone(),
            engine_running: self.engine_running,
            engine_off_commanded: self.engine_off_commanded,
            progress: self.progress.clone(),
        };
        state::seal(NAME, &saved)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let s: Saved = state::open(NAME, bytes)?;
        let position = state::restore_as(NAME, &s.position, |m| match m {
            Message::PositionUpdate(p) => Some(p),
            _ => None,
        })?;
        let release_leg = s.release_leg.map(|w| w.restore(NAME)).transpose()?;
        self.interp.restore(s.interp).map_err(|e| StateError::mismatch(NAME, e))?;
        self.host.borrow_mut().set_memory(s.host);
        self.started = s.started;
        self.ready_sent = s.ready_sent;
        self.shutdown_sent = s.shutdown_sent;
        self.next_status = s.next_status;
        self.leaf = s.leaf;
        self.position = position;
        self.fuel = s.fuel;
        self.health = types::HealthEnum::from_raw(s.health);
        self.release_leg = release_leg;
        self.altitude_floor = s.altitude_floor;
        self.obstacle_side = s.obstacle_side;
        self.state_log = s.state_log;
        self.log = s.log;
        self.engine_running = s.engine_running;
        self.engine_off_commanded = s.engine_off_commanded;
        self.progress = s.progress;
        Ok(())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// The saved state of the sequencer: the interpreter's session, the host's memory and the
/// component's own bookkeeping. The chart, its functions and targets come from the scenario.
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    interp: Snapshot,
    host: HostMemory,
    started: bool,
    ready_sent: bool,
    shutdown_sent: bool,
    next_status: i64,
    leaf: String,
    position: SavedMessage,
    fuel: f64,
    health: u8,
    release_leg: Option<SavedWaypoint>,
    altitude_floor: Option<f64>,
    obstacle_side: f64,
    state_log: Vec<TransitionRecord>,
    log: Vec<LogLine>,
    engine_running: bool,
    engine_off_commanded: bool,
    progress: Option<ProgressWindow>,
}
