//! The GeoSurv II mission across network namespaces (one RTI host, three federate hosts,
//! veth links, addresses only inside the namespaces) by `scripts/netns-mission.sh`: the
//! outcome, landing point and SBED state log equal the in-process run. Needs root; under
//! `CI=true` as root it must run.
#![allow(clippy::unwrap_used)]

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_cb3a");
const SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/netns-mission.sh");

fn is_root() -> bool {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status.lines().find(|l| l.starts_with("Uid:")).and_then(|l| l.split_whitespace().nth(1)) == Some("0")
}

#[test]
fn the_mission_across_network_namespaces_equals_the_in_process_run() {
    if !is_root() {
        eprintln!("not root: the network-namespace mission is skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new("bash")
        .args([SCRIPT, "--cb3a", BIN, "--timeout", "280", "--out"])
        .arg(dir.path())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    if out.status.code() == Some(2) {
        // Root without namespaces or iproute2 (a restricted container).
        assert!(std::env::var("CI").as_deref() != Ok("true"), "cannot run under CI: {stderr}");
        eprintln!("network namespaces unavailable: {stderr}");
        return;
    }
    assert!(out.status.success(), "{stdout}\n{stderr}");
    assert!(stdout.contains("equal"), "{stdout}");
}
