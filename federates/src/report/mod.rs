//! What a run leaves to look at: a [`Recorder`] watches the run through the runner's
//! [`Observer`] hook, then [`Summary`] condenses it into the figures a researcher checks
//! first, and the writers turn it into files (trajectory CSV and JSON lines, message trace,
//! an SVG picture, KML and GeoJSON for Google Earth and QGIS).
//!
//! The recorder keeps one [`Sample`] per runner step; files are written at a chosen rate
//! from those samples, and every summary figure is computed from them, so each figure can
//! be recomputed from a trajectory file written at the step rate.

mod files;
mod geo;
mod plot;
mod summary;

pub use files::{TRAJECTORY_COLUMNS, write_trace, write_trajectory_csv, write_trajectory_jsonl};
pub use geo::{geojson, kml};
pub use plot::{state_colour, svg};
pub use summary::{LegError, ObstacleApproach, StateTime, Summary};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::Point3;

use crate::component::{LogLine, Outcome, SimTime};
use crate::components::{AircraftComponent, SbedComponent};
use crate::flight_plan::PlanWaypoint;
use crate::messages::{Message, MessageKind};
use crate::models::{GeoFrame, Geodetic, Mode, Phase, World};
use crate::runner::{Observer, StepView};
use crate::scenario::Scenario;

/// A report could not be built or written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("the scenario's world or frame is invalid: {0}")]
    Scenario(String),
    #[error("drawing {path}: {message}")]
    Plot { path: PathBuf, message: String },
}

impl ReportError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> ReportError {
        ReportError::Io { path: path.to_path_buf(), source }
    }
}

/// The aircraft and the sequencer at the end of one runner step.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Logical time the state holds at (s): the end of the step.
    pub time: f64,
    /// Position (m, local east-north-up from home).
    pub east: f64,
    pub north: f64,
    pub up: f64,
    /// WGS-84 latitude and longitude (degrees) and altitude above the ellipsoid (m).
    pub latitude: f64,
    pub longitude: f64,
    pub altitude: f64,
    /// Terrain height under the aircraft (m above home).
    pub terrain: f64,
    /// Attitude (degrees): heading of the nose, bank, flight-path angle.
    pub heading: f64,
    pub bank: f64,
    pub pitch: f64,
    /// Speeds (m/s).
    pub airspeed: f64,
    pub ground_speed: f64,
    pub climb_rate: f64,
    /// Fuel left (kg).
    pub fuel: f64,
    pub phase: &'static str,
    /// Index into [`Recorder::state_names`]: the SBED leaf state.
    pub state: usize,
    /// Autopilot mode: `wings_level`, `direct`, `leg` or `orbit`.
    pub mode: &'static str,
    /// The waypoint the autopilot flies to (direct or leg).
    pub target: Option<u32>,
    /// Signed distance from the leg's track (m, right of track positive) while on a leg.
    pub cross_track: Option<f64>,
}

/// Where and how big the sequencer's safety zones were when it entered an orbit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitEntry {
    pub time: f64,
    /// Aircraft position at the entry (m, ENU): the OFZ and OAZ are centred on it.
    pub east: f64,
    pub north: f64,
    /// Obstacle-free zone radius (2 R_min) and obstacle-avoidance zone radius (m).
    pub ofz: f64,
    pub oaz: f64,
}

/// One message event of the trace.
#[derive(Debug, Clone, PartialEq)]
pub struct TraceEntry {
    pub time: SimTime,
    /// `true` for a publication by `component`, `false` for a delivery to it (deliveries
    /// are traced for interactions only).
    pub published: bool,
    pub component: String,
    pub kind: &'static str,
    /// The message content (`Debug` form) of interactions; objects, sent every step, carry
    /// only their kind so the trace stays a readable size.
    pub content: Option<String>,
}

