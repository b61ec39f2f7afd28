//! Faults and bad input over TCP: every bad connection is closed alone, with the RTI
//! resigning its federate, while the others keep working.
#![allow(clippy::unwrap_used)]

mod util;

use std::io::Write;
use std::time::Duration;

use cb3a_rti::wire::pb;
use cb3a_rti::*;
use util::raw::Raw;
use util::*;

const PROTOCOL_VERSION_FOR_TESTS: u32 = cb3a_rti::wire::PROTOCOL_VERSION;

#[test]
fn malformed_frame_closes_only_that_connection() {
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut good = Fed::join(&ep, "f", "good");
    let mut raw = Raw::welcome(&s.local_addr().to_string());
    raw.s.write_all(&[3, 0xff, 0xff, 0xff]).unwrap();
    raw.until_closed();
    still_served(&mut good, "after-malformed");
}

#[test]
fn oversized_frame_closes_only_that_connection() {
    let rti = InProcessRti::new();
    let config = ServerConfig {
        limits: ServerLimits { max_frame: 1024, ..ServerLimits::default() },
        ..ServerConfig::default()
    };
    let s = spawn_server_for("127.0.0.1:0", config, rti.clone()).unwrap();
    let local = Endpoint::in_process(&rti);
    let mut a = RtiAmbassador::connect(&local).unwrap();
    a.create_federation_execution_with_model("f", model(), FederationOptions::default()).unwrap();
    let mut good = Fed::join(&s.endpoint(), "f", "good");
    let mut raw = Raw::welcome(&s.local_addr().to_string());
    // A length prefix of 1 MiB, then a little of the announced body.
    raw.s.write_all(&[0x80, 0x80, 0x40, 1, 2, 3]).unwrap();
    raw.until_closed();
    still_served(&mut good, "after-oversized");
    // A frame just under the limit is fine.
    let name = "n".repeat(900);
    let e = good.rti.get_object_class_handle(&name).unwrap_err();
    assert_eq!(e.hla_name(), "NameNotFound");
}

#[test]
fn request_before_hello_is_refused() {
    let s = tcp_server();
    let mut raw = Raw::open(&s.local_addr().to_string());
    raw.send(1, pb::client_frame::Body::ListFederationExecutions(pb::Empty {}));
    let frames = raw.until_closed();
    let Some(pb::server_frame::Body::Refused(r)) = &frames.first().and_then(|f| f.body.clone()) else {
        panic!("{frames:?}")
    };
    assert!(r.reason.contains("Hello"), "{}", r.reason);
}

#[test]
fn wrong_protocol_version_is_refused_with_a_reason() {
    let s = tcp_server();
    let mut raw = Raw::open(&s.local_addr().to_string());
    raw.hello(99);
    let frames = raw.until_closed();
    let Some(pb::server_frame::Body::Refused(r)) = &frames.first().and_then(|f| f.body.clone()) else {
        panic!("{frames:?}")
    };
    assert!(r.reason.contains("99"), "{}", r.reason);
}

#[test]
fn second_hello_is_out_of_sequence_and_closes() {
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut good = Fed::join(&ep, "f", "good");
    let mut raw = Raw::welcome(&s.local_addr().to_string());
    raw.hello(PROTOCOL_VERSION_FOR_TESTS);
    raw.until_closed();
    still_served(&mut good, "after-second-hello");
}

