//! The real CMU IPC 3.9.1 in tests: C modules from `ipc/tests/c/modules.c` compiled with
//! `cc` against `$CB3A_SHARED/cmu-ipc` (libipc.a, ipc.h), and the real `central` binary.
//! Without `CB3A_SHARED` or `cc` a test prints a notice and passes, except under
//! `CI=true`, where a missing fixture or tool is a failure.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdout, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// `$CB3A_SHARED/cmu-ipc`, or `None` (after a notice; a failure under CI).
pub fn cmu_dir(test: &str) -> Option<PathBuf> {
    let Ok(shared) = std::env::var("CB3A_SHARED") else {
        missing(test, "CB3A_SHARED is not set (scripts/test.sh sets it to ../shared)");
        return None;
    };
    let p = PathBuf::from(shared);
    // Relative to the workspace root (where scripts/test.sh runs), whichever crate's test
    // includes this file.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .find(|d| d.join("Cargo.lock").is_file())
        .unwrap_or(Path::new("."));
    let p = if p.is_absolute() { p } else { root.join(p) };
    let dir = p.join("cmu-ipc");
    if !dir.join("lib/libipc.a").is_file() || !dir.join("bin/central").is_file() {
        missing(test, &format!("{} has no lib/libipc.a or bin/central", dir.display()));
        return None;
    }
    Some(dir)
}

fn missing(test: &str, what: &str) {
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("{test}: {what}; under CI=true the real CMU IPC tests must run");
    }
    println!("{test}: {what}; skipping");
}

/// The compiled C test modules (built once per test binary).
pub fn c_modules(test: &str) -> Option<PathBuf> {
    static BUILT: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/c/modules.c");
    c_program(test, &BUILT, &src, &[])
}

/// Compiles `src` (once, cached in `cell`) against the real library, with extra include
/// directories; `None` when the fixture or `cc` is missing (a failure under CI).
pub fn c_program(
    test: &str,
    cell: &OnceLock<Result<PathBuf, String>>,
    src: &Path,
    include: &[&Path],
) -> Option<PathBuf> {
    let dir = cmu_dir(test)?;
    let built = cell.get_or_init(|| {
        let stem = src.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let out =
            PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("cmu-{stem}-{}", std::process::id()));
        let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
        let mut cmd = Command::new(&cc);
        cmd.arg("-Wall").arg("-I").arg(dir.join("include"));
        for i in include {
            cmd.arg("-I").arg(i);
        }
        match cmd.arg(src).arg(dir.join("lib/libipc.a")).arg("-o").arg(&out).output() {
            Ok(o) if o.status.success() => {
                cb3a_test_support::fixtures::ran("CMU IPC interop (real libipc.a)", 1, "C modules compiled");
                Ok(out)
            }
            Ok(o) => Err(format!("{cc} failed on {}: {}", src.display(), String::from_utf8_lossy(&o.stderr))),
            Err(e) => Err(format!("cannot run {cc}: {e}")),
        }
    });
    match built {
        Ok(p) => Some(p.clone()),
        Err(e) if e.starts_with("cannot run") => {
            missing(test, e);
            None
        }
        Err(e) => panic!("{test}: {e}"),
    }
}

/// A free loopback port (bound and released; good enough for a test's own central).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

/// True once some socket listens on loopback or any address at `port` (/proc/net/tcp).
fn listening(port: u16) -> bool {
    let Ok(table) = std::fs::read_to_string("/proc/net/tcp") else { return false };
    let want = format!(":{port:04X}");
    table.lines().skip(1).any(|l| {
        let f: Vec<&str> = l.split_whitespace().collect();
        f.len() > 3 && f[1].ends_with(&want) && f[3] == "0A"
    })
}

/// The real `central`, killed on drop.
pub struct RealCentral {
    child: Child,
    pub addr: String,
}

impl RealCentral {
    pub fn start(dir: &Path) -> RealCentral {
        Self::start_with(dir, &[])
    }

    /// Extra flags, e.g. `-c` for direct mode.
    pub fn start_with(dir: &Path, flags: &[&str]) -> RealCentral {
        let port = free_port();
        let child = Command::new(dir.join("bin/central"))
            .arg(format!("-p{port}"))
            .args(["-u", "-s", "-lx"])
            .args(flags)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start the real central");
        let addr = format!("127.0.0.1:{port}");
        let t = Instant::now();
        // Watch for the listening socket instead of connecting: a probe connection that
        // closes at once makes the real central drop the next module's connection.
        while !listening(port) {
            assert!(t.elapsed() < Duration::from_secs(10), "real central did not listen on {addr}");
            std::thread::sleep(Duration::from_millis(20));
        }
        cb3a_test_support::fixtures::ran("CMU IPC interop (real central)", 1, "central processes started");
        RealCentral { child, addr }
    }

    /// The central's process id (for CPU accounting).
    pub fn pid(&self) -> u32 {
        self.child.id()
    }
}

impl Drop for RealCentral {
    fn drop(&mut self) {
        // SIGTERM, so the central removes its /tmp/x_ipc socket file.
        cb3a_ipc::bench_centrals::terminate(&mut self.child);
    }
}

/// One running C module role; its stdout is read line by line.
pub struct Role {
    name: String,
    child: Child,
    out: BufReader<ChildStdout>,
    seen: String,
}

/// Starts a C module role against `central` (`host:port`).
pub fn spawn_role(modules: &Path, central: &str, args: &[&str]) -> Role {
    let mut child = Command::new(modules)
        .args(args)
        .env("CENTRALHOST", central)
        .env("MODULES_TIMEOUT", std::env::var("MODULES_TIMEOUT").unwrap_or_else(|_| "300".into()))
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run the C test modules");
    let out = BufReader::new(child.stdout.take().unwrap());
    Role { name: args.join(" "), child, out, seen: String::new() }
}

impl Role {
    /// Reads stdout until the line `line` (e.g. "subscribed"): the module is then ready.
    pub fn wait_line(&mut self, line: &str) {
        loop {
            let mut l = String::new();
            if self.out.read_line(&mut l).unwrap() == 0 {
                let err = self.stderr();
                panic!(
                    "C module {} ended before printing {line:?}; printed:\n{}\nstderr:\n{err}",
                    self.name, self.seen
                );
            }
            self.seen.push_str(&l);
            if l.trim_end() == line {
                return;
            }
        }
    }

    fn stderr(&mut self) -> String {
        let mut e = String::new();
        if let Some(mut s) = self.child.stderr.take() {
            let _ = s.read_to_string(&mut e);
        }
        e
    }

    /// Waits for the role to end; returns all it printed. Panics unless it exited 0.
    pub fn finish(self) -> String {
        self.finish_with_stderr().0
    }

    /// Like [`Role::finish`], with what the library printed on stderr too (connection
    /// notices such as "Direct Connection Established").
    pub fn finish_with_stderr(mut self) -> (String, String) {
        let mut rest = String::new();
        self.out.read_to_string(&mut rest).unwrap();
        self.seen.push_str(&rest);
        let status = self.child.wait().unwrap();
        let err = self.stderr();
        assert!(
            status.success(),
            "C module {} exited {status}\nstdout:\n{}\nstderr:\n{err}",
            self.name,
            self.seen
        );
        (std::mem::take(&mut self.seen), err)
    }
}

impl Drop for Role {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
