//! `cb3a run SCENARIO` (a whole federation in one process) and `cb3a federate NAME`
//! (one component as its own process, against a running RTI or IPC central).

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};

use cb3a_federates::component::{LogLine, Outcome, SimTime};
use cb3a_federates::messages::{Message, interactions, types};
use cb3a_federates::runner::{self, RunOptions};
use cb3a_federates::scenario::{Middleware, Scenario};

use super::CliError;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum MiddlewareArg {
    Rti,
    Ipc,
}

impl From<MiddlewareArg> for Middleware {
    fn from(m: MiddlewareArg) -> Self {
        match m {
            MiddlewareArg::Rti => Middleware::Rti,
            MiddlewareArg::Ipc => Middleware::Ipc,
        }
    }
}

/// Settings shared by `run` and `federate` that override the scenario file.
#[derive(Debug, Args)]
pub struct Overrides {
    /// Middleware for every component (overrides `run.middleware` and `run.wrappers`).
    #[arg(long, value_enum)]
    pub middleware: Option<MiddlewareArg>,
    /// RTI endpoint: `inproc` or `tcp://HOST:PORT`.
    #[arg(long)]
    pub rti: Option<String>,
    /// IPC central: `inproc` or `HOST:PORT`.
    #[arg(long)]
    pub ipc: Option<String>,
    /// Seed of every random source (overrides the scenario's).
    #[arg(long)]
    pub seed: Option<u64>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (every field is documented in federations/reference.toml).
    pub scenario: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
    /// Also write the mission log as JSON lines to this file.
    #[arg(long)]
    pub log_json: Option<PathBuf>,
    /// Print only the outcome, not every state transition.
    #[arg(long, short)]
    pub quiet: bool,
    /// Fly in real time and take operator commands typed on standard input through the
    /// ground station: `launch`, `home` (return home), `abort`, `fail <reason>`.
    #[arg(long)]
    pub live: bool,
}

fn load(path: &PathBuf, o: &Overrides) -> Result<Scenario, CliError> {
    let mut scenario = Scenario::load(path)?;
    if let Some(m) = o.middleware {
        scenario.run.middleware = m.into();
        scenario.run.wrappers.clear();
    }
    if let Some(rti) = &o.rti {
        scenario.run.rti = rti.clone();
    }
    if let Some(ipc) = &o.ipc {
        scenario.run.ipc = ipc.clone();
    }
    if let Some(seed) = o.seed {
        scenario.reseed(seed)?;
    }
    Ok(scenario)
}

pub fn run(args: RunArgs) -> Result<ExitCode, CliError> {
    let mut scenario = load(&args.scenario, &args.overrides)?;
    if args.live && scenario.run.pacing == 0.0 {
        scenario.run.pacing = 1.0;
    }
    let commands = if args.live { Some(console_commands()) } else { None };
    let mut inject = |_now: SimTime| -> Vec<(String, Message)> {
        let Some(rx) = &commands else { return Vec::new() };
        rx.try_iter().map(|m| ("gcs".to_string(), m)).collect()
    };
    let components = cb3a_federates::components::build(&scenario)?;
    let mut json = match &args.log_json {
        Some(p) => Some(std::io::BufWriter::new(
            std::fs::File::create(p).map_err(|e| CliError::Other(format!("{}: {e}", p.display())))?,
        )),
        None => None,
    };
    let quiet = args.quiet;
    // The log callback cannot fail the run; the first write error is kept and reported after
    // it, so a full disk never passes for a complete log.
    let mut json_error: Option<std::io::Error> = None;
    let mut print = |line: &LogLine| {
        if !quiet {
            println!("{:>10}  {:<10} {}", line.time.to_string(), line.source, line.text);
        }
        if let (Some(w), Some(j), None) = (json.as_mut(), &line.json, &json_error) {
            json_error = writeln!(w, "{j}").err();
        }
    };
    println!("scenario {} ({}), seed {}", scenario.name, scenario.path.display(), scenario.seed);
    let options = RunOptions { on_log: Some(&mut print), inject: Some(&mut inject), ..Default::default() };
    let report = runner::run(&scenario, components, options)?;
    if let (Some(path), Some(w)) = (&args.log_json, json.as_mut()) {
        if let Some(e) = json_error.take().or_else(|| w.flush().err()) {
            return Err(CliError::Other(format!("{}: cannot write the JSON log: {e}", path.display())));
        }
    }
    let speed = report.end_time.as_secs_f64() / report.wall_time.as_secs_f64().max(1e-9);
    println!(
        "ran {} steps ({} simulated) in {:.2?}: {:.0}x real time",
        report.steps, report.end_time, report.wall_time, speed
    );
    match &report.outcome {
        Some(o @ Outcome::Completed { .. }) => {
            println!("outcome: {o}");
            Ok(ExitCode::SUCCESS)
        }
        Some(o) => {
            println!("outcome: {o}");
            Ok(ExitCode::from(2))
        }
        None => {
            println!("outcome: none by run.max_time = {} s", scenario.run.max_time);
            Ok(ExitCode::from(3))
        }
    }
}

