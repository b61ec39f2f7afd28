//! `cb3a sbed ...`: look at and check SBED behaviour files.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Subcommand, ValueEnum};

use super::CliError;

#[derive(Debug, Subcommand)]
pub enum SbedCommand {
    /// Draw a statechart (SCXML) as SVG or Graphviz DOT.
    Diagram {
        /// The SCXML file.
        file: PathBuf,
        /// Output file; standard output when absent.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Picture format.
        #[arg(short, long, value_enum, default_value_t = DiagramFormat::Svg)]
        format: DiagramFormat,
    },
    /// Load a statechart and report the first problem, with file:line:col.
    Check {
        /// The SCXML file.
        file: PathBuf,
    },
}

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum DiagramFormat {
    Svg,
    Dot,
}

pub fn run(cmd: SbedCommand) -> Result<ExitCode, CliError> {
    match cmd {
        SbedCommand::Diagram { file, output, format } => {
            let chart = cb3a_sbed::load_file(&file)?;
            let text = match format {
                DiagramFormat::Svg => cb3a_sbed::diagram_svg(&chart),
                DiagramFormat::Dot => cb3a_sbed::diagram_dot(&chart),
            };
            match output {
                Some(path) => std::fs::write(&path, text)
                    .map_err(|e| CliError::Other(format!("{}: cannot write: {e}", path.display())))?,
                None => print!("{text}"),
            }
            Ok(ExitCode::SUCCESS)
        }
        SbedCommand::Check { file } => {
            let chart = cb3a_sbed::load_file(&file)?;
            println!("OK: {} ({} states)", file.display(), chart.state_ids().len());
            Ok(ExitCode::SUCCESS)
        }
    }
}
