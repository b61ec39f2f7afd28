//! Our Rust client beside real C modules (tests/c/modules.c), through the REAL CMU IPC
//! 3.9.1 `central` binary and through ours, scenario by scenario: publish/subscribe,
//! `IPC_numHandlers`, query/response both ways, fixed-length messages and enums.
#![allow(clippy::unwrap_used)]

mod common;

use std::time::{Duration, Instant};

use cb3a_ipc::{Module, Value};
use common::cmu::{RealCentral, c_modules, spawn_role};

/// Where a scenario runs: a central's address and the C modules.
struct Central {
    addr: String,
    modules: std::path::PathBuf,
}

/// Runs `scenario` through the real central (`real`) or a private one of ours.
fn through(real: bool, test: &str, scenario: fn(&Central)) {
    let Some(modules) = c_modules(test) else { return };
    let Some(dir) = common::cmu::cmu_dir(test) else { return };
    if real {
        let c = RealCentral::start(&dir);
        scenario(&Central { addr: c.addr.clone(), modules });
    } else {
        let c = common::private_central();
        scenario(&Central { addr: c.addr().to_string(), modules });
    }
}

/// The same, both centrals in direct mode (the real `central -c`, ours `--direct`).
fn through_direct(real: bool, test: &str, scenario: fn(&Central)) {
    let Some(modules) = c_modules(test) else { return };
    let Some(dir) = common::cmu::cmu_dir(test) else { return };
    if real {
        let c = RealCentral::start_with(&dir, &["-c"]);
        scenario(&Central { addr: c.addr.clone(), modules });
    } else {
        let c = common::private_direct_central();
        scenario(&Central { addr: c.addr().to_string(), modules });
    }
}

/// Every scenario of this file once more in direct mode, through both centrals.
macro_rules! direct_too {
    ($($scenario:ident),* $(,)?) => {
        mod direct {
            $(
                mod $scenario {
                    #[test]
                    fn real() {
                        super::super::through_direct(true, concat!(stringify!($scenario), "_direct_real"), super::super::$scenario);
                    }
                    #[test]
                    fn ours() {
                        super::super::through_direct(false, concat!(stringify!($scenario), "_direct_ours"), super::super::$scenario);
                    }
                }
            )*
        }
    };
}

direct_too!(
    rust_modules_publish_and_subscribe,
    num_handlers_counts_subscribers,
    rust_asks_a_c_responder_and_answers_a_c_asker,
    queries_reach_a_responder_that_does_not_listen,
    fixed_length_messages_between_rust_and_c,
    enums_from_a_c_module,
);

fn listen_for(m: &mut Module, what: &str) -> cb3a_ipc::Message {
    let t = Instant::now();
    loop {
        if let Some(msg) = m.take_message() {
            return msg;
        }
        assert!(t.elapsed() < Duration::from_secs(10), "no {what} within 10 s");
        let _ = m.listen(Duration::from_millis(100)).unwrap();
    }
}

fn rust_modules_publish_and_subscribe(central: &Central) {
    let fmt = "{int, [double:3], string, <int:1>}";
    let mut sink = Module::connect("rust_sink", &central.addr).unwrap();
    sink.define_msg("cb3aTestTrack", fmt).unwrap();
    sink.subscribe_queued("cb3aTestTrack").unwrap();
    let mut source = Module::connect("rust_source", &central.addr).unwrap();
    source.define_msg("cb3aTestTrack", fmt).unwrap();
    let t = Instant::now();
    while source.num_handlers("cb3aTestTrack").unwrap() == 0 {
        assert!(t.elapsed() < Duration::from_secs(10), "real central never reported the handler");
        source.listen(Duration::from_millis(20)).unwrap();
    }
    let v = Value::Struct(vec![
        Value::Int(2),
        Value::Array(vec![Value::Double(1.5), Value::Double(-2.0), Value::Double(3.25)]),
        Value::String("leg 2".into()),
        Value::Array(vec![Value::Int(7), Value::Int(8)]),
    ]);
    source.publish("cb3aTestTrack", &v).unwrap();
    let got = listen_for(&mut sink, "track");
    assert_eq!(got.value().unwrap(), v);
    source.disconnect().unwrap();
    sink.disconnect().unwrap();
}

