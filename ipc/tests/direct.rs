//! Direct mode (`central -c`; ours with `--direct`): real C modules (tests/c/modules.c)
//! and our Rust client publish straight to their subscribers, through the REAL central
//! and through ours. Subscribers join late and die mid-stream; the publisher and the
//! other subscribers keep going.
#![allow(clippy::unwrap_used)]

mod common;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use cb3a_ipc::{Module, Value};
use common::cmu::{RealCentral, c_modules, cmu_dir, spawn_role};

const SEQ: &str = "cb3aTestSeq";

/// A direct-mode central of either kind, alive while this lives.
enum Central {
    Real(RealCentral),
    Ours(cb3a_ipc::CentralHandle),
}

impl Central {
    fn addr(&self) -> String {
        match self {
            Central::Real(c) => c.addr.clone(),
            Central::Ours(c) => c.addr().to_string(),
        }
    }
}

/// The C modules and a direct-mode central: the real `central -c` or ours.
fn setup(real: bool, test: &str) -> Option<(PathBuf, Central)> {
    let modules = c_modules(test)?;
    let dir = cmu_dir(test)?;
    let central = if real {
        Central::Real(RealCentral::start_with(&dir, &["-c"]))
    } else {
        Central::Ours(common::private_direct_central())
    };
    Some((modules, central))
}

/// The values of the "seq N" lines a C subscriber printed, sorted: the C library handles
/// a burst read from one direct connection last-first (seen with both centrals), so only
/// routed deliveries keep their order there.
fn seq_lines(out: &str) -> Vec<i64> {
    let mut v: Vec<i64> =
        out.lines().filter_map(|l| l.strip_prefix("seq ")).map(|v| v.parse().unwrap()).collect();
    v.sort_unstable();
    v
}

fn seq_sink(name: &str, addr: &str) -> Module {
    let mut m = Module::connect(name, addr).unwrap();
    assert!(m.is_direct(), "{name}: central did not offer direct mode");
    m.define_msg(SEQ, "int").unwrap();
    m.subscribe_queued(SEQ).unwrap();
    m
}

/// Listens once and returns the values that arrived.
fn take_seq(m: &mut Module, wait: Duration) -> Vec<i64> {
    m.listen(wait).unwrap();
    let mut got = Vec::new();
    while let Some(msg) = m.take_message() {
        match msg.value().unwrap() {
            Value::Int(v) => got.push(v),
            other => panic!("{SEQ} carried {other:?}"),
        }
    }
    got
}

fn wait_handlers(m: &mut Module, want: usize) {
    let t = Instant::now();
    while m.num_handlers(SEQ).unwrap() < want {
        assert!(t.elapsed() < Duration::from_secs(10), "central never reported {want} handler(s)");
        m.listen(Duration::from_millis(20)).unwrap();
    }
}

fn c_publisher_reaches_a_rust_subscriber_directly(real: bool, test: &str) {
    let Some((modules, central)) = setup(real, test) else { return };
    let addr = central.addr();
    let mut sink = seq_sink("rust_seq_sink", &addr);
    let publisher = spawn_role(&modules, &addr, &["seq-pub", "30", "2"]);
    let mut got = Vec::new();
    let t = Instant::now();
    while got.len() < 30 {
        assert!(t.elapsed() < Duration::from_secs(20), "got only {got:?}");
        got.extend(take_seq(&mut sink, Duration::from_millis(100)));
    }
    assert_eq!(got, (0..30).collect::<Vec<_>>());
    let (out, err) = publisher.finish_with_stderr();
    assert!(out.contains("published 30"), "{out}");
    // The C library says so when it opens a connection to a subscriber of its own.
    assert!(err.contains("Direct Connection Established for cb3aTestSeq to rust_seq_sink"), "{err}");
    sink.disconnect().unwrap();
}

#[test]
fn c_publisher_reaches_a_rust_subscriber_directly_through_the_real_central() {
    c_publisher_reaches_a_rust_subscriber_directly(true, "c_pub_rust_sub_real");
}

