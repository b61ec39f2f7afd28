//! Time management: regulation, constrained delivery and the grant algorithm.
//!
//! GALT for federate F is the least timestamp any *other* regulating federate may still
//! send: min over regulating j != F of (E_j + L_j), where E_j is j's logical time when idle,
//! the requested time of a pending TAR/TARA, and for a pending NMR/NMRA/FQR the earliest
//! time it could be granted (min of its request, its first queued TSO message and its own
//! GALT, found by relaxation). Leaving F out and counting pending requests is what lets
//! federates whose lookahead is smaller than their step advance (see the crate docs).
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
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{FederateHandle, LogicalTime, LogicalTimeInterval, OrderType};

/// A message waiting for a grant, ordered by (time, sender, seq).
#[derive(Debug)]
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
        if !t.constrained {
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
#[derive(Debug, Default)]
pub(crate) struct TimeState {
    pub logical: LogicalTime,
    pub regulating: bool,
    pub lookahead: LogicalTimeInterval,
    pub constrained: bool,
    pub constrained_pending: bool,
    pub advancing: Option<(AdvanceKind, LogicalTime)>,
    pub tso: BinaryHeap<Reverse<Message>>,
    pub held_ro: Vec<Message>,
}

impl TimeState {
    fn next_tso(&self) -> Option<LogicalTime> {
        self.tso.peek().map(|m| m.0.time)
    }

    /// The time a regulating federate's messages must not precede, before lookahead.
    fn promise_base(&self) -> LogicalTime {
        match self.advancing {
            Some((AdvanceKind::Tar | AdvanceKind::Tara, t)) => t,
            _ => self.logical,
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
        let bound = self.send_bound(h)?;
        let Some(bound) = bound else { return Ok(false) };
        if t < bound {
            return Err(RtiError::InvalidLogicalTime {
                time: t,
                reason: format!("before logical time + lookahead = {bound}"),
            });
        }
        Ok(true)
    }

    /// The least timestamp `h` may send now (`None` when it is not regulating): its
    /// logical time, or the time of a pending TAR/TARA, plus lookahead. A pending
    /// NMR/NMRA/FQR counts at the relaxed time GALT computations give it (the earliest
    /// time it could still be granted), since others may already have been granted on
    /// the strength of that promise.
    pub fn send_bound(&self, h: FederateHandle) -> Result<Option<LogicalTime>, RtiError> {
        let ts = &self.fed(h)?.time;
        if !ts.regulating {
            return Ok(None);
        }
        let mut base = ts.promise_base();
        if matches!(ts.advancing, Some((AdvanceKind::Nmr | AdvanceKind::Nmra | AdvanceKind::Fqr, _))) {
            let relaxed = self.earliest().get((h.0 as usize).saturating_sub(1)).copied().flatten();
            if let Some(e) = relaxed {
                base = base.max(e);
            }
        }
        Ok(Some(base.plus(ts.lookahead)))
    }

    /// E_j for every federate slot (None when not regulating), relaxed to a fixed point.
    fn earliest(&self) -> Vec<Option<LogicalTime>> {
        let base: Vec<Option<LogicalTime>> = self
            .federates
            .iter()
            .map(|f| {
                let t = &f.as_ref()?.time;
                if !t.regulating {
                    return None;
                }
                Some(match t.advancing {
                    Some((AdvanceKind::Tar | AdvanceKind::Tara, r)) => r,
                    Some((_, r)) => t.next_tso().map_or(r, |m| m.min(r)),
                    None => t.logical,
                })
            })
            .collect();
        let relaxable: Vec<bool> = self
            .federates
            .iter()
            .map(|f| {
                f.as_ref().is_some_and(|f| {
                    f.time.constrained
                        && matches!(
                            f.time.advancing,
                            Some((AdvanceKind::Nmr | AdvanceKind::Nmra | AdvanceKind::Fqr, _))
                        )
                })
            })
            .collect();
        let mut e = base;
        if !relaxable.contains(&true) {
            return e;
        }
        for _ in 0..=e.len() {
            let mut changed = false;
            for i in 0..e.len() {
                if !relaxable.get(i).copied().unwrap_or(false) {
                    continue;
                }
                if let (Some(cur), Some(g)) = (e.get(i).copied().flatten(), self.galt_from(&e, i)) {
                    if g < cur {
                        if let Some(slot) = e.get_mut(i) {
                            *slot = Some(g);
                        }
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        e
    }

    /// min over regulating j != `me` of E_j + L_j.
    fn galt_from(&self, e: &[Option<LogicalTime>], me: usize) -> Option<LogicalTime> {
        let mut galt: Option<LogicalTime> = None;
        for (j, (f, ej)) in self.federates.iter().zip(e).enumerate() {
            if j == me {
                continue;
            }
            if let (Some(f), Some(ej)) = (f, ej) {
                let v = ej.plus(f.time.lookahead);
                galt = Some(galt.map_or(v, |g| g.min(v)));
            }
        }
        galt
    }

    pub fn galt(&self, h: FederateHandle) -> Option<LogicalTime> {
        let e = self.earliest();
        self.galt_from(&e, (h.0 as usize).saturating_sub(1))
    }

    /// Grants every pending advance the current GALTs allow, and completes pending
    /// constrained enables.
    pub fn try_grants(&mut self, out: &mut Outbox) {
        for _ in 0..=self.federates.len() {
            let e = self.earliest();
            let mut granted_any = false;
            for i in 0..self.federates.len() {
                let galt = self.galt_from(&e, i);
                let Federation { federates, log, .. } = self;
                let Some(Some(f)) = federates.get_mut(i) else { continue };
                if f.time.constrained_pending && galt.is_none_or(|g| g >= f.time.logical) {
                    f.time.constrained_pending = false;
                    f.time.constrained = true;
                    let cb = Callback::TimeConstrainedEnabled { time: f.time.logical };
                    deliver(log, out, f, cb);
                }
                if let Some(t) = grant_time(&f.time, galt) {
                    grant(log, out, f, t);
                    granted_any = true;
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

/// The time `t` would be granted at now, if its pending advance can be granted.
fn grant_time(t: &TimeState, galt: Option<LogicalTime>) -> Option<LogicalTime> {
    let (kind, req) = t.advancing?;
    // A federate that is not constrained is never held back.
    let galt = if t.constrained { galt } else { None };
    let next = t.next_tso();
    match kind {
        AdvanceKind::Tar => galt.is_none_or(|g| g > req).then_some(req),
        AdvanceKind::Tara => galt.is_none_or(|g| g >= req).then_some(req),
        AdvanceKind::Nmr | AdvanceKind::Nmra => {
            let target = next.map_or(req, |n| n.min(req));
            let ok = match kind {
                AdvanceKind::Nmr => galt.is_none_or(|g| g > target),
                _ => galt.is_none_or(|g| g >= target),
            };
            ok.then_some(target)
        }
        AdvanceKind::Fqr => {
            let mut target = req;
            if let Some(g) = galt {
                target = target.min(g);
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
