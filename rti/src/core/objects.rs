//! Object management: register/discover, update/reflect, interactions, delete/remove,
//! and requests for attribute value updates.

use std::collections::BTreeSet;

use prost::bytes::Bytes;

use super::federation::Federation;
use super::outbox::Outbox;
use super::time::Message;
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{
    AttributeHandle, AttributeValues, FederateHandle, InteractionClassHandle, LogicalTime,
    MessageRetractionHandle, ObjectClassHandle, ObjectInstanceHandle, OrderType, ParameterValues,
    RegionHandle,
};

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(crate) struct ObjectInstance {
    pub handle: ObjectInstanceHandle,
    pub class: u32,
    pub name: String,
    /// Owner of each instance attribute (sorted by handle; `None` = unowned). An attribute
    /// the class gained after registration (a module added at join) is absent: unowned.
    pub owners: Vec<(AttributeHandle, Option<FederateHandle>)>,
    /// Holder of the delete privilege when the FOM has no `HLAprivilegeToDeleteObject`
    /// attribute to carry it (hand-built models); otherwise that attribute's owner is.
    pub deleter: Option<FederateHandle>,
    pub producer: FederateHandle,
    /// Federates that discovered the object, and the class they know it as.
    pub known_by: Vec<(FederateHandle, u32)>,
    /// Pending acquisitions, oldest first: the first asker gets a released attribute.
    pub acquiring: Vec<(AttributeHandle, FederateHandle)>,
    /// Attributes their owner offers by negotiated divestiture.
    pub divesting: Vec<AttributeHandle>,
}

impl ObjectInstance {
    fn known_to(&self, h: FederateHandle) -> bool {
        self.producer == h || self.owns_any(h) || self.known_by.iter().any(|(f, _)| *f == h)
    }

    /// The owner of attribute `a` (`None` when unowned).
    pub fn owner(&self, a: AttributeHandle) -> Option<FederateHandle> {
        self.owners
            .binary_search_by_key(&a, |(x, _)| *x)
            .ok()
            .and_then(|i| self.owners.get(i))
            .and_then(|o| o.1)
    }

    /// Gives attribute `a` to `who` (or leaves it unowned).
    pub fn set_owner(&mut self, a: AttributeHandle, who: Option<FederateHandle>) {
        match self.owners.binary_search_by_key(&a, |(x, _)| *x) {
            Ok(i) => {
                if let Some(slot) = self.owners.get_mut(i) {
                    slot.1 = who;
                }
            }
            Err(i) => self.owners.insert(i, (a, who)),
        }
    }

    pub fn owns_any(&self, h: FederateHandle) -> bool {
        self.owners.iter().any(|(_, o)| *o == Some(h)) || self.deleter == Some(h)
    }

    /// Who may delete the object: the owner of `privilege` (the FOM's
    /// `HLAprivilegeToDeleteObject`), or [`ObjectInstance::deleter`] without one.
    pub fn delete_holder(&self, privilege: Option<AttributeHandle>) -> Option<FederateHandle> {
        match privilege {
            Some(p) => self.owner(p),
            None => self.deleter,
        }
    }
}

impl Federation {
    fn object(&self, object: ObjectInstanceHandle) -> Option<&ObjectInstance> {
        object.0.checked_sub(1).and_then(|i| self.objects.get(i as usize)).and_then(Option::as_ref)
    }

    /// The object if `h` knows it, else `ObjectInstanceNotKnown`.
    pub fn known_object(
        &self,
        h: FederateHandle,
        object: ObjectInstanceHandle,
    ) -> Result<&ObjectInstance, RtiError> {
        match self.object(object).filter(|o| o.known_to(h)) {
            Some(o) => Ok(o),
            None => Err(RtiError::ObjectInstanceNotKnown { object }),
        }
    }

    pub fn register(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        class: ObjectClassHandle,
        name: Option<String>,
    ) -> Result<ObjectInstanceHandle, RtiError> {
        let handle = self.register_undiscovered(h, class, name)?;
        self.discover_to_all(out, handle);
        Ok(handle)
    }

