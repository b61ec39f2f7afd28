//! `cb3a replay FILE`: a recorded run played again without the middleware.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;

use cb3a_federates::component::LogLine;
use cb3a_federates::record::{Recording, ReplayOptions, replay};

use super::CliError;

#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// A recording made by `cb3a run --record FILE`.
    pub recording: PathBuf,
    /// Re-drive only this component against the recorded others (e.g. `sbed`).
    #[arg(long)]
    pub federate: Option<String>,
    /// The SBED statechart to use instead of the recorded scenario's.
    #[arg(long)]
    pub chart: Option<PathBuf>,
    /// Write the run's report files (summary, trajectory, pictures, KML, GeoJSON) into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print only the verdict, not the replayed state log.
    #[arg(long, short)]
    pub quiet: bool,
}

fn line(l: &LogLine) -> String {
    format!("{:>10}  {:<10} {}", l.time.to_string(), l.source, l.text)
}

pub fn run(args: ReplayArgs) -> Result<ExitCode, CliError> {
    let other = |e: cb3a_federates::record::RecordError| CliError::Other(e.to_string());
    let recording = Recording::load(&args.recording).map_err(other)?;
    let options = ReplayOptions { federate: args.federate.clone(), chart: args.chart.clone() };
    let scenario = recording.scenario().map_err(other)?;
    let mut report = match &args.out {
        Some(_) => Some(
            cb3a_federates::report::Recorder::new(&scenario, true)
                .map_err(|e| CliError::Other(e.to_string()))?,
        ),
        None => None,
    };
    let observer = report.as_mut().map(|r| r as &mut dyn cb3a_federates::runner::Observer);
    let result = replay(&recording, &options, observer).map_err(other)?;
    if !args.quiet {
        for l in &result.log {
            println!("{}", line(l));
        }
    }
    println!("replayed {} steps to {} of {}", result.steps, result.end_time, args.recording.display());
    let recorded: Vec<LogLine> = recording
        .log()
        .into_iter()
        .filter(|l| args.federate.as_ref().is_none_or(|f| *f == l.source))
        .collect();
    let identical = recorded.len() == result.log.len()
        && recorded.iter().zip(&result.log).all(|(a, b)| line(a) == line(b) && a.json == b.json);
    let mut code = ExitCode::SUCCESS;
    if identical {
        println!("state log: identical to the recording ({} lines)", recorded.len());
    } else {
        let at = recorded.iter().zip(&result.log).position(|(a, b)| line(a) != line(b) || a.json != b.json);
        let at = at.unwrap_or(recorded.len().min(result.log.len()));
        println!("state log: differs from the recording at line {}", at + 1);
        println!("  recorded: {}", recorded.get(at).map(line).unwrap_or_else(|| "(end)".into()));
        println!("  replayed: {}", result.log.get(at).map(line).unwrap_or_else(|| "(end)".into()));
        code = ExitCode::from(1);
    }
    match &result.divergence {
        None => println!("publications: identical to the recording"),
        Some(d) => {
            println!("publications: {} first differs at {}", d.component, d.time);
            println!("  recorded: {:?}", d.recorded);
            println!("  replayed: {:?}", d.replayed);
            code = ExitCode::from(1);
        }
    }
    if let (Some(dir), Some(rec)) = (&args.out, report) {
        let finished = rec.finish(result.outcome.clone(), result.end_time, &result.log);
        finished.write_all(dir, scenario.run.step.max(0.1)).map_err(|e| CliError::Other(e.to_string()))?;
        println!("wrote {} files to {}", cb3a_federates::report::FILES.len(), dir.display());
    }
    Ok(code)
}
