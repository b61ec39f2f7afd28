//! Terrain: a flat ground plane, optionally replaced by a bilinear height field.

use serde::Deserialize;

use super::world::WorldError;

/// A regular grid of terrain heights, interpolated bilinearly.
///
/// Outside the grid the height of the nearest edge is used, so the surface is
/// continuous everywhere.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeightFieldConfig {
    /// East coordinate (m, ENU) of the grid's south-west corner (column 0, row 0).
    pub origin_east: f64,
    /// North coordinate (m, ENU) of the grid's south-west corner.
    pub origin_north: f64,
    /// Distance between neighbouring grid points (m), the same east and north.
    pub spacing: f64,
    /// Number of grid points along east (≥ 2).
    pub cols: usize,
    /// Number of grid points along north (≥ 2).
    pub rows: usize,
    /// Heights (m, ENU up) row by row from the south, `rows * cols` values.
    pub heights: Vec<f64>,
}

/// Terrain description as loaded from a scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TerrainConfig {
    /// Ground height (m, ENU up) where there is no height field.
    pub flat_height: f64,
    /// Optional height field; when present it defines the ground everywhere.
    pub height_field: Option<HeightFieldConfig>,
}

impl Default for TerrainConfig {
    fn default() -> Self {
        Self { flat_height: 0.0, height_field: None }
    }
}

/// Validated terrain.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    flat: f64,
    grid: Option<HeightFieldConfig>,
}

impl Terrain {
    /// Validates a terrain description.
    pub fn new(config: TerrainConfig) -> Result<Self, WorldError> {
        if !config.flat_height.is_finite() {
            return Err(WorldError::Terrain("flat_height is not finite".into()));
        }
        if let Some(g) = &config.height_field {
            if g.cols < 2 || g.rows < 2 {
                return Err(WorldError::Terrain(format!(
                    "height_field needs at least 2x2 points, got {}x{}",
                    g.cols, g.rows
                )));
            }
            if !(g.spacing.is_finite() && g.spacing > 0.0) {
                return Err(WorldError::Terrain(format!("height_field spacing {} must be > 0", g.spacing)));
            }
            if g.cols.checked_mul(g.rows) != Some(g.heights.len()) {
                return Err(WorldError::Terrain(format!(
                    "height_field has {} heights, expected rows*cols = {}*{}",
                    g.heights.len(),
                    g.rows,
                    g.cols
                )));
            }
            if let Some(i) = g.heights.iter().position(|h| !h.is_finite()) {
                return Err(WorldError::Terrain(format!("height_field heights[{i}] is not finite")));
            }
            if !(g.origin_east.is_finite() && g.origin_north.is_finite()) {
                return Err(WorldError::Terrain("height_field origin is not finite".into()));
            }
        }
        Ok(Self { flat: config.flat_height, grid: config.height_field })
    }

    /// Ground height (m) at an east/north position.
    pub fn height_at(&self, east: f64, north: f64) -> f64 {
        match &self.grid {
            None => self.flat,
            Some(g) => {
                let (i, fx) = cell(east, g.origin_east, g.spacing, g.cols);
                let (j, fy) = cell(north, g.origin_north, g.spacing, g.rows);
                let h = |c: usize, r: usize| g.heights.get(r * g.cols + c).copied().unwrap_or(self.flat);
                let south = h(i, j) * (1.0 - fx) + h(i + 1, j) * fx;
                let north = h(i, j + 1) * (1.0 - fx) + h(i + 1, j + 1) * fx;
                south * (1.0 - fy) + north * fy
            }
        }
    }

    /// First fraction `t` in [0, 1] at which a point moving linearly from `a` to `b`
    /// (east, north, up) comes within `clearance` metres above the ground.
    ///
    /// Exact for the bilinear surface: the path is split where it crosses grid
    /// lines, and on each piece the height difference is a quadratic in `t`.
    pub fn first_contact(&self, a: [f64; 3], b: [f64; 3], clearance: f64) -> Option<f64> {
        let gap = |t: f64| {
            let p = lerp3(a, b, t);
            p[2] - clearance - self.height_at(p[0], p[1])
        };
        if gap(0.0) <= 0.0 {
            return Some(0.0);
        }
        let mut breaks = vec![0.0, 1.0];
        if let Some(g) = &self.grid {
            grid_crossings(a[0], b[0], g.origin_east, g.spacing, g.cols, &mut breaks);
            grid_crossings(a[1], b[1], g.origin_north, g.spacing, g.rows, &mut breaks);
        }
        breaks.sort_by(f64::total_cmp);
        for w in breaks.windows(2) {
            let (t0, t1) = match w {
                [t0, t1] if t1 > t0 => (*t0, *t1),
                _ => continue,
            };
            // Fit the quadratic through three samples of the piece; it is exact
            // because the surface is bilinear inside one cell.
            let tm = 0.5 * (t0 + t1);
            let (g0, gm, g1) = (gap(t0), gap(tm), gap(t1));
            if let Some(t) = first_root_quadratic(t0, t1, g0, gm, g1) {
                return Some(t);
            }
        }
        None
    }
}

