//! The world model: terrain, wind and static obstacles, with swept collision queries.
//!
//! Collisions are found on the swept path of a small sphere between two
//! positions (a shape cast), never by testing end points only, so a fast
//! aircraft cannot tunnel through a thin mast between two steps.
//!
//! Every obstacle query goes through a bounding-volume hierarchy over the obstacles'
//! boxes, so a query costs about the logarithm of the obstacle count plus the obstacles
//! actually near it: a field of thousands costs little more than a handful.

use std::collections::HashSet;

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, TraversalAction};
use parry3d_f64::query::{self, Ray, ShapeCastOptions};
use parry3d_f64::shape::{Ball, Segment};
use serde::{Deserialize, Serialize};

use super::obstacle::{Obstacle, ObstacleConfig};
use super::terrain::{Terrain, TerrainConfig};
use super::wind::{Wind, WindConfig};

/// Errors building a [`World`] from its configuration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WorldError {
    /// The terrain description is invalid.
    #[error("terrain: {0}")]
    Terrain(String),
    /// The wind description is invalid.
    #[error("wind: {0}")]
    Wind(String),
    /// An obstacle description is invalid.
    #[error("obstacle {id}: {reason}")]
    Obstacle {
        /// The offending obstacle's id.
        id: u32,
        /// What is wrong with it.
        reason: String,
    },
    /// Two obstacles share one id.
    #[error("obstacle id {0} is used twice")]
    DuplicateId(u32),
}

/// The world as loaded from a scenario file.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorldConfig {
    /// Ground shape.
    pub terrain: TerrainConfig,
    /// Mean wind and gusts.
    pub wind: WindConfig,
    /// Static obstacles.
    pub obstacles: Vec<ObstacleConfig>,
}

/// What a swept path hit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum HitTarget {
    /// The terrain.
    Ground,
    /// An obstacle.
    Obstacle {
        /// The obstacle's id.
        id: u32,
        /// The obstacle's name.
        name: String,
    },
}

/// The first contact along a swept path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hit {
    /// Fraction of the path (0 = start, 1 = end) at which contact happens.
    pub fraction: f64,
    /// What was hit.
    pub target: HitTarget,
    /// Position of the sphere's centre at contact (m, ENU).
    pub point: Point3<f64>,
}

/// Distance from a query point or segment to one obstacle's surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// The obstacle's id.
    pub id: u32,
    /// Distance (m); 0 when touching or inside.
    pub distance: f64,
}

/// A ray stopped by an obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct RayHit {
    /// Index of the obstacle in [`World::obstacles`].
    pub index: usize,
    /// Distance from the ray origin (m).
    pub distance: f64,
}

/// Terrain, wind and obstacles.
#[derive(Debug, Clone)]
pub struct World {
    terrain: Terrain,
    wind: Wind,
    obstacles: Vec<Obstacle>,
    /// Leaf `i` is the box of `obstacles[i]`.
    index: Bvh,
}

impl World {
    /// Validates `config`; `seed` drives the gusts.
    pub fn new(config: &WorldConfig, seed: u64) -> Result<Self, WorldError> {
        let terrain = Terrain::new(config.terrain.clone())?;
        let wind = Wind::new(&config.wind, seed)?;
        let mut seen = HashSet::new();
        let mut obstacles = Vec::with_capacity(config.obstacles.len());
        for o in &config.obstacles {
            if !seen.insert(o.id) {
                return Err(WorldError::DuplicateId(o.id));
            }
            obstacles.push(Obstacle::new(o, &terrain)?);
        }
        let index = Bvh::from_iter(BvhBuildStrategy::Binned, obstacles.iter().map(|o| *o.aabb()).enumerate());
        Ok(Self { terrain, wind, obstacles, index })
    }

    /// The terrain.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// The wind field.
    pub fn wind(&self) -> &Wind {
        &self.wind
    }

