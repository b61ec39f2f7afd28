//! Test support for the Federate Protocol suites: finding Java and the reference client,
//! compiling the test federates in `tests/java/`, running them, starting a server.
#![allow(dead_code, clippy::unwrap_used)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use cb3a_rti::InProcessRti;
use cb3a_rti::fedpro::{FedproConfig, FedproServer, spawn_fedpro_server};

fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}

/// `$CB3A_SHARED/fedpro`, or `None` (a failure under CI) when the fixtures are missing.
pub fn fedpro_dir() -> Option<PathBuf> {
    let dir = std::env::var_os("CB3A_SHARED")
        .map(|s| PathBuf::from(s).join("fedpro"))
        .filter(|d| d.join("lib").is_dir());
    if dir.is_none() {
        assert!(!ci(), "CB3A_SHARED/fedpro/lib (the reference Java client) is required under CI");
        eprintln!("skipping: CB3A_SHARED/fedpro/lib not found (scripts/test.sh sets CB3A_SHARED)");
    }
    dir
}

fn tool(name: &str) -> Option<PathBuf> {
    let var = name.to_uppercase();
    if let Some(p) = std::env::var_os(&var) {
        return Some(PathBuf::from(p));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|d| d.join(name)).find(|p| p.is_file())
}

/// The Java toolchain and the reference client's class path.
#[derive(Debug, Clone)]
pub struct Java {
    java: PathBuf,
    classpath: String,
    pub fedpro: PathBuf,
}

impl Java {
    /// Compiles `tests/java/<sources>` against the reference client; `None` (a failure
    /// under CI) without javac, java or the client.
    pub fn compile(sources: &[&str]) -> Option<Java> {
        let fedpro = fedpro_dir()?;
        let (Some(javac), Some(java)) = (tool("javac"), tool("java")) else {
            assert!(!ci(), "javac and java (Java 17) are required under CI");
            eprintln!("skipping: javac/java not on PATH");
            return None;
        };
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fedpro-java");
        std::fs::create_dir_all(&out).unwrap();
        let lib = format!("{}/*", fedpro.join("lib").display());
        let src_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/java");
        let status = Command::new(&javac)
            .arg("-cp")
            .arg(&lib)
            .arg("-d")
            .arg(&out)
            .args(sources.iter().map(|s| src_dir.join(s)))
            .status()
            .expect("javac runs");
        assert!(status.success(), "javac failed on {sources:?}");
        println!("compiled {} Java test federate(s) against {}", sources.len(), fedpro.join("lib").display());
        Some(Java { java, classpath: format!("{lib}:{}", out.display()), fedpro })
    }

    /// Starts `class` with `args`; `props` become `-Dkey=value` (client settings).
    pub fn spawn(&self, class: &str, args: &[String], props: &[(&str, &str)]) -> JavaFederate {
        let mut cmd = Command::new(&self.java);
        for (k, v) in props {
            cmd.arg(format!("-D{k}={v}"));
        }
        let mut child = cmd
            .arg("-ea")
            .arg("-cp")
            .arg(&self.classpath)
            .arg(class)
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("java starts");
        let stdout = child.stdout.take().unwrap();
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                if tx.send(line).is_err() {
                    break;
                }
            }
        });
        JavaFederate { child, lines: rx, seen: Vec::new() }
    }
}

/// A running Java federate and the lines it printed.
pub struct JavaFederate {
    child: Child,
    lines: mpsc::Receiver<String>,
    pub seen: Vec<String>,
}

impl JavaFederate {
    /// Waits for a line starting with `prefix`; panics with everything seen on timeout.
    pub fn expect_line(&mut self, prefix: &str, timeout: Duration) -> String {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.lines.recv_timeout(left) {
                Ok(l) => {
                    self.seen.push(l.clone());
                    if l.starts_with(prefix) {
                        return l;
                    }
                }
                Err(_) => panic!(
                    "no line `{prefix}...` from the Java federate; it printed:\n{}",
                    self.seen.join("\n")
                ),
            }
        }
    }

    /// Waits for the process to end successfully, collecting what it printed.
    pub fn finish(mut self, timeout: Duration) -> Vec<String> {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(200)) {
                    self.seen.push(l);
                }
                assert!(
                    status.success(),
                    "Java federate failed ({status}); it printed:\n{}",
                    self.seen.join("\n")
                );
                return std::mem::take(&mut self.seen);
            }
            while let Ok(l) = self.lines.try_recv() {
                self.seen.push(l);
            }
            if Instant::now() > deadline {
                let _ = self.child.kill();
                panic!("Java federate did not finish; it printed:\n{}", self.seen.join("\n"));
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Kills the process (a client that vanishes).
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for JavaFederate {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            self.kill();
        }
    }
}

/// A Federate Protocol server on a free loopback port over `rti`.
pub fn fedpro_server(rti: &InProcessRti, config: FedproConfig) -> FedproServer {
    spawn_fedpro_server("127.0.0.1:0", config, rti.clone()).unwrap()
}

/// HLAunicodeString: a 4-byte big-endian count of UTF-16 code units, then the units big-endian.
pub fn unicode_string(s: &str) -> Vec<u8> {
    let units: Vec<u16> = s.encode_utf16().collect();
    let mut out = (units.len() as u32).to_be_bytes().to_vec();
    for u in units {
        out.extend_from_slice(&u.to_be_bytes());
    }
    out
}

pub fn decode_unicode_string(b: &[u8]) -> Option<String> {
    let n = u32::from_be_bytes(b.get(..4)?.try_into().ok()?) as usize;
    let body = b.get(4..4 + 2 * n)?;
    let units: Vec<u16> = body.chunks(2).map(|c| u16::from_be_bytes([c[0], c[1]])).collect();
    String::from_utf16(&units).ok()
}
