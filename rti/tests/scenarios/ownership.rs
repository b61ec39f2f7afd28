//! Ownership management per attribute, through both transports.

use cb3a_rti::*;

use crate::util::*;

fn notified(f: &mut Fed, o: ObjectInstanceHandle) -> Vec<AttributeHandle> {
    let cb = f.wait(
        |c| matches!(c, Callback::AttributeOwnershipAcquisitionNotification { object, .. } if *object == o),
    );
    let Callback::AttributeOwnershipAcquisitionNotification { attributes, .. } = cb else { unreachable!() };
    attributes
}

pub fn ownership_transfer(ep: &Endpoint) {
    create(ep, "own", FederationOptions::default());
    let mut p = Fed::join(ep, "own", "p");
    let mut q = Fed::join(ep, "own", "q");
    let mut outsider = Fed::join(ep, "own", "outsider");
    let h = handles(&mut p.rti);
    let hq = q.rti.federate_handle().unwrap();
    for f in [&mut p, &mut q] {
        f.rti.publish_object_class_attributes(h.vehicle, &[h.position, h.name]).unwrap();
    }
    q.rti.subscribe_object_class_attributes(h.vehicle, &[h.position, h.name]).unwrap();
    outsider.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let o = p.rti.register_object_instance(h.vehicle).unwrap();
    q.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == o));
    outsider.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == o));

    // Wrong-state calls.
    let e = outsider.rti.attribute_ownership_acquisition(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "ObjectClassNotPublished");
    let e = q.rti.attribute_ownership_acquisition(o, &[h.altitude], b"").unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotDefined");
    let e = q.rti.unconditional_attribute_ownership_divestiture(o, &[h.position]).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    let e = p.rti.attribute_ownership_acquisition(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "FederateOwnsAttributes");
    let e = q.rti.cancel_attribute_ownership_acquisition(o, &[h.position]).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeAcquisitionWasNotRequested");

    // Acquisition of an owned attribute asks the owner, who divests if wanted.
    q.rti.attribute_ownership_acquisition(o, &[h.position], b"mine").unwrap();
    let rq = p.wait(|c| matches!(c, Callback::RequestAttributeOwnershipRelease { .. }));
    assert_eq!(
        rq,
        Callback::RequestAttributeOwnershipRelease {
            object: o,
            attributes: vec![h.position],
            tag: bytes(b"mine")
        }
    );
    let e = q.rti.attribute_ownership_acquisition(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "AttributeAlreadyBeingAcquired");
    let e = q.rti.update_attribute_values(o, vec![(h.position, bytes(b"q"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned", "pending is not owned");
    p.rti.update_attribute_values(o, vec![(h.position, bytes(b"p"))], b"", None).unwrap();
    let given = p.rti.attribute_ownership_divestiture_if_wanted(o, &[h.position, h.name]).unwrap();
    assert_eq!(given, vec![h.position], "only what someone wants is divested");
    assert_eq!(notified(&mut q, o), vec![h.position]);
    // Updates follow the new ownership.
    q.rti.update_attribute_values(o, vec![(h.position, bytes(b"q1"))], b"", None).unwrap();
    let e = p.rti.update_attribute_values(o, vec![(h.position, bytes(b"p2"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    p.rti.update_attribute_values(o, vec![(h.name, bytes(b"n"))], b"", None).unwrap();
    assert!(q.rti.is_attribute_owned_by_federate(o, h.position).unwrap());
    assert!(!p.rti.is_attribute_owned_by_federate(o, h.position).unwrap());
    outsider.rti.query_attribute_ownership(o, h.position).unwrap();
    let inf = outsider.wait(|c| matches!(c, Callback::InformAttributeOwnership { .. }));
    assert_eq!(inf, Callback::InformAttributeOwnership { object: o, attribute: h.position, owner: Some(hq) });
    q.rti.flush().unwrap();
    outsider.wait(|c| {
        matches!(c, Callback::ReflectAttributeValues { producer, values, .. } if *producer == hq && values[0].1 == bytes(b"q1"))
    });

    // Unconditional divestiture leaves it unowned; acquisition if available takes it.
    p.rti.unconditional_attribute_ownership_divestiture(o, &[h.name]).unwrap();
    outsider.rti.query_attribute_ownership(o, h.name).unwrap();
    let inf = outsider.wait(|c| matches!(c, Callback::InformAttributeOwnership { .. }));
    assert_eq!(inf, Callback::InformAttributeOwnership { object: o, attribute: h.name, owner: None });
    q.rti.attribute_ownership_acquisition_if_available(o, &[h.name]).unwrap();
    assert_eq!(notified(&mut q, o), vec![h.name]);
    p.rti.attribute_ownership_acquisition_if_available(o, &[h.name]).unwrap();
    let un = p.wait(|c| matches!(c, Callback::AttributeOwnershipUnavailable { .. }));
    assert_eq!(un, Callback::AttributeOwnershipUnavailable { object: o, attributes: vec![h.name] });

    // Cancelling an acquisition.
    p.rti.attribute_ownership_acquisition(o, &[h.position], b"").unwrap();
    q.wait(|c| matches!(c, Callback::RequestAttributeOwnershipRelease { .. }));
    p.rti.cancel_attribute_ownership_acquisition(o, &[h.position]).unwrap();
    p.wait(|c| matches!(c, Callback::ConfirmAttributeOwnershipAcquisitionCancellation { .. }));
    assert!(q.rti.attribute_ownership_divestiture_if_wanted(o, &[h.position]).unwrap().is_empty());

    // Resign honours ownership: pending acquisitions block a plain resign; what a
    // resigning owner divests goes to the pending acquirer.
    p.rti.attribute_ownership_acquisition(o, &[h.position, h.name], b"").unwrap();
    let e = p.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap_err();
    assert_eq!(e.hla_name(), "OwnershipAcquisitionPending");
    assert_eq!(q.rti.delete_object_instance(o, b"", None).unwrap_err().hla_name(), "DeletePrivilegeNotHeld");
    let e = q.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap_err();
    assert_eq!(e.hla_name(), "FederateOwnsAttributes", "q owns attributes of an object it may not delete");
    q.rti.resign_federation_execution(ResignAction::UnconditionallyDivestAttributes).unwrap();
    let mut got = notified(&mut p, o);
    got.sort();
    assert_eq!(got, vec![h.position, h.name]);
    assert!(p.rti.is_attribute_owned_by_federate(o, h.position).unwrap());
}

/// Negotiated divestiture: offer, assumption request, acquisition, confirmation.
pub fn negotiated_divestiture(ep: &Endpoint) {
    create(ep, "own-neg", FederationOptions::default());
    let mut p = Fed::join(ep, "own-neg", "p");
    let mut q = Fed::join(ep, "own-neg", "q");
    let h = handles(&mut p.rti);
    for f in [&mut p, &mut q] {
        f.rti.publish_object_class_attributes(h.vehicle, &[h.position, h.name]).unwrap();
    }
    q.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let o = p.rti.register_object_instance(h.vehicle).unwrap();
    q.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == o));

    let e = p.rti.confirm_divestiture(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "AttributeDivestitureWasNotRequested");
    let e = q.rti.negotiated_attribute_ownership_divestiture(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    p.rti.negotiated_attribute_ownership_divestiture(o, &[h.position], b"take it").unwrap();
    let offer = q.wait(|c| matches!(c, Callback::RequestAttributeOwnershipAssumption { .. }));
    assert_eq!(
        offer,
        Callback::RequestAttributeOwnershipAssumption {
            object: o,
            attributes: vec![h.position],
            tag: bytes(b"take it")
        }
    );
    let e = p.rti.negotiated_attribute_ownership_divestiture(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "AttributeAlreadyBeingDivested");
    let e = p.rti.confirm_divestiture(o, &[h.position], b"").unwrap_err();
    assert_eq!(e.hla_name(), "NoAcquisitionPending");
    // Still the owner until it confirms.
    p.rti.update_attribute_values(o, vec![(h.position, bytes(b"p"))], b"", None).unwrap();
    q.rti.attribute_ownership_acquisition(o, &[h.position], b"").unwrap();
    let ask = p.wait(|c| matches!(c, Callback::RequestDivestitureConfirmation { .. }));
    assert_eq!(ask, Callback::RequestDivestitureConfirmation { object: o, attributes: vec![h.position] });
    p.rti.confirm_divestiture(o, &[h.position], b"").unwrap();
    let n = q.wait(|c| matches!(c, Callback::AttributeOwnershipAcquisitionNotification { .. }));
    assert!(
        matches!(n, Callback::AttributeOwnershipAcquisitionNotification { attributes, .. } if attributes == vec![h.position])
    );
    assert!(q.rti.is_attribute_owned_by_federate(o, h.position).unwrap());
    let e = p.rti.update_attribute_values(o, vec![(h.position, bytes(b"p"))], b"", None).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeNotOwned");
    // Cancel an offer.
    p.rti.negotiated_attribute_ownership_divestiture(o, &[h.name], b"").unwrap();
    p.rti.cancel_negotiated_attribute_ownership_divestiture(o, &[h.name]).unwrap();
    let e = p.rti.cancel_negotiated_attribute_ownership_divestiture(o, &[h.name]).unwrap_err();
    assert_eq!(e.hla_name(), "AttributeDivestitureWasNotRequested");
}
