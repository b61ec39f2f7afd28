//! A misbehaving client loses its own connection (central logs why); everyone else keeps
//! being served. Real central's reaction to these frames is not in the capture; closing the
//! offender is the one choice that cannot leave a client waiting for a reply.
#![allow(clippy::unwrap_used)]

mod common;

use std::io::Write;
use std::time::Duration;

use cb3a_ipc::IpcError;
use cb3a_ipc::client::{Listen, Module};
use cb3a_ipc::value::Value;
use common::RawClient;

/// Two well-behaved modules on `addr`: a publisher and a queued subscriber of "OK".
fn good_pair(addr: &str) -> (Module, Module) {
    let mut sub = Module::connect("good-sub", addr).unwrap();
    sub.define_msg("OK", "{int, string}").unwrap();
    sub.subscribe_queued("OK").unwrap();
    let mut publ = Module::connect("good-pub", addr).unwrap();
    publ.define_msg("OK", "{int, string}").unwrap();
    (publ, sub)
}

fn still_served(publ: &mut Module, sub: &mut Module, n: i64) {
    let v = Value::Struct(vec![Value::Int(n), Value::String("still here".into())]);
    publ.publish("OK", &v).unwrap();
    assert_eq!(sub.listen(Duration::from_secs(5)).unwrap(), Listen::Handled(1));
    assert_eq!(sub.take_message().unwrap().value().unwrap(), v);
}

#[test]
fn unknown_message_id_closes_only_that_client() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let (mut publ, mut sub) = good_pair(&addr);
    let mut bad = RawClient::connect(&addr);
    bad.send(987_654, 0x2200_000f, &[0; 12]);
    assert!(bad.closed_by_central());
    still_served(&mut publ, &mut sub, 1);
}

#[test]
fn truncated_frame_closes_only_that_client() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let (mut publ, mut sub) = good_pair(&addr);
    let mut bad = RawClient::connect(&addr);
    // Header promises 100 body bytes; 10 arrive, then the sender stops writing.
    let mut frame = Vec::new();
    for v in [0i32, 100, -1, 182, 0x2200_0003, -1, 1] {
        frame.extend_from_slice(&v.to_be_bytes());
    }
    frame.extend_from_slice(&[0; 10]);
    bad.stream.write_all(&frame).unwrap();
    bad.stream.shutdown(std::net::Shutdown::Write).unwrap();
    assert!(bad.closed_by_central());
    still_served(&mut publ, &mut sub, 2);
}

#[test]
fn absurd_length_closes_only_that_client() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let (mut publ, mut sub) = good_pair(&addr);
    let mut bad = RawClient::connect(&addr);
    let mut frame = Vec::new();
    for v in [0i32, i32::MAX, -1, 182, 0x2200_0003, -1, 1] {
        frame.extend_from_slice(&v.to_be_bytes());
    }
    bad.stream.write_all(&frame).unwrap();
    assert!(bad.closed_by_central());
    still_served(&mut publ, &mut sub, 3);
}

#[test]
fn format_mismatch_closes_only_that_client_which_then_sees_disconnected() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let (mut publ, mut sub) = good_pair(&addr);
    let mut liar = Module::connect("liar", &addr).unwrap();
    liar.define_msg("OK", "{int, string}").unwrap();
    // Says {int, string} but sends a lone double.
    liar.publish_raw("OK", &2.5f64.to_le_bytes()).unwrap();
    let err = loop {
        match liar.listen(Duration::from_secs(5)) {
            Err(e) => break e,
            Ok(Listen::Timeout) => panic!("central kept the liar connected"),
            Ok(_) => {}
        }
    };
    assert!(matches!(err, IpcError::Disconnected), "{err}");
    assert!(sub.listen(Duration::from_millis(50)).unwrap() == Listen::Timeout, "bad message was not routed");
    still_served(&mut publ, &mut sub, 4);
}

/// The client side: a central that says nothing, or sends garbage, gives a typed error
/// instead of a hang or a panic.
#[test]
fn client_reports_silent_or_garbage_central() {
    use cb3a_ipc::client::ModuleOptions;
    use std::net::TcpListener;
    let opts = ModuleOptions { reply_timeout: Some(Duration::from_millis(200)), ..ModuleOptions::default() };

    let silent = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = silent.local_addr().unwrap().to_string();
    let keep = std::thread::spawn(move || {
        silent.accept().map(|(_s, _)| std::thread::sleep(Duration::from_millis(500))).is_ok()
    });
    let err = Module::connect_with("m", &addr, &opts).unwrap_err();
    assert!(matches!(err, IpcError::NoReply { what: "the bootstrap blob", .. }), "{err}");
    assert!(keep.join().unwrap());

    let garbage = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = garbage.local_addr().unwrap().to_string();
    let t = std::thread::spawn(move || {
        let (mut s, _) = garbage.accept().unwrap();
        s.write_all(&[0xff; 64]).unwrap();
        std::thread::sleep(Duration::from_millis(300));
    });
    let err = Module::connect_with("m", &addr, &opts).unwrap_err();
    assert!(matches!(err, IpcError::Wire(cb3a_ipc::WireError::BadBootstrap { .. })), "{err}");
    t.join().unwrap();
}

#[test]
fn unparsable_format_in_register_message_closes_only_that_client() {
    let central = common::private_central();
    let addr = central.addr().to_string();
    let (mut publ, mut sub) = good_pair(&addr);
    let mut bad = RawClient::connect(&addr);
    // x_ipc_registerMessageMsg {string name, int class, string transport, string user}
    let mut body = 4i32.to_le_bytes().to_vec();
    body.extend_from_slice(b"EVIL");
    body.extend_from_slice(&15i32.to_le_bytes());
    for s in ["{int, <byte:1>}", "[int:0]"] {
        body.extend_from_slice(&(s.len() as i32).to_le_bytes());
        body.extend_from_slice(s.as_bytes());
    }
    bad.send(168, 0x2200_0006, &body);
    assert!(bad.closed_by_central());
    still_served(&mut publ, &mut sub, 5);
}
