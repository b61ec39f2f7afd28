//! HLA 1516.2 data encoding.
//!
//! [`Encoder`] and [`Decoder`] are the byte-level primitives (alignment, bounds checks);
//! [`HlaCodec`] is what generated types implement; [`TypeCodec`] encodes and decodes a
//! dynamic [`Value`] for any datatype of an [`ObjectModel`](crate::ObjectModel), driven by
//! the model alone.
//!
//! ```
//! use cb3a_fom::codec::{TypeCodec, Value};
//! use cb3a_fom::{DataType, Dialect, Field, FixedRecordData, ObjectModel, RecordEncoding};
//!
//! let mut model = ObjectModel::empty(Dialect::Ieee1516_2010);
//! let field = |name: &str, datatype: &str| Field {
//!     name: name.into(),
//!     datatype: datatype.into(),
//!     semantics: String::new(),
//! };
//! model.datatypes.push(DataType::FixedRecord(FixedRecordData {
//!     name: "Sample".into(),
//!     encoding: RecordEncoding::Fixed,
//!     fields: vec![field("a", "HLAoctet"), field("b", "HLAinteger32BE"), field("c", "HLAfloat64BE")],
//!     semantics: String::new(),
//!     location: Default::default(),
//! }));
//! model.reindex();
//! let codec = TypeCodec::new(&model, "Sample").unwrap();
//! let value = Value::Record(vec![Value::UInt(1), Value::Int(2), Value::Float(1.0)]);
//! let bytes = codec.encode(&value).unwrap();
//! // a, 3 octets of padding, b, then c on its 8-octet boundary; nothing after c.
//! assert_eq!(bytes, [1, 0, 0, 0, 0, 0, 0, 2, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0]);
//! assert_eq!(codec.decode(&bytes).unwrap(), value);
//! ```

mod buffer;
mod decode;
mod dynamic;
mod encode;
mod plan;
pub mod support;
mod value;

pub use buffer::{Decoder, Encoder, MAX_RECURSION_DEPTH, padding};
pub use dynamic::{CodecBuilder, MAX_ZERO_SIZE_ELEMENTS, Profile, TypeCodec, octet_boundary};
pub use value::{EncodeError, EncodeErrorKind, PlanError, Value};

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
    /// A recursive datatype nests deeper than [`MAX_RECURSION_DEPTH`].
    #[error("value nests a recursive datatype more than {limit} levels deep (at byte {at})")]
    TooDeep { at: usize, limit: usize },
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