    /// The obstacles, in configuration order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// First contact of a sphere of `radius` moving straight from `from` to `to`,
    /// with the ground or any obstacle; `None` when the whole path is clear.
    pub fn sweep(&self, from: &Point3<f64>, to: &Point3<f64>, radius: f64) -> Option<Hit> {
        let motion = to - from;
        let ball = Ball::new(radius.max(1e-6));
        let start = Isometry3::translation(from.x, from.y, from.z);
        let options = ShapeCastOptions::with_max_time_of_impact(1.0);
        let mut best: Option<(f64, HitTarget)> = self
            .terrain
            .first_contact([from.x, from.y, from.z], [to.x, to.y, to.z], radius)
            .map(|t| (t, HitTarget::Ground));
        let swept = swept_aabb(from, to, radius);
        // Candidates in index order, so equal times of impact resolve to the first obstacle
        // configured, whatever shape the tree has.
        let mut candidates: Vec<usize> = self.index.intersect_aabb(&swept).map(|i| i as usize).collect();
        candidates.sort_unstable();
        for ob in candidates.into_iter().filter_map(|i| self.obstacles.get(i)) {
            // Every shape built here is a convex support map, which parry always
            // supports; an `Err` cannot happen and would mean "no contact found".
            let hit =
                query::cast_shapes(&start, &motion, &ball, ob.pose(), &Vector3::zeros(), ob.shape(), options);
            if let Ok(Some(h)) = hit
                && best.as_ref().is_none_or(|(t, _)| h.time_of_impact < *t)
            {
                best = Some((
                    h.time_of_impact,
                    HitTarget::Obstacle { id: ob.id(), name: ob.name().to_string() },
                ));
            }
        }
        best.map(|(fraction, target)| Hit { fraction, target, point: from + motion * fraction })
    }

    /// The nearest obstacle a ray meets within `max_distance`; `dir` need not be unit.
    pub fn cast_ray(&self, origin: &Point3<f64>, dir: &Vector3<f64>, max_distance: f64) -> Option<RayHit> {
        let n = dir.norm();
        if n <= 0.0 {
            return None;
        }
        let ray = Ray::new(*origin, dir / n);
        let mut best: Option<RayHit> = None;
        self.index.traverse(|node| {
            let reach = best.as_ref().map_or(max_distance, |b| b.distance);
            if node.cast_ray(&ray, reach) > reach {
                return TraversalAction::Prune;
            }
            let Some(index) = node.leaf_data().map(|i| i as usize) else {
                return TraversalAction::Continue;
            };
            let Some(ob) = self.obstacles.get(index) else { return TraversalAction::Continue };
            // Nearest wins; at equal distance the first configured, as a plain scan would.
            if let Some(d) = ob.shape().cast_ray(ob.pose(), &ray, max_distance, true)
                && best.as_ref().is_none_or(|b| d < b.distance || (d == b.distance && index < b.index))
            {
                best = Some(RayHit { index, distance: d });
            }
            TraversalAction::Continue
        });
        best
    }

    /// Whether some obstacle's box comes within `reach` of `p` on every axis. When none
    /// does, no ray of length `reach` from `p` can meet anything.
    pub fn any_obstacle_near(&self, p: &Point3<f64>, reach: f64) -> bool {
        let r = Vector3::repeat(reach);
        self.index.intersect_aabb(&Aabb::new(p - r, p + r)).next().is_some()
    }

    /// Distance from a point to every obstacle.
    pub fn clearances_from_point(&self, p: &Point3<f64>) -> Vec<Clearance> {
        self.obstacles
            .iter()
            .map(|ob| Clearance { id: ob.id(), distance: ob.shape().distance_to_point(ob.pose(), p, true) })
            .collect()
    }

    /// Distance from a segment to every obstacle.
    pub fn clearances_from_segment(&self, a: &Point3<f64>, b: &Point3<f64>) -> Vec<Clearance> {
        let seg = Segment::new(*a, *b);
        self.obstacles
            .iter()
            .map(|ob| {
                let d = query::distance(&Isometry3::identity(), &seg, ob.pose(), ob.shape()).unwrap_or(0.0);
                Clearance { id: ob.id(), distance: d }
            })
            .collect()
    }
}

fn swept_aabb(a: &Point3<f64>, b: &Point3<f64>, r: f64) -> Aabb {
    let m = Vector3::repeat(r);
    Aabb::new(a.inf(b) - m, a.sup(b) + m)
}
