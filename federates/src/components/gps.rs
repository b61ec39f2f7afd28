//! The GPS receiver (outside the layers: a sensor): the thesis's GPSENSOR attributes.
//!
//! Samples fall on the receiver's own grid of logical time, so the published fixes do not
//! depend on the runner's step; the noise stream is seeded from the scenario seed.

use std::any::Any;

use super::{BuildError, component_seed, geo_frame, model_state, state_is_finite};
use crate::component::{Component, Layer, LogLine, SimTime};
use crate::messages::{Message, MessageKind, objects};
use crate::models::{AircraftState, GeoFrame, Gps};
use crate::scenario::Scenario;

const NAME: &str = "gps";

/// Sensor component wrapping the GPS model.
pub struct GpsComponent {
    gps: Gps,
    frame: GeoFrame,
    state: Option<AircraftState>,
    log: Vec<LogLine>,
}

impl GpsComponent {
    pub fn new(scenario: &Scenario) -> Result<Self, BuildError> {
        let gps = Gps::new(scenario.gps.clone(), component_seed(scenario.seed, NAME))
            .map_err(|e| BuildError::invalid(NAME, e))?;
        Ok(GpsComponent { gps, frame: geo_frame(scenario, NAME)?, state: None, log: Vec::new() })
    }
}

impl Component for GpsComponent {
    fn name(&self) -> &str {
        NAME
    }

    fn layer(&self) -> Layer {
        Layer::Outside
    }

    fn publishes(&self) -> Vec<MessageKind> {
        vec![MessageKind::Gps]
    }

    fn subscribes(&self) -> Vec<MessageKind> {
        vec![MessageKind::AircraftState]
    }

    fn handle(&mut self, msg: &Message, now: SimTime, _out: &mut Vec<Message>) {
        if let Message::AircraftState(s) = msg {
            if state_is_finite(s) {
                self.state = Some(model_state(s));
            } else {
                let text = "ignored aircraft state with non-finite values".to_string();
                self.log.push(LogLine { time: now, source: NAME.into(), text, json: None });
            }
        }
    }

    fn step(&mut self, now: SimTime, out: &mut Vec<Message>) {
        let Some(state) = &self.state else { return };
        if let Some(s) = self.gps.update(now.as_secs_f64(), state, &self.frame) {
            out.push(Message::Gps(objects::Gpsensor {
                longitude: s.longitude,
                latitude: s.latitude,
                altitude: s.altitude,
                heading: s.heading,
                ground_speed: s.ground_speed,
                track: s.track,
                ..Default::default()
            }));
        }
    }

    fn drain_log(&mut self) -> Vec<LogLine> {
        std::mem::take(&mut self.log)
    }

    fn as_any(&self) -> &dyn Any {
        self
    }
}
