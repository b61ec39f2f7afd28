//! `cb3a`: one binary in front of the whole product.
//!
//! Each subcommand lives in its own module under `cli/`; this file only parses the
//! command line and turns errors into a message and a non-zero exit code.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    quiet_on_closed_stdout();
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

/// `cb3a run ... | head` closes standard output while subcommands still `println!`, which
/// then panics with "failed printing to stdout: Broken pipe". A reader that stopped reading
/// is not an error of ours: end quietly with success. Every other panic reports as usual.
fn quiet_on_closed_stdout() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or_default();
        let broken = std::io::Error::from(std::io::ErrorKind::BrokenPipe);
        if message.starts_with("failed printing to stdout")
            && (message.contains("Broken pipe") || message.contains(&broken.to_string()))
        {
            std::process::exit(0);
        }
        default(info);
    }));
}
