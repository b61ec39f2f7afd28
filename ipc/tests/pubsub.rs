//! Publish/subscribe through our central over loopback, as components use it.
#![allow(clippy::unwrap_used)]

mod common;

use std::sync::{Arc, Mutex};
use std::time::Duration;

use cb3a_ipc::client::{Listen, Module};
use cb3a_ipc::embedded::INPROC;
use cb3a_ipc::value::Value;
use cb3a_ipc::{ByteOrder, IpcError};

const FMT: &str = "{int, double, string}";

fn sample(i: i64) -> Value {
    Value::Struct(vec![Value::Int(i), Value::Double(i as f64 * 0.5), Value::String(format!("m{i}"))])
}

#[test]
fn routed_messages_arrive_in_order_through_the_one_at_a_time_queue() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let mut sub = Module::connect("sub", &addr).unwrap();
    sub.define_msg("DATA", FMT).unwrap();
    sub.subscribe_queued("DATA").unwrap();
    let mut publ = Module::connect("pub", &addr).unwrap();
    publ.define_msg("DATA", FMT).unwrap();
    for i in 0..50 {
        publ.publish("DATA", &sample(i)).unwrap();
    }
    let mut got = Vec::new();
    while got.len() < 50 {
        assert_ne!(sub.listen(Duration::from_secs(5)).unwrap(), Listen::Timeout, "after {}", got.len());
        while let Some(m) = sub.take_message() {
            assert_eq!(m.name, "DATA");
            assert_eq!(m.byte_order, ByteOrder::Little);
            got.push(m.value().unwrap());
        }
    }
    assert_eq!(got, (0..50).map(sample).collect::<Vec<_>>());
    assert_eq!(sub.listen(Duration::from_millis(20)).unwrap(), Listen::Timeout);
}

#[test]
fn callbacks_and_several_subscribers_each_get_every_message() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let seen = Arc::new(Mutex::new(Vec::new()));
    let mut subs = Vec::new();
    for n in 0..2 {
        let mut m = Module::connect(&format!("sub{n}"), &addr).unwrap();
        m.define_msg("EV", "{int, string}").unwrap();
        let s = seen.clone();
        m.subscribe("EV", move |msg| s.lock().unwrap().push((n, msg.value().unwrap()))).unwrap();
        subs.push(m);
    }
    let mut p = Module::connect("pub", &addr).unwrap();
    p.define_msg("EV", "{int, string}").unwrap();
    let v = Value::Struct(vec![Value::Int(7), Value::String(String::new())]);
    p.publish("EV", &v).unwrap();
    for m in &mut subs {
        assert_eq!(m.listen(Duration::from_secs(5)).unwrap(), Listen::Handled(1));
    }
    let mut got = seen.lock().unwrap().clone();
    got.sort_by_key(|(n, _)| *n);
    assert_eq!(got, vec![(0, v.clone()), (1, v)]);
}

#[test]
fn publishing_needs_a_definition_and_listen_times_out() {
    let central = common::private_central();
    let mut m = Module::connect("lonely", &central.addr().to_string()).unwrap();
    assert!(matches!(m.publish("NOPE", &Value::Int(1)), Err(IpcError::UndefinedMessage(n)) if n == "NOPE"));
    assert!(matches!(m.publish_raw("NOPE", &[]), Err(IpcError::UnknownToCentral(n)) if n == "NOPE"));
    m.define_msg("X", "int").unwrap();
    assert!(matches!(m.define_msg("X", "double"), Err(IpcError::Redefined { .. })));
    assert!(matches!(m.publish("X", &Value::Double(1.0)), Err(IpcError::Marshal(_))));
    assert_eq!(m.listen(Duration::ZERO).unwrap(), Listen::Timeout);
    m.disconnect().unwrap();
}

#[test]
fn inproc_setting_runs_central_inside_the_process() {
    let mut a = Module::connect("inproc-a", INPROC).unwrap();
    let mut b = Module::connect("inproc-b", INPROC).unwrap();
    a.define_format("POS", "{double, double}").unwrap();
    a.define_msg("INPROC_POS", "{int, POS}").unwrap();
    b.define_format("POS", "{double, double}").unwrap();
    b.define_msg("INPROC_POS", "{int, POS}").unwrap();
    b.subscribe_queued("INPROC_POS").unwrap();
    let v = Value::Struct(vec![Value::Int(1), Value::Struct(vec![Value::Double(2.0), Value::Double(-3.0)])]);
    a.publish("INPROC_POS", &v).unwrap();
    assert_eq!(b.listen(Duration::from_secs(5)).unwrap(), Listen::Handled(1));
    assert_eq!(b.take_message().unwrap().value().unwrap(), v);
}

