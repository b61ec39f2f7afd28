//! Load-time checks of a mission: plans a user gets wrong that still parse. Each finding is a
//! warning, or an error where the mission cannot work as planned (`cb3a run` refuses to
//! fly it). They run on the scenario alone, before any component exists.

use std::fmt;

use nalgebra::Point3;

use super::Scenario;
use crate::components::RAIL_HEIGHT_M;
use crate::flight_plan::LegKind;
use crate::models::{World, min_turn_radius};

/// How bad a finding is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The mission may work, but probably not as the user meant.
    Warning,
    /// The mission cannot work as planned.
    Error,
}

/// What a check found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Check {
    NoRecoveryWaypoint,
    WaypointBelowTerrain,
    WaypointInsideObstacle,
    ObstacleOnCatapult,
    DetectorRangeBelowOaz,
    WaypointAboveCeiling,
    FuelBelowRouteNeed,
}

/// One finding, naming the field it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    pub check: Check,
    pub severity: Severity,
    /// The scenario entry, e.g. `plan[2]` or `world.obstacles[0]`.
    pub field: String,
    pub message: String,
    pub file: String,
}

impl Finding {
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

impl fmt::Display for Finding {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let level = match self.severity {
            Severity::Warning => "warning",
            Severity::Error => "error",
        };
        write!(f, "{level}: {}: {}: {}", self.file, self.field, self.message)
    }
}

/// Fuel left at the end of the planned route below this share of the tank is a warning.
pub const FUEL_RESERVE: f64 = 0.2;

/// Every finding for `scenario`, in the order of the checks above. A world that does not
/// build (a bad obstacle) is reported by the components, not here.
pub fn check(scenario: &Scenario) -> Vec<Finding> {
    let mut out = Vec::new();
    let file = scenario.path.display().to_string();
    let mut add = |check, severity, field: String, message: String| {
        out.push(Finding { check, severity, field, message, file: file.clone() })
    };
    let world = World::new(&scenario.world, 0).ok();
    let params = &scenario.aircraft;

    if !scenario.plan.iter().any(|w| w.leg == LegKind::Recovery) {
        add(
            Check::NoRecoveryWaypoint,
            Severity::Warning,
            "plan".into(),
            "no waypoint has leg = \"recovery\": at the end of the plan SBED has nowhere to recover and \
             goes to emergency recovery (parachute where the aircraft is)"
                .into(),
        );
    }
    for (i, w) in scenario.plan.iter().enumerate() {
        let field = format!("plan[{i}]");
        if let Some(world) = &world {
            let ground = world.terrain().height_at(w.east, w.north);
            if w.altitude - params.collision_radius <= ground {
                add(
                    Check::WaypointBelowTerrain,
                    Severity::Error,
                    field.clone(),
                    format!(
                        "waypoint {} at {:.1} m is at or below the terrain ({:.1} m) there",
                        w.id, w.altitude, ground
                    ),
                );
            }
            let p = Point3::new(w.east, w.north, w.altitude);
            for c in world.clearances_from_point(&p) {
                if c.distance <= params.collision_radius {
                    let name = world.obstacles().iter().find(|o| o.id() == c.id).map_or("", |o| o.name());
                    add(
                        Check::WaypointInsideObstacle,
                        Severity::Error,
                        field.clone(),
                        format!("waypoint {} is inside obstacle {} {name:?}", w.id, c.id),
                    );
                }
            }
        }
        if w.altitude > params.ceiling {
            add(
                Check::WaypointAboveCeiling,
                Severity::Error,
                field.clone(),
                format!(
                    "waypoint {} at {:.0} m is above the aircraft's ceiling (aircraft.ceiling = {:.0} m)",
                    w.id, w.altitude, params.ceiling
                ),
            );
        }
    }
    if let Some(world) = &world {
        let site = scenario.launch;
        let rail = world.terrain().height_at(site.east, site.north) + params.collision_radius + RAIL_HEIGHT_M;
        let h = site.heading.to_radians();
        // The rail and the first seconds of the climb-out along it.
        let reach = params.rail_length + 2.0 * params.launch_speed;
        let a = Point3::new(site.east, site.north, rail);
        let b = Point3::new(site.east + reach * h.sin(), site.north + reach * h.cos(), rail);
        for (k, c) in world.clearances_from_segment(&a, &b).iter().enumerate() {
            if c.distance <= params.collision_radius {
                add(
                    Check::ObstacleOnCatapult,
                    Severity::Error,
                    format!("world.obstacles[{k}]"),
                    format!(
                        "obstacle {} stands on the catapult rail or its climb-out ({:.0} m along heading {:.0}°)",
                        c.id, reach, site.heading
                    ),
                );
            }
        }
        if !world.obstacles().is_empty() {
            // At the plan's fastest speed in still air: the least the OAZ will be.
            let v = scenario.plan.iter().map(|w| w.speed).fold(0.0, f64::max);
            let r_min = min_turn_radius(v, params.bank_max_deg.to_radians());
            let oaz = 2.0 * r_min + v * scenario.sbed.response_time;
            if scenario.detector.range_m < oaz {
                add(
                    Check::DetectorRangeBelowOaz,
                    Severity::Warning,
                    "detector.range_m".into(),
                    format!(
                        "{:.0} m is less than the obstacle-avoidance zone at {v:.0} m/s in still air ({oaz:.0} m = \
                         2 R_min {:.0} m + {v:.0} m/s x {} s response): obstacles are seen too late to avoid",
                        scenario.detector.range_m,
                        2.0 * r_min,
                        scenario.sbed.response_time
                    ),
                );
            }
        }
    }
    let (length, time) = route_need(scenario);
    let need = time * params.fuel_burn;
    let field = "aircraft.fuel_capacity".to_string();
    if need > params.fuel_capacity {
        add(
            Check::FuelBelowRouteNeed,
            Severity::Error,
            field,
            format!(
                "{:.2} kg is less than the {need:.2} kg the route needs ({length:.0} m in {time:.0} s at {} kg/s)",
                params.fuel_capacity, params.fuel_burn
            ),
        );
    } else if need > (1.0 - FUEL_RESERVE) * params.fuel_capacity {
        add(
            Check::FuelBelowRouteNeed,
            Severity::Warning,
            field,
            format!(
                "the route needs {need:.2} kg of the {:.2} kg: less than {:.0} % left in reserve",
                params.fuel_capacity,
                FUEL_RESERVE * 100.0
            ),
        );
    }
    out
}

/// Length (m) and duration (s, against the wind along each leg) of the planned route: from
/// the catapult through every waypoint in order, survey legs from their start.
pub fn route_need(scenario: &Scenario) -> (f64, f64) {
    let wind = &scenario.world.wind;
    // Wind blows *from* `from_deg`: its velocity points the other way.
    let from = wind.from_deg.to_radians();
    let w = (-wind.speed * from.sin(), -wind.speed * from.cos());
    let mut at = (scenario.launch.east, scenario.launch.north);
    let (mut length, mut time) = (0.0, 0.0);
    let mut leg = |from: (f64, f64), to: (f64, f64), speed: f64| {
        let (dx, dy) = (to.0 - from.0, to.1 - from.1);
        let d = dx.hypot(dy);
        if d < 1e-9 {
            return;
        }
        let tail = (w.0 * dx + w.1 * dy) / d;
        length += d;
        time += d / (speed + tail).max(1.0);
    };
    for p in &scenario.plan {
        if let Some([e, n]) = p.start {
            leg(at, (e, n), p.speed);
            at = (e, n);
        }
        leg(at, (p.east, p.north), p.speed);
        at = (p.east, p.north);
    }
    (length, time)
}
