//! What the root integration tests that start `cb3a` processes share: the binary, the
//! mission, a guard that kills a child when the test ends, and a `cb3a rti` on a free port.
// Each test crate includes this module and uses only part of it.
#![allow(dead_code)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

pub const BIN: &str = env!("CARGO_BIN_EXE_cb3a");
pub const MISSION: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/federations/geosurv2/mission.toml");
pub const COMPONENTS: &[&str] =
    &["gcs", "sbed", "planner", "autopilot", "recovery", "gps", "detector", "aircraft"];

/// Kills the child when the test ends, passed or not.
pub struct Guard(pub Child);

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// The "landed under the parachute" line of the mission flown in one process.
pub fn in_process_landing_line() -> String {
    let out = Command::new(BIN).args(["run", MISSION]).output().unwrap();
    assert!(out.status.success(), "in-process run failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    text.lines().find(|l| l.contains("landed under the parachute")).unwrap().trim().to_string()
}

/// Starts `cb3a rti` on an ephemeral loopback port, with `extra` arguments and without a
/// secret inherited from the environment, and returns it with its `tcp://` address.
pub fn start_rti(extra: &[&str]) -> (Guard, String) {
    let mut rti = Guard(
        Command::new(BIN)
            .args(["rti", "--listen", "127.0.0.1:0"])
            .args(extra)
            .env_remove(cb3a_rti::SECRET_ENV)
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let mut first = String::new();
    BufReader::new(rti.0.stdout.take().unwrap()).read_line(&mut first).unwrap();
    let addr = first.trim().rsplit(' ').next().unwrap().to_string();
    assert!(addr.starts_with("tcp://127.0.0.1:"), "unexpected first line {first:?}");
    (rti, addr)
}
