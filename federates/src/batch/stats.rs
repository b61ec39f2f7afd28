//! What one run of a study yields (a table row) and what a cell of runs adds up to.

use crate::component::Outcome;
use crate::components::{self, AircraftComponent};
use crate::models::Phase;
use crate::runner::{self, Observer, RunOptions, StepView};
use crate::scenario::Scenario;

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunVerdict {
    Completed,
    Crashed,
    Aborted,
    /// `run.max_time` came first.
    NoOutcome,
}

impl RunVerdict {
    pub fn as_str(self) -> &'static str {
        match self {
            RunVerdict::Completed => "completed",
            RunVerdict::Crashed => "crashed",
            RunVerdict::Aborted => "aborted",
            RunVerdict::NoOutcome => "none",
        }
    }
}

/// One run of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    pub cell: usize,
    pub seed: u64,
    pub verdict: RunVerdict,
    /// What the crash or abort says (empty otherwise).
    pub detail: String,
    /// Simulated time at the end of the run (s).
    pub end_time: f64,
    /// Time off the catapult and not yet down (s).
    pub flight_time: f64,
    /// Horizontal distance flown (m).
    pub distance: f64,
    /// Closest approach to any obstacle (m to its surface); infinite without obstacles.
    pub min_clearance: f64,
    /// Time SBED spent in its Orbit state (s).
    pub orbit_time: f64,
    /// Orbits entered.
    pub orbits: u32,
}

/// Adds up a run step by step.
#[derive(Default)]
struct Tally {
    flight: f64,
    distance: f64,
    last: Option<(f64, f64)>,
    orbit: f64,
    orbits: u32,
    in_orbit: bool,
}

impl Observer for Tally {
    fn on_step(&mut self, view: &StepView<'_>) {
        let dt = view.step.as_secs_f64();
        if let Some(s) = view.aircraft() {
            if matches!(s.phase, Phase::Flying | Phase::UnderParachute) {
                self.flight += dt;
                let here = (s.position.x, s.position.y);
                if let Some((e, n)) = self.last {
                    self.distance += (here.0 - e).hypot(here.1 - n);
                }
                self.last = Some(here);
            }
        }
        let orbiting = view.sbed_state() == Some("Orbit");
        if orbiting {
            self.orbit += dt;
            self.orbits += u32::from(!self.in_orbit);
        }
        self.in_orbit = orbiting;
    }
}

/// Flies `scenario` in this process and reduces the run to its row.
pub(super) fn fly(scenario: &Scenario, cell: usize, seed: u64) -> Result<RunRow, String> {
    let built = components::build(scenario).map_err(|e| e.to_string())?;
    let mut tally = Tally::default();
    let report =
        runner::run(scenario, built, RunOptions { observer: Some(&mut tally), ..Default::default() })
            .map_err(|e| e.to_string())?;
    let (verdict, detail) = match &report.outcome {
        Some(Outcome::Completed { .. }) => (RunVerdict::Completed, String::new()),
        Some(Outcome::Crashed { detail, .. }) => (RunVerdict::Crashed, detail.clone()),
        Some(Outcome::Aborted { detail, .. }) => (RunVerdict::Aborted, detail.clone()),
        None => (RunVerdict::NoOutcome, String::new()),
    };
    let min_clearance = report
        .components
        .iter()
        .find_map(|c| c.as_any().downcast_ref::<AircraftComponent>())
        .map_or(f64::INFINITY, |a| a.min_clearance().values().copied().fold(f64::INFINITY, f64::min));
    Ok(RunRow {
        cell,
        seed,
        verdict,
        detail,
        end_time: report.end_time.as_secs_f64(),
        flight_time: tally.flight,
        distance: tally.distance,
        min_clearance,
        orbit_time: tally.orbit,
        orbits: tally.orbits,
    })
}

/// A proportion's 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub low: f64,
    pub high: f64,
}

/// Wilson score interval at 95 % for `k` successes in `n` trials: unlike the normal
/// approximation it stays inside [0, 1] and is not empty at 0 or n successes.
pub fn wilson(k: usize, n: usize) -> Interval {
    if n == 0 {
        return Interval { low: 0.0, high: 1.0 };
    }
    const Z: f64 = 1.959_963_984_540_054;
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = Z * Z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    Interval { low: (centre - half).max(0.0), high: (centre + half).min(1.0) }
}

/// The aggregate of one grid cell.
#[derive(Debug, Clone, PartialEq)]
pub struct CellSummary {
    pub cell: usize,
    pub runs: usize,
    pub completed: usize,
    pub crashed: usize,
    pub completion: Interval,
    pub collision: Interval,
    /// Smallest closest approach over the cell's runs (m).
    pub min_clearance: f64,
    /// Mean of the runs' closest approaches, over runs that had obstacles (m).
    pub mean_clearance: f64,
    pub mean_orbit_time: f64,
    pub mean_flight_time: f64,
}

impl CellSummary {
    pub fn completion_rate(&self) -> f64 {
        self.completed as f64 / self.runs.max(1) as f64
    }

    pub fn collision_rate(&self) -> f64 {
        self.crashed as f64 / self.runs.max(1) as f64
    }
}

/// One summary per cell, in cell order; `cells` is the number of cells of the study.
pub fn summarize(rows: &[RunRow], cells: usize) -> Vec<CellSummary> {
    (0..cells)
        .map(|cell| {
            let runs: Vec<&RunRow> = rows.iter().filter(|r| r.cell == cell).collect();
            let n = runs.len();
            let count = |v: RunVerdict| runs.iter().filter(|r| r.verdict == v).count();
            let (completed, crashed) = (count(RunVerdict::Completed), count(RunVerdict::Crashed));
            let finite: Vec<f64> = runs.iter().map(|r| r.min_clearance).filter(|d| d.is_finite()).collect();
            let mean = |f: fn(&RunRow) -> f64| runs.iter().map(|r| f(r)).sum::<f64>() / n.max(1) as f64;
            CellSummary {
                cell,
                runs: n,
                completed,
                crashed,
                completion: wilson(completed, n),
                collision: wilson(crashed, n),
                min_clearance: finite.iter().copied().fold(f64::INFINITY, f64::min),
                mean_clearance: if finite.is_empty() {
                    f64::INFINITY
                } else {
                    finite.iter().sum::<f64>() / finite.len() as f64
                },
                mean_orbit_time: mean(|r| r.orbit_time),
                mean_flight_time: mean(|r| r.flight_time),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_published_values() {
        // 0 of 10 and 5 of 10 (Wilson 1927; Newcombe 1998, table I).
        let i = wilson(0, 10);
        assert!(i.low == 0.0 && (i.high - 0.2775).abs() < 1e-4, "{i:?}");
        let i = wilson(5, 10);
        assert!((i.low - 0.2366).abs() < 1e-4 && (i.high - 0.7634).abs() < 1e-4, "{i:?}");
        let i = wilson(81, 263);
        assert!((i.low - 0.2553).abs() < 1e-4 && (i.high - 0.3662).abs() < 1e-4, "{i:?}");
    }
}
