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
