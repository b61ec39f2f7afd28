//! One federation execution: its FOM tables, federates, declarations and sync points.
//! Object management lives in `objects.rs`, time management in `time.rs`.

use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use cb3a_fom::ObjectModel;

use prost::bytes::Bytes;

use super::ddm::{Ddm, DimensionInfo};
use super::extras::Extras;
use super::fom::{FomTables, extend_model};
use super::log;
use super::mom::{Mom, RTI, Switches};
use super::objects::ObjectInstance;
use super::outbox::{ConnId, Outbox};
use super::retraction::Retractions;
use super::save::SaveState;
use super::time::TimeState;
use super::transport::Transports;
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{
    AttributeHandle, FederateHandle, FederationOptions, FomModule, InteractionClassHandle, ObjectClassHandle,
    ResignAction,
};

/// A joined federate.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(crate) struct Federate {
    pub handle: FederateHandle,
    pub name: String,
    /// The type given at join (MOM `HLAfederateType`).
    pub federate_type: String,
    pub conn: ConnId,
    pub resign_directive: ResignAction,
    /// Published attributes per object class (sorted).
    pub published: BTreeMap<u32, Vec<AttributeHandle>>,
    /// Subscribed attributes per object class (sorted).
    pub subscribed: BTreeMap<u32, Vec<AttributeHandle>>,
    pub published_interactions: BTreeSet<u32>,
    pub subscribed_interactions: BTreeSet<u32>,
    pub reserved_names: BTreeSet<String>,
    /// Sync point labels announced to this federate and not yet achieved.
    pub announced: BTreeSet<String>,
    pub time: TimeState,
    /// Sequence number of the next message this federate sends (TSO tie-breaker).
    pub next_seq: u64,
    /// MOM switches (`HLAsetSwitches`).
    pub switches: Switches,
}

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(crate) struct SyncPoint {
    /// The synchronization set: who is announced the point and told it is reached.
    pub members: BTreeSet<FederateHandle>,
    pub waiting: BTreeSet<FederateHandle>,
    pub failed: Vec<FederateHandle>,
}

#[derive(Debug)]
pub(crate) struct Federation {
    pub name: String,
    /// The merged FOM (grows when a federate joins with additional modules).
    pub model: Arc<ObjectModel>,
    pub tables: FomTables,
    /// Indexed by `FederateHandle.0 - 1`; `None` once resigned.
    pub federates: Vec<Option<Federate>>,
    pub joined: u32,
    /// Indexed by `ObjectInstanceHandle.0 - 1`; `None` once deleted.
    pub objects: Vec<Option<ObjectInstance>>,
    pub object_names: BTreeMap<String, u64>,
    /// Reserved instance names and who reserved them.
    pub reservations: BTreeMap<String, FederateHandle>,
    pub sync_points: BTreeMap<String, SyncPoint>,
    pub log: Option<String>,
    pub mom: Mom,
    /// Regions and the regions subscriptions and updates use (`ddm.rs`).
    pub ddm: Ddm,
    /// Passive subscriptions, advisories, local deletes, order changes (`extras.rs`).
    pub extras: Extras,
    /// Federation save and restore in progress (`save/`).
    pub save: SaveState,
    /// Timestamp-order messages that may still be retracted (`retraction.rs`).
    pub retractions: Retractions,
    /// Transportation types changed from the FOM's (`transport.rs`).
    pub transports: Transports,
}

/// Queues a callback for a federate, recording it in the delivery log when enabled.
pub(crate) fn deliver(log: &mut Option<String>, out: &mut Outbox, to: &Federate, mut cb: Callback) {
    if !to.switches.convey_producing_federate {
        match &mut cb {
            Callback::ReflectAttributeValues { producer, .. }
            | Callback::ReceiveInteraction { producer, .. }
            | Callback::RemoveObjectInstance { producer, .. } => *producer = RTI,
            _ => {}
        }
    }
    if let Some(l) = log.as_mut() {
        log::append(l, to.handle, &cb);
    }
    out.push(to.conn, cb);
}

impl Federation {
    pub fn new(name: String, model: Arc<ObjectModel>, options: FederationOptions) -> Self {
        let mut fed = Federation {
            name,
            ddm: Ddm::new(&model),
            extras: Extras::default(),
            save: SaveState::default(),
            retractions: Retractions::default(),
            transports: Transports::default(),
            tables: FomTables::build(&model),
            model,
            federates: Vec::new(),
            joined: 0,
            objects: Vec::new(),
            object_names: BTreeMap::new(),
            reservations: BTreeMap::new(),
            sync_points: BTreeMap::new(),
            log: options.delivery_log.then(String::new),
            mom: Mom::default(),
        };
        fed.mom_init();
        fed
    }