    /// Registers without letting anyone discover it yet (registration with regions
    /// associates them first, since they decide who discovers it).
    pub(crate) fn register_undiscovered(
        &mut self,
        h: FederateHandle,
        class: ObjectClassHandle,
        name: Option<String>,
    ) -> Result<ObjectInstanceHandle, RtiError> {
        self.tables.class(class)?;
        let me = self.fed(h)?;
        if !me.published.contains_key(&class.0) {
            return Err(RtiError::ObjectClassNotPublished { class });
        }
        let handle = ObjectInstanceHandle(self.objects.len() as u64 + 1);
        let name = match name {
            Some(n) => {
                if self.object_names.contains_key(&n) {
                    return Err(RtiError::ObjectInstanceNameInUse { name: n });
                }
                if !me.reserved_names.contains(&n) {
                    return Err(RtiError::ObjectInstanceNameNotReserved { name: n });
                }
                n
            }
            None => format!("HLAobject{}", handle.0),
        };
        self.reservations.remove(&name);
        self.fed_mut(h)?.reserved_names.remove(&name);
        self.object_names.insert(name.clone(), handle.0);
        // The registering federate owns what it publishes at this class (which includes
        // the delete privilege, published implicitly); the rest starts unowned.
        let published = self.fed(h)?.published.get(&class.0).cloned().unwrap_or_default();
        let owners = self
            .tables
            .class(class)?
            .attributes
            .iter()
            .map(|a| (*a, published.binary_search(a).is_ok().then_some(h)))
            .collect();
        let deleter = self.tables.privilege.is_none().then_some(h);
        self.objects.push(Some(ObjectInstance {
            handle,
            class: class.0,
            name,
            owners,
            deleter,
            producer: h,
            known_by: Vec::new(),
            acquiring: Vec::new(),
            divesting: Vec::new(),
        }));
        Ok(handle)
    }

    /// Lets every subscriber that does not know `object` yet discover it; with DDM, only
    /// those for which some subscribed attribute's subscription regions overlap its update
    /// regions (the object is in scope).
    pub(crate) fn discover_to_all(&mut self, out: &mut Outbox, object: ObjectInstanceHandle) {
        let Some(obj) = self.object(object) else { return };
        let mut found = Vec::new();
        for f in self.federates.iter().flatten() {
            if obj.known_to(f.handle) {
                continue;
            }
            if let Some(c) = self.subscribed_class_for(f, obj.class)
                && (!self.ddm.filters_anything() || self.in_scope(f.handle, c, object))
            {
                found.push((f.handle, c));
            }
        }
        let (name, producer) = (obj.name.clone(), obj.producer);
        for (f, c) in found {
            if let Some(Some(o)) = self.objects.get_mut((object.0 - 1) as usize) {
                o.known_by.push((f, c));
            }
            let cb = Callback::DiscoverObjectInstance {
                object,
                class: ObjectClassHandle(c),
                name: name.clone(),
                producer,
            };
            self.send_to(out, f, cb);
        }
    }

    /// After `h` subscribed: discover the existing objects it now sees.
    pub fn discover_existing(&mut self, out: &mut Outbox, h: FederateHandle) {
        let handles: Vec<ObjectInstanceHandle> =
            self.objects.iter().flatten().filter(|o| !o.known_to(h)).map(|o| o.handle).collect();
        for object in handles {
            self.discover_to_all(out, object);
        }
    }

