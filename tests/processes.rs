//! Every federate as its own process against `cb3a rti` over TCP, without code changes:
//! the mission ends as it does in one process, to the same landing point.
#![allow(clippy::unwrap_used)]

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const BIN: &str = env!("CARGO_BIN_EXE_cb3a");
const MISSION: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/federations/geosurv2/mission.toml");
const COMPONENTS: &[&str] =
    &["gcs", "sbed", "planner", "autopilot", "recovery", "gps", "detector", "aircraft"];

/// Kills the child when the test ends, passed or not.
struct Guard(Child);

impl Drop for Guard {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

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

fn in_process_landing_line() -> String {
    let out = Command::new(BIN).args(["run", MISSION]).output().unwrap();
    assert!(out.status.success(), "in-process run failed: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    text.lines().find(|l| l.contains("landed under the parachute")).unwrap().trim().to_string()
}

#[test]
fn the_mission_runs_with_every_federate_in_its_own_process() {
    let mut rti = Guard(
        Command::new(BIN)
            .args(["rti", "--listen", "127.0.0.1:0"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap(),
    );
    let mut first = String::new();
    BufReader::new(rti.0.stdout.take().unwrap()).read_line(&mut first).unwrap();
    let addr = first.trim().rsplit(' ').next().unwrap().to_string();
    assert!(addr.starts_with("tcp://127.0.0.1:"), "unexpected first line {first:?}");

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
    for (name, fed) in &mut feds {
        assert!(wait_with_timeout(&mut fed.0, Duration::from_secs(120)), "federate {name} did not finish");
    }
    let read = |name: &str| std::fs::read_to_string(dir.path().join(format!("{name}.out"))).unwrap();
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
