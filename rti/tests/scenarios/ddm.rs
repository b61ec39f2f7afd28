//! Data distribution management through both transports: regions over the FOM's
//! dimensions, and reflections and interactions filtered by region overlap.

use cb3a_rti::*;

use crate::util::*;

/// Vehicle.position has dimensions X and Lane, Vehicle.name none; Ping has X.
/// X: [0, 1000), default the whole range. Lane: [0, 4), excluded by default.
pub const DDM_FOM_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification><name>ddm-test</name><type>FOM</type><version>1</version></modelIdentification>
  <objects>
    <objectClass><name>HLAobjectRoot</name>
      <objectClass><name>Vehicle</name><sharing>PublishSubscribe</sharing>
        <attribute><name>position</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><dimensions><dimension>X</dimension><dimension>Lane</dimension></dimensions><transportation>HLAreliable</transportation><order>Receive</order></attribute>
        <attribute><name>name</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>Receive</order></attribute>
      </objectClass>
    </objectClass>
  </objects>
  <interactions>
    <interactionClass><name>HLAinteractionRoot</name>
      <interactionClass><name>Ping</name><sharing>PublishSubscribe</sharing><dimensions><dimension>X</dimension></dimensions><transportation>HLAreliable</transportation><order>Receive</order>
        <parameter><name>seq</name><dataType>HLAopaqueData</dataType></parameter>
      </interactionClass>
    </interactionClass>
  </interactions>
  <dimensions>
    <dimension><name>X</name><dataType>HLAinteger32BE</dataType><upperBound>1000</upperBound><normalization>linear (x, 0, 1000)</normalization><value>[0..1000)</value></dimension>
    <dimension><name>Lane</name><dataType>HLAinteger32BE</dataType><upperBound>4</upperBound><normalization>linear (lane, 0, 3)</normalization><value>Excluded</value></dimension>
  </dimensions>
</objectModel>
"#;

pub struct DdmHandles {
    pub vehicle: ObjectClassHandle,
    pub position: AttributeHandle,
    pub name: AttributeHandle,
    pub ping: InteractionClassHandle,
    pub seq: ParameterHandle,
    pub x: DimensionHandle,
    pub lane: DimensionHandle,
}

pub fn ddm_handles(rti: &mut RtiAmbassador) -> DdmHandles {
    let vehicle = rti.get_object_class_handle("Vehicle").unwrap();
    let ping = rti.get_interaction_class_handle("Ping").unwrap();
    DdmHandles {
        vehicle,
        position: rti.get_attribute_handle(vehicle, "position").unwrap(),
        name: rti.get_attribute_handle(vehicle, "name").unwrap(),
        ping,
        seq: rti.get_parameter_handle(ping, "seq").unwrap(),
        x: rti.get_dimension_handle("X").unwrap(),
        lane: rti.get_dimension_handle("Lane").unwrap(),
    }
}

/// A federation of the DDM FOM (created from XML on either transport).
pub fn create_ddm(ep: &Endpoint, name: &str) {
    let mut a = RtiAmbassador::connect(ep).unwrap();
    a.create_federation_execution(name, &[FomModule::new("ddm-test.xml", DDM_FOM_XML)]).unwrap();
}

/// A committed region on X only.
pub fn x_region(rti: &mut RtiAmbassador, h: &DdmHandles, lower: u64, upper: u64) -> RegionHandle {
    let r = rti.create_region(&[h.x]).unwrap();
    rti.set_range_bounds(r, h.x, RangeBounds::new(lower, upper)).unwrap();
    rti.commit_region_modifications(&[r]).unwrap();
    r
}

fn reflected(f: &Fed, object: ObjectInstanceHandle) -> usize {
    f.got
        .iter()
        .filter(|c| matches!(c, Callback::ReflectAttributeValues { object: o, .. } if *o == object))
        .count()
}

fn received(f: &Fed, tag: &[u8]) -> bool {
    f.got.iter().any(|c| matches!(c, Callback::ReceiveInteraction { tag: t, .. } if &t[..] == tag))
}

