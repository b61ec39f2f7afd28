//! Every federate as its own process against `cb3a rti` over TCP, without code changes:
//! the mission ends as it does in one process, to the same landing point.
#![allow(clippy::unwrap_used)]

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{BIN, COMPONENTS, Guard, MISSION, in_process_landing_line, start_rti, wait_with_timeout};

/// Starts one `cb3a federate` process per component, logging to files in `dir`.
fn start_federates(addr: &str, dir: &std::path::Path) -> Vec<(String, Guard)> {
    start_federates_via(|_| addr.to_string(), dir)
}

/// As [`start_federates`], each component connecting to the RTI address `addr_of` gives it.
fn start_federates_via(addr_of: impl Fn(&str) -> String, dir: &std::path::Path) -> Vec<(String, Guard)> {
    COMPONENTS
        .iter()
        .map(|name| {
            let addr = addr_of(name);
            let log = std::fs::File::create(dir.join(format!("{name}.out"))).unwrap();
            let child = Command::new(BIN)
                .args(["federate", name, "--scenario", MISSION, "--rti", &addr])
                .stdout(log)
                .stderr(Stdio::null())
                .spawn()
                .unwrap();
            (name.to_string(), Guard(child))
        })
        .collect()
}

#[test]
fn the_mission_runs_with_every_federate_in_its_own_process() {
    let (_rti, addr) = start_rti(&[]);
    let dir = tempfile::tempdir().unwrap();
    let mut feds = start_federates(&addr, dir.path());
    let read = |name: &str| std::fs::read_to_string(dir.path().join(format!("{name}.out"))).unwrap();
    for (name, fed) in &mut feds {
        let ok = wait_with_timeout(&mut fed.0, Duration::from_secs(120));
        let code = fed.0.try_wait().ok().flatten().and_then(|s| s.code());
        assert!(ok, "federate {name} did not finish successfully (exit {code:?}):\n{}", read(name));
    }
    let gcs = read("gcs");
    assert!(gcs.contains("outcome: completed"), "ground station saw no completed outcome:\n{gcs}");
    let sbed = read("sbed");
    for state in ["Launch", "FlyRoute", "FlySurvey", "WindEstimationPass", "Release", "SystemShutdown"] {
        assert!(
            sbed.contains(&format!("enter {state}")) || sbed.contains(&format!(", {state}")),
            "SBED never entered {state}"
        );
    }
    let landing = read("aircraft")
        .lines()
        .find(|l| l.contains("landed under the parachute"))
        .unwrap()
        .trim()
        .to_string();
    assert_eq!(landing, in_process_landing_line(), "separate processes must land where one process does");
}

/// Waits for every federate to exit successfully; returns the aircraft's landing line.
fn landing_of(feds: &mut [(String, Guard)], dir: &std::path::Path, timeout: Duration) -> String {
    let read = |name: &str| std::fs::read_to_string(dir.join(format!("{name}.out"))).unwrap();
    for (name, fed) in feds.iter_mut() {
        let ok = wait_with_timeout(&mut fed.0, timeout);
        let code = fed.0.try_wait().ok().flatten().and_then(|s| s.code());
        assert!(ok, "federate {name} did not finish successfully (exit {code:?}):\n{}", read(name));
    }
    read("aircraft").lines().find(|l| l.contains("landed under the parachute")).unwrap().trim().to_string()
}

/// The start race: the detector and the aircraft reach the RTI through a relay that
/// delays every chunk by 20 ms each way (as host 3 of `scripts/netns-mission.sh --fault
/// latency`) for the first 15 s, the start (the rest at full speed, so the test is short). Before the MOM + synchronization-point barrier, the others started once
/// these two had *joined*, before they had subscribed, so they missed the first messages
/// and the mission landed elsewhere. Now time starts only when every member has declared.
#[test]
fn members_behind_a_20ms_link_start_with_the_others_and_land_where_one_process_does() {
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    if Command::new(&python).arg("--version").output().is_err() {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "{python} is not on PATH (CI=true)");
        eprintln!("{python} not on PATH: skipping the latency-relay mission");
        return;
    }
    let (_rti, addr) = start_rti(&[]);
    let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let relay_script = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/netns-relay.py");
    let target = addr.trim_start_matches("tcp://");
    let mut relay = Guard(
        Command::new(&python)
            .args([
                relay_script,
                &format!("127.0.0.1:{port}"),
                target,
                "--latency",
                "20",
                "--latency-for",
                "15",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let mut first = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(relay.0.stdout.take().unwrap()), &mut first)
        .unwrap();
    assert!(first.starts_with("relaying"), "relay did not start: {first:?}");
    let slow = format!("tcp://127.0.0.1:{port}");
    let dir = tempfile::tempdir().unwrap();
    let mut feds = start_federates_via(
        |name| if matches!(name, "detector" | "aircraft") { slow.clone() } else { addr.clone() },
        dir.path(),
    );
    let landing = landing_of(&mut feds, dir.path(), Duration::from_secs(400));
    assert_eq!(
        landing,
        in_process_landing_line(),
        "members behind a slow link must land where one process does"
    );
}

#[test]
fn a_federate_that_dies_stops_the_others_with_an_error_not_silently() {
    let (_rti, addr) = start_rti(&[]);
    let dir = tempfile::tempdir().unwrap();
    let mut feds = start_federates(&addr, dir.path());
    // Let the federation get going, then kill the autopilot mid-mission.
    std::thread::sleep(Duration::from_millis(1500));
    let (_, autopilot) = feds.iter_mut().find(|(n, _)| n == "autopilot").unwrap();
    autopilot.0.kill().unwrap();
    let _ = autopilot.0.wait();
    for (name, fed) in feds.iter_mut().filter(|(n, _)| n != "autopilot") {
        let deadline = Instant::now() + Duration::from_secs(60);
        let status = loop {
            if let Some(s) = fed.0.try_wait().unwrap() {
                break s;
            }
            assert!(Instant::now() < deadline, "{name} kept running after the autopilot died");
            std::thread::sleep(Duration::from_millis(50));
        };
        assert_eq!(status.code(), Some(4), "{name} must report the lost member with exit code 4");
    }
}
