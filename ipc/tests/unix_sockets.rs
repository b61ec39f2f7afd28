//! Unix domain sockets as the real CMU IPC 3.9.1 uses them (`/tmp/x_ipc/<port>`, tried
//! first when central's host is this machine's name): real C modules with our central,
//! our client with the real central, the fall back to TCP, the socket file's life, and
//! direct-mode peers on one machine.
#![allow(clippy::unwrap_used)]

mod common;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use cb3a_ipc::central::{self, CentralConfig};
use cb3a_ipc::{Module, Value};
use common::cmu::{RealCentral, c_modules, cmu_dir, free_port, spawn_role};

const INT_MSG: &str = "cb3aTestInt";
const SEQ: &str = "cb3aTestSeq";

/// This machine's name: the host part with which the C library tries the Unix socket.
fn host() -> &'static str {
    cb3a_ipc::sockets::this_host().expect("/proc/sys/kernel/hostname names this machine")
}

fn unix_path(port: u16) -> PathBuf {
    cb3a_ipc::sockets::socket_path(Path::new(cb3a_ipc::sockets::SOCKET_DIR), port)
}

/// Waits for one `cb3aTestInt` on a queued subscription and returns it.
fn take_int(m: &mut Module) -> i64 {
    let t = Instant::now();
    loop {
        assert!(t.elapsed() < Duration::from_secs(20), "no {INT_MSG} arrived");
        m.listen(Duration::from_millis(100)).unwrap();
        if let Some(msg) = m.take_message() {
            match msg.value().unwrap() {
                Value::Int(v) => return v,
                other => panic!("{INT_MSG} carried {other:?}"),
            }
        }
    }
}

/// A C subscriber and a C publisher through `central`; the subscriber must get 42.
fn c_pair_through(modules: &Path, central: &str) {
    let mut sink = spawn_role(modules, central, &["sub-int"]);
    sink.wait_line("subscribed");
    let publisher = spawn_role(modules, central, &["wait-publish"]);
    assert!(publisher.finish().contains("handlers 1"));
    assert!(sink.finish().contains("int 42"));
}

#[test]
fn c_modules_reach_our_central_through_its_unix_socket() {
    let Some(modules) = c_modules("unix_c_to_ours") else { return };
    // TCP on 127.0.0.2 only: the modules' TCP connect to this host's name (127.0.0.1)
    // is refused, so what they exchange went through /tmp/x_ipc/<port>.
    let config = CentralConfig { addr: "127.0.0.2:0".parse().unwrap(), ..CentralConfig::default() };
    let ours = central::start(&config).unwrap();
    let port = ours.addr().port();
    assert!(
        std::net::TcpStream::connect((host(), port)).is_err(),
        "{}:{port} must not reach central over TCP for this test to prove anything",
        host()
    );
    assert_eq!(ours.unix_path(), Some(unix_path(port).as_path()));
    c_pair_through(&modules, &format!("{}:{port}", host()));
    // A module of ours finds it the same way.
    let m = Module::connect("rust_unix_probe", &format!("{}:{port}", host())).unwrap();
    assert!(m.uses_unix_socket());
    m.disconnect().unwrap();
    ours.stop();
    assert!(!unix_path(port).exists(), "central leaves no socket file behind when it stops");
}

#[test]
fn our_client_reaches_the_real_central_through_its_unix_socket() {
    let Some(modules) = c_modules("unix_rust_to_real") else { return };
    let Some(dir) = cmu_dir("unix_rust_to_real") else { return };
    let real = RealCentral::start(&dir);
    let port: u16 = real.addr.rsplit_once(':').unwrap().1.parse().unwrap();
    let by_name = format!("{}:{port}", host());
    let mut sink = Module::connect("rust_unix_sink", &by_name).unwrap();
    assert!(sink.uses_unix_socket(), "the real central listens on {}", unix_path(port).display());
    sink.define_msg(INT_MSG, "int").unwrap();
    sink.subscribe_queued(INT_MSG).unwrap();
    // The C publisher over TCP, our subscriber over the Unix socket.
    let publisher = spawn_role(&modules, &real.addr, &["wait-publish"]);
    assert_eq!(take_int(&mut sink), 42);
    publisher.finish();
    sink.disconnect().unwrap();
    // And the other way: our publisher over the Unix socket to a C subscriber over TCP.
    let mut c_sink = spawn_role(&modules, &real.addr, &["sub-int"]);
    c_sink.wait_line("subscribed");
    let mut source = Module::connect("rust_unix_source", &by_name).unwrap();
    assert!(source.uses_unix_socket());
    source.define_msg(INT_MSG, "int").unwrap();
    source.publish(INT_MSG, &Value::Int(42)).unwrap();
    assert!(c_sink.finish().contains("int 42"));
    source.disconnect().unwrap();
}

