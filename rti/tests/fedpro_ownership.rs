//! Ownership over the Federate Protocol: a cb3a federate on `fedpro://` and a native
//! (in-process) federate hand an attribute back and forth with every ownership service the
//! core implements, and each side gets the ownership callbacks the other's calls cause.
#![allow(clippy::unwrap_used)]

mod fedpro_support;

use std::time::Duration;

use cb3a_rti::fedpro::FedproConfig;
use cb3a_rti::*;
use fedpro_support::*;

fn next(a: &mut RtiAmbassador, what: &str, mut pred: impl FnMut(&Callback) -> bool) -> Callback {
    a.wait_for(Duration::from_secs(20), &mut pred, |_| {}).unwrap().unwrap_or_else(|| panic!("no {what}"))
}

#[test]
fn a_fedpro_federate_and_a_native_federate_exchange_ownership() {
    let rti = InProcessRti::new();
    let server = fedpro_server(&rti, FedproConfig::default());
    let mut native = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    native.create_federation_execution("Owners", &[lock_step_fom()]).unwrap();
    native.join_federation_execution("native", "rust", "Owners").unwrap();
    let mut remote = RtiAmbassador::connect(&Endpoint::Fedpro(server.local_addr().to_string())).unwrap();
    let remote_handle = remote.join_federation_execution("remote", "rust", "Owners").unwrap();
    let probe = native.get_object_class_handle("Probe").unwrap();
    let seq = native.get_attribute_handle(probe, "Seq").unwrap();
    for a in [&mut native, &mut remote] {
        a.publish_object_class_attributes(probe, &[seq]).unwrap();
        a.subscribe_object_class_attributes(probe, &[seq]).unwrap();
    }
    let object = native.register_object_instance(probe).unwrap();
    next(&mut remote, "the discovery", |cb| matches!(cb, Callback::DiscoverObjectInstance { .. }));
    assert!(native.is_attribute_owned_by_federate(object, seq).unwrap());
    assert!(!remote.is_attribute_owned_by_federate(object, seq).unwrap());

    // The remote federate acquires; the native owner is asked to release, and does.
    remote.attribute_ownership_acquisition(object, &[seq], b"want").unwrap();
    let cb = next(&mut native, "the release request", |cb| {
        matches!(cb, Callback::RequestAttributeOwnershipRelease { .. })
    });
    assert_eq!(
        cb,
        Callback::RequestAttributeOwnershipRelease {
            object,
            attributes: vec![seq],
            tag: b"want".to_vec().into()
        }
    );
    assert_eq!(native.attribute_ownership_divestiture_if_wanted(object, &[seq]).unwrap(), vec![seq]);
    let cb = next(&mut remote, "the acquisition notification", |cb| {
        matches!(cb, Callback::AttributeOwnershipAcquisitionNotification { .. })
    });
    assert!(
        matches!(cb, Callback::AttributeOwnershipAcquisitionNotification { attributes, .. } if attributes == vec![seq])
    );
    assert!(remote.is_attribute_owned_by_federate(object, seq).unwrap());
    remote.query_attribute_ownership(object, seq).unwrap();
    let cb = next(&mut remote, "informAttributeOwnership", |cb| {
        matches!(cb, Callback::InformAttributeOwnership { .. })
    });
    assert_eq!(cb, Callback::InformAttributeOwnership { object, attribute: seq, owner: Some(remote_handle) });

    // Owned now: the native federate's acquisition-if-available is refused.
    native.attribute_ownership_acquisition_if_available(object, &[seq]).unwrap();
    next(
        &mut native,
        "attributeOwnershipUnavailable",
        |cb| matches!(cb, Callback::AttributeOwnershipUnavailable { attributes, .. } if *attributes == vec![seq]),
    );

    // The native federate asks, then cancels: the remote owner is asked, the canceller told.
    native.attribute_ownership_acquisition(object, &[seq], b"maybe").unwrap();
    next(&mut remote, "the release request", |cb| {
        matches!(cb, Callback::RequestAttributeOwnershipRelease { .. })
    });
    native.cancel_attribute_ownership_acquisition(object, &[seq]).unwrap();
    next(&mut native, "the cancellation confirmed", |cb| {
        matches!(cb, Callback::ConfirmAttributeOwnershipAcquisitionCancellation { .. })
    });

    // The remote owner gives it up for good; the native federate takes it if available.
    remote.unconditional_attribute_ownership_divestiture(object, &[seq]).unwrap();
    remote.query_attribute_ownership(object, seq).unwrap();
    let cb = next(&mut remote, "attributeIsNotOwned", |cb| {
        matches!(cb, Callback::InformAttributeOwnership { .. })
    });
    assert_eq!(cb, Callback::InformAttributeOwnership { object, attribute: seq, owner: None });
    native.attribute_ownership_acquisition_if_available(object, &[seq]).unwrap();
    next(&mut native, "the acquisition notification", |cb| {
        matches!(cb, Callback::AttributeOwnershipAcquisitionNotification { .. })
    });

    // The native owner offers it (negotiated), the remote one assumes it, the native confirms.
    native.negotiated_attribute_ownership_divestiture(object, &[seq], b"offer").unwrap();
    let cb = next(&mut remote, "the assumption request", |cb| {
        matches!(cb, Callback::RequestAttributeOwnershipAssumption { .. })
    });
    assert!(matches!(cb, Callback::RequestAttributeOwnershipAssumption { ref tag, ref attributes, .. }
        if &tag[..] == b"offer" && *attributes == vec![seq]));
    remote.attribute_ownership_acquisition(object, &[seq], b"mine").unwrap();
    next(
        &mut native,
        "the divestiture confirmation request",
        |cb| matches!(cb, Callback::RequestDivestitureConfirmation { attributes, .. } if *attributes == vec![seq]),
    );
    native.confirm_divestiture(object, &[seq], b"yours").unwrap();
    next(&mut remote, "the acquisition notification", |cb| {
        matches!(cb, Callback::AttributeOwnershipAcquisitionNotification { .. })
    });
    assert!(remote.is_attribute_owned_by_federate(object, seq).unwrap());
    assert!(!native.is_attribute_owned_by_federate(object, seq).unwrap());

    // An offer from the remote owner, withdrawn: it still owns the attribute.
    remote.negotiated_attribute_ownership_divestiture(object, &[seq], b"").unwrap();
    remote.cancel_negotiated_attribute_ownership_divestiture(object, &[seq]).unwrap();
    assert!(remote.is_attribute_owned_by_federate(object, seq).unwrap());
    // A second offer after the withdrawal is accepted (the first was really cancelled).
    remote.negotiated_attribute_ownership_divestiture(object, &[seq], b"").unwrap();
}
