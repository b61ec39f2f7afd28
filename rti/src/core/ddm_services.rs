//! The DDM services (1516-2010 chapter 9) and the dimension lookups of chapter 10, as one
//! request group so that the core's main request enum gains a single variant.

use std::collections::BTreeSet;

use prost::bytes::Bytes;

use super::ddm::{DimensionInfo, Region, RegionSet};
use super::federation::Federation;
use super::outbox::Outbox;
use crate::callback::Callback;
use crate::error::RtiError;
use crate::types::{
    AttributeHandle, AttributeRegions, DimensionHandle, FederateHandle, InteractionClassHandle, LogicalTime,
    ObjectClassHandle, ObjectInstanceHandle, ParameterValues, RangeBounds, RegionHandle,
};

/// A DDM service call.
#[derive(Debug, Clone, PartialEq)]
pub enum DdmRequest {
    GetDimensionHandle {
        name: String,
    },
    GetDimensionName {
        dimension: DimensionHandle,
    },
    GetDimensionUpperBound {
        dimension: DimensionHandle,
    },
    GetAvailableDimensionsForClassAttribute {
        class: ObjectClassHandle,
        attribute: AttributeHandle,
    },
    GetAvailableDimensionsForInteractionClass {
        class: InteractionClassHandle,
    },
    /// A region over these dimensions, each with its default range until set.
    CreateRegion {
        dimensions: Vec<DimensionHandle>,
    },
    /// Makes the ranges set since the last commit take effect.
    CommitRegionModifications {
        regions: Vec<RegionHandle>,
    },
    DeleteRegion {
        region: RegionHandle,
    },
    /// Changes a range of a region; effective at the next commit.
    SetRangeBounds {
        region: RegionHandle,
        dimension: DimensionHandle,
        bounds: RangeBounds,
    },
    GetRangeBounds {
        region: RegionHandle,
        dimension: DimensionHandle,
    },
    GetDimensionHandleSet {
        region: RegionHandle,
    },
    RegisterObjectInstanceWithRegions {
        class: ObjectClassHandle,
        name: Option<String>,
        pairs: AttributeRegions,
    },
    AssociateRegionsForUpdates {
        object: ObjectInstanceHandle,
        pairs: AttributeRegions,
    },
    UnassociateRegionsForUpdates {
        object: ObjectInstanceHandle,
        pairs: AttributeRegions,
    },
    SubscribeObjectClassAttributesWithRegions {
        class: ObjectClassHandle,
        pairs: AttributeRegions,
    },
    UnsubscribeObjectClassAttributesWithRegions {
        class: ObjectClassHandle,
        pairs: AttributeRegions,
    },
    SubscribeInteractionClassWithRegions {
        class: InteractionClassHandle,
        regions: Vec<RegionHandle>,
    },
    UnsubscribeInteractionClassWithRegions {
        class: InteractionClassHandle,
        regions: Vec<RegionHandle>,
    },
    SendInteractionWithRegions {
        class: InteractionClassHandle,
        parameters: ParameterValues,
        regions: Vec<RegionHandle>,
        tag: Bytes,
        time: Option<LogicalTime>,
    },
    /// Asks the owners of instances of `class` whose update regions overlap for values.
    RequestAttributeValueUpdateWithRegions {
        class: ObjectClassHandle,
        pairs: AttributeRegions,
        tag: Bytes,
    },
}

/// The direct answers only DDM services give.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DdmReply {
    Dimension(DimensionHandle),
    Dimensions(Vec<DimensionHandle>),
    UpperBound(u64),
    Region(RegionHandle),
    Range(RangeBounds),
}

