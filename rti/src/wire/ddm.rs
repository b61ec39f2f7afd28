//! DDM requests and replies <-> protobuf (client frame fields 140-159, response 120-124).

use super::pb;
use super::pb::client_frame::Body as B;
use super::pb::response::Result as R;
use crate::core::{DdmReply, DdmRequest};
use crate::types::{
    AttributeHandle, AttributeRegions, DimensionHandle, InteractionClassHandle, LogicalTime,
    ObjectClassHandle, ObjectInstanceHandle, ParameterHandle, RangeBounds, RegionHandle,
};

fn regions(v: &[RegionHandle]) -> Vec<u64> {
    v.iter().map(|r| r.0).collect()
}

fn regions_from(v: Vec<u64>) -> Vec<RegionHandle> {
    v.into_iter().map(RegionHandle).collect()
}

fn dims(v: &[DimensionHandle]) -> pb::DimensionList {
    pb::DimensionList { dimensions: v.iter().map(|d| d.0).collect() }
}

fn dims_from(l: pb::DimensionList) -> Vec<DimensionHandle> {
    l.dimensions.into_iter().map(DimensionHandle).collect()
}

fn pairs(p: AttributeRegions) -> Vec<pb::AttributeRegions> {
    p.into_iter()
        .map(|(a, r)| pb::AttributeRegions {
            attributes: a.iter().map(|a| a.0).collect(),
            regions: regions(&r),
        })
        .collect()
}

fn pairs_from(p: Vec<pb::AttributeRegions>) -> AttributeRegions {
    p.into_iter()
        .map(|x| (x.attributes.into_iter().map(AttributeHandle).collect(), regions_from(x.regions)))
        .collect()
}

fn range(b: RangeBounds) -> pb::Range {
    pb::Range { lower: b.lower, upper: b.upper }
}

fn range_from(r: Option<pb::Range>) -> RangeBounds {
    r.map_or(RangeBounds::new(0, 0), |r| RangeBounds::new(r.lower, r.upper))
}

pub(crate) fn ddm_to_pb(d: DdmRequest) -> B {
    use DdmRequest as D;
    match d {
        D::GetDimensionHandle { name } => B::GetDimensionHandle(name),
        D::GetDimensionName { dimension } => B::GetDimensionName(dimension.0),
        D::GetDimensionUpperBound { dimension } => B::GetDimensionUpperBound(dimension.0),
        D::GetAvailableDimensionsForClassAttribute { class, attribute } => {
            B::GetAvailableDimensionsForClassAttribute(pb::HandleInClass {
                class: class.0,
                handle: attribute.0,
            })
        }
        D::GetAvailableDimensionsForInteractionClass { class } => {
            B::GetAvailableDimensionsForInteractionClass(class.0)
        }
        D::CreateRegion { dimensions } => B::CreateRegion(dims(&dimensions)),
        D::CommitRegionModifications { regions: r } => {
            B::CommitRegionModifications(pb::RegionList { regions: regions(&r) })
        }
        D::DeleteRegion { region } => B::DeleteRegion(region.0),
        D::SetRangeBounds { region, dimension, bounds } => B::SetRangeBounds(pb::RegionRange {
            region: region.0,
            dimension: dimension.0,
            bounds: Some(range(bounds)),
        }),
        D::GetRangeBounds { region, dimension } => {
            B::GetRangeBounds(pb::RegionRange { region: region.0, dimension: dimension.0, bounds: None })
        }
        D::GetDimensionHandleSet { region } => B::GetDimensionHandleSet(region.0),
        D::RegisterObjectInstanceWithRegions { class, name, pairs: p } => {
            B::RegisterObjectInstanceWithRegions(pb::RegisterWithRegions {
                class: class.0,
                name,
                pairs: pairs(p),
            })
        }
        D::AssociateRegionsForUpdates { object, pairs: p } => {
            B::AssociateRegionsForUpdates(pb::ObjectRegions { object: object.0, pairs: pairs(p) })
        }
        D::UnassociateRegionsForUpdates { object, pairs: p } => {
            B::UnassociateRegionsForUpdates(pb::ObjectRegions { object: object.0, pairs: pairs(p) })
        }
        D::SubscribeObjectClassAttributesWithRegions { class, pairs: p } => {
            B::SubscribeObjectClassAttributesWithRegions(pb::ClassRegions {
                class: class.0,
                pairs: pairs(p),
                tag: Default::default(),
            })
        }
        D::UnsubscribeObjectClassAttributesWithRegions { class, pairs: p } => {
            B::UnsubscribeObjectClassAttributesWithRegions(pb::ClassRegions {
                class: class.0,
                pairs: pairs(p),
                tag: Default::default(),
            })
        }
        D::SubscribeInteractionClassWithRegions { class, regions: r } => {
            B::SubscribeInteractionClassWithRegions(pb::InteractionRegions {
                class: class.0,
                regions: regions(&r),
            })
        }
        D::UnsubscribeInteractionClassWithRegions { class, regions: r } => {
            B::UnsubscribeInteractionClassWithRegions(pb::InteractionRegions {
                class: class.0,
                regions: regions(&r),
            })
        }
        D::SendInteractionWithRegions { class, parameters, regions: r, tag, time } => {
            B::SendInteractionWithRegions(pb::SendWithRegions {
                interaction: Some(pb::SendInteraction {
                    class: class.0,
                    parameters: parameters
                        .into_iter()
                        .map(|(p, value)| pb::HandleValue { handle: p.0, value })
                        .collect(),
                    tag,
                    time: time.map(|t| t.0),
                }),
                regions: regions(&r),
            })
        }
        D::RequestAttributeValueUpdateWithRegions { class, pairs: p, tag } => {
            B::RequestAttributeValueUpdateWithRegions(pb::ClassRegions {
                class: class.0,
                pairs: pairs(p),
                tag,
            })
        }
    }
}

