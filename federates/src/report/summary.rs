//! The figures a researcher reads first after a run, all computed from the recorded
//! samples (so each can be recomputed from a trajectory file at the step rate).

use std::collections::BTreeMap;
use std::fmt::Write;

use nalgebra::Point3;

use super::Recorder;
use crate::component::{Outcome, SimTime};

/// A leg's track counts as captured once the aircraft is this close to it (m); the
/// approach before capture is the autopilot converging, not a tracking error.
pub const CAPTURE_M: f64 = 5.0;

/// Time spent in one SBED state.
#[derive(Debug, Clone, PartialEq)]
pub struct StateTime {
    pub state: String,
    /// When it was first active (s).
    pub first: f64,
    /// Total time active (s).
    pub seconds: f64,
}

/// Closest approach to one obstacle while airborne.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleApproach {
    pub id: u32,
    pub name: String,
    /// Distance from the aircraft's centre to the obstacle's surface (m; 0 inside).
    pub distance: f64,
    /// When (s).
    pub time: f64,
}

/// The worst cross-track error on one leg flown along a track.
#[derive(Debug, Clone, PartialEq)]
pub struct LegError {
    /// The waypoint ending the leg.
    pub waypoint: u32,
    /// Largest distance from the track after capture (m); `None` if never captured.
    pub worst: Option<f64>,
    /// When the worst error happened (s).
    pub time: f64,
}

/// The run condensed.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    pub outcome: Option<Outcome>,
    /// Logical time the run stopped (s).
    pub end_time: f64,
    /// From leaving the catapult to landing or crashing (or the end of the run) (s).
    pub flight_time: f64,
    /// Length of the ground track (m): the sum of the horizontal segments between samples.
    pub distance: f64,
    pub fuel_start: f64,
    pub fuel_end: f64,
    /// Highest point above home (m).
    pub max_up: f64,
    /// SBED states in the order first entered.
    pub states: Vec<StateTime>,
    /// Every obstacle of the world, by id.
    pub obstacles: Vec<ObstacleApproach>,
    /// Legs flown along a track, in the order flown.
    pub legs: Vec<LegError>,
    /// (published, delivered) per message kind.
    pub messages: BTreeMap<&'static str, (u64, u64)>,
}

