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
/// notice) when unset.
pub fn shared_dir(test: &str) -> Option<PathBuf> {
    let Ok(v) = std::env::var("CB3A_SHARED") else {
        println!("{test}: CB3A_SHARED is not set; skipping (set it to ../shared from the workspace root)");
        return None;
    };
    let p = PathBuf::from(v);
    Some(if p.is_absolute() { p } else { PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join(p) })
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