    pub fn update(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        values: AttributeValues,
        tag: Bytes,
        time: Option<LogicalTime>,
    ) -> Result<Option<MessageRetractionHandle>, RtiError> {
        let obj = self.known_object(h, object)?;
        let class = self.known_class(h, object)?;
        let info = self.tables.class(class)?;
        let class_attributes = info.attributes.len();
        check_updatable(&info.attributes, obj, h, &values).map_err(|e| e.into_error(class, object))?;
        let tso = self.timestamp_order(h, time)?;
        self.rediscover(out, object);
        // Split by order type (the FOM's, or the owner's change) only when the message
        // can be TSO at all.
        let tso_count = match tso {
            true => values.iter().filter(|(a, _)| self.attribute_is_tso(object.0, *a)).count(),
            false => 0,
        };
        let all_tso = tso && tso_count == values.len();
        // Only a mixed update needs to know which attributes go timestamp order.
        let tso_attrs: Vec<AttributeHandle> = match tso && !all_tso && tso_count > 0 {
            true => values.iter().map(|(a, _)| *a).filter(|a| self.attribute_is_tso(object.0, *a)).collect(),
            false => Vec::new(),
        };
        let transport = self.update_transport(object.0, &values);
        let sender = self.fed_mut(h)?;
        let seq = sender.next_seq;
        sender.next_seq += 1;
        let retraction = (tso && tso_count > 0).then(|| self.issue_retraction());
        let mut receivers = Vec::new();
        // With DDM, each receiver's subscription narrows to the attributes whose update
        // regions overlap its subscription regions.
        let ddm_narrowed: Vec<(FederateHandle, Vec<AttributeHandle>)> = match self.ddm.filters_anything() {
            false => Vec::new(),
            true => self.objects.get((object.0 - 1) as usize).and_then(Option::as_ref).map_or_else(
                Vec::new,
                |o| {
                    o.known_by
                        .iter()
                        .filter_map(|&(fh, c)| {
                            let f = self.fed(fh).ok()?;
                            Some((fh, self.attributes_in_regions(fh, c, object, f.subscribed.get(&c)?)))
                        })
                        .collect()
                },
            ),
        };
        let Federation { objects, federates, log, retractions, .. } = self;
        let Some(Some(obj)) = objects.get((object.0 - 1) as usize) else {
            return Err(RtiError::ObjectInstanceNotKnown { object });
        };
        let mut values = Some(values);
        let last = obj.known_by.len().saturating_sub(1);
        for (i, &(fh, known_as)) in obj.known_by.iter().enumerate() {
            let Some(all) = values.as_ref() else { break };
            let Some(Some(recv)) = federates.get_mut((fh.0 - 1) as usize) else { continue };
            let Some(sub) = recv.subscribed.get(&known_as) else { continue };
            let sub = match ddm_narrowed.iter().find(|(f, _)| *f == fh) {
                Some((_, narrowed)) => narrowed,
                None => sub,
            };
            let reflect = |values: AttributeValues, order| Callback::ReflectAttributeValues {
                object,
                values,
                tag: tag.clone(),
                order,
                time,
                producer: h,
                transport,
                retraction: retraction.filter(|_| order == OrderType::TimeStamp),
            };
            let mut routed = |order| {
                if retraction.is_some() && order == OrderType::TimeStamp && receivers.last() != Some(&fh) {
                    receivers.push(fh);
                }
            };
            let msg = |cb| Message { time: time.unwrap_or_default(), sender: h, seq, cb };
            if !tso || all_tso {
                // One order for the whole update: filter once, and hand the request's own
                // vector to the last receiver when it subscribes to everything.
                let order = if all_tso { OrderType::TimeStamp } else { OrderType::Receive };
                // A subscription to every attribute of the object's class (its own
                // attributes are among them) takes every value without looking.
                let unfiltered =
                    sub.len() == class_attributes || all.iter().all(|(a, _)| sub.binary_search(a).is_ok());
                let vals = if unfiltered && i == last {
                    values.take().unwrap_or_default()
                } else if unfiltered {
                    all.clone()
                } else {
                    all.iter().filter(|(a, _)| sub.binary_search(a).is_ok()).cloned().collect()
                };
                if !vals.is_empty() {
                    routed(order);
                    msg(reflect(vals, order)).route(log, out, recv, order);
                }
                continue;
            }
            let (mut ts_part, mut ro_part) = (Vec::new(), Vec::new());
            for (a, v) in all {
                if sub.binary_search(a).is_err() {
                    continue;
                }
                if tso_attrs.contains(a) {
                    ts_part.push((*a, v.clone()));
                } else {
                    ro_part.push((*a, v.clone()));
                }
            }
            for (order, vals) in [(OrderType::TimeStamp, ts_part), (OrderType::Receive, ro_part)] {
                if !vals.is_empty() {
                    routed(order);
                    msg(reflect(vals, order)).route(log, out, recv, order);
                }
            }
        }
        if let Some(r) = retraction {
            retractions.record(r, h, seq, time.unwrap_or_default(), receivers);
        }
        if tso {
            self.try_grants_after_message(out);
        }
        Ok(retraction)
    }

