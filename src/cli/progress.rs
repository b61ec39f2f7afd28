//! The progress bar of `cb3a run` (standard error, only on a terminal) and the observer
//! that feeds it and the report recorder from one hook.

use std::io::IsTerminal;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};

use cb3a_federates::component::SimTime;
use cb3a_federates::messages::Message;
use cb3a_federates::report::Recorder;
use cb3a_federates::runner::{Observer, StepView};

/// Redraw the bar at most once per this many runner steps: the bar costs nothing between.
const STEPS_PER_UPDATE: u64 = 50;

/// Simulated time against the time limit, with the real-time factor.
pub struct Progress {
    bar: Option<ProgressBar>,
    started: Instant,
}

impl Progress {
    /// A bar counting simulated seconds up to `max_time`, shown only if `wanted` and
    /// standard error is a terminal.
    pub fn new(wanted: bool, max_time: f64) -> Progress {
        let bar = (wanted && std::io::stderr().is_terminal()).then(|| {
            let bar = ProgressBar::new(max_time.ceil() as u64);
            let style = ProgressStyle::with_template("{bar:30.cyan/blue} {pos:>6}/{len} s simulated {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar
        });
        Progress { bar, started: Instant::now() }
    }

    /// Prints a line on standard output without tearing the bar.
    pub fn println(&self, line: &str) {
        match &self.bar {
            Some(bar) => bar.suspend(|| println!("{line}")),
            None => println!("{line}"),
        }
    }

    fn update(&self, now: SimTime) {
        if let Some(bar) = &self.bar {
            let sim = now.as_secs_f64();
            bar.set_position(sim as u64);
            let wall = self.started.elapsed().as_secs_f64().max(1e-9);
            bar.set_message(format!("({:.0}x real time)", sim / wall));
        }
    }

    /// Removes the bar before the summary is printed.
    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// One observer for the run: the report recorder sees everything, the bar every few steps.
pub struct Watch<'a> {
    pub recorder: &'a mut Recorder,
    pub progress: &'a Progress,
}

impl Observer for Watch<'_> {
    fn on_publish(&mut self, time: SimTime, sender: &str, msg: &Message) {
        self.recorder.on_publish(time, sender, msg);
    }

    fn on_deliver(&mut self, time: SimTime, receiver: &str, msg: &Message) {
        self.recorder.on_deliver(time, receiver, msg);
    }

    fn on_step(&mut self, view: &StepView<'_>) {
        self.recorder.on_step(view);
        if view.step.micros() > 0 && (view.time.micros() / view.step.micros()) as u64 % STEPS_PER_UPDATE == 0
        {
            self.progress.update(view.time);
        }
    }
}
