//! Test support for the Federate Protocol suites: finding Java and the reference client,
//! compiling the test federates in `tests/java/`, running them, starting a server.
#![allow(dead_code, clippy::unwrap_used)]

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use cb3a_rti::fedpro::{FedproConfig, FedproServer, spawn_fedpro_server};
use cb3a_rti::{FomModule, InProcessRti, RtiAmbassador};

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
    /// Compiles `rti/tests/java/<sources>` against the reference client; `None` (a
    /// failure under CI) without javac, java or the client.
    pub fn compile(sources: &[&str]) -> Option<Java> {
        Java::compile_in(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/java"), sources)
    }

    /// As [`Java::compile`] with the sources in `src_dir` (for suites of other crates).
    pub fn compile_in(src_dir: &Path, sources: &[&str]) -> Option<Java> {
        let fedpro = fedpro_dir()?;
        let (Some(javac), Some(java)) = (tool("javac"), tool("java")) else {
            assert!(!ci(), "javac and java (Java 17) are required under CI");
            eprintln!("skipping: javac/java not on PATH");
            return None;
        };
        let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fedpro-java");
        std::fs::create_dir_all(&out).unwrap();
        let lib = format!("{}/*", fedpro.join("lib").display());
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
        cb3a_test_support::fixtures::ran(
            "Federate Protocol interop (Java reference client)",
            sources.len(),
            "Java federate sources compiled",
        );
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

    /// Everything printed so far, including lines not yet read.
    pub fn drain(&mut self) -> Vec<String> {
        while let Ok(l) = self.lines.recv_timeout(Duration::from_millis(200)) {
            self.seen.push(l);
        }
        std::mem::take(&mut self.seen)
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

/// A hand-driven Federate Protocol client: the session layer from the test's side.
pub mod raw {
    use std::io::{Read, Write};
    use std::net::TcpStream;
    use std::time::{Duration, Instant};

    use cb3a_rti::fedpro::header::{
        DEFAULT_MAX_PACKET, Header, MessageReader, MessageType, NO_SEQ, encode_message,
    };
    use cb3a_rti::fedpro::pb;
    use cb3a_rti::fedpro::pb::call_request::CallRequest as Q;
    use cb3a_rti::fedpro::pb::call_response::CallResponse as A;
    use prost::Message;
    use prost::bytes::Bytes;

    pub struct Raw {
        stream: TcpStream,
        reader: MessageReader,
        pub session: u64,
        seq: i32,
        pub callbacks: Vec<pb::CallbackRequest>,
    }

    impl Raw {
        /// Connects and opens a session (NEW_SESSION, NEW_SESSION_STATUS ok).
        pub fn open(addr: std::net::SocketAddr) -> Raw {
            let stream = TcpStream::connect(addr).unwrap();
            stream.set_nodelay(true).unwrap();
            let mut raw = Raw {
                stream,
                reader: MessageReader::new(DEFAULT_MAX_PACKET),
                session: 0,
                seq: 0,
                callbacks: Vec::new(),
            };
            let mut b = Vec::new();
            encode_message(&mut b, MessageType::NewSession, 0, 0, NO_SEQ, &1i32.to_be_bytes());
            raw.stream.write_all(&b).unwrap();
            let (h, p) = raw.read(Duration::from_secs(10)).expect("NEW_SESSION_STATUS");
            assert_eq!(h.kind, MessageType::NewSessionStatus);
            assert_eq!(&p[..], &0i32.to_be_bytes());
            raw.session = h.session_id;
            raw
        }

        /// The next message, or `None` on timeout or end of stream.
        pub fn read(&mut self, timeout: Duration) -> Option<(Header, Bytes)> {
            let deadline = Instant::now() + timeout;
            let mut chunk = [0u8; 4096];
            loop {
                if let Some(m) = self.reader.next_message().unwrap() {
                    return Some(m);
                }
                let left = deadline.checked_duration_since(Instant::now())?;
                self.stream.set_read_timeout(Some(left.max(Duration::from_millis(1)))).unwrap();
                match self.stream.read(&mut chunk) {
                    Ok(0) => return None,
                    Ok(n) => self.reader.push(&chunk[..n]),
                    Err(_) => return None,
                }
            }
        }

        /// Sends one message with the next sequence number.
        pub fn send(&mut self, kind: MessageType, payload: &[u8]) -> i32 {
            self.seq += 1;
            let mut b = Vec::new();
            encode_message(&mut b, kind, self.seq, self.session, NO_SEQ, payload);
            self.stream.write_all(&b).unwrap();
            self.seq
        }

        pub fn send_bytes(&mut self, bytes: &[u8]) {
            self.stream.write_all(bytes).unwrap();
        }

        /// Makes a call and returns its response (callbacks on the way are kept).
        pub fn call(&mut self, q: Q) -> A {
            let req = pb::CallRequest { call_request: Some(q) };
            let seq = self.send(MessageType::HlaCallRequest, &req.encode_to_vec());
            loop {
                let (h, p) = self.read(Duration::from_secs(10)).expect("a call response");
                match h.kind {
                    MessageType::HlaCallResponse => {
                        assert_eq!(&p[..4], &seq.to_be_bytes());
                        return pb::CallResponse::decode(p.slice(4..)).unwrap().call_response.unwrap();
                    }
                    MessageType::HlaCallbackRequest => {
                        self.callbacks.push(pb::CallbackRequest::decode(p).unwrap())
                    }
                    other => panic!("unexpected {other:?}"),
                }
            }
        }

        /// Whether the server closes the connection within `timeout` (messages before are dropped).
        pub fn closed_within(&mut self, timeout: Duration) -> bool {
            let deadline = Instant::now() + timeout;
            let mut chunk = [0u8; 4096];
            while Instant::now() < deadline {
                self.stream.set_read_timeout(Some(Duration::from_millis(50))).unwrap();
                match self.stream.read(&mut chunk) {
                    Ok(0) => return true,
                    Ok(_) => {}
                    Err(e)
                        if matches!(
                            e.kind(),
                            std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                        ) => {}
                    Err(_) => return true,
                }
            }
            false
        }

        /// connectWithConfiguration, then join `federation` as `name`.
        pub fn connect_and_join(&mut self, federation: &str, name: &str) -> Bytes {
            let r = self.call(Q::ConnectWithConfigurationRequest(pb::ConnectWithConfigurationRequest {
                rti_configuration: Some(pb::RtiConfiguration::default()),
            }));
            assert!(matches!(r, A::ConnectWithConfigurationResponse(_)), "{r:?}");
            let r = self.call(Q::JoinFederationExecutionWithNameRequest(
                pb::JoinFederationExecutionWithNameRequest {
                    federate_name: name.into(),
                    federate_type: "raw".into(),
                    federation_name: federation.into(),
                },
            ));
            let A::JoinFederationExecutionWithNameResponse(j) = r else { panic!("join: {r:?}") };
            let result = j.result.unwrap();
            assert_eq!(result.logical_time_implementation_name, "HLAinteger64Time");
            result.federate_handle.unwrap().data
        }
    }
}

/// Captures what the RTI logs (tracing), for tests that check a logged reason.
pub mod logs {
    use std::sync::OnceLock;

    use cb3a_test_support::SharedBuf;

    static BUF: OnceLock<SharedBuf> = OnceLock::new();

    /// Starts capturing (once per test binary).
    pub fn capture() {
        BUF.get_or_init(|| {
            let buf = SharedBuf::new();
            let writer = buf.clone();
            let subscriber = tracing_subscriber::fmt()
                .with_max_level(tracing::Level::INFO)
                .with_ansi(false)
                .with_writer(move || writer.clone())
                .finish();
            tracing::subscriber::set_global_default(subscriber).unwrap();
            buf
        });
    }

    /// Everything logged so far.
    pub fn text() -> String {
        BUF.get().map(SharedBuf::text).unwrap_or_default()
    }
}

/// A TCP proxy between a client and the server that cuts its first connection once it
/// has forwarded `cut_after` bytes from the server, then forwards later ones untouched.
pub struct CuttingProxy {
    pub addr: std::net::SocketAddr,
    connections: std::sync::Arc<std::sync::atomic::AtomicUsize>,
    cut: std::sync::Arc<std::sync::atomic::AtomicBool>,
}

impl CuttingProxy {
    pub fn start(server: std::net::SocketAddr, cut_after: usize) -> CuttingProxy {
        use std::io::{Read, Write};
        use std::net::{Shutdown, TcpListener, TcpStream};
        use std::sync::Arc;
        use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        let connections = Arc::new(AtomicUsize::new(0));
        let cut = Arc::new(AtomicBool::new(false));
        let (count, cut_flag) = (connections.clone(), cut.clone());
        std::thread::spawn(move || {
            for client in listener.incoming() {
                let Ok(client) = client else { return };
                let Ok(upstream) = TcpStream::connect(server) else { return };
                let first = count.fetch_add(1, Ordering::SeqCst) == 0;
                let pump =
                    |mut from: TcpStream, mut to: TcpStream, limit: Option<(usize, Arc<AtomicBool>)>| {
                        std::thread::spawn(move || {
                            let mut buf = [0u8; 1024];
                            let mut total = 0;
                            loop {
                                let n = match from.read(&mut buf) {
                                    Ok(0) | Err(_) => break,
                                    Ok(n) => n,
                                };
                                if let Some((limit, flag)) = &limit
                                    && total + n > *limit
                                {
                                    // Cut mid-stream: part of a message may be gone with it.
                                    let _ = to.write_all(&buf[..limit - total]);
                                    flag.store(true, Ordering::SeqCst);
                                    break;
                                }
                                total += n;
                                if to.write_all(&buf[..n]).is_err() {
                                    break;
                                }
                            }
                            let _ = from.shutdown(Shutdown::Both);
                            let _ = to.shutdown(Shutdown::Both);
                        });
                    };
                let limit = first.then(|| (cut_after, cut_flag.clone()));
                pump(client.try_clone().unwrap(), upstream.try_clone().unwrap(), None);
                pump(upstream, client, limit);
            }
        });
        CuttingProxy { addr, connections, cut }
    }

    /// Connections accepted so far.
    pub fn connections(&self) -> usize {
        self.connections.load(std::sync::atomic::Ordering::SeqCst)
    }

    /// Whether the first connection has been cut.
    pub fn has_cut(&self) -> bool {
        self.cut.load(std::sync::atomic::Ordering::SeqCst)
    }
}

/// The lock-step FOM the Java test federates use (`tests/java/LockStep.xml`).
pub fn lock_step_fom() -> FomModule {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/java/LockStep.xml");
    FomModule::new("LockStep.xml", std::fs::read_to_string(path).unwrap())
}

/// How many federates `federation` has, as the RTI lists it (0: it does not exist).
pub fn federates_in(a: &mut RtiAmbassador, federation: &str) -> u32 {
    let list = a.list_federation_executions().unwrap();
    list.iter().find(|f| f.name == federation).map_or(0, |f| f.federate_count)
}
