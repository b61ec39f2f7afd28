//! The IPC wrapper: each message kind is a named IPC message (thesis §5.3, IPC wrapper).
//!
//! IPC has no time management, so lock step is built from its ordering guarantee (one
//! publisher's messages reach a subscriber in order): in a stepped run every component
//! publishes, once per step, one envelope for *each* kind it declares, even when it has
//! nothing of that kind to say. A subscriber knows from the federation's declarations how
//! many envelopes a step brings, waits for all of them, and delivers their messages sorted
//! by (step, sender index, sender sequence): the order the RTI gives timestamped messages.
//!
//! Envelopes are marshalled with real IPC format strings, so a C module can read them:
//! `{int sender, int step, int count, <cb3aMsg:3>}` with
//! `cb3aMsg = {int seq, int count, <cb3aField:2>}` and
//! `cb3aField = {int index, int length, <ubyte:2>}` (the field's HLA-encoded value).

use std::collections::BTreeMap;
use std::time::Duration;

use cb3a_ipc::{IpcError, Module, Value};

use super::{Declaration, FederationInfo, Tick, Wrapper, WrapperError};
use crate::component::SimTime;
use crate::messages::{Message, MessageKind};

const FIELD_FORMAT: &str = "{int, int, <ubyte:2>}";
const MSG_FORMAT: &str = "{int, int, <cb3aField:2>}";
const ENVELOPE_FORMAT: &str = "{int, int, int, <cb3aMsg:3>}";
/// Step number of an envelope published outside the step protocol: delivered at once.
const UNSTEPPED: i64 = -1;

#[derive(Debug, Default)]
struct StepInbox {
    envelopes: usize,
    messages: Vec<(u32, i64, Message)>,
}

struct Connected {
    module: Module,
    me: Declaration,
    step: i64,
    names: BTreeMap<MessageKind, String>,
    by_name: BTreeMap<String, MessageKind>,
    /// Envelopes a step brings: one per (subscribed kind, other publisher of it).
    expected_per_step: usize,
    inbox: BTreeMap<i64, StepInbox>,
    sequence: i64,
    scratch: Vec<(usize, Vec<u8>)>,
}

/// A wrapper over the CMU-IPC-compatible middleware: `inproc` (embedded central) or
/// `HOST:PORT` of a running central.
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