impl DdmRequest {
    pub fn service(&self) -> &'static str {
        use DdmRequest::*;
        match self {
            GetDimensionHandle { .. } => "get_dimension_handle",
            GetDimensionName { .. } => "get_dimension_name",
            GetDimensionUpperBound { .. } => "get_dimension_upper_bound",
            GetAvailableDimensionsForClassAttribute { .. } => "get_available_dimensions_for_class_attribute",
            GetAvailableDimensionsForInteractionClass { .. } => {
                "get_available_dimensions_for_interaction_class"
            }
            CreateRegion { .. } => "create_region",
            CommitRegionModifications { .. } => "commit_region_modifications",
            DeleteRegion { .. } => "delete_region",
            SetRangeBounds { .. } => "set_range_bounds",
            GetRangeBounds { .. } => "get_range_bounds",
            GetDimensionHandleSet { .. } => "get_dimension_handle_set",
            RegisterObjectInstanceWithRegions { .. } => "register_object_instance_with_regions",
            AssociateRegionsForUpdates { .. } => "associate_regions_for_updates",
            UnassociateRegionsForUpdates { .. } => "unassociate_regions_for_updates",
            SubscribeObjectClassAttributesWithRegions { .. } => {
                "subscribe_object_class_attributes_with_regions"
            }
            UnsubscribeObjectClassAttributesWithRegions { .. } => {
                "unsubscribe_object_class_attributes_with_regions"
            }
            SubscribeInteractionClassWithRegions { .. } => "subscribe_interaction_class_with_regions",
            UnsubscribeInteractionClassWithRegions { .. } => "unsubscribe_interaction_class_with_regions",
            SendInteractionWithRegions { .. } => "send_interaction_with_regions",
            RequestAttributeValueUpdateWithRegions { .. } => "request_attribute_value_update_with_regions",
        }
    }
}

/// Why a call gets `Done` or a DDM answer.
pub(crate) enum DdmAnswer {
    Done,
    Object(ObjectInstanceHandle),
    Name(String),
    Ddm(DdmReply),
}

impl Federation {
    pub(crate) fn ddm_request(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        req: DdmRequest,
    ) -> Result<DdmAnswer, RtiError> {
        let answer = self.ddm_service(out, h, req);
        // Regions or subscriptions may have changed (even by a call failing half way).
        self.ddm.reindex();
        answer
    }

