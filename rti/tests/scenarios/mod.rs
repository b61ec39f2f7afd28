//! Scenarios run against any endpoint: the in-process RTI and a TCP server.
//! Each covers one service group with its success path and its HLA errors.
#![allow(dead_code, clippy::unwrap_used)]

use cb3a_rti::*;

use crate::util::*;

pub mod ddm;
pub mod ddm_discovery;
pub mod declaration_extras;
pub mod defects;
pub mod extras;
pub mod mom;
pub mod mom_timing;
pub mod ownership;
pub mod retraction;
pub mod save_restore;
pub mod support;
pub mod transport;

pub fn federation_management(ep: &Endpoint) {
    let mut a = RtiAmbassador::connect(ep).unwrap();
    let e = a.join_federation_execution("x", "t", "fm-missing").unwrap_err();
    assert_eq!(e.hla_name(), "FederationExecutionDoesNotExist");
    assert_eq!(a.query_logical_time().unwrap_err().hla_name(), "FederateNotExecutionMember");
    create(ep, "fm", FederationOptions::default());
    let mut b = RtiAmbassador::connect(ep).unwrap();
    let dup = match ep {
        Endpoint::InProcess(_) => {
            b.create_federation_execution_with_model("fm", model(), FederationOptions::default())
        }
        _ => b.create_federation_execution("fm", &[FomModule::new("t.xml", FOM_XML)]),
    };
    assert_eq!(dup.unwrap_err().hla_name(), "FederationExecutionAlreadyExists");
    let h1 = a.join_federation_execution("alpha", "t", "fm").unwrap();
    assert_eq!(
        a.join_federation_execution("beta", "t", "fm").unwrap_err().hla_name(),
        "FederateAlreadyExecutionMember"
    );
    assert_eq!(
        b.join_federation_execution("alpha", "t", "fm").unwrap_err().hla_name(),
        "FederateNameAlreadyInUse"
    );
    let h2 = b.join_federation_execution("beta", "t", "fm").unwrap();
    assert_ne!(h1, h2);
    let list = a.list_federation_executions().unwrap();
    let row = list.iter().find(|f| f.name == "fm").unwrap();
    assert_eq!(row.federate_count, 2);
    assert_eq!(row.time_implementation, "HLAinteger64Time");
    let e = a.destroy_federation_execution("fm").unwrap_err();
    assert_eq!(e, RtiError::FederatesCurrentlyJoined { name: "fm".into(), count: 2 });
    assert_eq!(a.disconnect().unwrap_err().hla_name(), "FederateIsExecutionMember");
    a.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    b.resign_federation_execution(ResignAction::NoAction).unwrap();
    a.destroy_federation_execution("fm").unwrap();
    assert_eq!(
        a.destroy_federation_execution("fm").unwrap_err().hla_name(),
        "FederationExecutionDoesNotExist"
    );
    assert!(a.list_federation_executions().unwrap().iter().all(|f| f.name != "fm"));
    a.disconnect().unwrap();
    assert_eq!(a.list_federation_executions().unwrap_err().hla_name(), "NotConnected");
}