    /// `regions` are the send regions of sendInteractionWithRegions (empty: the default
    /// region); the rest are the service's own arguments.
    #[allow(clippy::too_many_arguments)]
    pub fn send_interaction(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        class: InteractionClassHandle,
        parameters: ParameterValues,
        tag: Bytes,
        time: Option<LogicalTime>,
        regions: &BTreeSet<RegionHandle>,
    ) -> Result<Option<MessageRetractionHandle>, RtiError> {
        let info = self.tables.interaction(class)?;
        for (p, _) in &parameters {
            if info.parameters.binary_search(p).is_err() {
                return Err(RtiError::InteractionParameterNotDefined { class, parameter: *p });
            }
        }
        let declared_tso = info.timestamp_order;
        let me = self.fed(h)?;
        if !me.published_interactions.contains(&class.0) {
            return Err(RtiError::InteractionClassNotPublished { class });
        }
        let tso = self.timestamp_order(h, time)? && self.interaction_is_tso(h, class.0, declared_tso);
        let transport = self.interaction_transport(h, class.0);
        let sender = self.fed_mut(h)?;
        let seq = sender.next_seq;
        sender.next_seq += 1;
        let retraction = tso.then(|| self.issue_retraction());
        let mut targets = Vec::new();
        for f in self.federates.iter().flatten() {
            if f.handle == h {
                continue;
            }
            if let Some(c) = self.subscribed_interaction_for(f, class.0)
                && self.interaction_passes(f.handle, c, regions)
            {
                targets.push((f.handle, c));
            }
        }
        let Federation { federates, tables, log, retractions, .. } = self;
        for &(fh, c) in &targets {
            let Some(Some(recv)) = federates.get_mut((fh.0 - 1) as usize) else { continue };
            let known = tables.interactions.get(c as usize).map(|i| i.parameters.as_slice()).unwrap_or(&[]);
            let params: ParameterValues =
                parameters.iter().filter(|(p, _)| known.binary_search(p).is_ok()).cloned().collect();
            let order = if tso { OrderType::TimeStamp } else { OrderType::Receive };
            let cb = Callback::ReceiveInteraction {
                class: InteractionClassHandle(c),
                parameters: params,
                tag: tag.clone(),
                order,
                time,
                producer: h,
                transport,
                retraction,
            };
            Message { time: time.unwrap_or_default(), sender: h, seq, cb }.route(log, out, recv, order);
        }
        if let Some(r) = retraction {
            let receivers = targets.iter().map(|(f, _)| *f).collect();
            retractions.record(r, h, seq, time.unwrap_or_default(), receivers);
        }
        if tso {
            self.try_grants_after_message(out);
        }
        Ok(retraction)
    }

    pub fn delete(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        tag: Bytes,
        time: Option<LogicalTime>,
    ) -> Result<(), RtiError> {
        let obj = self.known_object(h, object)?;
        if obj.delete_holder(self.tables.privilege) != Some(h) {
            return Err(RtiError::DeletePrivilegeNotHeld { object });
        }
        let tso = self.timestamp_order(h, time)?;
        self.remove_object(out, h, object.0, tag, time);
        if tso {
            self.try_grants_after_message(out);
        }
        Ok(())
    }

    /// Removes an object and tells everyone who knew it.
    pub fn remove_object(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: u64,
        tag: Bytes,
        time: Option<LogicalTime>,
    ) {
        let Some(slot) = object.checked_sub(1).and_then(|i| self.objects.get_mut(i as usize)) else { return };
        let Some(obj) = slot.take() else { return };
        self.object_names.remove(&obj.name);
        self.ddm.forget_object(object);
        self.extras.forget_object(object);
        self.transports.forget_object(object);
        let tso = time.is_some() && self.fed(h).is_ok_and(|f| f.time.regulating);
        let seq = match self.fed_mut(h) {
            Ok(f) => {
                f.next_seq += 1;
                f.next_seq - 1
            }
            Err(_) => 0,
        };
        let Federation { federates, log, .. } = self;
        for (fh, _) in obj.known_by {
            let Some(Some(recv)) = federates.get_mut((fh.0 - 1) as usize) else { continue };
            let order = if tso { OrderType::TimeStamp } else { OrderType::Receive };
            let cb = Callback::RemoveObjectInstance {
                object: obj.handle,
                tag: tag.clone(),
                order,
                time,
                producer: h,
            };
            Message { time: time.unwrap_or_default(), sender: h, seq, cb }.route(log, out, recv, order);
        }
    }

