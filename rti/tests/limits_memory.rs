//! Memory goes back after a burst: 200 connections each holding 1 MiB of a 16 MiB frame,
//! and a flood queued for a federate that stopped reading, three times over. After each
//! burst the server's own accounting returns to zero and its resident memory to within a
//! bound of where it started (no ratchet from cycle to cycle).
#![allow(clippy::unwrap_used)]

mod util;

use std::io::Write;
use std::net::TcpStream;
use std::time::{Duration, Instant};

use cb3a_rti::wire::{PROTOCOL_VERSION, encode_frame, pb};
use cb3a_rti::*;
use util::child::{ChildServer, child_server};
use util::*;

const PARTIAL_CONNECTIONS: usize = 200;
const PARTIAL_BYTES: usize = 1024 * 1024;
const FLOOD_UPDATES: usize = 12_000;
const PAYLOAD: usize = 4096;
/// Resident memory the server may keep after a burst, above where it started.
const KEPT: usize = 48 << 20;

/// The server's accounting: (partial frame bytes, send queue bytes, open connections).
fn buffered(server: &mut ChildServer) -> (usize, usize, usize) {
    let line = server.ask("buffered");
    let v: Vec<usize> =
        line.strip_prefix("BUFFERED ").unwrap().split(' ').map(|x| x.parse().unwrap()).collect();
    (v[0], v[1], v[2])
}

/// A connection past `Hello` that has sent 1 MiB of a frame announcing 16 MiB.
fn partial_frame(addr: &str) -> TcpStream {
    let mut s = TcpStream::connect(addr).unwrap();
    let mut out = Vec::new();
    let hello =
        pb::Hello { protocol_version: PROTOCOL_VERSION, client_name: "burst".into(), secret: String::new() };
    encode_frame(&pb::ClientFrame { id: 0, body: Some(pb::client_frame::Body::Hello(hello)) }, &mut out);
    // Varint of 16 MiB - 1: just under the default frame limit.
    out.extend([0xff, 0xff, 0xff, 0x07]);
    out.extend(std::iter::repeat_n(0x22, PARTIAL_BYTES));
    s.write_all(&out).unwrap();
    s
}

/// A publisher floods a subscriber that never reads until the server gives up on it.
fn flood(ep: &Endpoint, cycle: usize) {
    let federation = format!("flood-{cycle}");
    create(ep, &federation, FederationOptions::default());
    let mut publisher = Fed::join(ep, &federation, "publisher");
    let h = handles(&mut publisher.rti);
    publisher.rti.publish_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let mut stopped = Fed::join(ep, &federation, "stopped");
    stopped.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    let object = publisher.rti.register_object_instance(h.vehicle).unwrap();
    let payload = bytes(&[9u8; PAYLOAD]);
    for _ in 0..FLOOD_UPDATES {
        publisher
            .rti
            .update_attribute_values(object, vec![(h.position, payload.clone())], b"", None)
            .unwrap();
    }
    publisher.rti.flush().unwrap();
    // The server gave up on the stopped reader: it is no longer in the federation.
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        let count = publisher.rti.list_federation_executions().unwrap();
        if count.iter().find(|f| f.name == federation).is_some_and(|f| f.federate_count == 1) {
            break;
        }
        assert!(Instant::now() < deadline, "the stopped reader was never given up");
        std::thread::sleep(Duration::from_millis(50));
    }
    publisher.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
}

/// Waits until the server's accounting is back to nothing held and no connection open.
fn settled(server: &mut ChildServer) -> (usize, usize, usize) {
    let deadline = Instant::now() + Duration::from_secs(30);
    loop {
        let b = buffered(server);
        if b == (0, 0, 0) {
            return b;
        }
        assert!(Instant::now() < deadline, "the server still holds {b:?} (partial, queued, connections)");
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn after_a_burst_the_accounting_returns_to_zero_and_memory_to_near_its_start() {
    let Some(mut server) = child_server(4096, 3000) else { return };
    let ep: Endpoint = format!("tcp://{}", server.addr).parse().unwrap();
    // Warm up (a federation round trip) so that the start includes the server's own needs.
    flood(&ep, 0);
    settled(&mut server);
    let start = server.rss();
    for cycle in 1..=3 {
        let held: Vec<TcpStream> = (0..PARTIAL_CONNECTIONS).map(|_| partial_frame(&server.addr)).collect();
        let want = PARTIAL_CONNECTIONS * PARTIAL_BYTES * 9 / 10;
        let deadline = Instant::now() + Duration::from_secs(30);
        let mut partial = 0;
        while partial < want {
            assert!(Instant::now() < deadline, "only {partial} partial bytes held");
            std::thread::sleep(Duration::from_millis(20));
            partial = buffered(&mut server).0;
        }
        let peak = server.rss();
        flood(&ep, cycle);
        let peak = peak.max(server.rss());
        drop(held);
        settled(&mut server);
        // The server trims on its next look at its holdings (every 200 ms).
        let deadline = Instant::now() + Duration::from_secs(3);
        let mut after = server.rss();
        while after > start + KEPT && Instant::now() < deadline {
            std::thread::sleep(Duration::from_millis(100));
            after = server.rss();
        }
        println!(
            "cycle {cycle}: server RSS {} MB at start, {} MB in the burst ({} MB of partial frames held), {} MB after",
            start >> 20,
            peak >> 20,
            partial >> 20,
            after >> 20
        );
        assert!(peak > start + (100 << 20), "the burst did not reach the server ({} MB)", peak >> 20);
        assert!(
            after <= start + KEPT,
            "cycle {cycle}: the server kept {} MB after the burst (start {} MB, bound +{} MB)",
            after >> 20,
            start >> 20,
            KEPT >> 20
        );
    }
}
