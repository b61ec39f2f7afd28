//! CMU IPC framing: the 28-byte big-endian header, the classId bit fields and an
//! incremental decoder that turns a byte stream into frames without ever trusting a
//! length it has not bounded.
//!
//! ```text
//! off  field        (7 x int32, always big-endian on the wire)
//!  0   classTotal   bytes of class data after the header
//!  4   msgTotal     bytes of message data after the class data
//!  8   parentRef    -1 top level; echoes the dispatch in SuccessClass acks
//! 12   intent       message id (or handler id on delivery); -4 = query reply; -1 = none
//! 16   classId      bits 0-15 class | 16-23 alignment (0 packed) | 24-27 data endian | 28-31 class endian
//! 20   dispatchRef  central's dispatch id (echoed in acks)
//! 24   msgRef       per-connection sequence; replies carry the query's msgRef;
//!                   deliveries carry the dispatch id
//! ```

use crate::error::WireError;

pub const HEADER_LEN: usize = 28;
/// Largest class-data or message-data section we accept. Real messages in this project are
/// far below this; anything larger is treated as a corrupt or hostile length.
pub const DEFAULT_MAX_SECTION: usize = 16 * 1024 * 1024;

/// intent of a reply to a query.
pub const QUERY_REPLY_INTENT: i32 = -4;
pub const NO_REF: i32 = -1;

/// Frame classes observed on the wire (low 16 bits of classId).
pub mod class {
    pub const REPLY_TO_QUERY: u16 = 0;
    pub const QUERY: u16 = 3;
    pub const INFORM: u16 = 6;
    pub const REPLY: u16 = 11;
    pub const SUCCESS: u16 = 12;
    pub const BROADCAST: u16 = 15;
}

/// Byte order of a body. IPC sends bodies in the sender's native order and flags it in
/// the header; the receiver converts ("receiver makes right").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ByteOrder {
    Big,
    Little,
}

impl ByteOrder {
    fn flag(self) -> u32 {
        match self {
            ByteOrder::Big => 1,
            ByteOrder::Little => 2,
        }
    }
    fn from_flag(flag: u8, class_id: u32) -> Result<Self, WireError> {
        match flag {
            1 => Ok(ByteOrder::Big),
            2 => Ok(ByteOrder::Little),
            _ => Err(WireError::BadEndian { class_id, flag }),
        }
    }
}

/// The packed classId word.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ClassId {
    pub class: u16,
    pub data_order: ByteOrder,
    pub class_order: ByteOrder,
}

impl ClassId {
    /// What an x86 sender writes: little-endian data and class data, packed.
    pub fn little(class: u16) -> Self {
        ClassId { class, data_order: ByteOrder::Little, class_order: ByteOrder::Little }
    }
    pub fn to_word(self) -> u32 {
        (self.class_order.flag() << 28) | (self.data_order.flag() << 24) | u32::from(self.class)
    }
    pub fn from_word(word: u32) -> Result<Self, WireError> {
        let alignment = ((word >> 16) & 0xff) as u8;
        if alignment != 0 {
            return Err(WireError::NotPacked { class_id: word, alignment });
        }
        Ok(ClassId {
            class: (word & 0xffff) as u16,
            data_order: ByteOrder::from_flag(((word >> 24) & 0xf) as u8, word)?,
            class_order: ByteOrder::from_flag(((word >> 28) & 0xf) as u8, word)?,
        })
    }
}

/// The seven header fields, sizes excluded (they are derived from the sections).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Header {
    pub parent_ref: i32,
    pub intent: i32,
    pub class_id: ClassId,
    pub dispatch_ref: i32,
    pub msg_ref: i32,
}

/// One framed message.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub header: Header,
    pub class_data: Vec<u8>,
    pub msg_data: Vec<u8>,
}

impl Frame {
    pub fn encoded_len(&self) -> usize {
        HEADER_LEN + self.class_data.len() + self.msg_data.len()
    }

    /// Appends the wire form of this frame to `out`.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        encode_parts(&self.header, &self.class_data, &self.msg_data, out);
    }

    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.encoded_len());
        self.encode_into(&mut out);
        out
    }
}

