//! Wind: a constant mean wind plus optional seeded gusts.
//!
//! Gusts are a sum of sinusoids whose frequencies and phases are drawn once from
//! the seed, so the wind is a pure function of logical time: the same seed gives
//! the same wind at the same instant whatever the step pattern of the caller.

use nalgebra::Vector3;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;

use super::world::WorldError;

/// Gust parameters.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GustConfig {
    /// RMS gust speed (m/s) on each horizontal axis.
    pub intensity: f64,
    /// Shortest gust period (s).
    pub min_period: f64,
    /// Longest gust period (s).
    pub max_period: f64,
    /// Number of sinusoids summed per axis (more = less periodic).
    pub components: usize,
}

impl Default for GustConfig {
    fn default() -> Self {
        Self { intensity: 1.5, min_period: 2.0, max_period: 30.0, components: 6 }
    }
}

/// Wind as loaded from a scenario file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WindConfig {
    /// Mean wind speed (m/s).
    pub speed: f64,
    /// Direction the wind blows FROM, degrees clockwise from north (meteorological).
    pub from_deg: f64,
    /// Optional gusts on top of the mean wind; `None` = steady wind.
    pub gust: Option<GustConfig>,
}

impl Default for WindConfig {
    fn default() -> Self {
        Self { speed: 0.0, from_deg: 0.0, gust: None }
    }
}

#[derive(Debug, Clone, PartialEq)]
struct Sinusoid {
    omega: f64,
    phase: f64,
    amplitude: f64,
}

/// Validated wind field.
#[derive(Debug, Clone, PartialEq)]
pub struct Wind {
    mean: Vector3<f64>,
    east: Vec<Sinusoid>,
    north: Vec<Sinusoid>,
}

impl Wind {
    /// Validates the configuration and draws the gust components from `seed`.
    pub fn new(config: &WindConfig, seed: u64) -> Result<Self, WorldError> {
        if !(config.speed.is_finite() && config.speed >= 0.0 && config.from_deg.is_finite()) {
            return Err(WorldError::Wind(format!(
                "speed {} must be >= 0 and from_deg {} finite",
                config.speed, config.from_deg
            )));
        }
        // Blowing from `from_deg` means moving toward from_deg + 180°.
        let to = (config.from_deg + 180.0).to_radians();
        let mean = Vector3::new(config.speed * to.sin(), config.speed * to.cos(), 0.0);
        let (mut east, mut north) = (Vec::new(), Vec::new());
        if let Some(g) = &config.gust {
            let ok = g.intensity.is_finite()
                && g.intensity >= 0.0
                && g.min_period > 0.0
                && g.max_period >= g.min_period
                && g.max_period.is_finite()
                && g.components > 0;
            if !ok {
                return Err(WorldError::Wind(format!(
                    "gust needs intensity >= 0, 0 < min_period <= max_period, components > 0 (got {g:?})"
                )));
            }
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            // Each sinusoid of amplitude A has RMS A/√2; n of them sum to RMS A·√(n/2).
            let amplitude = g.intensity * (2.0 / g.components as f64).sqrt();
            for list in [&mut east, &mut north] {
                for _ in 0..g.components {
                    let period = rng.random_range(g.min_period..=g.max_period);
                    let phase = rng.random_range(0.0..std::f64::consts::TAU);
                    list.push(Sinusoid { omega: std::f64::consts::TAU / period, phase, amplitude });
                }
            }
        }
        Ok(Self { mean, east, north })
    }

    /// Wind velocity (m/s, ENU) at logical time `t` (s).
    pub fn at(&self, t: f64) -> Vector3<f64> {
        let sum = |s: &[Sinusoid]| s.iter().map(|c| c.amplitude * (c.omega * t + c.phase).sin()).sum::<f64>();
        self.mean + Vector3::new(sum(&self.east), sum(&self.north), 0.0)
    }

    /// The mean wind (m/s, ENU) without gusts.
    pub fn mean(&self) -> Vector3<f64> {
        self.mean
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn west_wind_blows_east() {
        let w = Wind::new(&WindConfig { speed: 10.0, from_deg: 270.0, gust: None }, 1).unwrap();
        let v = w.at(123.0);
        assert!((v.x - 10.0).abs() < 1e-9 && v.y.abs() < 1e-9);
    }

    #[test]
    fn gusts_are_seeded_and_vary() {
        let cfg = WindConfig { speed: 5.0, from_deg: 0.0, gust: Some(GustConfig::default()) };
        let (a, b, c) =
            (Wind::new(&cfg, 7).unwrap(), Wind::new(&cfg, 7).unwrap(), Wind::new(&cfg, 8).unwrap());
        assert_eq!(a.at(10.0), b.at(10.0));
        assert_ne!(a.at(10.0), c.at(10.0));
        assert_ne!(a.at(10.0), a.at(11.0));
        // RMS over a long window is close to the configured intensity.
        let n = 20_000;
        let rms =
            ((0..n).map(|i| (a.at(i as f64 * 0.1) - a.mean()).x.powi(2)).sum::<f64>() / n as f64).sqrt();
        assert!((rms - 1.5).abs() < 0.5, "rms {rms}");
    }
}
