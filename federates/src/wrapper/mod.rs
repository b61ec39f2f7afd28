//! The CB3A middleware wrapper (thesis Fig. 5.3, Appendix A), made idiomatic.
//!
//! A component talks to the world only through a [`Wrapper`]; porting it to another
//! middleware means handing it another wrapper, nothing else. The thesis's operations map
//! one to one: `connect` (join, declare publications and subscriptions), `disconnect`,
//! `tick` (let the middleware deliver what arrived), `publish` one message and
//! `publish_all` (the thesis's "publish several"). They return `Result` with a typed error
//! instead of 1/0.
//!
//! Stepped runs: the runner calls `publish_all` exactly once per step with everything the
//! component sent in it (possibly nothing), then `tick(next_step_time)` until it returns
//! [`Tick::Ready`]. Both wrappers then deliver a step's messages at the start of the next
//! step, ordered by (step, sender index, sender sequence), so the same inputs give the same
//! message sequence over either middleware.

mod ipc;
mod rti;

pub use ipc::{IpcWrapper, STEP_MSG, ipc_schema};
pub use rti::RtiWrapper;

use crate::component::SimTime;
use crate::messages::{Message, MessageKind};

/// What a component declares when it connects.
#[derive(Debug, Clone, PartialEq)]
pub struct Declaration {
    /// Federate / module name; unique in the federation.
    pub component: String,
    /// Position in the federation's fixed component order: the deterministic tie-break.
    pub index: u32,
    pub publishes: Vec<MessageKind>,
    pub subscribes: Vec<MessageKind>,
}

/// The federation as every wrapper must know it to run in lock step.
#[derive(Debug, Clone, PartialEq)]
pub struct FederationInfo {
    /// Federation execution name (RTI) / message name prefix (IPC).
    pub name: String,
    /// Step length; the RTI lookahead.
    pub step: SimTime,
    /// Every component's declaration, in component order.
    pub members: Vec<Declaration>,
    /// The FOM text and its file name, for creating the federation execution.
    pub fom_name: String,
    pub fom_xml: String,
    /// Members run in separate processes: each wrapper watches for the end of the mission
    /// (MissionEvent Shutdown/Crashed) and for members that leave, and ends the run.
    pub separate_processes: bool,
}

impl FederationInfo {
    /// How many members publish `kind`.
    pub fn publishers_of(&self, kind: MessageKind) -> usize {
        self.members.iter().filter(|m| m.publishes.contains(&kind)).count()
    }
}

/// What `tick` found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tick {
    /// Everything due at the requested time was delivered; the component may step.
    Ready,
    /// Still waiting for the middleware (grant, other members' messages, or members that
    /// have not joined yet).
    Pending,
    /// The run is over for this component: see [`EndReason`].
    Ended(EndReason),
}

/// Why a wrapper ended a run (separate-process runs only; one process ends on the outcome).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndReason {
    /// The mission is over (SBED shut down or the aircraft crashed): finish this step, stop.
    MissionOver,
    /// A member left the federation before the mission was over (it died or was stopped).
    MemberLeft,
}

/// A wrapper could not do what it was asked.
#[derive(Debug, thiserror::Error)]
pub enum WrapperError {
    #[error("{component}: RTI: {source}")]
    Rti { component: String, source: cb3a_rti::RtiError },
    #[error("{component}: IPC: {source}")]
    Ipc { component: String, source: cb3a_ipc::IpcError },
    /// A call made before `connect` or after `disconnect`.
    #[error("{component}: not connected")]
    NotConnected { component: String },
    /// The federation's FOM cannot be carried (no IPC message for a class, a codec error).
    #[error("{component}: FOM: {what}")]
    Fom { component: String, what: String },
    /// Separate processes: peers that never joined.
    #[error("{component}: {} did not join within {after:?}", missing.join(", "))]
    PeersMissing { component: String, missing: Vec<String>, after: std::time::Duration },
    /// Publishing a kind not declared in `connect`.
    #[error("{component}: publishes {kind:?} without declaring it")]
    NotDeclared { component: String, kind: MessageKind },
}

/// Where a wrapper stands in a federation save it takes part in (see [`Wrapper::poll_save`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SaveProgress {
    /// Not instructed yet, or waiting for the rest of the federation.
    Waiting,
    /// The middleware asked this federate to save now, under `label` (HLA
    /// `initiateFederateSave`): save, then call [`Wrapper::save_done`].
    Instructed { label: String },
    /// Every federate saved (`federationSaved`): the run may go on.
    Saved,
    /// The save failed (`federationNotSaved`).
    NotSaved { reason: String },
}

