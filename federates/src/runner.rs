//! Runs a federation in one process: every component with its own wrapper, stepped in lock
//! step on logical time, as fast as the CPU allows (or paced for live runs).
//!
//! One thread drives everything in a fixed order, so a run is a pure function of the
//! scenario: same file and seed, same log. The wrappers still go through the real
//! middleware (the in-process RTI, or IPC through a central over loopback).

mod save;

pub use save::CheckpointAt;

use std::path::PathBuf;
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use crate::component::{Component, LogLine, Outcome, SimTime};
use crate::components::{AircraftComponent, AutopilotComponent, SbedComponent};
use crate::messages::Message;
use crate::models::{AircraftState, Mode};
use crate::scenario::{Middleware, Scenario};
use crate::wrapper::{
    Declaration, EndReason, FederationInfo, IpcWrapper, RtiWrapper, Tick, Wrapper, WrapperError,
};
use cb3a_rti::Endpoint;

/// The UAVSim FOM, built into the binary so a run needs no file but the scenario.
pub const UAVSIM_FOM: &str = include_str!("../../federations/uavsim/UAVSim.xml");

/// How long the runner waits for the middleware to make progress before it declares the
/// federation stuck (a federate that died, a central that went away).
const STALL_TIMEOUT: Duration = Duration::from_secs(30);

/// Rounds of ticks in which no wrapper made progress before the runner sleeps between rounds
/// instead of yielding.
const IDLE_ROUNDS_BEFORE_SLEEP: u32 = 32;
/// The sleep between idle rounds after that: far below a step's worth of wall time at the
/// speeds IPC reaches, long enough to leave the core to the thread being waited for.
const IDLE_SLEEP: Duration = Duration::from_micros(20);

/// A run could not go on.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Wrapper(#[from] WrapperError),
    #[error("step at {at}: waiting for {waiting} for {timeout:?} with no progress")]
    Stalled { at: SimTime, waiting: String, timeout: Duration },
    /// A checkpoint file could not be written, or a resume's could not be used.
    #[error(transparent)]
    Checkpoint(#[from] crate::checkpoint::CheckpointError),
    /// The federation save at `at` did not happen.
    #[error("checkpoint at {at}: {reason}")]
    Save { at: SimTime, reason: String },
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunEnd {
    /// A component (the ground station) reported the mission outcome.
    Outcome,
    /// `run.max_time` was reached first.
    MaxTime,
    /// Separate processes: the mission ended (seen through MissionEvent).
    MissionOver,
    /// Separate processes: a member left before the mission was over.
    MemberLeft,
}

/// What a finished run produced.
pub struct RunReport {
    /// `None` when the run hit `run.max_time` first, or in a process without the ground station.
    pub outcome: Option<Outcome>,
    pub end: RunEnd,
    pub end_time: SimTime,
    pub steps: u64,
    /// Every log line, in order.
    pub log: Vec<LogLine>,
    /// Every message delivered, as (time, receiver, kind name) in delivery order.
    pub deliveries: Vec<(SimTime, String, &'static str)>,
    pub wall_time: Duration,
    /// The components, for inspection after the run (trajectories, state logs).
    pub components: Vec<Box<dyn Component>>,
    /// The checkpoint folders written (`RunOptions::checkpoint`).
    pub checkpoints: Vec<PathBuf>,
}

impl std::fmt::Debug for RunReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunReport")
            .field("outcome", &self.outcome)
            .field("end", &self.end)
            .field("end_time", &self.end_time)
            .field("steps", &self.steps)
            .field("log_lines", &self.log.len())
            .field("wall_time", &self.wall_time)
            .finish_non_exhaustive()
    }
}

/// Run-time switches that do not belong in the scenario file.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Called with each log line as it is written (the CLI prints them).
    pub on_log: Option<&'a mut dyn FnMut(&LogLine)>,
    /// Record every delivery in the report (tests comparing middlewares use it).
    pub record_deliveries: bool,
    /// Called once per step before the components run; the messages it returns are
    /// published in that step by the named component, as if it had sent them. This is
    /// how an operator typing at the console acts through the ground station.
    pub inject: Option<&'a mut dyn FnMut(SimTime) -> Vec<(String, Message)>>,
    /// Sees every step's state and every message (reports, recorders, batch statistics).
    /// Without one the runner does no extra work.
    pub observer: Option<&'a mut dyn Observer>,
    /// Take a timed federation save (see [`CheckpointAt`]); the run goes on to the end.
    pub checkpoint: Option<CheckpointAt>,
    /// Go on from the checkpoint in this folder (`DIR/LABEL`) instead of from time 0; the
    /// components handed in must be freshly built from the checkpoint's scenario.
    pub resume: Option<PathBuf>,
}

