//! Passive subscription, relevance advisories, local delete, order type changes and
//! ownership release denial, through both transports.

use cb3a_rti::*;

use super::tm_federates;
use crate::util::*;

/// Waits for a name reservation answer: every callback queued before it has arrived.
fn barrier(f: &mut Fed, name: &str) {
    f.rti.reserve_object_instance_name(name).unwrap();
    f.wait(|c| matches!(c, Callback::ObjectInstanceNameReservationSucceeded { name: n } if n == name));
}

fn count(f: &Fed, pred: impl Fn(&Callback) -> bool) -> usize {
    f.got.iter().filter(|c| pred(c)).count()
}

/// Registration and interaction advisories follow active subscribers only; attribute
/// relevance follows subscribers that know the object.
pub fn relevance_advisories(ep: &Endpoint) {
    create(ep, "advise", FederationOptions::default());
    let mut p = Fed::join(ep, "advise", "publisher");
    let mut s = Fed::join(ep, "advise", "subscriber");
    let h = handles(&mut p.rti);
    p.rti.publish_object_class_attributes(h.aircraft, &[h.position, h.altitude]).unwrap();
    p.rti.publish_interaction_class(h.ping).unwrap();
    // Switches start off: subscribing tells the publisher nothing.
    s.rti.subscribe_interaction_class(h.ping).unwrap();
    barrier(&mut p, "b0");
    assert!(p.got.is_empty(), "{:?}", p.got);
    s.rti.unsubscribe_interaction_class(h.ping).unwrap();

    p.rti.set_advisory_switch(AdvisorySwitch::ObjectClassRelevance, true).unwrap();
    p.rti.set_advisory_switch(AdvisorySwitch::InteractionRelevance, true).unwrap();
    s.rti.subscribe_object_class_attributes_passively(h.vehicle, &[h.position]).unwrap();
    s.rti.subscribe_interaction_class_passively(h.ping).unwrap();
    barrier(&mut p, "b1");
    assert!(p.got.is_empty(), "passive subscriptions are not relevance: {:?}", p.got);
    // An active subscription at a superclass makes registering Aircraft relevant.
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let start = p.wait(|c| matches!(c, Callback::StartRegistrationForObjectClass { .. }));
    assert_eq!(start, Callback::StartRegistrationForObjectClass { class: h.aircraft });
    s.rti.subscribe_interaction_class(h.ping).unwrap();
    let on = p.wait(|c| matches!(c, Callback::TurnInteractionsOn { .. }));
    assert_eq!(on, Callback::TurnInteractionsOn { class: h.ping });
    s.rti.unsubscribe_object_class_attributes(h.vehicle, &[]).unwrap();
    let stop = p.wait(|c| matches!(c, Callback::StopRegistrationForObjectClass { .. }));
    assert_eq!(stop, Callback::StopRegistrationForObjectClass { class: h.aircraft });
    // Told once per change, not on every call.
    s.rti.subscribe_interaction_class(h.ping).unwrap();
    barrier(&mut p, "b2");
    assert_eq!(count(&p, |c| matches!(c, Callback::TurnInteractionsOn { .. })), 0, "{:?}", p.got);
    // A resigned subscriber is no longer relevant.
    s.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    let off = p.wait(|c| matches!(c, Callback::TurnInteractionsOff { .. }));
    assert_eq!(off, Callback::TurnInteractionsOff { class: h.ping });

    // Attribute relevance: updates of what a knowing subscriber wants are on.
    let mut s = Fed::join(ep, "advise", "subscriber2");
    p.rti.set_advisory_switch(AdvisorySwitch::AttributeRelevance, true).unwrap();
    let obj = p.rti.register_object_instance(h.aircraft).unwrap();
    barrier(&mut p, "b3");
    assert_eq!(count(&p, |c| matches!(c, Callback::TurnUpdatesOnForObjectInstance { .. })), 0);
    s.rti.subscribe_object_class_attributes(h.aircraft, &[h.altitude]).unwrap();
    let on = p.wait(|c| matches!(c, Callback::TurnUpdatesOnForObjectInstance { .. }));
    assert_eq!(on, Callback::TurnUpdatesOnForObjectInstance { object: obj, attributes: vec![h.altitude] });
    s.rti.unsubscribe_object_class_attributes(h.aircraft, &[h.altitude]).unwrap();
    let off = p.wait(|c| matches!(c, Callback::TurnUpdatesOffForObjectInstance { .. }));
    assert_eq!(off, Callback::TurnUpdatesOffForObjectInstance { object: obj, attributes: vec![h.altitude] });
    p.rti.set_advisory_switch(AdvisorySwitch::AttributeRelevance, false).unwrap();
    s.rti.subscribe_object_class_attributes(h.aircraft, &[h.altitude]).unwrap();
    barrier(&mut p, "b4");
    assert_eq!(
        count(&p, |c| matches!(c, Callback::TurnUpdatesOnForObjectInstance { .. })),
        0,
        "switched off"
    );
}

