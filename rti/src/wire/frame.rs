//! Frames: a protobuf varint byte length, then that many bytes of one message.

use prost::Message;
use prost::bytes::{Buf, BytesMut};

/// Version sent in `Hello` and `Welcome`; a server refuses any other.
pub const PROTOCOL_VERSION: u32 = 1;
/// Largest frame accepted by default (16 MiB).
pub const DEFAULT_MAX_FRAME: usize = 16 * 1024 * 1024;

/// Why a byte stream is not a valid frame sequence.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    /// The length prefix is not a valid varint (more than 10 bytes, or over 64 bits).
    #[error("malformed frame length prefix")]
    BadLength,
    /// The announced length exceeds the configured maximum.
    #[error("frame of {len} bytes exceeds the maximum of {max}")]
    TooLarge { len: u64, max: usize },
    /// The frame bytes are not a valid protobuf message of the expected type.
    #[error("undecodable frame: {0}")]
    Decode(String),
}

/// Appends `msg` as one frame to `buf`.
pub fn encode_frame<M: Message>(msg: &M, buf: &mut Vec<u8>) {
    let len = msg.encoded_len();
    buf.reserve(len + 10);
    // Cannot fail: `buf` grows as needed.
    let _ = msg.encode_length_delimited(buf);
}

/// Accumulates stream bytes and cuts them into messages. Frames are decoded from shared
/// `Bytes`, so attribute values in a decoded message point into the read buffer instead
/// of being copied.
#[derive(Debug)]
pub struct FrameReader {
    buf: BytesMut,
    max: usize,
}

/// Room reserved when the buffer must grow: frames announced as large still get memory
/// only as their bytes arrive.
const GROW_BY: usize = 64 * 1024;

impl FrameReader {
    /// A reader refusing frames over `max` bytes. It holds no buffer until bytes arrive.
    pub fn new(max: usize) -> Self {
        FrameReader { buf: BytesMut::new(), max }
    }

    /// Appends bytes read from the stream.
    pub fn push(&mut self, bytes: &[u8]) {
        if self.buf.capacity() - self.buf.len() < bytes.len() {
            self.buf.reserve(bytes.len().max(GROW_BY));
        }
        self.buf.extend_from_slice(bytes);
    }

    /// Bytes received and not yet returned as messages (a partial frame, after `next`
    /// returned `None`).
    pub fn buffered(&self) -> usize {
        self.buf.len()
    }

    /// Gives the buffer back when nothing is pending, so that a burst or one large frame
    /// does not stay allocated for the rest of the connection.
    pub fn release_if_empty(&mut self) {
        if self.buf.is_empty() && self.buf.capacity() > 0 {
            self.buf = BytesMut::new();
        }
    }

    /// The next complete message, if buffered.
    // Not an `Iterator`: the message type is chosen per call and decoding can fail.
    #[allow(clippy::should_implement_trait)]
    pub fn next<M: Message + Default>(&mut self) -> Result<Option<M>, FrameError> {
        let mut len: u64 = 0;
        let mut header = 0;
        loop {
            let Some(&b) = self.buf.get(header) else { return Ok(None) };
            if header == 9 && b > 1 {
                return Err(FrameError::BadLength);
            }
            len |= u64::from(b & 0x7f) << (7 * header);
            header += 1;
            if b & 0x80 == 0 {
                break;
            }
            if header >= 10 {
                return Err(FrameError::BadLength);
            }
        }
        if len > self.max as u64 {
            return Err(FrameError::TooLarge { len, max: self.max });
        }
        let len = len as usize;
        if self.buf.len() < header + len {
            return Ok(None);
        }
        self.buf.advance(header);
        let body = self.buf.split_to(len).freeze();
        M::decode(body).map(Some).map_err(|e| FrameError::Decode(e.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wire::pb;

    #[test]
    fn frames_split_anywhere_reassemble() {
        let mut bytes = Vec::new();
        for i in 0..5u32 {
            let hello = pb::Hello {
                protocol_version: i,
                client_name: "x".repeat(i as usize * 50),
                secret: String::new(),
            };
            encode_frame(&hello, &mut bytes);
        }
        for cut in [1, 2, 3, 7, 100] {
            let mut r = FrameReader::new(1024);
            let mut got = Vec::new();
            for chunk in bytes.chunks(cut) {
                r.push(chunk);
                while let Some(m) = r.next::<pb::Hello>().unwrap() {
                    got.push(m.protocol_version);
                }
            }
            assert_eq!(got, vec![0, 1, 2, 3, 4], "chunk size {cut}");
        }
    }

    #[test]
    fn oversized_and_bad_prefix_are_errors() {
        let mut r = FrameReader::new(16);
        r.push(&[0x80, 0x01]); // 128 bytes announced
        assert_eq!(r.next::<pb::Hello>(), Err(FrameError::TooLarge { len: 128, max: 16 }));
        let mut r = FrameReader::new(16);
        r.push(&[0xff; 11]);
        assert_eq!(r.next::<pb::Hello>(), Err(FrameError::BadLength));
        let mut r = FrameReader::new(16);
        r.push(&[3, 0xff, 0xff, 0xff]);
        assert!(matches!(r.next::<pb::Hello>(), Err(FrameError::Decode(_))));
    }
}

/// The worked example of docs/protocol.md, byte for byte.
#[cfg(test)]
mod documented_bytes {
    use super::*;
    use crate::wire::pb;
    use prost::bytes::Bytes;

    fn hex(b: &[u8]) -> String {
        b.iter().map(|x| format!("{x:02x}")).collect::<Vec<_>>().join(" ")
    }

    fn frame<M: Message>(m: &M) -> String {
        let mut v = Vec::new();
        encode_frame(m, &mut v);
        hex(&v)
    }

    #[test]
    fn protocol_md_examples() {
        use pb::client_frame::Body;
        let hello = pb::ClientFrame {
            id: 0,
            body: Some(Body::Hello(pb::Hello {
                protocol_version: 1,
                client_name: "py".into(),
                secret: String::new(),
            })),
        };
        let join = pb::ClientFrame {
            id: 1,
            body: Some(Body::JoinFederationExecution(pb::JoinFederationExecution {
                federate_name: "a".into(),
                federate_type: "t".into(),
                federation: "f".into(),
                additional_fom_modules: vec![],
            })),
        };
        let update = pb::ClientFrame {
            id: 0,
            body: Some(Body::UpdateAttributeValues(pb::UpdateAttributeValues {
                object: 1,
                values: vec![pb::HandleValue { handle: 2, value: Bytes::from_static(b"\x01\x02") }],
                tag: Bytes::new(),
                time: Some(1000),
            })),
        };
        let joined = pb::ServerFrame {
            body: Some(pb::server_frame::Body::Response(pb::Response {
                id: 1,
                result: Some(pb::response::Result::Federate(1)),
                pipelined_seq: 0,
            })),
        };
        let welcome = pb::ServerFrame {
            body: Some(pb::server_frame::Body::Welcome(pb::Welcome {
                protocol_version: 1,
                server_name: "r".into(),
            })),
        };
        let out = [frame(&hello), frame(&welcome), frame(&join), frame(&joined), frame(&update)];
        let want = [
            "08 12 06 08 01 12 02 70 79",
            "07 0a 05 08 01 12 01 72",
            "0d 08 01 6a 09 0a 01 61 12 01 74 1a 01 66",
            "06 1a 04 08 01 28 01",
            "10 82 02 0d 08 01 12 06 08 02 12 02 01 02 20 d0 0f",
        ];
        assert_eq!(out, want);
    }
}
