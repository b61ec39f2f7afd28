//! Time management: regulation, constrained delivery and the grant algorithm.
//!
//! Each regulating federate j has a *promise*: the least timestamp it may still send.
//! Idle, it is its logical time plus lookahead; with a TAR/TARA pending, the requested
//! time plus lookahead; with an NMR/NMRA/FQR pending, the earliest time it could still be
//! granted (min of its request, its first queued TSO message and its own GALT, found by
//! relaxation) plus lookahead. With zero lookahead the promise of a federate whose
//! pending (or, idle, last granted) advance is a TAR or NMR is *open*: it may only send
//! strictly after that time (1516-2010 8.1.1); the Available forms (TARA, NMRA) and FQR
//! keep it closed, letting it send at that very time. GALT for federate F is the least
//! promise of the *other* regulating federates. Leaving F out and counting pending
//! requests is what lets federates whose lookahead is smaller than their step advance.
//!
//! Delivery to a time-constrained federate is held until a grant: receive-order messages
//! first, sorted by (sender, sender sequence), then timestamp-order messages sorted by
//! (timestamp, sender, sequence), then the grant itself. That order depends only on what
//! was sent, never on when it arrived, so runs are repeatable.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use super::federation::{Federate, Federation, deliver};
use super::outbox::Outbox;
use super::request::AdvanceKind;
use super::save::GrantGate;
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{FederateHandle, LogicalTime, LogicalTimeInterval, OrderType};

/// A lower bound on future timestamps: `open` means strictly after `time`.
/// Ordered so that (t, closed) < (t, open) < (t + 1, closed).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct Bound {
    pub time: LogicalTime,
    pub open: bool,
}

impl Bound {
    fn closed(time: LogicalTime) -> Bound {
        Bound { time, open: false }
    }

    /// Whether a message stamped `t` keeps this promise.
    fn admits(self, t: LogicalTime) -> bool {
        t > self.time || (t == self.time && !self.open)
    }
}

/// A message waiting for a grant, ordered by (time, sender, seq).
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(crate) struct Message {
    pub time: LogicalTime,
    pub sender: FederateHandle,
    pub seq: u64,
    pub cb: Callback,
}

impl Message {
    fn key(&self) -> (LogicalTime, FederateHandle, u64) {
        (self.time, self.sender, self.seq)
    }

    /// Delivers now, or holds for the receiver's next grant when it is constrained.
    pub fn route(self, log: &mut Option<String>, out: &mut Outbox, recv: &mut Federate, order: OrderType) {
        let t = &mut recv.time;
        if !t.constrained || (order == OrderType::Receive && t.async_delivery) {
            deliver(log, out, recv, self.cb);
        } else if order == OrderType::TimeStamp {
            t.tso.push(Reverse(self));
        } else {
            t.held_ro.push(self);
        }
    }
}

impl PartialEq for Message {
    fn eq(&self, other: &Self) -> bool {
        self.key() == other.key()
    }
}
impl Eq for Message {}
impl PartialOrd for Message {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Message {
    fn cmp(&self, other: &Self) -> Ordering {
        self.key().cmp(&other.key())
    }
}

/// Time-management state of one federate.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub(crate) struct TimeState {
    pub logical: LogicalTime,
    pub regulating: bool,
    pub lookahead: LogicalTimeInterval,
    pub constrained: bool,
    pub constrained_pending: bool,
    /// Asynchronous delivery: receive-order messages are not held for the next grant.
    pub async_delivery: bool,
    pub advancing: Option<(AdvanceKind, LogicalTime)>,
    /// How the last grant was asked for (the promise of an idle zero-lookahead federate
    /// depends on it).
    pub last_grant: Option<AdvanceKind>,
    pub tso: BinaryHeap<Reverse<Message>>,
    pub held_ro: Vec<Message>,
}

