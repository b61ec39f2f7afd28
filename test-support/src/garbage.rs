//! The garbage-input loop: seeded mutations of sample inputs fed to a check until a budget
//! runs out, each panic caught, counted and kept. It has no coverage feedback (that is what
//! `cargo fuzz` adds on nightly); it is the same check on stable, deterministic per seed.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::Rng;

/// When the loop stops: after `time`, after `runs` executions, whichever comes first.
#[derive(Debug, Clone, Copy, Default)]
pub struct Budget {
    pub time: Option<Duration>,
    pub runs: Option<u64>,
}

/// What one loop did.
#[derive(Debug, Clone)]
pub struct Report {
    pub executions: u64,
    pub elapsed: Duration,
    /// Inputs that made the check panic (at most [`KEPT_CRASHES`] kept).
    pub crashes: Vec<Vec<u8>>,
    /// How many executions panicked in all.
    pub crash_count: u64,
    /// Where the kept crashes were written, if a directory was given.
    pub crash_files: Vec<PathBuf>,
}

/// Crash inputs kept in memory and on disk; the count goes on past it.
pub const KEPT_CRASHES: usize = 20;

/// Longest input produced: bounded memory whatever the mutations stack up to.
pub const MAX_INPUT: usize = 1 << 16;

/// Integers that probe bounds when written into counts and lengths (big-endian 4 octets).
const EDGES: &[u32] =
    &[0, 1, 2, 0x7f, 0x80, 0xff, 0xffff, 0x7fff_ffff, 0x8000_0000, 0xffff_ffff, 0xffff_fffe];

/// Runs `check` on mutated `samples` (and on the samples as given, first) until `budget`
/// is spent. `crash_dir`, when given, receives each kept crash as `<name>-<n>.bin`.
pub fn run(
    name: &str,
    samples: &[Vec<u8>],
    seed: u64,
    budget: Budget,
    crash_dir: Option<&Path>,
    mut check: impl FnMut(&[u8]),
) -> Report {
    let start = Instant::now();
    let mut rng = Rng::new(seed);
    let mut report = Report {
        executions: 0,
        elapsed: Duration::ZERO,
        crashes: Vec::new(),
        crash_count: 0,
        crash_files: Vec::new(),
    };
    let mut pending: Vec<Vec<u8>> = samples.to_vec();
    pending.reverse();
    loop {
        let out_of_time = budget.time.is_some_and(|t| start.elapsed() >= t);
        let out_of_runs = budget.runs.is_some_and(|r| report.executions >= r);
        if out_of_time || out_of_runs || (budget.time.is_none() && budget.runs.is_none()) {
            break;
        }
        let input = pending.pop().unwrap_or_else(|| mutant(&mut rng, samples));
        report.executions += 1;
        if catch_unwind(AssertUnwindSafe(|| check(&input))).is_err() {
            report.crash_count += 1;
            if report.crashes.len() < KEPT_CRASHES {
                if let Some(dir) = crash_dir {
                    let path = dir.join(format!("{name}-{}.bin", report.crashes.len()));
                    if std::fs::create_dir_all(dir).and_then(|()| std::fs::write(&path, &input)).is_ok() {
                        report.crash_files.push(path);
                    }
                }
                report.crashes.push(input);
            }
        }
    }
    report.elapsed = start.elapsed();
    report
}

/// One input: random bytes now and then, else a sample (or nothing) with a few mutations.
pub fn mutant(rng: &mut Rng, samples: &[Vec<u8>]) -> Vec<u8> {
    if samples.is_empty() || rng.one_in(16) {
        let n = rng.below(256);
        return rng.bytes(n);
    }
    let mut bytes = rng.pick(samples).cloned().unwrap_or_default();
    for _ in 0..1 + rng.below(8) {
        mutate(rng, &mut bytes, samples);
    }
    bytes.truncate(MAX_INPUT);
    bytes
}

fn mutate(rng: &mut Rng, bytes: &mut Vec<u8>, samples: &[Vec<u8>]) {
    let len = bytes.len();
    let at = rng.below(len + 1);
    match rng.below(9) {
        // Flip one bit.
        0 if len > 0 => {
            let i = rng.below(len);
            bytes[i] ^= 1 << rng.below(8);
        }
        // Overwrite a byte.
        1 if len > 0 => {
            let i = rng.below(len);
            bytes[i] = rng.next_u64() as u8;
        }
        // Insert a few random bytes.
        2 => {
            let n = 1 + rng.below(8);
            let fresh = rng.bytes(n);
            bytes.splice(at..at, fresh);
        }
        // Delete a run.
        3 if len > 0 => {
            let end = (at + 1 + rng.below(16)).min(len);
            bytes.drain(at.min(len - 1)..end.max(at.min(len - 1)));
        }
        // Repeat a run (nesting, long lists).
        4 if len > 0 => {
            let from = rng.below(len);
            let end = (from + 1 + rng.below(32)).min(len);
            let run: Vec<u8> = bytes[from..end].to_vec();
            for _ in 0..1 + rng.below(4) {
                bytes.splice(at..at, run.iter().copied());
            }
        }
        // A bound-probing integer, big-endian, where a count or length may sit.
        5 => {
            let v = rng.pick(EDGES).copied().unwrap_or(0).to_be_bytes();
            let end = (at + 4).min(len);
            bytes.splice(at..end, v);
        }
        // Cut the end off.
        6 => bytes.truncate(at),
        // Splice in part of another sample.
        7 => {
            if let Some(other) = rng.pick(samples) {
                let from = rng.below(other.len() + 1);
                let end = (from + rng.below(64)).min(other.len());
                bytes.splice(at..at, other[from..end].iter().copied());
            }
        }
        // Swap two bytes.
        _ if len > 1 => {
            let (i, j) = (rng.below(len), rng.below(len));
            bytes.swap(i, j);
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn panics_are_caught_counted_and_kept_and_the_seed_decides_the_inputs() {
        let samples = vec![b"hello".to_vec()];
        let budget = Budget { time: None, runs: Some(500) };
        let report = run("t", &samples, 1, budget, None, |data| assert!(!data.contains(&b'!')));
        assert_eq!(report.executions, 500);
        assert!(report.crash_count > 0 && !report.crashes.is_empty());
        assert!(report.crashes.iter().all(|c| c.contains(&b'!')));
        let mut first = Vec::new();
        run("t", &samples, 9, Budget { time: None, runs: Some(50) }, None, |d| first.push(d.to_vec()));
        let mut again = Vec::new();
        run("t", &samples, 9, Budget { time: None, runs: Some(50) }, None, |d| again.push(d.to_vec()));
        assert_eq!(first, again);
        assert_eq!(first[0], b"hello", "samples go first, as given");
        assert!(first.iter().all(|d| d.len() <= MAX_INPUT));
    }
}
