//! Random obstacle fields: `[[obstacle_field]]` sections of a scenario turned into obstacles.
//!
//! A field says how many obstacles of which kinds and sizes, and where: scattered along the
//! plan's legs at a lateral distance from the track, or uniformly over a rectangle. The
//! draw is a pure function of the field and its seed (by default the scenario's seed mixed
//! with the field's position in the file), so a study over seeds 1..500 flies 500 different
//! fields and any one of them can be flown again from its seed alone.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use crate::models::{ObstacleConfig, ObstacleShape};

/// Most obstacles one field may ask for: bounds memory and load time on a hostile file.
pub const MAX_FIELD_OBSTACLES: usize = 100_000;

/// Draws per obstacle before a field is declared impossible to place (everything inside the
/// keep-clear circle, say).
const ATTEMPTS_PER_OBSTACLE: usize = 100;

/// Kinds of obstacle a field may draw.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FieldKind {
    Cylinder,
    Building,
    PowerLine,
}

/// Where a field's obstacles stand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Placement {
    /// Along the plan's legs (chosen with probability proportional to their length), at a
    /// lateral distance from the track drawn from `offset`, on either side.
    #[default]
    Legs,
    /// Uniformly over the rectangle `area`.
    Area,
}

/// One `[[obstacle_field]]` section (documented in `federations/README.md`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FieldConfig {
    /// How many obstacles (1 ..= [`MAX_FIELD_OBSTACLES`]).
    pub count: usize,
    /// Kinds drawn with equal probability.
    pub kinds: Vec<FieldKind>,
    /// Seed of this field; by default the scenario's seed mixed with the field's index.
    pub seed: Option<u64>,
    /// Height above the ground [min, max] (m); the cable height for power lines.
    pub height: [f64; 2],
    /// Cylinder radius [min, max] (m).
    pub radius: [f64; 2],
    /// Building half extent, each axis drawn on its own [min, max] (m).
    pub half_extent: [f64; 2],
    /// Power line span between its poles [min, max] (m).
    pub length: [f64; 2],
    /// Power line clearance radius (m).
    pub clearance: f64,
    pub placement: Placement,
    /// `legs`: lateral distance of an obstacle's centre from the track [min, max] (m).
    pub offset: [f64; 2],
    /// `legs`: ids of the waypoints whose inbound leg gets obstacles; empty = every leg.
    pub legs: Vec<i32>,
    /// `area`: [[east_min, north_min], [east_max, north_max]] (m).
    pub area: Option<[[f64; 2]; 2]>,
    /// No part of an obstacle within this horizontal distance of the catapult (m).
    pub keep_clear: f64,
    /// Id of the first obstacle; by default one more than the highest id already in the world.
    pub first_id: Option<u32>,
}

impl Default for FieldConfig {
    fn default() -> Self {
        FieldConfig {
            count: 0,
            kinds: vec![FieldKind::Cylinder, FieldKind::Building, FieldKind::PowerLine],
            seed: None,
            height: [10.0, 40.0],
            radius: [1.0, 4.0],
            half_extent: [5.0, 20.0],
            length: [40.0, 200.0],
            clearance: 1.0,
            placement: Placement::Legs,
            offset: [0.0, 100.0],
            legs: Vec::new(),
            area: None,
            keep_clear: 150.0,
            first_id: None,
        }
    }
}

/// A straight track obstacles are placed along: (start, end) as [east, north].
pub type Track = ([f64; 2], [f64; 2]);

/// What the generator needs from the rest of the scenario.
#[derive(Debug, Clone)]
pub struct FieldContext {
    /// The catapult [east, north].
    pub launch: [f64; 2],
    /// Each plan waypoint's id and inbound track.
    pub tracks: Vec<(i32, Track)>,
    /// Highest obstacle id already used, if any.
    pub max_id: Option<u32>,
}

/// Why a field cannot be generated; `field` names the offending key.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message}")]
pub struct FieldError {
    pub field: &'static str,
    pub message: String,
}

fn bad(field: &'static str, message: impl Into<String>) -> FieldError {
    FieldError { field, message: message.into() }
}

