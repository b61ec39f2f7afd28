//! Every CB3A component as a sans-IO [`Component`], built from a scenario.
//!
//! Each file holds one component; this module builds them in a fixed order and holds the
//! few conversions they share (FOM records ⇄ model types, per-component seeds). Components
//! only ever see [`Message`](crate::messages::Message)s: positions travel as
//! latitude/longitude where the FOM says so and are turned back into the local
//! east-north-up frame with the scenario's [`GeoFrame`]. Every altitude in a message is
//! metres above home (ENU up), the frame the chart and the flight plan use; only the
//! GPSENSOR altitude is geodetic, as in the thesis.

mod aircraft;
mod autopilot;
mod detector;
mod gcs;
mod gps;
mod planner;
mod recovery;
mod sbed;
mod sbed_host;

pub use aircraft::{AircraftComponent, RAIL_HEIGHT_M, TrajectoryPoint};
pub use autopilot::AutopilotComponent;
pub use detector::DetectorComponent;
pub use gcs::GcsComponent;
pub use gps::GpsComponent;
pub use planner::PlannerComponent;
pub use recovery::RecoveryComponent;
pub use sbed::SbedComponent;
pub use sbed_host::{RUN_IN_ID, RUN_IN_TURN_RADII};

use nalgebra::{Point3, Vector3};

use crate::component::Component;
use crate::flight_plan::{LegKind, PlanWaypoint};
use crate::messages::{objects, types};
use crate::models::{AircraftState, GeoFrame, Geodetic, Phase};
use crate::scenario::Scenario;

