//! The RTI wrapper: each message kind is a FOM class (thesis §5.3, MÄK RTI wrapper).
//!
//! Object-class messages: the publisher publishes the class attributes and registers one
//! object instance named `<kind><component>`; `publish` is `update_attribute_values`, and
//! subscribers reflect. Interaction classes are sent as interactions. Every federate is
//! time-regulating (lookahead = one step) and time-constrained, and every message carries
//! the timestamp of the next step, so delivery is in timestamp order with the RTI's
//! deterministic tie-break (timestamp, sender, sequence).
//!
//! Start barrier: each member learns who has joined from the MOM's `HLAfederate` objects
//! (`peers.rs`). Once every member is in, the first member of the mission registers the
//! synchronization point `cb3a-ready` for exactly the members; each achieves it when
//! announced (its declarations are done by then), and time starts at
//! `federationSynchronized`. So nobody sends a timestamped message before every
//! subscriber has subscribed. A member whose `HLAfederate` object is removed without a
//! prior MissionEvent Shutdown/Crashed has died.

mod peers;
mod save;

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use cb3a_rti::Endpoint;
use cb3a_rti::{
    AttributeHandle, Callback, FomModule, InteractionClassHandle, LogicalTime, LogicalTimeInterval,
    ObjectClassHandle, ObjectInstanceHandle, ParameterHandle, ResignAction, RtiAmbassador, RtiError,
};
use prost::bytes::Bytes;

use super::{
    Declaration, EndReason, FederationInfo, RestoreProgress, SaveProgress, Tick, Wrapper, WrapperError,
};
use crate::component::SimTime;
use crate::messages::{ClassKind, Message, MessageKind};
use peers::Peers;
use save::SaveTrack;

/// How long connect may wait for the RTI's answers (joins, enables, reservations).
const CONNECT_TIMEOUT: Duration = Duration::from_secs(30);
/// Join attempts, ticking between them, as the thesis's wrapper does.
const JOIN_ATTEMPTS: u32 = 10;
/// The synchronization point every member achieves before time starts.
const READY: &str = "cb3a-ready";
/// How often a member waiting at the start barrier says whom it waits for.
const WAIT_LOG_PERIOD: Duration = Duration::from_secs(5);

#[derive(Debug)]
struct ObjectBinding {
    class: ObjectClassHandle,
    /// Attribute handle of each field index.
    handles: Vec<AttributeHandle>,
    /// Field index of each attribute handle.
    index_of: FieldIndex,
}

#[derive(Debug)]
struct InteractionBinding {
    class: InteractionClassHandle,
    handles: Vec<ParameterHandle>,
    index_of: FieldIndex,
}

/// Field index by handle number: a dense table, because every reflection looks up each
/// of its attributes (handles are small numbers given out in FOM order).
#[derive(Debug)]
struct FieldIndex(Vec<Option<usize>>);

impl FieldIndex {
    fn of(handles: impl Iterator<Item = u32>) -> FieldIndex {
        let mut table = Vec::new();
        for (i, h) in handles.enumerate() {
            let at = h as usize;
            if table.len() <= at {
                table.resize(at + 1, None);
            }
            table[at] = Some(i);
        }
        FieldIndex(table)
    }

    fn get(&self, handle: u32) -> Option<usize> {
        self.0.get(handle as usize).copied().flatten()
    }
}

#[derive(Debug)]
enum Binding {
    Object(ObjectBinding),
    Interaction(InteractionBinding),
}

