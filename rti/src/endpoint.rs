//! Where an ambassador connects: an in-process RTI or a TCP address.

use std::fmt;
use std::str::FromStr;

use crate::error::RtiError;
use crate::inproc::InProcessRti;

/// The one setting that moves a federate between the embedded RTI and a TCP server.
///
/// Text forms: `inproc` (the process-wide [`InProcessRti::global`]),
/// `tcp://HOST:PORT` (also bare `HOST:PORT`) and `fedpro://HOST:PORT` (an HLA 4 Federate
/// Protocol server: cb3a's own, `cb3a rti` on port 15164, or another RTI's).
#[derive(Debug, Clone)]
pub enum Endpoint {
    /// An RTI living in this process.
    InProcess(InProcessRti),
    /// An RTI server reached over TCP (`host:port`).
    Tcp(String),
    /// A Federate Protocol server (`host:port`), see `docs/fedpro.md`.
    Fedpro(String),
}

impl Endpoint {
    /// A specific in-process RTI (tests use one per scenario).
    pub fn in_process(rti: &InProcessRti) -> Endpoint {
        Endpoint::InProcess(rti.clone())
    }
}

impl FromStr for Endpoint {
    type Err = RtiError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let s = s.trim();
        if s == "inproc" || s == "inproc://" {
            return Ok(Endpoint::InProcess(InProcessRti::global()));
        }
        let (fedpro, addr) = match s.strip_prefix("fedpro://") {
            Some(a) => (true, a),
            None => (false, s.strip_prefix("tcp://").unwrap_or(s)),
        };
        let valid =
            addr.rsplit_once(':').is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok());
        if !valid {
            return Err(RtiError::InvalidLocalSettingsDesignator {
                designator: s.to_string(),
                reason: "expected `inproc`, `tcp://HOST:PORT` or `fedpro://HOST:PORT`",
            });
        }
        if fedpro {
            return Ok(Endpoint::Fedpro(addr.to_string()));
        }
        Ok(Endpoint::Tcp(addr.to_string()))
    }
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Endpoint::InProcess(_) => f.write_str("inproc"),
            Endpoint::Tcp(a) => write!(f, "tcp://{a}"),
            Endpoint::Fedpro(a) => write!(f, "fedpro://{a}"),
        }
    }
}