    // The error is built only on the failing branch (not `ok_or`): these run several
    // times per update and time advance, and an eager error is built and dropped each time.
    pub fn fed(&self, h: FederateHandle) -> Result<&Federate, RtiError> {
        match (h.0 as usize).checked_sub(1).and_then(|i| self.federates.get(i)).and_then(Option::as_ref) {
            Some(f) => Ok(f),
            None => Err(RtiError::InvalidFederateHandle { federate: h }),
        }
    }

    pub fn fed_mut(&mut self, h: FederateHandle) -> Result<&mut Federate, RtiError> {
        match (h.0 as usize).checked_sub(1).and_then(|i| self.federates.get_mut(i)).and_then(Option::as_mut) {
            Some(f) => Ok(f),
            None => Err(RtiError::InvalidFederateHandle { federate: h }),
        }
    }

    /// Queues a callback for federate `h` (ignored when it has resigned).
    pub fn send_to(&mut self, out: &mut Outbox, h: FederateHandle, cb: Callback) {
        let Federation { federates, log, .. } = self;
        if let Some(Some(f)) = (h.0 as usize).checked_sub(1).and_then(|i| federates.get(i)) {
            deliver(log, out, f, cb);
        }
    }

    /// Joins a federate, first merging its additional FOM modules (nothing changes when
    /// the name is taken or a module is refused).
    pub fn join(
        &mut self,
        name: String,
        federate_type: String,
        modules: &[FomModule],
        conn: ConnId,
    ) -> Result<FederateHandle, RtiError> {
        if self.federates.iter().flatten().any(|f| f.name == name) {
            return Err(RtiError::FederateNameAlreadyInUse { name, federation: self.name.clone() });
        }
        if !modules.is_empty() {
            let merged = extend_model(&self.model, modules)?;
            let tables = FomTables::build_keeping(&merged, &self.tables).map_err(|message| {
                let module = modules.iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join(", ");
                RtiError::InconsistentFDD { module, message }
            })?;
            self.ddm.dims = merged.dimensions.iter().map(DimensionInfo::from_fom).collect();
            self.model = Arc::new(merged);
            self.tables = tables;
        }
        let handle = FederateHandle(self.federates.len() as u32 + 1);
        self.federates.push(Some(Federate {
            handle,
            name,
            federate_type,
            conn,
            resign_directive: ResignAction::DeleteObjects,
            published: BTreeMap::new(),
            subscribed: BTreeMap::new(),
            published_interactions: BTreeSet::new(),
            subscribed_interactions: BTreeSet::new(),
            reserved_names: BTreeSet::new(),
            announced: BTreeSet::new(),
            time: TimeState::default(),
            next_seq: 0,
            switches: Switches::default(),
        }));
        self.joined += 1;
        Ok(handle)
    }

    /// Resigns `h`: applies the action to its objects, then lets sync points and time
    /// management stop waiting for it.
    pub fn resign(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        action: ResignAction,
    ) -> Result<(), RtiError> {
        if self.acquisitions_pending(h) && !action.cancels_acquisitions() {
            return Err(RtiError::OwnershipAcquisitionPending { federate: h });
        }
        let privilege = self.tables.privilege;
        let deletable: Vec<u64> = self
            .objects
            .iter()
            .flatten()
            .filter(|o| action.deletes() && o.delete_holder(privilege) == Some(h))
            .map(|o| o.handle.0)
            .collect();
        // What the action leaves owned must be nothing: the standard refuses the resign
        // (FederateOwnsAttributes) rather than strand attributes with a gone federate.
        if !action.divests() {
            let left = self
                .objects
                .iter()
                .flatten()
                .filter(|o| o.owns_any(h) && !deletable.contains(&o.handle.0))
                .count();
            if left > 0 {
                return Err(RtiError::FederateOwnsAttributes { federate: h, objects: left as u32 });
            }
        }
        self.drop_acquisitions(h);
        for obj in deletable {
            self.remove_object(out, h, obj, Bytes::new(), None);
        }
        // What is left goes to whoever is acquiring it, else becomes unowned.
        self.divest_everything(out, h);
        if let Some(slot) = (h.0 as usize).checked_sub(1).and_then(|i| self.federates.get_mut(i)) {
            *slot = None;
        }
        self.joined = self.joined.saturating_sub(1);
        self.reservations.retain(|_, owner| *owner != h);
        self.ddm.forget_federate(h);
        self.extras.forget_federate(h);
        self.transports.forget_federate(h);
        for obj in self.objects.iter_mut().flatten() {
            obj.known_by.retain(|(f, _)| *f != h);
        }
        let labels: Vec<String> = self.sync_points.keys().cloned().collect();
        for label in labels {
            if let Some(p) = self.sync_points.get_mut(&label) {
                p.waiting.remove(&h);
            }
            self.check_synchronized(out, &label);
        }
        self.try_grants(out);
        self.mom_resigned(out, h);
        Ok(())
    }