    fn ddm_service(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        req: DdmRequest,
    ) -> Result<DdmAnswer, RtiError> {
        use DdmAnswer as A;
        use DdmRequest as D;
        let reply = |r| Ok(A::Ddm(r));
        match req {
            D::GetDimensionHandle { name } => {
                let i = self.ddm.dims.iter().position(|d| d.name == name);
                let i = i.ok_or(RtiError::NameNotFound { kind: "dimension", name })?;
                reply(DdmReply::Dimension(DimensionHandle(i as u32)))
            }
            D::GetDimensionName { dimension } => Ok(A::Name(self.dimension(dimension)?.name.clone())),
            D::GetDimensionUpperBound { dimension } => {
                reply(DdmReply::UpperBound(self.dimension(dimension)?.upper_bound))
            }
            D::GetAvailableDimensionsForClassAttribute { class, attribute } => reply(DdmReply::Dimensions(
                self.attribute_dimensions(class, attribute)?.into_iter().collect(),
            )),
            D::GetAvailableDimensionsForInteractionClass { class } => {
                reply(DdmReply::Dimensions(self.interaction_dimensions(class)?.into_iter().collect()))
            }
            D::CreateRegion { dimensions } => reply(DdmReply::Region(self.create_region(h, &dimensions)?)),
            D::CommitRegionModifications { regions } => {
                for r in &regions {
                    self.own_region(h, *r)?;
                }
                for r in regions {
                    if let Some(region) = self.ddm.region_mut(r) {
                        region.committed = region.pending.clone();
                    }
                }
                Ok(A::Done)
            }
            D::DeleteRegion { region } => {
                self.own_region(h, region)?;
                if self.ddm.in_use(region) {
                    return Err(RtiError::RegionInUseForUpdateOrSubscription { region });
                }
                if let Some(slot) = region.0.checked_sub(1).and_then(|i| self.ddm.regions.get_mut(i as usize))
                {
                    *slot = None;
                }
                Ok(A::Done)
            }
            D::SetRangeBounds { region, dimension, bounds } => {
                let bound = self.dimension(dimension)?.upper_bound;
                let r = self.own_region(h, region)?;
                if !r.pending.contains_key(&dimension) {
                    return Err(RtiError::RegionDoesNotContainSpecifiedDimension { region, dimension });
                }
                if bounds.lower >= bounds.upper || bounds.upper > bound {
                    let RangeBounds { lower, upper } = bounds;
                    return Err(RtiError::InvalidRangeBound { dimension, lower, upper, bound });
                }
                if let Some(r) = self.ddm.region_mut(region) {
                    r.pending.insert(dimension, bounds);
                }
                Ok(A::Done)
            }
            D::GetRangeBounds { region, dimension } => {
                let r = self.own_region(h, region)?;
                let b = r.pending.get(&dimension).copied();
                let b = b.ok_or(RtiError::RegionDoesNotContainSpecifiedDimension { region, dimension })?;
                reply(DdmReply::Range(b))
            }
            D::GetDimensionHandleSet { region } => {
                let r = self.ddm.region(region).ok_or(RtiError::InvalidRegion { region })?;
                reply(DdmReply::Dimensions(r.pending.keys().copied().collect()))
            }
            D::RegisterObjectInstanceWithRegions { class, name, pairs } => {
                self.check_pairs(h, class, &pairs)?;
                let published = self.fed(h)?.published.get(&class.0).cloned().unwrap_or_default();
                if let Some(a) =
                    pairs.iter().flat_map(|(a, _)| a).find(|a| published.binary_search(a).is_err())
                {
                    if published.is_empty() {
                        return Err(RtiError::ObjectClassNotPublished { class });
                    }
                    return Err(RtiError::AttributeNotPublished { class, attribute: *a });
                }
                let object = self.register(out, h, class, name)?;
                self.associate(object, &pairs, true);
                Ok(A::Object(object))
            }
            D::AssociateRegionsForUpdates { object, pairs } => {
                let class = self.known_class(h, object)?;
                self.check_pairs(h, class, &pairs)?;
                self.associate(object, &pairs, true);
                Ok(A::Done)
            }
            D::UnassociateRegionsForUpdates { object, pairs } => {
                let class = self.known_class(h, object)?;
                self.check_owned_regions(h, class, &pairs)?;
                self.associate(object, &pairs, false);
                Ok(A::Done)
            }
            D::SubscribeObjectClassAttributesWithRegions { class, pairs } => {
                self.check_pairs(h, class, &pairs)?;
                self.subscribe_with_regions(h, class, &pairs, true)?;
                self.discover_existing(out, h);
                Ok(A::Done)
            }
            D::UnsubscribeObjectClassAttributesWithRegions { class, pairs } => {
                self.check_owned_regions(h, class, &pairs)?;
                self.subscribe_with_regions(h, class, &pairs, false)?;
                Ok(A::Done)
            }
            D::SubscribeInteractionClassWithRegions { class, regions } => {
                let dims = self.interaction_dimensions(class)?;
                self.check_regions(h, &regions, &dims)?;
                let plain = self.fed(h)?.subscribed_interactions.contains(&class.0);
                let set = self
                    .ddm
                    .interaction_subs
                    .entry((h, class.0))
                    .or_insert_with(|| RegionSet { default: plain, ..RegionSet::default() });
                set.regions.extend(regions);
                self.fed_mut(h)?.subscribed_interactions.insert(class.0);
                Ok(A::Done)
            }
            D::UnsubscribeInteractionClassWithRegions { class, regions } => {
                self.tables.interaction(class)?;
                for r in &regions {
                    self.own_region(h, *r)?;
                }
                let key = (h, class.0);
                if let Some(set) = self.ddm.interaction_subs.get_mut(&key) {
                    set.regions.retain(|r| !regions.contains(r));
                    if set.regions.is_empty() {
                        let plain = set.default;
                        self.ddm.interaction_subs.remove(&key);
                        if !plain {
                            self.fed_mut(h)?.subscribed_interactions.remove(&class.0);
                        }
                    }
                }
                Ok(A::Done)
            }
            D::SendInteractionWithRegions { class, parameters, regions, tag, time } => {
                let dims = self.interaction_dimensions(class)?;
                self.check_regions(h, &regions, &dims)?;
                let regions: BTreeSet<RegionHandle> = regions.into_iter().collect();
                self.send_interaction(out, h, class, parameters, tag, time, &regions)?;
                Ok(A::Done)
            }
            D::RequestAttributeValueUpdateWithRegions { class, pairs, tag } => {
                self.check_pairs(h, class, &pairs)?;
                self.request_update_in_regions(out, h, class, &pairs, tag);
                Ok(A::Done)
            }
        }
    }

