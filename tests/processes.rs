//! Every federate as its own process against `cb3a rti` over TCP, without code changes:
//! the mission ends as it does in one process, to the same landing point.
#![allow(clippy::unwrap_used)]

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::{BIN, COMPONENTS, Guard, MISSION, in_process_landing_line, start_rti};

fn wait_with_timeout(child: &mut Child, timeout: Duration) -> bool {
    let deadline = Instant::now() + timeout;
    while Instant::now() < deadline {
        if let Ok(Some(status)) = child.try_wait() {
            return status.success();
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    false
}

/// Starts one `cb3a federate` process per component, logging to files in `dir`.
fn start_federates(addr: &str, dir: &std::path::Path) -> Vec<(String, Guard)> {
    COMPONENTS
        .iter()
        .map(|name| {
            let log = std::fs::File::create(dir.join(format!("{name}.out"))).unwrap();
            let child = Command::new(BIN)
                .args(["federate", name, "--scenario", MISSION, "--rti", addr])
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