fn num_handlers_counts_subscribers(central: &Central) {
    let modules = &central.modules;
    let mut m = Module::connect("rust_counter", &central.addr).unwrap();
    assert_eq!(m.num_handlers("cb3aTestInt").unwrap(), 0);
    let mut sink = spawn_role(modules, &central.addr, &["sub-int"]);
    sink.wait_line("subscribed");
    // The subscription is an Inform on the C module's own connection: central may see our
    // query first, so poll as real modules do.
    let t = Instant::now();
    let mut n = 0;
    while n == 0 && t.elapsed() < Duration::from_secs(5) {
        n = m.num_handlers("cb3aTestInt").unwrap();
    }
    assert_eq!(n, 1);
    m.define_msg("cb3aTestInt", "int").unwrap();
    m.publish("cb3aTestInt", &Value::Int(42)).unwrap();
    assert!(sink.finish().contains("int 42\n"));
}

fn rust_asks_a_c_responder_and_answers_a_c_asker(central: &Central) {
    let modules = &central.modules;
    let (ask, answer, fmt) = ("cb3aTestAsk", "cb3aTestAnswer", "{int, string}");

    let mut responder = spawn_role(modules, &central.addr, &["responder", "1"]);
    responder.wait_line("subscribed");
    let mut asker = Module::connect("rust_asker", &central.addr).unwrap();
    asker.define_msg(ask, fmt).unwrap();
    asker.define_msg(answer, fmt).unwrap();
    let reply =
        asker.query_response(ask, &Value::Struct(vec![Value::Int(9), Value::String("q".into())])).unwrap();
    assert_eq!(reply.name, answer);
    assert_eq!(reply.value().unwrap(), Value::Struct(vec![Value::Int(18), Value::String("answer".into())]));
    assert!(responder.finish().contains("asked 9 q\n"));

    let mut me = Module::connect("rust_responder", &central.addr).unwrap();
    me.define_msg(ask, fmt).unwrap();
    me.define_msg(answer, fmt).unwrap();
    me.subscribe_queued(ask).unwrap();
    let c_asker = spawn_role(modules, &central.addr, &["asker", "30"]);
    let q = listen_for(&mut me, "query");
    assert!(q.is_query());
    let Value::Struct(fs) = q.value().unwrap() else { panic!("query not a struct") };
    assert_eq!(fs[0], Value::Int(30));
    me.respond(&q, answer, &Value::Struct(vec![Value::Int(31), Value::String("from rust".into())])).unwrap();
    assert!(c_asker.finish().contains("reply 31 from rust\n"));
}

/// A responder connected without listening (`IPC_connectNoListen`: in direct mode central
/// lists it with port -1) answers a Rust asker and a C asker: the query must reach it
/// through central, under the message's plain id.
fn queries_reach_a_responder_that_does_not_listen(central: &Central) {
    let (ask, answer, fmt) = ("cb3aTestAsk", "cb3aTestAnswer", "{int, string}");
    let opts = cb3a_ipc::ModuleOptions { listen_direct: false, ..Default::default() };
    let mut me = Module::connect_with("rust_portless_responder", &central.addr, &opts).unwrap();
    assert_eq!(me.direct_port(), None);
    me.define_msg(ask, fmt).unwrap();
    me.define_msg(answer, fmt).unwrap();
    me.subscribe_queued(ask).unwrap();
    let addr = central.addr.clone();
    let asker = std::thread::spawn(move || {
        let mut asker = Module::connect("rust_asker_of_portless", &addr).unwrap();
        asker.define_msg(ask, fmt).unwrap();
        asker.define_msg(answer, fmt).unwrap();
        let q = Value::Struct(vec![Value::Int(4), Value::String("rust".into())]);
        let reply = asker.query_response(ask, &q).unwrap();
        asker.disconnect().unwrap();
        reply.value().unwrap()
    });
    let c_asker = spawn_role(&central.modules, &central.addr, &["asker", "30"]);
    let mut seen = Vec::new();
    for _ in 0..2 {
        let q = listen_for(&mut me, "query");
        assert!(q.is_query());
        let Value::Struct(fs) = q.value().unwrap() else { panic!("query not a struct") };
        let Value::Int(n) = fs[0] else { panic!("query carried {fs:?}") };
        seen.push(n);
        me.respond(&q, answer, &Value::Struct(vec![Value::Int(n + 1), Value::String("portless".into())]))
            .unwrap();
    }
    seen.sort_unstable();
    assert_eq!(seen, [4, 30]);
    assert_eq!(asker.join().unwrap(), Value::Struct(vec![Value::Int(5), Value::String("portless".into())]));
    assert!(c_asker.finish().contains("reply 31 portless\n"));
    me.disconnect().unwrap();
}