/// Dimensions as the FOM declares them, and every wrong-state region call.
pub fn ddm_regions_and_errors(ep: &Endpoint) {
    create_ddm(ep, "ddm-regions");
    let mut a = Fed::join(ep, "ddm-regions", "a");
    let mut b = Fed::join(ep, "ddm-regions", "b");
    let h = ddm_handles(&mut a.rti);
    let r = &mut a.rti;
    assert_eq!(r.get_dimension_name(h.x).unwrap(), "X");
    assert_eq!(r.get_dimension_upper_bound(h.x).unwrap(), 1000);
    assert_eq!(r.get_dimension_upper_bound(h.lane).unwrap(), 4);
    assert_eq!(r.get_dimension_handle("Z").unwrap_err().hla_name(), "NameNotFound");
    let bad = DimensionHandle(999);
    assert_eq!(r.get_dimension_upper_bound(bad).unwrap_err().hla_name(), "InvalidDimensionHandle");
    let mut both = vec![h.x, h.lane];
    both.sort();
    assert_eq!(r.get_available_dimensions_for_class_attribute(h.vehicle, h.position).unwrap(), both);
    assert!(r.get_available_dimensions_for_class_attribute(h.vehicle, h.name).unwrap().is_empty());
    assert_eq!(r.get_available_dimensions_for_interaction_class(h.ping).unwrap(), vec![h.x]);
    let e = r.get_available_dimensions_for_class_attribute(h.vehicle, AttributeHandle(777)).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotDefined");

    assert_eq!(r.create_region(&[bad]).unwrap_err().hla_name(), "InvalidDimensionHandle");
    let reg = r.create_region(&[h.x]).unwrap();
    // A new region has the FOM's default range.
    assert_eq!(r.get_range_bounds(reg, h.x).unwrap(), RangeBounds::new(0, 1000));
    assert_eq!(r.get_dimension_handle_set(reg).unwrap(), vec![h.x]);
    let e = r.set_range_bounds(reg, h.x, RangeBounds::new(5, 5)).unwrap_err();
    assert_eq!(e, RtiError::InvalidRangeBound { dimension: h.x, lower: 5, upper: 5, bound: 1000 });
    let e = r.set_range_bounds(reg, h.x, RangeBounds::new(0, 1001)).unwrap_err();
    assert_eq!(e.hla_name(), "InvalidRangeBound");
    let e = r.set_range_bounds(reg, h.lane, RangeBounds::new(0, 1)).unwrap_err();
    assert_eq!(e, RtiError::RegionDoesNotContainSpecifiedDimension { region: reg, dimension: h.lane });
    r.set_range_bounds(reg, h.x, RangeBounds::new(10, 20)).unwrap();
    assert_eq!(r.get_range_bounds(reg, h.x).unwrap(), RangeBounds::new(10, 20));
    r.commit_region_modifications(&[reg]).unwrap();
    let nowhere = RegionHandle(4242);
    assert_eq!(
        r.commit_region_modifications(&[nowhere]).unwrap_err(),
        RtiError::InvalidRegion { region: nowhere }
    );
    assert_eq!(r.delete_region(nowhere).unwrap_err().hla_name(), "InvalidRegion");

    // Only the creator may use or change a region.
    let e = b.rti.set_range_bounds(reg, h.x, RangeBounds::new(0, 1)).unwrap_err();
    assert_eq!(e, RtiError::RegionNotCreatedByThisFederate { region: reg });
    let e =
        b.rti.subscribe_object_class_attributes_with_regions(h.vehicle, vec![(vec![h.position], vec![reg])]);
    assert_eq!(e.unwrap_err().hla_name(), "RegionNotCreatedByThisFederate");
    assert_eq!(b.rti.delete_region(reg).unwrap_err().hla_name(), "RegionNotCreatedByThisFederate");

    // `name` has no dimensions: a region on X is the wrong context for it.
    let r = &mut a.rti;
    let e = r
        .subscribe_object_class_attributes_with_regions(h.vehicle, vec![(vec![h.name], vec![reg])])
        .unwrap_err();
    assert_eq!(e, RtiError::InvalidRegionContext { region: reg, dimension: h.x });
    r.publish_object_class_attributes(h.vehicle, &[h.position, h.name]).unwrap();
    let e = r
        .register_object_instance_with_regions(h.vehicle, vec![(vec![h.name], vec![reg])], None)
        .unwrap_err();
    assert_eq!(e.hla_name(), "InvalidRegionContext");
    let lane_only = r.create_region(&[h.lane]).unwrap();
    r.publish_interaction_class(h.ping).unwrap();
    let e = r
        .send_interaction_with_regions(h.ping, vec![(h.seq, bytes(b"1"))], &[lane_only], b"", None)
        .unwrap_err();
    assert_eq!(e, RtiError::InvalidRegionContext { region: lane_only, dimension: h.lane });
    let e = r.subscribe_interaction_class_with_regions(h.ping, &[lane_only]).unwrap_err();
    assert_eq!(e.hla_name(), "InvalidRegionContext");
    let e = r.associate_regions_for_updates(ObjectInstanceHandle(999), vec![(vec![h.position], vec![reg])]);
    assert_eq!(e.unwrap_err().hla_name(), "ObjectInstanceNotKnown");

    // A region in use cannot be deleted; once released it can, and is gone.
    r.subscribe_object_class_attributes_with_regions(h.vehicle, vec![(vec![h.position], vec![reg])]).unwrap();
    assert_eq!(
        r.delete_region(reg).unwrap_err(),
        RtiError::RegionInUseForUpdateOrSubscription { region: reg }
    );
    r.unsubscribe_object_class_attributes_with_regions(h.vehicle, vec![(vec![h.position], vec![reg])])
        .unwrap();
    r.delete_region(reg).unwrap();
    assert_eq!(r.get_range_bounds(reg, h.x).unwrap_err().hla_name(), "InvalidRegion");
    r.delete_region(lane_only).unwrap();
    a.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    b.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
}

