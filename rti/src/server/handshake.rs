//! The first exchange on a connection: `Hello`, answered by `Welcome` or `Refused`.

use tokio::io::AsyncWriteExt;
use tokio::net::tcp::{OwnedReadHalf, OwnedWriteHalf};

use super::ServerConfig;
use super::io::read_some;
use crate::secret::same_secret;
use crate::wire::{FrameReader, PROTOCOL_VERSION, encode_frame, pb};

/// Reads `Hello` within the handshake timeout and answers it. On refusal the reason has
/// been sent to the client (when it was still listening) and is returned for the log.
pub(super) async fn handshake(
    rd: &OwnedReadHalf,
    wr: &mut OwnedWriteHalf,
    reader: &mut FrameReader,
    config: &ServerConfig,
) -> Result<(), String> {
    let timeout = config.limits.handshake_timeout;
    let hello = tokio::time::timeout(timeout, async {
        loop {
            if let Some(f) = reader.next::<pb::ClientFrame>().map_err(|e| e.to_string())? {
                return Ok::<_, String>(f);
            }
            // A Hello is a few dozen bytes: a larger partial one is not a handshake.
            if reader.buffered() > HELLO_MAX {
                return Err(format!("more than {HELLO_MAX} bytes without a complete Hello"));
            }
            if read_some(rd, reader).await.map_err(|e| e.to_string())? == 0 {
                return Err("closed before Hello".to_string());
            }
        }
    })
    .await
    .map_err(|_| format!("no Hello within the handshake timeout of {timeout:?}"))??;
    let refusal = match hello.body {
        Some(pb::client_frame::Body::Hello(h)) if h.protocol_version == PROTOCOL_VERSION => {
            match config.secret.as_deref() {
                Some(want) if !same_secret(&h.secret, want) => Some(if h.secret.is_empty() {
                    "this RTI requires a shared secret in Hello (CB3A_RTI_SECRET)".to_string()
                } else {
                    "wrong shared secret".to_string()
                }),
                _ => None,
            }
        }
        Some(pb::client_frame::Body::Hello(h)) => Some(format!(
            "protocol version {} not supported (server speaks {PROTOCOL_VERSION})",
            h.protocol_version
        )),
        _ => Some("the first frame must be Hello".to_string()),
    };
    if let Some(reason) = refusal {
        let _ = wr.write_all(&refused_frame(&reason)).await;
        let _ = wr.shutdown().await;
        return Err(reason);
    }
    let mut buf = Vec::new();
    let welcome = pb::Welcome { protocol_version: PROTOCOL_VERSION, server_name: config.name.clone() };
    encode_frame(&pb::ServerFrame { body: Some(pb::server_frame::Body::Welcome(welcome)) }, &mut buf);
    wr.write_all(&buf).await.map_err(|e| e.to_string())
}

/// Largest `Hello` accepted, in bytes (names and secret included).
const HELLO_MAX: usize = 4096;

/// A `Refused` frame carrying `reason`.
pub(super) fn refused_frame(reason: &str) -> Vec<u8> {
    let mut buf = Vec::new();
    let refused = pb::Refused { reason: reason.to_string() };
    encode_frame(&pb::ServerFrame { body: Some(pb::server_frame::Body::Refused(refused)) }, &mut buf);
    buf
}