    fn dimension(&self, dimension: DimensionHandle) -> Result<&DimensionInfo, RtiError> {
        self.ddm.dims.get(dimension.0 as usize).ok_or(RtiError::InvalidDimensionHandle { dimension })
    }

    fn dimensions_named(&self, names: &[String]) -> BTreeSet<DimensionHandle> {
        names
            .iter()
            .filter_map(|n| self.ddm.dims.iter().position(|d| &d.name == n))
            .map(|i| DimensionHandle(i as u32))
            .collect()
    }

    /// The dimensions the FOM gives `attribute` where it is declared (at `class` or above).
    pub(crate) fn attribute_dimensions(
        &self,
        class: ObjectClassHandle,
        attribute: AttributeHandle,
    ) -> Result<BTreeSet<DimensionHandle>, RtiError> {
        self.tables.check_attributes(class, &[attribute])?;
        let name = self.tables.attributes.get(attribute.0 as usize).map(|a| a.name.as_str()).unwrap_or("");
        let mut cur = Some(class.0);
        while let Some(c) = cur {
            let declared = self.model.object_classes.get(c as usize).and_then(|oc| {
                oc.attributes.iter().find(|a| a.name == name).map(|a| self.dimensions_named(&a.dimensions))
            });
            if let Some(dims) = declared {
                return Ok(dims);
            }
            cur = self.tables.classes.get(c as usize).and_then(|i| i.parent).filter(|p| *p != c);
        }
        Ok(BTreeSet::new())
    }

    pub(crate) fn interaction_dimensions(
        &self,
        class: InteractionClassHandle,
    ) -> Result<BTreeSet<DimensionHandle>, RtiError> {
        self.tables.interaction(class)?;
        let declared = self.model.interaction_classes.get(class.0 as usize).map(|c| c.dimensions.as_slice());
        Ok(self.dimensions_named(declared.unwrap_or(&[])))
    }

    fn create_region(
        &mut self,
        h: FederateHandle,
        dims: &[DimensionHandle],
    ) -> Result<RegionHandle, RtiError> {
        let mut ranges = std::collections::BTreeMap::new();
        for d in dims {
            let info = self.dimension(*d)?;
            let whole = RangeBounds { lower: 0, upper: info.upper_bound };
            ranges.insert(*d, info.default_range.unwrap_or(whole));
        }
        self.ddm.regions.push(Some(Region { owner: h, committed: ranges.clone(), pending: ranges }));
        Ok(RegionHandle(self.ddm.regions.len() as u64))
    }

    /// The region, if it exists and `h` created it.
    fn own_region(&self, h: FederateHandle, region: RegionHandle) -> Result<&Region, RtiError> {
        let r = self.ddm.region(region).ok_or(RtiError::InvalidRegion { region })?;
        if r.owner != h {
            return Err(RtiError::RegionNotCreatedByThisFederate { region });
        }
        Ok(r)
    }

