//! The aircraft and world models as one testbed component: what X-Plane was in 2008.
//!
//! It steps the airframe at the model's own rate inside each runner step (several sub-steps
//! when the model step is shorter), applies the autopilot's setpoints and the recovery
//! system's actuations, and publishes the true state every step. Crashes and the landing
//! under the parachute are reported once as `MissionEvent`s; the trajectory and the closest
//! approach to every obstacle are kept for tests and reports.

use std::any::Any;
use std::collections::BTreeMap;

use nalgebra::Point3;

use super::{BuildError, component_seed, fom_phase, geo_frame};
use crate::component::{Component, Layer, LogLine, SimTime};
use crate::messages::{Message, MessageKind, interactions, objects, types};
use crate::models::{
    Aircraft, AircraftCommand, AircraftDynamics, AircraftEvent, ClearanceProgress, ClearanceTracker,
    GeoFrame, Geodetic, Hit, HitTarget, Phase, Vertical, World,
};
use crate::scenario::Scenario;
use crate::state::{self, StateError};

const NAME: &str = "aircraft";

/// Height of the catapult rail above the collision sphere's lowest point (m).
pub const RAIL_HEIGHT_M: f64 = 1.0;

/// One sample of the flown path, taken at the end of each runner step.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryPoint {
    pub time: SimTime,
    pub east: f64,
    pub north: f64,
    pub up: f64,
    /// Heading of the nose (degrees clockwise from north).
    pub heading_deg: f64,
    pub phase: types::FlightPhaseEnum,
}

/// The setpoints last received from the autopilot.
#[derive(Debug, Clone, Copy, serde::Serialize, serde::Deserialize)]
struct Setpoint {
    bank: f64,
    airspeed: f64,
    altitude: f64,
    climb_limit: f64,
}

/// Testbed component: airframe + world.
pub struct AircraftComponent {
    aircraft: Aircraft,
    world: World,
    frame: GeoFrame,
    step: f64,
    setpoint: Option<Setpoint>,
    trajectory: Vec<TrajectoryPoint>,
    clearance: ClearanceTracker,
    reported_end: bool,
    log: Vec<LogLine>,
    /// The position last published and its geodetic form: a recorder sampling the same
    /// step reads it instead of converting again.
    fix: Option<(Point3<f64>, Geodetic)>,
}

impl AircraftComponent {
    pub fn new(scenario: &Scenario) -> Result<Self, BuildError> {
        let world = World::new(&scenario.world, component_seed(scenario.seed, "world"))
            .map_err(|e| BuildError::invalid(NAME, e))?;
        let site = scenario.launch;
        // The rail holds the aircraft clear of the ground: its collision sphere must not touch
        // the terrain the moment it leaves the rail.
        let rail = world.terrain().height_at(site.east, site.north)
            + scenario.aircraft.collision_radius.max(0.0)
            + RAIL_HEIGHT_M;
        let aircraft = Aircraft::new(
            scenario.aircraft.clone(),
            Point3::new(site.east, site.north, rail),
            site.heading.to_radians(),
        )
        .map_err(|e| BuildError::invalid(NAME, e))?;
        let clearance = ClearanceTracker::new(&world);
        Ok(AircraftComponent {
            aircraft,
            world,
            frame: geo_frame(scenario, NAME)?,
            step: scenario.run.step,
            setpoint: None,
            trajectory: Vec::new(),
            clearance,
            reported_end: false,
            log: Vec::new(),
            fix: None,
        })
    }

    /// The flown path, one point per runner step.
    pub fn trajectory(&self) -> &[TrajectoryPoint] {
        &self.trajectory
    }

    /// Closest approach (m, to the surface) to each obstacle id while flying, to within
    /// [`crate::models::CLEARANCE_TOLERANCE`]; infinite if the aircraft never flew.
    pub fn min_clearance(&self) -> &BTreeMap<u32, f64> {
        self.clearance.by_id()
    }

    /// The airframe model (state, parameters).
    pub fn aircraft(&self) -> &Aircraft {
        &self.aircraft
    }

    /// Latitude, longitude and ellipsoid height of the aircraft as last published, while
    /// it has not moved since (`None` before the first step).
    pub fn geodetic(&self) -> Option<&Geodetic> {
        let now = self.aircraft.state().position;
        self.fix.as_ref().filter(|(p, _)| *p == now).map(|(_, g)| g)
    }