/// Reads operator commands from standard input on a thread of their own (the simulation
/// never waits for the console) and turns each line into the ground station's message.
fn console_commands() -> std::sync::mpsc::Receiver<Message> {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        eprintln!("operator: type launch, home, abort or fail <reason>");
        for line in std::io::stdin().lines() {
            let Ok(line) = line else { break };
            let (word, rest) = line.trim().split_once(' ').unwrap_or((line.trim(), ""));
            let msg = match word {
                "launch" => Message::Launch(interactions::Launch::default()),
                "home" => Message::OperatorOverride(interactions::OperatorOverride {
                    command: types::OverrideCommandEnum::ReturnHome,
                }),
                "abort" => Message::OperatorOverride(interactions::OperatorOverride {
                    command: types::OverrideCommandEnum::Abort,
                }),
                "fail" => {
                    Message::CriticalFailure(interactions::CriticalFailure { reason: rest.to_string() })
                }
                "" => continue,
                other => {
                    eprintln!("operator: unknown command {other:?} (launch, home, abort, fail <reason>)");
                    continue;
                }
            };
            if tx.send(msg).is_err() {
                break;
            }
        }
    });
    rx
}

#[derive(Debug, Args)]
pub struct FederateArgs {
    /// Component to run: gcs, sbed, planner, autopilot, recovery, gps, detector, aircraft.
    pub name: String,
    /// Scenario file shared by every process of the federation.
    #[arg(long)]
    pub scenario: PathBuf,
    #[command(flatten)]
    pub overrides: Overrides,
}

/// Runs one component as its own process: start `cb3a rti --listen ADDR` (or `cb3a ipc
/// central`) first, then one `cb3a federate NAME --scenario FILE --rti tcp://ADDR` per
/// component, on any machines that reach the server.
pub fn federate(args: FederateArgs) -> Result<ExitCode, CliError> {
    // Checked before anything runs: an unknown name would otherwise join no component and
    // idle to run.max_time, then exit as if it had done its job.
    if !cb3a_federates::components::NAMES.contains(&args.name.as_str()) {
        return Err(cb3a_federates::components::BuildError::Unknown { name: args.name }.into());
    }
    let scenario = load(&args.scenario, &args.overrides)?;
    let all = cb3a_federates::components::build(&scenario)?;
    let name = args.name.clone();
    let mut print =
        |line: &LogLine| println!("{:>10}  {:<10} {}", line.time.to_string(), line.source, line.text);
    let report = runner::run_one(
        &scenario,
        all,
        &args.name,
        RunOptions { on_log: Some(&mut print), ..Default::default() },
    )?;
    println!("{name}: ran {} steps to {} in {:.2?}", report.steps, report.end_time, report.wall_time);
    if let Some(o) = &report.outcome {
        println!("outcome: {o}");
    }
    match report.end {
        runner::RunEnd::MemberLeft => {
            eprintln!("{name}: a member left the federation before the mission was over");
            Ok(ExitCode::from(4))
        }
        runner::RunEnd::MaxTime => {
            eprintln!(
                "{name}: stopped at run.max_time = {} s before the mission was over",
                scenario.run.max_time
            );
            Ok(ExitCode::from(3))
        }
        runner::RunEnd::Outcome | runner::RunEnd::MissionOver => Ok(ExitCode::SUCCESS),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_component_name_is_refused_before_anything_runs() {
        let args = FederateArgs {
            name: "autopliot".into(),
            scenario: PathBuf::from("no/such/scenario.toml"),
            overrides: Overrides { middleware: None, rti: None, ipc: None, seed: None },
        };
        let err = federate(args).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(err.contains("\"autopliot\"") && err.contains("autopilot"), "{err}");
    }
}