#[test]
fn queries_reach_a_responder_that_does_not_listen_real() {
    through(true, "portless_responder_real", queries_reach_a_responder_that_does_not_listen);
}

#[test]
fn queries_reach_a_responder_that_does_not_listen_ours() {
    through(false, "portless_responder_ours", queries_reach_a_responder_that_does_not_listen);
}

fn fixed_length_messages_between_rust_and_c(central: &Central) {
    let modules = &central.modules;
    // C publishes, Rust receives the raw bytes (learning from central that it is fixed).
    let mut sink = Module::connect("rust_fixed_sink", &central.addr).unwrap();
    sink.subscribe_queued("cb3aTestFixed").unwrap();
    spawn_role(modules, &central.addr, &["fixed-pub"]).finish();
    let got = listen_for(&mut sink, "fixed message");
    assert_eq!(got.data, (0xa0..0xac).collect::<Vec<u8>>());
    sink.disconnect().unwrap();
    // Rust publishes, C receives.
    let mut c_sink = spawn_role(modules, &central.addr, &["fixed-sub"]);
    c_sink.wait_line("subscribed");
    let mut source = Module::connect("rust_fixed_source", &central.addr).unwrap();
    source.define_fixed_msg("cb3aTestFixed", 12).unwrap();
    assert!(source.publish_raw("cb3aTestFixed", &[1; 5]).is_err(), "wrong length refused");
    source
        .publish_raw(
            "cb3aTestFixed",
            &[0x10, 0x11, 0x12, 0x13, 0x14, 0x15, 0x16, 0x17, 0x18, 0x19, 0x1a, 0x1b],
        )
        .unwrap();
    assert!(c_sink.finish().contains("fixed 12 10 11 12 13 14 15 16 17 18 19 1a 1b\n"));
}

fn enums_from_a_c_module(central: &Central) {
    let modules = &central.modules;
    let mut sink = Module::connect("rust_enum_sink", &central.addr).unwrap();
    sink.define_msg("cb3aTestEnum", "{int, {enum RED, GREEN, BLUE}, {enum : 7}, double}").unwrap();
    sink.subscribe_queued("cb3aTestEnum").unwrap();
    spawn_role(modules, &central.addr, &["enum-pub"]).finish();
    let got = listen_for(&mut sink, "enum message");
    assert_eq!(
        got.value().unwrap(),
        Value::Struct(vec![Value::Int(7), Value::Enum(2), Value::Enum(5), Value::Double(2.5)])
    );
}

#[test]
fn rust_modules_publish_and_subscribe_real() {
    through(true, "rust_modules_publish_and_subscribe_real", rust_modules_publish_and_subscribe);
}

#[test]
fn rust_modules_publish_and_subscribe_ours() {
    through(false, "rust_modules_publish_and_subscribe_ours", rust_modules_publish_and_subscribe);
}

#[test]
fn num_handlers_counts_subscribers_real() {
    through(true, "num_handlers_counts_subscribers_real", num_handlers_counts_subscribers);
}

