//! The autopilot (Controller layer): SBED's flight commands in, airframe setpoints out.
//!
//! Commands arrive as FOM records (waypoints in latitude/longitude) and are engaged on the
//! guidance model in the local frame. Every step it publishes the setpoints, a position
//! update for the sequencer and the planner, and — once per waypoint — `WaypointReached`.
//! While orbiting it keeps watching the last commanded waypoint, so a waypoint passed during
//! the orbit is still reported (thesis scenario 5: the plan advances, the orbit goes on).

use std::any::Any;
use std::collections::BTreeSet;

use nalgebra::{Point3, Vector2};

use super::{BuildError, geo_frame, model_state, state_is_finite, to_east_north, to_lat_lon};
use crate::component::{Component, Layer, LogLine, SimTime};
use crate::messages::{Message, MessageKind, interactions, objects, types};
use crate::models::{
    AircraftState, Autopilot, AutopilotGuidance, GeoFrame, Mode, OrbitDirection, Vertical, Waypoint,
};
use crate::scenario::Scenario;
use crate::state::{self, SavedMessage, StateError};

const NAME: &str = "autopilot";

/// A climb "to" an altitude aims this far above it: the altitude response is a first-order
/// lag, which would otherwise approach the target forever and never satisfy `>=`.
const ARRIVAL_MARGIN_M: f64 = 1.0;

/// Orbits are flown at least this factor above the minimum turn radius, so the guidance keeps
/// some bank in hand to correct radial errors instead of sitting on the bank limit.
const ORBIT_RADIUS_FACTOR: f64 = 1.05;

/// Controller component wrapping the guidance model.
pub struct AutopilotComponent {
    autopilot: Autopilot,
    frame: GeoFrame,
    acceptance_radius: f64,
    max_climb_rate: f64,
    state: Option<AircraftState>,
    /// Latitude and longitude the aircraft reported with `state`: the aircraft computes
    /// them from the same position in the same frame, so the positionUpdate reuses them
    /// instead of converting again. Not saved: after a restore they are recomputed.
    reported_fix: Option<(f64, f64)>,
    /// A command that came before the first aircraft state; engaged as soon as one arrives.
    pending: Option<Message>,
    /// Target altitude and climb rate of a wings-level climb or an orbit.
    climb: Option<(f64, f64)>,
    /// The last commanded waypoint (id, ENU), for reports during an orbit.
    target: Option<(i32, Point3<f64>)>,
    reported: BTreeSet<i32>,
    log: Vec<LogLine>,
}

impl AutopilotComponent {
    pub fn new(scenario: &Scenario) -> Result<Self, BuildError> {
        let autopilot =
            Autopilot::new(scenario.autopilot.clone()).map_err(|e| BuildError::invalid(NAME, e))?;
        Ok(AutopilotComponent {
            autopilot,
            frame: geo_frame(scenario, NAME)?,
            acceptance_radius: scenario.autopilot.acceptance_radius,
            max_climb_rate: scenario.aircraft.max_climb_rate,
            state: None,
            reported_fix: None,
            pending: None,
            climb: None,
            target: None,
            reported: BTreeSet::new(),
            log: Vec::new(),
        })
    }

    /// The guidance model (engaged mode, minimum turn radius).
    pub fn autopilot(&self) -> &Autopilot {
        &self.autopilot
    }

    fn note(&mut self, now: SimTime, text: String) {
        self.log.push(LogLine { time: now, source: NAME.into(), text, json: None });
    }

    fn enu(&self, w: &types::Waypoint) -> (Point3<f64>, Point3<f64>) {
        let (e, n) = to_east_north(&self.frame, w.latitude, w.longitude, w.altitude);
        let (se, sn) = to_east_north(&self.frame, w.start_latitude, w.start_longitude, w.altitude);
        (Point3::new(e, n, w.altitude), Point3::new(se, sn, w.altitude))
    }

    fn model_waypoint(&mut self, w: &types::Waypoint, now: SimTime) -> Option<Waypoint> {
        let numbers = [w.latitude, w.longitude, w.altitude, w.speed, w.start_latitude, w.start_longitude];
        if !numbers.iter().all(|v| v.is_finite()) {
            self.note(now, format!("ignored waypoint {} with non-finite fields", w.id));
            return None;
        }
        let Ok(id) = u32::try_from(w.id) else {
            self.note(now, format!("ignored waypoint with negative id {}", w.id));
            return None;
        };
        let (end, _) = self.enu(w);
        Some(Waypoint { id, position: end })
    }