#[test]
fn big_endian_sender_is_made_right_by_the_receiver() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let mut sub = Module::connect("le-sub", &addr).unwrap();
    sub.define_msg("BE", "{int, double}").unwrap();
    sub.subscribe_queued("BE").unwrap();
    // Learn BE's id the way any client would, then publish a big-endian body by hand.
    let mut probe = Module::connect("probe", &addr).unwrap();
    probe.define_msg("BE", "{int, double}").unwrap();
    probe
        .publish_raw("BE", &{
            let mut b = 5i32.to_le_bytes().to_vec();
            b.extend_from_slice(&1.5f64.to_le_bytes());
            b
        })
        .unwrap();
    assert_eq!(sub.listen(Duration::from_secs(5)).unwrap(), Listen::Handled(1));
    let first = sub.take_message().unwrap();
    assert_eq!(first.value().unwrap(), Value::Struct(vec![Value::Int(5), Value::Double(1.5)]));

    let mut raw = common::RawClient::connect(&addr);
    let id = {
        // msgInfo query {string "BE", string ""} in big-endian.
        let mut q = Vec::new();
        q.extend_from_slice(&2i32.to_be_bytes());
        q.extend_from_slice(b"BE");
        q.extend_from_slice(&0i32.to_be_bytes());
        q.push(b'Z');
        raw.send(182, 0x1100_0003, &q);
        let mut buf = vec![0u8; 28 + 1 + 4];
        std::io::Read::read_exact(&mut raw.stream, &mut buf).unwrap();
        let id = i32::from_le_bytes(buf[29..33].try_into().unwrap());
        let total = i32::from_be_bytes(buf[4..8].try_into().unwrap()) as usize;
        let mut rest = vec![0u8; total - 5];
        std::io::Read::read_exact(&mut raw.stream, &mut rest).unwrap();
        id
    };
    let mut body = Vec::new();
    body.extend_from_slice(&12i32.to_be_bytes());
    body.extend_from_slice(&12i32.to_be_bytes());
    body.extend_from_slice(&(-9i32).to_be_bytes());
    body.extend_from_slice(&2.25f64.to_be_bytes());
    raw.send(id, 0x1100_000f, &body);
    assert_eq!(sub.listen(Duration::from_secs(5)).unwrap(), Listen::Handled(1));
    let m = sub.take_message().unwrap();
    assert_eq!(m.byte_order, ByteOrder::Big);
    assert_eq!(m.value().unwrap(), Value::Struct(vec![Value::Int(-9), Value::Double(2.25)]));
}

#[test]
fn large_messages_survive_partial_writes_in_order() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let mut sub = Module::connect("big-sub", &addr).unwrap();
    sub.define_msg("BIG", "{int, string}").unwrap();
    sub.subscribe_queued("BIG").unwrap();
    let mut publ = Module::connect("big-pub", &addr).unwrap();
    publ.define_msg("BIG", "{int, string}").unwrap();
    let big = |i: i64| Value::Struct(vec![Value::Int(i), Value::String("x".repeat(600_000 + i as usize))]);
    let sender = std::thread::spawn(move || {
        for i in 0..5 {
            publ.publish("BIG", &big(i)).unwrap();
        }
        publ
    });
    let mut got = Vec::new();
    while got.len() < 5 {
        assert_ne!(sub.listen(Duration::from_secs(10)).unwrap(), Listen::Timeout);
        while let Some(m) = sub.take_message() {
            got.push(m.value().unwrap());
        }
    }
    drop(sender.join().unwrap());
    assert_eq!(got, (0..5).map(big).collect::<Vec<_>>());
}

#[test]
fn tick_style_polling_then_publishing_large_messages_works() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let mut a = Module::connect("tick-a", &addr).unwrap();
    a.define_msg("TICK", "{int, string}").unwrap();
    a.subscribe_queued("TICK").unwrap();
    let mut b = Module::connect("tick-b", &addr).unwrap();
    b.define_msg("TICK", "{int, string}").unwrap();
    let big = |i: i64| Value::Struct(vec![Value::Int(i), Value::String("y".repeat(8_000_000))]);
    // listen(ZERO) leaves the socket non-blocking; publishing a message larger than the
    // socket buffer afterwards must still go out whole.
    assert_eq!(b.listen(Duration::ZERO).unwrap(), Listen::Timeout);
    let reader = std::thread::spawn(move || {
        let mut n = 0;
        while n < 2 {
            if let Listen::Handled(k) = a.listen(Duration::from_secs(10)).unwrap() {
                n += k;
            }
        }
        (a.take_message().unwrap().value().unwrap(), a.take_message().unwrap().value().unwrap())
    });
    b.publish("TICK", &big(1)).unwrap();
    assert_eq!(b.listen(Duration::ZERO).unwrap(), Listen::Timeout);
    b.publish("TICK", &big(2)).unwrap();
    assert_eq!(reader.join().unwrap(), (big(1), big(2)));
}
