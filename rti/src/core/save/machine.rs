//! The save/restore state machine of one federation.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use super::super::federation::Federation;
use super::super::outbox::Outbox;
use super::super::request::Request;
use super::snapshot::{Snapshot, fom_names};
use super::{
    FederateRestoreStatus, RestoreFailureReason, RestoreStatus, SaveFailureReason, SaveRequest, SaveStatus,
};
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{FederateHandle, LogicalTime};

/// Save/restore state of one federation.
#[derive(Debug, Default)]
pub(crate) struct SaveState {
    phase: Phase,
    /// A save every federate completed: (label, snapshot), for the core to file.
    completed: Option<(String, Arc<Snapshot>)>,
}

#[derive(Debug, Default)]
enum Phase {
    #[default]
    Idle,
    Saving(Saving),
    Restoring(Restoring),
}

#[derive(Debug)]
struct Saving {
    label: String,
    time: Option<LogicalTime>,
    /// Every federate joined at the request; `None` until instructed.
    members: BTreeMap<FederateHandle, Option<SaveStatus>>,
    /// Taken once every member has begun saving (all are frozen from then on).
    snapshot: Option<Arc<Snapshot>>,
}

#[derive(Debug)]
struct Restoring {
    /// Handle in the restored federation -> (handle before, status).
    members: BTreeMap<FederateHandle, (FederateHandle, RestoreStatus)>,
}

/// Whether the core performs a service a federate asks for during a save or restore.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Admit {
    Perform,
    /// Answer as done without performing it.
    Discard,
}

/// What the grant algorithm may do with a federate's pending advance to `t`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum GrantGate {
    Grant,
    /// Grant it (it reaches the save time), then instruct it to save.
    GrantThenInstruct,
    /// It would pass the save time: instruct it now and hold the advance.
    InstructAndHold,
    /// Frozen by a save or restore.
    Hold,
}

/// Whether a timed save waits for this federate to reach the save time: a constrained
/// federate must not see messages past it, and a regulating one must not be frozen below
/// it (its promise would keep the constrained ones from ever reaching it).
fn time_managed(f: &super::super::federation::Federate) -> bool {
    f.time.constrained || f.time.regulating
}

/// Services a frozen federate may still call: the save and restore services (they check
/// their own state), resign (which fails the save) and the handle and name lookups.
pub(crate) fn allowed_while_frozen(req: &Request) -> bool {
    use Request as R;
    matches!(
        req,
        R::Save(_)
            | R::ResignFederationExecution { .. }
            | R::GetObjectClassHandle { .. }
            | R::GetObjectClassName { .. }
            | R::GetAttributeHandle { .. }
            | R::GetAttributeName { .. }
            | R::GetInteractionClassHandle { .. }
            | R::GetInteractionClassName { .. }
            | R::GetParameterHandle { .. }
            | R::GetParameterName { .. }
            | R::GetObjectInstanceHandle { .. }
            | R::GetObjectInstanceName { .. }
            | R::GetKnownObjectClassHandle { .. }
            | R::GetFederateHandle { .. }
            | R::GetFederateName { .. }
    )
}

impl SaveState {
    /// The save every federate completed since the last call.
    pub(crate) fn take_completed(&mut self) -> Option<(String, Arc<Snapshot>)> {
        self.completed.take()
    }

    /// Whether a join must wait: `SaveInProgress` / `RestoreInProgress`.
    pub(crate) fn check_join(&self) -> Result<(), RtiError> {
        let service = "join_federation_execution";
        match self.phase {
            Phase::Idle => Ok(()),
            Phase::Saving(_) => Err(RtiError::SaveInProgress { service }),
            Phase::Restoring(_) => Err(RtiError::RestoreInProgress { service }),
        }
    }

    /// Refuses what the standard forbids a federate during a save or restore. A federate
    /// is refused (`SaveInProgress`) from its `federate_save_begun` on: until then it may
    /// not have seen its `InitiateFederateSave`, and what it sent in the meantime is part
    /// of the state saved (its ambassador refuses calls itself once it has the callback).
    /// During a restore, updates, sends and deletes are discarded unperformed: they were
    /// sent (pipelined) before their federate knew, from the state being left; any other
    /// service is refused with `RestoreInProgress`.
    pub(crate) fn check_service(&self, h: FederateHandle, req: &Request) -> Result<Admit, RtiError> {
        // Outside a save or restore every service is performed: decided before looking at it.
        if self.is_idle() || allowed_while_frozen(req) {
            return Ok(Admit::Perform);
        }
        let service = req.service();
        match &self.phase {
            Phase::Saving(s)
                if s.members.get(&h).is_some_and(|st| {
                    matches!(
                        st,
                        Some(SaveStatus::FederateSaving | SaveStatus::FederateWaitingForFederationToSave)
                    )
                }) =>
            {
                Err(RtiError::SaveInProgress { service })
            }
            Phase::Restoring(_)
                if matches!(
                    req,
                    Request::UpdateAttributeValues { .. }
                        | Request::SendInteraction { .. }
                        | Request::DeleteObjectInstance { .. }
                ) =>
            {
                Ok(Admit::Discard)
            }
            Phase::Restoring(_) => Err(RtiError::RestoreInProgress { service }),
            _ => Ok(Admit::Perform),
        }
    }

