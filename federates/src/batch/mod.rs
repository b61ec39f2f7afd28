//! Studies: one scenario flown over a seed range and a grid of parameter values, in parallel.
//!
//! A grid axis is a dotted scenario key (`sbed.orbit_enabled`, `detector.range_m`,
//! `world.wind.speed`) with the values it takes; the cells are every combination, and each
//! cell flies every seed. Each run is an ordinary in-process run of the scenario with the
//! cell's values written into it and the seed set (obstacle fields are drawn again), so any
//! row of a study can be flown alone with `cb3a run` and the same values. Runs are spread
//! over a work-stealing pool; the table is sorted by (cell, seed), so the same study gives
//! the same table whatever the thread count.

mod output;
mod stats;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Deserialize;

pub use output::{write_cells_csv, write_chart, write_csv, write_markdown};
pub use stats::{CellSummary, Interval, RunRow, RunVerdict, summarize, wilson};

use crate::scenario::{Scenario, ScenarioError};

/// The `[batch]` section of a scenario: what `cb3a batch` studies when the command line
/// does not say otherwise. `cb3a run` ignores it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BatchConfig {
    /// First and last seed, inclusive.
    pub seeds: Option<[u64; 2]>,
    /// Scenario keys to vary (dotted, e.g. `"sbed.orbit_enabled"`) and the values each takes.
    pub grid: BTreeMap<String, Vec<toml::Value>>,
}

/// A study could not be set up or run.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    #[error("{path}: cannot read: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: {message}")]
    Syntax { path: PathBuf, message: String },
    /// A grid key or value that does not fit the scenario.
    #[error("grid {key}{}{value}: {message}", if value.is_empty() { "" } else { " = " })]
    Grid { key: String, value: String, message: String },
    #[error("seeds: {0}")]
    Seeds(String),
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A run failed (the seed and cell say which one to fly alone).
    #[error("cell {cell} seed {seed}: {message}")]
    Run { cell: usize, seed: u64, message: String },
}

/// One grid cell: a value for every axis, in axis order.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    pub values: Vec<(String, toml::Value)>,
}

impl Cell {
    /// `key=value` pairs joined by spaces; `baseline` for a study without a grid.
    pub fn label(&self) -> String {
        if self.values.is_empty() {
            return "baseline".into();
        }
        self.values.iter().map(|(k, v)| format!("{k}={v}")).collect::<Vec<_>>().join(" ")
    }
}

/// Everything a study needs: the scenario as a TOML table, the cells and the seeds.
#[derive(Debug, Clone)]
pub struct Study {
    path: PathBuf,
    base: toml::Table,
    pub cells: Vec<Cell>,
    pub seeds: Vec<u64>,
}

/// Sets `value` at the dotted `key` of `table`, creating tables on the way.
fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let mut parts = key.split('.').peekable();
    let mut at = table;
    while let Some(part) = parts.next() {
        if part.is_empty() {
            return Err("empty key segment".into());
        }
        if parts.peek().is_none() {
            at.insert(part.to_string(), value);
            return Ok(());
        }
        let next = at.entry(part.to_string()).or_insert_with(|| toml::Value::Table(toml::Table::new()));
        at = match next {
            toml::Value::Table(t) => t,
            other => return Err(format!("{part} is a {}, not a table", other.type_str())),
        };
    }
    Err("empty key".into())
}

