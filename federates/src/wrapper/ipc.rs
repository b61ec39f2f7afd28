//! The IPC wrapper: each message kind is its own IPC message with a native format
//! (thesis §5.3, IPC wrapper), generated from the FOM by `cb3a_codegen::ipc`: a C module
//! can `IPC_subscribeData("positionUpdate", ...)` and read a struct (`cb3a fom gen --ipc`
//! prints the formats and a C header).
//!
//! Every message starts with `{int step, int sender, int sequence}`, then the class's
//! attributes or parameters. Values pass through the FOM codec on each side
//! (generated struct → HLA bytes → typed IPC value and back), so the IPC wrapper needs no
//! generated code of its own.
//!
//! IPC has no time management, so lock step is built from its ordering guarantee (one
//! module's messages reach a subscriber in the order sent): in a stepped run every
//! component publishes its messages of a step and then the small step message
//! `cb3aStep {int step, int sender}`. A subscriber knows from the federation's declarations
//! which members publish something it subscribes to, waits for their step messages, and
//! delivers the step's messages sorted by (step, sender index, sender sequence): the
//! order the RTI gives timestamped messages. A message with step -1 (published outside
//! the step protocol, e.g. by a C operator console) is delivered at once.

use std::collections::{BTreeMap, BTreeSet};
use std::time::{Duration, Instant};

use cb3a_codegen::ipc::{IpcMessage, IpcSchema};
use cb3a_fom::codec::TypeCodec;
use cb3a_ipc::{IpcError, Module, Value};

use super::{Declaration, EndReason, FederationInfo, Tick, Wrapper, WrapperError};
use crate::component::SimTime;
use crate::messages::{Message, MessageKind};

/// The lock-step marker every member publishes after its messages of a step.
pub const STEP_MSG: &str = "cb3aStep";
const STEP_FORMAT: &str = "{int, int}";
/// Step number of a message published outside the step protocol: delivered at once.
const UNSTEPPED: i64 = -1;
/// Separate processes: how long `connect` waits for every member to be there.
const JOIN_TIMEOUT: Duration = Duration::from_secs(120);
/// How long one `tick` may wait in the socket for the step's messages before it returns
/// `Pending` to the runner.
const BLOCK_IN_TICK: Duration = Duration::from_millis(20);
/// Messages central may have outstanding at a member (`IPC_setCapacity`): a step's
/// messages then arrive as one burst instead of one acknowledgement round trip each.
const CAPACITY: usize = 256;
/// How often a waiting member says whom it waits for, and checks who is still there.
const MEMBERSHIP_PERIOD: Duration = Duration::from_secs(2);

#[derive(Debug, Default)]
struct StepInbox {
    markers: BTreeSet<u32>,
    messages: Vec<(u32, i64, Message)>,
}

/// One kind's IPC message and the FOM codec of each of its fields.
struct KindIo {
    msg: IpcMessage,
    codecs: Vec<TypeCodec>,
}

struct Connected {
    module: Module,
    me: Declaration,
    step: i64,
    kinds: BTreeMap<MessageKind, KindIo>,
    by_name: BTreeMap<String, MessageKind>,
    /// Members whose step message this component waits for.
    waits_for: BTreeSet<u32>,
    inbox: BTreeMap<i64, StepInbox>,
    sequence: i64,
    scratch: Vec<(usize, Vec<u8>)>,
    /// Separate processes: the other members by index, to notice one that leaves.
    peers: Option<BTreeMap<u32, String>>,
    /// Separate processes: the step in which a MissionEvent ended the mission (sent or
    /// received): the run ends once that step is delivered.
    mission_end: Option<i64>,
    last_membership_check: Instant,
    /// The step being waited for and since when, for `waiting_for`.
    pending_since: Option<(Instant, i64)>,
}

/// A wrapper over the CMU-IPC-compatible middleware: `inproc` (embedded central) or
/// `HOST:PORT` of a running central (ours or the real one).
pub struct IpcWrapper {
    central: String,
    name: String,
    conn: Option<Connected>,
}

