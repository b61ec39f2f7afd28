//! The test server (`cb3a-rti-testserver`) as a child process with its own file
//! descriptor limit, so that a test can exhaust or measure it apart from its own clients.
#![allow(dead_code, clippy::unwrap_used)]

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::Receiver;
use std::time::Duration;

/// A running child server; killed when dropped.
pub struct ChildServer {
    pub child: Child,
    pub addr: String,
    stdin: ChildStdin,
    lines: Receiver<String>,
}

impl Drop for ChildServer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl ChildServer {
    /// Resident memory of the server process, in bytes.
    pub fn rss(&self) -> usize {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).unwrap();
        let line = status.lines().find(|l| l.starts_with("VmRSS:")).unwrap();
        let kb: usize = line.split_whitespace().nth(1).unwrap().parse().unwrap();
        kb * 1024
    }

    /// Sends a command line (see the test server's doc) and returns its one-line answer.
    pub fn ask(&mut self, command: &str) -> String {
        writeln!(self.stdin, "{command}").unwrap();
        self.stdin.flush().unwrap();
        self.lines.recv_timeout(Duration::from_secs(30)).unwrap()
    }
}

/// The test server in its own process with at most `nofile` file descriptors, serving
/// `max_connections` (None if `prlimit` is missing outside CI; under CI that fails).
pub fn child_server(nofile: u32, max_connections: usize) -> Option<ChildServer> {
    let Ok(prlimit) = which("prlimit") else {
        assert!(std::env::var("CI").as_deref() != Ok("true"), "prlimit (util-linux) is needed under CI");
        eprintln!("prlimit not found: test skipped");
        return None;
    };
    let mut child = Command::new(prlimit)
        .arg(format!("--nofile={nofile}:{nofile}"))
        .arg(env!("CARGO_BIN_EXE_cb3a-rti-testserver"))
        .arg(max_connections.to_string())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let out = child.stdout.take().unwrap();
    let stdin = child.stdin.take().unwrap();
    let (tx, lines) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(out).lines() {
            let Ok(line) = line else { return };
            if tx.send(line).is_err() {
                return;
            }
        }
    });
    let line = lines.recv_timeout(Duration::from_secs(30)).unwrap();
    let addr =
        line.trim().strip_prefix("LISTENING ").unwrap_or_else(|| panic!("bad line {line:?}")).to_string();
    Some(ChildServer { child, addr, stdin, lines })
}

fn which(name: &str) -> Result<std::path::PathBuf, ()> {
    let path = std::env::var_os("PATH").ok_or(())?;
    std::env::split_paths(&path).map(|d| d.join(name)).find(|p| p.is_file()).ok_or(())
}
