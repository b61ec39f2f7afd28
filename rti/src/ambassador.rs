//! The federate's handle on the RTI: 1516e RTIambassador services in snake_case.
//!
//! One type for both transports: [`RtiAmbassador::connect`] takes an [`Endpoint`], and the
//! rest of the federate code does not change between the in-process RTI and TCP.

use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};

use cb3a_fom::ObjectModel;
use prost::bytes::Bytes;

use crate::callback::Callback;
use crate::client::TcpLink;
use crate::core::{AdvanceKind, FomSource, Reply, Request};
use crate::endpoint::Endpoint;
use crate::error::RtiError;
use crate::fedpro::FedproLink;
use crate::inproc::InProcLink;
use crate::pacing::Pacer;
use crate::pipeline::PipelineGuard;
use crate::types::{
    AttributeHandle, AttributeValues, FederateHandle, FederationExecutionInformation, FederationOptions,
    FomModule, InteractionClassHandle, LogicalTime, LogicalTimeInterval, ObjectClassHandle,
    ObjectInstanceHandle, ParameterHandle, ParameterValues, ResignAction, TimeQueryReturn,
};

mod ddm;
mod extras;
mod save;
mod support;
mod transport;

#[derive(Debug)]
enum Link {
    InProc(InProcLink),
    Tcp(Box<TcpLink>),
    Fedpro(Box<FedproLink>),
    Closed,
}

/// A connection to an RTI, and (after join) a federate of one federation execution.
#[derive(Debug)]
pub struct RtiAmbassador {
    link: Link,
    queue: VecDeque<Callback>,
    federate: Option<FederateHandle>,
    pacer: Option<Pacer>,
    /// Decides which TCP updates/sends may go pipelined (see `pipeline.rs`).
    guard: PipelineGuard,
    /// A save or restore this federate has been told of and that has not ended: most
    /// services are refused here, before they reach the RTI (`ambassador/save.rs`).
    frozen: Option<Frozen>,
    /// `disableCallbacks` is in force: nothing is handed out (or taken from the link).
    callbacks_disabled: bool,
}

/// Why the ambassador refuses services for now.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Frozen {
    Saving,
    Restoring,
}

/// What a synchronous update or send proves once it succeeds.
enum Proof {
    Update(ObjectInstanceHandle, Vec<AttributeHandle>),
    Send(InteractionClassHandle, Vec<ParameterHandle>),
    Nothing,
}

fn unexpected(service: &'static str, r: Reply) -> RtiError {
    RtiError::RTIinternalError(format!("unexpected reply to {service}: {r:?}"))
}

macro_rules! expect_reply {
    ($self:ident, $req:expr, $pat:pat => $val:expr) => {{
        let req = $req;
        let service = req.service();
        match $self.call(req)? {
            $pat => Ok($val),
            other => Err(unexpected(service, other)),
        }
    }};
}

impl RtiAmbassador {
    /// Connects to the RTI at `endpoint` (HLA Connect).
    pub fn connect(endpoint: &Endpoint) -> Result<RtiAmbassador, RtiError> {
        let link = match endpoint {
            Endpoint::InProcess(rti) => Link::InProc(rti.connect()?),
            Endpoint::Tcp(addr) => Link::Tcp(Box::new(TcpLink::connect(addr, false)?)),
            Endpoint::Tls(addr) => Link::Tcp(Box::new(TcpLink::connect(addr, true)?)),
            Endpoint::Fedpro(addr) => Link::Fedpro(Box::new(FedproLink::connect(addr, false)?)),
            Endpoint::Fedpros(addr) => Link::Fedpro(Box::new(FedproLink::connect(addr, true)?)),
        };
        Ok(RtiAmbassador {
            link,
            queue: VecDeque::new(),
            federate: None,
            pacer: None,
            guard: PipelineGuard::default(),
            frozen: None,
            callbacks_disabled: false,
        })
    }

    /// Connects to an endpoint given as text (`inproc`, `tcp://127.0.0.1:PORT`).
    pub fn connect_str(endpoint: &str) -> Result<RtiAmbassador, RtiError> {
        RtiAmbassador::connect(&endpoint.parse()?)
    }

    /// This federate's handle once joined.
    pub fn federate_handle(&self) -> Option<FederateHandle> {
        self.federate
    }