pub fn handle_lookups(ep: &Endpoint) {
    create(ep, "hl", FederationOptions::default());
    let mut f = Fed::join(ep, "hl", "f");
    let h = handles(&mut f.rti);
    let r = &mut f.rti;
    assert_eq!(r.get_object_class_handle("HLAobjectRoot.Vehicle").unwrap(), h.vehicle);
    assert_eq!(r.get_object_class_name(h.aircraft).unwrap(), "HLAobjectRoot.Vehicle.Aircraft");
    assert_eq!(r.get_object_class_handle("Vehicle.Aircraft").unwrap(), h.aircraft);
    // Inherited attributes keep their handle in the subclass.
    assert_eq!(r.get_attribute_handle(h.aircraft, "position").unwrap(), h.position);
    assert_eq!(r.get_attribute_name(h.aircraft, h.altitude).unwrap(), "altitude");
    assert_eq!(r.get_interaction_class_name(h.ping).unwrap(), "HLAinteractionRoot.Ping");
    assert_eq!(r.get_parameter_name(h.event, h.data).unwrap(), "data");
    let e = r.get_object_class_handle("Ship").unwrap_err();
    assert_eq!(e, RtiError::NameNotFound { kind: "object class", name: "Ship".into() });
    assert_eq!(r.get_attribute_handle(h.vehicle, "altitude").unwrap_err().hla_name(), "NameNotFound");
    assert_eq!(r.get_interaction_class_handle("Pong").unwrap_err().hla_name(), "NameNotFound");
    assert_eq!(r.get_parameter_handle(h.ping, "data").unwrap_err().hla_name(), "NameNotFound");
    assert_eq!(
        r.get_object_class_name(ObjectClassHandle(999)).unwrap_err().hla_name(),
        "ObjectClassNotDefined"
    );
    assert_eq!(r.get_attribute_name(h.vehicle, h.altitude).unwrap_err().hla_name(), "AttributeNotDefined");
    let e = r.get_interaction_class_name(InteractionClassHandle(77)).unwrap_err();
    assert_eq!(e.hla_name(), "InteractionClassNotDefined");
    assert_eq!(
        r.get_parameter_name(h.ping, h.data).unwrap_err().hla_name(),
        "InteractionParameterNotDefined"
    );
    f.rti.resign_federation_execution(ResignAction::NoAction).unwrap();
}

