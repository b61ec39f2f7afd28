//! Record a run (every message with its logical time) and replay it without the middleware.
//!
//! [`MessageRecorder`] is an [`Observer`]: given to the runner it keeps every delivery and
//! every publication, step by step, and [`MessageRecorder::finish`] adds the end of the run
//! and its state log. [`replay`] builds the components again from the recorded scenario and
//! seed and feeds each one exactly what it was delivered, at the same logical times, in the
//! same order: components are pure functions of their inputs, so the state log comes out
//! byte for byte the same. Re-driving one federate (`ReplayOptions::federate`, possibly with
//! another statechart) runs only that one against the recorded world and reports where its
//! publications first differ from the recorded ones.

mod format;
mod replay;

pub use format::{Event, FormatError, Header, LoggedLine, Trailer};
pub use replay::{Divergence, Recording, ReplayOptions, ReplayResult, replay};

use crate::component::{LogLine, Outcome, SimTime};
use crate::messages::Message;
use crate::runner::{Observer, StepView};
use crate::scenario::Scenario;

/// Recording or replaying failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("{path}: {source}")]
    Io { path: std::path::PathBuf, source: std::io::Error },
    #[error("recording: {0}")]
    Format(#[from] FormatError),
    #[error("recorded scenario: {0}")]
    Scenario(#[from] crate::scenario::ScenarioError),
    #[error("recorded components: {0}")]
    Build(#[from] crate::components::BuildError),
    #[error("{0}")]
    Invalid(String),
}

/// Keeps every message event of a run, in the recording's binary form.
pub struct MessageRecorder {
    header: Header,
    events: Vec<u8>,
    scratch: Vec<(usize, Vec<u8>)>,
}

impl MessageRecorder {
    /// A recorder for a run of `scenario` (its file is read again for the recording) with the
    /// components `names` in build order.
    pub fn new(scenario: &Scenario, names: &[&str]) -> Result<Self, RecordError> {
        let text = std::fs::read_to_string(&scenario.path)
            .map_err(|source| RecordError::Io { path: scenario.path.clone(), source })?;
        let path = std::path::absolute(&scenario.path).unwrap_or_else(|_| scenario.path.clone());
        Ok(Self::with_text(scenario, &text, &path.to_string_lossy(), names))
    }

    /// As [`MessageRecorder::new`], with the scenario's text given.
    pub fn with_text(scenario: &Scenario, text: &str, path: &str, names: &[&str]) -> Self {
        MessageRecorder {
            header: Header {
                scenario_path: path.to_string(),
                scenario_text: text.to_string(),
                seed: scenario.seed,
                step_us: crate::component::SimTime::from_secs_f64(scenario.run.step).micros(),
                components: names.iter().map(|s| s.to_string()).collect(),
            },
            events: Vec::new(),
            scratch: Vec::new(),
        }
    }

    fn index(&self, name: &str) -> usize {
        self.header.components.iter().position(|c| c == name).unwrap_or(usize::MAX)
    }

    /// The whole recording: header, events and the run's end with its state log.
    pub fn finish(
        mut self,
        outcome: Option<&Outcome>,
        end_time: SimTime,
        log: &[LogLine],
    ) -> Result<Vec<u8>, RecordError> {
        self.events.push(0);
        let trailer = Trailer {
            end_time_us: end_time.micros(),
            outcome: outcome.map(|o| o.to_string()),
            log: log
                .iter()
                .map(|l| LoggedLine {
                    time_us: l.time.micros(),
                    source: l.source.clone(),
                    text: l.text.clone(),
                    json: l.json.clone(),
                })
                .collect(),
        };
        let mut out = Vec::with_capacity(self.events.len() + 4096);
        out.extend_from_slice(format::MAGIC);
        format::put_json(&mut out, &self.header)?;
        out.extend_from_slice(&self.events);
        format::put_json(&mut out, &trailer)?;
        Ok(out)
    }
}

impl Observer for MessageRecorder {
    fn on_publish(&mut self, time: SimTime, sender: &str, msg: &Message) {
        let i = self.index(sender);
        format::put_message(&mut self.events, 2, time, i, msg, &mut self.scratch);
    }

    fn on_deliver(&mut self, time: SimTime, receiver: &str, msg: &Message) {
        let i = self.index(receiver);
        format::put_message(&mut self.events, 1, time, i, msg, &mut self.scratch);
    }

    fn on_step(&mut self, view: &StepView<'_>) {
        format::put_step_done(&mut self.events, view.time);
    }
}

/// Two observers watching one run.
pub struct Tee<'a>(pub &'a mut dyn Observer, pub &'a mut dyn Observer);

impl Observer for Tee<'_> {
    fn on_publish(&mut self, time: SimTime, sender: &str, msg: &Message) {
        self.0.on_publish(time, sender, msg);
        self.1.on_publish(time, sender, msg);
    }

    fn on_deliver(&mut self, time: SimTime, receiver: &str, msg: &Message) {
        self.0.on_deliver(time, receiver, msg);
        self.1.on_deliver(time, receiver, msg);
    }

    fn on_step(&mut self, view: &StepView<'_>) {
        self.0.on_step(view);
        self.1.on_step(view);
    }
}
