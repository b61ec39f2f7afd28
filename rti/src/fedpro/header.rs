//! The Federate Protocol's 24-byte message header and the message framing it gives.
//!
//! Every message is `u32 packetSize` (header included), `i32 sequenceNumber`,
//! `u64 sessionId`, `i32 lastReceivedSequenceNumber`, `i32 messageType`, all big-endian,
//! then the payload.

use prost::bytes::{Bytes, BytesMut};

/// Bytes in a header.
pub const HEADER_LEN: usize = 24;
/// The "no sequence number" value (nothing received yet, or a resume request's own seq).
pub const NO_SEQ: i32 = i32::MIN;
/// Default largest accepted message (header included).
pub const DEFAULT_MAX_PACKET: usize = 16 * 1024 * 1024;

/// The message types of the session layer (IEEE 1516.1-2025 Federate Protocol).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MessageType {
    NewSession,
    NewSessionStatus,
    Heartbeat,
    HeartbeatResponse,
    TerminateSession,
    SessionTerminated,
    ResumeRequest,
    ResumeStatus,
    HlaCallRequest,
    HlaCallResponse,
    HlaCallbackRequest,
    HlaCallbackResponse,
}

impl MessageType {
    /// The number on the wire.
    pub fn code(self) -> i32 {
        use MessageType::*;
        match self {
            NewSession => 1,
            NewSessionStatus => 2,
            Heartbeat => 3,
            HeartbeatResponse => 4,
            TerminateSession => 5,
            SessionTerminated => 6,
            ResumeRequest => 10,
            ResumeStatus => 11,
            HlaCallRequest => 20,
            HlaCallResponse => 21,
            HlaCallbackRequest => 22,
            HlaCallbackResponse => 23,
        }
    }

    /// The type with wire number `code`, if any.
    pub fn from_code(code: i32) -> Option<MessageType> {
        use MessageType::*;
        Some(match code {
            1 => NewSession,
            2 => NewSessionStatus,
            3 => Heartbeat,
            4 => HeartbeatResponse,
            5 => TerminateSession,
            6 => SessionTerminated,
            10 => ResumeRequest,
            11 => ResumeStatus,
            20 => HlaCallRequest,
            21 => HlaCallResponse,
            22 => HlaCallbackRequest,
            23 => HlaCallbackResponse,
            _ => return None,
        })
    }
}

/// A decoded header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Header {
    /// Header plus payload, in bytes.
    pub packet_size: u32,
    pub seq: i32,
    pub session_id: u64,
    /// The sender's last received sequence number of the other side ([`NO_SEQ`] if none).
    pub last_received: i32,
    pub kind: MessageType,
}

/// Why bytes are not a valid message; the session that sent them is closed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FrameError {
    #[error("packetSize {size} is smaller than the 24-byte header")]
    TooSmall { size: u32 },
    #[error("packetSize {size} exceeds the limit of {max} bytes")]
    TooLarge { size: u32, max: usize },
    #[error("unknown message type {code}")]
    UnknownType { code: i32 },
    #[error("sequence number {seq} is negative (only {NO_SEQ} may stand for none)")]
    BadSequence { seq: i32 },
}

fn be_u32(b: &[u8], at: usize) -> u32 {
    let mut a = [0u8; 4];
    if let Some(s) = b.get(at..at + 4) {
        a.copy_from_slice(s);
    }
    u32::from_be_bytes(a)
}

fn be_u64(b: &[u8], at: usize) -> u64 {
    let mut a = [0u8; 8];
    if let Some(s) = b.get(at..at + 8) {
        a.copy_from_slice(s);
    }
    u64::from_be_bytes(a)
}

/// Reads a big-endian i32 at `at`, if the bytes are there.
pub fn read_i32(b: &[u8], at: usize) -> Option<i32> {
    b.get(at..at + 4).map(|s| be_u32(s, 0) as i32)
}