pub fn objects_and_interactions(ep: &Endpoint) {
    create(ep, "oi", FederationOptions::default());
    let mut p = Fed::join(ep, "oi", "producer");
    let mut s = Fed::join(ep, "oi", "subscriber");
    let h = handles(&mut p.rti);
    // Wrong-state calls first.
    assert_eq!(p.rti.register_object_instance(h.aircraft).unwrap_err().hla_name(), "ObjectClassNotPublished");
    let e = p.rti.publish_object_class_attributes(h.vehicle, &[h.altitude]).unwrap_err();
    assert_eq!(e, RtiError::AttributeNotDefined { class: h.vehicle, attribute: h.altitude });
    let e = p.rti.publish_object_class_attributes(ObjectClassHandle(42), &[]).unwrap_err();
    assert_eq!(e.hla_name(), "ObjectClassNotDefined");
    p.rti.publish_object_class_attributes(h.aircraft, &[h.position, h.name, h.altitude]).unwrap();
    s.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let obj = p.rti.register_object_instance(h.aircraft).unwrap();
    // The subscriber knows the Aircraft as the Vehicle it subscribed to.
    let d = s.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    let Callback::DiscoverObjectInstance { object, class, producer, .. } = d else { unreachable!() };
    assert_eq!((object, class), (obj, h.vehicle));
    assert_eq!(producer, p.rti.federate_handle().unwrap());
    assert_eq!(s.rti.get_known_object_class_handle(obj).unwrap(), h.vehicle);
    let name = p.rti.get_object_instance_name(obj).unwrap();
    assert_eq!(s.rti.get_object_instance_handle(&name).unwrap(), obj);

    let values = vec![(h.position, bytes(b"pos-1")), (h.name, bytes(b"ac-1")), (h.altitude, bytes(b"100"))];
    p.rti.update_attribute_values(obj, values, b"tag1", None).unwrap();
    p.rti.flush().unwrap();
    let r = s.wait(|c| matches!(c, Callback::ReflectAttributeValues { .. }));
    let Callback::ReflectAttributeValues { object, values, tag, order, time, .. } = r else { unreachable!() };
    assert_eq!(object, obj);
    assert_eq!(values, vec![(h.position, bytes(b"pos-1"))], "only subscribed attributes are reflected");
    assert_eq!((&tag[..], order, time), (&b"tag1"[..], OrderType::Receive, None));
    // A tag handed over as Bytes (a static one: nothing copied) arrives as given.
    let values = vec![(h.position, bytes(b"pos-2"))];
    p.rti
        .update_attribute_values_tagged(obj, values, prost::bytes::Bytes::from_static(b"static"), None)
        .unwrap();
    p.rti.flush().unwrap();
    let r = s.wait(|c| matches!(c, Callback::ReflectAttributeValues { .. }));
    let Callback::ReflectAttributeValues { values, tag, .. } = r else { unreachable!() };
    assert_eq!((values, &tag[..]), (vec![(h.position, bytes(b"pos-2"))], &b"static"[..]));

    // The subscriber does not own the object; a stranger handle is not known.
    let r = s.rti.update_attribute_values(obj, vec![(h.position, bytes(b"x"))], b"", None);
    assert_eq!(r.unwrap_err().hla_name(), "AttributeNotOwned");
    let r =
        p.rti.update_attribute_values(ObjectInstanceHandle(9999), vec![(h.position, bytes(b"x"))], b"", None);
    assert_eq!(r.unwrap_err().hla_name(), "ObjectInstanceNotKnown");
    let r = p.rti.update_attribute_values(obj, vec![(AttributeHandle(500), bytes(b"x"))], b"", None);
    assert_eq!(r.unwrap_err().hla_name(), "AttributeNotDefined");

    // Request update goes to the owner.
    s.rti.request_attribute_value_update(obj, &[h.position], b"please").unwrap();
    let pr = p.wait(|c| matches!(c, Callback::ProvideAttributeValueUpdate { .. }));
    assert_eq!(
        pr,
        Callback::ProvideAttributeValueUpdate {
            object: obj,
            attributes: vec![h.position],
            tag: bytes(b"please")
        }
    );
    s.rti.request_class_attribute_value_update(h.vehicle, &[h.position], b"all").unwrap();
    p.wait(|c| matches!(c, Callback::ProvideAttributeValueUpdate { tag, .. } if &tag[..] == b"all"));
    assert_eq!(
        s.rti.request_attribute_value_update(ObjectInstanceHandle(424242), &[], b"").unwrap_err().hla_name(),
        "ObjectInstanceNotKnown"
    );

    // A late subscriber discovers what exists already.
    let mut late = Fed::join(ep, "oi", "late");
    late.rti.subscribe_object_class_attributes(h.aircraft, &[h.altitude]).unwrap();
    let d = late.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    assert!(
        matches!(d, Callback::DiscoverObjectInstance { object, class, .. } if object == obj && class == h.aircraft)
    );

    // Interactions.
    let r = p.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"1"))], b"", None);
    assert_eq!(r.unwrap_err().hla_name(), "InteractionClassNotPublished");
    assert_eq!(
        p.rti.publish_interaction_class(InteractionClassHandle(99)).unwrap_err().hla_name(),
        "InteractionClassNotDefined"
    );
    p.rti.publish_interaction_class(h.ping).unwrap();
    s.rti.subscribe_interaction_class(h.ping).unwrap();
    let r = p.rti.send_interaction(h.ping, vec![(h.data, bytes(b"1"))], b"", None);
    assert_eq!(r.unwrap_err().hla_name(), "InteractionParameterNotDefined");
    p.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"7"))], b"hi", None).unwrap();
    p.rti.flush().unwrap();
    let rx = s.wait(|c| matches!(c, Callback::ReceiveInteraction { .. }));
    let Callback::ReceiveInteraction { class, parameters, tag, .. } = rx else { unreachable!() };
    assert_eq!((class, parameters, &tag[..]), (h.ping, vec![(h.seq, bytes(b"7"))], &b"hi"[..]));
    p.rti
        .send_interaction_tagged(
            h.ping,
            vec![(h.seq, bytes(b"8"))],
            prost::bytes::Bytes::from_static(b"ho"),
            None,
        )
        .unwrap();
    p.rti.flush().unwrap();
    let rx = s.wait(|c| matches!(c, Callback::ReceiveInteraction { .. }));
    let Callback::ReceiveInteraction { parameters, tag, .. } = rx else { unreachable!() };
    assert_eq!((parameters, &tag[..]), (vec![(h.seq, bytes(b"8"))], &b"ho"[..]));
    s.rti.unsubscribe_interaction_class(h.ping).unwrap();
    p.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"8"))], b"", None).unwrap();
    p.rti.unpublish_interaction_class(h.ping).unwrap();
    let r = p.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"9"))], b"", None);
    assert_eq!(r.unwrap_err().hla_name(), "InteractionClassNotPublished");

    // Delete: only the owner may; everyone who knew it gets a remove.
    assert_eq!(
        s.rti.delete_object_instance(obj, b"", None).unwrap_err().hla_name(),
        "DeletePrivilegeNotHeld"
    );
    p.rti.delete_object_instance(obj, b"bye", None).unwrap();
    let rm = s.wait(|c| matches!(c, Callback::RemoveObjectInstance { .. }));
    assert!(matches!(rm, Callback::RemoveObjectInstance { object, .. } if object == obj));
    late.wait(|c| matches!(c, Callback::RemoveObjectInstance { .. }));
    s.poll();
    assert!(
        !s.got.iter().any(|c| matches!(c, Callback::ReceiveInteraction { .. })),
        "nothing is received after unsubscribing: {:?}",
        s.got
    );
    assert_eq!(
        p.rti.delete_object_instance(obj, b"", None).unwrap_err().hla_name(),
        "ObjectInstanceNotKnown"
    );
    p.rti.unpublish_object_class_attributes(h.aircraft, &[]).unwrap();
    assert_eq!(p.rti.register_object_instance(h.aircraft).unwrap_err().hla_name(), "ObjectClassNotPublished");
}

