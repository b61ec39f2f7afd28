//! The GeoSurv II mission with every federate in its own process speaking the HLA 4
//! Federate Protocol (`--rti fedpro://HOST:PORT`) to `cb3a rti`: it ends as the
//! in-process run does, to the same landing point, with the same SBED state transitions.
#![allow(clippy::unwrap_used)]

use std::process::{Command, Stdio};
use std::time::Duration;

mod common;

use common::{BIN, COMPONENTS, Guard, MISSION, start_rti_with_fedpro, wait_with_timeout};

/// SBED's state transitions ("<time>  sbed  <time> <event>: <from> -> <to> ..."), in
/// order: the one-process run and the SBED process print them alike.
fn transitions(text: &str) -> Vec<String> {
    text.lines()
        .filter(|l| l.contains(" -> ") && l.split_whitespace().nth(1) == Some("sbed"))
        .map(|l| l.trim().to_string())
        .collect()
}

#[test]
fn the_mission_over_the_federate_protocol_lands_where_the_in_process_run_lands() {
    let (_rti, _, addr) = start_rti_with_fedpro();
    let dir = tempfile::tempdir().unwrap();
    let mut feds: Vec<(String, Guard)> = COMPONENTS
        .iter()
        .map(|name| {
            let log = std::fs::File::create(dir.path().join(format!("{name}.out"))).unwrap();
            let child = Command::new(BIN)
                .args(["federate", name, "--scenario", MISSION, "--rti", &addr])
                .stdout(log)
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            (name.to_string(), Guard(child))
        })
        .collect();
    let read = |name: &str| std::fs::read_to_string(dir.path().join(format!("{name}.out"))).unwrap();
    for (name, fed) in &mut feds {
        let ok = wait_with_timeout(&mut fed.0, Duration::from_secs(400));
        let code = fed.0.try_wait().ok().flatten().and_then(|s| s.code());
        assert!(ok, "federate {name} did not finish successfully (exit {code:?}):\n{}", read(name));
    }
    let one = Command::new(BIN).args(["run", MISSION]).output().unwrap();
    assert!(one.status.success(), "in-process run failed: {}", String::from_utf8_lossy(&one.stderr));
    let one = String::from_utf8_lossy(&one.stdout).to_string();

    let outcome = |text: &str| {
        let l = text.lines().find(|l| l.contains("outcome:"))?;
        Some(l.get(l.find("outcome:")?..)?.trim().to_string())
    };
    let gcs = read("gcs");
    assert!(gcs.contains("outcome: completed"), "ground station saw no completed outcome:\n{gcs}");
    assert_eq!(outcome(&gcs), outcome(&one), "the mission's outcome");
    let landing = |text: &str| {
        let l = text.lines().find(|l| l.contains("landed under the parachute"))?;
        Some(l.get(l.find("landed")?..)?.trim().to_string())
    };
    assert_eq!(landing(&read("aircraft")), landing(&one), "the landing point");
    assert!(landing(&one).is_some());
    let sbed = transitions(&read("sbed"));
    let want = transitions(&one);
    assert!(want.len() > 5, "the in-process run's SBED transitions: {want:?}");
    assert_eq!(sbed, want, "SBED's state log over the Federate Protocol");
}