#[derive(Debug)]
struct Joined {
    amb: RtiAmbassador,
    component: String,
    step: LogicalTimeInterval,
    bindings: BTreeMap<MessageKind, Binding>,
    /// The instance this component registered for each object kind it publishes.
    instances: BTreeMap<MessageKind, ObjectInstanceHandle>,
    /// Instances discovered: their kind, and the last state (updates may be partial).
    discovered: BTreeMap<ObjectInstanceHandle, (MessageKind, Option<Message>)>,
    class_kinds: BTreeMap<ObjectClassHandle, MessageKind>,
    interaction_kinds: BTreeMap<InteractionClassHandle, MessageKind>,
    granted: LogicalTime,
    requested: Option<LogicalTime>,
    /// Callbacks of one tick (kept for its allocation).
    callbacks: Vec<Callback>,
    /// The `(field index, bytes)` pairs of one received message, kept empty between
    /// messages only for its allocation (see [`recycle`]).
    pairs: Vec<(usize, &'static [u8])>,
    /// Reused for every message sent: the packed values and where each lies.
    encoder: cb3a_fom::codec::Encoder,
    spans: cb3a_fom::typed::PackedSpans,
    /// Who has joined (the MOM's HLAfederate objects); nobody advances before all have.
    peers: Peers,
    /// This member registers the start point (the first member of the mission).
    registrar: bool,
    registered: bool,
    /// Set at `federationSynchronized` of the start point.
    started: bool,
    last_wait_log: Instant,
    separate_processes: bool,
    /// Kinds received only to see the mission end, not delivered to the component.
    watch_only: Option<MessageKind>,
    mission_over: bool,
    /// Where this federate is in a federation save (`save.rs`).
    save: SaveTrack,
}

/// A wrapper over the RTI, in process (`inproc`) or over TCP (`tcp://HOST:PORT`).
#[derive(Debug)]
pub struct RtiWrapper {
    endpoint: Target,
    name: String,
    joined: Option<Joined>,
}

/// Where a wrapper joins.
#[derive(Debug)]
enum Target {
    /// An endpoint's text (`inproc`, `tcp://…`, `fedpro://…`), parsed when it connects.
    Named(String),
    /// An RTI handed in: the runner gives each one-process run its own (see [`RtiWrapper::on`]).
    Given(Endpoint),
}

impl RtiWrapper {
    pub fn new(endpoint: impl Into<String>) -> Self {
        RtiWrapper { endpoint: Target::Named(endpoint.into()), name: String::new(), joined: None }
    }

    /// A wrapper joining through `rti`: the runner gives each one-process run its own
    /// in-process RTI, so runs in parallel (a batch) never wait on each other's lock.
    pub fn on(rti: Endpoint) -> Self {
        RtiWrapper { endpoint: Target::Given(rti), name: String::new(), joined: None }
    }

    fn err(&self, source: RtiError) -> WrapperError {
        WrapperError::Rti { component: self.name.clone(), source }
    }

    fn joined(&mut self) -> Result<&mut Joined, WrapperError> {
        let name = &self.name;
        self.joined.as_mut().ok_or_else(|| WrapperError::NotConnected { component: name.clone() })
    }
}

fn bind(amb: &mut RtiAmbassador, kind: MessageKind) -> Result<Binding, RtiError> {
    match kind.class_kind() {
        ClassKind::Object => {
            let class = amb.get_object_class_handle(kind.fom_class())?;
            let handles: Vec<AttributeHandle> = kind
                .field_names()
                .iter()
                .map(|n| amb.get_attribute_handle(class, n))
                .collect::<Result<_, _>>()?;
            let index_of = FieldIndex::of(handles.iter().map(|h| h.0));
            Ok(Binding::Object(ObjectBinding { class, handles, index_of }))
        }
        ClassKind::Interaction => {
            let class = amb.get_interaction_class_handle(kind.fom_class())?;
            let handles: Vec<ParameterHandle> = kind
                .field_names()
                .iter()
                .map(|n| amb.get_parameter_handle(class, n))
                .collect::<Result<_, _>>()?;
            let index_of = FieldIndex::of(handles.iter().map(|h| h.0));
            Ok(Binding::Interaction(InteractionBinding { class, handles, index_of }))
        }
    }
}

/// Evokes callbacks until `pred` matches one, keeping the others for later delivery.
fn wait_for(
    amb: &mut RtiAmbassador,
    kept: &mut Vec<Callback>,
    what: &str,
    mut pred: impl FnMut(&Callback) -> bool,
) -> Result<(), RtiError> {
    let found = amb.wait_for(CONNECT_TIMEOUT, &mut pred, |cb| kept.push(cb))?;
    match found {
        Some(_) => Ok(()),
        None => Err(RtiError::RTIinternalError(format!("no {what} within {CONNECT_TIMEOUT:?}"))),
    }
}

impl Wrapper for RtiWrapper {
    fn middleware(&self) -> &'static str {
        "rti"
    }