pub fn object_names(ep: &Endpoint) {
    create(ep, "on", FederationOptions::default());
    let mut a = Fed::join(ep, "on", "a");
    let mut b = Fed::join(ep, "on", "b");
    let h = handles(&mut a.rti);
    a.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    b.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    assert_eq!(a.rti.reserve_object_instance_name("HLAmine").unwrap_err().hla_name(), "IllegalName");
    a.rti.reserve_object_instance_name("uav-1").unwrap();
    a.wait(|c| matches!(c, Callback::ObjectInstanceNameReservationSucceeded { name } if name == "uav-1"));
    b.rti.reserve_object_instance_name("uav-1").unwrap();
    b.wait(|c| matches!(c, Callback::ObjectInstanceNameReservationFailed { name } if name == "uav-1"));
    let e = b.rti.register_object_instance_with_name(h.vehicle, "uav-1").unwrap_err();
    assert_eq!(e, RtiError::ObjectInstanceNameNotReserved { name: "uav-1".into() });
    let o = a.rti.register_object_instance_with_name(h.vehicle, "uav-1").unwrap();
    assert_eq!(a.rti.get_object_instance_name(o).unwrap(), "uav-1");
    assert_eq!(
        a.rti.register_object_instance_with_name(h.vehicle, "uav-1").unwrap_err().hla_name(),
        "ObjectInstanceNameInUse"
    );
}

pub fn sync_points(ep: &Endpoint) {
    create(ep, "sp", FederationOptions::default());
    let mut a = Fed::join(ep, "sp", "a");
    let mut b = Fed::join(ep, "sp", "b");
    assert_eq!(
        a.rti.synchronization_point_achieved("ReadyToRun", true).unwrap_err().hla_name(),
        "SynchronizationPointLabelNotAnnounced"
    );
    a.rti.register_federation_synchronization_point("ReadyToRun", b"go", None).unwrap();
    a.wait(|c| matches!(c, Callback::SynchronizationPointRegistrationSucceeded { label } if label == "ReadyToRun"));
    for f in [&mut a, &mut b] {
        let ann = f.wait(|c| matches!(c, Callback::AnnounceSynchronizationPoint { .. }));
        assert_eq!(
            ann,
            Callback::AnnounceSynchronizationPoint { label: "ReadyToRun".into(), tag: bytes(b"go") }
        );
    }
    b.rti.register_federation_synchronization_point("ReadyToRun", b"", None).unwrap();
    b.wait(|c| matches!(c, Callback::SynchronizationPointRegistrationFailed { .. }));
    a.rti.synchronization_point_achieved("ReadyToRun", true).unwrap();
    a.poll();
    assert!(
        !a.got.iter().any(|c| matches!(c, Callback::FederationSynchronized { .. })),
        "b has not achieved yet"
    );
    b.rti.synchronization_point_achieved("ReadyToRun", true).unwrap();
    for f in [&mut a, &mut b] {
        f.wait(|c| matches!(c, Callback::FederationSynchronized { label, .. } if label == "ReadyToRun"));
    }
    // A point for a subset; the other resigning does not block it.
    let hb = b.rti.federate_handle().unwrap();
    let mut c = Fed::join(ep, "sp", "c");
    a.rti
        .register_federation_synchronization_point(
            "Phase2",
            b"",
            Some(&[hb, c.rti.federate_handle().unwrap()]),
        )
        .unwrap();
    b.wait(|cb| matches!(cb, Callback::AnnounceSynchronizationPoint { .. }));
    c.wait(|cb| matches!(cb, Callback::AnnounceSynchronizationPoint { .. }));
    b.rti.synchronization_point_achieved("Phase2", true).unwrap();
    c.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    b.wait(|cb| matches!(cb, Callback::FederationSynchronized { label, .. } if label == "Phase2"));
}

