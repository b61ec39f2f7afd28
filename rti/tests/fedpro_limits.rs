//! The Federate Protocol server keeps the native server's [`ServerLimits`]: a session
//! that stops reading is ended and its federate resigned while the others are served,
//! connections and sessions are bounded, and silent, never-connecting and slow-loris
//! connections are closed at their timeouts; partial messages share one memory budget.
#![allow(clippy::unwrap_used)]

mod fedpro_support;

use std::io::{Read, Write};
use std::net::TcpStream;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use cb3a_rti::fedpro::FedproConfig;
use cb3a_rti::fedpro::header::{MessageType, NO_SEQ, encode_message, read_i32};
use cb3a_rti::*;
use fedpro_support::raw::Raw;
use fedpro_support::*;
use prost::bytes::Bytes;

fn server_with(limits: ServerLimits) -> (InProcessRti, fedpro::FedproServer) {
    let rti = InProcessRti::new();
    let server = fedpro_server(&rti, FedproConfig { limits, ..Default::default() });
    (rti, server)
}

/// Waits until `cond` holds, failing with `what` after `within`.
fn eventually(within: Duration, what: &str, mut cond: impl FnMut() -> bool) {
    let deadline = Instant::now() + within;
    while !cond() {
        assert!(Instant::now() < deadline, "{what}");
        std::thread::sleep(Duration::from_millis(10));
    }
}

#[test]
fn a_session_that_stops_reading_is_resigned_and_the_others_are_served() {
    logs::capture();
    let bound = 1024 * 1024;
    let (rti, server) = server_with(ServerLimits { send_queue_bytes: bound, ..ServerLimits::default() });
    let ep = Endpoint::Fedpro(server.local_addr().to_string());
    let mut publisher = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    publisher.create_federation_execution("Flood", &[lock_step_fom()]).unwrap();
    publisher.join_federation_execution("publisher", "test", "Flood").unwrap();
    let probe = publisher.get_object_class_handle("Probe").unwrap();
    let seq = publisher.get_attribute_handle(probe, "Seq").unwrap();
    publisher.publish_object_class_attributes(probe, &[seq]).unwrap();

    let subscribe = |name: &str| {
        let mut a = RtiAmbassador::connect(&ep).unwrap();
        a.join_federation_execution(name, "test", "Flood").unwrap();
        a.subscribe_object_class_attributes(probe, &[seq]).unwrap();
        a
    };
    let mut honest = subscribe("honest");
    // Joined and subscribed, then never reads again.
    let stopped = subscribe("stopped");
    let object = publisher.register_object_instance(probe).unwrap();
    assert_eq!(federates_in(&mut publisher, "Flood"), 3);

    let received = Arc::new(AtomicU64::new(0));
    let counter = received.clone();
    let updates: u64 = 20_000;
    let reader = std::thread::spawn(move || {
        let deadline = Instant::now() + Duration::from_secs(120);
        while counter.load(Ordering::Acquire) < updates && Instant::now() < deadline {
            honest
                .evoke_callbacks(Duration::from_millis(50), |cb| {
                    if matches!(cb, Callback::ReflectAttributeValues { .. }) {
                        counter.fetch_add(1, Ordering::AcqRel);
                    }
                })
                .unwrap();
        }
        honest
    });
    // 1 KiB updates, paced by the honest subscriber (it never has more than 200 waiting),
    // so 20 MB pile up for the stopped one: far past its bound and the socket buffers.
    let value = Bytes::from(vec![7u8; 1024]);
    let mut resigned_after = None;
    for i in 0..updates {
        while i >= received.load(Ordering::Acquire) + 200 {
            std::thread::sleep(Duration::from_micros(200));
        }
        publisher.update_attribute_values(object, vec![(seq, value.clone())], b"", None).unwrap();
        if resigned_after.is_none() && i % 500 == 0 && federates_in(&mut publisher, "Flood") == 2 {
            resigned_after = Some(i);
        }
    }
    let honest = reader.join().unwrap();
    assert_eq!(received.load(Ordering::Acquire), updates, "the honest subscriber got every update");
    eventually(Duration::from_secs(10), "the stopped federate is resigned", || {
        federates_in(&mut publisher, "Flood") == 2
    });
    let after = resigned_after.unwrap_or(updates);
    assert!(after < updates, "resigned while the flood went on (after update {after})");
    println!("stopped reader resigned after update {after} of {updates}");
    let log = logs::text();
    assert!(
        log.lines().any(|l| l.contains("send_queue_bytes") && l.contains("session ended")),
        "the reason is logged:\n{log}"
    );
    drop((stopped, honest));
}