    /// The world model.
    pub fn world(&self) -> &World {
        &self.world
    }

    fn note(&mut self, now: SimTime, text: String) {
        self.log.push(LogLine { time: now, source: NAME.into(), text, json: None });
    }

    /// The airframe command for the current altitude: the autopilot gives a target altitude
    /// and the climb-rate limit for reaching it; the model's own altitude lag does the rest.
    fn command(&self) -> Option<AircraftCommand> {
        let s = self.setpoint?;
        let z = self.aircraft.state().position.z;
        let tau = self.aircraft.params().altitude_tau.max(self.aircraft.dt());
        let limit = if s.climb_limit > 0.0 { s.climb_limit } else { f64::INFINITY };
        let rate = ((s.altitude - z) / tau).clamp(-limit, limit);
        Some(AircraftCommand { bank: s.bank, airspeed: s.airspeed, vertical: Vertical::ClimbRate(rate) })
    }

    fn state_message(&self, fix: &Geodetic) -> objects::AircraftState {
        let s = self.aircraft.state();
        let (latitude, longitude) = (fix.lat_deg, fix.lon_deg);
        objects::AircraftState {
            position: types::LocalPosition { east: s.position.x, north: s.position.y, up: s.position.z },
            latitude,
            longitude,
            heading: s.heading.to_degrees(),
            track: s.course().to_degrees(),
            airspeed: s.airspeed,
            ground_speed: s.ground_speed(),
            climb_rate: s.ground_velocity.z,
            bank: s.bank.to_degrees(),
            fuel: s.fuel,
            phase: fom_phase(&s.phase),
            engine_on: s.engine_on,
            ..Default::default()
        }
    }

    fn crash_detail(hit: &Hit) -> String {
        let p = hit.point;
        match &hit.target {
            HitTarget::Obstacle { id, name } => {
                format!("hit {name} (id {id}) at {:.1},{:.1},{:.1}", p.x, p.y, p.z)
            }
            HitTarget::Ground => format!("ground impact at {:.1},{:.1},{:.1}", p.x, p.y, p.z),
        }
    }

    fn track_clearance(&mut self) {
        if self.aircraft.state().phase != Phase::Flying
            && self.aircraft.state().phase != Phase::UnderParachute
        {
            return;
        }
        self.clearance.observe(&self.world, &self.aircraft.state().position);
    }
}

impl Component for AircraftComponent {
    fn name(&self) -> &str {
        NAME
    }

    fn layer(&self) -> Layer {
        Layer::Testbed
    }

    fn publishes(&self) -> Vec<MessageKind> {
        vec![MessageKind::AircraftState, MessageKind::MissionEvent]
    }

    fn subscribes(&self) -> Vec<MessageKind> {
        vec![MessageKind::AutopilotOutput, MessageKind::Launch, MessageKind::RecoveryActuation]
    }

    fn handle(&mut self, msg: &Message, now: SimTime, _out: &mut Vec<Message>) {
        match msg {
            Message::AutopilotOutput(a) => {
                let values = [a.bank_command, a.airspeed_command, a.altitude_command, a.climb_rate_limit];
                if values.iter().all(|v| v.is_finite()) {
                    self.setpoint = Some(Setpoint {
                        bank: a.bank_command.to_radians(),
                        airspeed: a.airspeed_command,
                        altitude: a.altitude_command,
                        climb_limit: a.climb_rate_limit,
                    });
                } else {
                    self.note(now, format!("ignored autopilot output with non-finite values {values:?}"));
                }
            }
            Message::Launch(_) => {
                if matches!(self.aircraft.state().phase, Phase::OnCatapult { launched: false, .. }) {
                    self.aircraft.launch();
                    self.note(now, "catapult fired".into());
                }
            }
            Message::RecoveryActuation(r) => {
                if r.engine_cut && self.aircraft.state().engine_on {
                    self.aircraft.cut_engine();
                    self.note(now, "engine cut".into());
                }
                if r.parachute_deployed && self.aircraft.state().phase == Phase::Flying {
                    self.aircraft.deploy_parachute();
                    self.note(now, "parachute deployed".into());
                }
            }
            _ => {}
        }
    }

