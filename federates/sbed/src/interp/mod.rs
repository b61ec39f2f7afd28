//! The runtime: an SCXML interpreter driven by logical time, returning what it wants sent.
//!
//! Sans-IO: the host feeds events and the current logical time in, and gets [`Output`]s back
//! (commands to publish, log lines). Nothing here reads a clock or touches the network.

mod algo;
mod exec;
mod invoke;
mod select;
mod snapshot;

pub use snapshot::{Snapshot, SnapshotError};

use std::collections::{BTreeMap, BTreeSet, HashMap, VecDeque};
use std::rc::Rc;
use std::sync::Arc;

use crate::Value;
use crate::datamodel::Vars;
use crate::expr::Functions;
use crate::log::TransitionRecord;
use crate::model::{Chart, StateKind};
use crate::time::Time;

/// A host-registered function callable from expressions, e.g. `plan.kindOf(id)`.
pub type HostFn = Box<dyn Fn(&[Value]) -> Result<Value, String>>;

/// A registered function as stored: shared with the charts this one invokes.
pub(crate) type SharedFn = Rc<dyn Fn(&[Value]) -> Result<Value, String>>;

/// An event given to the chart by the host.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    pub name: String,
    /// Seen by the chart as `_event.data`.
    pub data: Value,
}

impl Event {
    pub fn new(name: impl Into<String>, data: Value) -> Event {
        Event { name: name.into(), data }
    }
    /// An event without data.
    pub fn named(name: impl Into<String>) -> Event {
        Event { name: name.into(), data: Value::Undefined }
    }
}

/// Something the chart wants the host to do.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Output {
    /// A `<send>` to a target outside the chart (e.g. `#autopilot`): publish it.
    Send { event: String, target: String, data: Value },
    /// A `<log>`.
    Log { label: Option<String>, message: String },
}

/// Where a `<send>` goes once its delay has passed.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
enum Dest {
    /// The chart's own external queue (no target).
    External,
    /// `#_internal`: the internal queue.
    Internal,
    /// A target the host declared ([`Interpreter::declare_target`]): an [`Output::Send`].
    Host(String),
    /// `#_parent`: the session that invoked this one.
    Parent,
    /// `#_<invokeid>`: a child session this one invoked.
    Invoked(String),
    /// `#_scxml_<sessionid>`: this session or one of its children, by session id.
    Session(String),
}

#[derive(Debug, Clone)]
struct QueuedEvent {
    name: String,
    data: Value,
    /// `platform`, `internal` or `external`, as `_event.type`.
    kind: &'static str,
    /// Only an id the sender gave (or the failed send's id, for its error event).
    sendid: Option<String>,
    /// `_event.origin`: where a reply can be sent (`#_scxml_<session>` of the sender).
    origin: Option<String>,
    /// `_event.invokeid`: set on events from an invoked child.
    invokeid: Option<String>,
}

impl QueuedEvent {
    fn new(name: String, data: Value, kind: &'static str) -> QueuedEvent {
        QueuedEvent { name, data, kind, sendid: None, origin: None, invokeid: None }
    }
}

#[derive(Debug)]
struct PendingSend {
    sendid: String,
    event: QueuedEvent,
    dest: Dest,
}

/// Bound on microsteps in one macrostep: an eventless cycle in a bad chart must not hang the host.
const MAX_MICROSTEPS: usize = 10_000;
/// Bound on external events processed in one call (self-sends without delay can loop).
const MAX_EXTERNAL_PER_CALL: usize = 10_000;

