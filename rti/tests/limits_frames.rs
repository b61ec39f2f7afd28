//! Bytes of incomplete frames are capped across all connections: a crowd announcing
//! huge frames gets memory only for the bytes it sends, and only up to the cap.
#![allow(clippy::unwrap_used)]

mod util;

use std::io::Write;
use std::time::Duration;

use cb3a_rti::*;
use util::raw::Raw;
use util::*;

/// The length prefix of a 16 MiB frame (the default maximum), then `n` bytes of it.
fn partial_16mib(raw: &mut Raw, n: usize) {
    let mut v = vec![0x80, 0x80, 0x80, 0x08];
    v.resize(4 + n, 0x42);
    raw.s.write_all(&v).unwrap();
}

#[test]
fn partial_frames_beyond_the_shared_cap_close_the_connection_that_asks() {
    let limits = ServerLimits { partial_frame_bytes: 1024 * 1024, ..ServerLimits::default() };
    let s = tcp_server_with(ServerConfig { limits, ..ServerConfig::default() });
    let addr = s.local_addr().to_string();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut good = Fed::join(&ep, "f", "good");
    let mut crowd: Vec<Raw> = (0..3).map(|_| Raw::welcome(&addr)).collect();
    for raw in &mut crowd {
        partial_16mib(raw, 300 * 1024);
    }
    // 900 KiB held: under the cap, nobody is closed.
    for raw in &mut crowd {
        assert!(!raw.closed_within(Duration::from_millis(100)), "closed under the cap");
    }
    let mut fourth = Raw::welcome(&addr);
    partial_16mib(&mut fourth, 300 * 1024);
    assert!(fourth.closed_within(Duration::from_secs(5)), "the cap was not enforced");
    still_served(&mut good, "after-cap");
    // What the closed connections held is given back to the budget.
    crowd.clear();
    std::thread::sleep(Duration::from_millis(200));
    let mut later: Vec<Raw> = (0..3).map(|_| Raw::welcome(&addr)).collect();
    for raw in &mut later {
        partial_16mib(raw, 300 * 1024);
    }
    for raw in &mut later {
        assert!(!raw.closed_within(Duration::from_millis(100)), "budget not returned");
    }
}

/// A frame of megabytes, taking many reads, is still served:
/// the buffer grows with the bytes, and goes back once the frame is decoded.
#[test]
fn a_frame_larger_than_one_read_is_served() {
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "f", FederationOptions::default());
    let mut good = Fed::join(&ep, "f", "good");
    // 2 MB of object class name: a valid request, answered with NameNotFound.
    let name = "x".repeat(2_000_000);
    let e = good.rti.get_object_class_handle(&name).unwrap_err();
    assert_eq!(e.hla_name(), "NameNotFound");
    still_served(&mut good, "after-large");
}