pub fn resign_actions(ep: &Endpoint) {
    create(ep, "ra", FederationOptions::default());
    let mut owner = Fed::join(ep, "ra", "owner");
    let mut watcher = Fed::join(ep, "ra", "watcher");
    let h = handles(&mut owner.rti);
    owner.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    watcher.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let o1 = owner.rti.register_object_instance(h.vehicle).unwrap();
    let o2 = owner.rti.register_object_instance(h.vehicle).unwrap();
    let e = owner.rti.resign_federation_execution(ResignAction::NoAction).unwrap_err();
    assert_eq!(e.hla_name(), "FederateOwnsAttributes");
    owner.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    for o in [o1, o2] {
        watcher.wait(|c| matches!(c, Callback::RemoveObjectInstance { object, .. } if *object == o));
    }
    // Divest keeps objects, unowned.
    let mut owner2 = Fed::join(ep, "ra", "owner2");
    owner2.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let o3 = owner2.rti.register_object_instance(h.vehicle).unwrap();
    watcher.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == o3));
    owner2.rti.resign_federation_execution(ResignAction::UnconditionallyDivestAttributes).unwrap();
    let name = watcher.rti.get_object_instance_name(o3).unwrap();
    assert_eq!(watcher.rti.get_object_instance_handle(&name).unwrap(), o3);
}

/// Joins `n` federates that are regulating (lookaheads from `las`) and constrained.
pub fn tm_federates(ep: &Endpoint, fed: &str, las: &[i64]) -> Vec<Fed> {
    create(ep, fed, FederationOptions::default());
    tm_federates_in(ep, fed, las)
}

/// As [`tm_federates`] in an existing federation.
pub fn tm_federates_in(ep: &Endpoint, fed: &str, las: &[i64]) -> Vec<Fed> {
    let mut feds: Vec<Fed> =
        las.iter().enumerate().map(|(i, _)| Fed::join(ep, fed, &format!("f{i}"))).collect();
    for (f, l) in feds.iter_mut().zip(las) {
        f.rti.enable_time_regulation(la(*l)).unwrap();
        f.wait(|c| matches!(c, Callback::TimeRegulationEnabled { .. }));
        f.rti.enable_time_constrained().unwrap();
        f.wait(|c| matches!(c, Callback::TimeConstrainedEnabled { .. }));
    }
    feds
}

pub fn lock_step(ep: &Endpoint, name: &str, las: &[i64], step: i64, steps: i64) {
    let mut feds = tm_federates(ep, name, las);
    for k in 1..=steps {
        for (i, f) in feds.iter_mut().enumerate() {
            f.rti.time_advance_request(t(k * step)).unwrap();
            if i + 1 < las.len() {
                // Nobody may be granted while another still sits at the previous step.
                f.poll();
                assert!(f.grants().is_empty(), "f{i} granted before everyone asked: {:?}", f.got);
            }
        }
        for f in feds.iter_mut() {
            f.wait_grant(k * step);
            assert_eq!(f.rti.query_logical_time().unwrap(), t(k * step));
            f.take();
        }
    }
}

pub fn time_management(ep: &Endpoint) {
    // One regulating+constrained federate alone advances (the pitfall must not happen).
    let mut solo = tm_federates(ep, "tm-solo", &[500_000]);
    solo[0].rti.time_advance_request(t(1_000_000)).unwrap();
    solo[0].wait_grant(1_000_000);
    // Two with lookahead smaller than the step, and N with mixed lookaheads.
    lock_step(ep, "tm-two", &[500_000, 500_000], 1_000_000, 3);
    lock_step(ep, "tm-n", &[1, 250, 10_000, 999_999, 2, 500_000], 1_000_000, 3);
}