    pub fn publish_object_class(
        &mut self,
        h: FederateHandle,
        class: ObjectClassHandle,
        attrs: &[AttributeHandle],
        on: bool,
    ) -> Result<(), RtiError> {
        self.tables.check_attributes(class, attrs)?;
        let privilege = self.tables.privilege;
        let f = self.fed_mut(h)?;
        if on {
            // The delete privilege is published implicitly with the class.
            let mut attrs = attrs.to_vec();
            attrs.extend(privilege);
            edit_set(&mut f.published, class.0, &attrs, true);
            return Ok(());
        }
        edit_set(&mut f.published, class.0, attrs, false);
        let left = f.published.get(&class.0).cloned().unwrap_or_default();
        if privilege.is_some_and(|p| left == [p]) {
            f.published.remove(&class.0);
        }
        // What is no longer published cannot stay owned: instances this federate knows at
        // `class` lose those attributes (unowned, as an unconditional divestiture).
        let still = f.published.get(&class.0).cloned().unwrap_or_default();
        for o in self.objects.iter_mut().flatten() {
            let known_as = o.known_by.iter().find(|(f, _)| *f == h).map_or(o.class, |(_, c)| *c);
            if known_as != class.0 {
                continue;
            }
            for (a, owner) in &mut o.owners {
                if *owner == Some(h) && still.binary_search(a).is_err() {
                    *owner = None;
                }
            }
            if o.deleter == Some(h) && still.is_empty() {
                o.deleter = None;
            }
        }
        Ok(())
    }

    pub fn subscribe_object_class(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        class: ObjectClassHandle,
        attrs: &[AttributeHandle],
        on: bool,
    ) -> Result<(), RtiError> {
        self.tables.check_attributes(class, attrs)?;
        let f = self.fed_mut(h)?;
        edit_set(&mut f.subscribed, class.0, attrs, on);
        self.mom_subscriptions_changed();
        self.plain_subscription_changed(h, class.0, attrs, on);
        if on {
            // Active unless `extras.rs` marks it passive again right after.
            self.extras.passive_classes.remove(&(h, class.0));
        }
        if on {
            self.discover_existing(out, h);
        }
        Ok(())
    }

    pub fn publish_interaction(
        &mut self,
        h: FederateHandle,
        class: InteractionClassHandle,
        on: bool,
    ) -> Result<(), RtiError> {
        self.tables.interaction(class)?;
        set_member(&mut self.fed_mut(h)?.published_interactions, class.0, on);
        Ok(())
    }

    pub fn subscribe_interaction(
        &mut self,
        h: FederateHandle,
        class: InteractionClassHandle,
        on: bool,
    ) -> Result<(), RtiError> {
        self.tables.interaction(class)?;
        set_member(&mut self.fed_mut(h)?.subscribed_interactions, class.0, on);
        self.plain_interaction_subscription_changed(h, class.0, on);
        if on {
            self.extras.passive_interactions.remove(&(h, class.0));
        }
        Ok(())
    }

    pub fn register_sync_point(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        label: String,
        tag: Bytes,
        set: Option<Vec<FederateHandle>>,
    ) -> Result<(), RtiError> {
        self.fed(h)?;
        if self.sync_points.contains_key(&label) {
            let cb = Callback::SynchronizationPointRegistrationFailed {
                label,
                reason: "SynchronizationPointLabelNotUnique".into(),
            };
            self.send_to(out, h, cb);
            return Ok(());
        }
        let members: BTreeSet<FederateHandle> = match set {
            Some(list) if !list.is_empty() => {
                for f in &list {
                    self.fed(*f)?;
                }
                list.into_iter().collect()
            }
            _ => self.federates.iter().flatten().map(|f| f.handle).collect(),
        };
        self.send_to(out, h, Callback::SynchronizationPointRegistrationSucceeded { label: label.clone() });
        for m in &members {
            if let Some(Some(f)) = (m.0 as usize).checked_sub(1).and_then(|i| self.federates.get_mut(i)) {
                f.announced.insert(label.clone());
                let cb = Callback::AnnounceSynchronizationPoint { label: label.clone(), tag: tag.clone() };
                deliver(&mut self.log, out, f, cb);
            }
        }
        let point = SyncPoint { waiting: members.clone(), members, failed: Vec::new() };
        self.sync_points.insert(label, point);
        Ok(())
    }