#[test]
fn c_publisher_reaches_a_rust_subscriber_directly_through_ours() {
    c_publisher_reaches_a_rust_subscriber_directly(false, "c_pub_rust_sub_ours");
}

fn rust_publisher_reaches_a_c_subscriber_directly(real: bool, test: &str) {
    let Some((modules, central)) = setup(real, test) else { return };
    let addr = central.addr();
    let mut sink = spawn_role(&modules, &addr, &["seq-sub", "c_seq_sink", "29"]);
    sink.wait_line("subscribed");
    let mut source = Module::connect("rust_seq_source", &addr).unwrap();
    assert!(source.is_direct());
    source.define_msg(SEQ, "int").unwrap();
    wait_handlers(&mut source, 1);
    for i in 0..30 {
        source.publish(SEQ, &Value::Int(i)).unwrap();
    }
    let (out, err) = sink.finish_with_stderr();
    assert_eq!(seq_lines(&out), (0..30).collect::<Vec<_>>());
    // A direct connection was accepted, through the subscriber's Unix socket: it reported
    // this machine's name as its host, and so is our publisher's.
    assert!(err.contains("New UNIX Connection Established for a Module"), "{err}");
    source.disconnect().unwrap();
}

#[test]
fn rust_publisher_reaches_a_c_subscriber_directly_through_the_real_central() {
    rust_publisher_reaches_a_c_subscriber_directly(true, "rust_pub_c_sub_real");
}

#[test]
fn rust_publisher_reaches_a_c_subscriber_directly_through_ours() {
    rust_publisher_reaches_a_c_subscriber_directly(false, "rust_pub_c_sub_ours");
}

/// Rust publisher; a C subscriber from the start that is killed mid-stream, one that
/// joins late, and a Rust subscriber that must get everything.
fn rust_publisher_outlives_subscribers_that_come_and_go(real: bool, test: &str) {
    let Some((modules, central)) = setup(real, test) else { return };
    let addr = central.addr();
    let (log, _guard) = common::capture_logs(tracing::Level::INFO);
    const N: i64 = 150;
    let mut early = spawn_role(&modules, &addr, &["seq-sub", "c_early", "100000"]);
    early.wait_line("subscribed");
    let mut witness = seq_sink("rust_witness", &addr);
    let mut source = Module::connect("rust_seq_source", &addr).unwrap();
    source.define_msg(SEQ, "int").unwrap();
    wait_handlers(&mut source, 2);
    let mut early = Some(early);
    let mut late = None;
    let mut seen = Vec::new();
    for i in 0..N {
        source.publish(SEQ, &Value::Int(i)).unwrap_or_else(|e| panic!("publish {i}: {e}"));
        source.listen(Duration::from_millis(5)).unwrap();
        seen.extend(take_seq(&mut witness, Duration::ZERO));
        if i == 40 {
            let mut l = spawn_role(&modules, &addr, &["seq-sub", "c_late", &(N - 1).to_string()]);
            l.wait_line("subscribed");
            late = Some(l);
        }
        if i == 90 {
            drop(early.take()); // SIGKILL, mid-stream
        }
    }
    let t = Instant::now();
    while seen.len() < N as usize {
        assert!(t.elapsed() < Duration::from_secs(10), "witness got only {} values", seen.len());
        seen.extend(take_seq(&mut witness, Duration::from_millis(50)));
    }
    assert_eq!(seen, (0..N).collect::<Vec<_>>());
    let got = seq_lines(&late.unwrap().finish());
    let first = *got.first().unwrap();
    // The late subscriber gets an unbroken tail from shortly after it subscribed.
    assert!((41..=90).contains(&first), "late subscriber started at {first}");
    assert_eq!(got, (first..N).collect::<Vec<_>>());
    // The publisher says who came and who went.
    let log = log.text();
    let said = |what: &str, module: &str| log.lines().any(|l| l.contains(what) && l.contains(module));
    assert!(said("subscriber joined", "c_late"), "{log}");
    assert!(said("subscriber left", "c_early"), "{log}");
    source.disconnect().unwrap();
    witness.disconnect().unwrap();
}