    fn step(&mut self, now: SimTime, out: &mut Vec<Message>) {
        let end = now.as_secs_f64() + self.step;
        let dt = self.aircraft.dt();
        // Sub-step until the model clock reaches the end of this runner step; half a model
        // step of slack keeps float rounding from adding or dropping one.
        while self.aircraft.time() + 0.5 * dt <= end {
            if let Some(cmd) = self.command() {
                self.aircraft.command(cmd);
            }
            let event = self.aircraft.step(&self.world);
            self.track_clearance();
            match event {
                Some(AircraftEvent::Crashed(hit)) if !self.reported_end => {
                    let detail = Self::crash_detail(&hit);
                    self.note(now, format!("crashed: {detail}"));
                    out.push(Message::MissionEvent(interactions::MissionEvent {
                        kind: types::MissionEventEnum::Crashed,
                        detail,
                    }));
                    self.reported_end = true;
                }
                Some(AircraftEvent::Landed) if !self.reported_end => {
                    let p = self.aircraft.state().position;
                    let detail = format!("landed under the parachute at {:.1},{:.1},{:.1}", p.x, p.y, p.z);
                    self.note(now, detail.clone());
                    out.push(Message::MissionEvent(interactions::MissionEvent {
                        kind: types::MissionEventEnum::Landed,
                        detail,
                    }));
                    self.reported_end = true;
                }
                Some(AircraftEvent::LaunchComplete) => self.note(now, "left the catapult rail".into()),
                Some(AircraftEvent::FuelExhausted) => self.note(now, "fuel exhausted, engine stopped".into()),
                _ => {}
            }
        }
        let s = self.aircraft.state();
        self.trajectory.push(TrajectoryPoint {
            time: now,
            east: s.position.x,
            north: s.position.y,
            up: s.position.z,
            heading_deg: s.heading.to_degrees(),
            phase: fom_phase(&s.phase),
        });
        let fix = self.frame.to_geodetic(&s.position);
        let msg = self.state_message(&fix);
        self.fix = Some((s.position, fix));
        out.push(Message::AircraftState(msg));
    }

    fn drain_log(&mut self) -> Vec<LogLine> {
        std::mem::take(&mut self.log)
    }

    fn save_state(&self) -> Result<Vec<u8>, StateError> {
        let trajectory = self.trajectory.iter().map(SavedPoint::of).collect();
        state::seal(
            NAME,
            &Saved {
                aircraft: self.aircraft.dynamics(),
                setpoint: self.setpoint,
                trajectory,
                clearance: self.clearance.progress(),
                reported_end: self.reported_end,
                log: self.log.clone(),
            },
        )
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let s: Saved = state::open(NAME, bytes)?;
        let mut clearance = self.clearance.clone();
        clearance.set_progress(s.clearance).map_err(|e| StateError::mismatch(NAME, e))?;
        self.clearance = clearance;
        self.aircraft.set_dynamics(s.aircraft);
        self.setpoint = s.setpoint;
        self.trajectory = s.trajectory.into_iter().map(SavedPoint::restore).collect();
        self.reported_end = s.reported_end;
        self.log = s.log;
        Ok(())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// The saved state of the testbed: the airframe's dynamics and what the run has recorded.
/// The world is rebuilt from the scenario: nothing in it changes while flying.
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    aircraft: AircraftDynamics,
    setpoint: Option<Setpoint>,
    trajectory: Vec<SavedPoint>,
    clearance: ClearanceProgress,
    reported_end: bool,
    log: Vec<LogLine>,
}

/// A trajectory point with its FOM phase as the wire value.
#[derive(serde::Serialize, serde::Deserialize)]
struct SavedPoint {
    time: SimTime,
    east: f64,
    north: f64,
    up: f64,
    heading_deg: f64,
    phase: u8,
}

impl SavedPoint {
    fn of(p: &TrajectoryPoint) -> SavedPoint {
        SavedPoint {
            time: p.time,
            east: p.east,
            north: p.north,
            up: p.up,
            heading_deg: p.heading_deg,
            phase: p.phase.to_raw(),
        }
    }

    fn restore(self) -> TrajectoryPoint {
        TrajectoryPoint {
            time: self.time,
            east: self.east,
            north: self.north,
            up: self.up,
            heading_deg: self.heading_deg,
            phase: types::FlightPhaseEnum::from_raw(self.phase),
        }
    }
}
