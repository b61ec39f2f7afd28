//! The model-driven codec: [`TypeCodec`] encodes and decodes a [`Value`] for any datatype
//! of a model, following a plan compiled once per datatype (`plan.rs`; the walks along it
//! are `encode.rs` and `decode.rs`).

use std::sync::Arc;

use super::decode::decode;
use super::encode::encode;
use super::plan::{Count, IntRep, Kind, Node, Planner};
use super::value::{EncodeError, EncodeErrorKind, PlanError, Value};
use super::{DecodeError, Decoder, Encoder, MAX_RECURSION_DEPTH};
use crate::ObjectModel;

/// A variable array may hold at most this many elements that encode to zero octets: their
/// count cannot be checked against the bytes left, and garbage must not make us loop 2^31 times.
pub const MAX_ZERO_SIZE_ELEMENTS: usize = 1 << 16;

/// The codec of one datatype of a model: compiled once, then used for every value.
///
/// ```
/// use cb3a_fom::codec::{TypeCodec, Value};
/// use cb3a_fom::{Dialect, ObjectModel};
///
/// // The MIM's basic representations are known even to a model that omits them.
/// let model = ObjectModel::empty(Dialect::Ieee1516_2010);
/// let codec = TypeCodec::new(&model, "HLAinteger32BE").unwrap();
/// assert_eq!(codec.encode(&Value::Int(2)).unwrap(), [0, 0, 0, 2]);
/// assert_eq!(codec.decode(&[0, 0, 0, 2]).unwrap(), Value::Int(2));
/// ```
#[derive(Debug, Clone)]
pub struct TypeCodec {
    root: Arc<Node>,
    profile: Profile,
    /// Keeps alive the datatypes the plan's recursive back references point to.
    recursive: Arc<[Arc<Node>]>,
}

/// Which wire rules a [`TypeCodec`] follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Profile {
    /// IEEE 1516.2 as OpenRTI and Pitch implement it (`fom-encoding.md` §2).
    #[default]
    Standard,
    /// Opt-in, for federations with Portico-built federates: what Portico (Java, 2026) was
    /// measured to send (§2.6): no alignment padding anywhere, an HLAinteger32BE count before
    /// fixed arrays too, and a byte-order mark (counted) before HLAunicodeString text.
    /// Checked only against the measured Portico vectors; not the reference.
    PorticoCompat,
}

/// Compiles codecs for many datatypes of one model, compiling each shared datatype once.
pub struct CodecBuilder<'m> {
    planner: Planner<'m>,
}

impl<'m> CodecBuilder<'m> {
    pub fn new(model: &'m ObjectModel) -> Self {
        CodecBuilder { planner: Planner::new(model) }
    }

    /// The codec of `datatype` (see [`TypeCodec::new`]).
    pub fn codec(&mut self, datatype: &str) -> Result<TypeCodec, PlanError> {
        let root = self.planner.node(datatype)?;
        Ok(TypeCodec { root, profile: Profile::Standard, recursive: self.planner.recursive_targets() })
    }
}

impl std::fmt::Debug for CodecBuilder<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("CodecBuilder")
    }
}

impl TypeCodec {
    /// Compiles the codec of `datatype`. The names `""` and `"NA"` (attributes without a
    /// datatype, as in HLA 1.3) give an opaque codec carrying the whole value as bytes.
    /// The MIM's basic representations (`HLAinteger32BE`, ...) resolve even when the model
    /// does not declare them.
    pub fn new(model: &ObjectModel, datatype: &str) -> Result<Self, PlanError> {
        CodecBuilder::new(model).codec(datatype)
    }

    /// The same codec following other wire rules.
    pub fn with_profile(mut self, profile: Profile) -> Self {
        self.profile = profile;
        self
    }

    pub fn profile(&self) -> Profile {
        self.profile
    }

    /// The datatype's name as the model spells it.
    pub fn datatype(&self) -> &str {
        &self.root.name
    }

    /// The datatype's octet boundary (IEEE 1516.2): the alignment of its first octet.
    pub fn octet_boundary(&self) -> usize {
        self.root.boundary
    }

    /// A lower bound on the octets any value of the datatype encodes to (padding, which
    /// depends on the position, is not counted).
    pub fn min_encoded_size(&self) -> usize {
        self.root.min_size
    }

    /// The simplest value of the datatype: zeros, `false`, empty strings and variable arrays
    /// at their minimum length, the first alternative a variant's discriminant names (or
    /// `HLAother`'s). Always encodable, except for a plain (not extendable) variant declaring
    /// no alternative, which has no valid value at all.
    pub fn default_value(&self) -> Value {
        default_value(&self.root)
    }

    /// Whether some part of the datatype has a custom encoding (or no datatype) and is
    /// therefore carried as raw [`Value::Bytes`] taking the rest of the value: such a part
    /// round-trips only as the last member, and needs a hand-written codec to be interpreted.
    pub fn has_opaque_parts(&self) -> bool {
        has_rest(&self.root)
    }