fn lerp3(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t]
}

/// Cell index and fractional position of `x` along one grid axis, clamped to the grid.
fn cell(x: f64, origin: f64, spacing: f64, n: usize) -> (usize, f64) {
    let last = (n - 1) as f64;
    let u = ((x - origin) / spacing).clamp(0.0, last);
    let i = (u.floor() as usize).min(n - 2);
    (i, u - i as f64)
}

/// Pushes the fractions at which the coordinate going from `x0` to `x1` crosses grid lines.
fn grid_crossings(x0: f64, x1: f64, origin: f64, spacing: f64, n: usize, out: &mut Vec<f64>) {
    if (x1 - x0).abs() < 1e-12 {
        return;
    }
    let u0 = (x0 - origin) / spacing;
    let u1 = (x1 - origin) / spacing;
    let (lo, hi) = (u0.min(u1).max(0.0), u0.max(u1).min((n - 1) as f64));
    let mut k = lo.ceil();
    while k <= hi {
        out.push((k - u0) / (u1 - u0));
        k += 1.0;
    }
}

/// Smallest root in [t0, t1] of the quadratic through (t0,g0), (tm,gm), (t1,g1), with g0 > 0.
fn first_root_quadratic(t0: f64, t1: f64, g0: f64, gm: f64, g1: f64) -> Option<f64> {
    let h = t1 - t0;
    // g(s) = g0 + b s + c s², s in [0, 1].
    let c = 2.0 * (g1 - 2.0 * gm + g0);
    let b = g1 - g0 - c;
    let in_range = |s: f64| (0.0..=1.0).contains(&s);
    let s = if c.abs() < 1e-12 {
        if b.abs() < 1e-15 {
            return None;
        }
        Some(-g0 / b).filter(|s| in_range(*s))
    } else {
        let disc = b * b - 4.0 * c * g0;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        let mut roots = [(-b - sq) / (2.0 * c), (-b + sq) / (2.0 * c)];
        roots.sort_by(f64::total_cmp);
        roots.into_iter().find(|s| in_range(*s))
    };
    s.map(|s| t0 + s * h)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ramp() -> Terrain {
        // 3x2 grid, 100 m spacing: heights rise 0 -> 50 -> 100 going east.
        Terrain::new(TerrainConfig {
            flat_height: 0.0,
            height_field: Some(HeightFieldConfig {
                origin_east: 0.0,
                origin_north: 0.0,
                spacing: 100.0,
                cols: 3,
                rows: 2,
                heights: vec![0.0, 50.0, 100.0, 0.0, 50.0, 100.0],
            }),
        })
        .unwrap()
    }

    #[test]
    fn bilinear_interpolation_and_clamping() {
        let t = ramp();
        assert!((t.height_at(50.0, 50.0) - 25.0).abs() < 1e-9);
        assert!((t.height_at(150.0, 0.0) - 75.0).abs() < 1e-9);
        assert!((t.height_at(500.0, -300.0) - 100.0).abs() < 1e-9);
    }

    #[test]
    fn level_flight_into_rising_ground_hits_where_ground_reaches_it() {
        let t = ramp();
        let hit = t.first_contact([0.0, 50.0, 60.0], [200.0, 50.0, 60.0], 0.0).unwrap();
        assert!((hit * 200.0 - 120.0).abs() < 1e-6, "{hit}");
        assert!(t.first_contact([0.0, 50.0, 120.0], [200.0, 50.0, 120.0], 0.0).is_none());
    }

    #[test]
    fn bad_grid_is_a_typed_error() {
        let err = Terrain::new(TerrainConfig {
            flat_height: 0.0,
            height_field: Some(HeightFieldConfig {
                origin_east: 0.0,
                origin_north: 0.0,
                spacing: 10.0,
                cols: 2,
                rows: 2,
                heights: vec![0.0; 3],
            }),
        })
        .unwrap_err();
        assert!(err.to_string().contains("3 heights"), "{err}");
    }
}
