//! TLS on the native and the Federate Protocol ports, with certificates made at test time:
//! a federation works across both, an untrusted certificate and a plain client at a TLS
//! port (or a TLS client at a plain port) get errors that say what is wrong, and the
//! server goes on serving.
#![allow(clippy::unwrap_used)]

mod util;

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

use cb3a_rti::fedpro::{FedproConfig, spawn_fedpro_server};
use cb3a_rti::*;
use util::pki::Pki;
use util::*;

/// The trust root is process-wide: tests that set it run one at a time.
static TRUST: Mutex<()> = Mutex::new(());

fn trust(ca: &PathBuf) -> MutexGuard<'static, ()> {
    let guard = TRUST.lock().unwrap_or_else(|e| e.into_inner());
    set_client_tls_ca(ca).unwrap();
    guard
}

/// One RTI served over TLS on a native and a Federate Protocol port.
struct Served {
    native: ServerHandle,
    fedpro: cb3a_rti::fedpro::FedproServer,
}

fn serve_tls(pki: &Pki) -> Served {
    let tls = ServerTls::from_pem_files(&pki.cert, &pki.key).unwrap();
    let rti = InProcessRti::new();
    let fedpro_config = FedproConfig { tls: Some(tls.clone()), ..FedproConfig::default() };
    let fedpro = spawn_fedpro_server("127.0.0.1:0", fedpro_config, rti.clone()).unwrap();
    let config = ServerConfig { tls: Some(tls), ..ServerConfig::default() };
    let native = spawn_server_for("127.0.0.1:0", config, rti.clone()).unwrap();
    let mut local = RtiAmbassador::connect(&Endpoint::in_process(&rti)).unwrap();
    local.create_federation_execution_with_model("tls", model(), FederationOptions::default()).unwrap();
    Served { native, fedpro }
}

impl Served {
    fn tls(&self) -> Endpoint {
        Endpoint::Tls(self.native.local_addr().to_string())
    }

    fn fedpros(&self) -> Endpoint {
        Endpoint::Fedpros(self.fedpro.local_addr().to_string())
    }
}

/// `n` interactions from a `tls://` federate reach a `fedpros://` one, all and in order,
/// and both advance time together.
fn federation_over(s: &Served, n: u32) {
    let mut a = Fed::join(&s.tls(), "tls", "native");
    let mut b = Fed::join(&s.fedpros(), "tls", "fedpro");
    let ha = handles(&mut a.rti);
    let hb = handles(&mut b.rti);
    a.rti.publish_interaction_class(ha.ping).unwrap();
    b.rti.subscribe_interaction_class(hb.ping).unwrap();
    for f in [&mut a, &mut b] {
        f.rti.enable_time_regulation(la(10)).unwrap();
        f.wait(|c| matches!(c, Callback::TimeRegulationEnabled { .. }));
        f.rti.enable_time_constrained().unwrap();
        f.wait(|c| matches!(c, Callback::TimeConstrainedEnabled { .. }));
    }
    for k in 0..n {
        a.rti.send_interaction(ha.ping, vec![(ha.seq, bytes(&k.to_be_bytes()))], b"", None).unwrap();
    }
    a.rti.time_advance_request(t(100)).unwrap();
    b.rti.time_advance_request(t(100)).unwrap();
    a.wait_grant(100);
    b.wait_grant(100);
    let seqs: Vec<u32> = b
        .take()
        .into_iter()
        .filter_map(|c| match c {
            Callback::ReceiveInteraction { parameters, .. } => {
                Some(u32::from_be_bytes(parameters[0].1.as_ref().try_into().unwrap()))
            }
            _ => None,
        })
        .collect();
    assert_eq!(seqs, (0..n).collect::<Vec<_>>(), "lost or reordered over TLS");
    a.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
    b.rti.resign_federation_execution(ResignAction::DeleteObjects).unwrap();
}

#[test]
fn a_federation_runs_over_tls_on_both_ports() {
    let pki = Pki::new("good");
    let _trusted = trust(&pki.ca);
    let s = serve_tls(&pki);
    federation_over(&s, 2_000);
}

#[test]
fn an_untrusted_certificate_is_refused_by_name_and_the_server_goes_on() {
    let good = Pki::new("good");
    let stranger = Pki::new("stranger");
    let s = serve_tls(&good);
    {
        let _wrong = trust(&stranger.ca);
        for ep in [s.tls(), s.fedpros()] {
            let e = RtiAmbassador::connect(&ep).unwrap_err().to_string();
            assert!(e.contains("invalid peer certificate"), "{ep}: {e}");
            assert!(e.contains("trust root"), "{ep}: {e}");
        }
    }
    let _trusted = trust(&good.ca);
    federation_over(&s, 10);
}

#[test]
fn plain_and_tls_clients_at_the_wrong_port_are_told_and_the_server_goes_on() {
    let pki = Pki::new("good");
    let s = serve_tls(&pki);
    // A plain native client at the TLS port is refused in its own protocol.
    let plain = Endpoint::Tcp(s.native.local_addr().to_string());
    let e = RtiAmbassador::connect(&plain).unwrap_err().to_string();
    assert!(e.contains("speaks TLS") && e.contains("tls://"), "{e}");
    // A plain Federate Protocol client at the TLS port is closed before its session opens.
    let plain = Endpoint::Fedpro(s.fedpro.local_addr().to_string());
    let e = RtiAmbassador::connect(&plain).unwrap_err().to_string();
    assert!(e.contains("closed") && e.contains("fedpros://"), "{e}");
    let _trusted = trust(&pki.ca);
    // A TLS client at a plain port learns that the server does not speak TLS.
    let plain_server = tcp_server();
    let e = RtiAmbassador::connect(&Endpoint::Tls(plain_server.local_addr().to_string())).unwrap_err();
    assert!(e.to_string().contains("not speak TLS"), "{e}");
    still_served(&mut Fed::join(&s.tls(), "tls", "after"), "after-wrong-clients");
    federation_over(&s, 10);
}

#[test]
fn bad_certificate_files_and_tls_endpoints_are_read_by_name() {
    let bad = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(bad.path(), "not a certificate").unwrap();
    let e = set_client_tls_ca(bad.path()).unwrap_err().to_string();
    assert!(e.contains("trust root") && e.contains("no CERTIFICATE"), "{e}");
    let e = ServerTls::from_pem_files(bad.path(), bad.path()).unwrap_err().to_string();
    assert!(e.contains("certificate"), "{e}");
    assert!("tls://localhost:1".parse::<Endpoint>().is_ok_and(|e| matches!(e, Endpoint::Tls(_))));
    assert!("fedpros://h:2".parse::<Endpoint>().is_ok_and(|e| matches!(e, Endpoint::Fedpros(_))));
}