/// A running statechart instance.
pub struct Interpreter {
    chart: Arc<Chart>,
    /// Active states (never the root, never history pseudo-states).
    config: BTreeSet<usize>,
    history: HashMap<usize, Vec<usize>>,
    vars: Vars,
    functions: Rc<Functions>,
    internal: VecDeque<QueuedEvent>,
    external: VecDeque<QueuedEvent>,
    timers: BTreeMap<(Time, u64), PendingSend>,
    timer_seq: u64,
    send_seq: u64,
    now: Time,
    started: bool,
    running: bool,
    data_done: Vec<bool>,
    outputs: Vec<Output>,
    log: Vec<TransitionRecord>,
    /// Name of the event being processed, for the state log.
    current_event: Option<String>,
    /// Variables the host set before `start`; their `<data>` initialisers are skipped.
    preset: BTreeSet<String>,
    /// Targets the host delivers to ([`Interpreter::declare_target`]).
    host_targets: BTreeSet<String>,
    /// `_sessionid`, and the `X` of `#_scxml_X` that reaches this session.
    session_id: String,
    /// The id of a `<send>` that failed in the block being run, for its error event.
    error_sendid: Option<String>,
    /// States entered in this macrostep whose `<invoke>`s start when it ends.
    to_invoke: BTreeSet<usize>,
    invocations: Vec<invoke::Invocation>,
    invoke_seq: u64,
    /// When this chart was invoked: the parent's session id, and the events sent to it.
    parent_session: Option<String>,
    to_parent: Vec<QueuedEvent>,
    /// The `<donedata>` of the top-level final state reached: `done.invoke`'s data.
    done_data: Value,
    /// The data of the event before the current one: storage for
    /// [`Interpreter::send_external_with`] to refill, so a host sending the same shape of data
    /// every step allocates nothing. Never seen by the chart, not part of a snapshot.
    spare_data: Value,
}

impl std::fmt::Debug for Interpreter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Interpreter")
            .field("chart", &self.chart.origin)
            .field("configuration", &self.configuration())
            .field("now", &self.now)
            .finish_non_exhaustive()
    }
}

const SESSION_ID: &str = "sbed";
/// The type URI of the SCXML event I/O processor: the key of `_ioprocessors`, `<send type>`.
const SCXML_PROCESSOR: &str = "http://www.w3.org/TR/scxml/#SCXMLEventProcessor";

impl Interpreter {
    /// A new, not yet started, instance of `chart`.
    pub fn new(chart: impl Into<Arc<Chart>>) -> Interpreter {
        let chart = chart.into();
        let mut vars = Vars::new(chart.slots.clone());
        vars.insert("_name", chart.name.clone().map_or(Value::Undefined, Value::String));
        vars.insert("_event", Value::Undefined);
        let data_done = vec![false; chart.states.len()];
        let mut interp = Interpreter {
            chart,
            config: BTreeSet::new(),
            history: HashMap::new(),
            vars,
            functions: Rc::new(Functions::default()),
            internal: VecDeque::new(),
            external: VecDeque::new(),
            timers: BTreeMap::new(),
            timer_seq: 0,
            send_seq: 0,
            now: Time::ZERO,
            started: false,
            running: false,
            data_done,
            outputs: Vec::new(),
            log: Vec::new(),
            current_event: None,
            preset: BTreeSet::new(),
            host_targets: BTreeSet::new(),
            session_id: SESSION_ID.to_owned(),
            error_sendid: None,
            to_invoke: BTreeSet::new(),
            invocations: Vec::new(),
            invoke_seq: 0,
            parent_session: None,
            to_parent: Vec::new(),
            done_data: Value::Undefined,
            spare_data: Value::Undefined,
        };
        interp.init_system_vars();
        interp
    }

    /// `_sessionid` and `_ioprocessors`, from the session id.
    fn init_system_vars(&mut self) {
        let location = Value::String(format!("#_scxml_{}", self.session_id));
        self.vars.insert("_sessionid", Value::String(self.session_id.clone()));
        self.vars.insert(
            "_ioprocessors",
            Value::object([
                (SCXML_PROCESSOR, Value::object([("location", location.clone())])),
                ("scxml", Value::object([("location", location)])),
            ]),
        );
    }

    /// The chart this instance runs.
    pub fn chart(&self) -> &Chart {
        &self.chart
    }

    /// Makes `name(args…)` callable from the chart's expressions. Names may be dotted
    /// (`plan.kindOf`); a host function shadows a built-in of the same name. An `Err` from the
    /// function raises `error.execution` in the chart.
    pub fn register_function(&mut self, name: impl Into<String>, f: HostFn) {
        Rc::make_mut(&mut self.functions).insert(name.into(), Rc::from(f));
    }

    /// Declares a target the host delivers `<send>`s to (e.g. `#autopilot`): a send to it comes
    /// back as [`Output::Send`]. A send to a target neither declared nor SCXML's own
    /// (`#_internal`, `#_parent`, `#_<invokeid>`, `#_scxml_<session>`) raises `error.execution`
    /// in the chart and ends its block (SCXML §6.2.4).
    pub fn declare_target(&mut self, target: impl Into<String>) {
        self.host_targets.insert(target.into());
    }

