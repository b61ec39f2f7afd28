//! Shared helpers for the integration tests: reading the real capture through
//! `$CB3A_SHARED`, hex, and a private central per test.
#![allow(dead_code, clippy::unwrap_used)]

use std::path::PathBuf;

/// One line of `cmu-ipc-wire-capture.log`: who sent it to whom, and the bytes.
#[derive(Debug, Clone)]
pub struct Event {
    /// "c1", "c2", ...
    pub client: String,
    /// true: central -> client
    pub from_central: bool,
    pub bytes: Vec<u8>,
}

pub fn unhex(s: &str) -> Vec<u8> {
    (0..s.len() / 2).map(|i| u8::from_str_radix(&s[2 * i..2 * i + 2], 16).unwrap()).collect()
}

pub fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// `$CB3A_SHARED`, resolved against the workspace root when relative; `None` (after a
/// notice) when unset. Unset under CI (`CI=true`) or set to a folder that does not exist
/// is a failure: a suite that skips proves nothing (the rule of `cb3a_test_support::fixtures`).
pub fn shared_dir(test: &str) -> Option<PathBuf> {
    let Ok(v) = std::env::var("CB3A_SHARED") else {
        let ci = std::env::var("CI").is_ok_and(|v| v == "true" || v == "1");
        assert!(!ci, "{test}: CB3A_SHARED is not set under CI (scripts/test.sh sets it to ../shared)");
        println!("{test}: CB3A_SHARED is not set; skipping (set it to ../shared from the workspace root)");
        return None;
    };
    let p = PathBuf::from(&v);
    let p = if p.is_absolute() { p } else { PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(p) };
    assert!(p.is_dir(), "{test}: CB3A_SHARED={v} names nothing (looked for {})", p.display());
    Some(p)
}

pub fn load_capture(test: &str) -> Option<Vec<Event>> {
    let dir = shared_dir(test)?;
    let path = dir.join("brief/vectors/cmu-ipc-wire-capture.log");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut events = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let parts: Vec<&str> = line.split_whitespace().collect();
        let [_, dir, len, data] = parts[..] else { panic!("line {}: not 'ts dir len hex'", n + 1) };
        let (from, to) = dir.split_once("->").unwrap();
        let from_central = from == "central";
        let client = if from_central { to } else { from }.to_string();
        let bytes = unhex(data);
        assert_eq!(bytes.len(), len.parse::<usize>().unwrap(), "line {}", n + 1);
        events.push(Event { client, from_central, bytes });
    }
    Some(events)
}

use std::io::{Read, Write};
use std::net::TcpStream;
use std::time::Duration;

use cb3a_ipc::central::{self, CentralConfig, CentralHandle};
use cb3a_ipc::wire::{ClassId, Header, encode_parts};
use cb3a_test_support::SharedBuf;

/// A central of our own on a free loopback port.
pub fn private_central() -> CentralHandle {
    central::start(&CentralConfig::on_port(0)).unwrap()
}

/// Ours in direct mode (`cb3a ipc central --direct`), on a free loopback port.
pub fn private_direct_central() -> CentralHandle {
    central::start(&CentralConfig { direct: true, ..CentralConfig::on_port(0) }).unwrap()
}

/// A hand-driven connection for sending frames a well-behaved module never would.
pub struct RawClient {
    pub stream: TcpStream,
}

impl RawClient {
    pub fn connect(addr: &str) -> RawClient {
        let mut stream = TcpStream::connect(addr).unwrap();
        stream.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
        let mut boot = [0u8; 137];
        stream.read_exact(&mut boot).unwrap();
        RawClient { stream }
    }

    pub fn send(&mut self, intent: i32, class_word: u32, body: &[u8]) {
        let h = Header {
            parent_ref: -1,
            intent,
            class_id: ClassId::from_word(class_word).unwrap(),
            dispatch_ref: -1,
            msg_ref: 1,
        };
        let mut out = Vec::new();
        encode_parts(&h, &[], body, &mut out);
        self.stream.write_all(&out).unwrap();
    }

    /// True once central has closed this connection (EOF or reset).
    pub fn closed_by_central(&mut self) -> bool {
        let mut buf = [0u8; 256];
        loop {
            match self.stream.read(&mut buf) {
                Ok(0) => return true,
                Ok(_) => continue,
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => return true,
                Err(_) => return false,
            }
        }
    }
}
pub mod cmu;

/// What this thread logs (`level` and up) while the guard lives, for tests that check a
/// module says what happened.
pub fn capture_logs(level: tracing::Level) -> (SharedBuf, tracing::subscriber::DefaultGuard) {
    let buf = SharedBuf::new();
    let sink = buf.clone();
    let subscriber = tracing_subscriber::fmt()
        .with_max_level(level)
        .with_ansi(false)
        .with_writer(move || sink.clone())
        .finish();
    (buf, tracing::subscriber::set_default(subscriber))
}