/// Watches a run and keeps what a report needs. Give it to the runner as
/// `RunOptions::observer`, then call [`Recorder::finish`] with the run's outcome.
pub struct Recorder {
    name: String,
    frame: GeoFrame,
    world: Option<World>,
    samples: Vec<Sample>,
    state_names: Vec<String>,
    orbits: Vec<OrbitEntry>,
    plan: Vec<PlanWaypoint>,
    /// Counts per kind, indexed as `MessageKind::ALL` (every message passes here: no map).
    published: Vec<u64>,
    delivered: Vec<u64>,
    trace: Option<Vec<TraceEntry>>,
    crash: Option<(f64, f64, f64)>,
    temporary: Vec<[f64; 3]>,
}

impl Recorder {
    /// A recorder for a run of `scenario`; `trace` keeps every message event as well.
    pub fn new(scenario: &Scenario, trace: bool) -> Result<Recorder, ReportError> {
        let h = scenario.home;
        let frame = GeoFrame::new(Geodetic::new(h.latitude, h.longitude, h.altitude))
            .map_err(|e| ReportError::Scenario(e.to_string()))?;
        let plan = scenario.flight_plan().map_err(|e| ReportError::Scenario(e.to_string()))?;
        Ok(Recorder {
            name: scenario.name.clone(),
            frame,
            world: None,
            samples: Vec::new(),
            state_names: Vec::new(),
            orbits: Vec::new(),
            plan: plan.waypoints().to_vec(),
            published: vec![0; MessageKind::ALL.len()],
            delivered: vec![0; MessageKind::ALL.len()],
            trace: trace.then(Vec::new),
            crash: None,
            temporary: Vec::new(),
        })
    }

    /// One sample per runner step, in time order.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// The SBED states in the order they were first seen; [`Sample::state`] indexes this.
    pub fn state_names(&self) -> &[String] {
        &self.state_names
    }

    /// Every orbit entry with its OFZ and OAZ.
    pub fn orbits(&self) -> &[OrbitEntry] {
        &self.orbits
    }

    /// The message events, when the recorder was made with `trace`.
    pub fn trace(&self) -> &[TraceEntry] {
        self.trace.as_deref().unwrap_or_default()
    }

    /// Messages published per kind.
    pub fn published(&self) -> BTreeMap<&'static str, u64> {
        by_name(&self.published)
    }

    /// Messages delivered per kind (one per subscriber).
    pub fn delivered(&self) -> BTreeMap<&'static str, u64> {
        by_name(&self.delivered)
    }

    /// Every temporary waypoint the planner sent (m, ENU: east, north, altitude).
    pub fn temporary_waypoints(&self) -> &[[f64; 3]] {
        &self.temporary
    }

    /// The world the aircraft flew in (obstacles, terrain), once the run has started.
    pub fn world(&self) -> Option<&World> {
        self.world.as_ref()
    }

    /// The local frame (home).
    pub fn frame(&self) -> &GeoFrame {
        &self.frame
    }

    fn state_index(&mut self, name: &str) -> usize {
        match self.state_names.iter().position(|s| s == name) {
            Some(i) => i,
            None => {
                self.state_names.push(name.to_string());
                self.state_names.len() - 1
            }
        }
    }

    /// Ends the recording: the summary with the run's outcome, and everything the writers
    /// need.
    pub fn finish(self, outcome: Option<Outcome>, end_time: SimTime, log: &[LogLine]) -> Report {
        let summary = Summary::compute(&self, outcome.clone(), end_time);
        Report { recorder: self, summary, state_log: log.to_vec() }
    }
}

fn mode_of(mode: &Mode) -> (&'static str, Option<u32>) {
    match mode {
        Mode::WingsLevel { .. } => ("wings_level", None),
        Mode::FlyDirect { waypoint } => ("direct", Some(waypoint.id)),
        Mode::FlyLeg { end, .. } => ("leg", Some(end.id)),
        Mode::FlyOrbit { .. } => ("orbit", None),
    }
}