#[test]
fn connections_and_sessions_beyond_the_maximum_are_refused_until_one_ends() {
    let (_rti, server) = server_with(ServerLimits { max_connections: 2, ..ServerLimits::default() });
    let addr = server.local_addr();
    let a = Raw::open(addr);
    let _b = Raw::open(addr);
    let refused = |addr| {
        let mut s = TcpStream::connect(addr).unwrap();
        let mut hello = Vec::new();
        encode_message(&mut hello, MessageType::NewSession, 0, 0, NO_SEQ, &1i32.to_be_bytes());
        let _ = s.write_all(&hello);
        s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut answer = [0u8; 28];
        s.read_exact(&mut answer).map(|()| read_i32(&answer, 24)).ok().flatten()
    };
    // NEW_SESSION_STATUS "out of resources", then the connection is closed.
    assert_eq!(refused(addr), Some(2));
    // A dropped connection's session waits for a resume and still counts: refused.
    drop(a);
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(refused(addr), Some(2));
}

#[test]
fn a_connection_that_never_opens_a_session_is_closed_at_the_handshake_timeout() {
    let timeout = Duration::from_millis(500);
    let (_rti, server) = server_with(ServerLimits { handshake_timeout: timeout, ..ServerLimits::default() });
    let mut s = TcpStream::connect(server.local_addr()).unwrap();
    let t0 = Instant::now();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    let mut b = [0u8; 1];
    let got = s.read(&mut b);
    assert!(matches!(got, Ok(0) | Err(_)), "closed: {got:?}");
    let waited = t0.elapsed();
    assert!(waited >= timeout * 4 / 5 && waited < Duration::from_secs(8), "closed after {waited:?}");
}

#[test]
fn a_session_that_never_connects_is_closed_at_the_idle_timeout_and_a_joined_one_is_not() {
    let idle = Duration::from_millis(600);
    let (rti, server) = server_with(ServerLimits { idle_timeout: idle, ..ServerLimits::default() });
    let mut admin = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    admin.create_federation_execution("Idle", &[lock_step_fom()]).unwrap();
    let mut joined = Raw::open(server.local_addr());
    joined.connect_and_join("Idle", "joined");
    let mut lurker = Raw::open(server.local_addr());
    let t0 = Instant::now();
    assert!(lurker.closed_within(Duration::from_secs(10)), "the lurker is closed");
    assert!(t0.elapsed() >= idle * 4 / 5, "not before its idle timeout ({:?})", t0.elapsed());
    // The joined session, as silent, is timed by its heartbeats (the session timeout).
    std::thread::sleep(idle);
    assert_eq!(federates_in(&mut admin, "Idle"), 1);
    assert!(!joined.closed_within(Duration::from_millis(100)));
}

#[test]
fn a_message_that_never_completes_is_closed_at_the_frame_timeout() {
    let frame = Duration::from_millis(500);
    let (_rti, server) = server_with(ServerLimits { frame_timeout: frame, ..ServerLimits::default() });
    let mut loris = Raw::open(server.local_addr());
    let mut heartbeat = Vec::new();
    encode_message(&mut heartbeat, MessageType::Heartbeat, 1, loris.session, NO_SEQ, &[0u8; 100]);
    // Ten bytes of it, then a byte now and then: bytes keep arriving, the message never does.
    loris.send_bytes(&heartbeat[..10]);
    let t0 = Instant::now();
    let mut closed = false;
    for b in &heartbeat[10..40] {
        if loris.closed_within(Duration::from_millis(150)) {
            closed = true;
            break;
        }
        loris.send_bytes(&[*b]);
    }
    assert!(closed || loris.closed_within(Duration::from_secs(5)), "the slow message's connection is closed");
    assert!(t0.elapsed() >= frame * 4 / 5, "not before the frame timeout ({:?})", t0.elapsed());
}

#[test]
fn partial_messages_of_all_connections_share_one_budget() {
    let (_rti, server) = server_with(ServerLimits {
        partial_frame_bytes: 64 * 1024,
        max_frame: 1024 * 1024,
        ..ServerLimits::default()
    });
    let mut a = Raw::open(server.local_addr());
    let mut b = Raw::open(server.local_addr());
    let big = |session| {
        let mut m = Vec::new();
        encode_message(&mut m, MessageType::Heartbeat, 1, session, NO_SEQ, &vec![0u8; 100 * 1024]);
        m
    };
    let (ma, mb) = (big(a.session), big(b.session));
    a.send_bytes(&ma[..40 * 1024]);
    std::thread::sleep(Duration::from_millis(200));
    b.send_bytes(&mb[..40 * 1024]);
    assert!(b.closed_within(Duration::from_secs(5)), "the connection past the budget is closed");
    // The other one's message completes and is answered.
    a.send_bytes(&ma[40 * 1024..]);
    let (h, _) = a.read(Duration::from_secs(5)).expect("an answer to the completed heartbeat");
    assert_eq!(h.kind, MessageType::HeartbeatResponse);
}