impl Header {
    /// Decodes and checks the first 24 bytes of `b` (which must hold them).
    pub fn decode(b: &[u8], max_packet: usize) -> Result<Header, FrameError> {
        let packet_size = be_u32(b, 0);
        let seq = be_u32(b, 4) as i32;
        let session_id = be_u64(b, 8);
        let last_received = be_u32(b, 16) as i32;
        let code = be_u32(b, 20) as i32;
        if (packet_size as usize) < HEADER_LEN {
            return Err(FrameError::TooSmall { size: packet_size });
        }
        if packet_size as usize > max_packet {
            return Err(FrameError::TooLarge { size: packet_size, max: max_packet });
        }
        let kind = MessageType::from_code(code).ok_or(FrameError::UnknownType { code })?;
        for s in [seq, last_received] {
            if s < 0 && s != NO_SEQ {
                return Err(FrameError::BadSequence { seq: s });
            }
        }
        Ok(Header { packet_size, seq, session_id, last_received, kind })
    }

    /// Appends the 24 header bytes to `out`.
    pub fn encode(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.packet_size.to_be_bytes());
        out.extend_from_slice(&self.seq.to_be_bytes());
        out.extend_from_slice(&self.session_id.to_be_bytes());
        out.extend_from_slice(&self.last_received.to_be_bytes());
        out.extend_from_slice(&self.kind.code().to_be_bytes());
    }
}

/// Appends one whole message (header with its packetSize, then `payload`) to `out`.
pub fn encode_message(
    out: &mut Vec<u8>,
    kind: MessageType,
    seq: i32,
    session_id: u64,
    last_received: i32,
    payload: &[u8],
) {
    encode_message_with(out, kind, seq, session_id, last_received, |o| o.extend_from_slice(payload));
}

/// Appends one whole message whose payload `write` appends to `out` (encoding straight
/// into the outgoing buffer); the packetSize is filled in from what it wrote.
pub fn encode_message_with(
    out: &mut Vec<u8>,
    kind: MessageType,
    seq: i32,
    session_id: u64,
    last_received: i32,
    write: impl FnOnce(&mut Vec<u8>),
) {
    let start = out.len();
    Header { packet_size: 0, seq, session_id, last_received, kind }.encode(out);
    write(out);
    let size = u32::try_from(out.len() - start).unwrap_or(u32::MAX);
    if let Some(field) = out.get_mut(start..start + 4) {
        field.copy_from_slice(&size.to_be_bytes());
    }
}

/// The sequence number after `s`: 0, 1, ..., `i32::MAX`, then 0 again.
pub fn next_seq(s: i32) -> i32 {
    if s == i32::MAX || s < 0 { 0 } else { s + 1 }
}

/// Whether sequence number `a` comes after `b` in the wrapping order ([`NO_SEQ`] comes
/// before everything). Numbers run modulo 2^31; `a` is after `b` when it is less than
/// half the cycle ahead.
pub fn seq_after(a: i32, b: i32) -> bool {
    if a == NO_SEQ {
        return false;
    }
    if b == NO_SEQ {
        return true;
    }
    let ahead = (i64::from(a) - i64::from(b)).rem_euclid(1 << 31);
    ahead != 0 && ahead < (1 << 30)
}

/// Splits a byte stream into messages; bounded by the largest accepted packet. Payloads
/// are views of the received bytes (no copy per message).
#[derive(Debug)]
pub struct MessageReader {
    buf: BytesMut,
    max_packet: usize,
}

impl MessageReader {
    pub fn new(max_packet: usize) -> Self {
        MessageReader { buf: BytesMut::new(), max_packet }
    }

    /// Adds received bytes.
    pub fn push(&mut self, bytes: &[u8]) {
        self.buf.extend_from_slice(bytes);
    }

    /// The next whole message, `None` until its last byte has arrived. A bad header is
    /// reported as soon as its 24 bytes are in, before any payload is buffered.
    pub fn next_message(&mut self) -> Result<Option<(Header, Bytes)>, FrameError> {
        if self.buf.len() < HEADER_LEN {
            return Ok(None);
        }
        let header = Header::decode(&self.buf, self.max_packet)?;
        let size = header.packet_size as usize;
        if self.buf.len() < size {
            return Ok(None);
        }
        let message = self.buf.split_to(size).freeze();
        Ok(Some((header, message.slice(HEADER_LEN..))))
    }