/// A component could not be built from the scenario.
#[derive(Debug, thiserror::Error)]
pub enum BuildError {
    /// A model refused its configuration, or the scenario lacks something the component needs.
    #[error("component {component}: {reason}")]
    Invalid { component: &'static str, reason: String },
    /// The SBED behaviour file did not load (the message carries file:line:col).
    #[error("component sbed: behaviour (sbed.chart, relative to the scenario file) {0}")]
    Chart(#[from] cb3a_sbed::LoadError),
    /// `build_one` was asked for a name no component has.
    #[error("no component is called {name:?}; the components are {}", NAMES.join(", "))]
    Unknown { name: String },
}

impl BuildError {
    fn invalid(component: &'static str, reason: impl std::fmt::Display) -> BuildError {
        BuildError::Invalid { component, reason: reason.to_string() }
    }
}

/// Component names in build order. The order is the deterministic tie-break of the runner:
/// the ground station and the deciders first, the testbed (aircraft) last, so a step's
/// decisions are made from the state published at the end of the previous step.
pub const NAMES: &[&str] =
    &["gcs", "sbed", "planner", "autopilot", "recovery", "gps", "detector", "aircraft"];

/// Builds every component of a scenario, in [`NAMES`] order.
pub fn build(scenario: &Scenario) -> Result<Vec<Box<dyn Component>>, BuildError> {
    NAMES.iter().map(|name| build_one(scenario, name)).collect()
}

/// Builds the component called `name` (one of [`NAMES`]), e.g. to run it as its own process.
pub fn build_one(scenario: &Scenario, name: &str) -> Result<Box<dyn Component>, BuildError> {
    Ok(match name {
        "gcs" => Box::new(GcsComponent::new(scenario)?),
        "sbed" => Box::new(SbedComponent::new(scenario)?),
        "planner" => Box::new(PlannerComponent::new(scenario)?),
        "autopilot" => Box::new(AutopilotComponent::new(scenario)?),
        "recovery" => Box::new(RecoveryComponent::new(scenario)?),
        "gps" => Box::new(GpsComponent::new(scenario)?),
        "detector" => Box::new(DetectorComponent::new(scenario)?),
        "aircraft" => Box::new(AircraftComponent::new(scenario)?),
        _ => return Err(BuildError::Unknown { name: name.to_string() }),
    })
}

/// The seed of one component's random source: the scenario seed mixed with a hash of the
/// name (FNV-1a), so components never share a stream and adding one changes no other.
pub fn component_seed(seed: u64, name: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in name.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    seed ^ h
}

/// The scenario's local frame.
pub(crate) fn geo_frame(scenario: &Scenario, component: &'static str) -> Result<GeoFrame, BuildError> {
    let h = scenario.home;
    GeoFrame::new(Geodetic::new(h.latitude, h.longitude, h.altitude))
        .map_err(|e| BuildError::invalid(component, e))
}

/// Latitude/longitude of an ENU point (altitude above home).
pub(crate) fn to_lat_lon(frame: &GeoFrame, east: f64, north: f64, up: f64) -> (f64, f64) {
    let g = frame.to_geodetic(&Point3::new(east, north, up));
    (g.lat_deg, g.lon_deg)
}

/// ENU east/north of a latitude/longitude at `up` metres above home.
pub(crate) fn to_east_north(frame: &GeoFrame, lat: f64, lon: f64, up: f64) -> (f64, f64) {
    let p = frame.to_enu(&Geodetic::new(lat, lon, frame.home().alt_m + up));
    (p.x, p.y)
}

fn fom_leg(leg: LegKind) -> types::LegKindEnum {
    match leg {
        LegKind::Route => types::LegKindEnum::Route,
        LegKind::Survey => types::LegKindEnum::Survey,
        LegKind::Home => types::LegKindEnum::Home,
        LegKind::Recovery => types::LegKindEnum::Recovery,
    }
}

/// A flight-plan waypoint as the FOM record. Without a start of its own (not a survey leg)
/// the start fields repeat the waypoint, which the autopilot reads as "no track".
pub(crate) fn fom_waypoint(frame: &GeoFrame, w: &PlanWaypoint) -> types::Waypoint {
    let (latitude, longitude) = to_lat_lon(frame, w.east, w.north, w.altitude);
    let (start_latitude, start_longitude) = match w.start {
        Some((e, n)) => to_lat_lon(frame, e, n, w.altitude),
        None => (latitude, longitude),
    };
    types::Waypoint {
        id: w.id,
        kind: if w.temporary {
            types::WaypointKindEnum::Temporary
        } else {
            types::WaypointKindEnum::Permanent
        },
        leg: fom_leg(w.leg),
        latitude,
        longitude,
        altitude: w.altitude,
        speed: w.speed,
        start_latitude,
        start_longitude,
    }
}

/// The FOM flight phase of a model phase.
pub(crate) fn fom_phase(phase: &Phase) -> types::FlightPhaseEnum {
    match phase {
        Phase::OnCatapult { .. } => types::FlightPhaseEnum::OnCatapult,
        Phase::Flying => types::FlightPhaseEnum::Flying,
        Phase::UnderParachute => types::FlightPhaseEnum::UnderParachute,
        Phase::Landed => types::FlightPhaseEnum::Landed,
        Phase::Crashed(_) => types::FlightPhaseEnum::Crashed,
    }
}

/// Rebuilds the model state the sensors and the autopilot work on from an `AircraftState`
/// message. The phase is only approximate: a crash becomes `Landed` (stopped on the ground),
/// because the message does not say what was hit; none of the consumers look at it.
pub(crate) fn model_state(m: &objects::AircraftState) -> AircraftState {
    let track = m.track.to_radians();
    let ground_velocity =
        Vector3::new(m.ground_speed * track.sin(), m.ground_speed * track.cos(), m.climb_rate);
    let phase = match m.phase {
        types::FlightPhaseEnum::OnCatapult => Phase::OnCatapult { launched: false, travelled: 0.0 },
        types::FlightPhaseEnum::UnderParachute => Phase::UnderParachute,
        types::FlightPhaseEnum::Landed | types::FlightPhaseEnum::Crashed => Phase::Landed,
        types::FlightPhaseEnum::Flying | types::FlightPhaseEnum::Unknown(_) => Phase::Flying,
    };
    let flight_path_angle =
        if m.airspeed > 1e-6 { (m.climb_rate / m.airspeed).clamp(-1.0, 1.0).asin() } else { 0.0 };
    AircraftState {
        position: Point3::new(m.position.east, m.position.north, m.position.up),
        heading: m.heading.to_radians(),
        airspeed: m.airspeed,
        ground_velocity,
        bank: m.bank.to_radians(),
        flight_path_angle,
        fuel: m.fuel,
        engine_on: m.engine_on,
        phase,
    }
}

/// True when every number of the message is finite: a corrupt or hostile update is dropped
/// (and logged by the caller) instead of poisoning a model.
pub(crate) fn state_is_finite(m: &objects::AircraftState) -> bool {
    [
        m.position.east,
        m.position.north,
        m.position.up,
        m.heading,
        m.track,
        m.airspeed,
        m.ground_speed,
        m.climb_rate,
        m.bank,
    ]
    .iter()
    .all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_differ_per_component_and_follow_the_scenario_seed() {
        let a = component_seed(7, "gps");
        assert_ne!(a, component_seed(7, "planner"));
        assert_ne!(a, component_seed(8, "gps"));
        assert_eq!(a, component_seed(7, "gps"));
    }

    #[test]
    fn a_plan_waypoint_survives_the_fom_record() {
        let frame = GeoFrame::new(Geodetic::new(45.0, -75.0, 70.0)).unwrap();
        let w = PlanWaypoint {
            id: 4,
            leg: LegKind::Survey,
            temporary: true,
            east: 1200.0,
            north: -800.0,
            altitude: 90.0,
            speed: 30.0,
            start: Some((200.0, -800.0)),
        };
        let f = fom_waypoint(&frame, &w);
        assert_eq!(f.kind, types::WaypointKindEnum::Temporary);
        assert_eq!(f.leg, types::LegKindEnum::Survey);
        let (e, n) = to_east_north(&frame, f.latitude, f.longitude, f.altitude);
        assert!((e - 1200.0).abs() < 1e-3 && (n + 800.0).abs() < 1e-3, "{e} {n}");
        let (e, n) = to_east_north(&frame, f.start_latitude, f.start_longitude, f.altitude);
        assert!((e - 200.0).abs() < 1e-3 && (n + 800.0).abs() < 1e-3, "{e} {n}");
    }
}