    /// Engages a flight command; needs the aircraft state.
    fn engage(&mut self, msg: &Message, now: SimTime) {
        let Some(state) = self.state.clone() else {
            self.pending = Some(msg.clone());
            return;
        };
        let mode = match msg {
            Message::FlyDirect(c) => self.direct_or_leg(&c.target, false, now),
            Message::FlyLeg(c) => self.direct_or_leg(&c.target, true, now),
            Message::FlyOrbit(c) => self.orbit(c, &state, now),
            Message::WingsLevel(c) => {
                if !(c.climb_rate.is_finite() && c.target_altitude.is_finite()) {
                    self.note(now, "ignored wingsLevel with non-finite values".into());
                    return;
                }
                self.climb = Some((c.target_altitude + ARRIVAL_MARGIN_M, c.climb_rate.abs()));
                Some(Mode::WingsLevel { heading: None, vertical: Vertical::ClimbRate(c.climb_rate) })
            }
            _ => None,
        };
        let Some(mode) = mode else { return };
        if let Err(e) = self.autopilot.engage(mode, &state) {
            self.note(now, format!("cannot engage {mode:?}: {e}"));
        }
    }

    fn direct_or_leg(&mut self, w: &types::Waypoint, leg: bool, now: SimTime) -> Option<Mode> {
        let waypoint = self.model_waypoint(w, now)?;
        let (_, start) = self.enu(w);
        self.autopilot.set_airspeed(w.speed);
        self.target = Some((w.id, waypoint.position));
        self.climb = None;
        // A leg whose start is its end (no track given) is flown direct.
        let has_track = (waypoint.position - start).xy().norm() > 1e-6;
        Some(if leg && has_track {
            Mode::FlyLeg { start, end: waypoint }
        } else {
            Mode::FlyDirect { waypoint }
        })
    }

    fn orbit(&mut self, c: &interactions::FlyOrbit, state: &AircraftState, now: SimTime) -> Option<Mode> {
        let numbers = [c.center_latitude, c.center_longitude, c.radius, c.climb_rate, c.target_altitude];
        if !numbers.iter().all(|v| v.is_finite()) {
            self.note(now, "ignored flyOrbit with non-finite values".into());
            return None;
        }
        let min = self.autopilot.min_turn_radius() * ORBIT_RADIUS_FACTOR;
        let radius = c.radius.max(min);
        if radius > c.radius {
            self.note(now, format!("orbit radius {:.1} m raised to {:.1} m (turn limit)", c.radius, radius));
        }
        let direction = match c.direction {
            types::OrbitDirectionEnum::CounterClockwise => OrbitDirection::CounterClockwise,
            _ => OrbitDirection::Clockwise,
        };
        let centre = if c.center_latitude == 0.0 && c.center_longitude == 0.0 {
            // The sender does not know where the aircraft is: circle the point one radius
            // abeam, on the side of the turn, so the orbit starts where the aircraft is.
            let side = match direction {
                OrbitDirection::Clockwise => std::f64::consts::FRAC_PI_2,
                OrbitDirection::CounterClockwise => -std::f64::consts::FRAC_PI_2,
            };
            let bearing = state.heading + side;
            let p = state.position.xy() + Vector2::new(bearing.sin(), bearing.cos()) * radius;
            Point3::new(p.x, p.y, state.position.z)
        } else {
            let (e, n) = to_east_north(&self.frame, c.center_latitude, c.center_longitude, state.position.z);
            Point3::new(e, n, state.position.z)
        };
        self.climb = Some((c.target_altitude + ARRIVAL_MARGIN_M, c.climb_rate.abs()));
        Some(Mode::FlyOrbit { centre, radius, direction, vertical: Vertical::ClimbRate(c.climb_rate) })
    }

    fn position_update(&self, s: &AircraftState) -> objects::PositionUpdate {
        let (latitude, longitude) = match self.reported_fix {
            Some(fix) => fix,
            None => to_lat_lon(&self.frame, s.position.x, s.position.y, s.position.z),
        };
        objects::PositionUpdate {
            latitude,
            longitude,
            altitude: s.position.z,
            heading: s.heading.to_degrees().rem_euclid(360.0),
            ground_speed: s.ground_speed(),
            track: s.course().to_degrees().rem_euclid(360.0),
            east: s.position.x,
            north: s.position.y,
            ..Default::default()
        }
    }
}

