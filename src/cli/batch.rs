//! `cb3a batch SCENARIO`: a study over seeds and a parameter grid, in parallel.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Args;

use cb3a_federates::batch::{self, Study};

use super::CliError;

#[derive(Debug, Args)]
pub struct BatchArgs {
    /// Scenario file; its `[batch]` section gives the default seeds and grid.
    pub scenario: PathBuf,
    /// Seed range, `FIRST..LAST` inclusive (or one seed).
    #[arg(long)]
    pub seeds: Option<String>,
    /// A grid axis: `KEY=V1,V2,...` with a dotted scenario key, e.g.
    /// `sbed.orbit_enabled=true,false` or `detector.range_m=200,300`. Repeatable.
    #[arg(long = "grid", value_name = "KEY=VALUES")]
    pub grid: Vec<String>,
    /// Worker threads (0 = one per core).
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
    /// Write runs.csv, cells.csv, study.md and study.svg into this directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// `A..B`, `A..=B` or `A`.
pub fn parse_seeds(s: &str) -> Result<[u64; 2], CliError> {
    let bad = || CliError::Other(format!("--seeds {s:?}: expected FIRST..LAST or one seed, e.g. 1..500"));
    let num = |t: &str| t.trim().parse::<u64>().map_err(|_| bad());
    match s.split_once("..") {
        Some((a, b)) => Ok([num(a)?, num(b.strip_prefix('=').unwrap_or(b))?]),
        None => {
            let n = num(s)?;
            Ok([n, n])
        }
    }
}

/// `KEY=V1,V2`: each value read as a TOML value (`true`, `300`, `2.5`), else as a string.
pub fn parse_axis(s: &str) -> Result<(String, Vec<toml::Value>), CliError> {
    let (key, values) =
        s.split_once('=').ok_or_else(|| CliError::Other(format!("--grid {s:?}: expected KEY=V1,V2,...")))?;
    let values = values
        .split(',')
        .map(|v| {
            let v = v.trim();
            toml::from_str::<toml::Table>(&format!("v = {v}"))
                .ok()
                .and_then(|mut t| t.remove("v"))
                .unwrap_or_else(|| toml::Value::String(v.to_string()))
        })
        .collect();
    Ok((key.trim().to_string(), values))
}

fn write(dir: &std::path::Path, name: &str, text: &str) -> Result<(), CliError> {
    let path = dir.join(name);
    std::fs::write(&path, text).map_err(|e| CliError::Other(format!("{}: {e}", path.display())))
}

pub fn run(args: BatchArgs) -> Result<ExitCode, CliError> {
    let seeds = args.seeds.as_deref().map(parse_seeds).transpose()?;
    let grid = args.grid.iter().map(|g| parse_axis(g)).collect::<Result<Vec<_>, _>>()?;
    let study = Study::load(&args.scenario, seeds, grid).map_err(|e| CliError::Other(e.to_string()))?;
    eprintln!(
        "study {}: {} cells x {} seeds = {} runs",
        args.scenario.display(),
        study.cells.len(),
        study.seeds.len(),
        study.len()
    );
    let bar = indicatif::ProgressBar::new(study.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} elapsed, eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = Instant::now();
    let rows = study.run(args.threads, &|_| bar.inc(1)).map_err(|e| CliError::Other(e.to_string()))?;
    bar.finish_and_clear();
    let cells = batch::summarize(&rows, study.cells.len());
    let markdown = batch::write_markdown(&study, &rows, &cells);
    eprintln!("{} runs in {:.1?}", rows.len(), started.elapsed());
    // The aggregate is what a reader wants first: print it, and everything to --out.
    let aggregate_end = markdown.find("\n## Runs").unwrap_or(markdown.len());
    print!("{}", &markdown[..aggregate_end]);
    println!();
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| CliError::Other(format!("{}: {e}", dir.display())))?;
        write(dir, "runs.csv", &batch::write_csv(&study, &rows))?;
        write(dir, "cells.csv", &batch::write_cells_csv(&study, &cells))?;
        write(dir, "study.md", &markdown)?;
        let svg = batch::write_chart(&cells, &study.cells).map_err(CliError::Other)?;
        write(dir, "study.svg", &svg)?;
        println!("wrote runs.csv, cells.csv, study.md, study.svg to {}", dir.display());
    }
    Ok(ExitCode::SUCCESS)
}