    /// Every region exists, is `h`'s, and uses only dimensions in `available`.
    fn check_regions(
        &self,
        h: FederateHandle,
        regions: &[RegionHandle],
        available: &BTreeSet<DimensionHandle>,
    ) -> Result<(), RtiError> {
        for &region in regions {
            let r = self.own_region(h, region)?;
            if let Some(&dimension) = r.committed.keys().find(|d| !available.contains(d)) {
                return Err(RtiError::InvalidRegionContext { region, dimension });
            }
        }
        Ok(())
    }

    /// Attributes defined at `class`, regions `h`'s and fit for each attribute.
    fn check_pairs(
        &self,
        h: FederateHandle,
        class: ObjectClassHandle,
        pairs: &AttributeRegions,
    ) -> Result<(), RtiError> {
        for (attrs, regions) in pairs {
            for a in attrs {
                let dims = self.attribute_dimensions(class, *a)?;
                self.check_regions(h, regions, &dims)?;
            }
        }
        Ok(())
    }

    /// As `check_pairs` without the context check (for taking regions away).
    fn check_owned_regions(
        &self,
        h: FederateHandle,
        class: ObjectClassHandle,
        pairs: &AttributeRegions,
    ) -> Result<(), RtiError> {
        for (attrs, regions) in pairs {
            self.tables.check_attributes(class, attrs)?;
            for r in regions {
                self.own_region(h, *r)?;
            }
        }
        Ok(())
    }

    fn associate(&mut self, object: ObjectInstanceHandle, pairs: &AttributeRegions, on: bool) {
        for (attrs, regions) in pairs {
            for a in attrs {
                let key = (object.0, *a);
                if on {
                    self.ddm.updates.entry(key).or_default().extend(regions.iter().copied());
                } else if let Some(set) = self.ddm.updates.get_mut(&key) {
                    set.retain(|r| !regions.contains(r));
                }
                if self.ddm.updates.get(&key).is_some_and(BTreeSet::is_empty) {
                    self.ddm.updates.remove(&key);
                }
            }
        }
    }

    fn subscribe_with_regions(
        &mut self,
        h: FederateHandle,
        class: ObjectClassHandle,
        pairs: &AttributeRegions,
        on: bool,
    ) -> Result<(), RtiError> {
        for (attrs, regions) in pairs {
            for &a in attrs {
                let key = (h, class.0, a);
                let subscribed =
                    self.fed(h)?.subscribed.get(&class.0).is_some_and(|s| s.binary_search(&a).is_ok());
                if on && regions.is_empty() {
                    // No regions: the default region, as a plain subscription.
                    if let Some(set) = self.ddm.object_subs.get_mut(&key) {
                        set.default = true;
                    }
                    edit_attribute(&mut self.fed_mut(h)?.subscribed, class.0, a, true);
                    continue;
                }
                if on {
                    let set = self
                        .ddm
                        .object_subs
                        .entry(key)
                        .or_insert_with(|| RegionSet { default: subscribed, ..RegionSet::default() });
                    set.regions.extend(regions.iter().copied());
                    edit_attribute(&mut self.fed_mut(h)?.subscribed, class.0, a, true);
                    continue;
                }
                let Some(set) = self.ddm.object_subs.get_mut(&key) else { continue };
                set.regions.retain(|r| !regions.contains(r));
                if set.regions.is_empty() {
                    let plain = set.default;
                    self.ddm.object_subs.remove(&key);
                    if !plain {
                        edit_attribute(&mut self.fed_mut(h)?.subscribed, class.0, a, false);
                    }
                }
            }
        }
        Ok(())
    }

    /// Follows a plain (un)subscription of `attrs` (empty: all) at `class`: the default
    /// region joins or leaves the attributes' region sets; an attribute still subscribed
    /// with regions stays subscribed after a plain unsubscribe.
    pub(crate) fn plain_subscription_changed(
        &mut self,
        h: FederateHandle,
        class: u32,
        attrs: &[AttributeHandle],
        on: bool,
    ) {
        let keys: Vec<_> = self
            .ddm
            .object_subs
            .range((h, class, AttributeHandle(0))..=(h, class, AttributeHandle(u32::MAX)))
            .map(|(k, _)| *k)
            .filter(|(_, _, a)| attrs.is_empty() || attrs.contains(a))
            .collect();
        for key in keys {
            let Some(set) = self.ddm.object_subs.get_mut(&key) else { continue };
            set.default = on;
            if set.regions.is_empty() {
                self.ddm.object_subs.remove(&key);
            } else if !on && let Ok(f) = self.fed_mut(h) {
                edit_attribute(&mut f.subscribed, class, key.2, true);
            }
        }
    }