    /// No save or restore is under way: [`Self::grant_gate`] lets every grant through
    /// and instructs nobody.
    pub(crate) fn is_idle(&self) -> bool {
        matches!(self.phase, Phase::Idle)
    }

    /// What may happen to `h`'s pending advance: `t` is the time it would be granted now
    /// (`None`: not yet), `reaches(s)` whether the grant algorithm lets it reach `s`.
    pub(crate) fn grant_gate(
        &self,
        h: FederateHandle,
        t: Option<LogicalTime>,
        advancing: bool,
        reaches: impl Fn(LogicalTime) -> bool,
    ) -> GrantGate {
        match &self.phase {
            Phase::Idle => GrantGate::Grant,
            Phase::Restoring(_) => GrantGate::Hold,
            Phase::Saving(s) => match (s.members.get(&h), s.time) {
                (Some(Some(_)), _) => GrantGate::Hold,
                (Some(None), Some(at)) => match t {
                    Some(t) if t < at => GrantGate::Grant,
                    Some(t) if t == at => GrantGate::GrantThenInstruct,
                    // Asking past the save time: stop it there once nothing can come
                    // before it, rather than wait for a grant the frozen others block.
                    Some(_) => GrantGate::InstructAndHold,
                    None if advancing && reaches(at) => GrantGate::InstructAndHold,
                    None => GrantGate::Hold,
                },
                _ => GrantGate::Grant,
            },
        }
    }
}

impl Federation {
    fn joined_handles(&self) -> Vec<FederateHandle> {
        self.federates.iter().flatten().map(|f| f.handle).collect()
    }

    fn tell_all(&mut self, out: &mut Outbox, cb: &Callback) {
        for h in self.joined_handles() {
            self.send_to(out, h, cb.clone());
        }
    }