    fn connect(&mut self, me: &Declaration, federation: &FederationInfo) -> Result<(), WrapperError> {
        self.name = me.component.clone();
        let amb = match &self.endpoint {
            Target::Given(rti) => RtiAmbassador::connect(rti),
            Target::Named(text) => RtiAmbassador::connect_str(text),
        };
        let mut amb = amb.map_err(|e| self.err(e))?;
        let fom = FomModule::new(federation.fom_name.clone(), federation.fom_xml.clone());
        match amb.create_federation_execution(&federation.name, &[fom]) {
            Ok(()) | Err(RtiError::FederationExecutionAlreadyExists { .. }) => {}
            Err(e) => return Err(self.err(e)),
        }
        let mut attempt = 0;
        loop {
            match amb.join_federation_execution(&me.component, &me.component, &federation.name) {
                Ok(_) => break,
                Err(e @ RtiError::FederationExecutionDoesNotExist { .. }) if attempt + 1 < JOIN_ATTEMPTS => {
                    attempt += 1;
                    tracing::debug!(component = %me.component, attempt, "join failed ({e}); retrying");
                    amb.evoke_callbacks(Duration::from_millis(100), |_| {}).map_err(|e| self.err(e))?;
                }
                Err(e) => return Err(self.err(e)),
            }
        }

        // In separate processes every member watches MissionEvent to stop with the mission.
        let watch_only = (federation.separate_processes
            && !me.subscribes.contains(&MessageKind::MissionEvent))
        .then_some(MessageKind::MissionEvent);
        let subscribes: Vec<MessageKind> = me.subscribes.iter().copied().chain(watch_only).collect();
        let mut kinds: Vec<MessageKind> = me.publishes.iter().chain(&subscribes).copied().collect();
        kinds.sort();
        kinds.dedup();
        let mut bindings = BTreeMap::new();
        for kind in kinds {
            bindings.insert(kind, bind(&mut amb, kind).map_err(|e| self.err(e))?);
        }
        let mut kept = Vec::new();
        let mut instances = BTreeMap::new();
        for &kind in &me.publishes {
            match bindings.get(&kind) {
                Some(Binding::Object(b)) => {
                    amb.publish_object_class_attributes(b.class, &b.handles).map_err(|e| self.err(e))?;
                    let name = format!("{}{}", kind.name(), me.component);
                    amb.reserve_object_instance_name(&name).map_err(|e| self.err(e))?;
                    let n = name.clone();
                    wait_for(&mut amb, &mut kept, "name reservation", |cb| match cb {
                        Callback::ObjectInstanceNameReservationSucceeded { name } => *name == n,
                        Callback::ObjectInstanceNameReservationFailed { name } => *name == n,
                        _ => false,
                    })
                    .map_err(|e| self.err(e))?;
                    let object =
                        amb.register_object_instance_with_name(b.class, &name).map_err(|e| self.err(e))?;
                    instances.insert(kind, object);
                }
                Some(Binding::Interaction(b)) => {
                    amb.publish_interaction_class(b.class).map_err(|e| self.err(e))?;
                }
                None => {}
            }
        }
        let mut class_kinds = BTreeMap::new();
        let mut interaction_kinds = BTreeMap::new();
        for &kind in &subscribes {
            match bindings.get(&kind) {
                Some(Binding::Object(b)) => {
                    amb.subscribe_object_class_attributes(b.class, &b.handles).map_err(|e| self.err(e))?;
                    class_kinds.insert(b.class, kind);
                }
                Some(Binding::Interaction(b)) => {
                    amb.subscribe_interaction_class(b.class).map_err(|e| self.err(e))?;
                    interaction_kinds.insert(b.class, kind);
                }
                None => {}
            }
        }
        let expected = federation.members.iter().map(|m| m.component.clone()).collect();
        let peers = Peers::subscribe(&mut amb, expected).map_err(|e| self.err(e))?;
        let step = LogicalTimeInterval(federation.step.micros());
        amb.enable_time_regulation(step).map_err(|e| self.err(e))?;
        wait_for(&mut amb, &mut kept, "timeRegulationEnabled", |cb| {
            matches!(cb, Callback::TimeRegulationEnabled { .. })
        })
        .map_err(|e| self.err(e))?;
        amb.enable_time_constrained().map_err(|e| self.err(e))?;
        wait_for(&mut amb, &mut kept, "timeConstrainedEnabled", |cb| {
            matches!(cb, Callback::TimeConstrainedEnabled { .. })
        })
        .map_err(|e| self.err(e))?;
        // Until time starts, the MOM's receive-order answers must not wait for a grant.
        amb.enable_asynchronous_delivery().map_err(|e| self.err(e))?;
        let granted = amb.query_logical_time().map_err(|e| self.err(e))?;
        let registrar = federation.members.iter().min_by_key(|m| m.index).map(|m| &m.component);
        let mut joined = Joined {
            amb,
            component: me.component.clone(),
            step,
            bindings,
            instances,
            discovered: BTreeMap::new(),
            class_kinds,
            interaction_kinds,
            granted,
            requested: None,
            callbacks: Vec::new(),
            pairs: Vec::new(),
            encoder: cb3a_fom::codec::Encoder::new(),
            spans: Vec::new(),
            peers,
            registrar: registrar == Some(&me.component),
            registered: false,
            started: false,
            last_wait_log: Instant::now(),
            separate_processes: federation.separate_processes,
            watch_only,
            mission_over: false,
            save: SaveTrack::default(),
        };
        // Discoveries may already have arrived while we were declaring.
        let mut sink = |_m: Message| {};
        for cb in kept {
            joined.on_callback(cb, &mut sink)?;
        }
        self.joined = Some(joined);
        Ok(())
    }