    /// As `plain_subscription_changed` for an interaction class.
    pub(crate) fn plain_interaction_subscription_changed(&mut self, h: FederateHandle, class: u32, on: bool) {
        let Some(set) = self.ddm.interaction_subs.get_mut(&(h, class)) else { return };
        set.default = on;
        if !on && let Ok(f) = self.fed_mut(h) {
            f.subscribed_interactions.insert(class);
        }
    }

    /// Whether an interaction sent in `regions` (empty: the default region) reaches `f`,
    /// which subscribes to it at `class`.
    pub(crate) fn interaction_passes(
        &self,
        f: FederateHandle,
        class: u32,
        regions: &BTreeSet<RegionHandle>,
    ) -> bool {
        self.ddm.passes(self.ddm.interaction_subs.get(&(f, class)), Some(regions), &self.ddm.dims)
    }

    /// The subscribed attributes of `sub` that an update of `object` reaches `f` with.
    pub(crate) fn attributes_in_regions(
        &self,
        f: FederateHandle,
        class: u32,
        object: ObjectInstanceHandle,
        sub: &[AttributeHandle],
    ) -> Vec<AttributeHandle> {
        sub.iter()
            .copied()
            .filter(|a| self.ddm.attribute_passes(f, class, object.0, *a, &self.ddm.dims))
            .collect()
    }

    fn request_update_in_regions(
        &mut self,
        out: &mut Outbox,
        h: FederateHandle,
        class: ObjectClassHandle,
        pairs: &AttributeRegions,
        tag: Bytes,
    ) {
        let mut asks: Vec<(FederateHandle, ObjectInstanceHandle, Vec<AttributeHandle>)> = Vec::new();
        for o in self.objects.iter().flatten() {
            if !self.tables.is_subclass_or_same(o.class, class.0) {
                continue;
            }
            for (attrs, regions) in pairs {
                let wanted = RegionSet { regions: regions.iter().copied().collect(), ..RegionSet::default() };
                for &a in attrs {
                    let Some(owner) = o.owner(a).filter(|w| *w != h) else { continue };
                    let sub = (!regions.is_empty()).then_some(&wanted);
                    if !self.ddm.passes(sub, self.ddm.updates.get(&(o.handle.0, a)), &self.ddm.dims) {
                        continue;
                    }
                    match asks.iter_mut().find(|(w, ob, _)| *w == owner && *ob == o.handle) {
                        Some((_, _, list)) if !list.contains(&a) => list.push(a),
                        Some(_) => {}
                        None => asks.push((owner, o.handle, vec![a])),
                    }
                }
            }
        }
        asks.sort_by_key(|(w, o, _)| (*w, *o));
        for (owner, object, attributes) in asks {
            let cb = Callback::ProvideAttributeValueUpdate { object, attributes, tag: tag.clone() };
            self.send_to(out, owner, cb);
        }
    }
}

/// Adds or removes one attribute of a federate's per-class attribute sets.
fn edit_attribute(
    map: &mut std::collections::BTreeMap<u32, Vec<AttributeHandle>>,
    class: u32,
    a: AttributeHandle,
    on: bool,
) {
    let set = map.entry(class).or_default();
    match (set.binary_search(&a), on) {
        (Err(i), true) => set.insert(i, a),
        (Ok(i), false) => {
            set.remove(i);
        }
        _ => {}
    }
    if set.is_empty() {
        map.remove(&class);
    }
}