/// A subscriber with regions gets a reflection only if some update region overlaps some
/// subscription region; no region is the default region, which covers everything.
pub fn ddm_filters_reflections(ep: &Endpoint) {
    create_ddm(ep, "ddm-reflect");
    let mut p = Fed::join(ep, "ddm-reflect", "producer");
    let mut s = Fed::join(ep, "ddm-reflect", "regional");
    let mut t = Fed::join(ep, "ddm-reflect", "plain");
    let h = ddm_handles(&mut p.rti);
    let sub = x_region(&mut s.rti, &h, 0, 100);
    s.rti
        .subscribe_object_class_attributes_with_regions(h.vehicle, vec![(vec![h.position], vec![sub])])
        .unwrap();
    t.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    p.rti.publish_object_class_attributes(h.vehicle, &[h.position, h.name]).unwrap();

    let near = x_region(&mut p.rti, &h, 50, 150);
    let inside = x_region(&mut p.rti, &h, 90, 95);
    let o1 = p
        .rti
        .register_object_instance_with_regions(h.vehicle, vec![(vec![h.position], vec![near])], None)
        .unwrap();
    // A plain object: its updates are in the default region and reach everyone.
    let marker = p.rti.register_object_instance(h.vehicle).unwrap();
    s.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == marker));
    let step = |p: &mut Fed, s: &mut Fed, t: &mut Fed, label: &[u8]| -> (usize, usize) {
        s.got.clear();
        t.got.clear();
        p.rti.update_attribute_values(o1, vec![(h.position, bytes(label))], label, None).unwrap();
        p.rti.update_attribute_values(marker, vec![(h.position, bytes(b"m"))], label, None).unwrap();
        p.rti.flush().unwrap();
        let is_marker = |c: &Callback| matches!(c, Callback::ReflectAttributeValues { object, tag, .. } if *object == marker && &tag[..] == label);
        let m = s.wait(is_marker);
        s.got.push(m);
        let m = t.wait(is_marker);
        t.got.push(m);
        (reflected(s, o1), reflected(t, o1))
    };
    assert_eq!(step(&mut p, &mut s, &mut t, b"overlap"), (1, 1), "[50,150) overlaps [0,100)");
    p.rti.set_range_bounds(near, h.x, RangeBounds::new(200, 300)).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"uncommitted"), (1, 1), "a change counts from its commit");
    p.rti.commit_region_modifications(&[near]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"moved"), (0, 1), "[200,300) misses [0,100)");
    p.rti.associate_regions_for_updates(o1, vec![(vec![h.position], vec![inside])]).unwrap();
    assert_eq!(
        step(&mut p, &mut s, &mut t, b"associated"),
        (1, 1),
        "one overlapping update region is enough"
    );
    p.rti.unassociate_regions_for_updates(o1, vec![(vec![h.position], vec![inside])]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"unassociated"), (0, 1));
    p.rti.unassociate_regions_for_updates(o1, vec![(vec![h.position], vec![near])]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"default"), (1, 1), "no update region: the default region");
    p.rti.associate_regions_for_updates(o1, vec![(vec![h.position], vec![near])]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"again"), (0, 1));
    // A plain subscription adds the default region to the regional one.
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"plain too"), (1, 1));
    s.rti.unsubscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"regions left"), (0, 1), "the region subscription stays");
    // Regions whose range is moved onto the update region start to match.
    s.rti.set_range_bounds(sub, h.x, RangeBounds::new(250, 260)).unwrap();
    s.rti.commit_region_modifications(&[sub]).unwrap();
    assert_eq!(step(&mut p, &mut s, &mut t, b"sub moved"), (1, 1));

    // Asking for values in regions reaches the owner only where they overlap.
    s.rti
        .request_attribute_value_update_with_regions(h.vehicle, vec![(vec![h.position], vec![sub])], b"ask")
        .unwrap();
    let ask =
        p.wait(|c| matches!(c, Callback::ProvideAttributeValueUpdate { tag, .. } if &tag[..] == b"ask"));
    let Callback::ProvideAttributeValueUpdate { object, .. } = ask else { unreachable!() };
    assert!(object == o1 || object == marker);

    // Unsubscribing the last region ends the subscription of that attribute.
    s.rti
        .unsubscribe_object_class_attributes_with_regions(h.vehicle, vec![(vec![h.position], vec![sub])])
        .unwrap();
    s.got.clear();
    p.rti.update_attribute_values(o1, vec![(h.position, bytes(b"x"))], b"after", None).unwrap();
    p.rti.flush().unwrap();
    t.wait(|c| matches!(c, Callback::ReflectAttributeValues { tag, .. } if &tag[..] == b"after"));
    s.rti.query_logical_time().unwrap();
    s.poll();
    assert_eq!(reflected(&s, o1), 0, "{:?}", s.got);
    // Deleting the object drops its associations, so the region can go.
    p.rti.delete_object_instance(o1, b"", None).unwrap();
    p.rti.delete_region(near).unwrap();
    for f in [&mut p, &mut s, &mut t] {
        f.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    }
}