impl Summary {
    pub(crate) fn compute(rec: &Recorder, outcome: Option<Outcome>, end_time: SimTime) -> Summary {
        let samples = rec.samples();
        let mut distance = 0.0;
        for w in samples.windows(2) {
            distance += (w[1].east - w[0].east).hypot(w[1].north - w[0].north);
        }
        let airborne = |phase: &str| phase == "flying" || phase == "under_parachute";
        let launch = samples.iter().find(|s| airborne(s.phase)).map(|s| s.time);
        let down = samples.iter().find(|s| s.phase == "landed" || s.phase == "crashed").map(|s| s.time);
        let last = samples.last().map_or(0.0, |s| s.time);
        let flight_time = launch.map_or(0.0, |l| down.unwrap_or(last) - l);

        let mut states: Vec<StateTime> = Vec::new();
        let mut previous = 0.0;
        for s in samples {
            let dt = s.time - previous;
            previous = s.time;
            let name = rec.state_names().get(s.state).map(String::as_str).unwrap_or("");
            if name.is_empty() {
                continue;
            }
            match states.iter_mut().find(|t| t.state == name) {
                Some(t) => t.seconds += dt,
                None => states.push(StateTime { state: name.into(), first: s.time, seconds: dt }),
            }
        }

        let mut obstacles: Vec<ObstacleApproach> = rec
            .world()
            .map(|w| {
                w.obstacles()
                    .iter()
                    .map(|o| ObstacleApproach {
                        id: o.id(),
                        name: o.name().to_string(),
                        distance: f64::INFINITY,
                        time: 0.0,
                    })
                    .collect()
            })
            .unwrap_or_default();
        if let Some(world) = rec.world() {
            for s in samples.iter().filter(|s| airborne(s.phase)) {
                for c in world.clearances_from_point(&Point3::new(s.east, s.north, s.up)) {
                    if let Some(o) = obstacles.iter_mut().find(|o| o.id == c.id)
                        && c.distance < o.distance
                    {
                        o.distance = c.distance;
                        o.time = s.time;
                    }
                }
            }
        }

        let mut legs: Vec<LegError> = Vec::new();
        let mut current: Option<(u32, bool)> = None;
        for s in samples {
            let (Some(xte), Some(id), "leg") = (s.cross_track, s.target, s.mode) else {
                current = None;
                continue;
            };
            if current.map(|(c, _)| c) != Some(id) {
                current = Some((id, false));
                legs.push(LegError { waypoint: id, worst: None, time: s.time });
            }
            let Some((_, captured)) = current.as_mut() else { continue };
            *captured |= xte.abs() <= CAPTURE_M;
            if let (true, Some(leg)) = (*captured, legs.last_mut())
                && leg.worst.is_none_or(|w| xte.abs() > w)
            {
                leg.worst = Some(xte.abs());
                leg.time = s.time;
            }
        }

        let mut messages: BTreeMap<&'static str, (u64, u64)> = BTreeMap::new();
        for (k, n) in rec.published() {
            messages.entry(k).or_default().0 = n;
        }
        for (k, n) in rec.delivered() {
            messages.entry(k).or_default().1 = n;
        }
        Summary {
            outcome,
            end_time: end_time.as_secs_f64(),
            flight_time,
            distance,
            fuel_start: samples.first().map_or(0.0, |s| s.fuel),
            fuel_end: samples.last().map_or(0.0, |s| s.fuel),
            max_up: samples.iter().map(|s| s.up).fold(f64::NEG_INFINITY, f64::max),
            states,
            obstacles,
            legs,
            messages,
        }
    }

    /// The summary as a plain-text table for a terminal or `summary.txt`.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let outcome = match &self.outcome {
            Some(o) => o.to_string(),
            None => format!("none by {:.1} s", self.end_time),
        };
        let _ = writeln!(t, "  outcome          {outcome}");
        let _ = writeln!(t, "  flight time      {:.1} s", self.flight_time);
        let _ = writeln!(t, "  distance         {:.0} m (ground track)", self.distance);
        let _ = writeln!(
            t,
            "  fuel             {:.2} kg used ({:.2} -> {:.2})",
            self.fuel_start - self.fuel_end,
            self.fuel_start,
            self.fuel_end
        );
        let _ = writeln!(t, "  highest          {:.1} m above home", self.max_up);
        let _ = writeln!(t, "\n  {:<28} {:>9} {:>9}", "SBED state", "entered", "time");
        for s in &self.states {
            let _ = writeln!(t, "  {:<28} {:>8.1}s {:>8.1}s", s.state, s.first, s.seconds);
        }
        if !self.obstacles.is_empty() {
            let _ = writeln!(t, "\n  {:<5} {:<24} {:>16} {:>9}", "id", "obstacle", "closest approach", "at");
            for o in &self.obstacles {
                let d = if o.distance.is_finite() { format!("{:.1} m", o.distance) } else { "-".into() };
                let _ = writeln!(t, "  {:<5} {:<24} {:>16} {:>8.1}s", o.id, o.name, d, o.time);
            }
        }
        if !self.legs.is_empty() {
            let _ = writeln!(t, "\n  {:<14} {:>26} {:>9}", "leg to", "worst cross-track (captured)", "at");
            for l in &self.legs {
                let w = l.worst.map_or("not captured".into(), |w| format!("{w:.1} m"));
                let _ = writeln!(t, "  waypoint {:<5} {:>26} {:>8.1}s", l.waypoint, w, l.time);
            }
        }
        let _ = writeln!(t, "\n  {:<20} {:>10} {:>10}", "message", "published", "delivered");
        for (k, (p, d)) in &self.messages {
            let _ = writeln!(t, "  {:<20} {:>10} {:>10}", k, p, d);
        }
        t
    }
}
