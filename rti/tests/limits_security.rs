//! A shared secret keeps strangers out: required to listen beyond loopback, checked in
//! `Hello`, wrong or missing refused with a reason.
#![allow(clippy::unwrap_used)]

mod util;

use cb3a_rti::wire::{PROTOCOL_VERSION, pb};
use cb3a_rti::*;
use util::raw::Raw;
use util::*;

const SECRET: &str = "correct horse battery staple";

fn guarded() -> ServerHandle {
    tcp_server_with(ServerConfig { secret: Some(SECRET.into()), ..ServerConfig::default() })
}

/// The server's answer to a `Hello` carrying `secret`.
fn answer(addr: &str, secret: &str) -> Result<(), String> {
    let mut r = Raw::open(addr);
    r.hello_with_secret(PROTOCOL_VERSION, secret);
    match r.next().and_then(|f| f.body) {
        Some(pb::server_frame::Body::Welcome(_)) => Ok(()),
        Some(pb::server_frame::Body::Refused(x)) => {
            assert!(r.until_closed().is_empty(), "frames after Refused");
            Err(x.reason)
        }
        other => panic!("no answer: {other:?}"),
    }
}

#[test]
fn missing_and_wrong_secrets_are_refused_with_a_reason() {
    let s = guarded();
    let addr = s.local_addr().to_string();
    let missing = answer(&addr, "").unwrap_err();
    assert!(missing.contains("requires a shared secret"), "{missing}");
    let wrong = answer(&addr, "correct horse battery stapler").unwrap_err();
    assert!(wrong.contains("wrong shared secret"), "{wrong}");
    answer(&addr, SECRET).unwrap();
}

#[test]
fn an_ambassador_presents_the_secret_set_for_the_process() {
    let s = guarded();
    let ep = s.endpoint();
    // Before the secret is set, the ambassador is refused with the server's reason.
    let e = RtiAmbassador::connect(&ep).unwrap_err();
    assert!(e.to_string().contains("requires a shared secret"), "{e}");
    assert!(set_client_secret(SECRET));
    create(&ep, "f", FederationOptions::default());
    let mut a = Fed::join(&ep, "f", "a");
    still_served(&mut a, "with-secret");
}

#[test]
fn listening_beyond_loopback_requires_a_secret() {
    let e = spawn_server_with("0.0.0.0:0", ServerConfig::default()).unwrap_err();
    assert!(e.to_string().contains("without a shared secret"), "{e}");
    let empty = ServerConfig { secret: Some(String::new()), ..ServerConfig::default() };
    assert!(spawn_server_with("0.0.0.0:0", empty).is_err());
    // Loopback needs none.
    spawn_server_with("127.0.0.1:0", ServerConfig::default()).unwrap();
}
