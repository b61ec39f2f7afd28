//! Connection and federate counts are bounded, and running out of file descriptors
//! refuses newcomers without disturbing the federates already served.
#![allow(clippy::unwrap_used)]

mod util;

use std::time::{Duration, Instant};

use cb3a_rti::wire::{PROTOCOL_VERSION, pb};
use cb3a_rti::*;
use util::child::child_server;
use util::raw::Raw;
use util::*;

/// What the server answered a fresh connection's `Hello` with.
fn answer(addr: &str) -> (Raw, Result<(), String>) {
    let mut r = Raw::open(addr);
    r.hello(PROTOCOL_VERSION);
    let got = match r.next().and_then(|f| f.body) {
        Some(pb::server_frame::Body::Welcome(_)) => Ok(()),
        Some(pb::server_frame::Body::Refused(x)) => Err(x.reason),
        other => Err(format!("no answer: {other:?}")),
    };
    (r, got)
}

#[test]
fn connections_beyond_the_maximum_are_refused_until_one_closes() {
    let limits = ServerLimits { max_connections: 4, ..ServerLimits::default() };
    let s = tcp_server_with(ServerConfig { limits, ..ServerConfig::default() });
    let addr = s.local_addr().to_string();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut good = Fed::join(&ep, "f", "good");
    // `create` disconnected again: the good federate holds one slot.
    let mut held: Vec<Raw> = (0..3).map(|_| Raw::welcome(&addr)).collect();
    let (_r, refused) = answer(&addr);
    let reason = refused.unwrap_err();
    assert!(reason.contains("server full"), "{reason}");
    still_served(&mut good, "while-full");
    drop(held.pop());
    // The slot comes back once the server has seen the close.
    let deadline = Instant::now() + Duration::from_secs(5);
    loop {
        let (r, got) = answer(&addr);
        if got.is_ok() {
            held.push(r);
            break;
        }
        assert!(Instant::now() < deadline, "slot never came back: {got:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_federation_admits_at_most_its_maximum_of_federates() {
    let limits = ServerLimits { max_federates_per_federation: 2, ..ServerLimits::default() };
    let s = tcp_server_with(ServerConfig { limits, ..ServerConfig::default() });
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    create(&ep, "g", FederationOptions::default());
    let mut a = Fed::join(&ep, "f", "a");
    let _b = Fed::join(&ep, "f", "b");
    let mut c = Fed::connect(&ep);
    let e = c.rti.join_federation_execution("c", "test", "f").unwrap_err();
    assert!(e.to_string().contains("max_federates_per_federation"), "{e}");
    // Another federation is counted on its own; the refused one may join after a resign.
    c.rti.join_federation_execution("c", "test", "g").unwrap();
    c.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    a.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    c.rti.join_federation_execution("c", "test", "f").unwrap();
}

#[test]
fn out_of_file_descriptors_refuses_newcomers_and_keeps_serving_the_others() {
    let Some(mut server) = child_server(40, 100_000) else { return };
    let ep: Endpoint = format!("tcp://{}", server.addr).parse().unwrap();
    create(&ep, "f", FederationOptions::default());
    let mut a = Fed::join(&ep, "f", "a");
    let mut b = Fed::join(&ep, "f", "b");
    let h = handles(&mut a.rti);
    b.rti.subscribe_interaction_class(h.ping).unwrap();
    a.rti.publish_interaction_class(h.ping).unwrap();
    // Fill the descriptor table with idle connections until the server refuses one.
    let mut held = Vec::new();
    let mut refusal = None;
    for _ in 0..100 {
        let (r, got) = answer(&server.addr);
        match got {
            Ok(()) => held.push(r),
            Err(reason) => {
                refusal = Some(reason);
                break;
            }
        }
    }
    let reason = refusal.expect("100 connections accepted under a limit of 40 descriptors");
    assert!(reason.contains("out of file descriptors"), "{reason}");
    assert!(held.len() > 20, "only {} connections before the refusal", held.len());
    // The federates already joined are unaffected, and a second refusal comes as quickly.
    a.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"still here"))], b"", None).unwrap();
    a.rti.flush().unwrap();
    b.wait(|c| matches!(c, Callback::ReceiveInteraction { .. }));
    let (_r, again) = answer(&server.addr);
    assert!(again.is_err(), "accepted while out of descriptors");
    // Freed descriptors make the server accept again; it never stopped.
    held.clear();
    let deadline = Instant::now() + Duration::from_secs(10);
    while answer(&server.addr).1.is_err() {
        assert!(Instant::now() < deadline, "the server did not recover");
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(server.child.try_wait().unwrap().is_none(), "the server exited");
    still_served(&mut a, "after-exhaustion");
}