fn phase_name(phase: &Phase) -> &'static str {
    match phase {
        Phase::OnCatapult { .. } => "on_catapult",
        Phase::Flying => "flying",
        Phase::UnderParachute => "under_parachute",
        Phase::Landed => "landed",
        Phase::Crashed(_) => "crashed",
    }
}

/// Signed distance of `p` from the line through `a` and `b` (right of a→b positive).
fn cross_track(a: &Point3<f64>, b: &Point3<f64>, p: &Point3<f64>) -> Option<f64> {
    let d = (b - a).xy();
    let len = d.norm();
    if len < 1e-6 {
        return None;
    }
    let r = (p - a).xy();
    Some((d.y * r.x - d.x * r.y) / len)
}

/// One more message of `kind` in a table indexed as `MessageKind::ALL`.
fn count(table: &mut [u64], kind: MessageKind) {
    // The enum's variants are declared in the order of `ALL`, so its discriminant indexes it.
    if let Some(n) = table.get_mut(kind as usize) {
        *n += 1;
    }
}

/// The kinds that were counted at least once, by name.
fn by_name(table: &[u64]) -> BTreeMap<&'static str, u64> {
    MessageKind::ALL.iter().zip(table).filter(|(_, n)| **n > 0).map(|(k, n)| (k.name(), *n)).collect()
}

impl Observer for Recorder {
    fn on_publish(&mut self, time: SimTime, sender: &str, msg: &Message) {
        let kind = msg.kind();
        count(&mut self.published, kind);
        if let Message::UpdateRoute(r) = msg {
            let home = self.frame.home().alt_m;
            for w in &r.waypoints {
                let p = self.frame.to_enu(&Geodetic::new(w.latitude, w.longitude, home + w.altitude));
                if [p.x, p.y, w.altitude].iter().all(|v| v.is_finite()) {
                    self.temporary.push([p.x, p.y, w.altitude]);
                }
            }
        }
        if let Some(trace) = &mut self.trace {
            let content =
                (kind.class_kind() == crate::messages::ClassKind::Interaction).then(|| format!("{msg:?}"));
            trace.push(TraceEntry {
                time,
                published: true,
                component: sender.into(),
                kind: kind.name(),
                content,
            });
        }
    }

    fn on_deliver(&mut self, time: SimTime, receiver: &str, msg: &Message) {
        count(&mut self.delivered, msg.kind());
        // Object updates reach every subscriber every step: their publication is traced,
        // their deliveries would only multiply the file.
        let interaction = msg.kind().class_kind() == crate::messages::ClassKind::Interaction;
        if let (Some(trace), true) = (&mut self.trace, interaction) {
            trace.push(TraceEntry {
                time,
                published: false,
                component: receiver.into(),
                kind: msg.kind().name(),
                content: None,
            });
        }
    }

    fn on_step(&mut self, view: &StepView<'_>) {
        let Some(aircraft) = view.component::<AircraftComponent>() else { return };
        if self.world.is_none() {
            self.world = Some(aircraft.world().clone());
        }
        let s = aircraft.aircraft().state();
        let name = view.sbed_state().unwrap_or("");
        let state = self.state_index(name);
        let (mode, target) = view.autopilot_mode().map(mode_of).unwrap_or(("", None));
        let cross = match view.autopilot_mode() {
            Some(Mode::FlyLeg { start, end }) => cross_track(start, &end.position, &s.position),
            _ => None,
        };
        let time = (view.time.micros() + view.step.micros()) as f64 / 1e6;
        let entered_orbit = name == "Orbit"
            && self
                .samples
                .last()
                .is_none_or(|p| self.state_names.get(p.state).map(String::as_str) != Some("Orbit"));
        if entered_orbit && let Some(sbed) = view.component::<SbedComponent>() {
            let var = |n: &str| sbed.interpreter().get_var(n).and_then(|v| v.as_f64()).unwrap_or(0.0);
            self.orbits.push(OrbitEntry {
                time,
                east: s.position.x,
                north: s.position.y,
                ofz: var("ofz"),
                oaz: var("oaz"),
            });
        }
        if let (Phase::Crashed(hit), None) = (&s.phase, self.crash) {
            self.crash = Some((hit.point.x, hit.point.y, hit.point.z));
        }
        // The aircraft converted this very position when it published it.
        let g = aircraft.geodetic().copied().unwrap_or_else(|| self.frame.to_geodetic(&s.position));
        let terrain = self.world.as_ref().map_or(0.0, |w| w.terrain().height_at(s.position.x, s.position.y));
        self.samples.push(Sample {
            time,
            east: s.position.x,
            north: s.position.y,
            up: s.position.z,
            latitude: g.lat_deg,
            longitude: g.lon_deg,
            altitude: g.alt_m,
            terrain,
            heading: s.heading.to_degrees().rem_euclid(360.0),
            bank: s.bank.to_degrees(),
            pitch: s.flight_path_angle.to_degrees(),
            airspeed: s.airspeed,
            ground_speed: s.ground_speed(),
            climb_rate: s.ground_velocity.z,
            fuel: s.fuel,
            phase: phase_name(&s.phase),
            state,
            mode,
            target,
            cross_track: cross,
        });
    }
}