/// A frame whose sections borrow the bytes it was decoded from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRef<'a> {
    pub header: Header,
    pub class_data: &'a [u8],
    pub msg_data: &'a [u8],
}

impl FrameRef<'_> {
    pub fn to_frame(&self) -> Frame {
        Frame { header: self.header, class_data: self.class_data.to_vec(), msg_data: self.msg_data.to_vec() }
    }
}

/// Encodes a frame from borrowed sections (avoids copying bodies that are routed as-is).
pub fn encode_parts(h: &Header, class_data: &[u8], msg_data: &[u8], out: &mut Vec<u8>) {
    out.reserve(HEADER_LEN + class_data.len() + msg_data.len());
    // Section lengths are bounded by DEFAULT_MAX_SECTION on receive and by our own
    // marshaller on send, so they always fit an i32.
    let words = [
        class_data.len() as i32,
        msg_data.len() as i32,
        h.parent_ref,
        h.intent,
        h.class_id.to_word() as i32,
        h.dispatch_ref,
        h.msg_ref,
    ];
    // The header is built on the stack and appended at once: every routed message and
    // every acknowledgement passes here, and seven 4-byte appends cost several times one.
    let mut header = [0u8; HEADER_LEN];
    for (slot, v) in header.chunks_exact_mut(4).zip(words) {
        slot.copy_from_slice(&v.to_be_bytes());
    }
    out.extend_from_slice(&header);
    out.extend_from_slice(class_data);
    out.extend_from_slice(msg_data);
}

fn be_i32(bytes: &[u8], at: usize) -> i32 {
    let mut b = [0u8; 4];
    if let Some(s) = bytes.get(at..at + 4) {
        b.copy_from_slice(s);
    }
    i32::from_be_bytes(b)
}

/// Incremental frame decoder: push bytes as they arrive, pop whole frames.
#[derive(Debug)]
pub struct FrameDecoder {
    buf: Vec<u8>,
    start: usize,
    max_section: usize,
}

impl Default for FrameDecoder {
    fn default() -> Self {
        Self::new(DEFAULT_MAX_SECTION)
    }
}

impl FrameDecoder {
    pub fn new(max_section: usize) -> Self {
        FrameDecoder { buf: Vec::new(), start: 0, max_section }
    }

    pub fn push(&mut self, bytes: &[u8]) {
        if self.start > 0 && self.start == self.buf.len() {
            self.buf.clear();
            self.start = 0;
        }
        self.buf.extend_from_slice(bytes);
    }

    /// Bytes received but not yet part of a complete frame.
    pub fn pending(&self) -> usize {
        self.buf.len() - self.start
    }

    /// The next complete frame, `Ok(None)` if more bytes are needed, or an error when the
    /// header is impossible (the stream cannot be resynchronised after that).
    pub fn next_frame(&mut self) -> Result<Option<Frame>, WireError> {
        Ok(self.next_frame_ref()?.map(|f| f.to_frame()))
    }

