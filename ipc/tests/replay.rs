//! Replays the real CMU IPC 3.9.1 capture against both of our sides.
//!
//! 1. Our central (sans-IO core) is fed the captured client frames in capture order; every
//!    frame it sends must equal the captured central frame byte for byte.
//! 2. Our client runs the same two modules' scripts against a fake central that answers
//!    with the captured frames; every frame it sends must equal the captured one.
//!
//! Fields that legitimately differ per run, and how they are handled:
//! - ids of user messages (the real central gave BULK 114, ours gives ids from 200): in
//!   (1) the id inside msgInfo replies is the only byte range allowed to differ, and the
//!   client frames that use the id (publish intent) are rewritten to ours;
//! - in (2) the host name and handler-name suffix (a C pointer in the real client) are
//!   pinned through `ModuleOptions`; nothing else differs.
#![allow(clippy::unwrap_used)]

mod common;

use std::collections::HashMap;
use std::io::{Read, Write};
use std::net::TcpListener;
use std::time::Duration;

use cb3a_ipc::central::{CentralCore, Output};
use cb3a_ipc::client::{Listen, Module, ModuleOptions};
use cb3a_ipc::protocol::parse_bootstrap;
use cb3a_ipc::value::Value;
use cb3a_ipc::wire::{Frame, FrameDecoder};
use common::{Event, hex, load_capture};

fn frames_of(bytes: &[u8]) -> Vec<Frame> {
    let mut d = FrameDecoder::default();
    d.push(bytes);
    let mut v = Vec::new();
    while let Some(f) = d.next_frame().unwrap() {
        v.push(f);
    }
    assert_eq!(d.pending(), 0, "capture line holds whole frames");
    v
}

#[test]
fn our_central_answers_like_the_real_one() {
    let Some(events) = load_capture("our_central_answers_like_the_real_one") else { return };
    let mut core = CentralCore::default();
    let mut conns: HashMap<String, u64> = HashMap::new();
    let mut produced: HashMap<u64, FrameDecoder> = HashMap::new();
    // captured user-message id -> ours
    let mut id_map: HashMap<i32, i32> = HashMap::new();
    let mut outs = Vec::new();
    let mut compared = 0;
    for (i, ev) in events.iter().enumerate() {
        if ev.from_central && !conns.contains_key(&ev.client) {
            let (id, boot) = core.open();
            assert_eq!(hex(&boot), hex(&ev.bytes), "bootstrap to {}", ev.client);
            conns.insert(ev.client.clone(), id);
            produced.insert(id, FrameDecoder::default());
            continue;
        }
        let conn = conns[&ev.client];
        if ev.from_central {
            for want in frames_of(&ev.bytes) {
                let got = produced.get_mut(&conn).unwrap().next_frame().unwrap();
                let got = got.unwrap_or_else(|| {
                    panic!("event {i}: central sent nothing where the capture has {want:?}")
                });
                let mut got_bytes = got.encode();
                let want_bytes = want.encode();
                // msgInfo reply of a user message: the id (body bytes 1..5) is per run.
                if got_bytes.len() == want_bytes.len()
                    && got.msg_data.first() == Some(&b'Z')
                    && got_bytes != want_bytes
                {
                    let ours = i32::from_le_bytes(got.msg_data[1..5].try_into().unwrap());
                    let theirs = i32::from_le_bytes(want.msg_data[1..5].try_into().unwrap());
                    if ours >= cb3a_ipc::protocol::FIRST_USER_MSG_ID {
                        id_map.insert(theirs, ours);
                        got_bytes[29..33].copy_from_slice(&theirs.to_le_bytes());
                    }
                }
                assert_eq!(hex(&got_bytes), hex(&want_bytes), "event {i}: frame central->{}", ev.client);
                compared += 1;
            }
        } else {
            let mut bytes = Vec::new();
            for mut f in frames_of(&ev.bytes) {
                if let Some(ours) = id_map.get(&f.header.intent) {
                    f.header.intent = *ours;
                }
                f.encode_into(&mut bytes);
            }
            core.receive(conn, &bytes, &mut outs);
            for o in outs.drain(..) {
                match o {
                    Output::Send { conn, bytes } => produced.get_mut(&conn).unwrap().push(&bytes),
                    Output::Close { error, .. } => {
                        assert_eq!(error, None, "event {i}: central closed a client")
                    }
                }
            }
        }
    }
    for (c, d) in &mut produced {
        assert!(d.next_frame().unwrap().is_none(), "conn {c}: central sent frames the real one did not");
    }
    assert_eq!(id_map.len(), 1, "only BULK's id is looked up by id in the capture");
    println!("compared {compared} central frames byte for byte");
    assert!(compared > 60, "compared {compared} frames");
}