impl TimeState {
    fn next_tso(&self) -> Option<LogicalTime> {
        self.tso.peek().map(|m| m.0.time)
    }

    /// Whether a zero lookahead promises strictly later messages: after (or while
    /// asking for) a TAR or NMR, not the Available forms or FQR.
    fn strict(&self) -> bool {
        let kind = self.advancing.map(|(k, _)| k).or(self.last_grant);
        self.lookahead.0 == 0 && matches!(kind, Some(AdvanceKind::Tar | AdvanceKind::Nmr))
    }

    /// The promise made from the earliest time `e` this federate can be granted.
    fn promise_from(&self, e: Bound) -> Bound {
        if self.lookahead.0 > 0 {
            Bound { time: e.time.plus(self.lookahead), open: e.open }
        } else {
            Bound { time: e.time, open: e.open || self.strict() }
        }
    }

    fn pending_next_message(&self) -> bool {
        matches!(self.advancing, Some((AdvanceKind::Nmr | AdvanceKind::Nmra | AdvanceKind::Fqr, _)))
    }

    /// Whether GALT computations may lower this federate's earliest time: a constrained
    /// federate waiting in NMR/NMRA/FQR.
    fn relaxable(&self) -> bool {
        self.constrained && self.pending_next_message()
    }

    /// The earliest time this federate could be granted, before lookahead and before
    /// any relaxation: a TAR/TARA's request, a next-message request's first queued
    /// message (never below its own time), or its logical time when not advancing.
    fn earliest(&self) -> LogicalTime {
        match self.advancing {
            Some((AdvanceKind::Tar | AdvanceKind::Tara, r)) => r,
            Some((_, r)) => self.next_tso().map_or(r, |m| m.min(r)).max(self.logical),
            None => self.logical,
        }
    }
}

impl Federation {
    /// Whether a message with `time` from `h` goes timestamp order; checks the lookahead promise.
    pub fn timestamp_order(&self, h: FederateHandle, time: Option<LogicalTime>) -> Result<bool, RtiError> {
        let Some(t) = time else { return Ok(false) };
        if t.0 < 0 {
            return Err(RtiError::InvalidLogicalTime { time: t, reason: "negative".into() });
        }
        let Some(bound) = self.send_bound(h)? else { return Ok(false) };
        if !bound.admits(t) {
            let reason = if bound.open {
                format!("not after {} (zero lookahead after a TAR or NMR)", bound.time)
            } else {
                format!("before the promised bound {} (time + lookahead)", bound.time)
            };
            return Err(RtiError::InvalidLogicalTime { time: t, reason });
        }
        Ok(true)
    }

    /// The least timestamp `h` may send now (`None` when it is not regulating). A pending
    /// NMR/NMRA/FQR counts at the relaxed time GALT computations give it, since others
    /// may already have been granted on the strength of that promise.
    pub fn send_bound(&self, h: FederateHandle) -> Result<Option<Bound>, RtiError> {
        let t = &self.fed(h)?.time;
        if !t.regulating {
            return Ok(None);
        }
        if !t.relaxable() {
            // Nothing to relax: the promise follows from the federate's own state.
            return Ok(Some(t.promise_from(Bound::closed(t.earliest()))));
        }
        Ok(self.promises().get((h.0 as usize).saturating_sub(1)).copied().flatten())
    }