    fn call(&mut self, req: Request) -> Result<Reply, RtiError> {
        self.refuse_while_frozen(&req)?;
        let membership = matches!(
            req,
            Request::JoinFederationExecution { .. } | Request::ResignFederationExecution { .. }
        );
        let effect = PipelineGuard::effect_of(&req);
        let r = match &mut self.link {
            Link::InProc(l) => l.call(req),
            Link::Tcp(l) => l.call(req),
            Link::Fedpro(l) => l.call(req),
            Link::Closed => Err(RtiError::NotConnected { service: req.service() }),
        };
        self.guard.after_call(effect, r.is_ok());
        if membership && r.is_ok() {
            self.frozen = None;
        }
        if let Err(RtiError::FederateNotExecutionMember { .. }) = &r {
            // A manager resigned this federate (MOM HLAresignFederationExecution).
            self.federate = None;
        }
        r
    }

    /// An update or send: in process it runs at once. Over TCP it is pipelined (no round
    /// trip) only when the guard knows the RTI accepts it; otherwise it waits for the
    /// answer, so an error is always reported by the call that caused it.
    fn cast(&mut self, req: Request, safe: bool) -> Result<(), RtiError> {
        self.refuse_while_frozen(&req)?;
        match &mut self.link {
            Link::InProc(l) => l.call(req).map(|_| ()),
            Link::Tcp(l) if safe => l.cast(req),
            Link::Fedpro(l) if safe => l.cast(req),
            Link::Tcp(_) | Link::Fedpro(_) => {
                let proof = match &req {
                    Request::UpdateAttributeValues { object, values, .. } => {
                        Proof::Update(*object, values.iter().map(|(a, _)| *a).collect())
                    }
                    Request::SendInteraction { class, parameters, .. } => {
                        Proof::Send(*class, parameters.iter().map(|(p, _)| *p).collect())
                    }
                    _ => Proof::Nothing,
                };
                match &mut self.link {
                    Link::Tcp(l) => l.call(req)?,
                    Link::Fedpro(l) => l.call(req)?,
                    _ => return Err(RtiError::NotConnected { service: req.service() }),
                };
                match proof {
                    Proof::Update(o, attrs) => self.guard.accepted_update(o, &attrs),
                    Proof::Send(c, params) => self.guard.accepted_send(c, &params),
                    Proof::Nothing => {}
                }
                Ok(())
            }
            Link::Closed => Err(RtiError::NotConnected { service: req.service() }),
        }
    }

    fn done(&mut self, req: Request) -> Result<(), RtiError> {
        self.call(req).map(|_| ())
    }

    /// HLA Disconnect: refused while joined.
    pub fn disconnect(&mut self) -> Result<(), RtiError> {
        if self.federate.is_some() {
            return Err(RtiError::FederateIsExecutionMember);
        }
        match std::mem::replace(&mut self.link, Link::Closed) {
            Link::InProc(mut l) => l.disconnect(),
            Link::Tcp(mut l) => l.disconnect(),
            Link::Fedpro(mut l) => l.disconnect(),
            Link::Closed => return Err(RtiError::NotConnected { service: "disconnect" }),
        }
        Ok(())
    }

    /// Pushes buffered outgoing messages to the RTI now (TCP batches; in-process no-op).
    pub fn flush(&mut self) -> Result<(), RtiError> {
        match &mut self.link {
            Link::Tcp(l) => l.flush(),
            Link::Fedpro(l) => l.flush(),
            _ => Ok(()),
        }
    }

    // ---- federation management ----

    /// Creates a federation execution from FOM modules given as (name, XML text).
    pub fn create_federation_execution(&mut self, name: &str, modules: &[FomModule]) -> Result<(), RtiError> {
        self.create_federation_execution_with(name, modules, FederationOptions::default())
    }

    /// As [`Self::create_federation_execution`], with options (e.g. the delivery log).
    pub fn create_federation_execution_with(
        &mut self,
        name: &str,
        modules: &[FomModule],
        options: FederationOptions,
    ) -> Result<(), RtiError> {
        let fom = FomSource::Modules(modules.to_vec());
        self.done(Request::CreateFederationExecution { name: name.into(), fom, options })
    }

