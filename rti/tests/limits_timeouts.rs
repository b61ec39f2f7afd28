//! Connections that hold the server without using it are dropped at their timeouts:
//! a slow handshake, an idle connection that never joins, a frame that trickles in.
//! Joined federates are never dropped for being quiet unless configured.
#![allow(clippy::unwrap_used)]

mod util;

use std::io::Write;
use std::time::{Duration, Instant};

use cb3a_rti::wire::{PROTOCOL_VERSION, encode_frame, pb};
use cb3a_rti::*;
use util::raw::Raw;
use util::*;

fn server(limits: ServerLimits) -> ServerHandle {
    tcp_server_with(ServerConfig { limits, ..ServerConfig::default() })
}

fn hello_bytes() -> Vec<u8> {
    let mut out = Vec::new();
    let hello =
        pb::Hello { protocol_version: PROTOCOL_VERSION, client_name: "slow".into(), secret: String::new() };
    encode_frame(&pb::ClientFrame { id: 0, body: Some(pb::client_frame::Body::Hello(hello)) }, &mut out);
    out
}

/// Writes `bytes` one at a time, `gap` apart, until the server closes or they run out;
/// returns when the server closed the connection, measured from the first byte.
fn trickle(raw: &mut Raw, bytes: &[u8], gap: Duration) -> Option<Duration> {
    let start = Instant::now();
    for b in bytes {
        if raw.s.write_all(&[*b]).is_err() {
            return Some(start.elapsed());
        }
        if raw.closed_within(gap) {
            return Some(start.elapsed());
        }
    }
    None
}

#[test]
fn slow_loris_handshake_is_dropped_at_the_handshake_timeout() {
    let s = server(ServerLimits { handshake_timeout: Duration::from_millis(800), ..ServerLimits::default() });
    let mut raw = Raw::open(&s.local_addr().to_string());
    // 200 ms per byte: the whole Hello would take seconds.
    let hello = hello_bytes();
    assert!(hello.len() > 8);
    let closed = trickle(&mut raw, &hello, Duration::from_millis(200)).expect("never closed");
    assert!(closed >= Duration::from_millis(700) && closed < Duration::from_secs(5), "{closed:?}");
}

#[test]
fn idle_connection_that_never_joins_is_dropped_and_a_quiet_federate_is_not() {
    let s = server(ServerLimits { idle_timeout: Duration::from_millis(600), ..ServerLimits::default() });
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut quiet = Fed::join(&ep, "f", "quiet");
    let start = Instant::now();
    let mut idle = Raw::welcome(&s.local_addr().to_string());
    assert!(idle.closed_within(Duration::from_secs(5)), "idle connection kept");
    let after = start.elapsed();
    assert!(after >= Duration::from_millis(500), "{after:?}");
    // The joined federate said nothing for longer than the idle timeout.
    std::thread::sleep(Duration::from_millis(900));
    still_served(&mut quiet, "quiet-but-joined");
}

#[test]
fn frame_trickling_in_is_dropped_at_the_frame_timeout_though_bytes_keep_coming() {
    let s = server(ServerLimits {
        frame_timeout: Duration::from_millis(700),
        idle_timeout: Duration::from_secs(60),
        ..ServerLimits::default()
    });
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut good = Fed::join(&ep, "f", "good");
    let mut raw = Raw::welcome(&s.local_addr().to_string());
    // A 100-byte frame announced, then one byte every 100 ms: never idle, never complete.
    let mut bytes = vec![100u8];
    bytes.extend([0u8; 99]);
    let closed = trickle(&mut raw, &bytes, Duration::from_millis(100)).expect("never closed");
    assert!(closed >= Duration::from_millis(600) && closed < Duration::from_secs(5), "{closed:?}");
    still_served(&mut good, "after-slow-frame");
}

#[test]
fn joined_idle_timeout_when_set_resigns_a_silent_federate() {
    let s = server(ServerLimits {
        joined_idle_timeout: Some(Duration::from_millis(500)),
        ..ServerLimits::default()
    });
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut watcher = Fed::join(&ep, "f", "watcher");
    let silent = Fed::join(&ep, "f", "silent");
    let count = |w: &mut Fed| {
        let list = w.rti.list_federation_executions().unwrap();
        list.iter().find(|f| f.name == "f").map(|f| f.federate_count)
    };
    assert_eq!(count(&mut watcher), Some(2));
    // The watcher keeps talking; the silent one says nothing.
    let deadline = Instant::now() + Duration::from_secs(5);
    while count(&mut watcher) == Some(2) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(100));
    }
    assert_eq!(count(&mut watcher), Some(1), "the silent federate was not resigned");
    drop(silent);
}
