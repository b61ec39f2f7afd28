//! Record and replay: a replay of a recorded run reproduces its state log byte for byte
//! without the middleware; re-driving SBED alone with the same chart reproduces its part of
//! the log and publishes exactly what it published; a changed chart is caught where it
//! first acts differently; a damaged recording is refused with an error, never a panic.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use cb3a_federates::component::LogLine;
use cb3a_federates::record::{MessageRecorder, Recording, ReplayOptions, replay};
use cb3a_federates::runner::{self, RunOptions};
use cb3a_federates::scenario::Scenario;
use cb3a_federates::{components, record};

fn chart() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../federations/uavsim/geosurv2.scxml")
}

/// Launch, climb, a survey leg with a tower on the track: SBED orbits over it.
fn scenario(dir: &Path) -> Scenario {
    let text = format!(
        r#"
name = "record-test"
seed = 5
[run]
step = 0.04
max_time = 110.0
[sbed]
chart = {:?}
operational_altitude = 40.0
[planner]
planning_delay_s = 1.0e9
[detector]
range_m = 320.0
[world.wind]
speed = 2.0
from_deg = 270.0
[[world.obstacles]]
id = 1
kind = "cylinder"
centre = [0.0, 1300.0]
radius = 6.0
height = 90.0
[[obstacle_field]]
count = 8
kinds = ["building"]
offset = [150.0, 400.0]
keep_clear = 300.0
[[plan]]
id = 1
leg = "survey"
start = [0.0, 300.0]
east = 0.0
north = 2500.0
altitude = 60.0
speed = 28.0
[[plan]]
id = 2
leg = "recovery"
east = 0.0
north = 2700.0
altitude = 60.0
speed = 28.0
[[gcs]]
at = 1.0
command = "launch"
"#,
        chart()
    );
    let path = dir.join("record.toml");
    std::fs::write(&path, text).unwrap();
    Scenario::load(&path).unwrap()
}

/// The state log as `cb3a run` prints it, and its JSON lines.
fn printed(log: &[LogLine]) -> String {
    log.iter()
        .map(|l| {
            format!(
                "{:>10}  {:<10} {}\n{}\n",
                l.time.to_string(),
                l.source,
                l.text,
                l.json.as_deref().unwrap_or("")
            )
        })
        .collect()
}

/// Flies the scenario with a recorder; the run's log and the recording's bytes.
fn record(s: &Scenario) -> (Vec<LogLine>, Vec<u8>) {
    let mut rec = MessageRecorder::new(s, components::NAMES).unwrap();
    let built = components::build(s).unwrap();
    let report =
        runner::run(s, built, RunOptions { observer: Some(&mut rec), ..Default::default() }).unwrap();
    let bytes = rec.finish(report.outcome.as_ref(), report.end_time, &report.log).unwrap();
    (report.log, bytes)
}

#[test]
fn replaying_a_recording_reproduces_the_state_log_byte_for_byte_and_re_drives_sbed() {
    let dir = tempfile::tempdir().unwrap();
    let s = scenario(dir.path());
    let (log, bytes) = record(&s);
    assert!(log.iter().any(|l| l.source == "sbed" && l.text.contains("Orbit")), "{}", printed(&log));
    let recording = Recording::from_bytes(bytes.clone()).unwrap();
    assert_eq!(printed(&recording.log()), printed(&log));

    let all = replay(&recording, &ReplayOptions::default(), None).unwrap();
    assert_eq!(printed(&all.log), printed(&log), "full replay");
    assert!(all.divergence.is_none(), "{:?}", all.divergence);

    // SBED alone, same chart, against the recorded world.
    let sbed = ReplayOptions { federate: Some("sbed".into()), chart: Some(chart()) };
    let alone = replay(&recording, &sbed, None).unwrap();
    let sbed_log: Vec<LogLine> = log.iter().filter(|l| l.source == "sbed").cloned().collect();
    assert!(!sbed_log.is_empty());
    assert_eq!(printed(&alone.log), printed(&sbed_log));
    assert!(alone.divergence.is_none(), "{:?}", alone.divergence);
    assert_eq!(alone.steps, all.steps);

    // A chart with a wider OFZ orbits earlier: caught at the first publication that differs.
    let text = std::fs::read_to_string(chart()).unwrap();
    assert!(text.contains(r#"expr="2 * rMin""#));
    let changed = dir.path().join("wider-ofz.scxml");
    std::fs::write(&changed, text.replace(r#"expr="2 * rMin""#, r#"expr="3 * rMin""#)).unwrap();
    let other =
        replay(&recording, &ReplayOptions { federate: Some("sbed".into()), chart: Some(changed) }, None)
            .unwrap();
    let d = other.divergence.expect("a wider OFZ must change what SBED publishes");
    assert_eq!(d.component, "sbed");
    let first_orbit = log.iter().find(|l| l.source == "sbed" && l.text.contains("Orbit")).unwrap().time;
    assert!(d.time <= first_orbit, "diverged at {} after the recorded orbit at {first_orbit}", d.time);
}

#[test]
fn a_damaged_recording_is_an_error_naming_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let mut s = scenario(dir.path());
    s.run.max_time = 3.0;
    let (_, bytes) = record(&s);
    assert!(Recording::from_bytes(bytes.clone()).is_ok());
    let e = Recording::from_bytes(b"not a recording".to_vec()).unwrap_err();
    assert!(matches!(e, record::RecordError::Format(record::FormatError::Magic)), "{e}");
    for cut in [9, 40, bytes.len() / 2, bytes.len() - 3] {
        let e = Recording::from_bytes(bytes[..cut].to_vec()).unwrap_err().to_string();
        assert!(e.contains("byte") || e.contains("header") || e.contains("trailer"), "cut at {cut}: {e}");
    }
    // A flipped byte in the events is caught, or it decodes to something a replay survives.
    for at in (200..bytes.len().min(5000)).step_by(97) {
        let mut b = bytes.clone();
        b[at] ^= 0xff;
        if let Ok(r) = Recording::from_bytes(b) {
            let _ = replay(&r, &ReplayOptions::default(), None);
        }
    }
    let unknown = ReplayOptions { federate: Some("autopliot".into()), chart: None };
    let e = replay(&Recording::from_bytes(bytes).unwrap(), &unknown, None).unwrap_err().to_string();
    assert!(e.contains("autopliot") && e.contains("autopilot"), "{e}");
}