#[test]
fn num_handlers_counts_subscribers_ours() {
    through(false, "num_handlers_counts_subscribers_ours", num_handlers_counts_subscribers);
}

#[test]
fn rust_asks_a_c_responder_and_answers_a_c_asker_real() {
    through(
        true,
        "rust_asks_a_c_responder_and_answers_a_c_asker_real",
        rust_asks_a_c_responder_and_answers_a_c_asker,
    );
}

#[test]
fn rust_asks_a_c_responder_and_answers_a_c_asker_ours() {
    through(
        false,
        "rust_asks_a_c_responder_and_answers_a_c_asker_ours",
        rust_asks_a_c_responder_and_answers_a_c_asker,
    );
}

#[test]
fn fixed_length_messages_between_rust_and_c_real() {
    through(true, "fixed_length_messages_between_rust_and_c_real", fixed_length_messages_between_rust_and_c);
}

#[test]
fn fixed_length_messages_between_rust_and_c_ours() {
    through(false, "fixed_length_messages_between_rust_and_c_ours", fixed_length_messages_between_rust_and_c);
}

#[test]
fn enums_from_a_c_module_real() {
    through(true, "enums_from_a_c_module_real", enums_from_a_c_module);
}

#[test]
fn enums_from_a_c_module_ours() {
    through(false, "enums_from_a_c_module_ours", enums_from_a_c_module);
}

/// How many messages one `listen` handles once `count` are queued for `sink` in central
/// and the first (which names the message, so it goes alone) has been taken.
fn burst_after_first(central: &Central, capacity: Option<usize>, count: i64) -> usize {
    let mut sink = Module::connect("rust_burst_sink", &central.addr).unwrap();
    if let Some(n) = capacity {
        sink.set_capacity(n).unwrap();
    }
    sink.define_msg("cb3aTestBurst", "int").unwrap();
    sink.subscribe_queued("cb3aTestBurst").unwrap();
    let mut source = Module::connect("rust_burst_source", &central.addr).unwrap();
    source.define_msg("cb3aTestBurst", "int").unwrap();
    let t = Instant::now();
    while source.num_handlers("cb3aTestBurst").unwrap() == 0 {
        assert!(t.elapsed() < Duration::from_secs(10), "central never reported the handler");
        source.listen(Duration::from_millis(20)).unwrap();
    }
    for i in 0..count {
        source.publish("cb3aTestBurst", &Value::Int(i)).unwrap();
    }
    assert_eq!(listen_for(&mut sink, "first").value().unwrap(), Value::Int(0));
    // Time for central to send whatever the capacity lets it send at once.
    std::thread::sleep(Duration::from_millis(300));
    let n = match sink.listen(Duration::from_secs(5)).unwrap() {
        cb3a_ipc::Listen::Handled(n) => n,
        cb3a_ipc::Listen::Timeout => 0,
    };
    let mut next = 1;
    while next < count {
        let got = listen_for(&mut sink, "the rest");
        assert_eq!(got.value().unwrap(), Value::Int(next), "in order, none lost");
        next += 1;
    }
    source.disconnect().unwrap();
    sink.disconnect().unwrap();
    n
}

fn capacity_lets_a_rust_module_take_a_burst(central: &Central) {
    assert_eq!(burst_after_first(central, None, 12), 1, "one at a time without IPC_setCapacity");
    // The real central sends fewer than the capacity at once (4 of 8 here), ours all 8.
    let n = burst_after_first(central, Some(8), 12);
    assert!((2..=8).contains(&n), "{n} messages at once with capacity 8");
}

#[test]
fn capacity_lets_a_rust_module_take_a_burst_real() {
    through(true, "capacity_lets_a_rust_module_take_a_burst_real", capacity_lets_a_rust_module_take_a_burst);
}

#[test]
fn capacity_lets_a_rust_module_take_a_burst_ours() {
    through(false, "capacity_lets_a_rust_module_take_a_burst_ours", capacity_lets_a_rust_module_take_a_burst);
}
