//! The same scenarios over real TCP on 127.0.0.1:0 (one server per test), plus the
//! protocol's handshake and fault handling.
#![allow(clippy::unwrap_used)]

mod scenarios;
mod util;

use cb3a_rti::*;

fn server() -> ServerHandle {
    util::tcp_server()
}

macro_rules! over_tcp {
    ($($name:ident),* $(,)?) => {$(
        #[test]
        fn $name() {
            let s = server();
            scenarios::$name(&s.endpoint());
        }
    )*};
}

over_tcp!(
    federation_management,
    handle_lookups,
    objects_and_interactions,
    object_names,
    sync_points,
    resign_actions,
    time_management,
    time_errors,
    tso_order,
    next_message_request,
    ro_held_until_grant,
);

#[test]
fn endpoint_text_selects_tcp() {
    let s = server();
    let text = format!("tcp://{}", s.local_addr());
    let mut a = RtiAmbassador::connect_str(&text).unwrap();
    assert!(a.list_federation_executions().unwrap().is_empty());
}

#[test]
fn nothing_listening_is_connection_failed() {
    let port = {
        let l = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
        l.local_addr().unwrap().port()
    };
    let e = RtiAmbassador::connect_str(&format!("tcp://127.0.0.1:{port}")).unwrap_err();
    assert_eq!(e.hla_name(), "ConnectionFailed");
}

#[test]
fn bad_fom_is_error_reading_fdd_with_the_parser_text() {
    let s = server();
    let mut a = RtiAmbassador::connect(&s.endpoint()).unwrap();
    let e = a
        .create_federation_execution("bad", &[FomModule::new("broken.xml", "<objectModel><objects>")])
        .unwrap_err();
    let RtiError::ErrorReadingFDD { module, message } = &e else { panic!("{e:?}") };
    assert_eq!(module, "broken.xml");
    assert!(!message.is_empty());
}
