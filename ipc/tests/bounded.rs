//! Central's memory per module is bounded: a module that stops reading is disconnected
//! with a logged reason once its queue passes the bound, and the others keep going.
#![allow(clippy::unwrap_used)]

use std::time::{Duration, Instant};

use cb3a_ipc::central::{self, CentralConfig};
use cb3a_ipc::{IpcError, Module, Value};

#[test]
fn a_module_that_stops_reading_is_dropped_and_the_others_keep_going() {
    let config = CentralConfig { max_queued_bytes: 64 * 1024, ..CentralConfig::on_port(0) };
    let central = central::start(&config).unwrap();
    let addr = central.addr().to_string();
    let body = "x".repeat(100);
    let mut stuck = Module::connect("stuck", &addr).unwrap();
    stuck.define_msg("cb3aTestBulk", "{int, string}").unwrap();
    stuck.subscribe_queued("cb3aTestBulk").unwrap();
    let mut sink = Module::connect("sink", &addr).unwrap();
    sink.define_msg("cb3aTestBulk", "{int, string}").unwrap();
    sink.subscribe_queued("cb3aTestBulk").unwrap();
    let mut source = Module::connect("source", &addr).unwrap();
    source.define_msg("cb3aTestBulk", "{int, string}").unwrap();
    while source.num_handlers("cb3aTestBulk").unwrap() < 2 {
        source.listen(Duration::from_millis(10)).unwrap();
    }
    // 5000 x ~110 bytes is ~8 times the bound. "sink" takes every batch of 100 before the
    // next is sent, so only "stuck", which never reads, goes over it.
    let n = 5000;
    let mut got = 0;
    for batch in 0..n / 100 {
        for i in batch * 100..(batch + 1) * 100 {
            source
                .publish("cb3aTestBulk", &Value::Struct(vec![Value::Int(i), Value::String(body.clone())]))
                .unwrap();
        }
        let t = Instant::now();
        while got < (batch + 1) * 100 {
            assert!(t.elapsed() < Duration::from_secs(20), "the reading module got only {got}");
            sink.listen(Duration::from_millis(50)).unwrap();
            while let Some(m) = sink.take_message() {
                let Value::Struct(f) = m.value().unwrap() else { panic!("not a struct") };
                assert_eq!(f[0], Value::Int(got), "in order, none lost");
                got += 1;
            }
        }
    }
    assert!(source.num_handlers("cb3aTestBulk").unwrap() == 1, "central still lists the stuck module");
    // The stuck module finds its connection closed once it reads again.
    let t = Instant::now();
    let err = loop {
        match stuck.listen(Duration::from_millis(50)) {
            Err(e) => break e,
            Ok(_) => {
                while stuck.take_message().is_some() {}
                assert!(t.elapsed() < Duration::from_secs(20), "the stuck module was never disconnected");
            }
        }
    };
    assert!(matches!(err, IpcError::Disconnected), "{err}");
}
