//! Regression scenarios for the defects of issue 10, run in process and over TCP.
//! Each failed before its fix.

use cb3a_rti::*;

use super::tm_federates;
use crate::util::*;

/// A federate with a pending NMR must not send a TSO message below the time its relaxed
/// request let others be granted: B is granted 10 because A's NMR(100) could not be
/// granted before 11, so A may not send anything stamped before 11 + lookahead.
pub fn nmr_send_respects_relaxed_bound(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "nmr-causal", &[1, 1]);
    let h = handles(&mut feds[0].rti);
    for f in feds.iter_mut() {
        f.rti.publish_interaction_class(h.event).unwrap();
        f.rti.subscribe_interaction_class(h.event).unwrap();
    }
    feds[0].rti.next_message_request(t(100)).unwrap();
    feds[1].rti.time_advance_request(t(10)).unwrap();
    feds[1].wait_grant(10);
    let e =
        feds[0].rti.send_interaction(h.event, vec![(h.data, bytes(b"late"))], b"", Some(t(1))).unwrap_err();
    assert_eq!(e.hla_name(), "InvalidLogicalTime", "{e}");
    let e =
        feds[0].rti.send_interaction(h.event, vec![(h.data, bytes(b"late"))], b"", Some(t(11))).unwrap_err();
    assert_eq!(e.hla_name(), "InvalidLogicalTime", "{e}");
    // At the promised bound (GALT of A = 11, + lookahead 1) the message is accepted, and
    // B receives it after its grant at 10, never below it.
    feds[0].rti.send_interaction(h.event, vec![(h.data, bytes(b"ok"))], b"", Some(t(12))).unwrap();
    feds[0].rti.flush().unwrap();
    feds[1].rti.next_message_request(t(100)).unwrap();
    let g = feds[1].wait(|c| matches!(c, Callback::TimeAdvanceGrant { .. }));
    let Callback::TimeAdvanceGrant { time } = g else { unreachable!() };
    assert_eq!(time, t(12));
    let rx: Vec<_> = feds[1]
        .got
        .iter()
        .filter_map(|c| match c {
            Callback::ReceiveInteraction { time, .. } => *time,
            _ => None,
        })
        .collect();
    assert_eq!(rx, vec![t(12)]);
}