/// A fake central for one captured client: sends the captured central frames and checks
/// each frame our client sends against the capture, in order.
fn fake_central(events: Vec<Event>) -> (String, std::thread::JoinHandle<Vec<String>>) {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let t = std::thread::spawn(move || {
        let (mut s, _) = listener.accept().unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let mut dec = FrameDecoder::default();
        let mut buf = [0u8; 4096];
        let mut problems = Vec::new();
        for (i, ev) in events.iter().enumerate() {
            if ev.from_central {
                s.write_all(&ev.bytes).unwrap();
                continue;
            }
            for want in frames_of(&ev.bytes) {
                let got = loop {
                    if let Some(f) = dec.next_frame().unwrap() {
                        break f;
                    }
                    let n = s.read(&mut buf).unwrap();
                    assert!(n > 0, "client closed early at event {i}");
                    dec.push(&buf[..n]);
                };
                if got != want {
                    problems.push(format!(
                        "event {i}: got {} want {}",
                        hex(&got.encode()),
                        hex(&want.encode())
                    ));
                }
            }
        }
        problems
    });
    (addr, t)
}

fn options() -> ModuleOptions {
    ModuleOptions {
        host_name: Some("vm".into()),
        handler_tag: Some(94_525_453_912_448),
        ..ModuleOptions::default()
    }
}

fn define_all(m: &mut Module) {
    for name in ["PING", "PONG", "BULK"] {
        m.define_msg(name, "{int, double, string}").unwrap();
    }
}

#[test]
fn our_client_sends_what_the_real_one_sent() {
    let Some(events) = load_capture("our_client_sends_what_the_real_one_sent") else { return };
    let of = |c: &str| events.iter().filter(|e| e.client == c).cloned().collect::<Vec<_>>();
    assert_eq!(parse_bootstrap(&of("c1")[0].bytes).unwrap(), Some((182, 137)));

    // c1: the subscriber "sink".
    let (addr, server) = fake_central(of("c1"));
    let mut sink = Module::connect_with("sink", &addr, &options()).unwrap();
    define_all(&mut sink);
    let got = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let g = got.clone();
    sink.subscribe("BULK", move |m| g.lock().unwrap().push(m.value().unwrap())).unwrap();
    while got.lock().unwrap().len() < 3 {
        assert_ne!(sink.listen(Duration::from_secs(5)).unwrap(), Listen::Timeout);
    }
    sink.disconnect().unwrap();
    let problems = server.join().unwrap();
    assert!(problems.is_empty(), "c1 frames differ:\n{}", problems.join("\n"));
    let values = got.lock().unwrap().clone();
    for (i, v) in values.iter().enumerate() {
        let want = Value::Struct(vec![
            Value::Int(i as i64),
            Value::Double(i as f64),
            Value::String("hello-uav".into()),
        ]);
        assert_eq!(v, &want);
    }

    // c2: the publisher "blast".
    let (addr, server) = fake_central(of("c2"));
    let mut blast = Module::connect_with("blast", &addr, &options()).unwrap();
    define_all(&mut blast);
    for i in 0..3 {
        let v =
            Value::Struct(vec![Value::Int(i), Value::Double(i as f64), Value::String("hello-uav".into())]);
        blast.publish("BULK", &v).unwrap();
    }
    assert_eq!(blast.messages_with_subscribers(), ["V_watch_X_IPC_BROADCAST_MSG_VAR", "BULK"]);
    // Central then tells it that BULK lost its subscriber: handled inside listen, but not
    // a user message, so listen still reports a timeout.
    assert_eq!(blast.listen(Duration::from_millis(300)).unwrap(), Listen::Timeout);
    assert_eq!(blast.messages_with_subscribers(), ["V_watch_X_IPC_BROADCAST_MSG_VAR"]);
    blast.disconnect().unwrap();
    let problems = server.join().unwrap();
    assert!(problems.is_empty(), "c2 frames differ:\n{}", problems.join("\n"));
}
