//! Where an ambassador connects: an in-process RTI or a TCP address.

use std::fmt;
use std::str::FromStr;

use crate::error::RtiError;
use crate::inproc::InProcessRti;

/// The one setting that moves a federate between the embedded RTI and a TCP server.
///
/// Text forms: `inproc` (the process-wide [`InProcessRti::global`]) and
/// `tcp://HOST:PORT` (also bare `HOST:PORT`).
#[derive(Debug, Clone)]
pub enum Endpoint {
    /// An RTI living in this process.
    InProcess(InProcessRti),
    /// An RTI server reached over TCP (`host:port`).
    Tcp(String),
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
        let addr = s.strip_prefix("tcp://").unwrap_or(s);
        let valid =
            addr.rsplit_once(':').is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok());
        if !valid {
            return Err(RtiError::InvalidLocalSettingsDesignator {
                designator: s.to_string(),
                reason: "expected `inproc` or `tcp://HOST:PORT`",
            });
        }
        Ok(Endpoint::Tcp(addr.to_string()))
    }
}

impl fmt::Display for Endpoint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Endpoint::InProcess(_) => f.write_str("inproc"),
            Endpoint::Tcp(a) => write!(f, "tcp://{a}"),
        }
    }
}