    /// Bytes received and not yet returned as a message.
    pub fn buffered(&self) -> usize {
        self.buf.len()
    }

    /// Gives the buffer's memory back when nothing is pending (after a burst).
    pub fn release_if_empty(&mut self) {
        if self.buf.is_empty() && self.buf.capacity() > 64 * 1024 {
            self.buf = BytesMut::new();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_round_trips_with_the_transcripts_bytes() {
        let mut out = Vec::new();
        encode_message(&mut out, MessageType::NewSession, 0, 0, NO_SEQ, &1i32.to_be_bytes());
        assert_eq!(
            out,
            [0, 0, 0, 28, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x80, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1]
        );
        let h = Header::decode(&out, DEFAULT_MAX_PACKET).unwrap();
        assert_eq!(h.kind, MessageType::NewSession);
        assert_eq!((h.packet_size, h.seq, h.session_id, h.last_received), (28, 0, 0, NO_SEQ));
    }

    #[test]
    fn every_type_code_maps_back() {
        for code in -5..40 {
            if let Some(t) = MessageType::from_code(code) {
                assert_eq!(t.code(), code);
            }
        }
        assert_eq!(MessageType::from_code(7), None);
    }

    #[test]
    fn bad_headers_are_named() {
        let mut out = Vec::new();
        Header {
            packet_size: 10,
            seq: 0,
            session_id: 1,
            last_received: NO_SEQ,
            kind: MessageType::Heartbeat,
        }
        .encode(&mut out);
        assert_eq!(Header::decode(&out, 100), Err(FrameError::TooSmall { size: 10 }));
        let mut big = out.clone();
        big[..4].copy_from_slice(&1000u32.to_be_bytes());
        assert_eq!(Header::decode(&big, 100), Err(FrameError::TooLarge { size: 1000, max: 100 }));
        let mut unknown = big.clone();
        unknown[..4].copy_from_slice(&24u32.to_be_bytes());
        unknown[20..].copy_from_slice(&99i32.to_be_bytes());
        assert_eq!(Header::decode(&unknown, 100), Err(FrameError::UnknownType { code: 99 }));
        let mut negative = unknown.clone();
        negative[20..].copy_from_slice(&3i32.to_be_bytes());
        negative[4..8].copy_from_slice(&(-4i32).to_be_bytes());
        assert_eq!(Header::decode(&negative, 100), Err(FrameError::BadSequence { seq: -4 }));
    }

    #[test]
    fn sequence_numbers_wrap_after_int32_max() {
        assert_eq!(next_seq(NO_SEQ), 0);
        assert_eq!(next_seq(5), 6);
        assert_eq!(next_seq(i32::MAX), 0);
        assert!(seq_after(0, i32::MAX));
        assert!(seq_after(3, i32::MAX - 2));
        assert!(!seq_after(i32::MAX, 0));
        assert!(seq_after(7, 6) && !seq_after(6, 7) && !seq_after(6, 6));
        assert!(seq_after(0, NO_SEQ) && !seq_after(NO_SEQ, 0));
    }

    #[test]
    fn reader_splits_a_stream_cut_anywhere() {
        let mut stream = Vec::new();
        for i in 0..5 {
            encode_message(
                &mut stream,
                MessageType::HlaCallRequest,
                i,
                9,
                NO_SEQ,
                &vec![i as u8; i as usize],
            );
        }
        for cut in 1..stream.len() {
            let mut r = MessageReader::new(DEFAULT_MAX_PACKET);
            let mut got = Vec::new();
            for chunk in stream.chunks(cut) {
                r.push(chunk);
                while let Some((h, p)) = r.next_message().unwrap() {
                    got.push((h.seq, p.len()));
                }
            }
            assert_eq!(got, (0..5).map(|i| (i, i as usize)).collect::<Vec<_>>(), "cut {cut}");
            assert_eq!(r.buffered(), 0);
        }
    }
}