    /// Initialises the datamodel and enters the initial configuration at logical time `now`,
    /// then runs until the chart is stable. A second call does nothing.
    pub fn start(&mut self, now: Time) -> Vec<Output> {
        if self.started {
            return Vec::new();
        }
        self.started = true;
        self.running = true;
        self.now = now;
        self.init_data();
        self.enter_initial();
        self.settle();
        self.drain_external();
        std::mem::take(&mut self.outputs)
    }

    /// Delivers an external event at logical time `now`. Delayed sends due at or before `now`
    /// fire first, in time order. Events after the chart has halted are ignored; events before
    /// `start` wait in the queue.
    pub fn send_external(&mut self, event: Event, now: Time) -> Vec<Output> {
        self.receive(QueuedEvent::new(event.name, event.data, "external"), now)
    }

    /// [`Interpreter::send_external`] with the data written by `fill` into a value recycled
    /// from an earlier event (whatever data that event carried: `fill` must set all of it, e.g.
    /// with [`Value::refill_object`]). For a host that sends the same kind of event every step,
    /// the data's maps and keys are then reused rather than built and freed each time.
    pub fn send_external_with(
        &mut self,
        name: &str,
        now: Time,
        fill: impl FnOnce(&mut Value),
    ) -> Vec<Output> {
        let mut data = std::mem::take(&mut self.spare_data);
        fill(&mut data);
        self.receive(QueuedEvent::new(name.to_owned(), data, "external"), now)
    }

    /// An external event from the host, the parent or a child.
    fn receive(&mut self, event: QueuedEvent, now: Time) -> Vec<Output> {
        let mut out = self.advance_to(now);
        self.external.push_back(event);
        if self.running {
            self.drain_external();
        }
        out.append(&mut self.outputs);
        out
    }

    /// Runs the macrostep to its end, starting the invocations of the states it entered (which
    /// may raise internal events, so the macrostep can go on).
    fn settle(&mut self) {
        loop {
            self.run_macrostep();
            if self.to_invoke.is_empty() || !self.running {
                return;
            }
            self.start_invocations();
            if self.internal.is_empty() {
                return;
            }
        }
    }

    /// Moves logical time to `now`, firing every delayed `<send>` due by then in order of due
    /// time (ties in order of sending); each is fully processed before the next. Time never goes
    /// backwards: an earlier `now` is treated as the current time.
    pub fn advance_to(&mut self, now: Time) -> Vec<Output> {
        while self.running {
            let own = self.timers.keys().next().map(|(t, _)| *t);
            // A tie goes to this chart's own timer, then to children in invocation order.
            let (due, child) = match (own, self.next_child_timer()) {
                (None, None) => break,
                (Some(t), None) => (t, None),
                (None, Some((t, i))) => (t, Some(i)),
                (Some(a), Some((b, i))) => {
                    if a <= b {
                        (a, None)
                    } else {
                        (b, Some(i))
                    }
                }
            };
            if due > now {
                break;
            }
            self.now = self.now.max(due);
            match child {
                Some(i) => self.call_child(i, |c| c.advance_to(due)),
                None => {
                    let Some(entry) = self.timers.first_entry() else { break };
                    let pending = entry.remove();
                    self.deliver(pending.event, pending.dest, &pending.sendid);
                }
            }
            self.settle();
            self.drain_external();
        }
        self.now = self.now.max(now);
        std::mem::take(&mut self.outputs)
    }

    /// When the next delayed `<send>` is due, if any is pending.
    pub fn next_timer(&self) -> Option<Time> {
        if !self.running {
            return None;
        }
        let own = self.timers.keys().next().map(|(t, _)| *t);
        let child = self.next_child_timer().map(|(t, _)| t);
        own.into_iter().chain(child).min()
    }

    /// The current logical time.
    pub fn now(&self) -> Time {
        self.now
    }

    /// Ids of the active states in document order (compound and parallel ancestors included).
    /// After the chart halts this is the configuration it halted in.
    pub fn configuration(&self) -> Vec<String> {
        self.config.iter().filter_map(|&s| self.chart.state(s)).map(|s| s.id.to_string()).collect()
    }

