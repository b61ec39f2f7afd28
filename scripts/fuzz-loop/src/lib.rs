//! `fuzz_target!(|data: &[u8]| { ... })` as a program that runs the body in a seeded
//! garbage loop: `target [SAMPLE_DIR_OR_FILE...]`, budget from `FUZZ_SECONDS` (default 60)
//! or `FUZZ_RUNS`, seed from `FUZZ_SEED`, crash inputs kept in `FUZZ_CRASH_DIR` (default
//! `fuzz-crashes`). Prints executions and crashes; exits 1 when anything crashed.

use std::path::{Path, PathBuf};
use std::time::Duration;

use cb3a_test_support::garbage::{self, Budget};

#[macro_export]
macro_rules! fuzz_target {
    (|$data:ident: &[u8]| $body:block) => {
        fn __cb3a_fuzz_one($data: &[u8]) $body

        #[unsafe(no_mangle)]
        pub extern "C" fn main(_argc: i32, _argv: *const *const u8) -> i32 {
            $crate::run_target(env!("CARGO_BIN_NAME"), __cb3a_fuzz_one)
        }
    };
}

/// Drives one target; what the generated `main` calls.
pub fn run_target(name: &str, check: fn(&[u8])) -> i32 {
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<u64>().ok());
    let budget = match (env("FUZZ_SECONDS"), env("FUZZ_RUNS")) {
        (None, None) => Budget { time: Some(Duration::from_secs(60)), runs: None },
        (secs, runs) => Budget { time: secs.map(Duration::from_secs), runs },
    };
    let seed = env("FUZZ_SEED").unwrap_or(0xcb3a);
    let crash_dir = PathBuf::from(std::env::var("FUZZ_CRASH_DIR").unwrap_or_else(|_| "fuzz-crashes".into()));
    let mut samples = Vec::new();
    for arg in std::env::args().skip(1) {
        collect(Path::new(&arg), &mut samples);
    }
    // Panics are counted and kept below; one line each instead of a page.
    std::panic::set_hook(Box::new(|info| eprintln!("{name}: panic: {info}", name = "fuzz")));
    let report = garbage::run(name, &samples, seed, budget, Some(&crash_dir), check);
    let _ = std::panic::take_hook();
    println!(
        "{name}: {} executions in {:.0} s ({} samples, seed {seed:#x}), {} crashes{}",
        report.executions,
        report.elapsed.as_secs_f64(),
        samples.len(),
        report.crash_count,
        if report.crash_files.is_empty() {
            String::new()
        } else {
            format!(" (inputs in {})", crash_dir.display())
        }
    );
    i32::from(report.crash_count > 0)
}

/// Sample inputs: a file, or every file under a directory (sorted, so runs repeat).
fn collect(path: &Path, out: &mut Vec<Vec<u8>>) {
    if path.is_file() {
        if let Ok(bytes) = std::fs::read(path) {
            out.push(bytes);
        }
        return;
    }
    let Ok(entries) = std::fs::read_dir(path) else { return };
    let mut paths: Vec<PathBuf> = entries.flatten().map(|e| e.path()).collect();
    paths.sort();
    for p in paths {
        collect(&p, out);
    }
}