    /// Performs one save or restore service for `h`; `stored` is the snapshot the core
    /// holds under the label of a restore request.
    pub(crate) fn save_service(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        req: SaveRequest,
        stored: Option<Arc<Snapshot>>,
    ) -> Result<(), RtiError> {
        use SaveRequest as S;
        let service = req.service();
        let saving = matches!(self.save.phase, Phase::Saving(_));
        let restoring = matches!(self.save.phase, Phase::Restoring(_));
        let busy = || {
            if saving {
                Err(RtiError::SaveInProgress { service })
            } else if restoring {
                Err(RtiError::RestoreInProgress { service })
            } else {
                Ok(())
            }
        };
        match req {
            S::RequestFederationSave { label, time } => {
                busy()?;
                self.request_save(out, h, label, time)
            }
            S::FederateSaveBegun => {
                if restoring {
                    return Err(RtiError::RestoreInProgress { service });
                }
                self.advance_save_status(h, SaveStatus::FederateInstructedToSave, SaveStatus::FederateSaving)
                    .ok_or(RtiError::SaveNotInitiated)?;
                self.snapshot_if_all_begun();
                Ok(())
            }
            S::FederateSaveComplete | S::FederateSaveNotComplete => {
                if restoring {
                    return Err(RtiError::RestoreInProgress { service });
                }
                let next = SaveStatus::FederateWaitingForFederationToSave;
                self.advance_save_status(h, SaveStatus::FederateSaving, next)
                    .ok_or(RtiError::FederateHasNotBegunSave)?;
                if matches!(req, S::FederateSaveNotComplete) {
                    self.fail_save(out, SaveFailureReason::FederateReportedFailureDuringSave);
                } else {
                    self.finish_save_if_done(out);
                }
                Ok(())
            }
            S::AbortFederationSave => {
                if restoring {
                    return Err(RtiError::RestoreInProgress { service });
                }
                if !saving {
                    return Err(RtiError::SaveNotInProgress);
                }
                self.fail_save(out, SaveFailureReason::SaveAborted);
                Ok(())
            }
            S::QueryFederationSaveStatus => {
                if restoring {
                    return Err(RtiError::RestoreInProgress { service });
                }
                let statuses = self
                    .joined_handles()
                    .into_iter()
                    .map(|f| {
                        let st = match &self.save.phase {
                            Phase::Saving(s) => s.members.get(&f).copied().flatten(),
                            _ => None,
                        };
                        (f, st.unwrap_or(SaveStatus::NoSaveInProgress))
                    })
                    .collect();
                self.send_to(out, h, Callback::FederationSaveStatusResponse { statuses });
                Ok(())
            }
            S::RequestFederationRestore { label } => {
                busy()?;
                self.request_restore(out, h, label, stored);
                Ok(())
            }
            S::FederateRestoreComplete | S::FederateRestoreNotComplete => {
                if saving {
                    return Err(RtiError::SaveInProgress { service });
                }
                let Phase::Restoring(r) = &mut self.save.phase else {
                    return Err(RtiError::RestoreNotRequested);
                };
                let Some(entry) = r.members.get_mut(&h).filter(|e| e.1 == RestoreStatus::FederateRestoring)
                else {
                    return Err(RtiError::RestoreNotRequested);
                };
                entry.1 = RestoreStatus::FederateWaitingForFederationToRestore;
                if matches!(req, S::FederateRestoreNotComplete) {
                    self.end_restore(out, Some(RestoreFailureReason::FederateReportedFailureDuringRestore));
                } else if r
                    .members
                    .values()
                    .all(|e| e.1 == RestoreStatus::FederateWaitingForFederationToRestore)
                {
                    self.end_restore(out, None);
                }
                Ok(())
            }
            S::AbortFederationRestore => {
                if saving {
                    return Err(RtiError::SaveInProgress { service });
                }
                if !restoring {
                    return Err(RtiError::RestoreNotInProgress);
                }
                self.end_restore(out, Some(RestoreFailureReason::RestoreAborted));
                Ok(())
            }
            S::QueryFederationRestoreStatus => {
                if saving {
                    return Err(RtiError::SaveInProgress { service });
                }
                let statuses = match &self.save.phase {
                    Phase::Restoring(r) => r
                        .members
                        .iter()
                        .map(|(post, (pre, status))| FederateRestoreStatus {
                            pre_restore: *pre,
                            post_restore: *post,
                            status: *status,
                        })
                        .collect(),
                    _ => self
                        .joined_handles()
                        .into_iter()
                        .map(|f| FederateRestoreStatus {
                            pre_restore: f,
                            post_restore: f,
                            status: RestoreStatus::NoRestoreInProgress,
                        })
                        .collect(),
                };
                self.send_to(out, h, Callback::FederationRestoreStatusResponse { statuses });
                Ok(())
            }
        }
    }

    /// Moves `h` from `from` to `to` in the current save; `None` when it is not at `from`.
    fn advance_save_status(&mut self, h: FederateHandle, from: SaveStatus, to: SaveStatus) -> Option<()> {
        let Phase::Saving(s) = &mut self.save.phase else { return None };
        let st = s.members.get_mut(&h)?.as_mut().filter(|st| **st == from)?;
        *st = to;
        Some(())
    }

    fn request_save(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        label: String,
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        if let Some(t) = time {
            if t.0 < 0 {
                return Err(RtiError::InvalidLogicalTime { time: t, reason: "negative".into() });
            }
            let current = self.fed(h)?.time.logical;
            if t < current {
                return Err(RtiError::LogicalTimeAlreadyPassed { requested: t, current });
            }
            // A time-managed federate already past the save time can never save at it.
            if self.federates.iter().flatten().any(|f| time_managed(f) && f.time.logical > t) {
                self.tell_all(
                    out,
                    &Callback::FederationNotSaved { reason: SaveFailureReason::SaveTimeCannotBeHonored },
                );
                return Ok(());
            }
        }
        let members = self.joined_handles().into_iter().map(|f| (f, None)).collect();
        self.save.phase = Phase::Saving(Saving { label, time, members, snapshot: None });
        let now: Vec<FederateHandle> = self
            .federates
            .iter()
            .flatten()
            .filter(|f| time.is_none_or(|t| !time_managed(f) || f.time.logical == t))
            .map(|f| f.handle)
            .collect();
        for f in now {
            self.instruct_save(out, f);
        }
        Ok(())
    }

    /// Sends `InitiateFederateSave` to `h`, which is frozen from now on.
    pub(crate) fn instruct_save(&mut self, out: &mut Outbox, h: FederateHandle) {
        let Phase::Saving(s) = &mut self.save.phase else { return };
        let Some(st) = s.members.get_mut(&h).filter(|st| st.is_none()) else { return };
        *st = Some(SaveStatus::FederateInstructedToSave);
        let cb = Callback::InitiateFederateSave { label: s.label.clone(), time: s.time };
        self.send_to(out, h, cb);
    }

