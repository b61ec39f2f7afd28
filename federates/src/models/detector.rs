//! Forward-looking obstacle detector: a fan of rays over the half-disc ahead.
//!
//! Each ray stops at the first obstacle it meets, so an obstacle hidden behind a
//! nearer one is not seen, and nothing beyond `range_m` or behind the wings is
//! seen at all. The default is one horizontal fan at the aircraft's altitude
//! (the thesis sensor); extra layers tilted up or down can be added with
//! `elevations_deg`. Terrain does not block rays.

use std::collections::BTreeMap;

use nalgebra::{Point3, Vector3};
use serde::Deserialize;

use super::world::World;

/// Detector configuration.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DetectorConfig {
    /// Detection range (m).
    pub range_m: f64,
    /// Total horizontal field of view, centred on the heading (degrees, ≤ 360).
    pub fov_deg: f64,
    /// Rays per layer, spread evenly from the left edge to the right edge (≥ 2).
    pub ray_count: usize,
    /// Elevation of each fan layer (degrees, positive up); `[0]` = horizontal only.
    pub elevations_deg: Vec<f64>,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        Self { range_m: 300.0, fov_deg: 180.0, ray_count: 181, elevations_deg: vec![0.0] }
    }
}

/// Errors in [`DetectorConfig`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DetectorError {
    /// A field is out of range.
    #[error("detector {name} = {value} is invalid: {why}")]
    BadParam {
        /// Field name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The valid range.
        why: &'static str,
    },
}

/// One obstacle seen in a scan (the thesis's `obstacleDetected`).
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// Ground-truth id of the obstacle, for logs and tests; the planner does not use it.
    pub obstacle_id: u32,
    /// Distance to the nearest point seen (m).
    pub distance: f64,
    /// Bearing of that point relative to the heading (degrees, positive to the right).
    pub direction_deg: f64,
    /// Altitude of the obstacle's top (m, ENU up).
    pub height: f64,
    /// Angle between the leftmost and rightmost rays that hit it (degrees).
    pub width_deg: f64,
}

/// The obstacle detector.
#[derive(Debug, Clone)]
pub struct Detector {
    config: DetectorConfig,
}

impl Detector {
    /// Validates the configuration.
    pub fn new(config: DetectorConfig) -> Result<Self, DetectorError> {
        let bad = |name, value: f64, why| Err(DetectorError::BadParam { name, value, why });
        if !(config.range_m.is_finite() && config.range_m > 0.0) {
            return bad("range_m", config.range_m, "must be > 0");
        }
        if !(config.fov_deg.is_finite() && config.fov_deg > 0.0 && config.fov_deg <= 360.0) {
            return bad("fov_deg", config.fov_deg, "must be in (0, 360]");
        }
        if config.ray_count < 2 {
            return bad("ray_count", config.ray_count as f64, "must be >= 2");
        }
        if let Some(e) = config.elevations_deg.iter().find(|e| !(e.is_finite() && e.abs() < 90.0)) {
            return bad("elevations_deg", *e, "each must be in (-90, 90)");
        }
        Ok(Self { config })
    }

    /// The configuration.
    pub fn config(&self) -> &DetectorConfig {
        &self.config
    }

    /// Scans `world` from `position` looking along `heading` (rad clockwise from
    /// north); one detection per obstacle seen, nearest first.
    pub fn scan(&self, world: &World, position: &Point3<f64>, heading: f64) -> Vec<Detection> {
        let c = &self.config;
        let half = c.fov_deg / 2.0;
        let step = c.fov_deg / (c.ray_count - 1) as f64;
        // Rays reach `range_m`: far from every obstacle (most of a flight) there is nothing
        // to cast at. Near some, each ray walks the tree, which prunes far better than
        // testing every near obstacle (a dense field puts hundreds within range).
        if !world.any_obstacle_near(position, c.range_m) {
            return Vec::new();
        }
        // Per obstacle index: nearest (distance, bearing), leftmost and rightmost bearing.
        let mut seen: BTreeMap<usize, (f64, f64, f64, f64)> = BTreeMap::new();
        for elevation in &c.elevations_deg {
            let (se, ce) = elevation.to_radians().sin_cos();
            for i in 0..c.ray_count {
                let bearing = -half + step * i as f64;
                let az = heading + bearing.to_radians();
                let dir = Vector3::new(ce * az.sin(), ce * az.cos(), se);
                if let Some(hit) = world.cast_ray(position, &dir, c.range_m) {
                    let e = seen.entry(hit.index).or_insert((hit.distance, bearing, bearing, bearing));
                    if hit.distance < e.0 {
                        e.0 = hit.distance;
                        e.1 = bearing;
                    }
                    e.2 = e.2.min(bearing);
                    e.3 = e.3.max(bearing);
                }
            }
        }
        let mut out: Vec<Detection> = seen
            .into_iter()
            .filter_map(|(index, (distance, direction_deg, left, right))| {
                let ob = world.obstacles().get(index)?;
                Some(Detection {
                    obstacle_id: ob.id(),
                    distance,
                    direction_deg,
                    height: ob.top(),
                    width_deg: right - left,
                })
            })
            .collect();
        out.sort_by(|a, b| a.distance.total_cmp(&b.distance).then(a.obstacle_id.cmp(&b.obstacle_id)));
        out
    }
}
