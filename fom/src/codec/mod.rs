//! HLA 1516.2 data encoding.
//!
//! [`Encoder`] and [`Decoder`] are the byte-level primitives (alignment, bounds checks);
//! [`HlaCodec`] is what generated types implement. (The model-driven dynamic codec lands
//! with issue 2.)

mod buffer;
pub mod support;

pub use buffer::{Decoder, Encoder, padding};

/// Bytes could not be decoded as the expected datatype.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    /// The value ended early.
    #[error("truncated at byte {at}: needed {needed} more bytes, {available} left")]
    Truncated { at: usize, needed: usize, available: usize },
    /// A variable-array count is negative or larger than the bytes left could hold.
    #[error("bad element count {count} at byte {at}")]
    BadCount { at: usize, count: i64 },
    /// Bytes were left over after the value.
    #[error("{count} unexpected trailing bytes at byte {at}")]
    TrailingBytes { at: usize, count: usize },
    /// A string's code units are not valid UTF-16 / ASCII.
    #[error("invalid string at byte {at}: {reason}")]
    BadString { at: usize, reason: String },
    /// A variant discriminant selects no alternative and there is no `HLAother`.
    #[error("discriminant {value} at byte {at} selects no alternative of {datatype}")]
    BadDiscriminant { at: usize, value: i64, datatype: String },
    /// Anything else, named.
    #[error("{0}")]
    Invalid(String),
}

/// A Rust type with a fixed HLA datatype: encodes to and decodes from its wire form.
/// Generated FOM types implement it; so do the runtime's built-in MIM types.
pub trait HlaCodec: Sized {
    /// The octet boundary of the datatype (1, 2, 4 or 8), per IEEE 1516.2.
    const OCTET_BOUNDARY: usize;

    /// Appends the value (aligning itself first).
    fn encode_into(&self, enc: &mut Encoder);

    /// Reads the value (aligning itself first).
    fn decode_from(dec: &mut Decoder<'_>) -> Result<Self, DecodeError>;

    /// The value as a standalone attribute/parameter value.
    fn to_hla_bytes(&self) -> Vec<u8> {
        let mut enc = Encoder::new();
        self.encode_into(&mut enc);
        enc.into_bytes()
    }

    /// Decodes a standalone attribute/parameter value; trailing bytes are an error.
    fn from_hla_bytes(bytes: &[u8]) -> Result<Self, DecodeError> {
        let mut dec = Decoder::new(bytes);
        let v = Self::decode_from(&mut dec)?;
        dec.finish()?;
        Ok(v)
    }
}
