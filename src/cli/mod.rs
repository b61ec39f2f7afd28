//! Command-line front end: argument structs and dispatch.

mod batch;
mod bench;
mod bench_mission;
mod fom;
mod progress;
mod replay;
mod run;
mod sbed;
mod servers;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use run::exit;

/// CB3A: component-based three-layer autonomy for UAVs, as an HLA-style federation.
#[derive(Debug, Parser)]
#[command(name = "cb3a", version, about)]
pub struct Cli {
    /// More log output (-v: debug, -vv: trace). RUST_LOG overrides.
    #[arg(short, long, global = true, action = clap::ArgAction::Count)]
    pub verbose: u8,
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario: the whole federation in this process, as fast as the CPU allows.
    Run(run::RunArgs),
    /// Run one component of a scenario as its own process against a running RTI or central.
    Federate(run::FederateArgs),
    /// Serve the RTI over TCP (for federates in other processes or on other machines).
    Rti(servers::RtiArgs),
    /// The CMU-IPC-compatible middleware.
    #[command(subcommand)]
    Ipc(servers::IpcCommand),
    /// Replay a run recorded with `cb3a run --record FILE`, without the middleware.
    Replay(replay::ReplayArgs),
    /// A study: one scenario over a seed range and a parameter grid, in parallel.
    Batch(batch::BatchArgs),
    /// Benchmarks of the middleware (each prints its baseline from the same run).
    #[command(subcommand)]
    Bench(bench::BenchCommand),
    /// Read, check and generate code from FOM modules.
    #[command(subcommand)]
    Fom(fom::FomCommand),
    /// The SBED sequencer's statecharts: draw and check them.
    #[command(subcommand)]
    Sbed(sbed::SbedCommand),
}

/// A failed command: the message is shown to the user as is.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    Fom(#[from] cb3a_fom::FomError),
    #[error(transparent)]
    Codegen(#[from] cb3a_codegen::CodegenError),
    #[error(transparent)]
    Sbed(#[from] cb3a_sbed::LoadError),
    #[error(transparent)]
    Scenario(#[from] cb3a_federates::scenario::ScenarioError),
    #[error(transparent)]
    Build(#[from] cb3a_federates::components::BuildError),
    #[error(transparent)]
    Run(#[from] cb3a_federates::runner::RunError),
    #[error(transparent)]
    Rti(#[from] cb3a_rti::RtiError),
    #[error(transparent)]
    Ipc(#[from] cb3a_ipc::IpcError),
    #[error("{0}")]
    Other(String),
}

pub fn init_tracing(verbose: u8) {
    let default = match verbose {
        0 => "warn",
        1 => "debug",
        _ => "trace",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(default));
    // Colour codes only for a person at a terminal: in a file or a pipe they are noise.
    let ansi = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(ansi)
        .try_init();
}

pub fn run(cli: Cli) -> Result<ExitCode, CliError> {
    match cli.command {
        Command::Run(args) => run::run(args),
        Command::Federate(args) => run::federate(args),
        Command::Rti(args) => servers::run_rti(args),
        Command::Ipc(cmd) => servers::run_ipc(cmd),
        Command::Batch(args) => batch::run(args),
        Command::Replay(args) => replay::run(args),
        Command::Bench(cmd) => bench::run(cmd),
        Command::Fom(cmd) => fom::run(cmd),
        Command::Sbed(cmd) => sbed::run(cmd),
    }
}
