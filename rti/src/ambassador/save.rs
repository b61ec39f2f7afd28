//! Federation save and restore services of the ambassador (1516-2010 4.16-4.32). Their
//! outcome arrives as callbacks: `InitiateFederateSave`, `FederationSaved`,
//! `FederationNotSaved`, `FederationSaveStatusResponse`, `RequestFederationRestoreSucceeded`
//! / `Failed`, `FederationRestoreBegun`, `InitiateFederateRestore`, `FederationRestored`,
//! `FederationNotRestored`, `FederationRestoreStatusResponse`.

use super::{Frozen, RtiAmbassador};
use crate::core::{Request, SaveRequest, allowed_while_frozen};
use crate::error::RtiError;
use crate::types::LogicalTime;

impl RtiAmbassador {
    /// Once this federate has its `InitiateFederateSave` (or `FederationRestoreBegun`),
    /// services other than the save/restore ones, resign and the lookups fail here with
    /// `SaveInProgress` (`RestoreInProgress`) until the outcome: the same error on the same
    /// call over every transport, never a pipelined update refused later by the RTI.
    pub(super) fn refuse_while_frozen(&self, req: &Request) -> Result<(), RtiError> {
        // Unfrozen (every call outside a save or restore), nothing is refused: decided
        // before looking at the request.
        if self.frozen.is_none() || allowed_while_frozen(req) {
            return Ok(());
        }
        let service = req.service();
        match self.frozen {
            Some(Frozen::Saving) => Err(RtiError::SaveInProgress { service }),
            Some(Frozen::Restoring) => Err(RtiError::RestoreInProgress { service }),
            None => Ok(()),
        }
    }

    fn save_call(&mut self, s: SaveRequest) -> Result<(), RtiError> {
        self.call(Request::Save(s)).map(|_| ())
    }

    /// Asks every joined federate to save now (`InitiateFederateSave` without a time).
    pub fn request_federation_save(&mut self, label: &str) -> Result<(), RtiError> {
        self.save_call(SaveRequest::RequestFederationSave { label: label.to_string(), time: None })
    }

    /// Asks for a save at `time`: a time-constrained federate is instructed when it is
    /// granted `time` (after that grant), or, asking to advance past it, before that
    /// advance is granted; the others at once.
    pub fn request_federation_save_at(&mut self, label: &str, time: LogicalTime) -> Result<(), RtiError> {
        self.save_call(SaveRequest::RequestFederationSave { label: label.to_string(), time: Some(time) })
    }

    /// This federate starts saving its own state (after `InitiateFederateSave`).
    pub fn federate_save_begun(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::FederateSaveBegun)
    }

    /// This federate saved its state.
    pub fn federate_save_complete(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::FederateSaveComplete)
    }

    /// This federate could not save its state: the federation is told `FederationNotSaved`.
    pub fn federate_save_not_complete(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::FederateSaveNotComplete)
    }

    pub fn abort_federation_save(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::AbortFederationSave)
    }

    /// Answered by a `FederationSaveStatusResponse` callback.
    pub fn query_federation_save_status(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::QueryFederationSaveStatus)
    }

    /// Asks to restore the save `label`: answered by `RequestFederationRestoreSucceeded`
    /// or `RequestFederationRestoreFailed`.
    pub fn request_federation_restore(&mut self, label: &str) -> Result<(), RtiError> {
        self.save_call(SaveRequest::RequestFederationRestore { label: label.to_string() })
    }

    /// This federate restored its state (after `InitiateFederateRestore`).
    pub fn federate_restore_complete(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::FederateRestoreComplete)
    }

    /// This federate could not restore its state: the federation is told `FederationNotRestored`.
    pub fn federate_restore_not_complete(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::FederateRestoreNotComplete)
    }

    pub fn abort_federation_restore(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::AbortFederationRestore)
    }

    /// Answered by a `FederationRestoreStatusResponse` callback.
    pub fn query_federation_restore_status(&mut self) -> Result<(), RtiError> {
        self.save_call(SaveRequest::QueryFederationRestoreStatus)
    }
}