/// A finished recording with its summary: what `cb3a run --out` writes.
pub struct Report {
    pub recorder: Recorder,
    pub summary: Summary,
    pub state_log: Vec<LogLine>,
}

/// Names of the files [`Report::write_all`] writes, relative to its directory.
pub const FILES: &[&str] = &[
    "summary.txt",
    "state-log.txt",
    "state-log.jsonl",
    "trajectory.csv",
    "trajectory.jsonl",
    "messages.jsonl",
    "overview.svg",
    "flight.kml",
    "flight.geojson",
];

impl Report {
    /// A one-line title: scenario and outcome.
    pub fn summary_title(&self) -> String {
        match &self.summary.outcome {
            Some(o) => format!("{}: {o}", self.recorder.name),
            None => format!("{}: no outcome by {:.1} s", self.recorder.name, self.summary.end_time),
        }
    }

    /// The planned waypoints (the scenario's plan).
    pub fn plan(&self) -> &[PlanWaypoint] {
        &self.recorder.plan
    }

    /// The crash point (m, ENU), if the aircraft crashed.
    pub fn crash(&self) -> Option<(f64, f64, f64)> {
        self.recorder.crash
    }

    /// Writes every file of [`FILES`] into `dir` (created if missing); the trajectory
    /// files hold one sample every `period` seconds (at least every step).
    pub fn write_all(&self, dir: &Path, period: f64) -> Result<(), ReportError> {
        std::fs::create_dir_all(dir).map_err(|e| ReportError::io(dir, e))?;
        let write = |name: &str, text: &str| {
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|e| ReportError::io(&path, e))
        };
        write("summary.txt", &self.summary.table())?;
        let mut text = String::new();
        let mut json = String::new();
        for l in &self.state_log {
            text.push_str(&format!("{:>10}  {:<10} {}\n", l.time.to_string(), l.source, l.text));
            if let Some(j) = &l.json {
                json.push_str(j);
                json.push('\n');
            }
        }
        write("state-log.txt", &text)?;
        write("state-log.jsonl", &json)?;
        let samples = files::decimate(self.recorder.samples(), period);
        files::write_file(&dir.join("trajectory.csv"), |w| {
            write_trajectory_csv(w, &self.recorder, &samples)
        })?;
        files::write_file(&dir.join("trajectory.jsonl"), |w| {
            write_trajectory_jsonl(w, &self.recorder, &samples)
        })?;
        files::write_file(&dir.join("messages.jsonl"), |w| write_trace(w, self.recorder.trace()))?;
        let svg_path = dir.join("overview.svg");
        let picture = svg(self).map_err(|message| ReportError::Plot { path: svg_path.clone(), message })?;
        write("overview.svg", &picture)?;
        write("flight.kml", &kml(self, &samples))?;
        write("flight.geojson", &geojson(self, &samples))?;
        Ok(())
    }
}