pub fn time_errors(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "tm-err", &[1_000, 1_000]);
    let (a, rest) = feds.split_first_mut().unwrap();
    let b = &mut rest[0];
    assert_eq!(a.rti.enable_time_regulation(la(1)).unwrap_err().hla_name(), "TimeRegulationAlreadyEnabled");
    assert_eq!(a.rti.enable_time_constrained().unwrap_err().hla_name(), "TimeConstrainedAlreadyEnabled");
    assert_eq!(a.rti.modify_lookahead(la(-1)).unwrap_err().hla_name(), "InvalidLookahead");
    assert_eq!(a.rti.time_advance_request(t(-5)).unwrap_err().hla_name(), "InvalidLogicalTime");
    a.rti.time_advance_request(t(10_000)).unwrap();
    b.rti.time_advance_request(t(10_000)).unwrap();
    a.wait_grant(10_000);
    b.wait_grant(10_000);
    assert_eq!(a.rti.time_advance_request(t(5_000)).unwrap_err().hla_name(), "LogicalTimeAlreadyPassed");
    a.rti.time_advance_request(t(20_000)).unwrap();
    assert_eq!(a.rti.time_advance_request(t(30_000)).unwrap_err().hla_name(), "InTimeAdvancingState");
    assert_eq!(a.rti.next_message_request(t(30_000)).unwrap_err().hla_name(), "InTimeAdvancingState");
    assert_eq!(a.rti.modify_lookahead(la(5)).unwrap_err().hla_name(), "InTimeAdvancingState");
    // GALT for b: a's pending request + lookahead.
    assert_eq!(b.rti.query_galt().unwrap(), Some(t(21_000)));
    assert_eq!(b.rti.query_lookahead().unwrap(), la(1_000));
    // b at 10_000 with lookahead 1_000 may not send before 11_000.
    let h = handles(&mut b.rti);
    b.rti.publish_interaction_class(h.event).unwrap();
    let r = b.rti.send_interaction(h.event, vec![(h.data, bytes(b"x"))], b"", Some(t(10_500)));
    assert_eq!(r.unwrap_err().hla_name(), "InvalidLogicalTime");
    b.rti.time_advance_request(t(20_000)).unwrap();
    a.wait_grant(20_000);
    b.wait_grant(20_000);
    b.rti.disable_time_regulation().unwrap();
    assert_eq!(b.rti.disable_time_regulation().unwrap_err().hla_name(), "TimeRegulationIsNotEnabled");
    assert_eq!(b.rti.query_lookahead().unwrap_err().hla_name(), "TimeRegulationIsNotEnabled");
    assert_eq!(b.rti.modify_lookahead(la(3)).unwrap_err().hla_name(), "TimeRegulationIsNotEnabled");
    b.rti.disable_time_constrained().unwrap();
    assert_eq!(b.rti.disable_time_constrained().unwrap_err().hla_name(), "TimeConstrainedIsNotEnabled");
    // a alone regulates now; b neither: a is not held back by anybody.
    assert_eq!(a.rti.query_galt().unwrap(), None);
    a.rti.time_advance_request(t(1_000_000)).unwrap();
    a.wait_grant(1_000_000);
    let e = b.rti.enable_time_regulation(la(-3)).unwrap_err();
    assert_eq!(e, RtiError::InvalidLookahead { lookahead: la(-3) });
}