fn range(field: &'static str, r: [f64; 2], min: f64) -> Result<(), FieldError> {
    if r.iter().all(|v| v.is_finite() && *v >= min) && r[0] <= r[1] {
        Ok(())
    } else {
        Err(bad(field, format!("must be [min, max] with {min} <= min <= max, finite; got {r:?}")))
    }
}

fn draw(rng: &mut ChaCha8Rng, [lo, hi]: [f64; 2]) -> f64 {
    if lo < hi { rng.random_range(lo..=hi) } else { lo }
}

impl FieldConfig {
    fn validate(&self, ctx: &FieldContext) -> Result<(), FieldError> {
        if !(1..=MAX_FIELD_OBSTACLES).contains(&self.count) {
            return Err(bad("count", format!("must be 1 ..= {MAX_FIELD_OBSTACLES}, got {}", self.count)));
        }
        if self.kinds.is_empty() {
            return Err(bad("kinds", "needs at least one of cylinder, building, power_line"));
        }
        range("height", self.height, f64::MIN_POSITIVE)?;
        range("radius", self.radius, f64::MIN_POSITIVE)?;
        range("half_extent", self.half_extent, f64::MIN_POSITIVE)?;
        range("length", self.length, f64::MIN_POSITIVE)?;
        range("offset", self.offset, 0.0)?;
        if !(self.clearance.is_finite() && self.clearance > 0.0) {
            return Err(bad("clearance", format!("must be > 0, got {}", self.clearance)));
        }
        if !(self.keep_clear.is_finite() && self.keep_clear >= 0.0) {
            return Err(bad("keep_clear", format!("must be >= 0, got {}", self.keep_clear)));
        }
        if let Some(id) = self.legs.iter().find(|id| !ctx.tracks.iter().any(|(w, _)| w == *id)) {
            return Err(bad("legs", format!("no waypoint of the plan has id {id}")));
        }
        match (self.placement, self.area) {
            (Placement::Area, None) => {
                Err(bad("area", "placement = \"area\" needs area = [[e0, n0], [e1, n1]]"))
            }
            (Placement::Area, Some([a, b])) => {
                if a.iter().chain(&b).all(|v| v.is_finite()) && a[0] < b[0] && a[1] < b[1] {
                    Ok(())
                } else {
                    Err(bad(
                        "area",
                        format!("must be [[east_min, north_min], [east_max, north_max]], got {:?}", [a, b]),
                    ))
                }
            }
            (Placement::Legs, Some(_)) => Err(bad("area", "only used with placement = \"area\"")),
            (Placement::Legs, None) => Ok(()),
        }
    }