    /// The value as a standalone attribute or parameter value.
    pub fn encode(&self, value: &Value) -> Result<Vec<u8>, EncodeError> {
        let mut enc = Encoder::with_capacity(self.root.min_size.min(1 << 16));
        self.encode_into(value, &mut enc)?;
        Ok(enc.into_bytes())
    }

    /// Appends the value at the encoder's position (aligning it first). On error the
    /// encoder holds a partial value and should be cleared.
    pub fn encode_into(&self, value: &Value, enc: &mut Encoder) -> Result<(), EncodeError> {
        let root = self.enters_root();
        if root && !enc.enter() {
            let kind =
                EncodeErrorKind::TooDeep { datatype: self.root.name.to_string(), limit: MAX_RECURSION_DEPTH };
            return Err(EncodeError { path: self.root.name.to_string(), kind });
        }
        let r = encode(&self.root, value, enc, self.profile).map_err(|e| e.within(&self.root.name));
        if root {
            enc.leave();
        }
        r
    }

    /// A recursive datatype's own level counts, as every level below it does (and as in
    /// generated code, where each value of the record counts one).
    fn enters_root(&self) -> bool {
        self.recursive.iter().any(|n| Arc::ptr_eq(n, &self.root))
    }

    /// Decodes a standalone attribute or parameter value; trailing bytes are an error.
    pub fn decode(&self, bytes: &[u8]) -> Result<Value, DecodeError> {
        let mut dec = Decoder::new(bytes);
        let v = self.decode_from(&mut dec)?;
        dec.finish()?;
        Ok(v)
    }

    /// Reads one value at the decoder's position (aligning first).
    pub fn decode_from(&self, dec: &mut Decoder<'_>) -> Result<Value, DecodeError> {
        if !self.enters_root() {
            return decode(&self.root, dec, self.profile);
        }
        dec.enter()?;
        let v = decode(&self.root, dec, self.profile);
        dec.leave();
        v
    }
}

/// The octet boundary of a datatype of `model` (1, 2, 4 or 8 for standard types).
pub fn octet_boundary(model: &ObjectModel, datatype: &str) -> Result<usize, PlanError> {
    Ok(TypeCodec::new(model, datatype)?.octet_boundary())
}

fn has_rest(node: &Node) -> bool {
    match &node.kind {
        // The datatype it refers to encloses it, and is looked at there.
        Kind::Recursive(_) => false,
        Kind::Rest => true,
        Kind::Array { elem, .. } => has_rest(elem),
        Kind::Record(fields) => fields.iter().any(|(_, f)| has_rest(f)),
        Kind::Variant(plan) => plan.alts.iter().filter_map(|a| a.node.as_deref()).any(has_rest),
        _ => false,
    }
}

fn default_value(node: &Node) -> Value {
    let count = |c: Count| match c {
        Count::Fixed(n) => n,
        Count::Variable { min, .. } => min,
    };
    match &node.kind {
        Kind::Int(IntRep { signed: true, .. }) => Value::Int(0),
        Kind::Int(_) | Kind::OpaqueBasic(1) => Value::UInt(0),
        Kind::Float { .. } => Value::Float(0.0),
        Kind::OpaqueBasic(n) => Value::Bytes(vec![0; *n]),
        Kind::Enum(_) => Value::Enum(0),
        Kind::Bool(_) => Value::Bool(false),
        Kind::Ascii(c) | Kind::Unicode(c) => Value::String("\0".repeat(count(*c))),
        Kind::Octets(c) => Value::Bytes(vec![0; count(*c)]),
        // Element counts are capped like decoding caps them, so a huge fixed cardinality
        // cannot exhaust memory here either.
        // Zero elements are built without an element: a recursive datatype ends there.
        Kind::Array { count: c, .. } if count(*c) == 0 => Value::Array(Vec::new()),
        Kind::Array { count: c, elem } => {
            Value::Array(vec![default_value(elem); count(*c).min(MAX_ZERO_SIZE_ELEMENTS)])
        }
        Kind::Record(fields) => Value::Record(fields.iter().map(|(_, f)| default_value(f)).collect()),
        Kind::Variant(plan) => {
            let named = plan.table.first().copied();
            // HLAother alone: the smallest non-negative value no enumerator claims.
            let other = || {
                let free = (0..).find(|v| plan.table.binary_search_by_key(v, |&(d, _)| d).is_err());
                plan.other.zip(free).map(|(i, v)| (v, i))
            };
            match named.or_else(other) {
                Some((discriminant, i)) => {
                    let alternative = plan.alts.get(i).and_then(|a| a.node.as_deref()).map(default_value);
                    Value::Variant { discriminant, alternative: alternative.map(Box::new) }
                }
                // An extendable variant carries alternatives it does not know as raw octets.
                None if plan.extendable => Value::variant(0, Value::Bytes(Vec::new())),
                None => Value::Variant { discriminant: 0, alternative: None },
            }
        }
        Kind::Rest => Value::Bytes(Vec::new()),
        // Only reached through an array that is not empty, which planning refuses in a cycle.
        Kind::Recursive(target) => target
            .get()
            .and_then(std::sync::Weak::upgrade)
            .map_or(Value::Record(Vec::new()), |n| default_value(&n)),
    }
}
