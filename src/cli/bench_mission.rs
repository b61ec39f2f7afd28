//! `cb3a bench mission`: the figures of the speed targets, each beside its baseline from the
//! same run.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use clap::Args;

use cb3a_federates::batch::{self, Study};
use cb3a_federates::fields::FieldConfig;
use cb3a_federates::runner::{self, RunOptions};
use cb3a_federates::scenario::{Middleware, Scenario};

use super::CliError;

#[derive(Debug, Args)]
pub struct MissionArgs {
    /// The mission flown.
    #[arg(long, default_value = "federations/geosurv2/mission.toml")]
    pub scenario: PathBuf,
    /// The study flown for the thread-scaling figure (its first cell x seeds).
    #[arg(long, default_value = "federations/geosurv2/study-orbit.toml")]
    pub study: PathBuf,
    /// Timed repetitions of each mission figure (the fastest counts).
    #[arg(long, default_value_t = 3)]
    pub repeats: usize,
    /// Runs in the batch figure.
    #[arg(long, default_value_t = 200)]
    pub batch_runs: u64,
    /// Simulated seconds of the IPC-against-RTI figure (IPC is the slow one).
    #[arg(long, default_value_t = 60.0)]
    pub ipc_seconds: f64,
}

fn fly(scenario: &Scenario) -> Result<(Duration, f64), CliError> {
    let components = cb3a_federates::components::build(scenario)?;
    let started = Instant::now();
    let report = runner::run(scenario, components, RunOptions::default())?;
    Ok((started.elapsed(), report.end_time.as_secs_f64()))
}

/// The fastest of `repeats` runs: wall time and simulated seconds.
fn best(scenario: &Scenario, repeats: usize) -> Result<(Duration, f64), CliError> {
    let mut best: Option<(Duration, f64)> = None;
    for _ in 0..repeats.max(1) {
        let r = fly(scenario)?;
        if best.is_none_or(|b| r.0 < b.0) {
            best = Some(r);
        }
    }
    best.ok_or_else(|| CliError::Other("no run".into()))
}

/// The mission with a field of `count` obstacles too low to meet (tops 3-15 m, the plan
/// flies at 70-100 m), so every variant flies the same route and only the world differs.
fn with_low_field(base: &Scenario, count: usize) -> Result<Scenario, CliError> {
    let mut s = base.clone();
    s.obstacle_fields.push(FieldConfig {
        count,
        height: [3.0, 15.0],
        offset: [20.0, 400.0],
        keep_clear: 300.0,
        ..Default::default()
    });
    s.reseed(base.seed)?;
    Ok(s)
}

pub fn run(args: &MissionArgs) -> Result<(), CliError> {
    let base = Scenario::load(&args.scenario)?;
    println!("cb3a bench mission ({}), fastest of {} runs each", args.scenario.display(), args.repeats);
    println!("{:<46} {:>10} {:>12} {:>14}", "run", "wall s", "simulated s", "x real time");
    let row = |name: &str, (wall, sim): (Duration, f64)| {
        println!(
            "{:<46} {:>10.3} {:>12.1} {:>14.0}",
            name,
            wall.as_secs_f64(),
            sim,
            sim / wall.as_secs_f64().max(1e-9)
        );
    };
    let mission = best(&base, args.repeats)?;
    row("mission, RTI in process (target >= 3000x)", mission);

    let few = best(&with_low_field(&base, 30)?, args.repeats)?;
    let many = best(&with_low_field(&base, 2000)?, args.repeats)?;
    row("mission + 30 low obstacles", few);
    row("mission + 2000 low obstacles", many);
    println!(
        "  2000 / 30 obstacles: {:.2}x the wall time (target <= 2x)",
        many.0.as_secs_f64() / few.0.as_secs_f64()
    );

    let mut short = base.clone();
    short.run.max_time = args.ipc_seconds;
    let rti = best(&short, args.repeats)?;
    short.run.middleware = Middleware::Ipc;
    short.run.wrappers.clear();
    let ipc = best(&short, 1)?;
    row(&format!("first {} s over the RTI", args.ipc_seconds), rti);
    row(&format!("first {} s over IPC (central in process)", args.ipc_seconds), ipc);
    println!("  IPC / RTI: {:.2}x the wall time (target <= 3x)", ipc.0.as_secs_f64() / rti.0.as_secs_f64());

    let study = Study::load(&args.study, Some([1, args.batch_runs.max(1)]), Vec::new())
        .map_err(|e| CliError::Other(e.to_string()))?;
    let mut study = study;
    study.cells.truncate(1);
    let time = |threads: usize| -> Result<(Duration, String), CliError> {
        let started = Instant::now();
        let rows = study.run(threads, &|_| {}).map_err(|e| CliError::Other(e.to_string()))?;
        Ok((started.elapsed(), batch::write_csv(&study, &rows)))
    };
    let (one, table_one) = time(1)?;
    let (two, table_two) = time(2)?;
    println!(
        "batch of {} runs ({}): 1 thread {:.2} s, 2 threads {:.2} s: {:.2}x (target >= 1.8x on 2 cores); tables {}",
        study.len(),
        args.study.display(),
        one.as_secs_f64(),
        two.as_secs_f64(),
        one.as_secs_f64() / two.as_secs_f64(),
        if table_one == table_two { "identical" } else { "DIFFER" }
    );
    println!("reproduce: cb3a bench mission --repeats {} --batch-runs {}", args.repeats, args.batch_runs);
    Ok(())
}
