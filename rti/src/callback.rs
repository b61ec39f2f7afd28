//! What the RTI tells a federate: the 1516e FederateAmbassador callbacks as one enum.

use prost::bytes::Bytes;

use crate::types::{
    AttributeHandle, AttributeValues, FederateHandle, InteractionClassHandle, LogicalTime, ObjectClassHandle,
    ObjectInstanceHandle, OrderType, ParameterValues,
};

/// One callback, delivered by `evoke_callbacks` / `next_callback`.
#[derive(Debug, Clone, PartialEq)]
pub enum Callback {
    /// `synchronizationPointRegistrationSucceeded`.
    SynchronizationPointRegistrationSucceeded { label: String },
    /// `synchronizationPointRegistrationFailed` (the label is already registered).
    SynchronizationPointRegistrationFailed { label: String, reason: String },
    /// `announceSynchronizationPoint`.
    AnnounceSynchronizationPoint { label: String, tag: Bytes },
    /// `federationSynchronized`: every federate of the point has achieved it.
    FederationSynchronized { label: String, failed: Vec<FederateHandle> },
    /// `objectInstanceNameReservationSucceeded`.
    ObjectInstanceNameReservationSucceeded { name: String },
    /// `objectInstanceNameReservationFailed`.
    ObjectInstanceNameReservationFailed { name: String },
    /// `discoverObjectInstance`: `class` is the subscribed class the object is known as.
    DiscoverObjectInstance {
        object: ObjectInstanceHandle,
        class: ObjectClassHandle,
        name: String,
        producer: FederateHandle,
    },
    /// `reflectAttributeValues`, values filtered to the subscribed attributes.
    ReflectAttributeValues {
        object: ObjectInstanceHandle,
        values: AttributeValues,
        tag: Bytes,
        order: OrderType,
        time: Option<LogicalTime>,
        producer: FederateHandle,
    },
    /// `receiveInteraction`; `class` is the subscribed class it is received as.
    ReceiveInteraction {
        class: InteractionClassHandle,
        parameters: ParameterValues,
        tag: Bytes,
        order: OrderType,
        time: Option<LogicalTime>,
        producer: FederateHandle,
    },
    /// `removeObjectInstance` (deleted by its owner, or by the RTI when the owner resigned).
    RemoveObjectInstance {
        object: ObjectInstanceHandle,
        tag: Bytes,
        order: OrderType,
        time: Option<LogicalTime>,
        producer: FederateHandle,
    },
    /// `provideAttributeValueUpdate`: someone asked the owner for fresh values.
    ProvideAttributeValueUpdate { object: ObjectInstanceHandle, attributes: Vec<AttributeHandle>, tag: Bytes },
    /// `timeRegulationEnabled`.
    TimeRegulationEnabled { time: LogicalTime },
    /// `timeConstrainedEnabled`.
    TimeConstrainedEnabled { time: LogicalTime },
    /// `timeAdvanceGrant`.
    TimeAdvanceGrant { time: LogicalTime },
}

impl Callback {
    /// The 1516e callback name (e.g. `"reflectAttributeValues"`), for logs.
    pub fn hla_name(&self) -> &'static str {
        match self {
            Callback::SynchronizationPointRegistrationSucceeded { .. } => {
                "synchronizationPointRegistrationSucceeded"
            }
            Callback::SynchronizationPointRegistrationFailed { .. } => {
                "synchronizationPointRegistrationFailed"
            }
            Callback::AnnounceSynchronizationPoint { .. } => "announceSynchronizationPoint",
            Callback::FederationSynchronized { .. } => "federationSynchronized",
            Callback::ObjectInstanceNameReservationSucceeded { .. } => {
                "objectInstanceNameReservationSucceeded"
            }
            Callback::ObjectInstanceNameReservationFailed { .. } => "objectInstanceNameReservationFailed",
            Callback::DiscoverObjectInstance { .. } => "discoverObjectInstance",
            Callback::ReflectAttributeValues { .. } => "reflectAttributeValues",
            Callback::ReceiveInteraction { .. } => "receiveInteraction",
            Callback::RemoveObjectInstance { .. } => "removeObjectInstance",
            Callback::ProvideAttributeValueUpdate { .. } => "provideAttributeValueUpdate",
            Callback::TimeRegulationEnabled { .. } => "timeRegulationEnabled",
            Callback::TimeConstrainedEnabled { .. } => "timeConstrainedEnabled",
            Callback::TimeAdvanceGrant { .. } => "timeAdvanceGrant",
        }
    }
}
