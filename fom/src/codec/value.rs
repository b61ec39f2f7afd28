//! The dynamic value a [`TypeCodec`](super::TypeCodec) encodes and decodes, and the errors of
//! building a codec from a model and of encoding a value that does not fit its datatype.

/// A value of any FOM datatype, shaped like the datatype.
///
/// What each datatype kind decodes to (encoding accepts the same shapes, see each variant):
///
/// | datatype | value |
/// |---|---|
/// | signed / unsigned integer basic (1, 2, 4, 8 octets) | [`Value::Int`] / [`Value::UInt`] |
/// | float basic (4 or 8 octets) | [`Value::Float`] |
/// | opaque basic of 1 octet (`HLAoctet`) | [`Value::UInt`] |
/// | other opaque basics (`HLAoctetPairBE`, odd sizes) | [`Value::Bytes`] of exactly the size |
/// | simple | whatever its representation gives |
/// | enumerated | [`Value::Enum`] holding the raw value, known or not (enumerations are open) |
/// | `HLAboolean` | [`Value::Bool`] (non-zero reads as true) |
/// | variable array of an 8-bit char (`HLAASCIIstring`) or 16-bit big-endian char (`HLAunicodeString`) | [`Value::String`] |
/// | other one-dimensional arrays of an opaque octet (`HLAopaqueData`, fixed arrays of `HLAoctet` or `HLAASCIIchar`) | [`Value::Bytes`] |
/// | other arrays | [`Value::Array`]; a multi-dimensional array nests, outermost dimension first |
/// | fixed record | [`Value::Record`], fields in declaration order |
/// | variant record (plain or extendable) | [`Value::Variant`] |
/// | custom encodings (`RPRlengthlessArray`, ...) and datatype-less HLA 1.3 attributes | [`Value::Bytes`]: the raw rest of the value |
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A signed integer. Also accepted by unsigned datatypes when it fits.
    Int(i64),
    /// An unsigned integer. Also accepted by signed datatypes when it fits.
    UInt(u64),
    /// A float; 32-bit datatypes round it to `f32`.
    Float(f64),
    /// `HLAboolean`.
    Bool(bool),
    /// The raw value of an enumerated datatype, whether or not an enumerator names it.
    /// Unsigned 64-bit representations carry their bits reinterpreted as `i64`.
    Enum(i64),
    /// A character string.
    String(String),
    /// Raw octets.
    Bytes(Vec<u8>),
    /// The elements of an array.
    Array(Vec<Value>),
    /// The fields of a fixed record, in declaration order.
    Record(Vec<Value>),
    /// A variant record: the discriminant's raw value and the selected alternative's value
    /// (`None` for an alternative without datatype). For an extendable variant whose
    /// discriminant no alternative names, the alternative is the raw [`Value::Bytes`] that
    /// the length prefix delimits, so unknown alternatives survive a decode/encode pass.
    Variant { discriminant: i64, alternative: Option<Box<Value>> },
}

impl Value {
    /// Short name of the shape, for error messages.
    pub fn shape(&self) -> &'static str {
        match self {
            Value::Int(_) => "Int",
            Value::UInt(_) => "UInt",
            Value::Float(_) => "Float",
            Value::Bool(_) => "Bool",
            Value::Enum(_) => "Enum",
            Value::String(_) => "String",
            Value::Bytes(_) => "Bytes",
            Value::Array(_) => "Array",
            Value::Record(_) => "Record",
            Value::Variant { .. } => "Variant",
        }
    }

    /// Shorthand for a variant value carrying an alternative.
    pub fn variant(discriminant: i64, alternative: Value) -> Value {
        Value::Variant { discriminant, alternative: Some(Box::new(alternative)) }
    }
}

/// A codec could not be built for a datatype of a model.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    /// A datatype name resolves to nothing in the model (nor in the standard MIM basics).
    #[error("datatype `{name}` (used by `{used_by}`) is not defined")]
    Unknown { name: String, used_by: String },
    /// A datatype contains itself by value (not through a variable array that may be
    /// empty), which no finite encoding can express.
    #[error("datatype `{name}` is recursive: {cycle}")]
    Recursive { name: String, cycle: String },
    /// The definition cannot be encoded as written (bad size, bad selector, ...).
    #[error("datatype `{name}`: {reason}")]
    Invalid { name: String, reason: String },
}

/// A value does not fit its datatype. `path` names where, from the root datatype:
/// `Spatial.<DRM_FPW>.WorldLocation.X`, `Waypoints[3]`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {kind}")]
pub struct EncodeError {
    pub path: String,
    pub kind: EncodeErrorKind,
}

/// Why a value does not fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EncodeErrorKind {
    /// The value has another shape than the datatype needs.
    #[error("datatype `{datatype}` needs {expected}, got {found}")]
    Shape { datatype: String, expected: &'static str, found: &'static str },
    /// A number does not fit the representation.
    #[error("{value} does not fit `{datatype}`")]
    OutOfRange { datatype: String, value: String },
    /// An array, record, string or opaque value has the wrong number of elements.
    #[error("datatype `{datatype}` needs {expected} elements, got {found}")]
    Length { datatype: String, expected: String, found: usize },
    /// The discriminant selects no alternative and the variant has no `HLAother`.
    #[error("discriminant {discriminant} selects no alternative of `{datatype}`")]
    NoAlternative { datatype: String, discriminant: i64 },
    /// The alternative's presence does not match its datatype (value for `NA`, or none).
    #[error("alternative `{alternative}` of `{datatype}` {reason}")]
    Alternative { datatype: String, alternative: String, reason: &'static str },
    /// The value nests a recursive datatype deeper than
    /// [`MAX_RECURSION_DEPTH`](super::MAX_RECURSION_DEPTH): a receiver would refuse it.
    #[error("value nests `{datatype}` more than {limit} levels deep")]
    TooDeep { datatype: String, limit: usize },
    /// A character cannot be carried by the string type.
    #[error("character {ch:?} cannot be encoded as `{datatype}`")]
    Char { datatype: String, ch: char },
}

impl EncodeError {
    pub(crate) fn new(kind: EncodeErrorKind) -> Self {
        EncodeError { path: String::new(), kind }
    }

    /// Prefixes one path segment while the error travels up to the root.
    pub(crate) fn within(mut self, segment: &str) -> Self {
        if self.path.is_empty() || self.path.starts_with('[') {
            self.path.insert_str(0, segment);
        } else {
            self.path.insert(0, '.');
            self.path.insert_str(0, segment);
        }
        self
    }
}