/// A local delete forgets the object until its next update rediscovers it.
pub fn local_delete(ep: &Endpoint) {
    create(ep, "local-delete", FederationOptions::default());
    let mut p = Fed::join(ep, "local-delete", "owner");
    let mut s = Fed::join(ep, "local-delete", "watcher");
    let h = handles(&mut p.rti);
    p.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let obj = p.rti.register_object_instance(h.vehicle).unwrap();
    s.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    let e = p.rti.local_delete_object_instance(obj).unwrap_err();
    assert_eq!(e.hla_name(), "FederateOwnsAttributes");
    let e = s.rti.local_delete_object_instance(ObjectInstanceHandle(77)).unwrap_err();
    assert_eq!(e.hla_name(), "ObjectInstanceNotKnown");
    s.rti.local_delete_object_instance(obj).unwrap();
    assert_eq!(s.rti.get_object_instance_name(obj).unwrap_err().hla_name(), "ObjectInstanceNotKnown");
    assert_eq!(s.rti.local_delete_object_instance(obj).unwrap_err().hla_name(), "ObjectInstanceNotKnown");
    // The owner's next update: discovered again, then reflected.
    p.rti.update_attribute_values(obj, vec![(h.position, bytes(b"p"))], b"again", None).unwrap();
    p.rti.flush().unwrap();
    s.wait(|c| matches!(c, Callback::ReflectAttributeValues { tag, .. } if &tag[..] == b"again"));
    let discovered =
        count(&s, |c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == obj));
    assert_eq!(discovered, 1, "{:?}", s.got);
    assert!(s.rti.get_object_instance_name(obj).is_ok());
}

/// Order type changes decide how later updates and interactions are delivered.
pub fn order_type_changes(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "order-change", &[10, 10]);
    let h = handles(&mut feds[0].rti);
    let (p, s) = feds.split_at_mut(1);
    let (p, s) = (&mut p[0], &mut s[0]);
    p.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    p.rti.publish_interaction_class(h.event).unwrap();
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    s.rti.subscribe_interaction_class(h.event).unwrap();
    let obj = p.rti.register_object_instance(h.vehicle).unwrap();
    s.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    let e = s.rti.change_attribute_order_type(obj, &[h.position], OrderType::Receive).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    let e = s.rti.change_interaction_order_type(h.event, OrderType::Receive).unwrap_err();
    assert_eq!(e.hla_name(), "InteractionClassNotPublished");
    let e = p.rti.change_attribute_order_type(ObjectInstanceHandle(99), &[h.position], OrderType::Receive);
    assert_eq!(e.unwrap_err().hla_name(), "ObjectInstanceNotKnown");

    let round = |p: &mut Fed, s: &mut Fed, k: i64| -> (OrderType, OrderType) {
        s.got.clear();
        p.rti
            .update_attribute_values(obj, vec![(h.position, bytes(b"x"))], b"", Some(t(k * 100 + 20)))
            .unwrap();
        p.rti.send_interaction(h.event, vec![(h.data, bytes(b"e"))], b"", Some(t(k * 100 + 20))).unwrap();
        p.rti.flush().unwrap();
        p.rti.time_advance_request(t(k * 100 + 50)).unwrap();
        s.rti.time_advance_request(t(k * 100 + 50)).unwrap();
        p.wait_grant(k * 100 + 50);
        s.wait_grant(k * 100 + 50);
        let r = s.got.iter().find_map(|c| match c {
            Callback::ReflectAttributeValues { order, .. } => Some(*order),
            _ => None,
        });
        let i = s.got.iter().find_map(|c| match c {
            Callback::ReceiveInteraction { order, .. } => Some(*order),
            _ => None,
        });
        (r.unwrap(), i.unwrap())
    };
    assert_eq!(round(p, s, 0), (OrderType::TimeStamp, OrderType::TimeStamp), "the FOM's order");
    p.rti.change_attribute_order_type(obj, &[h.position], OrderType::Receive).unwrap();
    p.rti.change_interaction_order_type(h.event, OrderType::Receive).unwrap();
    assert_eq!(round(p, s, 1), (OrderType::Receive, OrderType::Receive));
    p.rti.change_attribute_order_type(obj, &[h.position], OrderType::TimeStamp).unwrap();
    assert_eq!(round(p, s, 2), (OrderType::TimeStamp, OrderType::Receive));
}

/// A denied release keeps the attribute with its owner; the acquisition stays pending.
pub fn release_denied(ep: &Endpoint) {
    create(ep, "deny", FederationOptions::default());
    let mut p = Fed::join(ep, "deny", "owner");
    let mut q = Fed::join(ep, "deny", "acquirer");
    let h = handles(&mut p.rti);
    p.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    q.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    q.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let obj = p.rti.register_object_instance(h.vehicle).unwrap();
    q.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    q.rti.attribute_ownership_acquisition(obj, &[h.position], b"mine?").unwrap();
    p.wait(|c| matches!(c, Callback::RequestAttributeOwnershipRelease { .. }));
    let e = q.rti.attribute_ownership_release_denied(obj, &[h.position]).unwrap_err();
    assert_eq!(e, RtiError::AttributeNotOwned { object: obj, attribute: h.position });
    p.rti.attribute_ownership_release_denied(obj, &[h.position]).unwrap();
    assert!(p.rti.is_attribute_owned_by_federate(obj, h.position).unwrap());
    p.rti.update_attribute_values(obj, vec![(h.position, bytes(b"still"))], b"", None).unwrap();
    // Still pending: the acquirer can cancel it (and is told so).
    q.rti.cancel_attribute_ownership_acquisition(obj, &[h.position]).unwrap();
    q.wait(|c| matches!(c, Callback::ConfirmAttributeOwnershipAcquisitionCancellation { .. }));
}