impl Wrapper for IpcWrapper {
    fn middleware(&self) -> &'static str {
        "ipc"
    }

    fn connect(&mut self, me: &Declaration, federation: &FederationInfo) -> Result<(), WrapperError> {
        self.name = me.component.clone();
        let mut module = Module::connect(&me.component, &self.central).map_err(|e| self.err(e))?;
        module.define_format("cb3aField", FIELD_FORMAT).map_err(|e| self.err(e))?;
        module.define_format("cb3aMsg", MSG_FORMAT).map_err(|e| self.err(e))?;
        let mut names = BTreeMap::new();
        let mut by_name = BTreeMap::new();
        for &kind in me.publishes.iter().chain(&me.subscribes) {
            let name = format!("{}.{}", federation.name, kind.name());
            module.define_msg(&name, ENVELOPE_FORMAT).map_err(|e| self.err(e))?;
            names.insert(kind, name.clone());
            by_name.insert(name, kind);
        }
        for &kind in &me.subscribes {
            if let Some(name) = names.get(&kind) {
                module.subscribe_queued(name).map_err(|e| self.err(e))?;
            }
        }
        let expected_per_step = me
            .subscribes
            .iter()
            .map(|&k| {
                federation.members.iter().filter(|m| m.index != me.index && m.publishes.contains(&k)).count()
            })
            .sum();
        self.conn = Some(Connected {
            module,
            me: me.clone(),
            step: federation.step.micros().max(1),
            names,
            by_name,
            expected_per_step,
            inbox: BTreeMap::new(),
            sequence: 0,
            scratch: Vec::new(),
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
        c.send(msg.kind(), UNSTEPPED, &[(seq, msg)])
    }

    fn publish_all(&mut self, now: SimTime, msgs: &[Message]) -> Result<(), WrapperError> {
        let c = self.conn()?;
        // Refused before anything is sent, so a step is never half published.
        if let Some(m) = msgs.iter().find(|m| !c.me.publishes.contains(&m.kind())) {
            return Err(WrapperError::NotDeclared { component: c.me.component.clone(), kind: m.kind() });
        }
        let step = now.micros() / c.step;
        // Sequence numbers follow the order of `msgs`, not the kind of each envelope, so the
        // subscriber's (sender, sequence) sort restores the publication order the RTI keeps.
        let base = c.sequence;
        c.sequence += msgs.len() as i64;
        for i in 0..c.me.publishes.len() {
            let kind = c.me.publishes[i];
            let of_kind: Vec<(i64, &Message)> =
                (base + 1..).zip(msgs).filter(|(_, m)| m.kind() == kind).collect();
            c.send(kind, step, &of_kind)?;
        }
        Ok(())
    }

    fn tick(&mut self, until: SimTime, deliver: &mut dyn FnMut(Message)) -> Result<Tick, WrapperError> {
        let c = self.conn()?;
        c.receive()?;
        // Messages published in the step before `until` are due now.
        let due = until.micros() / c.step - 1;
        if due >= 0 && c.expected_per_step > 0 {
            let have = c.inbox.get(&due).map_or(0, |s| s.envelopes);
            if have < c.expected_per_step {
                return Ok(Tick::Pending);
            }
        }
        let later = c.inbox.split_off(&(due + 1));
        let ready = std::mem::replace(&mut c.inbox, later);
        for (_, mut inbox) in ready {
            inbox.messages.sort_by_key(|(sender, seq, _)| (*sender, *seq));
            for (_, _, msg) in inbox.messages {
                deliver(msg);
            }
        }
        Ok(Tick::Ready)
    }
}

impl Connected {
    fn component_err(&self, source: IpcError) -> WrapperError {
        WrapperError::Ipc { component: self.me.component.clone(), source }
    }

    /// Publishes one envelope of `kind` holding `msgs`, each with its sender sequence number.
    fn send(&mut self, kind: MessageKind, step: i64, msgs: &[(i64, &Message)]) -> Result<(), WrapperError> {
        let Some(name) = self.names.get(&kind).cloned() else {
            return Err(WrapperError::NotDeclared { component: self.me.component.clone(), kind });
        };
        let mut encoded = Vec::with_capacity(msgs.len());
        for &(seq, msg) in msgs {
            self.scratch.clear();
            msg.encode(&mut self.scratch);
            let fields: Vec<Value> = self
                .scratch
                .iter()
                .map(|(index, bytes)| {
                    Value::Struct(vec![
                        Value::Int(*index as i64),
                        Value::Int(bytes.len() as i64),
                        Value::Array(bytes.iter().map(|b| Value::UInt(u64::from(*b))).collect()),
                    ])
                })
                .collect();
            encoded.push(Value::Struct(vec![
                Value::Int(seq),
                Value::Int(fields.len() as i64),
                Value::Array(fields),
            ]));
        }
        let envelope = Value::Struct(vec![
            Value::Int(i64::from(self.me.index)),
            Value::Int(step),
            Value::Int(encoded.len() as i64),
            Value::Array(encoded),
        ]);
        self.module.publish(&name, &envelope).map_err(|e| self.component_err(e))
    }

    /// Moves every waiting IPC message into the inbox.
    fn receive(&mut self) -> Result<(), WrapperError> {
        loop {
            self.module.listen(Duration::ZERO).map_err(|e| self.component_err(e))?;
            let mut got = false;
            while let Some(raw) = self.module.take_message() {
                got = true;
                let Some(&kind) = self.by_name.get(&raw.name) else { continue };
                let filed = match raw.value() {
                    Ok(value) => self.file_envelope(kind, &value),
                    Err(e) => Err(format!("{kind:?} envelope does not unmarshal: {e}")),
                };
                if let Err(what) = filed {
                    tracing::warn!(component = %self.me.component, "dropped {what}");
                }
            }
            if !got {
                return Ok(());
            }
        }
    }

    /// Files one envelope; an envelope or message that does not parse is dropped with a
    /// warning (a peer's bad message costs that message, not the mission).
    fn file_envelope(&mut self, kind: MessageKind, value: &Value) -> Result<(), String> {
        let bad = |what: &str| format!("{kind:?} envelope: {what}");
        let Value::Struct(parts) = value else { return Err(bad("not a struct")) };
        let (Some(sender), Some(step), Some(Value::Array(msgs))) =
            (parts.first().and_then(int), parts.get(1).and_then(int), parts.get(3))
        else {
            return Err(bad("missing sender, step or messages"));
        };
        let sender = u32::try_from(sender).map_err(|_| bad("negative sender"))?;
        if sender == self.me.index {
            return Ok(()); // our own publication (IPC delivers to every subscriber)
        }
        let mut decoded = Vec::with_capacity(msgs.len());
        for m in msgs {
            let Value::Struct(mp) = m else { return Err(bad("message not a struct")) };
            let (Some(seq), Some(Value::Array(fields))) = (mp.first().and_then(int), mp.get(2)) else {
                return Err(bad("message without sequence or fields"));
            };
            let mut owned: Vec<(usize, Vec<u8>)> = Vec::with_capacity(fields.len());
            for f in fields {
                let Value::Struct(fp) = f else { return Err(bad("field not a struct")) };
                let (Some(index), Some(Value::Array(bytes))) = (fp.first().and_then(int), fp.get(2)) else {
                    return Err(bad("field without index or bytes"));
                };
                let index = usize::try_from(index).map_err(|_| bad("negative field index"))?;
                let bytes: Option<Vec<u8>> = bytes.iter().map(byte).collect();
                owned.push((index, bytes.ok_or_else(|| bad("field byte out of range"))?));
            }
            let pairs: Vec<(usize, &[u8])> = owned.iter().map(|(i, b)| (*i, b.as_slice())).collect();
            match kind.decode(&pairs, None) {
                Ok(msg) => decoded.push((sender, seq, msg)),
                Err(error) => tracing::warn!(
                    component = %self.me.component, ?kind, sender, %error,
                    "dropped a message that does not decode"
                ),
            }
        }
        // The envelope counts once it parsed, so the step completes even if a message in
        // it was dropped.
        let inbox = self.inbox.entry(if step == UNSTEPPED { i64::MIN } else { step }).or_default();
        inbox.envelopes += 1;
        inbox.messages.extend(decoded);
        Ok(())
    }
}

fn int(v: &Value) -> Option<i64> {
    match v {
        Value::Int(i) => Some(*i),
        Value::UInt(u) => i64::try_from(*u).ok(),
        _ => None,
    }
}

fn byte(v: &Value) -> Option<u8> {
    match v {
        Value::UInt(u) => u8::try_from(*u).ok(),
        Value::Int(i) => u8::try_from(*i).ok(),
        Value::Char(c) => Some(*c),
        _ => None,
    }
}
