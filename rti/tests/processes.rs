//! Federates as separate processes (the `cb3a-rti-testfed` binary) over TCP.
#![allow(clippy::unwrap_used)]

mod util;

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

use cb3a_rti::*;
use util::*;

fn spawn_fed(ep: &Endpoint, federation: &str, name: &str) -> (Child, ObjectInstanceHandle) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_cb3a-rti-testfed"))
        .args([&ep.to_string(), federation, name])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let out = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let mut line = String::new();
        let _ = BufReader::new(out).read_line(&mut line);
        let _ = tx.send(line);
    });
    let line = rx.recv_timeout(std::time::Duration::from_secs(30)).unwrap();
    let handle = line.trim().strip_prefix("READY ").unwrap_or_else(|| panic!("bad line {line:?}"));
    (child, ObjectInstanceHandle(handle.parse().unwrap()))
}

#[test]
fn ping_echo_across_processes_then_kill_one() {
    let s = tcp_server();
    let ep = s.endpoint();
    create(&ep, "proc", FederationOptions::default());
    let mut me = Fed::join(&ep, "proc", "driver");
    let h = handles(&mut me.rti);
    me.rti.subscribe_object_class_attributes(h.vehicle, &[h.position]).unwrap();
    me.rti.publish_interaction_class(h.ping).unwrap();
    let (mut quitter, q_obj) = spawn_fed(&ep, "proc", "quitter");
    let (mut victim, v_obj) = spawn_fed(&ep, "proc", "victim");
    for o in [q_obj, v_obj] {
        me.wait(|c| matches!(c, Callback::DiscoverObjectInstance { object, .. } if *object == o));
    }
    me.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"hello"))], b"", None).unwrap();
    me.rti.flush().unwrap();
    for o in [q_obj, v_obj] {
        let r = me.wait(|c| matches!(c, Callback::ReflectAttributeValues { object, .. } if *object == o));
        let Callback::ReflectAttributeValues { values, .. } = r else { unreachable!() };
        assert_eq!(values, vec![(h.position, bytes(b"hello"))]);
    }
    // Both children regulate at time 0: a constrained advance waits for them.
    me.rti.enable_time_constrained().unwrap();
    me.wait(|c| matches!(c, Callback::TimeConstrainedEnabled { .. }));
    me.rti.time_advance_request(t(1_000)).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(50));
    me.poll();
    assert!(me.grants().is_empty());
    // Kill one, ask the other to leave: time management stops waiting for both, and the
    // removals (receive order, so held for this constrained federate) come with the grant.
    victim.kill().unwrap();
    victim.wait().unwrap();
    me.rti.send_interaction(h.ping, vec![(h.seq, bytes(b"quit"))], b"", None).unwrap();
    me.rti.flush().unwrap();
    me.wait_grant(1_000);
    for o in [v_obj, q_obj] {
        assert!(
            me.got.iter().any(|c| matches!(c, Callback::RemoveObjectInstance { object, .. } if *object == o)),
            "no remove of {o:?}: {:?}",
            me.got
        );
    }
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    let status = loop {
        if let Some(s) = quitter.try_wait().unwrap() {
            break s;
        }
        assert!(std::time::Instant::now() < deadline, "quitter did not exit");
        std::thread::sleep(std::time::Duration::from_millis(10));
    };
    assert!(status.success());
}