    pub fn request_object_update(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        object: ObjectInstanceHandle,
        attributes: Vec<AttributeHandle>,
        tag: Bytes,
    ) -> Result<(), RtiError> {
        let obj = self.known_object(h, object)?;
        self.tables.check_attributes(ObjectClassHandle(obj.class), &attributes)?;
        if self.is_mom_object(object) {
            self.mom_provide(out, object, &attributes, &tag);
            return Ok(());
        }
        for (owner, attributes) in by_owner(obj, &attributes, h) {
            let cb = Callback::ProvideAttributeValueUpdate { object, attributes, tag: tag.clone() };
            self.send_to(out, owner, cb);
        }
        Ok(())
    }

    pub fn request_class_update(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        class: ObjectClassHandle,
        attributes: Vec<AttributeHandle>,
        tag: Bytes,
    ) -> Result<(), RtiError> {
        self.tables.check_attributes(class, &attributes)?;
        let mut asks = Vec::new();
        let mut mom_objects = Vec::new();
        for o in self.objects.iter().flatten() {
            if self.tables.is_subclass_or_same(o.class, class.0) && o.producer == super::mom::RTI {
                mom_objects.push(o.handle);
            } else if self.tables.is_subclass_or_same(o.class, class.0) {
                for (owner, attrs) in by_owner(o, &attributes, h) {
                    asks.push((owner, o.handle, attrs));
                }
            }
        }
        for (owner, object, attributes) in asks {
            let cb = Callback::ProvideAttributeValueUpdate { object, attributes, tag: tag.clone() };
            self.send_to(out, owner, cb);
        }
        for object in mom_objects {
            self.mom_provide(out, object, &attributes, &tag);
        }
        Ok(())
    }

    pub fn object_instance_handle(
        &self,
        h: FederateHandle,
        name: &str,
    ) -> Result<ObjectInstanceHandle, RtiError> {
        self.object_names
            .get(name)
            .map(|&o| ObjectInstanceHandle(o))
            .filter(|o| self.known_object(h, *o).is_ok())
            .ok_or_else(|| RtiError::NameNotFound { kind: "object instance", name: name.to_string() })
    }

    /// The class `h` knows the object as (its own class for the owner).
    pub fn known_class(
        &self,
        h: FederateHandle,
        object: ObjectInstanceHandle,
    ) -> Result<ObjectClassHandle, RtiError> {
        let o = self.known_object(h, object)?;
        let c = o.known_by.iter().find(|(f, _)| *f == h).map_or(o.class, |(_, c)| *c);
        Ok(ObjectClassHandle(c))
    }
}

/// Why an update is refused: the first of its attributes (in the order given) that is not
/// defined at the class `h` knows the object as, or that `h` does not own.
#[derive(Debug, PartialEq, Eq)]
enum Unupdatable {
    NotDefined(AttributeHandle),
    NotOwned(AttributeHandle),
}

impl Unupdatable {
    fn into_error(self, class: ObjectClassHandle, object: ObjectInstanceHandle) -> RtiError {
        match self {
            Unupdatable::NotDefined(attribute) => RtiError::AttributeNotDefined { class, attribute },
            Unupdatable::NotOwned(attribute) => RtiError::AttributeNotOwned { object, attribute },
        }
    }
}