#[test]
fn joined_federate_sending_garbage_is_resigned_and_its_objects_removed() {
    use pb::client_frame::Body as B;
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut watcher = Fed::join(&ep, "f", "watcher");
    let h = handles(&mut watcher.rti);
    watcher.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let mut raw = Raw::welcome(&s.local_addr().to_string());
    let join = pb::JoinFederationExecution {
        federate_name: "raw".into(),
        federate_type: "t".into(),
        federation: "f".into(),
        additional_fom_modules: vec![],
    };
    assert!(matches!(raw.call(1, B::JoinFederationExecution(join)), pb::response::Result::Federate(_)));
    let publish = pb::ClassAttributes { class: h.vehicle.0, attributes: vec![h.position.0] };
    assert!(matches!(raw.call(2, B::PublishObjectClassAttributes(publish)), pb::response::Result::Done(_)));
    let reg = pb::RegisterObjectInstance { class: h.vehicle.0, name: None };
    let pb::response::Result::Object(obj) = raw.call(3, B::RegisterObjectInstance(reg)) else { panic!() };
    watcher.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if object.0 == obj));
    // An unknown time-advance kind is not a valid request.
    raw.send(4, B::TimeAdvance(pb::TimeAdvance { kind: 77, time: 5 }));
    raw.until_closed();
    watcher.wait(|c| matches!(c, Callback::RemoveObjectInstance { object, .. } if object.0 == obj));
    still_served(&mut watcher, "after-garbage");
}

#[test]
fn dropped_connection_is_resigned_and_time_management_stops_waiting() {
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut w = Fed::join(&ep, "f", "watcher");
    let h = handles(&mut w.rti);
    w.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    w.rti.enable_time_constrained().unwrap();
    w.wait(|c| matches!(c, Callback::TimeConstrainedEnabled { .. }));
    let mut gone = Fed::join(&ep, "f", "gone");
    gone.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let o = gone.rti.register_object_instance(h.vehicle).unwrap();
    gone.rti.enable_time_regulation(la(10)).unwrap();
    gone.wait(|c| matches!(c, Callback::TimeRegulationEnabled { .. }));
    w.wait(|c| matches!(c, Callback::DiscoverObjectInstance { .. }));
    w.rti.time_advance_request(t(1_000)).unwrap();
    std::thread::sleep(Duration::from_millis(50));
    w.poll();
    assert!(w.grants().is_empty(), "held back by `gone`: {:?}", w.got);
    drop(gone);
    w.wait(|c| matches!(c, Callback::RemoveObjectInstance { object, .. } if *object == o));
    w.wait_grant(1_000);
}

#[test]
fn failed_update_over_tcp_fails_its_own_call() {
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut a = Fed::join(&ep, "f", "a");
    let h = handles(&mut a.rti);
    let e = a
        .rti
        .update_attribute_values(ObjectInstanceHandle(77), vec![(h.position, bytes(b"x"))], b"", None)
        .unwrap_err();
    assert_eq!(e, RtiError::ObjectInstanceNotKnown { object: ObjectInstanceHandle(77) });
    // Reported once, by that call; the connection stays usable.
    assert_eq!(a.rti.query_logical_time().unwrap(), t(0));
    assert!(a.rti.next_callback().unwrap().is_none());
}

#[test]
fn server_numbers_failed_pipelined_requests() {
    let s = tcp_server();
    create(&s.endpoint(), "f", FederationOptions::default());
    let mut r = Raw::welcome(&s.local_addr().to_string());
    let join = pb::JoinFederationExecution {
        federate_name: "raw".into(),
        federate_type: "t".into(),
        federation: "f".into(),
        additional_fom_modules: vec![],
    };
    r.call(1, pb::client_frame::Body::JoinFederationExecution(join));
    let update = |object| {
        pb::client_frame::Body::UpdateAttributeValues(pb::UpdateAttributeValues {
            object,
            values: vec![],
            tag: Default::default(),
            time: None,
        })
    };
    // The second and third pipelined requests fail: their errors say which they were.
    let ping = pb::client_frame::Body::PublishInteractionClass(1);
    r.send(0, ping);
    r.send(0, update(77));
    r.send(0, update(78));
    let mut seqs = Vec::new();
    while seqs.len() < 2 {
        if let Some(pb::server_frame::Body::Response(resp)) = r.next().unwrap().body {
            assert_eq!(resp.id, 0);
            assert!(matches!(resp.result, Some(pb::response::Result::Error(_))));
            seqs.push(resp.pipelined_seq);
        }
    }
    assert_eq!(seqs, vec![2, 3]);
}