impl std::fmt::Debug for IpcWrapper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("IpcWrapper").field("central", &self.central).field("name", &self.name).finish()
    }
}

impl IpcWrapper {
    pub fn new(central: impl Into<String>) -> Self {
        IpcWrapper { central: central.into(), name: String::new(), conn: None }
    }

    fn err(&self, source: IpcError) -> WrapperError {
        WrapperError::Ipc { component: self.name.clone(), source }
    }

    fn conn(&mut self) -> Result<&mut Connected, WrapperError> {
        let component = self.name.clone();
        self.conn.as_mut().ok_or(WrapperError::NotConnected { component })
    }
}

/// The IPC messages of the federation's FOM.
pub fn ipc_schema(federation: &FederationInfo) -> Result<(cb3a_fom::ObjectModel, IpcSchema), String> {
    let module = cb3a_fom::parse_str(&federation.fom_xml, &federation.fom_name).map_err(|e| e.to_string())?;
    let model = cb3a_fom::merge(&[cb3a_fom::standard_mim(), module]).map_err(|e| e.to_string())?;
    let schema = cb3a_codegen::ipc::schema(&model);
    Ok((model, schema))
}

impl Wrapper for IpcWrapper {
    fn middleware(&self) -> &'static str {
        "ipc"
    }

    fn connect(&mut self, me: &Declaration, federation: &FederationInfo) -> Result<(), WrapperError> {
        self.name = me.component.clone();
        let bad_fom = |what: String| WrapperError::Fom { component: me.component.clone(), what };
        let (model, schema) = ipc_schema(federation).map_err(bad_fom)?;
        let mut module = Module::connect(&me.component, &self.central).map_err(|e| self.err(e))?;
        module.set_capacity(CAPACITY).map_err(|e| self.err(e))?;
        module.define_msg(STEP_MSG, STEP_FORMAT).map_err(|e| self.err(e))?;
        let mut kinds = BTreeMap::new();
        let mut by_name = BTreeMap::new();
        // In separate processes every member watches MissionEvent to stop with the mission.
        let watch = federation.separate_processes.then_some(MessageKind::MissionEvent);
        let subscribes: Vec<MessageKind> =
            me.subscribes.iter().copied().chain(watch.filter(|k| !me.subscribes.contains(k))).collect();
        for &kind in me.publishes.iter().chain(&subscribes) {
            if kinds.contains_key(&kind) {
                continue;
            }
            let msg = schema
                .message(kind.fom_class())
                .cloned()
                .ok_or_else(|| bad_fom(format!("{} has no IPC message", kind.fom_class())))?;
            let codecs = msg
                .fields
                .iter()
                .map(|f| TypeCodec::new(&model, &f.datatype).map_err(|e| bad_fom(format!("{}: {e}", f.name))))
                .collect::<Result<Vec<_>, _>>()?;
            module.define_msg(&msg.name, &msg.format()).map_err(|e| self.err(e))?;
            by_name.insert(msg.name.clone(), kind);
            kinds.insert(kind, KindIo { msg, codecs });
        }
        for &kind in &subscribes {
            if let Some(io) = kinds.get(&kind) {
                module.subscribe_queued(&io.msg.name).map_err(|e| self.err(e))?;
            }
        }
        let waits_for: BTreeSet<u32> = federation
            .members
            .iter()
            .filter(|m| m.index != me.index && m.publishes.iter().any(|k| me.subscribes.contains(k)))
            .map(|m| m.index)
            .collect();
        // Subscribing to the step message comes last: once central lists a member as its
        // handler, every subscription of that member is in place.
        if !waits_for.is_empty() || federation.separate_processes {
            module.subscribe_queued(STEP_MSG).map_err(|e| self.err(e))?;
        }
        let peers = federation.separate_processes.then(|| {
            federation
                .members
                .iter()
                .filter(|m| m.index != me.index)
                .map(|m| (m.index, m.component.clone()))
                .collect::<BTreeMap<_, _>>()
        });
        if let Some(peers) = &peers {
            start_barrier(&mut module, &me.component, peers).map_err(|e| match e {
                Barrier::Ipc(e) => self.err(e),
                Barrier::Timeout(missing) => WrapperError::PeersMissing {
                    component: me.component.clone(),
                    missing,
                    after: JOIN_TIMEOUT,
                },
            })?;
        }
        self.conn = Some(Connected {
            module,
            me: me.clone(),
            step: federation.step.micros().max(1),
            kinds,
            by_name,
            waits_for,
            inbox: BTreeMap::new(),
            sequence: 0,
            scratch: Vec::new(),
            peers,
            mission_end: None,
            last_membership_check: Instant::now(),
            pending_since: None,
        });
        Ok(())
    }

    fn disconnect(&mut self) -> Result<(), WrapperError> {
        let Some(c) = self.conn.take() else { return Ok(()) };
        c.module.disconnect().map_err(|e| self.err(e))
    }

    fn publish(&mut self, msg: &Message) -> Result<(), WrapperError> {
        let c = self.conn()?;
        c.sequence += 1;
        let seq = c.sequence;
        c.send(UNSTEPPED, seq, msg)
    }

    fn publish_all(&mut self, now: SimTime, msgs: &[Message]) -> Result<(), WrapperError> {
        let c = self.conn()?;
        // Refused before anything is sent, so a step is never half published.
        if let Some(m) = msgs.iter().find(|m| !c.me.publishes.contains(&m.kind())) {
            return Err(WrapperError::NotDeclared { component: c.me.component.clone(), kind: m.kind() });
        }
        let step = now.micros() / c.step;
        let mut values = Vec::with_capacity(msgs.len() + 1);
        for msg in msgs {
            c.sequence += 1;
            let seq = c.sequence;
            values.push(c.ipc_message(step, seq, msg)?);
        }
        let marker = Value::Struct(vec![Value::Int(step), Value::Int(i64::from(c.me.index))]);
        values.push((STEP_MSG.to_string(), marker));
        // One write for the whole step: central wakes once per member and step.
        let published = c.module.batch(|m| values.iter().try_for_each(|(name, v)| m.publish(name, v)));
        published.map_err(|e| c.component_err(e))
    }

    fn tick(&mut self, until: SimTime, deliver: &mut dyn FnMut(Message)) -> Result<Tick, WrapperError> {
        let c = self.conn()?;
        // Messages published in the step before `until` are due now.
        let due = until.micros() / c.step - 1;
        // Every message of the step was published before the runner ticks anyone, so what
        // is missing is on its way through central: wait for it in the socket rather than
        // return to the runner, whose spinning would take the core central needs (in one
        // process) or starve the machine (eight processes).
        let block_until = Instant::now() + BLOCK_IN_TICK;
        // One read per pass: first without waiting, then waiting for the next bytes.
        let mut wait = Duration::ZERO;
        loop {
            c.receive(wait)?;
            if due < 0 || c.waits_for.is_empty() || c.step_complete(due) {
                break;
            }
            if Instant::now() >= block_until {
                if c.pending_since.is_none_or(|(_, step)| step != due) {
                    c.pending_since = Some((Instant::now(), due));
                }
                return c.check_members();
            }
            wait = Duration::from_millis(1);
        }
        c.pending_since = None;
        let later = c.inbox.split_off(&(due + 1));
        let ready = std::mem::replace(&mut c.inbox, later);
        for (_, mut inbox) in ready {
            inbox.messages.sort_by_key(|(sender, seq, _)| (*sender, *seq));
            for (_, _, msg) in inbox.messages {
                // MissionEvent may be watched only (separate processes), not subscribed.
                if c.me.subscribes.contains(&msg.kind()) {
                    deliver(msg);
                }
            }
        }
        if c.mission_end.is_some_and(|s| s <= due) {
            return Ok(Tick::Ended(EndReason::MissionOver));
        }
        if c.peers.is_some() && c.last_membership_check.elapsed() >= MEMBERSHIP_PERIOD {
            return c.check_members().map(|t| if t == Tick::Pending { Tick::Ready } else { t });
        }
        Ok(Tick::Ready)
    }

    fn waiting_for(&self) -> Vec<String> {
        let Some(c) = &self.conn else { return Vec::new() };
        let Some((since, due)) = c.pending_since else { return Vec::new() };
        let have = c.inbox.get(&due).map(|s| s.markers.clone()).unwrap_or_default();
        let names: Vec<String> = c
            .waits_for
            .iter()
            .filter(|i| !have.contains(i))
            .map(|i| {
                c.peers.as_ref().and_then(|p| p.get(i).cloned()).unwrap_or_else(|| format!("member {i}"))
            })
            .collect();
        if names.is_empty() {
            return names;
        }
        vec![format!("{} (for {:.1} s)", names.join(", "), since.elapsed().as_secs_f64())]
    }
}