/// Watches a run from the inside: the runner calls it for every message published and
/// delivered, and once per step after every component has done its work. It only reads:
/// nothing it does changes the run, so an observed run logs exactly what an unobserved one
/// does. Every method has an empty default; implement the ones you need.
pub trait Observer {
    /// `sender` published `msg` in the step at `time`; subscribers get it at the next step.
    fn on_publish(&mut self, _time: SimTime, _sender: &str, _msg: &Message) {}

    /// `msg` was delivered to `receiver` at the start of the step at `time`, in delivery order.
    fn on_deliver(&mut self, _time: SimTime, _receiver: &str, _msg: &Message) {}

    /// The step at `view.time` is done: every local component has handled its inbox and
    /// stepped.
    fn on_step(&mut self, _view: &StepView<'_>) {}
}

/// The components of a run as they stand at the end of one step: what an [`Observer`] reads.
/// Borrowed, never copied; a run over separate processes only sees its local component, so
/// every accessor may answer `None`.
pub struct StepView<'a> {
    /// Logical time of the step (its start).
    pub time: SimTime,
    /// Length of a step: the states read here hold at `time + step`.
    pub step: SimTime,
    members: Members<'a>,
}

/// Where a view's components live: in the runner's members, or in a plain list (replays).
#[derive(Clone, Copy)]
enum Members<'a> {
    Run(&'a [Member]),
    List(&'a [Box<dyn Component>]),
}

impl<'a> StepView<'a> {
    /// A view of `components` (in build order) at the end of the step at `time`: how a
    /// replay, which steps components without the runner, shows them to an [`Observer`].
    pub fn of_components(time: SimTime, step: SimTime, components: &'a [Box<dyn Component>]) -> Self {
        StepView { time, step, members: Members::List(components) }
    }

    /// Every component run in this process, in build order.
    pub fn components(&self) -> impl Iterator<Item = &'a dyn Component> + 'a {
        let (run, list) = match self.members {
            Members::Run(m) => (m, &[][..]),
            Members::List(l) => (&[][..], l),
        };
        run.iter().map(|m| m.component.as_ref()).chain(list.iter().map(|c| c.as_ref()))
    }

    /// The first component of type `T`, e.g. `view.component::<PlannerComponent>()`.
    pub fn component<T: 'static>(&self) -> Option<&'a T> {
        self.components().find_map(|c| c.as_any().downcast_ref::<T>())
    }

    /// The true aircraft state (the testbed's airframe model).
    pub fn aircraft(&self) -> Option<&'a AircraftState> {
        self.component::<AircraftComponent>().map(|a| a.aircraft().state())
    }

    /// The sequencer's active leaf state (empty before the chart starts).
    pub fn sbed_state(&self) -> Option<&'a str> {
        self.component::<SbedComponent>().map(SbedComponent::active_state)
    }

    /// The guidance mode the autopilot has engaged.
    pub fn autopilot_mode(&self) -> Option<&'a Mode> {
        self.component::<AutopilotComponent>().map(|a| a.autopilot().mode())
    }
}

struct Member {
    component: Box<dyn Component>,
    wrapper: Box<dyn Wrapper>,
    inbox: Vec<Message>,
    outbox: Vec<Message>,
    ready: bool,
}

/// A federation name no other run in this process uses, so parallel runs (tests) sharing
/// the process-wide RTI and IPC central never meet.
fn unique_federation_name(scenario: &Scenario) -> String {
    static RUNS: AtomicU32 = AtomicU32::new(0);
    let n = RUNS.fetch_add(1, Ordering::Relaxed);
    format!("{}_{}_{n}", federation_name(scenario), std::process::id())
}

/// The federation every process of a scenario meets in: `UAVSim_<scenario name>`, with
/// characters that RTI and IPC names should not carry replaced by `_`.
fn federation_name(scenario: &Scenario) -> String {
    let safe: String =
        scenario.name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    format!("UAVSim_{safe}")
}

/// The wrapper the scenario names for a component.
pub fn wrapper_for(scenario: &Scenario, component: &str) -> Box<dyn Wrapper> {
    wrapper_on(scenario, component, None)
}

/// The wrapper the scenario names for a component; RTI members join through `rti` if given.
fn wrapper_on(scenario: &Scenario, component: &str, rti: Option<&Endpoint>) -> Box<dyn Wrapper> {
    match (scenario.middleware_of(component), rti) {
        (Middleware::Rti, Some(rti)) => Box::new(RtiWrapper::on(rti.clone())),
        (Middleware::Rti, None) => Box::new(RtiWrapper::new(scenario.run.rti.clone())),
        (Middleware::Ipc, _) => {
            Box::new(IpcWrapper::new(scenario.run.ipc.clone()).with_prefix(scenario.run.ipc_prefix.clone()))
        }
    }
}