    /// Creates a federation from an already merged model (in-process RTI only).
    pub fn create_federation_execution_with_model(
        &mut self,
        name: &str,
        model: Arc<ObjectModel>,
        options: FederationOptions,
    ) -> Result<(), RtiError> {
        if matches!(self.link, Link::Tcp(_) | Link::Fedpro(_)) {
            return Err(RtiError::RTIinternalError(
                "a prebuilt ObjectModel cannot cross TCP; pass FOM modules as text".into(),
            ));
        }
        let fom = FomSource::Model(model);
        self.done(Request::CreateFederationExecution { name: name.into(), fom, options })
    }

    pub fn destroy_federation_execution(&mut self, name: &str) -> Result<(), RtiError> {
        self.done(Request::DestroyFederationExecution { name: name.into() })
    }

    /// The federation executions of this RTI (HLA reports these in a callback; here directly).
    pub fn list_federation_executions(&mut self) -> Result<Vec<FederationExecutionInformation>, RtiError> {
        expect_reply!(self, Request::ListFederationExecutions, Reply::Federations(v) => v)
    }

    pub fn join_federation_execution(
        &mut self,
        federate_name: &str,
        federate_type: &str,
        federation: &str,
    ) -> Result<FederateHandle, RtiError> {
        self.join_federation_execution_with_modules(federate_name, federate_type, federation, &[])
    }

    /// Joins and merges `additional_fom_modules` into the federation's FOM (1516-2010
    /// 4.9): what they add is usable by every member from now on; a module that
    /// contradicts the FOM is refused with `InconsistentFDD`, one that does not parse with
    /// `ErrorReadingFDD`, and the join does not happen.
    pub fn join_federation_execution_with_modules(
        &mut self,
        federate_name: &str,
        federate_type: &str,
        federation: &str,
        additional_fom_modules: &[FomModule],
    ) -> Result<FederateHandle, RtiError> {
        let req = Request::JoinFederationExecution {
            federate_name: federate_name.into(),
            federate_type: federate_type.into(),
            federation: federation.into(),
            additional_fom_modules: additional_fom_modules.to_vec(),
        };
        let h = expect_reply!(self, req, Reply::Joined(h) => h)?;
        self.federate = Some(h);
        Ok(h)
    }

    pub fn resign_federation_execution(&mut self, action: ResignAction) -> Result<(), RtiError> {
        self.done(Request::ResignFederationExecution { action })?;
        self.federate = None;
        Ok(())
    }

    /// What the RTI does if this federate's connection drops (default `DeleteObjects`).
    pub fn set_automatic_resign_directive(&mut self, action: ResignAction) -> Result<(), RtiError> {
        self.done(Request::SetAutomaticResignDirective { action })
    }

