//! Load-time checks: each has a scenario in `federations/geosurv2/check-*.toml` that triggers
//! it (and nothing worse than intended), and the thesis scenarios pass them all.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use cb3a_federates::scenario::Scenario;
use cb3a_federates::scenario::checks::{Check, Severity, check};

fn load(name: &str) -> Scenario {
    let path: PathBuf = [env!("CARGO_MANIFEST_DIR"), "..", "federations", "geosurv2", name].iter().collect();
    Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

/// The findings of a scenario as (check, severity, field).
fn findings(name: &str) -> Vec<(Check, Severity, String)> {
    let found = check(&load(name));
    for f in &found {
        eprintln!("{f}");
        assert!(f.to_string().contains(name), "a finding names the file: {f}");
    }
    found.into_iter().map(|f| (f.check, f.severity, f.field)).collect()
}

fn only(name: &str, check: Check, severity: Severity, field: &str) {
    assert_eq!(findings(name), vec![(check, severity, field.to_string())], "{name}");
}

#[test]
fn a_plan_without_a_recovery_waypoint_is_a_warning() {
    only("check-no-recovery.toml", Check::NoRecoveryWaypoint, Severity::Warning, "plan");
}

#[test]
fn a_waypoint_below_the_terrain_is_an_error() {
    only("check-waypoint-below-terrain.toml", Check::WaypointBelowTerrain, Severity::Error, "plan[0]");
}

#[test]
fn a_waypoint_inside_an_obstacle_is_an_error() {
    only("check-waypoint-in-obstacle.toml", Check::WaypointInsideObstacle, Severity::Error, "plan[0]");
}

#[test]
fn an_obstacle_on_the_catapult_is_an_error() {
    only("check-obstacle-on-catapult.toml", Check::ObstacleOnCatapult, Severity::Error, "world.obstacles[0]");
}

#[test]
fn a_detector_range_below_the_oaz_is_a_warning() {
    only("check-detector-short.toml", Check::DetectorRangeBelowOaz, Severity::Warning, "detector.range_m");
}

#[test]
fn a_waypoint_above_the_ceiling_is_an_error() {
    only("check-above-ceiling.toml", Check::WaypointAboveCeiling, Severity::Error, "plan[0]");
}

#[test]
fn fuel_below_the_routes_need_is_an_error_and_a_thin_reserve_a_warning() {
    only("check-fuel-short.toml", Check::FuelBelowRouteNeed, Severity::Error, "aircraft.fuel_capacity");
    let mut s = load("check-fuel-short.toml");
    let need = cb3a_federates::scenario::checks::route_need(&s).1 * s.aircraft.fuel_burn;
    s.aircraft.fuel_capacity = need * 1.1;
    let found = check(&s);
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].check, found[0].severity), (Check::FuelBelowRouteNeed, Severity::Warning));
    s.aircraft.fuel_capacity = need * 2.0;
    assert!(check(&s).is_empty());
}

#[test]
fn a_headwind_lengthens_the_routes_need() {
    let mut s = load("mission.toml");
    s.world.wind.speed = 0.0;
    let calm = cb3a_federates::scenario::checks::route_need(&s);
    s.world.wind.speed = 10.0;
    s.world.wind.from_deg = 0.0;
    let windy = cb3a_federates::scenario::checks::route_need(&s);
    assert_eq!(calm.0, windy.0, "same route");
    assert!(windy.1 > calm.1 * 1.05, "into and out of a northerly: {calm:?} vs {windy:?}");
}

#[test]
fn the_thesis_scenarios_pass_every_check() {
    for name in [
        "mission.toml",
        "obstacles.toml",
        "inverted-v-no-orbit.toml",
        "inverted-v-orbit.toml",
        "leg-end-obstacle.toml",
    ] {
        assert_eq!(findings(name), vec![], "{name}");
    }
}
