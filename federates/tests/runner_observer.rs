//! The runner's observation hook: what an observer sees is what the run did, and watching
//! changes nothing.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use cb3a_federates::component::SimTime;
use cb3a_federates::components;
use cb3a_federates::messages::Message;
use cb3a_federates::runner::{self, Observer, RunOptions, StepView};
use cb3a_federates::scenario::Scenario;

fn mission() -> Scenario {
    let path: PathBuf =
        [env!("CARGO_MANIFEST_DIR"), "..", "federations", "geosurv2", "mission.toml"].iter().collect();
    let mut s = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    // The first 30 s (launch, climb, the first route legs) are enough and keep debug builds quick.
    s.run.max_time = 30.0;
    s
}

#[derive(Default)]
struct Recorder {
    steps: Vec<SimTime>,
    delivered: Vec<(SimTime, String, &'static str)>,
    published: Vec<(SimTime, String, &'static str)>,
    states: Vec<String>,
    modes: Vec<String>,
    altitudes: Vec<f64>,
}

impl Observer for Recorder {
    fn on_publish(&mut self, time: SimTime, sender: &str, msg: &Message) {
        self.published.push((time, sender.to_string(), msg.kind().name()));
    }
    fn on_deliver(&mut self, time: SimTime, receiver: &str, msg: &Message) {
        self.delivered.push((time, receiver.to_string(), msg.kind().name()));
    }
    fn on_step(&mut self, view: &StepView<'_>) {
        self.steps.push(view.time);
        assert_eq!(view.components().count(), components::NAMES.len());
        let state = view.sbed_state().unwrap().to_string();
        if self.states.last() != Some(&state) {
            self.states.push(state);
        }
        let mode = format!("{:?}", view.autopilot_mode().unwrap());
        let mode = mode.split([' ', '{']).next().unwrap().to_string();
        if self.modes.last() != Some(&mode) {
            self.modes.push(mode);
        }
        self.altitudes.push(view.aircraft().unwrap().position.z);
    }
}

#[test]
fn an_observer_sees_every_step_and_delivery_and_watching_changes_nothing() {
    let scenario = mission();
    let plain = runner::run(
        &scenario,
        components::build(&scenario).unwrap(),
        RunOptions { record_deliveries: true, ..Default::default() },
    )
    .unwrap();
    let mut rec = Recorder::default();
    let watched = runner::run(
        &scenario,
        components::build(&scenario).unwrap(),
        RunOptions { observer: Some(&mut rec), ..Default::default() },
    )
    .unwrap();

    assert_eq!(plain.log, watched.log, "an observed run logs what an unobserved one does");
    assert_eq!(rec.delivered, plain.deliveries, "on_deliver sees every delivery, in order");
    assert_eq!(rec.steps.len() as u64, watched.steps, "on_step once per step");
    assert_eq!(rec.steps.first(), Some(&SimTime::ZERO));
    assert!(rec.steps.windows(2).all(|w| w[1].0 - w[0].0 == SimTime::from_secs_f64(scenario.run.step).0));
    // Every delivery was published one step earlier by someone.
    for (t, _, kind) in &rec.delivered {
        let sent = SimTime(t.0 - SimTime::from_secs_f64(scenario.run.step).0);
        assert!(rec.published.iter().any(|(pt, _, k)| *pt == sent && k == kind), "{kind} at {t}");
    }
    assert!(rec.states.iter().any(|s| s == "Launch"), "{:?}", rec.states);
    assert!(rec.modes.len() >= 2, "the autopilot changes mode after launch: {:?}", rec.modes);
    let top = rec.altitudes.iter().cloned().fold(f64::MIN, f64::max);
    assert!(top > 30.0, "the aircraft climbs in the first 30 s: {top}");
}