    /// The id of the last active state in document order (the innermost of the last
    /// region): what `configuration().last()` names, without building the list.
    pub fn leaf(&self) -> Option<&str> {
        self.config.iter().rev().find_map(|&s| self.chart.state(s)).map(|s| &*s.id)
    }

    /// True if state `id` is active.
    pub fn is_in(&self, id: &str) -> bool {
        self.chart.ids.get(id).is_some_and(|s| self.config.contains(s))
    }

    /// True once the chart has reached a top-level `<final>` and halted.
    pub fn is_in_final(&self) -> bool {
        self.started
            && !self.running
            && self.config.iter().any(|&s| {
                self.chart.state(s).is_some_and(|n| n.kind == StateKind::Final && n.parent == Some(0))
            })
    }

    /// False before `start` and after the chart halted.
    pub fn is_running(&self) -> bool {
        self.running
    }

    /// A datamodel variable (also `_event`, `_sessionid`, `_name`).
    pub fn get_var(&self, name: &str) -> Option<&Value> {
        self.vars.get_by_name(name)
    }

    /// Sets (or declares) a datamodel variable, e.g. a parameter such as `OperationalAltitude`.
    /// Set before `start`, the value overrides the `<data>` initial value of the same name, so a
    /// scenario can configure a chart without editing it.
    pub fn set_var(&mut self, name: impl AsRef<str>, value: Value) {
        let name = name.as_ref();
        if !self.started {
            self.preset.insert(name.to_owned());
        }
        self.vars.insert(name, value);
    }

    /// Every transition taken so far.
    pub fn state_log(&self) -> &[TransitionRecord] {
        &self.log
    }

    /// Takes the transitions logged so far, leaving the log empty (for hosts that stream it).
    pub fn take_state_log(&mut self) -> Vec<TransitionRecord> {
        std::mem::take(&mut self.log)
    }

    /// Hands a due `<send>` to its destination; one that cannot be reached raises
    /// `error.communication` (with the send's id) on the internal queue.
    fn deliver(&mut self, event: QueuedEvent, dest: Dest, sendid: &str) {
        match dest {
            Dest::External => self.external.push_back(event),
            Dest::Internal => self.internal.push_back(event),
            Dest::Host(target) => {
                self.outputs.push(Output::Send { event: event.name, target, data: event.data });
            }
            Dest::Session(id) if id == self.session_id => self.external.push_back(event),
            Dest::Parent if self.parent_session.is_some() => self.to_parent.push(event),
            Dest::Session(ref id) if self.parent_session.as_deref() == Some(id) => self.to_parent.push(event),
            Dest::Invoked(ref id) if self.send_to_child(event.clone(), Some(id), None) => {}
            Dest::Session(ref id) if self.send_to_child(event.clone(), None, Some(id)) => {}
            Dest::Parent | Dest::Invoked(_) | Dest::Session(_) => {
                let target = match &dest {
                    Dest::Parent => "#_parent".to_owned(),
                    Dest::Invoked(id) => format!("#_{id}"),
                    Dest::Session(id) => format!("#_scxml_{id}"),
                    _ => String::new(),
                };
                self.raise_platform_error(
                    "error.communication",
                    format!("<send target=\"{target}\">: no such session"),
                    Some(sendid.to_owned()),
                );
            }
        }
    }

    fn drain_external(&mut self) {
        let mut processed = 0;
        while self.running {
            let Some(event) = self.external.pop_front() else { break };
            processed += 1;
            if processed > MAX_EXTERNAL_PER_CALL {
                // A chart that keeps sending itself undelayed events would never return.
                self.external.clear();
                self.raise_error(format!(
                    "more than {MAX_EXTERNAL_PER_CALL} self-sent events at one instant: send loop? queue dropped"
                ));
                self.run_macrostep();
                break;
            }
            self.process_event(event);
            self.settle();
        }
    }

    fn raise_error(&mut self, message: String) {
        self.raise_platform_error("error.execution", message, None);
    }

    /// Puts `error.execution` or `error.communication` on the internal queue, and logs it so
    /// the host sees evaluation and delivery errors.
    fn raise_platform_error(&mut self, name: &str, message: String, sendid: Option<String>) {
        self.outputs.push(Output::Log { label: Some(name.into()), message: message.clone() });
        let data = Value::object([("message", Value::String(message))]);
        self.internal.push_back(QueuedEvent { sendid, ..QueuedEvent::new(name.into(), data, "platform") });
    }
}