#[test]
fn without_a_unix_socket_modules_fall_back_to_tcp() {
    let Some(modules) = c_modules("unix_fallback") else { return };
    let ours = central::start(&CentralConfig { unix_dir: None, ..CentralConfig::on_port(0) }).unwrap();
    assert_eq!(ours.unix_path(), None);
    let by_name = format!("{}:{}", host(), ours.addr().port());
    let m = Module::connect("rust_tcp_probe", &by_name).unwrap();
    assert!(!m.uses_unix_socket());
    m.disconnect().unwrap();
    // The C library tries /tmp/x_ipc/<port>, finds nothing, and connects over TCP.
    c_pair_through(&modules, &by_name);
}

#[test]
fn a_stale_socket_file_is_replaced_and_removed_on_stop() {
    let port = free_port();
    let path = unix_path(port);
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    // What a central killed by SIGKILL leaves: a socket file nobody listens on.
    drop(std::os::unix::net::UnixListener::bind(&path).unwrap());
    assert!(path.exists());
    let ours = central::start(&CentralConfig::on_port(port)).unwrap();
    assert_eq!(ours.unix_path(), Some(path.as_path()));
    let m = Module::connect("rust_after_stale", &format!("{}:{port}", host())).unwrap();
    assert!(m.uses_unix_socket(), "the stale file was replaced by a live socket");
    m.disconnect().unwrap();
    ours.stop();
    assert!(!path.exists());
}

#[test]
fn a_unix_socket_that_cannot_be_bound_leaves_tcp_serving() {
    // A directory that cannot exist: its parent is a regular file.
    let file = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("not-a-dir-{}", std::process::id()));
    std::fs::write(&file, b"").unwrap();
    let config = CentralConfig { unix_dir: Some(file.join("x_ipc")), ..CentralConfig::on_port(0) };
    let ours = central::start(&config).unwrap();
    assert_eq!(ours.unix_path(), None);
    let mut a = Module::connect("rust_tcp_a", &format!("{}:{}", host(), ours.addr().port())).unwrap();
    assert!(!a.uses_unix_socket());
    a.define_msg(INT_MSG, "int").unwrap();
    a.subscribe_queued(INT_MSG).unwrap();
    let mut b = Module::connect("rust_tcp_b", &ours.addr().to_string()).unwrap();
    b.define_msg(INT_MSG, "int").unwrap();
    b.publish(INT_MSG, &Value::Int(42)).unwrap();
    assert_eq!(take_int(&mut a), 42);
    let _ = std::fs::remove_file(&file);
}

#[test]
fn direct_mode_peers_on_one_machine_meet_through_unix_sockets() {
    let Some(modules) = c_modules("unix_direct") else { return };
    let ours = common::private_direct_central();
    let addr = ours.addr().to_string();
    let (log, _guard) = common::capture_logs(tracing::Level::DEBUG);
    let mut sink = Module::connect("rust_direct_unix_sink", &addr).unwrap();
    let port = sink.direct_port().expect("a direct-mode module listens");
    assert!(port >= 8000, "the C library's scan starts at 8000; we listened on {port}");
    let path = unix_path(port);
    assert!(path.exists(), "a direct-mode module listens on {} too", path.display());
    sink.define_msg(SEQ, "int").unwrap();
    sink.subscribe_queued(SEQ).unwrap();
    // The C publisher sees our host name equal to its own and takes the Unix socket.
    let publisher = spawn_role(&modules, &addr, &["seq-pub", "5", "2"]);
    let mut got = Vec::new();
    let t = Instant::now();
    while got.len() < 5 {
        assert!(t.elapsed() < Duration::from_secs(20), "got only {got:?}");
        sink.listen(Duration::from_millis(100)).unwrap();
        while let Some(m) = sink.take_message() {
            got.push(m.value().unwrap());
        }
    }
    assert_eq!(got, (0..5).map(Value::Int).collect::<Vec<_>>());
    publisher.finish();
    let text = log.text();
    assert!(
        text.lines().any(|l| l.contains("publisher connected directly") && l.contains("addr=unix")),
        "{text}"
    );
    sink.disconnect().unwrap();
    assert!(!path.exists(), "the direct socket file goes with the module");
}