enum Barrier {
    Ipc(IpcError),
    Timeout(Vec<String>),
}

/// Waits until central lists every peer as a handler of the step message: only then may
/// step 0 be published, or a peer that subscribes late would miss it. Says whom it waits
/// for, by name, every couple of seconds.
fn start_barrier(module: &mut Module, me: &str, peers: &BTreeMap<u32, String>) -> Result<(), Barrier> {
    let start = Instant::now();
    let mut last_said = start;
    loop {
        let present = module.handlers(STEP_MSG).map_err(Barrier::Ipc)?;
        let missing: Vec<String> = peers.values().filter(|p| !present.contains(p)).cloned().collect();
        if missing.is_empty() {
            tracing::info!(component = %me, after = ?start.elapsed(), "every member is there");
            return Ok(());
        }
        if start.elapsed() > JOIN_TIMEOUT {
            return Err(Barrier::Timeout(missing));
        }
        if last_said.elapsed() >= MEMBERSHIP_PERIOD {
            last_said = Instant::now();
            tracing::info!(
                component = %me,
                "waiting for {} to join ({:.1} s)",
                missing.join(", "),
                start.elapsed().as_secs_f64()
            );
        }
        module.listen(Duration::from_millis(50)).map_err(Barrier::Ipc)?;
    }
}