#[test]
fn rust_publisher_outlives_subscribers_that_come_and_go_through_the_real_central() {
    rust_publisher_outlives_subscribers_that_come_and_go(true, "rust_pub_churn_real");
}

#[test]
fn rust_publisher_outlives_subscribers_that_come_and_go_through_ours() {
    rust_publisher_outlives_subscribers_that_come_and_go(false, "rust_pub_churn_ours");
}

/// C publisher; a Rust subscriber that dies mid-stream (dropped without disconnecting),
/// one that joins late, and a C subscriber that must get everything.
fn c_publisher_outlives_rust_subscribers_that_come_and_go(real: bool, test: &str) {
    let Some((modules, central)) = setup(real, test) else { return };
    let addr = central.addr();
    const N: i64 = 150;
    let mut witness = spawn_role(&modules, &addr, &["seq-sub", "c_witness", &(N - 1).to_string()]);
    witness.wait_line("subscribed");
    let mut early = Some(seq_sink("rust_early", &addr));
    let publisher = spawn_role(&modules, &addr, &["seq-pub", &N.to_string(), "10"]);
    let mut late: Option<Module> = None;
    let mut late_got = Vec::new();
    let t = Instant::now();
    while late_got.last() != Some(&(N - 1)) {
        assert!(t.elapsed() < Duration::from_secs(30), "late subscriber got {late_got:?}");
        if let Some(m) = early.as_mut() {
            let got = take_seq(m, Duration::from_millis(2));
            if got.iter().any(|v| *v >= 30) && late.is_none() {
                late = Some(seq_sink("rust_late", &addr));
            }
            if got.iter().any(|v| *v >= 90) {
                early = None; // dies: sockets closed, no x_ipc_CloseMsg
            }
        }
        match late.as_mut() {
            Some(m) => late_got.extend(take_seq(m, Duration::from_millis(2))),
            None => std::thread::sleep(Duration::from_millis(2)),
        }
    }
    let first = late_got[0];
    assert!((30..=90).contains(&first), "late subscriber started at {first}");
    assert_eq!(late_got, (first..N).collect::<Vec<_>>());
    assert!(publisher.finish().contains(&format!("published {N}")));
    assert_eq!(seq_lines(&witness.finish()), (0..N).collect::<Vec<_>>());
}

#[test]
fn c_publisher_outlives_rust_subscribers_that_come_and_go_through_the_real_central() {
    c_publisher_outlives_rust_subscribers_that_come_and_go(true, "c_pub_churn_real");
}

#[test]
fn c_publisher_outlives_rust_subscribers_that_come_and_go_through_ours() {
    c_publisher_outlives_rust_subscribers_that_come_and_go(false, "c_pub_churn_ours");
}

/// Direct subscribers beside one that does not listen (`IPC_connectNoListen`): each
/// gets every value once, whoever publishes. A publisher that cannot reach every handler
/// directly (the C one, a listening Rust one) sends through central, which delivers to
/// all; so does a publisher that does not listen itself.
fn direct_and_routed_subscribers_side_by_side(real: bool, test: &str) {
    let Some((modules, central)) = setup(real, test) else { return };
    let addr = central.addr();
    let opts = cb3a_ipc::ModuleOptions { listen_direct: false, ..Default::default() };
    let mut routed = Module::connect_with("rust_routed", &addr, &opts).unwrap();
    assert!(!routed.is_direct());
    routed.define_msg(SEQ, "int").unwrap();
    routed.subscribe_queued(SEQ).unwrap();
    let mut direct_sink = spawn_role(&modules, &addr, &["seq-sub", "c_direct_sink", "59"]);
    direct_sink.wait_line("subscribed");
    let publisher = spawn_role(&modules, &addr, &["seq-pub", "20", "2"]);
    let mut got = Vec::new();
    let t = Instant::now();
    while got.len() < 20 {
        assert!(t.elapsed() < Duration::from_secs(20), "routed module got {got:?}");
        got.extend(take_seq(&mut routed, Duration::from_millis(50)));
    }
    assert_eq!(got, (0..20).collect::<Vec<_>>());
    publisher.finish();
    let mut source = Module::connect_with("rust_routed_source", &addr, &opts).unwrap();
    source.define_msg(SEQ, "int").unwrap();
    for i in 20..40 {
        source.publish(SEQ, &Value::Int(i)).unwrap();
    }
    let mut listening = Module::connect("rust_direct_source", &addr).unwrap();
    assert!(listening.is_direct());
    listening.define_msg(SEQ, "int").unwrap();
    for i in 40..60 {
        listening.publish(SEQ, &Value::Int(i)).unwrap();
    }
    assert_eq!(seq_lines(&direct_sink.finish()), (0..60).collect::<Vec<_>>());
    let t = Instant::now();
    while got.len() < 60 {
        assert!(t.elapsed() < Duration::from_secs(20), "routed module got {got:?}");
        got.extend(take_seq(&mut routed, Duration::from_millis(50)));
    }
    assert_eq!(got, (0..60).collect::<Vec<_>>());
}

