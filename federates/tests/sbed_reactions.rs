//! What the sequencer does when the mission cannot go on as planned: it always ends under
//! the parachute near where the trouble started, never flies on with nowhere to go.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use cb3a_federates::component::Outcome;
use cb3a_federates::components::{self, AircraftComponent, SbedComponent};
use cb3a_federates::messages::types::FlightPhaseEnum;
use cb3a_federates::runner::{self, RunOptions, RunReport};
use cb3a_federates::scenario::Scenario;

fn run(name: &str) -> RunReport {
    let path: PathBuf = [env!("CARGO_MANIFEST_DIR"), "..", "federations", "geosurv2", name].iter().collect();
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    runner::run(&scenario, components::build(&scenario).unwrap(), RunOptions::default()).unwrap()
}

fn aircraft(r: &RunReport) -> &AircraftComponent {
    r.components.iter().find_map(|c| c.as_any().downcast_ref::<AircraftComponent>()).unwrap()
}

fn sbed(r: &RunReport) -> &SbedComponent {
    r.components.iter().find_map(|c| c.as_any().downcast_ref::<SbedComponent>()).unwrap()
}

/// The event that took the chart into EmergencyRecovery.
fn emergency_cause(r: &RunReport) -> Option<String> {
    sbed(r)
        .state_log()
        .iter()
        .find(|t| t.entered.iter().any(|s| s == "EmergencyRecovery"))
        .map(|t| t.event.clone().unwrap_or_else(|| "(eventless)".into()))
}

fn aborted_under_the_parachute(r: &RunReport, detail: &str) {
    match &r.outcome {
        Some(Outcome::Aborted { detail: d, .. }) => assert!(d.contains(detail), "{d:?} lacks {detail:?}"),
        other => panic!("expected an abort for {detail:?}, got {other:?}"),
    }
    let t = aircraft(r).trajectory();
    assert!(t.iter().any(|p| p.phase == FlightPhaseEnum::UnderParachute), "came down under the parachute");
    assert_eq!(t.last().unwrap().phase, FlightPhaseEnum::Landed);
    assert!(r.log.iter().any(|l| l.source == "aircraft" && l.text == "parachute deployed"));
}

/// Farthest the aircraft got from home (m).
fn farthest(r: &RunReport) -> f64 {
    aircraft(r).trajectory().iter().map(|p| p.east.hypot(p.north)).fold(0.0, f64::max)
}

#[test]
fn fuel_exhausted_in_flight_ends_in_emergency_recovery_with_the_parachute() {
    let r = run("check-fuel-short.toml");
    assert_eq!(emergency_cause(&r).as_deref(), Some("engineOut"));
    aborted_under_the_parachute(&r, "fuel exhausted");
    assert!(r.log.iter().any(|l| l.text == "fuel exhausted, engine stopped"));
}

#[test]
fn a_plan_without_a_recovery_waypoint_ends_in_emergency_recovery_not_a_flyaway() {
    let r = run("check-no-recovery.toml");
    // The junction on the next waypoint finds none after the last one reached.
    assert_eq!(emergency_cause(&r).as_deref(), Some("(eventless)"));
    let into = sbed(&r).state_log().iter().find(|t| t.entered.iter().any(|s| s == "EmergencyRecovery"));
    assert_eq!(into.map(|t| t.source.as_str()), Some("Dispatch"));
    aborted_under_the_parachute(&r, "no recovery waypoint");
    // The last waypoint is 825 m from home: the aircraft came down near it.
    assert!(farthest(&r) < 1700.0, "{}", farthest(&r));
}

#[test]
fn a_headwind_that_stops_progress_turns_the_aircraft_home_and_never_lets_it_drift_away() {
    let r = run("headwind-return-home.toml");
    let turned = sbed(&r)
        .state_log()
        .iter()
        .find(|t| t.event.as_deref() == Some("noProgress") && t.entered.iter().any(|s| s == "Dispatch"));
    assert!(turned.is_some(), "SBED turned for home on noProgress");
    assert!(r.log.iter().any(|l| l.text.contains("returning home")));
    // The home waypoint (3) was reached before the recovery passes.
    assert!(r.log.iter().any(|l| l.text == "waypoint 3 reached"));
    // The release pass into the wind gets nowhere either: down under the parachute.
    assert_eq!(emergency_cause(&r).as_deref(), Some("noProgress"));
    aborted_under_the_parachute(&r, "no progress");
    assert!(farthest(&r) < 4000.0, "{}", farthest(&r));
}