impl Study {
    /// Reads a scenario and its `[batch]` section; `seeds` and `grid` given here replace the
    /// section's (an axis named on the command line replaces the file's axis of that name).
    pub fn load(
        path: &Path,
        seeds: Option<[u64; 2]>,
        grid: Vec<(String, Vec<toml::Value>)>,
    ) -> Result<Study, BatchError> {
        let text = std::fs::read_to_string(path)
            .map_err(|source| BatchError::Io { path: path.to_path_buf(), source })?;
        // Parsed once as a scenario first, so a broken file is reported as `cb3a run` would.
        let scenario = Scenario::parse(&text, path)?;
        let mut base: toml::Table = toml::from_str(&text)
            .map_err(|e| BatchError::Syntax { path: path.to_path_buf(), message: e.to_string() })?;
        base.remove("batch");
        let mut axes = scenario.batch.grid.clone();
        for (k, v) in grid {
            axes.insert(k, v);
        }
        let [first, last] = seeds.or(scenario.batch.seeds).unwrap_or([scenario.seed, scenario.seed]);
        if first > last {
            return Err(BatchError::Seeds(format!("first seed {first} is after the last {last}")));
        }
        if last - first >= 1_000_000 {
            return Err(BatchError::Seeds(format!("{first}..={last} is more than a million runs per cell")));
        }
        let mut cells = vec![Cell { values: Vec::new() }];
        for (key, values) in &axes {
            if values.is_empty() {
                return Err(BatchError::Grid {
                    key: key.clone(),
                    value: "[]".into(),
                    message: "no values".into(),
                });
            }
            cells = cells
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.values.push((key.clone(), v.clone()));
                        c
                    })
                })
                .collect();
        }
        let study = Study { path: path.to_path_buf(), base, cells, seeds: (first..=last).collect() };
        // Every cell must make a valid scenario, and valid components, before anything flies.
        for cell in &study.cells {
            let scenario = study.scenario(cell, first)?;
            crate::components::build(&scenario).map_err(|e| BatchError::Grid {
                key: cell.label(),
                value: String::new(),
                message: e.to_string(),
            })?;
        }
        Ok(study)
    }

    /// The scenario of one run: the file with the cell's values, at `seed`.
    pub fn scenario(&self, cell: &Cell, seed: u64) -> Result<Scenario, BatchError> {
        let mut table = self.base.clone();
        for (key, value) in &cell.values {
            set_dotted(&mut table, key, value.clone()).map_err(|message| BatchError::Grid {
                key: key.clone(),
                value: value.to_string(),
                message,
            })?;
        }
        let grid_err =
            |message: String| BatchError::Grid { key: cell.label(), value: String::new(), message };
        let text = toml::to_string(&table).map_err(|e| grid_err(e.to_string()))?;
        let mut scenario = Scenario::parse(&text, &self.path).map_err(|e| match e {
            ScenarioError::Syntax { message, .. } | ScenarioError::Invalid { message, .. } => {
                grid_err(message)
            }
            other => BatchError::Scenario(other),
        })?;
        scenario.reseed(seed)?;
        Ok(scenario)
    }

    /// Number of runs: cells × seeds.
    pub fn len(&self) -> usize {
        self.cells.len() * self.seeds.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Flies every run on `threads` threads (0 = one per core), calling `on_done` after each
    /// (from whichever thread flew it). Rows come back in (cell, seed) order.
    pub fn run(&self, threads: usize, on_done: &(dyn Fn(&RunRow) + Sync)) -> Result<Vec<RunRow>, BatchError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|e| BatchError::Run { cell: 0, seed: 0, message: format!("thread pool: {e}") })?;
        let jobs: Vec<(usize, u64)> =
            (0..self.cells.len()).flat_map(|c| self.seeds.iter().map(move |s| (c, *s))).collect();
        pool.install(|| {
            jobs.par_iter()
                .map(|&(cell, seed)| {
                    let row = self.run_one(cell, seed)?;
                    on_done(&row);
                    Ok(row)
                })
                .collect()
        })
    }

    /// Flies one run of the study.
    pub fn run_one(&self, cell: usize, seed: u64) -> Result<RunRow, BatchError> {
        let fail = |message: String| BatchError::Run { cell, seed, message };
        let c = self.cells.get(cell).ok_or_else(|| fail("no such cell".into()))?;
        let scenario = self.scenario(c, seed)?;
        stats::fly(&scenario, cell, seed).map_err(fail)
    }
}