/// The RTI of a run with every member in this process: a fresh in-process RTI of its own
/// when the scenario names `inproc`, so parallel runs share no lock (the process-wide one
/// would serialise a batch), or none to connect as the scenario says.
fn own_rti(scenario: &Scenario, local: Option<&str>) -> Option<Endpoint> {
    match scenario.run.rti.parse::<Endpoint>() {
        Ok(Endpoint::InProcess(_)) if local.is_none() => {
            Some(Endpoint::in_process(&cb3a_rti::InProcessRti::new()))
        }
        _ => None,
    }
}

/// Runs the components of a scenario to the end of the mission (or `run.max_time`), all in
/// this process.
pub fn run(
    scenario: &Scenario,
    components: Vec<Box<dyn Component>>,
    options: RunOptions<'_>,
) -> Result<RunReport, RunError> {
    // A checkpointed or resumed run is named after the scenario: the RTI files its own
    // snapshot under the federation's name, and the resume must meet it there.
    let name = match options.checkpoint.is_some() || options.resume.is_some() {
        true => federation_name(scenario),
        false => unique_federation_name(scenario),
    };
    run_with(scenario, components, None, name, options)
}

/// Runs one component of a scenario in this process; the others run elsewhere (their own
/// processes, on this machine or others) against the same RTI or IPC central. `all` are
/// every component of the scenario (their declarations define the federation); only
/// `local` is driven here. The federation is named after the scenario so all processes
/// meet in it.
pub fn run_one(
    scenario: &Scenario,
    all: Vec<Box<dyn Component>>,
    local: &str,
    options: RunOptions<'_>,
) -> Result<RunReport, RunError> {
    run_with(scenario, all, Some(local), federation_name(scenario), options)
}