/// Where a wrapper stands in a federation restore (see [`Wrapper::poll_restore`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RestoreProgress {
    /// Not instructed yet, or waiting for the rest of the federation.
    Waiting,
    /// The middleware restored its own state and asks this federate to restore its own
    /// saved under `label` (HLA `initiateFederateRestore`): then [`Wrapper::restore_done`].
    Instructed { label: String },
    /// Every federate restored (`federationRestored`); this one is granted `time`.
    Restored { time: SimTime },
    /// The middleware has no save under the label, or the restore failed.
    NotRestored { reason: String },
}

/// The middleware wrapper every component uses.
pub trait Wrapper {
    /// The middleware's name, for logs and benchmark tables.
    fn middleware(&self) -> &'static str;

    /// Joins the middleware and declares what the component publishes and subscribes.
    fn connect(&mut self, me: &Declaration, federation: &FederationInfo) -> Result<(), WrapperError>;

    /// Leaves the middleware (the RTI deletes this component's objects).
    fn disconnect(&mut self) -> Result<(), WrapperError>;

    /// Publishes one message at once, outside the step protocol (live use).
    fn publish(&mut self, msg: &Message) -> Result<(), WrapperError>;

    /// Publishes everything the component sent in the step that started at `now`.
    fn publish_all(&mut self, now: SimTime, msgs: &[Message]) -> Result<(), WrapperError>;

    /// Asks the middleware to move on to `until`, without delivering anything yet (the
    /// RTI's time advance request). The runner asks every member before it ticks any, so
    /// in one process the first tick of each member finds its grant already there.
    /// `tick` asks by itself if this was not called.
    fn request_advance(&mut self, _until: SimTime) -> Result<(), WrapperError> {
        Ok(())
    }

    /// Lets the middleware deliver what is due at `until` to `deliver`, in order.
    fn tick(&mut self, until: SimTime, deliver: &mut dyn FnMut(Message)) -> Result<Tick, WrapperError>;

    /// While `tick` returns `Pending`: the members it waits for, by name, and since when
    /// (for the runner's stall message). Empty when the wrapper cannot tell.
    fn waiting_for(&self) -> Vec<String> {
        Vec::new()
    }

    /// Asks the middleware for a federation save under `label` once every member reaches
    /// `at` (HLA `requestFederationSave` with a time). `Ok(false)`: this middleware has no
    /// save services, so a checkpoint cannot be coordinated through it.
    fn request_save(&mut self, _label: &str, _at: SimTime) -> Result<bool, WrapperError> {
        Ok(false)
    }

    /// Lets the middleware's save callbacks in; a message that arrives meanwhile goes to
    /// `deliver` as in `tick`. Each instruction is reported once.
    fn poll_save(&mut self, _deliver: &mut dyn FnMut(Message)) -> Result<SaveProgress, WrapperError> {
        Ok(SaveProgress::NotSaved { reason: format!("{} has no save services", self.middleware()) })
    }

    /// Tells the middleware this federate's state is saved (`ok`) or could not be
    /// (HLA `federateSaveComplete` / `federateSaveNotComplete`).
    fn save_done(&mut self, _ok: bool) -> Result<(), WrapperError> {
        Ok(())
    }

    /// Before a restore: lets the middleware's joining callbacks in (`deliver` as in
    /// `tick`) and says whether this member has seen every other join, so that nothing it
    /// does in answer to them falls inside the restore.
    fn ready_to_restore(&mut self, _deliver: &mut dyn FnMut(Message)) -> Result<bool, WrapperError> {
        Ok(true)
    }

    /// Asks the middleware to restore the federation saved under `label` (HLA
    /// `requestFederationRestore`). `Ok(false)`: this middleware has no restore services.
    fn request_restore(&mut self, _label: &str) -> Result<bool, WrapperError> {
        Ok(false)
    }

    /// Lets the middleware's restore callbacks in, as [`Wrapper::poll_save`] does for saves.
    fn poll_restore(&mut self, _deliver: &mut dyn FnMut(Message)) -> Result<RestoreProgress, WrapperError> {
        Ok(RestoreProgress::NotRestored { reason: format!("{} has no restore services", self.middleware()) })
    }

    /// Tells the middleware this federate restored its state (`ok`) or could not (HLA
    /// `federateRestoreComplete` / `federateRestoreNotComplete`).
    fn restore_done(&mut self, _ok: bool) -> Result<(), WrapperError> {
        Ok(())
    }
}
