//! Server side: TLS is terminated by a relay in front of the server's own connection
//! handling. Each accepted connection is decrypted into one end of a loopback socket pair
//! whose other end the server treats as the connection. The servers write replies
//! straight into their sockets from the core (no task hop on a round trip) and measure a
//! slow reader by its socket filling up; the relay keeps both unchanged, and keeps the
//! Federate Protocol server's change to one call at accept. The price is two more file
//! descriptors per TLS connection and one copy through loopback.

use std::fmt;
use std::io;
use std::net::Ipv4Addr;
use std::path::Path;
use std::sync::Arc;
use std::time::Duration;

use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};
use tokio_rustls::TlsAcceptor;
use tokio_rustls::server::TlsStream;

use super::{TlsError, certificates, private_key, provider};

/// A server's certificate and key, ready to accept TLS connections.
#[derive(Clone)]
pub struct ServerTls {
    acceptor: TlsAcceptor,
}

impl fmt::Debug for ServerTls {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("ServerTls { .. }")
    }
}

/// The first byte of a TLS client's first record (a handshake record).
const TLS_HANDSHAKE_RECORD: u8 = 0x16;
/// Bytes relayed per read.
const RELAY_CHUNK: usize = 64 * 1024;
/// How long the relay tries to say goodbye (close_notify) to a peer that does not read.
const GOODBYE: Duration = Duration::from_secs(1);

impl ServerTls {
    /// Loads the certificate chain (PEM, leaf first) and its private key (PEM).
    pub fn from_pem_files(cert: &Path, key: &Path) -> Result<ServerTls, TlsError> {
        ServerTls::new(certificates(cert, "certificate")?, private_key(key)?)
    }

    /// From DER: the chain (leaf first) and its private key.
    pub fn new(
        chain: Vec<rustls::pki_types::CertificateDer<'static>>,
        key: rustls::pki_types::PrivateKeyDer<'static>,
    ) -> Result<ServerTls, TlsError> {
        let config = rustls::ServerConfig::builder_with_provider(provider())
            .with_safe_default_protocol_versions()?
            .with_no_client_auth()
            .with_single_cert(chain, key)?;
        Ok(ServerTls { acceptor: TlsAcceptor::from(Arc::new(config)) })
    }

    /// Performs the TLS handshake on `outer` within `handshake` and returns the plaintext
    /// side of the connection, which behaves like a TCP connection from the client.
    /// A client that opens with anything but a TLS handshake (plain TCP at a TLS port) is
    /// sent `plain_reply` (the protocol's own refusal, so it gets a clear error) and closed.
    /// `stall`: a peer that takes no byte for this long while the server has some for it
    /// is given up, so a TLS client that stops reading cannot hold the relay.
    pub(crate) async fn terminate(
        &self,
        outer: TcpStream,
        handshake: Duration,
        stall: Duration,
        plain_reply: &[u8],
    ) -> Result<TcpStream, String> {
        let mut first = [0u8; 1];
        let peeked = tokio::time::timeout(handshake, outer.peek(&mut first))
            .await
            .map_err(|_| format!("no TLS handshake within the handshake timeout of {handshake:?}"))?
            .map_err(|e| e.to_string())?;
        if peeked == 0 {
            return Err("closed before the TLS handshake".into());
        }
        if first[0] != TLS_HANDSHAKE_RECORD {
            // Its first message is taken off the socket first: closing with unread bytes
            // would reset the connection and lose the reply.
            let mut sink = [0u8; 4096];
            let _ = outer.try_read(&mut sink);
            let _ = outer.try_write(plain_reply);
            return Err("not a TLS client (plain TCP at a TLS port)".into());
        }
        outer.set_nodelay(true).map_err(|e| format!("TCP_NODELAY: {e}"))?;
        let tls = tokio::time::timeout(handshake, self.acceptor.accept(outer))
            .await
            .map_err(|_| format!("TLS handshake not done within the handshake timeout of {handshake:?}"))?
            .map_err(|e| format!("TLS handshake: {e}"))?;
        let (inner, relay_end) = loopback_pair().await.map_err(|e| format!("TLS relay socket pair: {e}"))?;
        tokio::spawn(relay(tls, relay_end, stall));
        Ok(inner)
    }
}

/// Two connected loopback TCP sockets. The listener lives only for this pairing, and a
/// stranger that connects to it first is dropped (the accepted peer must be our socket).
async fn loopback_pair() -> io::Result<(TcpStream, TcpStream)> {
    let listener = TcpListener::bind((Ipv4Addr::LOCALHOST, 0)).await?;
    let ours = TcpStream::connect(listener.local_addr()?).await?;
    let want = ours.local_addr()?;
    for _ in 0..16 {
        let (theirs, from) = tokio::time::timeout(Duration::from_secs(5), listener.accept()).await??;
        if from == want {
            ours.set_nodelay(true)?;
            return Ok((theirs, ours));
        }
    }
    Err(io::Error::other("strangers kept connecting to the pairing socket"))
}

/// Moves bytes both ways until the server closes its end, which ends the connection
/// whatever the peer does: the server's limits (timeouts, send bound) decide how long a
/// connection lives, and the relay follows.
async fn relay(tls: TlsStream<TcpStream>, plain: TcpStream, stall: Duration) {
    let (mut tls_rd, mut tls_wr) = tokio::io::split(tls);
    let (mut plain_rd, mut plain_wr) = plain.into_split();
    let up = async {
        // Peer to server: a full server socket is back-pressure, waited out.
        let _ = tokio::io::copy(&mut tls_rd, &mut plain_wr).await;
        let _ = plain_wr.shutdown().await;
    };
    let down = async {
        let mut buf = vec![0u8; RELAY_CHUNK];
        loop {
            let n = match plain_rd.read(&mut buf).await {
                Ok(0) | Err(_) => break,
                Ok(n) => n,
            };
            let sent = tokio::time::timeout(stall, async {
                tls_wr.write_all(buf.get(..n).unwrap_or(&[])).await?;
                tls_wr.flush().await
            })
            .await;
            match sent {
                Ok(Ok(())) => {}
                Ok(Err(_)) => return,
                Err(_) => {
                    tracing::warn!(?stall, "TLS peer took no bytes; closing its relay");
                    return;
                }
            }
        }
        let _ = tokio::time::timeout(GOODBYE, tls_wr.shutdown()).await;
    };
    tokio::pin!(up, down);
    tokio::select! {
        () = &mut down => {}
        () = &mut up => down.await,
    }
}