/// Decodes a DDM frame body; any other body is an error naming it.
pub(crate) fn ddm_from_pb(body: B) -> Result<DdmRequest, String> {
    use DdmRequest as D;
    Ok(match body {
        B::GetDimensionHandle(name) => D::GetDimensionHandle { name },
        B::GetDimensionName(d) => D::GetDimensionName { dimension: DimensionHandle(d) },
        B::GetDimensionUpperBound(d) => D::GetDimensionUpperBound { dimension: DimensionHandle(d) },
        B::GetAvailableDimensionsForClassAttribute(m) => D::GetAvailableDimensionsForClassAttribute {
            class: ObjectClassHandle(m.class),
            attribute: AttributeHandle(m.handle),
        },
        B::GetAvailableDimensionsForInteractionClass(c) => {
            D::GetAvailableDimensionsForInteractionClass { class: InteractionClassHandle(c) }
        }
        B::CreateRegion(l) => D::CreateRegion { dimensions: dims_from(l) },
        B::CommitRegionModifications(l) => D::CommitRegionModifications { regions: regions_from(l.regions) },
        B::DeleteRegion(r) => D::DeleteRegion { region: RegionHandle(r) },
        B::SetRangeBounds(m) => {
            let Some(bounds) = m.bounds else { return Err("set_range_bounds without bounds".into()) };
            D::SetRangeBounds {
                region: RegionHandle(m.region),
                dimension: DimensionHandle(m.dimension),
                bounds: range_from(Some(bounds)),
            }
        }
        B::GetRangeBounds(m) => {
            D::GetRangeBounds { region: RegionHandle(m.region), dimension: DimensionHandle(m.dimension) }
        }
        B::GetDimensionHandleSet(r) => D::GetDimensionHandleSet { region: RegionHandle(r) },
        B::RegisterObjectInstanceWithRegions(m) => D::RegisterObjectInstanceWithRegions {
            class: ObjectClassHandle(m.class),
            name: m.name,
            pairs: pairs_from(m.pairs),
        },
        B::AssociateRegionsForUpdates(m) => D::AssociateRegionsForUpdates {
            object: ObjectInstanceHandle(m.object),
            pairs: pairs_from(m.pairs),
        },
        B::UnassociateRegionsForUpdates(m) => D::UnassociateRegionsForUpdates {
            object: ObjectInstanceHandle(m.object),
            pairs: pairs_from(m.pairs),
        },
        B::SubscribeObjectClassAttributesWithRegions(m) => D::SubscribeObjectClassAttributesWithRegions {
            class: ObjectClassHandle(m.class),
            pairs: pairs_from(m.pairs),
        },
        B::UnsubscribeObjectClassAttributesWithRegions(m) => D::UnsubscribeObjectClassAttributesWithRegions {
            class: ObjectClassHandle(m.class),
            pairs: pairs_from(m.pairs),
        },
        B::SubscribeInteractionClassWithRegions(m) => D::SubscribeInteractionClassWithRegions {
            class: InteractionClassHandle(m.class),
            regions: regions_from(m.regions),
        },
        B::UnsubscribeInteractionClassWithRegions(m) => D::UnsubscribeInteractionClassWithRegions {
            class: InteractionClassHandle(m.class),
            regions: regions_from(m.regions),
        },
        B::SendInteractionWithRegions(m) => {
            let Some(i) = m.interaction else {
                return Err("send_interaction_with_regions without interaction".into());
            };
            D::SendInteractionWithRegions {
                class: InteractionClassHandle(i.class),
                parameters: i.parameters.into_iter().map(|p| (ParameterHandle(p.handle), p.value)).collect(),
                regions: regions_from(m.regions),
                tag: i.tag,
                time: i.time.map(LogicalTime),
            }
        }
        B::RequestAttributeValueUpdateWithRegions(m) => D::RequestAttributeValueUpdateWithRegions {
            class: ObjectClassHandle(m.class),
            pairs: pairs_from(m.pairs),
            tag: m.tag,
        },
        _ => return Err("not a DDM request".into()),
    })
}

pub(crate) fn ddm_reply_to_pb(r: DdmReply) -> R {
    match r {
        DdmReply::Dimension(d) => R::Dimension(d.0),
        DdmReply::Dimensions(v) => R::Dimensions(dims(&v)),
        DdmReply::UpperBound(b) => R::UpperBound(b),
        DdmReply::Region(r) => R::Region(r.0),
        DdmReply::Range(b) => R::RangeBounds(range(b)),
    }
}

/// The DDM reply a response carries, if it carries one.
pub(crate) fn ddm_reply_from_pb(r: R) -> Option<DdmReply> {
    Some(match r {
        R::Dimension(d) => DdmReply::Dimension(DimensionHandle(d)),
        R::Dimensions(l) => DdmReply::Dimensions(dims_from(l)),
        R::UpperBound(b) => DdmReply::UpperBound(b),
        R::Region(r) => DdmReply::Region(RegionHandle(r)),
        R::RangeBounds(b) => DdmReply::Range(range_from(Some(b))),
        _ => return None,
    })
}
