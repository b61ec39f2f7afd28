//! The shared secret from the command line: `cb3a rti` will not listen beyond loopback
//! without one, and `cb3a federate` presents the one given by `--secret` or
//! `CB3A_RTI_SECRET`.
#![allow(clippy::unwrap_used)]

use std::process::{Command, Stdio};
use std::time::Duration;

mod common;

use common::{BIN, Guard, MISSION, finish, wait_joined};

const SECRET: &str = "s3cret-for-tests";

fn cb3a(args: &[&str]) -> Command {
    let mut c = Command::new(BIN);
    c.args(args).env_remove(cb3a_rti::SECRET_ENV);
    c
}

fn start_rti(secret: &str) -> (Guard, String) {
    common::start_rti(&["--secret", secret])
}

#[test]
fn the_rti_refuses_to_listen_beyond_loopback_without_a_secret() {
    let out = finish(cb3a(&["rti", "--listen", "0.0.0.0:0"]), Duration::from_secs(30));
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("without a shared secret"), "{err}");
}

#[test]
fn a_federate_without_the_secret_is_refused_and_one_with_it_joins() {
    let (_rti, addr) = start_rti(SECRET);
    let federate = |secret: Option<(&str, bool)>| {
        let mut c = cb3a(&["federate", "gps", "--scenario", MISSION, "--rti", &addr]);
        match secret {
            Some((s, true)) => {
                c.args(["--secret", s]);
            }
            Some((s, false)) => {
                c.env(cb3a_rti::SECRET_ENV, s);
            }
            None => {}
        }
        c
    };
    for (secret, want) in [
        (None, "requires a shared secret"),
        (Some(("wrong", true)), "wrong shared secret"),
        (Some(("wrong", false)), "wrong shared secret"),
    ] {
        let out = finish(federate(secret), Duration::from_secs(30));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(want), "{secret:?}: {err}");
    }
    // With the secret (from the environment) the federate joins and waits for the others.
    let _gps =
        Guard(federate(Some((SECRET, false))).stdout(Stdio::null()).stderr(Stdio::null()).spawn().unwrap());
    cb3a_rti::set_client_secret(SECRET);
    wait_joined(&addr, 1);
}
