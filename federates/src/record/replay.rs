//! Replaying a recording: the components built again, fed what they were delivered.

use std::path::{Path, PathBuf};

use super::RecordError;
use super::format::{Event, Header, Reader, Trailer};
use crate::component::{Component, LogLine, Outcome, SimTime};
use crate::components;
use crate::messages::Message;
use crate::runner::{Observer, StepView};
use crate::scenario::Scenario;

/// A recording read into memory (its events are decoded as the replay goes).
pub struct Recording {
    pub header: Header,
    pub trailer: Trailer,
    bytes: Vec<u8>,
    /// Where the events start in `bytes`.
    events_at: usize,
}

impl std::fmt::Debug for Recording {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recording").field("header", &self.header).field("bytes", &self.bytes.len()).finish()
    }
}

impl Recording {
    /// Reads and checks a recording; every event is decoded once here, so a corrupt file is
    /// refused before anything replays.
    pub fn from_bytes(bytes: Vec<u8>) -> Result<Recording, RecordError> {
        let mut r = Reader::new(&bytes)?;
        let header: Header = r.json("header")?;
        if header.components.is_empty() || header.step_us <= 0 {
            return Err(RecordError::Invalid("recording header names no components or no step".into()));
        }
        let events_at = r.position();
        while r.event(header.components.len())?.is_some() {}
        let trailer: Trailer = r.json("trailer")?;
        Ok(Recording { header, trailer, bytes, events_at })
    }

    pub fn load(path: &Path) -> Result<Recording, RecordError> {
        let bytes =
            std::fs::read(path).map_err(|source| RecordError::Io { path: path.to_path_buf(), source })?;
        Self::from_bytes(bytes)
    }

    /// The recorded scenario, at the recorded seed.
    pub fn scenario(&self) -> Result<Scenario, RecordError> {
        let mut s = Scenario::parse(&self.header.scenario_text, Path::new(&self.header.scenario_path))?;
        s.reseed(self.header.seed)?;
        Ok(s)
    }

    /// The state log as recorded.
    pub fn log(&self) -> Vec<LogLine> {
        self.trailer
            .log
            .iter()
            .map(|l| LogLine {
                time: SimTime(l.time_us),
                source: l.source.clone(),
                text: l.text.clone(),
                json: l.json.clone(),
            })
            .collect()
    }
}

/// What to replay.
#[derive(Debug, Clone, Default)]
pub struct ReplayOptions {
    /// Re-drive only this component against the recorded others.
    pub federate: Option<String>,
    /// The SBED statechart to use instead of the recorded scenario's.
    pub chart: Option<PathBuf>,
}

/// The first step at which a replayed component published something else than the recording.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    pub time: SimTime,
    pub component: String,
    pub recorded: Vec<Message>,
    pub replayed: Vec<Message>,
}

/// What a replay produced.
pub struct ReplayResult {
    /// The replayed components' state log.
    pub log: Vec<LogLine>,
    pub steps: u64,
    pub end_time: SimTime,
    pub outcome: Option<Outcome>,
    pub divergence: Option<Divergence>,
    pub components: Vec<Box<dyn Component>>,
}

impl std::fmt::Debug for ReplayResult {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ReplayResult")
            .field("log_lines", &self.log.len())
            .field("steps", &self.steps)
            .field("outcome", &self.outcome)
            .field("divergence", &self.divergence)
            .finish_non_exhaustive()
    }
}

fn encoded(msgs: &[Message]) -> Vec<Vec<(usize, Vec<u8>)>> {
    msgs.iter()
        .map(|m| {
            let mut v = Vec::new();
            m.encode(&mut v);
            v
        })
        .collect()
}

/// Replays `rec`: every recorded component (or only `options.federate`) stepped on the
/// recorded deliveries. `observer` sees the replay as it would a run.
pub fn replay(
    rec: &Recording,
    options: &ReplayOptions,
    mut observer: Option<&mut dyn Observer>,
) -> Result<ReplayResult, RecordError> {
    let mut scenario = rec.scenario()?;
    if let Some(chart) = &options.chart {
        scenario.sbed.chart = std::path::absolute(chart).unwrap_or_else(|_| chart.clone());
    }
    let names = &rec.header.components;
    // The replayed components in build order, and each one's index in the recording.
    let mut members: Vec<Box<dyn Component>> = Vec::new();
    let mut index = Vec::new();
    for (i, name) in names.iter().enumerate() {
        if options.federate.as_ref().is_none_or(|f| f == name) {
            members.push(components::build_one(&scenario, name)?);
            index.push(i);
        }
    }
    if members.is_empty() {
        return Err(RecordError::Invalid(format!(
            "no component {:?} in the recording; it has {}",
            options.federate.as_deref().unwrap_or_default(),
            names.join(", ")
        )));
    }
    let step = SimTime(rec.header.step_us);
    let mut inbox: Vec<Vec<Message>> = vec![Vec::new(); names.len()];
    let mut recorded: Vec<Vec<Message>> = vec![Vec::new(); names.len()];
    let mut outbox = Vec::new();
    let mut log = Vec::new();
    let mut divergence = None;
    let mut steps = 0;
    let mut end_time = SimTime::ZERO;
    let mut reader = Reader::new(&rec.bytes)?;
    reader.seek(rec.events_at);
    while let Some(event) = reader.event(names.len())? {
        let now = match event {
            Event::Delivered { to, msg, .. } => {
                inbox[to].push(msg);
                continue;
            }
            Event::Published { from, msg, .. } => {
                recorded[from].push(msg);
                continue;
            }
            Event::StepDone { time } => time,
        };
        for (c, i) in members.iter_mut().zip(&index) {
            for msg in std::mem::take(&mut inbox[*i]) {
                c.handle(&msg, now, &mut outbox);
            }
            c.step(now, &mut outbox);
            if let Some(obs) = observer.as_deref_mut() {
                for msg in &outbox {
                    obs.on_publish(now, c.name(), msg);
                }
            }
            if divergence.is_none() && encoded(&outbox) != encoded(&recorded[*i]) {
                divergence = Some(Divergence {
                    time: now,
                    component: c.name().to_string(),
                    recorded: recorded[*i].clone(),
                    replayed: outbox.clone(),
                });
            }
            outbox.clear();
            log.extend(c.drain_log());
        }
        for r in recorded.iter_mut() {
            r.clear();
        }
        for v in inbox.iter_mut() {
            v.clear(); // deliveries to components not replayed
        }
        if let Some(obs) = observer.as_deref_mut() {
            obs.on_step(&StepView::of_components(now, step, &members));
        }
        steps += 1;
        end_time = now;
    }
    let outcome = members.iter().find_map(|c| c.outcome());
    Ok(ReplayResult { log, steps, end_time, outcome, divergence, components: members })
}
