//! Static obstacles (towers, trees, buildings, power lines) and their parry3d shapes.
//!
//! Obstacles stand on the terrain: their base is the ground height under them and
//! their `height` is measured from there. parry's cylinder axis is its local y,
//! so cylinders are rotated to make that axis ENU up.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::shape::{Capsule, Cuboid, Cylinder, Shape};
use serde::Deserialize;

use super::terrain::Terrain;
use super::world::WorldError;

/// Geometry of one obstacle, tagged by `kind` in scenario files.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ObstacleShape {
    /// A vertical cylinder: tower, mast, tree.
    Cylinder {
        /// Centre [east, north] (m, ENU).
        centre: [f64; 2],
        /// Radius (m, > 0).
        radius: f64,
        /// Height above the ground under the centre (m, > 0).
        height: f64,
    },
    /// A box standing on the ground: building.
    Building {
        /// Centre of the footprint [east, north] (m, ENU).
        centre: [f64; 2],
        /// Half extents of the footprint [along x, along y] before yaw (m, > 0).
        half_extents: [f64; 2],
        /// Rotation of the footprint, degrees clockwise from north (0 = x east, y north).
        #[serde(default)]
        yaw_deg: f64,
        /// Height above the ground under the centre (m, > 0).
        height: f64,
    },
    /// A cable between two poles, modelled as a capsule of radius `clearance`.
    PowerLine {
        /// First pole [east, north] (m, ENU).
        a: [f64; 2],
        /// Second pole [east, north] (m, ENU).
        b: [f64; 2],
        /// Cable height above the ground at each pole (m, > 0).
        height: f64,
        /// Clearance radius around the cable (m, > 0): closer counts as a strike.
        clearance: f64,
    },
}

/// One obstacle as loaded from a scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ObstacleConfig {
    /// Identifier, unique in the world; reported on collision and detection.
    pub id: u32,
    /// Human-readable name for reports.
    #[serde(default)]
    pub name: String,
    /// The geometry.
    #[serde(flatten)]
    pub shape: ObstacleShape,
}

#[derive(Debug, Clone)]
enum Collider {
    Cylinder(Cylinder),
    Cuboid(Cuboid),
    Capsule(Capsule),
}

/// A validated obstacle placed in the world.
#[derive(Debug, Clone)]
pub struct Obstacle {
    id: u32,
    name: String,
    spec: ObstacleShape,
    top: f64,
    pose: Isometry3<f64>,
    collider: Collider,
    aabb: Aabb,
}

fn positive(id: u32, what: &str, v: f64) -> Result<(), WorldError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(WorldError::Obstacle { id, reason: format!("{what} must be a finite number > 0, got {v}") })
    }
}

fn finite(id: u32, what: &str, v: &[f64]) -> Result<(), WorldError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(WorldError::Obstacle { id, reason: format!("{what} is not finite: {v:?}") })
    }
}

impl Obstacle {
    /// Validates `config` and stands the obstacle on `terrain`.
    pub fn new(config: &ObstacleConfig, terrain: &Terrain) -> Result<Self, WorldError> {
        let id = config.id;
        let up_y = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
        let (pose, collider, top) = match &config.shape {
            ObstacleShape::Cylinder { centre, radius, height } => {
                finite(id, "centre", centre)?;
                positive(id, "radius", *radius)?;
                positive(id, "height", *height)?;
                let base = terrain.height_at(centre[0], centre[1]);
                let pose = Isometry3::from_parts(
                    Vector3::new(centre[0], centre[1], base + height / 2.0).into(),
                    up_y,
                );
                (pose, Collider::Cylinder(Cylinder::new(height / 2.0, *radius)), base + height)
            }
            ObstacleShape::Building { centre, half_extents, yaw_deg, height } => {
                finite(id, "centre", centre)?;
                finite(id, "yaw_deg", &[*yaw_deg])?;
                positive(id, "half_extents[0]", half_extents[0])?;
                positive(id, "half_extents[1]", half_extents[1])?;
                positive(id, "height", *height)?;
                let base = terrain.height_at(centre[0], centre[1]);
                // Clockwise from north is a negative rotation about ENU up.
                let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), -yaw_deg.to_radians());
                let pose = Isometry3::from_parts(
                    Vector3::new(centre[0], centre[1], base + height / 2.0).into(),
                    yaw,
                );
                let cuboid = Cuboid::new(Vector3::new(half_extents[0], half_extents[1], height / 2.0));
                (pose, Collider::Cuboid(cuboid), base + height)
            }
            ObstacleShape::PowerLine { a, b, height, clearance } => {
                finite(id, "a", a)?;
                finite(id, "b", b)?;
                positive(id, "height", *height)?;
                positive(id, "clearance", *clearance)?;
                let za = terrain.height_at(a[0], a[1]) + height;
                let zb = terrain.height_at(b[0], b[1]) + height;
                let cap = Capsule::new(Point3::new(a[0], a[1], za), Point3::new(b[0], b[1], zb), *clearance);
                (Isometry3::identity(), Collider::Capsule(cap), za.max(zb) + clearance)
            }
        };
        let mut ob = Self {
            id,
            name: config.name.clone(),
            spec: config.shape.clone(),
            top,
            pose,
            collider,
            aabb: Aabb::new_invalid(),
        };
        ob.aabb = ob.shape().compute_aabb(&pose);
        Ok(ob)
    }

    /// The obstacle's identifier.
    pub fn id(&self) -> u32 {
        self.id
    }

    /// The obstacle's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The geometry as configured.
    pub fn spec(&self) -> &ObstacleShape {
        &self.spec
    }

    /// Altitude (m, ENU up) of the obstacle's highest point.
    pub fn top(&self) -> f64 {
        self.top
    }

    /// The parry3d shape, positioned by [`Obstacle::pose`].
    pub fn shape(&self) -> &dyn Shape {
        match &self.collider {
            Collider::Cylinder(s) => s,
            Collider::Cuboid(s) => s,
            Collider::Capsule(s) => s,
        }
    }

    /// Where the parry3d shape sits in the ENU frame.
    pub fn pose(&self) -> &Isometry3<f64> {
        &self.pose
    }

    /// World-space bounding box, for cheap rejection before exact queries.
    pub fn aabb(&self) -> &Aabb {
        &self.aabb
    }
}
