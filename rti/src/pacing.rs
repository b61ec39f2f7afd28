//! Optional pacing for live runs: a federate may not advance to logical time t before
//! `t / factor` of wall-clock time has passed since pacing started. Lives in the driver
//! (the ambassador), never in the core; without it a federation runs as fast as the CPU
//! and the grant algorithm allow.

use std::time::{Duration, Instant};

use crate::types::LogicalTime;

#[derive(Debug, Clone)]
pub(crate) struct Pacer {
    factor: f64,
    start: Instant,
    origin: LogicalTime,
}

impl Pacer {
    /// `factor` 1.0 = real time, 10.0 = ten times faster than real time.
    pub fn new(factor: f64, origin: LogicalTime) -> Option<Pacer> {
        (factor.is_finite() && factor > 0.0).then(|| Pacer { factor, start: Instant::now(), origin })
    }

    /// Sleeps until the wall clock has caught up with logical time `t`.
    pub fn wait_for(&self, t: LogicalTime) {
        let logical_us = t.0.saturating_sub(self.origin.0).max(0) as f64;
        let due = self.start + Duration::from_secs_f64(logical_us / 1e6 / self.factor);
        let now = Instant::now();
        if due > now {
            std::thread::sleep(due - now);
        }
    }
}
