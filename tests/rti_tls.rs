//! TLS from the command line: `cb3a rti --tls-cert --tls-key` serves `tls://`, and
//! `cb3a federate` joins with the CA from `--tls-ca` or `CB3A_RTI_TLS_CA`, and without one
//! fails saying it needs a trust root.
#![allow(clippy::unwrap_used)]

use std::process::{Command, Stdio};
use std::time::Duration;

mod common;
#[path = "../rti/tests/util/pki.rs"]
mod pki;

use common::{BIN, Guard, MISSION, finish, wait_joined};

fn cb3a(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args).env_remove(cb3a_rti::SECRET_ENV).env_remove(cb3a_rti::TLS_CA_ENV);
    c
}

fn federate(addr: &str, name: &str) -> Command {
    cb3a(&["federate", name, "--scenario", MISSION, "--rti", addr])
}

#[test]
fn cb3a_rti_serves_tls_and_a_federate_joins_with_the_ca_it_is_given() {
    let pki = pki::Pki::new("cli");
    let path = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let (cert, key, ca) = (path(&pki.cert), path(&pki.key), path(&pki.ca));
    let (_rti, addr) = common::start_rti(&["--tls-cert", &cert, "--tls-key", &key, "--fedpro", "off"]);
    assert!(addr.starts_with("tls://"), "{addr}");
    let out = finish(federate(&addr, "gps"), Duration::from_secs(30));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("needs a trust root"), "{err}");
    let _by_flag =
        Guard(federate(&addr, "gps").args(["--tls-ca", &ca]).stdout(Stdio::null()).spawn().unwrap());
    let _by_env = Guard(
        federate(&addr, "detector").env(cb3a_rti::TLS_CA_ENV, &ca).stdout(Stdio::null()).spawn().unwrap(),
    );
    cb3a_rti::set_client_tls_ca(&pki.ca).unwrap();
    wait_joined(&addr, 2);
}

#[test]
fn cb3a_rti_refuses_a_key_without_a_certificate_and_a_bad_certificate_file() {
    let out = finish(cb3a(&["rti", "--tls-key", "k.pem"]), Duration::from_secs(30));
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--tls-cert"));
    let out = finish(
        cb3a(&[
            "rti",
            "--listen",
            "127.0.0.1:0",
            "--tls-cert",
            "/nonexistent.pem",
            "--tls-key",
            "/nonexistent.pem",
        ]),
        Duration::from_secs(30),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("certificate") && err.contains("/nonexistent.pem"),
        "{err}"
    );
}