/// Interactions sent with regions reach region subscribers only where they overlap.
pub fn ddm_filters_interactions(ep: &Endpoint) {
    create_ddm(ep, "ddm-interact");
    let mut p = Fed::join(ep, "ddm-interact", "sender");
    let mut s = Fed::join(ep, "ddm-interact", "regional");
    let mut t = Fed::join(ep, "ddm-interact", "plain");
    let h = ddm_handles(&mut p.rti);
    let sub = x_region(&mut s.rti, &h, 0, 100);
    s.rti.subscribe_interaction_class_with_regions(h.ping, &[sub]).unwrap();
    t.rti.subscribe_interaction_class(h.ping).unwrap();
    p.rti.publish_interaction_class(h.ping).unwrap();
    let far = x_region(&mut p.rti, &h, 500, 600);
    let near = x_region(&mut p.rti, &h, 99, 100);
    let send = |p: &mut Fed, s: &mut Fed, t: &mut Fed, regions: &[RegionHandle], tag: &[u8]| -> bool {
        s.got.clear();
        p.rti.send_interaction_with_regions(h.ping, vec![(h.seq, bytes(tag))], regions, tag, None).unwrap();
        // The marker goes in the default region: everyone subscribed gets it.
        p.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"m"))], b"marker", None).unwrap();
        p.rti.flush().unwrap();
        t.wait(|c| matches!(c, Callback::ReceiveInteraction { tag: g, .. } if &g[..] == tag));
        let m = s.wait(|c| matches!(c, Callback::ReceiveInteraction { tag, .. } if &tag[..] == b"marker"));
        s.got.push(m);
        received(s, tag)
    };
    assert!(!send(&mut p, &mut s, &mut t, &[far], b"far"), "[500,600) misses [0,100)");
    assert!(send(&mut p, &mut s, &mut t, &[near], b"near"));
    assert!(send(&mut p, &mut s, &mut t, &[far, near], b"either"), "one overlapping region is enough");
    assert!(send(&mut p, &mut s, &mut t, &[], b"default"), "no region: the default region");
    s.rti.unsubscribe_interaction_class_with_regions(h.ping, &[sub]).unwrap();
    s.rti.subscribe_interaction_class_with_regions(h.ping, &[sub]).unwrap();
    assert!(!send(&mut p, &mut s, &mut t, &[far], b"far again"));
    // A plain subscription on top covers everything.
    s.rti.subscribe_interaction_class(h.ping).unwrap();
    assert!(send(&mut p, &mut s, &mut t, &[far], b"plain"));
    // A resigned federate's regions go with it.
    s.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    let mut s2 = Fed::join(ep, "ddm-interact", "late");
    assert_eq!(s2.rti.delete_region(sub).unwrap_err().hla_name(), "InvalidRegion");
    s2.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    for f in [&mut p, &mut t] {
        f.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    }
}