    fn disconnect(&mut self) -> Result<(), WrapperError> {
        let Some(mut j) = self.joined.take() else { return Ok(()) };
        j.amb.resign_federation_execution(ResignAction::DeleteObjects).map_err(|e| self.err(e))?;
        j.amb.disconnect().map_err(|e| self.err(e))
    }

    fn publish(&mut self, msg: &Message) -> Result<(), WrapperError> {
        let j = self.joined()?;
        j.send(msg, None)?;
        j.amb.flush().map_err(|source| WrapperError::Rti { component: j.component.clone(), source })
    }

    fn publish_all(&mut self, _now: SimTime, msgs: &[Message]) -> Result<(), WrapperError> {
        let j = self.joined()?;
        // The earliest timestamp a regulating federate may use is its time plus lookahead.
        let stamp = j.granted.plus(j.step);
        for msg in msgs {
            j.send(msg, Some(stamp))?;
        }
        j.amb.flush().map_err(|source| WrapperError::Rti { component: j.component.clone(), source })
    }

    fn request_advance(&mut self, until: SimTime) -> Result<(), WrapperError> {
        let j = self.joined()?;
        match j.started {
            true => j.request_advance(LogicalTime(until.micros())),
            false => Ok(()),
        }
    }

    fn tick(&mut self, until: SimTime, deliver: &mut dyn FnMut(Message)) -> Result<Tick, WrapperError> {
        let j = self.joined()?;
        if !j.started {
            return j.wait_for_start(deliver);
        }
        let target = LogicalTime(until.micros());
        j.request_advance(target)?;
        // The buffer is kept between ticks: a step's callbacks need no allocation.
        let mut callbacks = std::mem::take(&mut j.callbacks);
        j.amb
            .evoke_callbacks(Duration::ZERO, |cb| callbacks.push(cb))
            .map_err(|source| WrapperError::Rti { component: j.component.clone(), source })?;
        for cb in callbacks.drain(..) {
            j.on_callback(cb, deliver)?;
        }
        j.callbacks = callbacks;
        if j.granted < target {
            return Ok(Tick::Pending);
        }
        // Only once granted: everyone else has then finished the step before, so the one
        // that announced the end does not leave while others could mistake it for a death.
        if j.mission_over {
            return Ok(Tick::Ended(EndReason::MissionOver));
        }
        // Checked only once granted: the removal of a member's MOM object is receive-order,
        // held for a grant, and the MissionEvent a member announced before leaving is
        // delivered with the grant of its timestamp, which comes no later.
        if j.separate_processes && !j.peers.lost().is_empty() {
            tracing::warn!(component = %j.component, left = ?j.peers.lost(), "a member left the federation");
            return Ok(Tick::Ended(EndReason::MemberLeft));
        }
        Ok(Tick::Ready)
    }