impl Connected {
    /// True once every member this one waits for has sent its step message for `step`.
    fn step_complete(&self, step: i64) -> bool {
        self.inbox.get(&step).is_some_and(|s| s.markers.is_superset(&self.waits_for))
    }

    /// Separate processes: ends the run when a peer has left (or the mission is over).
    fn check_members(&mut self) -> Result<Tick, WrapperError> {
        let Some(peers) = &self.peers else { return Ok(Tick::Pending) };
        if self.last_membership_check.elapsed() < MEMBERSHIP_PERIOD {
            return Ok(Tick::Pending);
        }
        self.last_membership_check = Instant::now();
        let present = self.module.handlers(STEP_MSG).map_err(|e| self.component_err(e))?;
        let gone: Vec<&String> = peers.values().filter(|p| !present.contains(p)).collect();
        if gone.is_empty() {
            return Ok(Tick::Pending);
        }
        // A member that leaves once the mission is over did its job.
        if self.mission_end.is_some() {
            return Ok(Tick::Pending);
        }
        tracing::warn!(component = %self.me.component, "{} left the federation", gone.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", "));
        Ok(Tick::Ended(EndReason::MemberLeft))
    }

    fn note_mission_end(&mut self, step: i64, msg: &Message) {
        use crate::messages::types::MissionEventEnum as K;
        if self.peers.is_some()
            && let Message::MissionEvent(e) = msg
            && matches!(e.kind, K::Shutdown | K::Crashed)
        {
            let step = step.max(0);
            self.mission_end = Some(self.mission_end.map_or(step, |s| s.min(step)));
        }
    }

    fn component_err(&self, source: IpcError) -> WrapperError {
        WrapperError::Ipc { component: self.me.component.clone(), source }
    }

    /// Publishes `msg` as its native IPC message.
    fn send(&mut self, step: i64, seq: i64, msg: &Message) -> Result<(), WrapperError> {
        let (name, value) = self.ipc_message(step, seq, msg)?;
        self.module.publish(&name, &value).map_err(|e| self.component_err(e))
    }

    /// `msg` as its IPC message's name and value.
    fn ipc_message(&mut self, step: i64, seq: i64, msg: &Message) -> Result<(String, Value), WrapperError> {
        self.note_mission_end(step, msg);
        let kind = msg.kind();
        let Some(io) = self.kinds.get(&kind) else {
            return Err(WrapperError::NotDeclared { component: self.me.component.clone(), kind });
        };
        self.scratch.clear();
        msg.encode(&mut self.scratch);
        let mut values = Vec::with_capacity(io.msg.fields.len());
        for (f, codec) in io.msg.fields.iter().zip(&io.codecs) {
            let v = match self.scratch.iter().find(|(i, _)| *i == f.index) {
                Some((_, bytes)) => codec.decode(bytes).map_err(|e| WrapperError::Fom {
                    component: self.me.component.clone(),
                    what: format!("{}.{}: own value does not decode: {e}", io.msg.name, f.name),
                })?,
                None => codec.default_value(),
            };
            values.push(v);
        }
        let value = io
            .msg
            .to_ipc(step, i64::from(self.me.index), seq, &values)
            .map_err(|e| WrapperError::Fom { component: self.me.component.clone(), what: e.to_string() })?;
        Ok((io.msg.name.clone(), value))
    }

    /// One `listen` (waiting at most `wait`), then every message it queued into the inbox.
    fn receive(&mut self, wait: Duration) -> Result<(), WrapperError> {
        self.module.listen(wait).map_err(|e| self.component_err(e))?;
        while let Some(raw) = self.module.take_message() {
            let filed = match raw.value() {
                Ok(value) if raw.name == STEP_MSG => self.file_marker(&value),
                Ok(value) => match self.by_name.get(&raw.name) {
                    Some(&kind) => self.file_message(kind, &value),
                    None => Ok(()),
                },
                Err(e) => Err(format!("{} does not unmarshal: {e}", raw.name)),
            };
            if let Err(what) = filed {
                tracing::warn!(component = %self.me.component, "dropped {what}");
            }
        }
        Ok(())
    }

    fn file_marker(&mut self, value: &Value) -> Result<(), String> {
        let Value::Struct(f) = value else { return Err("step message not a struct".into()) };
        let (Some(Value::Int(step)), Some(Value::Int(sender))) = (f.first(), f.get(1)) else {
            return Err("step message without step and sender".into());
        };
        let sender = u32::try_from(*sender).map_err(|_| format!("step message from sender {sender}"))?;
        self.inbox.entry(*step).or_default().markers.insert(sender);
        Ok(())
    }

    /// Files one message; one that does not convert or decode is dropped with a warning
    /// (a peer's bad message costs that message, not the mission).
    fn file_message(&mut self, kind: MessageKind, value: &Value) -> Result<(), String> {
        let Some(io) = self.kinds.get(&kind) else { return Ok(()) };
        let ([step, sender, seq], values) = io.msg.from_ipc(value).map_err(|e| e.to_string())?;
        let sender = u32::try_from(sender).map_err(|_| format!("{} from sender {sender}", io.msg.name))?;
        if sender == self.me.index {
            return Ok(()); // our own publication (IPC delivers to every subscriber)
        }
        let mut owned = Vec::with_capacity(values.len());
        for ((f, codec), v) in io.msg.fields.iter().zip(&io.codecs).zip(&values) {
            let bytes = codec.encode(v).map_err(|e| format!("{}.{}: {e}", io.msg.name, f.name))?;
            owned.push((f.index, bytes));
        }
        let pairs: Vec<(usize, &[u8])> = owned.iter().map(|(i, b)| (*i, b.as_slice())).collect();
        let msg = kind.decode(&pairs, None).map_err(|e| format!("{}: {e}", io.msg.name))?;
        self.note_mission_end(step, &msg);
        let key = if step == UNSTEPPED { i64::MIN } else { step };
        self.inbox.entry(key).or_default().messages.push((sender, seq, msg));
        Ok(())
    }
}
