//! `cb3a run` as a user meets it: distinct exit codes for each way a run ends, load-time
//! checks before flying, and `--out` writing every file it promises.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_cb3a");

fn scenario(name: &str) -> PathBuf {
    [env!("CARGO_MANIFEST_DIR"), "federations", "geosurv2", name].iter().collect()
}

fn cb3a(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

#[test]
fn help_documents_the_exit_codes() {
    let o = cb3a(&["run", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let t = text(&o);
    for code in ["0 completed", "1 bad input", "2 usage", "3 no outcome", "5 crashed", "6 aborted"] {
        assert!(t.contains(code), "{code} missing from:\n{t}");
    }
}

#[test]
fn a_usage_error_exits_2_and_a_missing_scenario_1() {
    assert_eq!(cb3a(&["run", "--no-such-option"]).status.code(), Some(2));
    let o = cb3a(&["run", "no/such/scenario.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("no/such/scenario.toml"), "{}", text(&o));
}

#[test]
fn a_mission_that_cannot_work_is_refused_before_flying_with_the_field_named() {
    let path = scenario("check-waypoint-below-terrain.toml");
    let o = cb3a(&["run", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("error:") && t.contains("plan[0]") && t.contains("below the terrain"), "{t}");
    assert!(!t.contains("ran "), "nothing flew: {t}");
}

#[test]
fn a_warning_is_printed_and_the_time_limit_gives_no_outcome_exit_3() {
    let path = scenario("check-detector-short.toml");
    let o = cb3a(&["run", path.to_str().unwrap(), "--max-time", "5", "-q"]);
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("warning:") && t.contains("detector.range_m"), "{t}");
    assert!(t.contains("none by 5"), "{t}");
}

#[test]
fn a_crash_exits_5() {
    let path = scenario("inverted-v-no-orbit.toml");
    let o = cb3a(&["run", path.to_str().unwrap(), "-q"]);
    assert_eq!(o.status.code(), Some(5), "{}", text(&o));
    assert!(text(&o).contains("crashed"));
}

#[test]
fn an_emergency_recovery_exits_6_and_out_writes_every_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = scenario("check-no-recovery.toml");
    let o =
        cb3a(&["run", path.to_str().unwrap(), "-q", "--out", dir.path().to_str().unwrap(), "--rate", "1"]);
    assert_eq!(o.status.code(), Some(6), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("SBED state") && t.contains("EmergencyRecovery"), "the summary table: {t}");
    for f in cb3a_federates::report::FILES {
        let len = std::fs::metadata(dir.path().join(f)).map(|m| m.len()).unwrap_or(0);
        assert!(len > 0, "{f} missing or empty");
    }
    // One sample a second (plus the last): about as many rows as simulated seconds.
    let csv = std::fs::read_to_string(dir.path().join("trajectory.csv")).unwrap();
    let rows = csv.lines().count() - 1;
    assert!((90..=130).contains(&rows), "{rows} rows");
}

#[test]
fn live_operator_commands_are_echoed_and_fail_needs_a_reason() {
    use std::io::Write;
    let path = scenario("mission.toml");
    let mut child = Command::new(BIN)
        .args(["run", path.to_str().unwrap(), "--live", "--realtime", "20", "--max-time", "60"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(b"fail\nfail sensor broken\n").unwrap();
    let o = child.wait_with_output().unwrap();
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(err.contains("fail needs a reason"), "{err}");
    assert!(out.contains("operator: fail sensor broken"), "typed commands are echoed: {out}");
    assert!(!out.contains("operator: fail\n"), "the bare fail was refused: {out}");
    // A critical failure before launch shuts the system down: the mission is aborted.
    assert_eq!(o.status.code(), Some(6), "{out}{err}");
    assert!(out.contains("sensor broken"), "{out}");
}

/// `cb3a run` under a pseudo-terminal (util-linux `script`), as a user at a terminal sees it.
fn run_on_a_terminal(args: &str) -> (Option<i32>, String) {
    let have_script = Command::new("script").arg("--version").output().is_ok_and(|o| o.status.success());
    assert!(have_script, "`script` (util-linux) is needed to give cb3a a terminal");
    let out = Command::new("script").args(["-qec", &format!("{BIN} {args}"), "/dev/null"]).output().unwrap();
    (out.status.code(), text(&out))
}

#[test]
fn realtime_paces_the_run_to_the_wall_clock() {
    let path = scenario("mission.toml");
    let started = std::time::Instant::now();
    let o = cb3a(&["run", path.to_str().unwrap(), "--realtime", "40", "--max-time", "20"]);
    let wall = started.elapsed().as_secs_f64();
    assert_eq!(o.status.code(), Some(3), "{}", text(&o));
    // 20 simulated seconds at 40x real time can never take less than half a second of wall
    // time (unpaced, the same run takes a few tens of milliseconds); a slow machine only
    // makes it longer.
    assert!(wall >= 0.5, "20 s at 40x real time took {wall:.3} s");
    let refused = cb3a(&["run", path.to_str().unwrap(), "--realtime", "0"]);
    assert!(!refused.status.success());
    assert!(text(&refused).contains("--realtime 0: must be a positive factor"), "{}", text(&refused));
}

#[test]
fn the_progress_bar_is_drawn_on_a_terminal_and_never_into_a_pipe() {
    let path = scenario("mission.toml");
    let args = format!("run {} --max-time 30 --realtime 30", path.display());
    let (code, shown) = run_on_a_terminal(&args);
    assert_eq!(code, Some(3), "{shown}");
    // The bar's own text: simulated seconds against the limit and the real-time factor.
    assert!(shown.contains("/30 s simulated"), "no progress bar on a terminal:\n{shown}");
    assert!(shown.contains("x real time)"), "no real-time factor on the bar:\n{shown}");
    let piped = cb3a(&["run", path.to_str().unwrap(), "--max-time", "30", "--realtime", "30"]);
    assert_eq!(piped.status.code(), Some(3));
    let piped = text(&piped);
    assert!(
        !piped.contains("/30 s simulated") && !piped.contains("x real time)"),
        "a bar in a pipe:\n{piped}"
    );
}
