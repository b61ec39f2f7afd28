//! Model parameters load from scenario TOML, reject unknown keys, and default consistently.
#![allow(clippy::unwrap_used)]

use cb3a_federates::models::{
    AircraftParams, AutopilotParams, DetectorConfig, GpsConfig, PlannerParams, RecoveryParams, WorldConfig,
    min_turn_radius,
};
use serde::Deserialize;

/// The model sections a scenario file carries.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Scenario {
    #[serde(default)]
    aircraft: AircraftParams,
    #[serde(default)]
    autopilot: AutopilotParams,
    #[serde(default)]
    gps: GpsConfig,
    #[serde(default)]
    detector: DetectorConfig,
    #[serde(default)]
    planner: PlannerParams,
    #[serde(default)]
    recovery: RecoveryParams,
    #[serde(default)]
    world: WorldConfig,
}

const FULL: &str = r#"
[aircraft]
rate_hz = 100.0
bank_max_deg = 40.0
stall_speed = 20.0

[autopilot]
cruise_airspeed = 40.0
acceptance_radius = 25.0

[gps]
rate_hz = 5.0
noise = { horizontal_m = 2.5, vertical_m = 4.0 }

[detector]
range_m = 250.0
ray_count = 91
elevations_deg = [0.0, 5.0]

[planner]
inflation_m = 35.0
planning_delay_s = 12.0
[planner.rrt]
step_m = 50.0
turn_radius_m = 220.0

[recovery]
chute_delay_s = 0.5

[world.wind]
speed = 7.0
from_deg = 225.0

[[world.obstacles]]
id = 1
name = "mast"
kind = "cylinder"
centre = [0.0, 1000.0]
radius = 2.0
height = 90.0
"#;

#[test]
fn every_section_loads_and_unset_fields_keep_their_defaults() {
    let s: Scenario = toml::from_str(FULL).unwrap();
    assert_eq!(s.aircraft.rate_hz, 100.0);
    assert_eq!(s.aircraft.launch_speed, AircraftParams::default().launch_speed);
    assert_eq!(s.autopilot.cruise_airspeed, 40.0);
    assert_eq!(s.gps.noise.horizontal_m, 2.5);
    assert_eq!(s.gps.noise.angle_deg, 0.0);
    assert_eq!(s.detector.elevations_deg, vec![0.0, 5.0]);
    assert_eq!(s.detector.fov_deg, 180.0);
    assert_eq!((s.planner.planning_delay_s, s.planner.rrt.step_m), (12.0, 50.0));
    assert_eq!(s.planner.rrt.max_iterations, PlannerParams::default().rrt.max_iterations);
    assert_eq!(s.recovery.chute_delay_s, 0.5);
    assert_eq!(s.world.obstacles.len(), 1);
    let empty: Scenario = toml::from_str("").unwrap();
    assert_eq!(empty.planner, PlannerParams::default());
}

#[test]
fn a_misspelt_key_is_an_error_that_names_it() {
    let err = toml::from_str::<Scenario>("[aircraft]\nbank_max = 30.0\n").unwrap_err();
    assert!(err.to_string().contains("bank_max"), "{err}");
}

#[test]
fn default_planner_turn_radius_covers_the_default_airframe_at_cruise() {
    let ac = AircraftParams::default();
    let ap = AutopilotParams::default();
    let r = min_turn_radius(ap.cruise_airspeed, ac.bank_max_deg.to_radians());
    assert!(PlannerParams::default().rrt.turn_radius_m >= r, "planner R below the airframe's {r:.1} m");
    assert_eq!(ap.bank_max_deg, ac.bank_max_deg, "autopilot and airframe bank limits agree");
}
