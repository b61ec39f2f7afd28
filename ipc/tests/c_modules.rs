//! Real CMU IPC 3.9.1 C modules (tests/c/modules.c, built with `cc` against libipc.a)
//! through OUR central: the calls real modules make beyond plain publish/subscribe.
#![allow(clippy::unwrap_used)]

mod common;

use common::cmu::{c_modules, spawn_role};
use common::private_central;

macro_rules! setup {
    ($test:literal) => {{
        let Some(modules) = c_modules($test) else { return };
        let central = private_central();
        let addr = central.addr().to_string();
        (modules, central, addr)
    }};
}

#[test]
fn num_handlers_wait_loop_ends_when_a_module_subscribes() {
    let (modules, _central, addr) = setup!("num_handlers_wait_loop_ends_when_a_module_subscribes");
    // The waiter polls IPC_numHandlers until it sees a handler, then publishes.
    let waiter = spawn_role(&modules, &addr, &["wait-publish"]);
    std::thread::sleep(std::time::Duration::from_millis(300));
    let sink = spawn_role(&modules, &addr, &["sub-int"]);
    assert!(waiter.finish().contains("handlers 1\n"));
    assert!(sink.finish().contains("int 42\n"));
}

#[test]
fn query_response_is_routed_to_the_responder_and_back() {
    let (modules, _central, addr) = setup!("query_response_is_routed_to_the_responder_and_back");
    let mut responder = spawn_role(&modules, &addr, &["responder", "2"]);
    responder.wait_line("subscribed");
    // Two askers in turn; each gets its own answer (n * 2) and keeps its connection.
    assert!(spawn_role(&modules, &addr, &["asker", "5"]).finish().contains("reply 10 answer\n"));
    assert!(spawn_role(&modules, &addr, &["asker", "21"]).finish().contains("reply 42 answer\n"));
    let asked = responder.finish();
    assert!(asked.contains("asked 5 question\n") && asked.contains("asked 21 question\n"), "{asked}");
}

#[test]
fn a_query_sent_before_anyone_handles_it_waits_for_the_responder() {
    let (modules, _central, addr) = setup!("a_query_sent_before_anyone_handles_it_waits_for_the_responder");
    // The asker normally waits for a handler; this one asks at once ("asker-now").
    let asker = spawn_role(&modules, &addr, &["asker-now", "4"]);
    std::thread::sleep(std::time::Duration::from_millis(300));
    let responder = spawn_role(&modules, &addr, &["responder", "1"]);
    assert!(asker.finish().contains("reply 8 answer\n"));
    responder.finish();
}

#[test]
fn enums_travel_with_their_names_and_maximum() {
    let (modules, _central, addr) = setup!("enums_travel_with_their_names_and_maximum");
    let mut sink = spawn_role(&modules, &addr, &["enum-sub"]);
    sink.wait_line("subscribed");
    spawn_role(&modules, &addr, &["enum-pub"]).finish();
    assert!(sink.finish().contains("enum 7 2 5 2.5\n"));
}

#[test]
fn fixed_length_messages_arrive_as_raw_bytes() {
    let (modules, _central, addr) = setup!("fixed_length_messages_arrive_as_raw_bytes");
    let mut sink = spawn_role(&modules, &addr, &["fixed-sub"]);
    sink.wait_line("subscribed");
    spawn_role(&modules, &addr, &["fixed-pub"]).finish();
    assert!(sink.finish().contains("fixed 12 a0 a1 a2 a3 a4 a5 a6 a7 a8 a9 aa ab\n"));
}

#[test]
fn a_subscriber_with_capacity_gets_every_message_once() {
    let (modules, _central, addr) = setup!("a_subscriber_with_capacity_gets_every_message_once");
    let mut sink = spawn_role(&modules, &addr, &["capacity-sub", "8", "3000"]);
    sink.wait_line("subscribed");
    spawn_role(&modules, &addr, &["int-blast", "3000"]).finish();
    assert!(sink.finish().contains("count 3000\n"));
}