#[test]
fn direct_and_routed_subscribers_side_by_side_through_the_real_central() {
    direct_and_routed_subscribers_side_by_side(true, "direct_and_routed_real");
}

#[test]
fn direct_and_routed_subscribers_side_by_side_through_ours() {
    direct_and_routed_subscribers_side_by_side(false, "direct_and_routed_ours");
}

/// Query/response between real C modules, which in direct mode ask each other directly
/// once central has told them where the responder listens.
#[test]
fn c_queries_work_under_our_direct_central() {
    let Some((modules, central)) = setup(false, "c_queries_direct_ours") else { return };
    let addr = central.addr();
    let mut responder = spawn_role(&modules, &addr, &["responder", "2"]);
    responder.wait_line("subscribed");
    assert!(spawn_role(&modules, &addr, &["asker", "5"]).finish().contains("reply 10 answer\n"));
    assert!(spawn_role(&modules, &addr, &["asker", "21"]).finish().contains("reply 42 answer\n"));
    responder.finish();
}

/// A hostile peer on a subscriber's direct port (garbage, then a frame for a handler the
/// module does not have) is dropped; the module keeps taking real publishers' messages.
#[test]
fn a_subscriber_drops_a_hostile_direct_peer_and_keeps_going() {
    use std::io::{Read, Write};
    let central = common::private_direct_central();
    let addr = central.addr().to_string();
    let mut sink = seq_sink("rust_sink", &addr);
    let port = sink.direct_port().unwrap();
    let mut source = Module::connect("rust_source", &addr).unwrap();
    source.define_msg(SEQ, "int").unwrap();
    wait_handlers(&mut source, 1);
    for hostile in [
        // A header whose sections claim 2 GiB.
        common::unhex("7fffffff7fffffffffffffff000000c32200000fffffffff00000001"),
        // A well-formed delivery for handler 5, which the module does not have.
        common::unhex("000000000000000cffffffff000000052200000fffffffff00000001040000000400000007000000"),
    ] {
        let mut peer = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
        peer.set_read_timeout(Some(Duration::from_millis(200))).unwrap();
        peer.write_all(&hostile).unwrap();
        // The module reads it inside listen and hangs up on it.
        let t = Instant::now();
        let mut buf = [0u8; 16];
        loop {
            assert!(t.elapsed() < Duration::from_secs(5), "hostile peer was not dropped");
            assert!(take_seq(&mut sink, Duration::from_millis(20)).is_empty());
            match peer.read(&mut buf) {
                Ok(0) => break,
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => break,
                _ => {}
            }
        }
    }
    for i in 0..5 {
        source.publish(SEQ, &Value::Int(i)).unwrap();
    }
    let mut got = Vec::new();
    let t = Instant::now();
    while got.len() < 5 {
        assert!(t.elapsed() < Duration::from_secs(5), "got {got:?}");
        got.extend(take_seq(&mut sink, Duration::from_millis(50)));
    }
    assert_eq!(got, (0..5).collect::<Vec<_>>());
}