    fn waiting_for(&self) -> Vec<String> {
        let Some(j) = self.joined.as_ref().filter(|j| !j.started) else { return Vec::new() };
        let missing = j.peers.missing();
        if missing.is_empty() {
            return vec![format!("the start point {READY} (for {:.1} s)", j.peers.waited_secs())];
        }
        vec![format!("{} to join (for {:.1} s)", missing.join(", "), j.peers.waited_secs())]
    }

    fn request_save(&mut self, label: &str, at: SimTime) -> Result<bool, WrapperError> {
        self.joined()?.request_save(label, at).map(|()| true)
    }

    fn poll_save(&mut self, deliver: &mut dyn FnMut(Message)) -> Result<SaveProgress, WrapperError> {
        self.joined()?.poll_save(deliver)
    }

    fn save_done(&mut self, ok: bool) -> Result<(), WrapperError> {
        self.joined()?.save_done(ok)
    }

    fn ready_to_restore(&mut self, deliver: &mut dyn FnMut(Message)) -> Result<bool, WrapperError> {
        self.joined()?.ready_to_restore(deliver)
    }

    fn request_restore(&mut self, label: &str) -> Result<bool, WrapperError> {
        self.joined()?.request_restore(label).map(|()| true)
    }

    fn poll_restore(&mut self, deliver: &mut dyn FnMut(Message)) -> Result<RestoreProgress, WrapperError> {
        self.joined()?.poll_restore(deliver)
    }

    fn restore_done(&mut self, ok: bool) -> Result<(), WrapperError> {
        self.joined()?.restore_done(ok)
    }
}

impl Joined {
    fn note_mission_end(&mut self, msg: &Message) {
        use crate::messages::types::MissionEventEnum as K;
        if let Message::MissionEvent(e) = msg {
            self.mission_over |= self.separate_processes && matches!(e.kind, K::Shutdown | K::Crashed);
        }
    }

    /// A time advance request to `target`, unless granted or asked already.
    fn request_advance(&mut self, target: LogicalTime) -> Result<(), WrapperError> {
        if self.granted < target && self.requested != Some(target) {
            self.amb.time_advance_request(target).map_err(|e| self.rti_err(e))?;
            self.requested = Some(target);
        }
        Ok(())
    }

    fn rti_err(&self, source: RtiError) -> WrapperError {
        WrapperError::Rti { component: self.component.clone(), source }
    }

