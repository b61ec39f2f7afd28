//! Where an ambassador connects: an in-process RTI or a TCP address, plain or TLS.

use std::fmt;
use std::str::FromStr;

use crate::error::RtiError;
use crate::inproc::InProcessRti;

/// The one setting that moves a federate between the embedded RTI and a TCP server.
///
/// Text forms: `inproc` (the process-wide [`InProcessRti::global`]),
/// `tcp://HOST:PORT` (also bare `HOST:PORT`), `fedpro://HOST:PORT` (an HLA 4 Federate
/// Protocol server: cb3a's own, `cb3a rti` on port 15164, or another RTI's), and their TLS
/// forms `tls://HOST:PORT` and `fedpros://HOST:PORT` (trust root: [`crate::tls`]).
#[derive(Debug, Clone)]
pub enum Endpoint {
    /// An RTI living in this process.
    InProcess(InProcessRti),
    /// An RTI server reached over TCP (`host:port`).
    Tcp(String),
    /// A Federate Protocol server (`host:port`), see `docs/fedpro.md`.
    Fedpro(String),
    /// An RTI server reached over TLS (`host:port`; `cb3a rti --tls-cert`).
    Tls(String),
    /// A Federate Protocol server reached over TLS (`host:port`).
    Fedpros(String),
}

impl Endpoint {
    /// A specific in-process RTI (tests use one per scenario).
    pub fn in_process(rti: &InProcessRti) -> Endpoint {
        Endpoint::InProcess(rti.clone())
    }
}

/// Builds an endpoint of one scheme from its `HOST:PORT`.
type MakeEndpoint = fn(String) -> Endpoint;

impl FromStr for Endpoint {
    type Err = RtiError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        if s == "inproc" || s == "inproc://" {
            return Ok(Endpoint::InProcess(InProcessRti::global()));
        }
        const SCHEMES: [(&str, MakeEndpoint); 4] = [
            ("fedpros://", Endpoint::Fedpros),
            ("fedpro://", Endpoint::Fedpro),
            ("tls://", Endpoint::Tls),
            ("tcp://", Endpoint::Tcp),
        ];
        let (make, addr) = SCHEMES
            .iter()
            .find_map(|(prefix, make)| s.strip_prefix(prefix).map(|a| (*make, a)))
            .unwrap_or((Endpoint::Tcp, s));
        let valid =
            addr.rsplit_once(':').is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok());
        if !valid {
            return Err(RtiError::InvalidLocalSettingsDesignator {
                designator: s.to_string(),
                reason: "expected `inproc`, `tcp://HOST:PORT`, `tls://HOST:PORT`, `fedpro://HOST:PORT` or `fedpros://HOST:PORT`",
            });
        }
        Ok(make(addr.to_string()))
    }
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Endpoint::InProcess(_) => f.write_str("inproc"),
            Endpoint::Tcp(a) => write!(f, "tcp://{a}"),
            Endpoint::Fedpro(a) => write!(f, "fedpro://{a}"),
            Endpoint::Tls(a) => write!(f, "tls://{a}"),
            Endpoint::Fedpros(a) => write!(f, "fedpros://{a}"),
        }
    }
}