fn run_with(
    scenario: &Scenario,
    components: Vec<Box<dyn Component>>,
    local: Option<&str>,
    federation_name: String,
    mut options: RunOptions<'_>,
) -> Result<RunReport, RunError> {
    let started = Instant::now();
    let step = SimTime::from_secs_f64(scenario.run.step);
    let declarations: Vec<Declaration> = components
        .iter()
        .enumerate()
        .map(|(i, c)| Declaration {
            component: c.name().to_string(),
            index: i as u32,
            publishes: c.publishes(),
            subscribes: c.subscribes(),
        })
        .collect();
    let federation = FederationInfo {
        name: federation_name,
        step,
        members: declarations.clone(),
        fom_name: "UAVSim.xml".into(),
        fom_xml: UAVSIM_FOM.to_string(),
        separate_processes: local.is_some(),
    };
    let mut members = Vec::with_capacity(components.len());
    if let Some(folder) = &options.resume {
        // Before anything is created: a missing or damaged checkpoint names its file.
        crate::checkpoint::read_federation(folder)?;
    }
    let rti = match save::rti_save_dir(&options) {
        Some(dir) => save::own_rti_saving_in(scenario, local, &dir)?,
        None => own_rti(scenario, local),
    };
    for (component, decl) in components.into_iter().zip(&declarations) {
        if local.is_some_and(|l| l != decl.component) {
            continue;
        }
        let mut wrapper = wrapper_on(scenario, component.name(), rti.as_ref());
        wrapper.connect(decl, &federation)?;
        members.push(Member { component, wrapper, inbox: Vec::new(), outbox: Vec::new(), ready: false });
    }

    let mut log = Vec::new();
    let mut deliveries = Vec::new();
    let mut outcome = None;
    let mut end = RunEnd::MaxTime;
    let max_steps = (scenario.run.max_time / scenario.run.step).ceil() as u64;
    let first_step = match &options.resume {
        Some(folder) => save::restore(&mut members, folder, scenario, step)?,
        None => 0,
    };
    let mut checkpoints = Vec::new();
    let save_step = options.checkpoint.as_ref().map(|c| c.step_index(step));
    let mut k: u64 = first_step;
    while k <= max_steps {
        let now = SimTime(step.micros() * k as i64);
        let mut last_step = false;
        let record = options.record_deliveries.then_some(&mut deliveries);
        match deliver_all(&mut members, now, record, options.observer.as_deref_mut())? {
            Tick::Ended(EndReason::MemberLeft) => {
                tracing::warn!(at = %now, "a member left the federation before the mission was over; stopping");
                end = RunEnd::MemberLeft;
                break;
            }
            Tick::Ended(EndReason::MissionOver) => last_step = true,
            Tick::Ready | Tick::Pending => {}
        }
        if let Some(at) = &options.checkpoint {
            if k == first_step && save_step.is_some_and(|s| s > k) {
                save::request(&mut members, at, now)?;
            }
            if save_step == Some(k) && k > first_step {
                checkpoints.push(save::save(&mut members, at, scenario, k, now, step)?);
            }
        }
        let injected = options.inject.as_mut().map(|f| f(now)).unwrap_or_default();
        for (target, msg) in injected {
            match members.iter_mut().find(|m| m.component.name() == target) {
                Some(m) => m.outbox.push(msg),
                None => tracing::warn!(%target, "injected message for a component not run here"),
            }
        }
        for m in &mut members {
            // Drained, not taken: the inbox keeps its allocation from step to step.
            let mut inbox = std::mem::take(&mut m.inbox);
            for msg in inbox.drain(..) {
                m.component.handle(&msg, now, &mut m.outbox);
            }
            m.inbox = inbox;
            m.component.step(now, &mut m.outbox);
            if let Some(obs) = options.observer.as_deref_mut() {
                for msg in &m.outbox {
                    obs.on_publish(now, m.component.name(), msg);
                }
            }
            m.wrapper.publish_all(now, &m.outbox)?;
            m.outbox.clear();
            for line in m.component.drain_log() {
                if let Some(cb) = options.on_log.as_mut() {
                    cb(&line);
                }
                log.push(line);
            }
        }
        if let Some(obs) = options.observer.as_deref_mut() {
            obs.on_step(&StepView { time: now, step, members: Members::Run(&members) });
        }
        if let Some(o) = members.iter().find_map(|m| m.component.outcome()) {
            outcome = Some(o);
            end = RunEnd::Outcome;
            break;
        }
        if last_step {
            end = RunEnd::MissionOver;
            break;
        }
        if scenario.run.pacing > 0.0 {
            let target = Duration::from_secs_f64(now.as_secs_f64() / scenario.run.pacing);
            if let Some(wait) = target.checked_sub(started.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        k += 1;
    }
    let end_time = SimTime(step.micros() * k.min(max_steps) as i64);
    for m in &mut members {
        if let Err(e) = m.wrapper.disconnect() {
            tracing::warn!("{e}");
        }
    }
    Ok(RunReport {
        outcome,
        end,
        end_time,
        steps: k,
        log,
        deliveries,
        wall_time: started.elapsed(),
        components: members.into_iter().map(|m| m.component).collect(),
        checkpoints,
    })
}

/// Ticks every wrapper until each has delivered everything due at `now`; `Ended` when a
/// wrapper saw the federation lose a member.
fn deliver_all<'o>(
    members: &mut [Member],
    now: SimTime,
    mut record: Option<&mut Vec<(SimTime, String, &'static str)>>,
    mut observer: Option<&mut (dyn Observer + 'o)>,
) -> Result<Tick, RunError> {
    for m in members.iter_mut() {
        m.ready = false;
        m.wrapper.request_advance(now)?;
    }
    let mut last_progress = Instant::now();
    let mut idle_rounds: u32 = 0;
    loop {
        let mut all_ready = true;
        let mut progressed = false;
        for m in members.iter_mut().filter(|m| !m.ready) {
            let inbox = &mut m.inbox;
            let before = inbox.len();
            let tick = m.wrapper.tick(now, &mut |msg| inbox.push(msg))?;
            if let Some(rec) = record.as_deref_mut() {
                for msg in &inbox[before..] {
                    rec.push((now, m.component.name().to_string(), msg.kind().name()));
                }
            }
            if let Some(obs) = observer.as_deref_mut() {
                for msg in &inbox[before..] {
                    obs.on_deliver(now, m.component.name(), msg);
                }
            }
            progressed |= inbox.len() > before;
            match tick {
                Tick::Ready => {
                    m.ready = true;
                    progressed = true;
                }
                Tick::Pending => all_ready = false,
                Tick::Ended(reason) => return Ok(Tick::Ended(reason)),
            }
        }
        if all_ready {
            return Ok(Tick::Ready);
        }
        if progressed {
            // Someone moved: the next round may already find the rest ready (in process,
            // the last member's request completes everyone's grant), so go again at once.
            last_progress = Instant::now();
            idle_rounds = 0;
            continue;
        }
        if last_progress.elapsed() > STALL_TIMEOUT {
            // A wrapper that knows whom it waits for names them; else the member itself.
            let waiting: Vec<String> = members
                .iter()
                .filter(|m| !m.ready)
                .map(|m| match m.wrapper.waiting_for() {
                    w if w.is_empty() => m.component.name().to_string(),
                    w => format!("{} waiting for {}", m.component.name(), w.join(", ")),
                })
                .collect();
            return Err(RunError::Stalled { at: now, waiting: waiting.join(", "), timeout: STALL_TIMEOUT });
        }
        // Nothing moved: the messages are on their way through another thread (IPC's
        // central). Give it the core, first by yielding, then by sleeping a little so a long
        // wait does not burn a core that thread needs.
        idle_rounds = idle_rounds.saturating_add(1);
        if idle_rounds < IDLE_ROUNDS_BEFORE_SLEEP {
            std::thread::yield_now();
        } else {
            std::thread::sleep(IDLE_SLEEP);
        }
    }
}
