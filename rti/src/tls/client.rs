//! Client side: a blocking TCP stream, optionally wrapped in TLS, with the socket
//! settings the clients switch between reads.

use std::io::{self, Read, Write};
use std::net::{Shutdown, TcpStream};
use std::time::Duration;

use rustls::pki_types::ServerName;
use rustls::{ClientConnection, StreamOwned};

use crate::error::RtiError;

/// How long the TLS handshake may take.
const HANDSHAKE: Duration = Duration::from_secs(10);

/// A client's connection: plain TCP or TLS over TCP.
#[derive(Debug)]
pub(crate) enum Transport {
    Plain(TcpStream),
    Tls(Box<StreamOwned<ClientConnection, TcpStream>>),
}

fn failed(reason: String) -> RtiError {
    RtiError::ConnectionFailed { reason }
}

impl Transport {
    /// Connects to `addr` (`HOST:PORT`), over TLS if `tls`, with the handshake done: an
    /// untrusted certificate or a server that does not speak TLS fails here, by name.
    pub(crate) fn open(addr: &str, tls: bool) -> Result<Transport, RtiError> {
        let stream = crate::client::open_stream(addr)?;
        if !tls {
            return Ok(Transport::Plain(stream));
        }
        let config = super::client_roots().map_err(failed)?;
        let host = addr.rsplit_once(':').map_or(addr, |(h, _)| h);
        let host = host.trim_start_matches('[').trim_end_matches(']');
        let name = ServerName::try_from(host.to_string())
            .map_err(|e| failed(format!("TLS: {host:?} is not a server name: {e}")))?;
        let mut conn =
            ClientConnection::new(config, name).map_err(|e| failed(format!("TLS setup for {addr}: {e}")))?;
        let mut sock = stream;
        sock.set_read_timeout(Some(HANDSHAKE)).map_err(|e| failed(format!("socket mode: {e}")))?;
        while conn.is_handshaking() {
            if let Err(e) = conn.complete_io(&mut sock) {
                return Err(failed(handshake_failure(addr, &e)));
            }
        }
        Ok(Transport::Tls(Box::new(StreamOwned::new(conn, sock))))
    }

    fn tcp(&self) -> &TcpStream {
        match self {
            Transport::Plain(s) => s,
            Transport::Tls(s) => &s.sock,
        }
    }

    pub(crate) fn set_nonblocking(&self, on: bool) -> io::Result<()> {
        self.tcp().set_nonblocking(on)
    }

    pub(crate) fn set_read_timeout(&self, wait: Option<Duration>) -> io::Result<()> {
        self.tcp().set_read_timeout(wait)
    }

    /// Closes the connection (a TLS one says goodbye first).
    pub(crate) fn shutdown(&mut self) {
        if let Transport::Tls(s) = self {
            s.conn.send_close_notify();
            let _ = s.conn.write_tls(&mut s.sock);
        }
        let _ = self.tcp().shutdown(Shutdown::Both);
    }
}

/// Why the TLS handshake with `addr` failed, with what usually causes it.
fn handshake_failure(addr: &str, e: &io::Error) -> String {
    let hint = match e.get_ref().and_then(|inner| inner.downcast_ref::<rustls::Error>()) {
        Some(rustls::Error::InvalidCertificate(_)) => {
            "; the trust root (--tls-ca or CB3A_RTI_TLS_CA) must hold the CA that signed the server's certificate, \
             and the certificate must name the host"
        }
        Some(rustls::Error::InvalidMessage(_)) => {
            "; the server does not speak TLS (is it a plain tcp:// or fedpro:// port?)"
        }
        _ if e.kind() == io::ErrorKind::UnexpectedEof => {
            "; the server closed the connection in the handshake: it probably does not speak TLS \
             (is it a plain tcp:// or fedpro:// port?)"
        }
        _ if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut) => {
            "; no answer within 10 s (does the server speak TLS?)"
        }
        _ => "",
    };
    format!("TLS handshake with {addr} failed: {e}{hint}")
}

impl Read for Transport {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        match self {
            Transport::Plain(s) => s.read(buf),
            Transport::Tls(s) => s.read(buf),
        }
    }
}

impl Write for Transport {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Transport::Plain(s) => s.write(buf),
            Transport::Tls(s) => {
                // Pushed out at once: a record left in rustls would wait for the next write.
                let n = s.write(buf)?;
                s.flush()?;
                Ok(n)
            }
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match self {
            Transport::Plain(s) => s.flush(),
            Transport::Tls(s) => s.flush(),
        }
    }
}