    /// The start barrier: `Pending` until `federationSynchronized` of [`READY`].
    fn wait_for_start(&mut self, deliver: &mut dyn FnMut(Message)) -> Result<Tick, WrapperError> {
        let mut callbacks = Vec::new();
        self.amb.evoke_callbacks(Duration::ZERO, |cb| callbacks.push(cb)).map_err(|e| self.rti_err(e))?;
        for cb in callbacks {
            self.on_callback(cb, deliver)?;
        }
        if self.started {
            return Ok(Tick::Pending);
        }
        let missing = self.peers.missing();
        if self.registrar && !self.registered && missing.is_empty() {
            let members = self.peers.handles();
            self.amb
                .register_federation_synchronization_point(READY, b"", Some(&members))
                .map_err(|e| self.rti_err(e))?;
            self.amb.flush().map_err(|e| self.rti_err(e))?;
            self.registered = true;
        }
        if self.last_wait_log.elapsed() >= WAIT_LOG_PERIOD {
            self.last_wait_log = Instant::now();
            let waited = format!("{:.1}", self.peers.waited_secs());
            if missing.is_empty() {
                tracing::info!(component = %self.component, waited_s = %waited, "every member joined; waiting for {READY}");
            } else {
                tracing::info!(component = %self.component, waiting_for = ?missing, waited_s = %waited, "waiting for members to join");
            }
        }
        Ok(Tick::Pending)
    }

    fn send(&mut self, msg: &Message, time: Option<LogicalTime>) -> Result<(), WrapperError> {
        let kind = msg.kind();
        // The RTI does not reflect a federate's own messages: the one announcing the end
        // of the mission (SBED's shutdown, the aircraft's crash) learns it by sending.
        self.note_mission_end(msg);
        self.encoder.clear();
        self.spans.clear();
        msg.encode_packed(&mut self.encoder, &mut self.spans);
        // One shared buffer for the whole message; each value is a view of it, and every
        // reflection of it to every subscriber shares it too.
        let bytes = Bytes::copy_from_slice(self.encoder.as_bytes());
        let spans = &self.spans;
        // The kind's name is the tag: static, so no receiver copies or counts it.
        let tag = Bytes::from_static(kind.name().as_bytes());
        let result = match self.bindings.get(&kind) {
            Some(Binding::Object(b)) => {
                let Some(&object) = self.instances.get(&kind) else {
                    return Err(WrapperError::NotDeclared { component: self.component.clone(), kind });
                };
                let mut values = Vec::with_capacity(spans.len());
                values.extend(
                    spans.iter().filter_map(|(i, r)| b.handles.get(*i).map(|h| (*h, bytes.slice(r.clone())))),
                );
                self.amb.update_attribute_values_tagged(object, values, tag, time)
            }
            Some(Binding::Interaction(b)) => {
                let mut values = Vec::with_capacity(spans.len());
                values.extend(
                    spans.iter().filter_map(|(i, r)| b.handles.get(*i).map(|h| (*h, bytes.slice(r.clone())))),
                );
                self.amb.send_interaction_tagged(b.class, values, tag, time)
            }
            None => return Err(WrapperError::NotDeclared { component: self.component.clone(), kind }),
        };
        result.map_err(|source| self.rti_err(source))
    }