    /// The text delivery log of a federation created with `delivery_log: true`.
    pub fn delivery_log(&mut self, federation: &str) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetDeliveryLog { federation: federation.into() }, Reply::Log(l) => l)
    }

    // ---- synchronization points ----

    /// Registers a point for the whole federation (`federates: None`) or a set.
    pub fn register_federation_synchronization_point(
        &mut self,
        label: &str,
        tag: &[u8],
        federates: Option<&[FederateHandle]>,
    ) -> Result<(), RtiError> {
        let req = Request::RegisterFederationSynchronizationPoint {
            label: label.into(),
            tag: Bytes::copy_from_slice(tag),
            federates: federates.map(<[FederateHandle]>::to_vec),
        };
        self.done(req)
    }

    pub fn synchronization_point_achieved(
        &mut self,
        label: &str,
        successfully: bool,
    ) -> Result<(), RtiError> {
        self.done(Request::SynchronizationPointAchieved { label: label.into(), successfully })
    }

    // ---- declaration management ----

    pub fn publish_object_class_attributes(
        &mut self,
        class: ObjectClassHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::PublishObjectClassAttributes { class, attributes: attributes.to_vec() })
    }

    /// Unpublishes the given attributes (all of the class when `attributes` is empty).
    pub fn unpublish_object_class_attributes(
        &mut self,
        class: ObjectClassHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::UnpublishObjectClassAttributes { class, attributes: attributes.to_vec() })
    }

    pub fn publish_interaction_class(&mut self, class: InteractionClassHandle) -> Result<(), RtiError> {
        self.done(Request::PublishInteractionClass { class })
    }

    pub fn unpublish_interaction_class(&mut self, class: InteractionClassHandle) -> Result<(), RtiError> {
        self.done(Request::UnpublishInteractionClass { class })
    }

    pub fn subscribe_object_class_attributes(
        &mut self,
        class: ObjectClassHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::SubscribeObjectClassAttributes { class, attributes: attributes.to_vec() })
    }

    /// Unsubscribes the given attributes (all of the class when `attributes` is empty).
    pub fn unsubscribe_object_class_attributes(
        &mut self,
        class: ObjectClassHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::UnsubscribeObjectClassAttributes { class, attributes: attributes.to_vec() })
    }

    pub fn subscribe_interaction_class(&mut self, class: InteractionClassHandle) -> Result<(), RtiError> {
        self.done(Request::SubscribeInteractionClass { class })
    }

    pub fn unsubscribe_interaction_class(&mut self, class: InteractionClassHandle) -> Result<(), RtiError> {
        self.done(Request::UnsubscribeInteractionClass { class })
    }

    // ---- object management ----

    /// Asks for a name; the answer arrives as a reservation succeeded/failed callback.
    pub fn reserve_object_instance_name(&mut self, name: &str) -> Result<(), RtiError> {
        self.done(Request::ReserveObjectInstanceName { name: name.into() })
    }

    pub fn register_object_instance(
        &mut self,
        class: ObjectClassHandle,
    ) -> Result<ObjectInstanceHandle, RtiError> {
        expect_reply!(self, Request::RegisterObjectInstance { class, name: None }, Reply::Object(o) => o)
    }

    /// Registers with a name reserved earlier by this federate.
    pub fn register_object_instance_with_name(
        &mut self,
        class: ObjectClassHandle,
        name: &str,
    ) -> Result<ObjectInstanceHandle, RtiError> {
        let req = Request::RegisterObjectInstance { class, name: Some(name.into()) };
        expect_reply!(self, req, Reply::Object(o) => o)
    }

    /// Updates attribute values (bytes already HLA-encoded). Errors are reported by this
    /// call on both transports; over TCP an update the RTI is known to accept (the same
    /// attributes of the same object went through before, nothing revoked them since,
    /// and the timestamp keeps the lookahead promise) is pipelined without a round trip.
    pub fn update_attribute_values(
        &mut self,
        object: ObjectInstanceHandle,
        values: AttributeValues,
        tag: &[u8],
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let tag = if tag.is_empty() { Bytes::new() } else { Bytes::copy_from_slice(tag) };
        self.update_attribute_values_tagged(object, values, tag, time)
    }

    /// As [`Self::update_attribute_values`], the tag given as [`Bytes`]: a tag made by
    /// `Bytes::from_static` reaches every receiver without a copy or a reference count.
    pub fn update_attribute_values_tagged(
        &mut self,
        object: ObjectInstanceHandle,
        values: AttributeValues,
        tag: Bytes,
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let safe = self.guard.update_is_safe(object, &values, time);
        self.cast(Request::UpdateAttributeValues { object, values, tag, time }, safe)
    }

    /// Sends an interaction; errors and pipelining as for updates.
    pub fn send_interaction(
        &mut self,
        class: InteractionClassHandle,
        parameters: ParameterValues,
        tag: &[u8],
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let tag = if tag.is_empty() { Bytes::new() } else { Bytes::copy_from_slice(tag) };
        self.send_interaction_tagged(class, parameters, tag, time)
    }

    /// As [`Self::send_interaction`], the tag given as [`Bytes`] (see
    /// [`Self::update_attribute_values_tagged`]).
    pub fn send_interaction_tagged(
        &mut self,
        class: InteractionClassHandle,
        parameters: ParameterValues,
        tag: Bytes,
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let safe = self.guard.send_is_safe(class, &parameters, time);
        self.cast(Request::SendInteraction { class, parameters, tag, time }, safe)
    }

    pub fn delete_object_instance(
        &mut self,
        object: ObjectInstanceHandle,
        tag: &[u8],
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        self.done(Request::DeleteObjectInstance { object, tag: Bytes::copy_from_slice(tag), time })
    }

    pub fn request_attribute_value_update(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
        tag: &[u8],
    ) -> Result<(), RtiError> {
        let req = Request::RequestObjectAttributeValueUpdate {
            object,
            attributes: attributes.to_vec(),
            tag: Bytes::copy_from_slice(tag),
        };
        self.done(req)
    }

    /// Asks the owners of every instance of `class` (and subclasses) for fresh values.
    pub fn request_class_attribute_value_update(
        &mut self,
        class: ObjectClassHandle,
        attributes: &[AttributeHandle],
        tag: &[u8],
    ) -> Result<(), RtiError> {
        let req = Request::RequestClassAttributeValueUpdate {
            class,
            attributes: attributes.to_vec(),
            tag: Bytes::copy_from_slice(tag),
        };
        self.done(req)
    }

    // ---- ownership management ----

    /// Gives the attributes up at once: a federate acquiring them gets them, else they
    /// become unowned.
    pub fn unconditional_attribute_ownership_divestiture(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::UnconditionalAttributeOwnershipDivestiture {
            object,
            attributes: attributes.to_vec(),
        })
    }

    /// Asks for the attributes (they must be published at the object's class): unowned
    /// ones arrive at once by `AttributeOwnershipAcquisitionNotification`; the owners of
    /// the others get `RequestAttributeOwnershipRelease`, and the acquisition stays pending.
    pub fn attribute_ownership_acquisition(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
        tag: &[u8],
    ) -> Result<(), RtiError> {
        let req = Request::AttributeOwnershipAcquisition {
            object,
            attributes: attributes.to_vec(),
            tag: Bytes::copy_from_slice(tag),
        };
        self.done(req)
    }

    /// Takes the unowned attributes; owned ones come back as `AttributeOwnershipUnavailable`.
    pub fn attribute_ownership_acquisition_if_available(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::AttributeOwnershipAcquisitionIfAvailable {
            object,
            attributes: attributes.to_vec(),
        })
    }

    /// Hands over those of `attributes` another federate is acquiring; returns them.
    pub fn attribute_ownership_divestiture_if_wanted(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<Vec<AttributeHandle>, RtiError> {
        let req = Request::AttributeOwnershipDivestitureIfWanted { object, attributes: attributes.to_vec() };
        expect_reply!(self, req, Reply::Attributes(a) => a)
    }

    /// Offers the attributes: federates publishing them get `RequestAttributeOwnershipAssumption`;
    /// once one acquires, this federate gets `RequestDivestitureConfirmation` and keeps
    /// ownership (and the right to update) until it calls [`Self::confirm_divestiture`].
    pub fn negotiated_attribute_ownership_divestiture(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
        tag: &[u8],
    ) -> Result<(), RtiError> {
        let req = Request::NegotiatedAttributeOwnershipDivestiture {
            object,
            attributes: attributes.to_vec(),
            tag: Bytes::copy_from_slice(tag),
        };
        self.done(req)
    }

    /// Completes a negotiated divestiture: the attributes go to their acquirers.
    pub fn confirm_divestiture(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
        tag: &[u8],
    ) -> Result<(), RtiError> {
        let req = Request::ConfirmDivestiture {
            object,
            attributes: attributes.to_vec(),
            tag: Bytes::copy_from_slice(tag),
        };
        self.done(req)
    }

    pub fn cancel_negotiated_attribute_ownership_divestiture(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::CancelNegotiatedAttributeOwnershipDivestiture {
            object,
            attributes: attributes.to_vec(),
        })
    }

    /// Withdraws a pending acquisition; confirmed by a callback.
    pub fn cancel_attribute_ownership_acquisition(
        &mut self,
        object: ObjectInstanceHandle,
        attributes: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        self.done(Request::CancelAttributeOwnershipAcquisition { object, attributes: attributes.to_vec() })
    }

    /// The owner arrives as an `InformAttributeOwnership` callback.
    pub fn query_attribute_ownership(
        &mut self,
        object: ObjectInstanceHandle,
        attribute: AttributeHandle,
    ) -> Result<(), RtiError> {
        self.done(Request::QueryAttributeOwnership { object, attribute })
    }

    pub fn is_attribute_owned_by_federate(
        &mut self,
        object: ObjectInstanceHandle,
        attribute: AttributeHandle,
    ) -> Result<bool, RtiError> {
        expect_reply!(self, Request::IsAttributeOwnedByFederate { object, attribute }, Reply::Owned(b) => b)
    }

    /// Gives back a name reserved by this federate and not used for a registration.
    pub fn release_object_instance_name(&mut self, name: &str) -> Result<(), RtiError> {
        self.done(Request::ReleaseObjectInstanceName { name: name.into() })
    }

    // ---- support services ----

    /// The handle of the joined federate called `name`.
    pub fn get_federate_handle(&mut self, name: &str) -> Result<FederateHandle, RtiError> {
        expect_reply!(self, Request::GetFederateHandle { name: name.into() }, Reply::Federate(f) => f)
    }

    pub fn get_federate_name(&mut self, federate: FederateHandle) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetFederateName { federate }, Reply::Name(n) => n)
    }

    pub fn get_automatic_resign_directive(&mut self) -> Result<ResignAction, RtiError> {
        expect_reply!(self, Request::GetAutomaticResignDirective, Reply::ResignDirective(a) => a)
    }

    /// Receive-order messages arrive as soon as they are sent even while time constrained
    /// (instead of with the next grant).
    pub fn enable_asynchronous_delivery(&mut self) -> Result<(), RtiError> {
        self.done(Request::EnableAsynchronousDelivery)
    }

    pub fn disable_asynchronous_delivery(&mut self) -> Result<(), RtiError> {
        self.done(Request::DisableAsynchronousDelivery)
    }

    /// Object class by qualified name, with or without `HLAobjectRoot.`.
    pub fn get_object_class_handle(&mut self, name: &str) -> Result<ObjectClassHandle, RtiError> {
        expect_reply!(self, Request::GetObjectClassHandle { name: name.into() }, Reply::ObjectClass(c) => c)
    }

    pub fn get_object_class_name(&mut self, class: ObjectClassHandle) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetObjectClassName { class }, Reply::Name(n) => n)
    }

    pub fn get_attribute_handle(
        &mut self,
        class: ObjectClassHandle,
        name: &str,
    ) -> Result<AttributeHandle, RtiError> {
        expect_reply!(self, Request::GetAttributeHandle { class, name: name.into() }, Reply::Attribute(a) => a)
    }

    pub fn get_attribute_name(
        &mut self,
        class: ObjectClassHandle,
        attribute: AttributeHandle,
    ) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetAttributeName { class, attribute }, Reply::Name(n) => n)
    }

    /// Interaction class by qualified name, with or without `HLAinteractionRoot.`.
    pub fn get_interaction_class_handle(&mut self, name: &str) -> Result<InteractionClassHandle, RtiError> {
        let req = Request::GetInteractionClassHandle { name: name.into() };
        expect_reply!(self, req, Reply::InteractionClass(c) => c)
    }

    pub fn get_interaction_class_name(&mut self, class: InteractionClassHandle) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetInteractionClassName { class }, Reply::Name(n) => n)
    }

    pub fn get_parameter_handle(
        &mut self,
        class: InteractionClassHandle,
        name: &str,
    ) -> Result<ParameterHandle, RtiError> {
        expect_reply!(self, Request::GetParameterHandle { class, name: name.into() }, Reply::Parameter(p) => p)
    }

    pub fn get_parameter_name(
        &mut self,
        class: InteractionClassHandle,
        parameter: ParameterHandle,
    ) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetParameterName { class, parameter }, Reply::Name(n) => n)
    }

    pub fn get_object_instance_handle(&mut self, name: &str) -> Result<ObjectInstanceHandle, RtiError> {
        expect_reply!(self, Request::GetObjectInstanceHandle { name: name.into() }, Reply::Object(o) => o)
    }

    pub fn get_object_instance_name(&mut self, object: ObjectInstanceHandle) -> Result<String, RtiError> {
        expect_reply!(self, Request::GetObjectInstanceName { object }, Reply::Name(n) => n)
    }

    pub fn get_known_object_class_handle(
        &mut self,
        object: ObjectInstanceHandle,
    ) -> Result<ObjectClassHandle, RtiError> {
        expect_reply!(self, Request::GetKnownObjectClassHandle { object }, Reply::ObjectClass(c) => c)
    }

    // ---- time management ----

    /// Becomes time regulating; `TimeRegulationEnabled` arrives as a callback.
    pub fn enable_time_regulation(&mut self, lookahead: LogicalTimeInterval) -> Result<(), RtiError> {
        self.done(Request::EnableTimeRegulation { lookahead })
    }

    pub fn disable_time_regulation(&mut self) -> Result<(), RtiError> {
        self.done(Request::DisableTimeRegulation)
    }

    /// Becomes time constrained; `TimeConstrainedEnabled` arrives as a callback.
    pub fn enable_time_constrained(&mut self) -> Result<(), RtiError> {
        self.done(Request::EnableTimeConstrained)
    }

    pub fn disable_time_constrained(&mut self) -> Result<(), RtiError> {
        self.done(Request::DisableTimeConstrained)
    }

    fn advance(&mut self, kind: AdvanceKind, time: LogicalTime) -> Result<(), RtiError> {
        if let Some(p) = &self.pacer {
            p.wait_for(time);
        }
        self.done(Request::TimeAdvance { kind, time })
    }

    /// Paces this federate's time advances against the wall clock for live runs:
    /// `Some(1.0)` = real time, `Some(10.0)` = ten times faster, `None` (the default) = as
    /// fast as possible. The clock starts now, at the current logical time.
    pub fn set_pacing(&mut self, factor: Option<f64>) -> Result<(), RtiError> {
        let origin = if self.federate.is_some() { self.query_logical_time()? } else { LogicalTime::ZERO };
        self.pacer = factor.and_then(|f| Pacer::new(f, origin));
        Ok(())
    }

    /// Returns at once; `TimeAdvanceGrant` arrives as a callback.
    pub fn time_advance_request(&mut self, time: LogicalTime) -> Result<(), RtiError> {
        self.advance(AdvanceKind::Tar, time)
    }

    pub fn time_advance_request_available(&mut self, time: LogicalTime) -> Result<(), RtiError> {
        self.advance(AdvanceKind::Tara, time)
    }

    pub fn next_message_request(&mut self, time: LogicalTime) -> Result<(), RtiError> {
        self.advance(AdvanceKind::Nmr, time)
    }

    pub fn next_message_request_available(&mut self, time: LogicalTime) -> Result<(), RtiError> {
        self.advance(AdvanceKind::Nmra, time)
    }

    pub fn flush_queue_request(&mut self, time: LogicalTime) -> Result<(), RtiError> {
        self.advance(AdvanceKind::Fqr, time)
    }

    /// GALT: `None` when no other regulating federate holds this one back.
    pub fn query_galt(&mut self) -> Result<TimeQueryReturn, RtiError> {
        expect_reply!(self, Request::QueryGalt, Reply::OptionalTime(t) => t)
    }

    /// LITS: min(GALT, first queued TSO message).
    pub fn query_lits(&mut self) -> Result<TimeQueryReturn, RtiError> {
        expect_reply!(self, Request::QueryLits, Reply::OptionalTime(t) => t)
    }

    pub fn query_logical_time(&mut self) -> Result<LogicalTime, RtiError> {
        expect_reply!(self, Request::QueryLogicalTime, Reply::Time(t) => t)
    }

    pub fn query_lookahead(&mut self) -> Result<LogicalTimeInterval, RtiError> {
        expect_reply!(self, Request::QueryLookahead, Reply::Lookahead(l) => l)
    }

    pub fn modify_lookahead(&mut self, lookahead: LogicalTimeInterval) -> Result<(), RtiError> {
        self.done(Request::ModifyLookahead { lookahead })
    }

    // ---- callbacks ----

    /// HLA enableCallbacks (1516-2010 10.43): callbacks are handed out again, first the
    /// ones that waited, in the order they came. `SaveInProgress` / `RestoreInProgress`
    /// once this federate has been told of a save or restore.
    pub fn enable_callbacks(&mut self) -> Result<(), RtiError> {
        self.callback_switch(true)
    }

    /// HLA disableCallbacks (10.44): until [`Self::enable_callbacks`], `evoke_callbacks`,
    /// `wait_for` and `next_callback` hand out nothing; they wait their time as for an
    /// empty queue. The callbacks wait at the RTI's side of the link, as for a federate
    /// that does not evoke (so the link's limits hold), and none is lost.
    pub fn disable_callbacks(&mut self) -> Result<(), RtiError> {
        self.callback_switch(false)
    }

    // The switch lives here, where callbacks are handed out, not in the core: the RTI
    // sends them whatever the federate does with them (the Federate Protocol has no
    // message for it either; the standard's client libraries hold them the same way).
    fn callback_switch(&mut self, enabled: bool) -> Result<(), RtiError> {
        let service = if enabled { "enable_callbacks" } else { "disable_callbacks" };
        match (&self.link, self.frozen) {
            (Link::Closed, _) => Err(RtiError::NotConnected { service }),
            (_, Some(Frozen::Saving)) => Err(RtiError::SaveInProgress { service }),
            (_, Some(Frozen::Restoring)) => Err(RtiError::RestoreInProgress { service }),
            _ => {
                self.callbacks_disabled = !enabled;
                Ok(())
            }
        }
    }

    /// While callbacks are disabled: waits out `max_wait` (a sleep, not a poll loop).
    fn wait_disabled(&self, max_wait: Duration) -> Result<(), RtiError> {
        if let Link::Closed = self.link {
            return Err(RtiError::NotConnected { service: "evoke_callbacks" });
        }
        std::thread::sleep(max_wait);
        Ok(())
    }

    fn fetch(&mut self, max_wait: Duration) -> Result<(), RtiError> {
        let seen = self.queue.len();
        let r = match &mut self.link {
            Link::InProc(l) => l.fetch(&mut self.queue, max_wait),
            Link::Tcp(l) => l.fetch(&mut self.queue, max_wait),
            Link::Fedpro(l) => l.fetch(&mut self.queue, max_wait),
            Link::Closed => Err(RtiError::NotConnected { service: "evoke_callbacks" }),
        };
        for cb in self.queue.iter().skip(seen) {
            self.guard.on_callback(cb);
            match cb {
                // The restored federation may know this federate under another handle.
                Callback::InitiateFederateRestore { federate, .. } => self.federate = Some(*federate),
                Callback::InitiateFederateSave { .. } => self.frozen = Some(Frozen::Saving),
                Callback::FederationRestoreBegun => self.frozen = Some(Frozen::Restoring),
                Callback::FederationSaved
                | Callback::FederationNotSaved { .. }
                | Callback::FederationRestored
                | Callback::FederationNotRestored { .. } => self.frozen = None,
                _ => {}
            }
        }
        r
    }

    /// The next callback, without waiting (`None` when nothing is queued).
    pub fn next_callback(&mut self) -> Result<Option<Callback>, RtiError> {
        if self.callbacks_disabled {
            return self.wait_disabled(Duration::ZERO).map(|()| None);
        }
        if self.queue.is_empty() {
            self.fetch(Duration::ZERO)?;
        }
        Ok(self.queue.pop_front())
    }

    /// Delivers queued callbacks to `handler`, waiting up to `max_wait` for the first one
    /// (zero = poll). Returns how many were delivered. This is the wrapper's `tick`.
    pub fn evoke_callbacks(
        &mut self,
        max_wait: Duration,
        mut handler: impl FnMut(Callback),
    ) -> Result<usize, RtiError> {
        if self.callbacks_disabled {
            return self.wait_disabled(max_wait).map(|()| 0);
        }
        self.fetch(max_wait)?;
        let n = self.queue.len();
        while let Some(cb) = self.queue.pop_front() {
            handler(cb);
        }
        Ok(n)
    }

    /// Waits up to `max_wait` for a callback matching `pred`; every callback seen is
    /// passed to `other` (matching included is returned, not passed).
    pub fn wait_for(
        &mut self,
        max_wait: Duration,
        mut pred: impl FnMut(&Callback) -> bool,
        mut other: impl FnMut(Callback),
    ) -> Result<Option<Callback>, RtiError> {
        if self.callbacks_disabled {
            return self.wait_disabled(max_wait).map(|()| None);
        }
        let deadline = Instant::now() + max_wait;
        loop {
            while let Some(cb) = self.queue.pop_front() {
                if pred(&cb) {
                    return Ok(Some(cb));
                }
                other(cb);
            }
            let now = Instant::now();
            if now >= deadline {
                return Ok(None);
            }
            self.fetch(deadline - now)?;
        }
    }
}

impl Drop for RtiAmbassador {
    fn drop(&mut self) {
        // A dropped ambassador is a dropped connection: the RTI resigns it by its directive.
        match std::mem::replace(&mut self.link, Link::Closed) {
            Link::InProc(mut l) => l.disconnect(),
            Link::Tcp(mut l) => l.disconnect(),
            Link::Fedpro(mut l) => l.disconnect(),
            Link::Closed => {}
        }
    }
}
