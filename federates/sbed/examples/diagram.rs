//! Prints a chart's diagram: `cargo run -p cb3a-sbed --example diagram -- FILE.scxml [--dot]`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: diagram FILE.scxml [--dot]");
        return ExitCode::from(2);
    };
    match cb3a_sbed::load_file(path) {
        Ok(chart) => {
            let dot = args.iter().any(|a| a == "--dot");
            print!("{}", if dot { cb3a_sbed::diagram_dot(&chart) } else { cb3a_sbed::diagram_svg(&chart) });
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
