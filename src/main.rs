//! `cb3a`: one binary in front of the whole product.
//!
//! Each subcommand lives in its own module under `cli/`; this file only parses the
//! command line and turns errors into a message and a non-zero exit code.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = match cli::Cli::try_parse() {
        Ok(args) => args,
        Err(e) => {
            let _ = e.print();
            // --help and --version are not usage errors.
            return if e.use_stderr() { ExitCode::from(cli::exit::USAGE) } else { ExitCode::SUCCESS };
        }
    };
    cli::init_tracing(args.verbose);
    match cli::run(args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("error: {err}");
            ExitCode::from(cli::exit::BAD_INPUT)
        }
    }
}