    fn on_callback(&mut self, cb: Callback, deliver: &mut dyn FnMut(Message)) -> Result<(), WrapperError> {
        match cb {
            Callback::DiscoverObjectInstance { object, class, .. } => {
                let mom = self
                    .peers
                    .discovered(&mut self.amb, object, class)
                    .map_err(|source| WrapperError::Rti { component: self.component.clone(), source })?;
                if mom {
                    return Ok(());
                }
                if let Some(&kind) = self.class_kinds.get(&class) {
                    self.discovered.insert(object, (kind, None));
                }
            }
            Callback::RemoveObjectInstance { object, .. } => {
                if !self.peers.removed(object) {
                    self.discovered.remove(&object);
                }
            }
            Callback::ReflectAttributeValues { object, values, .. }
                if self.peers.reflected(object, &values) => {}
            Callback::AnnounceSynchronizationPoint { label, .. } if label == READY => {
                // Announced only once every member is in; this one has declared everything.
                self.amb.synchronization_point_achieved(&label, true).map_err(|e| self.rti_err(e))?;
                self.amb.flush().map_err(|e| self.rti_err(e))?;
            }
            Callback::FederationSynchronized { label, .. } if label == READY => {
                self.amb.disable_asynchronous_delivery().map_err(|e| self.rti_err(e))?;
                tracing::debug!(component = %self.component, waited_s = self.peers.waited_secs(), "time starts");
                self.started = true;
            }
            Callback::ReflectAttributeValues { object, values, producer, .. } => {
                let Some((kind, previous)) = self.discovered.get_mut(&object) else {
                    return Ok(()); // an instance of a class we did not subscribe as a message
                };
                let kind = *kind;
                let Some(Binding::Object(b)) = self.bindings.get(&kind) else { return Ok(()) };
                let mut pairs = recycle(std::mem::take(&mut self.pairs));
                pairs.extend(values.iter().filter_map(|(h, v)| b.index_of.get(h.0).map(|i| (i, v.as_ref()))));
                // Decoded onto the kept state, which the next (maybe partial) update builds on.
                let decoded = kind.decode_onto(&pairs, previous);
                self.pairs = recycle(pairs);
                // A peer's bad update costs that update, not the mission: warn and drop it.
                match decoded {
                    Ok(()) => {
                        if let Some(msg) = previous {
                            deliver(msg.clone());
                        }
                    }
                    Err(error) => tracing::warn!(
                        component = %self.component, ?kind, %object, %producer, %error,
                        "dropped an attribute update that does not decode"
                    ),
                }
            }
            Callback::ReceiveInteraction { class, parameters, producer, .. } => {
                let Some(&kind) = self.interaction_kinds.get(&class) else { return Ok(()) };
                let Some(Binding::Interaction(b)) = self.bindings.get(&kind) else { return Ok(()) };
                let mut pairs = recycle(std::mem::take(&mut self.pairs));
                pairs.extend(
                    parameters.iter().filter_map(|(h, v)| b.index_of.get(h.0).map(|i| (i, v.as_ref()))),
                );
                let decoded = kind.decode(&pairs, None);
                self.pairs = recycle(pairs);
                match decoded {
                    Ok(msg) => {
                        self.note_mission_end(&msg);
                        if self.watch_only != Some(kind) {
                            deliver(msg);
                        }
                    }
                    Err(error) => tracing::warn!(
                        component = %self.component, ?kind, %producer, %error,
                        "dropped an interaction that does not decode"
                    ),
                }
            }
            Callback::TimeAdvanceGrant { time } => {
                self.granted = time;
                self.requested = None;
            }
            Callback::InitiateFederateSave { .. }
            | Callback::FederationSaved
            | Callback::FederationNotSaved { .. }
            | Callback::RequestFederationRestoreFailed { .. }
            | Callback::InitiateFederateRestore { .. }
            | Callback::FederationRestored
            | Callback::FederationNotRestored { .. } => self.save.on_callback(cb),
            Callback::ProvideAttributeValueUpdate { .. } => {
                // Every step republishes everything, so a requester gets fresh values anyway.
            }
            other => tracing::debug!(component = %self.component, callback = other.hla_name(), "ignored"),
        }
        Ok(())
    }
}

/// An empty pairs buffer with the allocation of `pairs`, for borrows of another lifetime:
/// the message being decoded borrows its callback, the kept buffer outlives it. Collecting
/// an emptied vector into one of the same layout reuses its allocation.
fn recycle<'b>(mut pairs: Vec<(usize, &[u8])>) -> Vec<(usize, &'b [u8])> {
    pairs.clear();
    // Empty: the map never runs, it only changes the borrow's lifetime.
    pairs.into_iter().map(|(i, _)| (i, &[][..])).collect()
}