    /// [`FrameDecoder::next_frame`] without copying the sections: they borrow the
    /// decoder's buffer until the next call.
    pub fn next_frame_ref(&mut self) -> Result<Option<FrameRef<'_>>, WireError> {
        // Space of frames handed out earlier is reclaimed now that they are no longer borrowed.
        if self.start == self.buf.len() {
            self.buf.clear();
            self.start = 0;
        } else if self.start > 64 * 1024 {
            self.buf.drain(..self.start);
            self.start = 0;
        }
        let avail = &self.buf[self.start..];
        if avail.len() < HEADER_LEN {
            return Ok(None);
        }
        let class_total = self.section_len(avail, 0, "classTotal")?;
        let msg_total = self.section_len(avail, 4, "msgTotal")?;
        let total = HEADER_LEN + class_total + msg_total;
        if avail.len() < total {
            return Ok(None);
        }
        let header = Header {
            parent_ref: be_i32(avail, 8),
            intent: be_i32(avail, 12),
            class_id: ClassId::from_word(be_i32(avail, 16) as u32)?,
            dispatch_ref: be_i32(avail, 20),
            msg_ref: be_i32(avail, 24),
        };
        self.start += total;
        Ok(Some(FrameRef {
            header,
            class_data: &avail[HEADER_LEN..HEADER_LEN + class_total],
            msg_data: &avail[HEADER_LEN + class_total..total],
        }))
    }

    fn section_len(&self, avail: &[u8], at: usize, field: &'static str) -> Result<usize, WireError> {
        let v = be_i32(avail, at);
        if v < 0 || v as usize > self.max_section {
            return Err(WireError::AbsurdLength { field, value: i64::from(v), limit: self.max_section });
        }
        Ok(v as usize)
    }

    /// Call at end of stream: an error if a frame was cut short.
    pub fn finish(&self) -> Result<(), WireError> {
        let avail = &self.buf[self.start..];
        if avail.is_empty() {
            return Ok(());
        }
        let want = if avail.len() >= 8 {
            HEADER_LEN
                + be_i32(avail, 0).clamp(0, i32::MAX) as usize
                + be_i32(avail, 4).clamp(0, i32::MAX) as usize
        } else {
            HEADER_LEN
        };
        Err(WireError::Truncated { have: avail.len(), want })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// c1's first frame in the real capture: msgInfo query for "x_ipc_classInfoMsg".
    const CAPTURED_QUERY: &str = "000000000000001bffffffff000000b622000003ffffffff0000000112000000785f6970635f636c617373496e666f4d7367000000005a";

    pub(crate) fn unhex(s: &str) -> Vec<u8> {
        (0..s.len() / 2).map(|i| u8::from_str_radix(&s[2 * i..2 * i + 2], 16).unwrap()).collect()
    }

    #[test]
    fn decodes_captured_header_fields() {
        let bytes = unhex(CAPTURED_QUERY);
        let mut d = FrameDecoder::default();
        d.push(&bytes);
        let f = d.next_frame().unwrap().unwrap();
        assert_eq!(f.header.intent, 182);
        assert_eq!(f.header.class_id, ClassId::little(class::QUERY));
        assert_eq!(f.header.parent_ref, -1);
        assert_eq!(f.header.dispatch_ref, -1);
        assert_eq!(f.header.msg_ref, 1);
        assert_eq!(f.msg_data.len(), 27);
        assert_eq!(f.encode(), bytes, "re-encoding reproduces the captured bytes");
    }

    #[test]
    fn byte_at_a_time_yields_the_same_frame() {
        let bytes = unhex(CAPTURED_QUERY);
        let mut d = FrameDecoder::default();
        for (i, b) in bytes.iter().enumerate() {
            d.push(std::slice::from_ref(b));
            let got = d.next_frame().unwrap();
            assert_eq!(got.is_some(), i + 1 == bytes.len());
        }
    }

    #[test]
    fn absurd_and_negative_lengths_are_errors() {
        let mut bytes = unhex(CAPTURED_QUERY);
        bytes[4..8].copy_from_slice(&0x7fff_ffffi32.to_be_bytes());
        let mut d = FrameDecoder::default();
        d.push(&bytes);
        assert!(matches!(d.next_frame(), Err(WireError::AbsurdLength { field: "msgTotal", .. })));
        bytes[0..4].copy_from_slice(&(-5i32).to_be_bytes());
        let mut d = FrameDecoder::default();
        d.push(&bytes);
        assert!(matches!(d.next_frame(), Err(WireError::AbsurdLength { field: "classTotal", .. })));
    }

    #[test]
    fn truncated_stream_is_reported_at_finish() {
        let bytes = unhex(CAPTURED_QUERY);
        let mut d = FrameDecoder::default();
        d.push(&bytes[..40]);
        assert_eq!(d.next_frame().unwrap(), None);
        assert_eq!(d.finish(), Err(WireError::Truncated { have: 40, want: 55 }));
    }

    #[test]
    fn class_id_flags_round_trip_and_reject_unpacked() {
        let c = ClassId { class: 15, data_order: ByteOrder::Big, class_order: ByteOrder::Little };
        assert_eq!(c.to_word(), 0x2100_000f);
        assert_eq!(ClassId::from_word(c.to_word()).unwrap(), c);
        assert!(matches!(ClassId::from_word(0x2201_000f), Err(WireError::NotPacked { .. })));
        assert!(matches!(ClassId::from_word(0x2300_000f), Err(WireError::BadEndian { flag: 3, .. })));
    }
}
