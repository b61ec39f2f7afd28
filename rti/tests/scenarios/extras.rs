//! Object, time and support extras, through both transports.

use cb3a_rti::*;

use super::tm_federates;
use crate::util::*;

pub fn names_and_directives(ep: &Endpoint) {
    create(ep, "extras", FederationOptions::default());
    let mut a = Fed::join(ep, "extras", "alpha");
    let mut b = Fed::join(ep, "extras", "beta");
    let hb = b.rti.federate_handle().unwrap();
    assert_eq!(a.rti.get_federate_handle("beta").unwrap(), hb);
    assert_eq!(a.rti.get_federate_name(hb).unwrap(), "beta");
    assert_eq!(a.rti.get_federate_handle("gamma").unwrap_err().hla_name(), "NameNotFound");
    assert_eq!(a.rti.get_federate_name(FederateHandle(99)).unwrap_err().hla_name(), "InvalidFederateHandle");
    assert_eq!(a.rti.get_automatic_resign_directive().unwrap(), ResignAction::DeleteObjects);
    a.rti.set_automatic_resign_directive(ResignAction::UnconditionallyDivestAttributes).unwrap();
    assert_eq!(
        a.rti.get_automatic_resign_directive().unwrap(),
        ResignAction::UnconditionallyDivestAttributes
    );

    // A released name is free for others; releasing what one does not hold is refused.
    let h = handles(&mut a.rti);
    b.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    a.rti.reserve_object_instance_name("uav-9").unwrap();
    a.wait(|c| matches!(c, Callback::ObjectInstanceNameReservationSucceeded { .. }));
    let e = b.rti.release_object_instance_name("uav-9").unwrap_err();
    assert_eq!(e.hla_name(), "ObjectInstanceNameNotReserved");
    a.rti.release_object_instance_name("uav-9").unwrap();
    b.rti.reserve_object_instance_name("uav-9").unwrap();
    b.wait(|c| matches!(c, Callback::ObjectInstanceNameReservationSucceeded { name } if name == "uav-9"));
    b.rti.register_object_instance_with_name(h.vehicle, "uav-9").unwrap();
}

/// With asynchronous delivery a constrained federate gets receive-order messages at once.
pub fn asynchronous_delivery(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "async", &[10, 10]);
    let h = handles(&mut feds[0].rti);
    feds[1].rti.publish_interaction_class(h.ping).unwrap();
    feds[0].rti.subscribe_interaction_class(h.ping).unwrap();
    feds[1].rti.send_interaction(h.ping, vec![(h.seq, bytes(b"held"))], b"", None).unwrap();
    feds[1].rti.flush().unwrap();
    feds[1].rti.query_logical_time().unwrap();
    feds[0].poll();
    assert!(feds[0].got.is_empty(), "held until the grant without asynchronous delivery");
    assert_eq!(
        feds[0].rti.disable_asynchronous_delivery().unwrap_err().hla_name(),
        "AsynchronousDeliveryAlreadyDisabled"
    );
    feds[0].rti.enable_asynchronous_delivery().unwrap();
    // What was held is delivered now, and what comes next at once.
    feds[0].wait(|c| matches!(c, Callback::ReceiveInteraction { .. }));
    feds[1].rti.send_interaction(h.ping, vec![(h.seq, bytes(b"now"))], b"", None).unwrap();
    feds[1].rti.flush().unwrap();
    feds[0].wait(|c| matches!(c, Callback::ReceiveInteraction { .. }));
    assert!(feds[0].grants().is_empty());
    assert_eq!(
        feds[0].rti.enable_asynchronous_delivery().unwrap_err().hla_name(),
        "AsynchronousDeliveryAlreadyEnabled"
    );
    feds[0].rti.disable_asynchronous_delivery().unwrap();
}
