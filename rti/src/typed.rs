//! Typed use through generated FOM structs (`cb3a_fom::typed` traits): a binding maps the
//! class's attribute (or parameter) indices to RTI handles once, by name; after that
//! updates and reflections move `(handle, bytes)` pairs without name lookups.

use std::collections::BTreeMap;
use std::marker::PhantomData;

use cb3a_fom::typed::{HlaAttributeUpdate, HlaInteractionClass, HlaObjectClass};
use prost::bytes::Bytes;

use crate::ambassador::RtiAmbassador;
use crate::error::RtiError;
use crate::types::{
    AttributeHandle, AttributeValues, InteractionClassHandle, LogicalTime, ObjectClassHandle,
    ObjectInstanceHandle, ParameterHandle, ParameterValues,
};

/// Handles of one object class `T` in one federation.
#[derive(Debug, Clone)]
pub struct ObjectClassBinding<T: HlaObjectClass> {
    pub class: ObjectClassHandle,
    /// `attributes[i]` is the handle of `T::ATTRIBUTE_NAMES[i]`.
    pub attributes: Vec<AttributeHandle>,
    index: BTreeMap<AttributeHandle, usize>,
    _class: PhantomData<fn() -> T>,
}

/// Handles of one interaction class `I` in one federation.
#[derive(Debug, Clone)]
pub struct InteractionClassBinding<I: HlaInteractionClass> {
    pub class: InteractionClassHandle,
    /// `parameters[i]` is the handle of `I::PARAMETER_NAMES[i]`.
    pub parameters: Vec<ParameterHandle>,
    index: BTreeMap<ParameterHandle, usize>,
    _class: PhantomData<fn() -> I>,
}

fn decode_error(class: &str, e: impl std::fmt::Display) -> RtiError {
    RtiError::CouldNotDecode { class: class.to_string(), message: e.to_string() }
}

impl<T: HlaObjectClass> ObjectClassBinding<T> {
    /// Decodes reflected values into `T::Update`; attributes `T` does not declare (a
    /// subclass's) are skipped.
    pub fn decode(&self, values: &AttributeValues) -> Result<T::Update, RtiError> {
        let pairs: Vec<(usize, &[u8])> =
            values.iter().filter_map(|(a, v)| self.index.get(a).map(|&i| (i, &v[..]))).collect();
        T::Update::decode_attributes(&pairs).map_err(|e| decode_error(T::CLASS_NAME, e))
    }

    fn encode(&self, update: &T::Update) -> Result<AttributeValues, RtiError> {
        let mut pairs = Vec::new();
        update.encode_attributes(&mut pairs);
        pairs
            .into_iter()
            .map(|(i, v)| {
                let h = self.attributes.get(i).copied().ok_or_else(|| {
                    decode_error(T::CLASS_NAME, format!("generated code produced attribute index {i}"))
                })?;
                Ok((h, Bytes::from(v)))
            })
            .collect()
    }
}

impl<I: HlaInteractionClass> InteractionClassBinding<I> {
    /// Decodes received parameters into `I`; parameters `I` does not declare are skipped.
    pub fn decode(&self, parameters: &ParameterValues) -> Result<I, RtiError> {
        let pairs: Vec<(usize, &[u8])> =
            parameters.iter().filter_map(|(p, v)| self.index.get(p).map(|&i| (i, &v[..]))).collect();
        I::decode_parameters(&pairs).map_err(|e| decode_error(I::CLASS_NAME, e))
    }
}

impl RtiAmbassador {
    /// Looks up `T`'s class and attribute handles by their FOM names.
    pub fn bind_object_class<T: HlaObjectClass>(&mut self) -> Result<ObjectClassBinding<T>, RtiError> {
        let class = self.get_object_class_handle(T::CLASS_NAME)?;
        let attributes = T::ATTRIBUTE_NAMES
            .iter()
            .map(|n| self.get_attribute_handle(class, n))
            .collect::<Result<Vec<_>, _>>()?;
        let index = attributes.iter().enumerate().map(|(i, h)| (*h, i)).collect();
        Ok(ObjectClassBinding { class, attributes, index, _class: PhantomData })
    }

    /// Looks up `I`'s class and parameter handles by their FOM names.
    pub fn bind_interaction_class<I: HlaInteractionClass>(
        &mut self,
    ) -> Result<InteractionClassBinding<I>, RtiError> {
        let class = self.get_interaction_class_handle(I::CLASS_NAME)?;
        let parameters = I::PARAMETER_NAMES
            .iter()
            .map(|n| self.get_parameter_handle(class, n))
            .collect::<Result<Vec<_>, _>>()?;
        let index = parameters.iter().enumerate().map(|(i, h)| (*h, i)).collect();
        Ok(InteractionClassBinding { class, parameters, index, _class: PhantomData })
    }

    /// Publishes every attribute of `T`.
    pub fn publish_object_class<T: HlaObjectClass>(
        &mut self,
        b: &ObjectClassBinding<T>,
    ) -> Result<(), RtiError> {
        self.publish_object_class_attributes(b.class, &b.attributes)
    }

    /// Subscribes to every attribute of `T`.
    pub fn subscribe_object_class<T: HlaObjectClass>(
        &mut self,
        b: &ObjectClassBinding<T>,
    ) -> Result<(), RtiError> {
        self.subscribe_object_class_attributes(b.class, &b.attributes)
    }

    /// Registers an instance of `T`.
    pub fn register<T: HlaObjectClass>(
        &mut self,
        b: &ObjectClassBinding<T>,
    ) -> Result<ObjectInstanceHandle, RtiError> {
        self.register_object_instance(b.class)
    }

    /// Sends the attributes present in `update`.
    pub fn update<T: HlaObjectClass>(
        &mut self,
        b: &ObjectClassBinding<T>,
        object: ObjectInstanceHandle,
        update: &T::Update,
        tag: &[u8],
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let values = b.encode(update)?;
        self.update_attribute_values(object, values, tag, time)
    }

    /// Sends an interaction of class `I`.
    pub fn send<I: HlaInteractionClass>(
        &mut self,
        b: &InteractionClassBinding<I>,
        interaction: &I,
        tag: &[u8],
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let mut pairs = Vec::new();
        interaction.encode_parameters(&mut pairs);
        let params = pairs
            .into_iter()
            .map(|(i, v)| {
                let h = b.parameters.get(i).copied().ok_or_else(|| {
                    decode_error(I::CLASS_NAME, format!("generated code produced parameter index {i}"))
                })?;
                Ok((h, Bytes::from(v)))
            })
            .collect::<Result<ParameterValues, RtiError>>()?;
        self.send_interaction(b.class, params, tag, time)
    }
}
