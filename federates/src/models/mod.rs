//! Sans-IO simulation and autonomy models: world, aircraft, autopilot, sensors, planner, recovery.
//!
//! Everything here is plain data and logic: time comes in as an argument,
//! randomness comes from a `u64` seed, and nothing touches the middleware, the
//! clock or threads. The federates wrap these models and move their inputs and
//! outputs over the wrapper interface. Positions are metres in the local
//! east-north-up frame around home ([`GeoFrame`]); headings and courses are
//! radians clockwise from north unless a name ends in `_deg`.

pub(crate) mod aircraft;
pub(crate) mod autopilot;
pub(crate) mod detector;
pub(crate) mod geo;
pub(crate) mod gps;
pub(crate) mod obstacle;
pub(crate) mod planner;
pub(crate) mod recovery;
pub(crate) mod rrt;
pub(crate) mod terrain;
pub(crate) mod wind;
pub(crate) mod world;

pub use aircraft::{
    Aircraft, AircraftCommand, AircraftError, AircraftEvent, AircraftParams, AircraftState, G, Phase,
    Vertical, min_turn_radius,
};
pub use autopilot::{
    Autopilot, AutopilotError, AutopilotOutput, AutopilotParams, Mode, OrbitDirection, Waypoint,
};
pub use detector::{Detection, Detector, DetectorConfig, DetectorError};
pub use geo::{GeoError, GeoFrame, Geodetic};
pub use gps::{Gps, GpsConfig, GpsError, GpsNoise, GpsSample};
pub use obstacle::{Obstacle, ObstacleConfig, ObstacleShape};
pub use planner::{KnownObstacle, PlannerParams, RouteKind, RoutePlanner, RouteUpdate};
pub use recovery::{Recovery, RecoveryAction, RecoveryError, RecoveryParams, RecoveryState};
pub use rrt::{PlanError, RrtParams};
pub use terrain::{HeightFieldConfig, Terrain, TerrainConfig};
pub use wind::{GustConfig, Wind, WindConfig};
pub use world::{Clearance, Hit, HitTarget, RayHit, World, WorldConfig, WorldError};