    /// The promise of every federate slot (None when not regulating), with pending
    /// NMR/NMRA/FQR of constrained federates relaxed to a fixed point.
    fn promises(&self) -> Vec<Option<Bound>> {
        // The earliest time each federate could be granted (before lookahead).
        let earliest_of = |f: &Option<Federate>| -> Option<Bound> {
            let t = &f.as_ref()?.time;
            if !t.regulating {
                return None;
            }
            Some(Bound::closed(t.earliest()))
        };
        let is_relaxable = |f: &Option<Federate>| f.as_ref().is_some_and(|f| f.time.relaxable());
        if !self.federates.iter().any(is_relaxable) {
            // Nothing to relax (lock step's usual case): one pass, one allocation.
            return self
                .federates
                .iter()
                .map(|f| Some(f.as_ref()?.time.promise_from(earliest_of(f)?)))
                .collect();
        }
        let earliest: Vec<Option<Bound>> = self.federates.iter().map(earliest_of).collect();
        let promise = |i: usize, e: Option<Bound>| -> Option<Bound> {
            let f = self.federates.get(i)?.as_ref()?;
            e.map(|e| f.time.promise_from(e))
        };
        let mut e = earliest;
        let mut p: Vec<Option<Bound>> = e.iter().enumerate().map(|(i, x)| promise(i, *x)).collect();
        let relaxable: Vec<bool> = self.federates.iter().map(is_relaxable).collect();
        // Lowering one federate's earliest time can lower the others' GALT: iterate to
        // the fixed point (each pass lowers at least one value, so n + 1 passes suffice).
        for _ in 0..=e.len() {
            let mut changed = false;
            for i in 0..e.len() {
                if !relaxable.get(i).copied().unwrap_or(false) {
                    continue;
                }
                let (Some(cur), Some(g)) = (e.get(i).copied().flatten(), galt_of(&p, i)) else { continue };
                // Never below the federate's own time: it cannot be granted earlier.
                let logical =
                    self.federates.get(i).and_then(Option::as_ref).map_or(g.time, |f| f.time.logical);
                let lowered = if g.time < logical { Bound::closed(logical) } else { g };
                if lowered < cur {
                    if let Some(slot) = e.get_mut(i) {
                        *slot = Some(lowered);
                    }
                    if let Some(slot) = p.get_mut(i) {
                        *slot = promise(i, Some(lowered));
                    }
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        p
    }

    /// The least and second-least promises, for every federate's GALT at once. Lock step's
    /// usual case (nothing to relax) reads each federate's promise in place, without the
    /// vector [`Self::promises`] builds: this runs on every time advance request.
    /// The same pass notes what is pending (see [`Galts::surely_no_grant`]).
    fn galts(&self) -> Galts {
        match Galts::of_states(self.federates.iter().map(|f| f.as_ref().map(|f| &f.time))) {
            Some(galts) => galts,
            // A constrained next-message request is pending: relax, and never short-cut.
            None => Galts { other_pending: true, ..Galts::of(&self.promises()) },
        }
    }

    pub fn galt(&self, h: FederateHandle) -> Option<LogicalTime> {
        self.galt_bound(h).map(|b| b.time)
    }

    fn galt_bound(&self, h: FederateHandle) -> Option<Bound> {
        galt_of(&self.promises(), (h.0 as usize).saturating_sub(1))
    }

    /// Grants every pending advance the current GALTs allow, and completes pending
    /// constrained enables.
    pub fn try_grants(&mut self, out: &mut Outbox) {
        for _ in 0..=self.federates.len() {
            let galts = self.galts();
            // Lock step's usual case: most requests wait for others still to ask; nobody
            // can be granted, so there is no need to look at each federate.
            if galts.surely_no_grant() && self.save.is_idle() {
                break;
            }
            let mut granted_any = false;
            for i in 0..self.federates.len() {
                let galt = galts.excluding(i);
                let Federation { federates, log, .. } = self;
                let Some(Some(f)) = federates.get_mut(i) else { continue };
                // Nothing pending: no grant, no enable, and no save gate to act on (a save
                // only acts on federates that are advancing).
                if f.time.advancing.is_none() && !f.time.constrained_pending {
                    continue;
                }
                if f.time.constrained_pending && galt.is_none_or(|g| g >= Bound::closed(f.time.logical)) {
                    f.time.constrained_pending = false;
                    f.time.constrained = true;
                    let cb = Callback::TimeConstrainedEnabled { time: f.time.logical };
                    deliver(log, out, f, cb);
                }
                let t = grant_time(&f.time, galt);
                // A save freezes instructed federates and stops a timed save's federates
                // at the save time (`save/machine.rs`).
                let reaches = |at: LogicalTime| galt.is_none_or(|g| g > Bound::closed(at));
                let gate = self.save.grant_gate(f.handle, t, f.time.advancing.is_some(), reaches);
                match (gate, t) {
                    (GrantGate::Grant, Some(t)) => {
                        grant(log, out, f, t);
                        granted_any = true;
                    }
                    (GrantGate::GrantThenInstruct, Some(t)) => {
                        grant(log, out, f, t);
                        let h = f.handle;
                        self.instruct_save(out, h);
                        granted_any = true;
                    }
                    (GrantGate::InstructAndHold, _) => {
                        let h = f.handle;
                        self.instruct_save(out, h);
                    }
                    _ => {}
                }
            }
            if !granted_any {
                break;
            }
        }
    }

    /// After a TSO message: only federates waiting in NMR/FQR can be affected.
    pub fn try_grants_after_message(&mut self, out: &mut Outbox) {
        let waiting = self.federates.iter().flatten().any(|f| {
            matches!(f.time.advancing, Some((AdvanceKind::Nmr | AdvanceKind::Nmra | AdvanceKind::Fqr, _)))
        });
        if waiting {
            self.try_grants(out);
        }
    }

    pub fn enable_regulation(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        lookahead: LogicalTimeInterval,
    ) -> Result<(), RtiError> {
        if lookahead.0 < 0 {
            return Err(RtiError::InvalidLookahead { lookahead });
        }
        // Never let a new regulator send into the past of a constrained federate.
        let latest_constrained = self
            .federates
            .iter()
            .flatten()
            .filter(|f| f.handle != h && f.time.constrained)
            .map(|f| f.time.logical)
            .max();
        let Federation { federates, log, .. } = self;
        let Some(Some(f)) = (h.0 as usize).checked_sub(1).and_then(|i| federates.get_mut(i)) else {
            return Err(RtiError::InvalidFederateHandle { federate: h });
        };
        let t = &mut f.time;
        if t.regulating {
            return Err(RtiError::TimeRegulationAlreadyEnabled);
        }
        if t.advancing.is_some() {
            return Err(RtiError::InTimeAdvancingState { service: "enable_time_regulation" });
        }
        if let Some(lc) = latest_constrained {
            let needed = LogicalTime(lc.0.saturating_sub(lookahead.0));
            t.logical = t.logical.max(needed);
        }
        t.regulating = true;
        t.lookahead = lookahead;
        let cb = Callback::TimeRegulationEnabled { time: t.logical };
        deliver(log, out, f, cb);
        self.try_grants(out);
        Ok(())
    }

    pub fn disable_regulation(&mut self, out: &mut Outbox, h: FederateHandle) -> Result<(), RtiError> {
        let t = &mut self.fed_mut(h)?.time;
        if !t.regulating {
            return Err(RtiError::TimeRegulationIsNotEnabled { service: "disable_time_regulation" });
        }
        t.regulating = false;
        self.try_grants(out);
        Ok(())
    }

    pub fn enable_constrained(&mut self, out: &mut Outbox, h: FederateHandle) -> Result<(), RtiError> {
        let t = &mut self.fed_mut(h)?.time;
        if t.constrained {
            return Err(RtiError::TimeConstrainedAlreadyEnabled);
        }
        if t.constrained_pending {
            return Err(RtiError::RequestForTimeConstrainedPending);
        }
        if t.advancing.is_some() {
            return Err(RtiError::InTimeAdvancingState { service: "enable_time_constrained" });
        }
        t.constrained_pending = true;
        self.try_grants(out);
        Ok(())
    }

    pub fn disable_constrained(&mut self, out: &mut Outbox, h: FederateHandle) -> Result<(), RtiError> {
        let Federation { federates, log, .. } = self;
        let Some(Some(f)) = (h.0 as usize).checked_sub(1).and_then(|i| federates.get_mut(i)) else {
            return Err(RtiError::InvalidFederateHandle { federate: h });
        };
        if !f.time.constrained {
            return Err(RtiError::TimeConstrainedIsNotEnabled);
        }
        f.time.constrained = false;
        // Whatever was held is released now, in the same deterministic order.
        flush_held(log, out, f, None);
        self.try_grants(out);
        Ok(())
    }

    pub fn advance(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        kind: AdvanceKind,
        time: LogicalTime,
        service: &'static str,
    ) -> Result<(), RtiError> {
        let t = &mut self.fed_mut(h)?.time;
        if time.0 < 0 {
            return Err(RtiError::InvalidLogicalTime { time, reason: "negative".into() });
        }
        if t.advancing.is_some() {
            return Err(RtiError::InTimeAdvancingState { service });
        }
        if t.constrained_pending {
            return Err(RtiError::RequestForTimeConstrainedPending);
        }
        if time < t.logical {
            return Err(RtiError::LogicalTimeAlreadyPassed { requested: time, current: t.logical });
        }
        t.advancing = Some((kind, time));
        self.try_grants(out);
        Ok(())
    }

    pub fn set_async_delivery(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        on: bool,
    ) -> Result<(), RtiError> {
        let Federation { federates, log, .. } = self;
        let Some(Some(f)) = (h.0 as usize).checked_sub(1).and_then(|i| federates.get_mut(i)) else {
            return Err(RtiError::InvalidFederateHandle { federate: h });
        };
        match (on, f.time.async_delivery) {
            (true, true) => return Err(RtiError::AsynchronousDeliveryAlreadyEnabled),
            (false, false) => return Err(RtiError::AsynchronousDeliveryAlreadyDisabled),
            _ => {}
        }
        f.time.async_delivery = on;
        if on {
            // What was held waits no longer, in the same deterministic order.
            let mut ro = std::mem::take(&mut f.time.held_ro);
            ro.sort_by_key(|m| (m.sender, m.seq));
            for m in ro {
                deliver(log, out, f, m.cb);
            }
        }
        Ok(())
    }

    pub fn modify_lookahead(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        l: LogicalTimeInterval,
    ) -> Result<(), RtiError> {
        let t = &mut self.fed_mut(h)?.time;
        if !t.regulating {
            return Err(RtiError::TimeRegulationIsNotEnabled { service: "modify_lookahead" });
        }
        if l.0 < 0 {
            return Err(RtiError::InvalidLookahead { lookahead: l });
        }
        if t.advancing.is_some() {
            return Err(RtiError::InTimeAdvancingState { service: "modify_lookahead" });
        }
        t.lookahead = l;
        self.try_grants(out);
        Ok(())
    }

    pub fn lits(&self, h: FederateHandle) -> Result<Option<LogicalTime>, RtiError> {
        let next = self.fed(h)?.time.next_tso();
        Ok(match (self.galt(h), next) {
            (Some(g), Some(n)) => Some(g.min(n)),
            (g, n) => g.or(n),
        })
    }
}

/// min over regulating j != `me` of their promise.
fn galt_of(p: &[Option<Bound>], me: usize) -> Option<Bound> {
    p.iter().enumerate().filter(|(j, _)| *j != me).filter_map(|(_, b)| *b).min()
}

/// Every federate's GALT from one pass over the promises: the least promise, and the
/// least of the others for the federate that holds it. (Asked once per federate, the
/// plain minimum costs n² per grant attempt, and lock step makes one attempt per TAR.)
#[derive(Default)]
struct Galts {
    least: Option<(usize, Bound)>,
    second: Option<Bound>,
    /// The least time requested by a pending TAR of a constrained federate (closed).
    tar_floor: Option<Bound>,
    /// Something else is pending: another kind of advance, the advance of a federate that
    /// is not constrained, or a constrained enable.
    other_pending: bool,
}

impl Galts {
    fn of(p: &[Option<Bound>]) -> Galts {
        let mut galts = Galts::default();
        for (i, b) in p.iter().enumerate() {
            if let Some(b) = *b {
                galts.add(i, b);
            }
        }
        galts
    }

    /// Takes federate `i`'s promise `b` into account.
    fn add(&mut self, i: usize, b: Bound) {
        match self.least {
            Some((_, l)) if b >= l => self.second = Some(self.second.map_or(b, |s| s.min(b))),
            _ => {
                self.second = self.least.map(|(_, l)| l).or(self.second);
                self.least = Some((i, b));
            }
        }
    }

    /// From each federate slot's time state, when nothing is to relax (each promise
    /// follows from its federate's own state); `None` at the first state to relax. One
    /// pass, since it runs on every time advance request.
    fn of_states<'a>(states: impl Iterator<Item = Option<&'a TimeState>>) -> Option<Galts> {
        let mut galts = Galts::default();
        for (i, t) in states.enumerate() {
            let Some(t) = t else { continue };
            if t.relaxable() {
                return None;
            }
            galts.pending(t);
            if t.regulating {
                galts.add(i, t.promise_from(Bound::closed(t.earliest())));
            }
        }
        Some(galts)
    }

    /// Takes what federate `t` has pending into account.
    fn pending(&mut self, t: &TimeState) {
        if t.constrained_pending {
            self.other_pending = true;
        }
        match t.advancing {
            None => {}
            Some((AdvanceKind::Tar, req)) if t.constrained => {
                let req = Bound::closed(req);
                self.tar_floor = Some(self.tar_floor.map_or(req, |f| f.min(req)));
            }
            Some(_) => self.other_pending = true,
        }
    }

    /// Whether no pending advance can be granted and no enable completed with these GALTs.
    /// Every GALT is the least promise or the second least, so none exceeds the second;
    /// when the second is no later than every pending TAR's time, no TAR may be granted
    /// (a TAR needs a GALT beyond its time).
    fn surely_no_grant(&self) -> bool {
        if self.other_pending {
            return false;
        }
        match self.tar_floor {
            None => true,
            Some(floor) => self.second.is_some_and(|s| s <= floor),
        }
    }

    fn excluding(&self, me: usize) -> Option<Bound> {
        match self.least {
            Some((i, _)) if i == me => self.second,
            Some((_, l)) => Some(l),
            None => None,
        }
    }
}

/// The time `t` would be granted at now, if its pending advance can be granted.
fn grant_time(t: &TimeState, galt: Option<Bound>) -> Option<LogicalTime> {
    let (kind, req) = t.advancing?;
    // A federate that is not constrained is never held back.
    let galt = if t.constrained { galt } else { None };
    let next = t.next_tso();
    // TAR and NMR promise every message up to and including the grant: nothing may come
    // at or before it. The Available forms only promise nothing before it.
    let beyond = |at: LogicalTime| galt.is_none_or(|g| g > Bound::closed(at));
    let up_to = |at: LogicalTime| galt.is_none_or(|g| g >= Bound::closed(at));
    match kind {
        AdvanceKind::Tar => beyond(req).then_some(req),
        AdvanceKind::Tara => up_to(req).then_some(req),
        AdvanceKind::Nmr | AdvanceKind::Nmra => {
            let target = next.map_or(req, |n| n.min(req));
            let ok = if kind == AdvanceKind::Nmr { beyond(target) } else { up_to(target) };
            ok.then_some(target)
        }
        AdvanceKind::Fqr => {
            let mut target = req;
            if let Some(g) = galt {
                target = target.min(g.time);
            }
            if let Some(n) = next {
                target = target.min(n);
            }
            Some(target.max(t.logical))
        }
    }
}

fn grant(log: &mut Option<String>, out: &mut Outbox, f: &mut Federate, at: LogicalTime) {
    let flush_all = matches!(f.time.advancing, Some((AdvanceKind::Fqr, _)));
    flush_held(log, out, f, if flush_all { None } else { Some(at) });
    f.time.last_grant = f.time.advancing.map(|(k, _)| k);
    f.time.advancing = None;
    f.time.logical = at;
    deliver(log, out, f, Callback::TimeAdvanceGrant { time: at });
}

/// Delivers held receive-order messages, then TSO messages up to `upto` (all when None).
fn flush_held(log: &mut Option<String>, out: &mut Outbox, f: &mut Federate, upto: Option<LogicalTime>) {
    let mut ro = std::mem::take(&mut f.time.held_ro);
    ro.sort_by_key(|m| (m.sender, m.seq));
    for m in ro {
        deliver(log, out, f, m.cb);
    }
    while let Some(Reverse(m)) = f.time.tso.peek() {
        if upto.is_some_and(|u| m.time > u) {
            break;
        }
        if let Some(Reverse(m)) = f.time.tso.pop() {
            deliver(log, out, f, m.cb);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn bound() -> impl Strategy<Value = Option<Bound>> {
        proptest::option::of(
            (0i64..6, any::<bool>()).prop_map(|(t, open)| Bound { time: LogicalTime(t), open }),
        )
    }

    /// A federate's time state, never relaxable (no next-message request while constrained).
    fn state() -> impl Strategy<Value = TimeState> {
        let kind = prop_oneof![Just(AdvanceKind::Tar), Just(AdvanceKind::Tara), Just(AdvanceKind::Fqr)];
        (
            (0i64..4, any::<bool>(), 0i64..3, any::<bool>()),
            (
                any::<bool>(),
                proptest::option::of((kind, 0i64..6)),
                proptest::option::of(Just(AdvanceKind::Tar)),
            ),
        )
            .prop_map(
                |((logical, regulating, lookahead, constrained), (pending_enable, advancing, last))| {
                    let advancing = advancing
                        .map(|(k, r)| (k, LogicalTime(logical + r)))
                        .filter(|(k, _)| !(constrained && *k == AdvanceKind::Fqr));
                    TimeState {
                        logical: LogicalTime(logical),
                        regulating,
                        lookahead: LogicalTimeInterval(lookahead),
                        constrained: constrained && !pending_enable,
                        constrained_pending: pending_enable && advancing.is_none(),
                        advancing,
                        last_grant: last,
                        ..TimeState::default()
                    }
                },
            )
    }

    proptest! {
        /// When the short cut says nobody can be granted, the full check grants nobody and
        /// completes no constrained enable.
        #[test]
        fn the_short_cut_skips_only_what_would_not_be_granted(
            states in proptest::collection::vec(proptest::option::of(state()), 0..9),
        ) {
            let Some(galts) = Galts::of_states(states.iter().map(Option::as_ref)) else {
                return Err(TestCaseError::fail("a generated state is relaxable"));
            };
            if galts.surely_no_grant() {
                for (i, t) in states.iter().enumerate() {
                    let Some(t) = t else { continue };
                    let galt = galts.excluding(i);
                    prop_assert_eq!(grant_time(t, galt), None, "federate {} {:?}", i, t);
                    let enables = t.constrained_pending && galt.is_none_or(|g| g >= Bound::closed(t.logical));
                    prop_assert!(!enables, "federate {} {:?}", i, t);
                }
            }
        }

        /// The one-pass GALTs agree with the minimum over the others, ties and gaps included.
        #[test]
        fn one_pass_galts_equal_the_minimum_of_the_others(p in proptest::collection::vec(bound(), 0..10)) {
            let galts = Galts::of(&p);
            for i in 0..p.len() {
                prop_assert_eq!(galts.excluding(i), galt_of(&p, i));
            }
        }
    }
}