    pub fn achieve_sync_point(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        label: &str,
        ok: bool,
    ) -> Result<(), RtiError> {
        let f = self.fed_mut(h)?;
        if !f.announced.remove(label) {
            return Err(RtiError::SynchronizationPointLabelNotAnnounced { label: label.to_string() });
        }
        if let Some(p) = self.sync_points.get_mut(label) {
            p.waiting.remove(&h);
            if !ok {
                p.failed.push(h);
            }
        }
        self.check_synchronized(out, label);
        Ok(())
    }

    fn check_synchronized(&mut self, out: &mut Outbox, label: &str) {
        let done = self.sync_points.get(label).is_some_and(|p| p.waiting.is_empty());
        if !done {
            return;
        }
        let Some(point) = self.sync_points.remove(label) else { return };
        // Every member still joined has achieved it; federates outside the set never
        // heard of the point and hear nothing now.
        for m in &point.members {
            let cb =
                Callback::FederationSynchronized { label: label.to_string(), failed: point.failed.clone() };
            self.send_to(out, *m, cb);
        }
    }

    pub fn reserve_name(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        name: String,
    ) -> Result<(), RtiError> {
        if name.is_empty() {
            return Err(RtiError::IllegalName { name, reason: "empty" });
        }
        if name.starts_with("HLA") {
            return Err(RtiError::IllegalName { name, reason: "names starting with HLA are reserved" });
        }
        let taken = self.object_names.contains_key(&name) || self.reservations.contains_key(&name);
        self.fed(h)?;
        if taken {
            self.send_to(out, h, Callback::ObjectInstanceNameReservationFailed { name });
        } else {
            self.send_to(out, h, Callback::ObjectInstanceNameReservationSucceeded { name: name.clone() });
            self.reservations.insert(name.clone(), h);
            self.fed_mut(h)?.reserved_names.insert(name);
        }
        Ok(())
    }

    pub fn release_name(&mut self, h: FederateHandle, name: &str) -> Result<(), RtiError> {
        let f = self.fed_mut(h)?;
        if !f.reserved_names.remove(name) {
            return Err(RtiError::ObjectInstanceNameNotReserved { name: name.to_string() });
        }
        self.reservations.remove(name);
        Ok(())
    }

    /// The nearest class at or above `class` that `f` subscribes to.
    pub fn subscribed_class_for(&self, f: &Federate, class: u32) -> Option<u32> {
        let mut cur = Some(class);
        let mut steps = 0;
        while let Some(c) = cur {
            if f.subscribed.get(&c).is_some_and(|a| !a.is_empty()) {
                return Some(c);
            }
            cur = self.tables.classes.get(c as usize).and_then(|i| i.parent);
            steps += 1;
            if steps > self.tables.classes.len() {
                return None;
            }
        }
        None
    }

    /// The nearest interaction class at or above `class` that `f` subscribes to.
    pub fn subscribed_interaction_for(&self, f: &Federate, class: u32) -> Option<u32> {
        let mut cur = Some(class);
        let mut steps = 0;
        while let Some(c) = cur {
            if f.subscribed_interactions.contains(&c) {
                return Some(c);
            }
            cur = self.tables.interactions.get(c as usize).and_then(|i| i.parent);
            steps += 1;
            if steps > self.tables.interactions.len() {
                return None;
            }
        }
        None
    }
}

/// Adds `class` to `set` (on) or removes it (off).
fn set_member(set: &mut BTreeSet<u32>, class: u32, on: bool) {
    if on {
        set.insert(class);
    } else {
        set.remove(&class);
    }
}

fn edit_set(map: &mut BTreeMap<u32, Vec<AttributeHandle>>, class: u32, attrs: &[AttributeHandle], on: bool) {
    let set = map.entry(class).or_default();
    if on {
        set.extend_from_slice(attrs);
        set.sort_unstable();
        set.dedup();
    } else if attrs.is_empty() {
        set.clear();
    } else {
        set.retain(|a| !attrs.contains(a));
    }
    if set.is_empty() {
        map.remove(&class);
    }
}