impl Component for AutopilotComponent {
    fn name(&self) -> &str {
        NAME
    }

    fn layer(&self) -> Layer {
        Layer::Controller
    }

    fn publishes(&self) -> Vec<MessageKind> {
        vec![MessageKind::AutopilotOutput, MessageKind::PositionUpdate, MessageKind::WaypointReached]
    }

    fn subscribes(&self) -> Vec<MessageKind> {
        vec![
            MessageKind::AircraftState,
            MessageKind::FlyDirect,
            MessageKind::FlyLeg,
            MessageKind::FlyOrbit,
            MessageKind::WingsLevel,
        ]
    }

    fn handle(&mut self, msg: &Message, now: SimTime, _out: &mut Vec<Message>) {
        match msg {
            Message::AircraftState(s) if state_is_finite(s) => {
                self.state = Some(model_state(s));
                self.reported_fix = Some((s.latitude, s.longitude));
            }
            Message::AircraftState(_) => {
                self.note(now, "ignored aircraft state with non-finite values".into())
            }
            Message::FlyDirect(_) | Message::FlyLeg(_) | Message::FlyOrbit(_) | Message::WingsLevel(_) => {
                self.engage(msg, now)
            }
            _ => {}
        }
    }

    fn step(&mut self, now: SimTime, out: &mut Vec<Message>) {
        let Some(state) = self.state.clone() else { return };
        if let Some(msg) = self.pending.take() {
            self.engage(&msg, now);
        }
        let update = self.autopilot.update(&state);
        let (altitude, limit) = match update.command.vertical {
            Vertical::Altitude(h) => (h, self.max_climb_rate),
            Vertical::ClimbRate(c) => match self.climb {
                Some((target, rate)) => (target, rate),
                None => (state.position.z + c * 1e3, c.abs()),
            },
        };
        out.push(Message::AutopilotOutput(objects::AutopilotOutput {
            bank_command: update.command.bank.to_degrees(),
            airspeed_command: update.command.airspeed,
            altitude_command: altitude,
            climb_rate_limit: limit,
            ..Default::default()
        }));
        out.push(Message::PositionUpdate(self.position_update(&state)));
        let mut reached = update.reached.and_then(|id| i32::try_from(id).ok());
        if reached.is_none()
            && matches!(self.autopilot.mode(), Mode::FlyOrbit { .. })
            && let Some((id, p)) = self.target
            && (p.xy() - state.position.xy()).norm() < self.acceptance_radius
        {
            reached = Some(id);
        }
        if let Some(id) = reached
            && self.reported.insert(id)
        {
            self.note(now, format!("waypoint {id} reached"));
            out.push(Message::WaypointReached(interactions::WaypointReached { waypoint_id: id }));
        }
    }

    fn drain_log(&mut self) -> Vec<LogLine> {
        std::mem::take(&mut self.log)
    }

    fn save_state(&self) -> Result<Vec<u8>, StateError> {
        let saved = Saved {
            autopilot: self.autopilot.guidance(),
            state: self.state.clone(),
            pending: self.pending.as_ref().map(SavedMessage::of),
            climb: self.climb,
            target: self.target,
            reported: self.reported.clone(),
            log: self.log.clone(),
        };
        state::seal(NAME, &saved)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), StateError> {
        let s: Saved = state::open(NAME, bytes)?;
        let pending = s.pending.map(|m| m.restore(NAME)).transpose()?;
        self.autopilot.set_guidance(s.autopilot);
        self.state = s.state;
        self.reported_fix = None;
        self.pending = pending;
        self.climb = s.climb;
        self.target = s.target;
        self.reported = s.reported;
        self.log = s.log;
        Ok(())
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}

/// The saved state of the autopilot component and its guidance model.
#[derive(serde::Serialize, serde::Deserialize)]
struct Saved {
    autopilot: AutopilotGuidance,
    state: Option<AircraftState>,
    pending: Option<SavedMessage>,
    climb: Option<(f64, f64)>,
    target: Option<(i32, Point3<f64>)>,
    reported: BTreeSet<i32>,
    log: Vec<LogLine>,
}