/// Three senders send TSO events with shuffled timestamps (and ties); the receiver
/// gets them in (time, sender, sequence) order, each before the grant that covers it.
pub fn tso_order(ep: &Endpoint) -> Vec<Callback> {
    let mut feds = tm_federates(ep, "tso", &[10, 10, 10, 10]);
    let h = handles(&mut feds[0].rti);
    for f in feds.iter_mut().skip(1) {
        f.rti.publish_interaction_class(h.event).unwrap();
    }
    feds[0].rti.subscribe_interaction_class(h.event).unwrap();
    let plan: [(usize, i64); 9] =
        [(3, 500), (1, 300), (2, 300), (1, 100), (3, 300), (2, 900), (1, 700), (2, 100), (3, 100)];
    for (seq, (i, ts)) in plan.iter().enumerate() {
        let payload = bytes(format!("{i}-{seq}").as_bytes());
        feds[*i].rti.send_interaction(h.event, vec![(h.data, payload)], b"", Some(t(*ts))).unwrap();
    }
    for f in feds.iter_mut() {
        f.rti.time_advance_request(t(600)).unwrap();
    }
    feds[0].wait_grant(600);
    let got: Vec<(i64, u32)> = feds[0]
        .got
        .iter()
        .filter_map(|c| match c {
            Callback::ReceiveInteraction { time: Some(t), producer, order: OrderType::TimeStamp, .. } => {
                Some((t.0, producer.0))
            }
            _ => None,
        })
        .collect();
    assert_eq!(got, vec![(100, 2), (100, 3), (100, 4), (300, 2), (300, 3), (300, 4), (500, 4)]);
    for f in feds.iter_mut() {
        f.rti.time_advance_request(t(1_000)).unwrap();
    }
    feds[0].wait_grant(1_000);
    let all = feds[0].take();
    let later: Vec<i64> = all
        .iter()
        .filter_map(|c| match c {
            Callback::ReceiveInteraction { time: Some(t), .. } => Some(t.0),
            _ => None,
        })
        .collect();
    assert_eq!(later, vec![100, 100, 100, 300, 300, 300, 500, 700, 900]);
    all
}

/// NMR grants at the first message's time when that precedes the request.
pub fn next_message_request(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "nmr", &[100, 100]);
    let h = handles(&mut feds[0].rti);
    feds[1].rti.publish_interaction_class(h.event).unwrap();
    feds[0].rti.subscribe_interaction_class(h.event).unwrap();
    feds[0].rti.next_message_request(t(10_000)).unwrap();
    feds[1].rti.send_interaction(h.event, vec![(h.data, bytes(b"e"))], b"", Some(t(4_000))).unwrap();
    feds[1].rti.next_message_request(t(10_000)).unwrap();
    feds[0].wait_grant(4_000);
    assert!(
        feds[0]
            .got
            .iter()
            .any(|c| matches!(c, Callback::ReceiveInteraction { time: Some(t), .. } if t.0 == 4_000))
    );
    assert_eq!(feds[0].rti.query_logical_time().unwrap(), t(4_000));
    feds[0].rti.time_advance_request(t(10_000)).unwrap();
    feds[0].wait_grant(10_000);
    feds[1].wait_grant(10_000);
    // Flush queue: grants at once.
    feds[0].rti.flush_queue_request(t(50_000)).unwrap();
    let g = feds[0].wait(|c| matches!(c, Callback::TimeAdvanceGrant { .. }));
    assert_eq!(g, Callback::TimeAdvanceGrant { time: t(10_100) }, "FQR grants at min(request, GALT)");
    // The Available forms with zero lookahead.
    let mut z = tm_federates(ep, "tara", &[0, 0]);
    for f in z.iter_mut() {
        f.rti.time_advance_request_available(t(5)).unwrap();
    }
    for f in z.iter_mut() {
        f.wait_grant(5);
    }
    for f in z.iter_mut() {
        f.rti.next_message_request_available(t(9)).unwrap();
    }
    for f in z.iter_mut() {
        f.wait_grant(9);
    }
}

/// Receive-order messages to a constrained federate wait for its grant.
pub fn ro_held_until_grant(ep: &Endpoint) {
    let mut feds = tm_federates(ep, "ro", &[10, 10]);
    let h = handles(&mut feds[0].rti);
    feds[1].rti.publish_interaction_class(h.ping).unwrap();
    feds[0].rti.subscribe_interaction_class(h.ping).unwrap();
    feds[1].rti.send_interaction(h.ping, vec![(h.seq, bytes(b"1"))], b"", None).unwrap();
    feds[1].rti.flush().unwrap();
    // Make sure it reached the RTI: a blocking call after it on the same connection.
    feds[1].rti.query_logical_time().unwrap();
    feds[0].poll();
    assert!(feds[0].got.is_empty(), "held until the next grant: {:?}", feds[0].got);
    for f in feds.iter_mut() {
        f.rti.time_advance_request(t(100)).unwrap();
    }
    feds[0].wait_grant(100);
    assert!(matches!(
        feds[0].got.first(),
        Some(Callback::ReceiveInteraction { order: OrderType::Receive, .. })
    ));
}