    /// Takes the RTI's snapshot once every member has begun saving: from then on none of
    /// them can change anything until the outcome.
    fn snapshot_if_all_begun(&mut self) {
        let ready = match &self.save.phase {
            Phase::Saving(s) => {
                s.snapshot.is_none()
                    && s.members.values().all(|st| {
                        matches!(
                            st,
                            Some(SaveStatus::FederateSaving | SaveStatus::FederateWaitingForFederationToSave)
                        )
                    })
            }
            _ => false,
        };
        if ready {
            let snap = Arc::new(Snapshot::take(self));
            if let Phase::Saving(s) = &mut self.save.phase {
                s.snapshot = Some(snap);
            }
        }
    }

    /// Once every member has completed, the save is over: the core files the snapshot,
    /// then calls [`Federation::conclude_save`].
    fn finish_save_if_done(&mut self, out: &mut Outbox) {
        let Phase::Saving(s) = &self.save.phase else { return };
        let done = s.members.values().all(|st| *st == Some(SaveStatus::FederateWaitingForFederationToSave));
        if !done {
            return;
        }
        let Phase::Saving(s) = std::mem::take(&mut self.save.phase) else { return };
        match s.snapshot {
            Some(snap) => self.save.completed = Some((s.label, snap)),
            // Unreachable: every member answered, so every member was instructed.
            None => self.conclude_save(out, false),
        }
    }

    /// Tells every federate the outcome of a completed save (`filed`: the RTI kept its
    /// snapshot) and lets time advance again.
    pub(crate) fn conclude_save(&mut self, out: &mut Outbox, filed: bool) {
        let cb = if filed {
            Callback::FederationSaved
        } else {
            Callback::FederationNotSaved { reason: SaveFailureReason::RtiUnableToSave }
        };
        self.tell_all(out, &cb);
        self.try_grants(out);
    }

    fn fail_save(&mut self, out: &mut Outbox, reason: SaveFailureReason) {
        self.save.phase = Phase::Idle;
        self.tell_all(out, &Callback::FederationNotSaved { reason });
        self.try_grants(out);
    }

    /// A federate resigned or died: a save or restore it takes part in fails.
    pub(crate) fn save_member_left(&mut self, out: &mut Outbox, h: FederateHandle) {
        match &self.save.phase {
            Phase::Saving(s) if s.members.contains_key(&h) => {
                self.fail_save(out, SaveFailureReason::FederateResignedDuringSave);
            }
            Phase::Restoring(r) if r.members.contains_key(&h) => {
                self.end_restore(out, Some(RestoreFailureReason::FederateResignedDuringRestore));
            }
            _ => {}
        }
    }

    fn request_restore(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        label: String,
        stored: Option<Arc<Snapshot>>,
    ) {
        let Some(snap) = stored else {
            self.send_to(out, h, Callback::RequestFederationRestoreFailed { label });
            return;
        };
        self.send_to(out, h, Callback::RequestFederationRestoreSucceeded { label: label.clone() });
        self.tell_all(out, &Callback::FederationRestoreBegun);
        let joined: BTreeSet<&str> = self.federates.iter().flatten().map(|f| f.name.as_str()).collect();
        let saved: BTreeSet<&str> = snap.names().into_iter().collect();
        if joined != saved || snap.fom != fom_names(self) {
            self.tell_all(
                out,
                &Callback::FederationNotRestored { reason: RestoreFailureReason::RtiUnableToRestore },
            );
            return;
        }
        let before: BTreeMap<String, FederateHandle> =
            self.federates.iter().flatten().map(|f| (f.name.clone(), f.handle)).collect();
        snap.apply(self);
        let mut members = BTreeMap::new();
        let restored: Vec<(FederateHandle, String)> =
            self.federates.iter().flatten().map(|f| (f.handle, f.name.clone())).collect();
        for (post, name) in restored {
            let pre = before.get(&name).copied().unwrap_or(post);
            members.insert(post, (pre, RestoreStatus::FederateRestoring));
            let cb = Callback::InitiateFederateRestore {
                label: label.clone(),
                federate_name: name,
                federate: post,
            };
            self.send_to(out, post, cb);
        }
        self.save.phase = Phase::Restoring(Restoring { members });
    }

    fn end_restore(&mut self, out: &mut Outbox, failure: Option<RestoreFailureReason>) {
        self.save.phase = Phase::Idle;
        match failure {
            None => self.tell_all(out, &Callback::FederationRestored),
            Some(reason) => self.tell_all(out, &Callback::FederationNotRestored { reason }),
        }
        self.try_grants(out);
    }
}
