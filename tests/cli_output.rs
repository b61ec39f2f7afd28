//! What the `cb3a` binary writes when its output goes to a pipe: nothing but text, and a
//! quiet, successful end when the reader stops reading (`cb3a ... | head -1`).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

fn cb3a() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cb3a"));
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"));
    cmd
}

/// Runs `args` with a standard output whose reading end is closed as soon as the child is
/// spawned, long before it has read its input and printed: its writes fail with a broken pipe.
fn with_closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    let mut child = cb3a().args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn every_printing_subcommand_ends_quietly_on_a_closed_stdout() {
    let uavsim = "federations/uavsim/UAVSim.xml";
    let cases: &[&[&str]] = &[
        &["fom", "check", uavsim],
        &["fom", "gen", uavsim],
        &["sbed", "diagram", "federations/uavsim/geosurv2.scxml", "--format", "dot"],
        &["sbed", "check", "federations/uavsim/geosurv2.scxml"],
        &["run", "federations/geosurv2/mission.toml"],
        &["--help"],
    ];
    for args in cases {
        let (code, stderr) = with_closed_stdout(args);
        assert_eq!(code, Some(0), "cb3a {}: stderr {stderr}", args.join(" "));
        assert!(!stderr.contains("panicked"), "cb3a {}: {stderr}", args.join(" "));
    }
}

#[test]
fn logs_to_a_pipe_carry_no_colour_codes() {
    let mut rti = cb3a()
        .args(["-v", "rti", "--listen", "127.0.0.1:0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut banner = String::new();
    BufReader::new(rti.stdout.take().unwrap()).read_line(&mut banner).unwrap();
    let addr = banner.trim().rsplit("tcp://").next().unwrap().to_string();
    // A client that sends garbage makes the RTI log why it closed the connection.
    let mut client = std::net::TcpStream::connect(&addr).unwrap();
    std::io::Write::write_all(&mut client, &[0xff; 64]).unwrap();
    let stderr = rti.stderr.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines() {
            let Ok(line) = line else { break };
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let line = rx.recv_timeout(std::time::Duration::from_secs(60));
    rti.kill().unwrap();
    rti.wait().unwrap();
    let line = line.expect("the RTI logged nothing within a minute of a garbage connection");
    assert!(!line.is_empty());
    assert!(!line.contains('\u{1b}'), "ANSI escape in a piped log line: {line:?}");
}

#[test]
fn check_says_no_datatype_and_prints_no_blank_lines() {
    let dir = tempfile::tempdir().unwrap();
    let fed = dir.path().join("plain.fed");
    std::fs::write(
        &fed,
        "(FED (Federation Plain) (FEDversion v1.3)\n (spaces)\n (objects (class ObjectRoot (attribute privilegeToDelete reliable timestamp)\n  (class Plane (attribute Longitude reliable timestamp))))\n (interactions (class InteractionRoot reliable timestamp (class Ping reliable timestamp))))\n",
    )
    .unwrap();
    let out = cb3a().args(["fom", "check"]).arg(&fed).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}{}", String::from_utf8_lossy(&out.stderr));
    assert!(stdout.lines().any(|l| l.trim() == "Longitude: no datatype"), "{stdout}");
    assert!(stdout.lines().all(|l| !l.trim().is_empty()), "blank line in:\n{stdout}");
    assert!(stdout.lines().all(|l| !l.trim_end().ends_with(':')), "empty datatype in:\n{stdout}");
}