/// Checks that every attribute of an update is `defined` (sorted) and owned by `h`.
/// Updates name their attributes in handle order as a rule, and `defined` and the owner
/// table are sorted too, so cursors that only move forward replace two binary searches
/// per attribute; an attribute out of order places the cursors by search instead.
fn check_updatable(
    defined: &[AttributeHandle],
    obj: &ObjectInstance,
    h: FederateHandle,
    values: &AttributeValues,
) -> Result<(), Unupdatable> {
    let owners = &obj.owners;
    let (mut d, mut o) = (0, 0);
    let mut last: Option<AttributeHandle> = None;
    for &(a, _) in values {
        if last.is_some_and(|l| a <= l) {
            d = defined.partition_point(|x| *x < a);
            o = owners.partition_point(|(x, _)| *x < a);
        } else {
            while defined.get(d).is_some_and(|x| *x < a) {
                d += 1;
            }
            while owners.get(o).is_some_and(|(x, _)| *x < a) {
                o += 1;
            }
        }
        last = Some(a);
        if defined.get(d) != Some(&a) {
            return Err(Unupdatable::NotDefined(a));
        }
        let owner = owners.get(o).filter(|(x, _)| *x == a).and_then(|(_, w)| *w);
        if owner != Some(h) {
            return Err(Unupdatable::NotOwned(a));
        }
    }
    Ok(())
}

/// The requested attributes of `o` grouped by their owner, leaving out the asker's own
/// and unowned ones (owners in handle order, so callbacks go out deterministically).
fn by_owner(
    o: &ObjectInstance,
    attributes: &[AttributeHandle],
    asker: FederateHandle,
) -> Vec<(FederateHandle, Vec<AttributeHandle>)> {
    let mut groups: Vec<(FederateHandle, Vec<AttributeHandle>)> = Vec::new();
    for &a in attributes {
        let Some(owner) = o.owner(a).filter(|w| *w != asker) else { continue };
        match groups.iter_mut().find(|(w, _)| *w == owner) {
            Some((_, list)) => list.push(a),
            None => groups.push((owner, vec![a])),
        }
    }
    groups.sort_by_key(|(w, _)| *w);
    groups
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The plain rule: per attribute in the order given, defined first, then owned by `h`.
    fn by_search(
        defined: &[AttributeHandle],
        obj: &ObjectInstance,
        h: FederateHandle,
        values: &AttributeValues,
    ) -> Result<(), Unupdatable> {
        for &(a, _) in values {
            if defined.binary_search(&a).is_err() {
                return Err(Unupdatable::NotDefined(a));
            }
            if obj.owner(a) != Some(h) {
                return Err(Unupdatable::NotOwned(a));
            }
        }
        Ok(())
    }

    proptest! {
        /// The forward walk refuses the same attribute for the same reason as searching
        /// each one, whatever the order of the update (sorted, repeated or shuffled).
        #[test]
        fn the_walk_refuses_what_searching_refuses(
            defined in proptest::collection::btree_set(0u32..24, 0..16),
            owner_of in proptest::collection::vec(0u32..3, 24),
            values in proptest::collection::vec(0u32..26, 0..12),
            sort in any::<bool>(),
        ) {
            let defined: Vec<AttributeHandle> = defined.into_iter().map(AttributeHandle).collect();
            // The table may lack an attribute (0: absent) or hold it unowned (1) or owned by 1 or 2.
            let owners = defined
                .iter()
                .filter_map(|a| match owner_of.get(a.0 as usize).copied().unwrap_or(0) {
                    0 => None,
                    1 => Some((*a, None)),
                    w => Some((*a, Some(FederateHandle(w - 1)))),
                })
                .collect();
            let obj = ObjectInstance {
                handle: ObjectInstanceHandle(1),
                class: 0,
                name: "o".into(),
                owners,
                deleter: None,
                producer: FederateHandle(1),
                known_by: Vec::new(),
                acquiring: Vec::new(),
                divesting: Vec::new(),
            };
            let mut values: Vec<u32> = values;
            if sort {
                values.sort_unstable();
                values.dedup();
            }
            let values: AttributeValues = values.into_iter().map(|a| (AttributeHandle(a), Bytes::new())).collect();
            let h = FederateHandle(1);
            prop_assert_eq!(check_updatable(&defined, &obj, h, &values), by_search(&defined, &obj, h, &values));
        }
    }
}