/// Updates need ownership of every attribute sent, which needs publication: never-published
/// and unpublished attributes are refused, and so are deletes without the privilege.
pub fn update_and_delete_need_ownership(ep: &Endpoint) {
    create(ep, "own-enforced", FederationOptions::default());
    let mut p = Fed::join(ep, "own-enforced", "producer");
    let mut s = Fed::join(ep, "own-enforced", "subscriber");
    let h = handles(&mut p.rti);
    p.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position, h.name]).unwrap();
    let o = p.rti.register_object_instance(h.vehicle).unwrap();
    s.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == o));

    // `name` was never published, so it was never owned.
    let e = p.rti.update_attribute_values(o, vec![(h.name, bytes(b"n"))], b"", None).unwrap_err();
    assert_eq!(e, RtiError::AttributeNotOwned { object: o, attribute: h.name });
    let mixed = vec![(h.position, bytes(b"p")), (h.name, bytes(b"n"))];
    let e = p.rti.update_attribute_values(o, mixed, b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned", "a partly owned update is refused whole");
    let e = p.rti.update_attribute_values(o, vec![(h.altitude, bytes(b"a"))], b"", None).unwrap_err();
    assert_eq!(e, RtiError::AttributeNotDefined { class: h.vehicle, attribute: h.altitude });
    p.rti.update_attribute_values(o, vec![(h.position, bytes(b"p1"))], b"", None).unwrap();
    p.rti.flush().unwrap();
    let r = s.wait(|c| matches!(c, Callback::ReflectAttributeValues { .. }));
    assert!(
        matches!(r, Callback::ReflectAttributeValues { values, .. } if values == vec![(h.position, bytes(b"p1"))])
    );

    // A subscriber owns nothing.
    let e = s.rti.update_attribute_values(o, vec![(h.position, bytes(b"x"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    assert_eq!(s.rti.delete_object_instance(o, b"", None).unwrap_err().hla_name(), "DeletePrivilegeNotHeld");

    // Unpublishing the class gives up ownership: no more updates, no delete.
    p.rti.unpublish_object_class_attributes(h.vehicle, &[]).unwrap();
    let e = p.rti.update_attribute_values(o, vec![(h.position, bytes(b"p2"))], b"", None).unwrap_err();
    assert_eq!(e, RtiError::AttributeNotOwned { object: o, attribute: h.position });
    assert_eq!(p.rti.delete_object_instance(o, b"", None).unwrap_err().hla_name(), "DeletePrivilegeNotHeld");
    assert_eq!(p.rti.register_object_instance(h.vehicle).unwrap_err().hla_name(), "ObjectClassNotPublished");
    p.rti.flush().unwrap();
    s.rti.query_logical_time().unwrap();
    s.poll();
    assert!(
        !s.got.iter().any(|c| matches!(c, Callback::ReflectAttributeValues { .. })),
        "nothing refused was reflected: {:?}",
        s.got
    );
    // Nothing owned is left, so even NoAction may resign.
    p.rti.resign_federation_execution(ResignAction::NoAction).unwrap();
}

/// `federationSynchronized` goes to the point's set only.
pub fn synchronized_only_to_the_set(ep: &Endpoint) {
    create(ep, "sync-set", FederationOptions::default());
    let mut a = Fed::join(ep, "sync-set", "a");
    let mut b = Fed::join(ep, "sync-set", "b");
    let mut outsider = Fed::join(ep, "sync-set", "outsider");
    let set = [a.rti.federate_handle().unwrap(), b.rti.federate_handle().unwrap()];
    a.rti.register_federation_synchronization_point("pair", b"", Some(&set)).unwrap();
    for f in [&mut a, &mut b] {
        f.wait(|c| matches!(c, Callback::AnnounceSynchronizationPoint { label, .. } if label == "pair"));
        f.rti.synchronization_point_achieved("pair", true).unwrap();
    }
    for f in [&mut a, &mut b] {
        f.wait(|c| matches!(c, Callback::FederationSynchronized { label, .. } if label == "pair"));
    }
    let e = outsider.rti.synchronization_point_achieved("pair", true).unwrap_err();
    assert_eq!(e.hla_name(), "SynchronizationPointLabelNotAnnounced");
    // Anything the RTI sent the outsider has arrived by the time a later call returns.
    outsider.rti.query_logical_time().unwrap();
    outsider.poll();
    assert!(outsider.got.is_empty(), "the outsider saw the point: {:?}", outsider.got);
}

/// A failed update or send fails itself, on both transports, even after a run of
/// pipelined successes; the call after it is executed as usual.
pub fn errors_reported_by_the_failing_call(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "own-calls", &[10, 10]);
    let h = handles(&mut feds[0].rti);
    let (p, rest) = feds.split_first_mut().unwrap();
    let s = &mut rest[0];
    p.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    p.rti.publish_interaction_class(h.ping).unwrap();
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    s.rti.subscribe_interaction_class(h.ping).unwrap();
    let o = p.rti.register_object_instance(h.vehicle).unwrap();
    for i in 0..50u8 {
        p.rti.update_attribute_values(o, vec![(h.position, bytes(&[i]))], b"", None).unwrap();
    }
    let e = p.rti.update_attribute_values(o, vec![(h.name, bytes(b"n"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    // The next, unrelated call runs and reports its own outcome.
    p.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"after"))], b"", None).unwrap();
    let e = p.rti.send_interaction(h.event, vec![(h.data, bytes(b"x"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "InteractionClassNotPublished");
    assert_eq!(p.rti.query_logical_time().unwrap(), t(0));
    // A timestamp below the lookahead promise of a pending TAR fails on its call too.
    p.rti.time_advance_request(t(100)).unwrap();
    let e = p.rti.update_attribute_values(o, vec![(h.position, bytes(b"t"))], b"", Some(t(105))).unwrap_err();
    assert_eq!(e.hla_name(), "InvalidLogicalTime");
    p.rti.update_attribute_values(o, vec![(h.position, bytes(b"t"))], b"", Some(t(110))).unwrap();
    // Rights given up are refused at once, where a moment ago the same update was pipelined.
    p.rti.unpublish_object_class_attributes(h.vehicle, &[]).unwrap();
    let e = p.rti.update_attribute_values(o, vec![(h.position, bytes(b"z"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    p.rti.flush().unwrap();
    s.rti.time_advance_request(t(100)).unwrap();
    s.wait_grant(100);
    p.wait_grant(100);
    p.rti.time_advance_request(t(200)).unwrap();
    s.rti.time_advance_request(t(200)).unwrap();
    s.wait_grant(200);
    let reflected = s.got.iter().filter(|c| matches!(c, Callback::ReflectAttributeValues { .. })).count();
    let received = s.got.iter().filter(|c| matches!(c, Callback::ReceiveInteraction { .. })).count();
    assert_eq!((reflected, received), (51, 1), "every accepted message arrives, no refused one: {:?}", s.got);
}

/// A module that adds a ship and a hail to the test FOM.
const SHIPS_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification><name>ships</name><type>FOM</type><version>1</version></modelIdentification>
  <objects>
    <objectClass><name>HLAobjectRoot</name>
      <objectClass><name>Ship</name><sharing>PublishSubscribe</sharing>
        <attribute><name>hull</name><dataType>HLAopaqueData</dataType><updateType>Conditional</updateType><updateCondition>NA</updateCondition><ownership>NoTransfer</ownership><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>Receive</order></attribute>
      </objectClass>
    </objectClass>
  </objects>
  <interactions>
    <interactionClass><name>HLAinteractionRoot</name>
      <interactionClass><name>Hail</name><sharing>PublishSubscribe</sharing><transportation>HLAreliable</transportation><order>Receive</order>
        <parameter><name>words</name><dataType>HLAopaqueData</dataType></parameter>
      </interactionClass>
    </interactionClass>
  </interactions>
</objectModel>
"#;

/// Join keeps the federate type and merges additional FOM modules; a contradicting or
/// broken module is refused and the join does not happen.
pub fn join_keeps_type_and_takes_modules(ep: &Endpoint) {
    let mut a = Fed::connect(ep);
    a.rti.create_federation_execution("join-fom", &[FomModule::new("rti-test.xml", FOM_XML)]).unwrap();
    a.rti.join_federation_execution("a", "watcher", "join-fom").unwrap();
    let vehicle = a.rti.get_object_class_handle("Vehicle").unwrap();
    let position = a.rti.get_attribute_handle(vehicle, "position").unwrap();
    assert_eq!(a.rti.get_object_class_handle("Ship").unwrap_err().hla_name(), "NameNotFound");

    let mut b = Fed::connect(ep);
    let clash = FOM_XML.replace("<order>TimeStamp</order>", "<order>Receive</order>");
    let e = b
        .rti
        .join_federation_execution_with_modules(
            "b",
            "shipyard",
            "join-fom",
            &[FomModule::new("clash.xml", clash)],
        )
        .unwrap_err();
    assert_eq!(e.hla_name(), "InconsistentFDD", "{e}");
    let broken = FomModule::new("broken.xml", "<objectModel><objects>");
    let e = b.rti.join_federation_execution_with_modules("b", "shipyard", "join-fom", &[broken]).unwrap_err();
    assert_eq!(e.hla_name(), "ErrorReadingFDD", "{e}");
    let hb = b
        .rti
        .join_federation_execution_with_modules(
            "b",
            "shipyard",
            "join-fom",
            &[FomModule::new("ships.xml", SHIPS_XML)],
        )
        .unwrap();

    // What the module adds is there for every member; what existed keeps its handles.
    let ship = a.rti.get_object_class_handle("Ship").unwrap();
    assert_eq!(b.rti.get_object_class_handle("Ship").unwrap(), ship);
    assert_eq!(a.rti.get_object_class_handle("Vehicle").unwrap(), vehicle);
    assert_eq!(b.rti.get_attribute_handle(vehicle, "position").unwrap(), position);
    let hull = b.rti.get_attribute_handle(ship, "hull").unwrap();
    let hail = b.rti.get_interaction_class_handle("Hail").unwrap();
    let words = b.rti.get_parameter_handle(hail, "words").unwrap();
    b.rti.publish_object_class_attributes(ship, &[hull]).unwrap();
    b.rti.publish_interaction_class(hail).unwrap();
    a.rti.subscribe_object_class_attributes(ship, &[hull]).unwrap();
    a.rti.subscribe_interaction_class(hail).unwrap();
    let o = b.rti.register_object_instance(ship).unwrap();
    b.rti.update_attribute_values(o, vec![(hull, bytes(b"steel"))], b"", None).unwrap();
    b.rti.send_interaction(hail, vec![(words, bytes(b"ahoy"))], b"", None).unwrap();
    b.rti.flush().unwrap();
    a.wait(|c| matches!(c, Callback::ReflectAttributeValues { object, .. } if *object == o));
    a.wait(|c| matches!(c, Callback::ReceiveInteraction { class, .. } if *class == hail));

    // The type given at join is kept.
    let rti = backing(ep).expect("an RTI the test can look into");
    let kept = rti.with_core(|core| core.federate_type("join-fom", hb).map(str::to_string)).unwrap();
    assert_eq!(kept.as_deref(), Some("shipyard"));
}

/// Zero lookahead (1516-2010 8.1.1): after or while asking a TAR or NMR a federate may
/// only send strictly later, so zero-lookahead federates advance together by TAR too;
/// the Available forms let it send at its own time, and hold TAR-ers back accordingly.
pub fn zero_lookahead_tar_and_available_forms(ep: &Endpoint) {
    let mut z = tm_federates(ep, "zero-la", &[0, 0]);
    let h = handles(&mut z[0].rti);
    for f in z.iter_mut() {
        f.rti.publish_interaction_class(h.event).unwrap();
        f.rti.subscribe_interaction_class(h.event).unwrap();
    }
    for f in z.iter_mut() {
        f.rti.time_advance_request(t(5)).unwrap();
    }
    for f in z.iter_mut() {
        f.wait_grant(5);
    }
    let e = z[0].rti.send_interaction(h.event, vec![(h.data, bytes(b"x"))], b"", Some(t(5))).unwrap_err();
    assert_eq!(e.hla_name(), "InvalidLogicalTime", "{e}");
    z[0].rti.send_interaction(h.event, vec![(h.data, bytes(b"y"))], b"", Some(t(6))).unwrap();
    // After TARA, sending at the granted time is allowed, and a TAR to that time waits.
    z[0].rti.time_advance_request_available(t(8)).unwrap();
    z[1].rti.time_advance_request_available(t(8)).unwrap();
    z[0].wait_grant(8);
    z[1].wait_grant(8);
    z[0].rti.send_interaction(h.event, vec![(h.data, bytes(b"z"))], b"", Some(t(8))).unwrap();
    z[0].rti.flush().unwrap();
    z[1].rti.time_advance_request(t(8)).unwrap();
    z[0].rti.query_logical_time().unwrap();
    z[1].poll();
    assert!(z[1].grants().is_empty(), "TAR(8) must wait while the other may still send at 8");
    z[0].rti.time_advance_request(t(9)).unwrap();
    z[1].wait_grant(8);
    let at: Vec<i64> = z[1]
        .got
        .iter()
        .filter_map(|c| match c {
            Callback::ReceiveInteraction { time: Some(ts), .. } => Some(ts.0),
            _ => None,
        })
        .collect();
    assert_eq!(at, vec![6, 8]);
}