    /// Draws the field's obstacles with `seed` (used when the field has no `seed` of its own).
    pub fn generate(&self, seed: u64, ctx: &FieldContext) -> Result<Vec<ObstacleConfig>, FieldError> {
        self.validate(ctx)?;
        let first = match self.first_id {
            Some(id) => id,
            None => ctx
                .max_id
                .map_or(Some(1), |m| m.checked_add(1))
                .ok_or_else(|| bad("first_id", "no id left"))?,
        };
        if first.checked_add(self.count as u32 - 1).is_none() || u32::try_from(self.count).is_err() {
            return Err(bad("first_id", format!("{first} + {} obstacles overflows the ids", self.count)));
        }
        let tracks: Vec<Track> = ctx
            .tracks
            .iter()
            .filter(|(id, _)| self.legs.is_empty() || self.legs.contains(id))
            .map(|(_, t)| *t)
            .collect();
        let lengths: Vec<f64> = tracks.iter().map(|(a, b)| (b[0] - a[0]).hypot(b[1] - a[1])).collect();
        let total: f64 = lengths.iter().sum();
        if self.placement == Placement::Legs && (total.is_nan() || total <= 0.0) {
            return Err(bad("legs", "the chosen legs have no length to place obstacles along"));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed.unwrap_or(seed));
        let mut out = Vec::with_capacity(self.count);
        let mut attempts = 0;
        while out.len() < self.count {
            attempts += 1;
            if attempts > self.count * ATTEMPTS_PER_OBSTACLE {
                return Err(bad(
                    "keep_clear",
                    format!("placed only {} of {} obstacles clear of the catapult", out.len(), self.count),
                ));
            }
            let centre = match (self.placement, self.area) {
                (Placement::Area, Some([a, b])) => {
                    [rng.random_range(a[0]..b[0]), rng.random_range(a[1]..b[1])]
                }
                _ => {
                    let mut along = rng.random_range(0.0..total);
                    let mut k = 0;
                    while k + 1 < lengths.len() && along >= lengths[k] {
                        along -= lengths[k];
                        k += 1;
                    }
                    let ((a, b), len) = (tracks[k], lengths[k]);
                    let (ue, un) = ((b[0] - a[0]) / len, (b[1] - a[1]) / len);
                    let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
                    let off = side * draw(&mut rng, self.offset);
                    let t = along.min(len);
                    // The normal to the right of the track is (un, -ue).
                    [a[0] + ue * t + un * off, a[1] + un * t - ue * off]
                }
            };
            let kind = self.kinds[rng.random_range(0..self.kinds.len())];
            let height = draw(&mut rng, self.height);
            let (shape, reach) = match kind {
                FieldKind::Cylinder => {
                    let radius = draw(&mut rng, self.radius);
                    (ObstacleShape::Cylinder { centre, radius, height }, radius)
                }
                FieldKind::Building => {
                    let half_extents = [draw(&mut rng, self.half_extent), draw(&mut rng, self.half_extent)];
                    let yaw_deg = rng.random_range(0.0..180.0);
                    let reach = half_extents[0].hypot(half_extents[1]);
                    (ObstacleShape::Building { centre, half_extents, yaw_deg, height }, reach)
                }
                FieldKind::PowerLine => {
                    let half = draw(&mut rng, self.length) / 2.0;
                    let (s, c) = rng.random_range(0.0..std::f64::consts::PI).sin_cos();
                    let a = [centre[0] - half * s, centre[1] - half * c];
                    let b = [centre[0] + half * s, centre[1] + half * c];
                    (
                        ObstacleShape::PowerLine { a, b, height, clearance: self.clearance },
                        half + self.clearance,
                    )
                }
            };
            let from_launch = (centre[0] - ctx.launch[0]).hypot(centre[1] - ctx.launch[1]);
            if from_launch - reach < self.keep_clear {
                continue;
            }
            let id = first + out.len() as u32;
            out.push(ObstacleConfig { id, name: format!("field obstacle {id}"), shape });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx() -> FieldContext {
        FieldContext { launch: [0.0, 0.0], tracks: vec![(1, ([0.0, 0.0], [0.0, 2000.0]))], max_id: Some(7) }
    }

    #[test]
    fn ids_follow_the_highest_id_already_used() {
        let f = FieldConfig { count: 3, ..Default::default() };
        let ids: Vec<u32> = f.generate(1, &ctx()).unwrap().iter().map(|o| o.id).collect();
        assert_eq!(ids, [8, 9, 10]);
    }

    #[test]
    fn a_field_that_cannot_be_placed_is_an_error_not_a_hang() {
        let f = FieldConfig { count: 5, keep_clear: 1e6, ..Default::default() };
        let e = f.generate(1, &ctx()).unwrap_err();
        assert_eq!(e.field, "keep_clear");
        assert!(e.message.contains("placed only 0 of 5"), "{e}");
    }

    #[test]
    fn bad_ranges_name_their_key() {
        let f = FieldConfig { count: 1, height: [30.0, 10.0], ..Default::default() };
        assert_eq!(f.generate(1, &ctx()).unwrap_err().field, "height");
        let f = FieldConfig { count: 1, legs: vec![99], ..Default::default() };
        assert_eq!(f.generate(1, &ctx()).unwrap_err().field, "legs");
        let f = FieldConfig { count: 0, ..Default::default() };
        assert_eq!(f.generate(1, &ctx()).unwrap_err().field, "count");
    }
}
