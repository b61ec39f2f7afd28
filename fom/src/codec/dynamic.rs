//! The model-driven codec: encodes and decodes a [`Value`] for any datatype of a model,
//! following a plan compiled once per datatype.
//!
//! Every node aligns itself to its own octet boundary before its first octet (as
//! [`HlaCodec`](super::HlaCodec) implementations do), so padding between members, after a
//! variable-array count and after a variant discriminant falls out of the members'
//! boundaries; nothing is written after the last member.

use std::sync::Arc;

use super::plan::{Count, IntRep, Kind, Node, Planner, VariantPlan};
use super::value::{EncodeError, EncodeErrorKind, PlanError, Value};
use super::{DecodeError, Decoder, Encoder};
use crate::ObjectModel;

/// A variable array may hold at most this many elements that encode to zero octets: their
/// count cannot be checked against the bytes left, and garbage must not make us loop 2^31 times.
pub const MAX_ZERO_SIZE_ELEMENTS: usize = 1 << 16;

const BOM: char = '\u{feff}';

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
        Ok(TypeCodec { root: self.planner.node(datatype)? })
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
        encode(&self.root, value, enc).map_err(|e| e.within(&self.root.name))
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
        decode(&self.root, dec)
    }
}

/// The octet boundary of a datatype of `model` (1, 2, 4 or 8 for standard types).
pub fn octet_boundary(model: &ObjectModel, datatype: &str) -> Result<usize, PlanError> {
    Ok(TypeCodec::new(model, datatype)?.octet_boundary())
}

fn has_rest(node: &Node) -> bool {
    match &node.kind {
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
    }
}

fn shape(node: &Node, expected: &'static str, found: &Value) -> EncodeError {
    EncodeError::new(EncodeErrorKind::Shape {
        datatype: node.name.to_string(),
        expected,
        found: found.shape(),
    })
}

fn length(node: &Node, count: Count, found: usize) -> EncodeError {
    let expected = match count {
        Count::Fixed(n) => n.to_string(),
        Count::Variable { min, max: usize::MAX } => format!("at least {min}"),
        Count::Variable { min, max } => format!("{min} to {max}"),
    };
    EncodeError::new(EncodeErrorKind::Length { datatype: node.name.to_string(), expected, found })
}

/// Checks an element count against the datatype and writes it if the array has one.
fn put_count(node: &Node, count: Count, n: usize, enc: &mut Encoder) -> Result<(), EncodeError> {
    match count {
        Count::Fixed(want) if want == n => Ok(()),
        Count::Variable { min, max } if (min..=max).contains(&n) => {
            let wire = i32::try_from(n).map_err(|_| length(node, count, n))?;
            enc.put_i32_be(wire);
            Ok(())
        }
        _ => Err(length(node, count, n)),
    }
}

/// The bits of `v` in the representation, if it fits.
fn int_bits(rep: IntRep, v: i128) -> Option<u64> {
    let bits = u32::from(rep.size) * 8;
    let (lo, hi) = if rep.signed {
        (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1)
    } else {
        (0, (1i128 << bits) - 1)
    };
    // Two's complement truncated to the size: the low `bits` bits.
    (lo..=hi).contains(&v).then_some(v as u64)
}

fn put_int(rep: IntRep, bits: u64, enc: &mut Encoder) {
    // `bits` was range-checked, so the narrowing casts keep every significant bit.
    match (rep.size, rep.big) {
        (1, _) => enc.put_u8(bits as u8),
        (2, true) => enc.put_u16_be(bits as u16),
        (2, false) => enc.put_u16_le(bits as u16),
        (4, true) => enc.put_u32_be(bits as u32),
        (4, false) => enc.put_u32_le(bits as u32),
        (_, true) => enc.put_u64_be(bits),
        (_, false) => enc.put_u64_le(bits),
    }
}

fn get_int(rep: IntRep, dec: &mut Decoder<'_>) -> Result<i128, DecodeError> {
    Ok(match (rep.size, rep.big, rep.signed) {
        (1, _, false) => i128::from(dec.get_u8()?),
        (1, _, true) => i128::from(dec.get_u8()? as i8),
        (2, true, false) => i128::from(dec.get_u16_be()?),
        (2, false, false) => i128::from(dec.get_u16_le()?),
        (2, true, true) => i128::from(dec.get_i16_be()?),
        (2, false, true) => i128::from(dec.get_i16_le()?),
        (4, true, false) => i128::from(dec.get_u32_be()?),
        (4, false, false) => i128::from(dec.get_u32_le()?),
        (4, true, true) => i128::from(dec.get_i32_be()?),
        (4, false, true) => i128::from(dec.get_i32_le()?),
        (_, true, false) => i128::from(dec.get_u64_be()?),
        (_, false, false) => i128::from(dec.get_u64_le()?),
        (_, true, true) => i128::from(dec.get_i64_be()?),
        (_, false, true) => i128::from(dec.get_i64_le()?),
    })
}

/// Enumerations and discriminants travel as `i64`; an unsigned 64-bit representation keeps
/// its bits (values above `i64::MAX` appear negative) so that no wire value is lost.
fn enum_bits(rep: IntRep, v: i64) -> Option<u64> {
    if rep.size == 8 && !rep.signed { Some(v as u64) } else { int_bits(rep, i128::from(v)) }
}

fn enum_value(rep: IntRep, raw: i128) -> i64 {
    if rep.size == 8 && !rep.signed { raw as u64 as i64 } else { raw as i64 }
}

fn put_enum(node: &Node, rep: IntRep, v: i64, enc: &mut Encoder) -> Result<(), EncodeError> {
    let bits = enum_bits(rep, v).ok_or_else(|| {
        EncodeError::new(EncodeErrorKind::OutOfRange {
            datatype: node.name.to_string(),
            value: v.to_string(),
        })
    })?;
    put_int(rep, bits, enc);
    Ok(())
}

fn encode(node: &Node, value: &Value, enc: &mut Encoder) -> Result<(), EncodeError> {
    if !matches!(node.kind, Kind::Rest) {
        enc.align(node.boundary);
    }
    match (&node.kind, value) {
        (Kind::Int(rep), Value::Int(_) | Value::UInt(_)) => {
            let v = match value {
                Value::Int(i) => i128::from(*i),
                Value::UInt(u) => i128::from(*u),
                _ => 0,
            };
            let bits = int_bits(*rep, v).ok_or_else(|| {
                EncodeError::new(EncodeErrorKind::OutOfRange {
                    datatype: node.name.to_string(),
                    value: v.to_string(),
                })
            })?;
            put_int(*rep, bits, enc);
        }
        (Kind::Int(_), v) => return Err(shape(node, "Int or UInt", v)),
        (Kind::Float { double, big }, Value::Float(f)) => match (double, big) {
            (true, true) => enc.put_f64_be(*f),
            (true, false) => enc.put_f64_le(*f),
            (false, true) => enc.put_f32_be(*f as f32),
            (false, false) => enc.put_f32_le(*f as f32),
        },
        (Kind::Float { .. }, v) => return Err(shape(node, "Float", v)),
        (Kind::OpaqueBasic(1), Value::UInt(u)) => {
            let bits =
                int_bits(IntRep { size: 1, big: true, signed: false }, i128::from(*u)).ok_or_else(|| {
                    EncodeError::new(EncodeErrorKind::OutOfRange {
                        datatype: node.name.to_string(),
                        value: u.to_string(),
                    })
                })?;
            enc.put_u8(bits as u8);
        }
        (Kind::OpaqueBasic(1), v) => return Err(shape(node, "UInt", v)),
        (Kind::OpaqueBasic(n), Value::Bytes(b)) if b.len() == *n => enc.put_bytes(b),
        (Kind::OpaqueBasic(n), Value::Bytes(b)) => return Err(length(node, Count::Fixed(*n), b.len())),
        (Kind::OpaqueBasic(_), v) => return Err(shape(node, "Bytes", v)),
        (Kind::Enum(rep), Value::Enum(v) | Value::Int(v)) => put_enum(node, *rep, *v, enc)?,
        (Kind::Enum(rep), Value::UInt(u)) => {
            let v = i64::try_from(*u).map_err(|_| {
                EncodeError::new(EncodeErrorKind::OutOfRange {
                    datatype: node.name.to_string(),
                    value: u.to_string(),
                })
            })?;
            put_enum(node, *rep, v, enc)?;
        }
        (Kind::Enum(_), v) => return Err(shape(node, "Enum", v)),
        (Kind::Bool(rep), Value::Bool(b)) => put_int(*rep, u64::from(*b), enc),
        (Kind::Bool(_), v) => return Err(shape(node, "Bool", v)),
        (Kind::Ascii(count), Value::String(s)) => {
            put_count(node, *count, s.chars().count(), enc)?;
            for ch in s.chars() {
                // Octets above 0x7F decode as Latin-1, so those characters go back the same way.
                let b = u8::try_from(u32::from(ch)).map_err(|_| {
                    EncodeError::new(EncodeErrorKind::Char { datatype: node.name.to_string(), ch })
                })?;
                enc.put_u8(b);
            }
        }
        (Kind::Unicode(count), Value::String(s)) => {
            // Receivers (this one included) drop a leading U+FEFF as Portico's byte-order mark,
            // so a string that really starts with U+FEFF is sent with one more in front.
            let escape = s.starts_with(BOM);
            put_count(node, *count, s.encode_utf16().count() + usize::from(escape), enc)?;
            if escape {
                enc.put_u16_be(0xFEFF);
            }
            for unit in s.encode_utf16() {
                enc.put_u16_be(unit);
            }
        }
        (Kind::Ascii(_) | Kind::Unicode(_), v) => return Err(shape(node, "String", v)),
        (Kind::Octets(count), Value::Bytes(b)) => {
            put_count(node, *count, b.len(), enc)?;
            enc.put_bytes(b);
        }
        (Kind::Octets(_), v) => return Err(shape(node, "Bytes", v)),
        (Kind::Array { count, elem }, Value::Array(items)) => {
            put_count(node, *count, items.len(), enc)?;
            for (i, item) in items.iter().enumerate() {
                encode(elem, item, enc).map_err(|e| e.within(&format!("[{i}]")))?;
            }
        }
        (Kind::Array { .. }, v) => return Err(shape(node, "Array", v)),
        (Kind::Record(fields), Value::Record(vals)) => {
            if vals.len() != fields.len() {
                return Err(length(node, Count::Fixed(fields.len()), vals.len()));
            }
            for ((name, field), v) in fields.iter().zip(vals) {
                encode(field, v, enc).map_err(|e| e.within(name))?;
            }
        }
        (Kind::Record(_), v) => return Err(shape(node, "Record", v)),
        (Kind::Variant(plan), Value::Variant { discriminant, alternative }) => {
            encode_variant(node, plan, *discriminant, alternative.as_deref(), enc)?;
        }
        (Kind::Variant(_), v) => return Err(shape(node, "Variant", v)),
        (Kind::Rest, Value::Bytes(b)) => enc.put_bytes(b),
        (Kind::Rest, v) => return Err(shape(node, "Bytes", v)),
    }
    Ok(())
}

fn encode_variant(
    node: &Node,
    plan: &VariantPlan,
    discriminant: i64,
    alternative: Option<&Value>,
    enc: &mut Encoder,
) -> Result<(), EncodeError> {
    let alt_err = |alt: &str, reason| {
        EncodeError::new(EncodeErrorKind::Alternative {
            datatype: node.name.to_string(),
            alternative: alt.to_string(),
            reason,
        })
    };
    let selected = plan.select(discriminant);
    if selected.is_none() && !plan.extendable {
        return Err(EncodeError::new(EncodeErrorKind::NoAlternative {
            datatype: node.name.to_string(),
            discriminant,
        }));
    }
    put_enum(node, plan.disc, discriminant, enc)?;
    let length_at = if plan.extendable {
        enc.align(4);
        let at = enc.position();
        enc.put_i32_be(0);
        Some(at)
    } else {
        None
    };
    let start = match (selected, alternative) {
        (Some(alt), Some(v)) => {
            let Some(alt_node) = &alt.node else { return Err(alt_err(&alt.name, "carries no value")) };
            enc.align(plan.alt_boundary);
            let start = enc.position();
            encode(alt_node, v, enc).map_err(|e| e.within(&format!("<{}>", alt.name)))?;
            start
        }
        (Some(alt), None) if alt.node.is_some() => return Err(alt_err(&alt.name, "needs a value")),
        (Some(_), None) => enc.position(),
        // Extendable and unknown: the raw alternative bytes kept by a decode.
        (None, Some(Value::Bytes(raw))) => {
            if !raw.is_empty() {
                enc.align(plan.alt_boundary);
            }
            let start = enc.position();
            enc.put_bytes(raw);
            start
        }
        (None, Some(v)) => return Err(shape(node, "Bytes for an unknown alternative", v)),
        (None, None) => {
            return Err(EncodeError::new(EncodeErrorKind::NoAlternative {
                datatype: node.name.to_string(),
                discriminant,
            }));
        }
    };
    if let Some(at) = length_at {
        let len = enc.position() - start;
        let wire = u32::try_from(len).ok().filter(|&l| l <= i32::MAX as u32).ok_or_else(|| {
            EncodeError::new(EncodeErrorKind::OutOfRange {
                datatype: node.name.to_string(),
                value: format!("alternative of {len} octets"),
            })
        })?;
        enc.patch_u32_be(at, wire);
    }
    Ok(())
}

/// Reads and checks an element count (or takes the fixed one).
fn get_count(
    node: &Node,
    count: Count,
    min_elem: usize,
    dec: &mut Decoder<'_>,
) -> Result<usize, DecodeError> {
    match count {
        Count::Fixed(n) => {
            if min_elem == 0 && n > MAX_ZERO_SIZE_ELEMENTS {
                return Err(DecodeError::Invalid(format!(
                    "`{}`: {n} elements of zero size exceed the limit {MAX_ZERO_SIZE_ELEMENTS}",
                    node.name
                )));
            }
            Ok(n)
        }
        Count::Variable { min, max } => {
            let at = dec.position();
            let n = dec.get_count(min_elem)?;
            if !(min..=max).contains(&n) || (min_elem == 0 && n > MAX_ZERO_SIZE_ELEMENTS) {
                return Err(DecodeError::BadCount { at, count: n as i64 });
            }
            Ok(n)
        }
    }
}

fn decode(node: &Node, dec: &mut Decoder<'_>) -> Result<Value, DecodeError> {
    if !matches!(node.kind, Kind::Rest) {
        dec.align(node.boundary)?;
    }
    Ok(match &node.kind {
        Kind::Int(rep) => {
            let v = get_int(*rep, dec)?;
            // An unsigned 64-bit value above i64::MAX only fits UInt; every signed value fits Int.
            if rep.signed { Value::Int(v as i64) } else { Value::UInt(v as u64) }
        }
        Kind::Float { double: true, big: true } => Value::Float(dec.get_f64_be()?),
        Kind::Float { double: true, big: false } => Value::Float(dec.get_f64_le()?),
        Kind::Float { double: false, big: true } => Value::Float(f64::from(dec.get_f32_be()?)),
        Kind::Float { double: false, big: false } => Value::Float(f64::from(dec.get_f32_le()?)),
        Kind::OpaqueBasic(1) => Value::UInt(u64::from(dec.get_u8()?)),
        Kind::OpaqueBasic(n) => Value::Bytes(dec.take(*n)?.to_vec()),
        Kind::Enum(rep) => Value::Enum(enum_value(*rep, get_int(*rep, dec)?)),
        Kind::Bool(rep) => Value::Bool(get_int(*rep, dec)? != 0),
        Kind::Ascii(count) => {
            let n = get_count(node, *count, 1, dec)?;
            Value::String(dec.take(n)?.iter().map(|&b| char::from(b)).collect())
        }
        Kind::Unicode(count) => {
            let at = dec.position();
            let n = get_count(node, *count, 2, dec)?;
            let raw = dec.take(n.saturating_mul(2))?;
            let units = raw.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]]));
            let mut units = units.peekable();
            // Portico peers send a byte-order mark; the standard has none.
            units.next_if_eq(&0xFEFF);
            let s: Result<String, _> = char::decode_utf16(units).collect();
            Value::String(s.map_err(|e| DecodeError::BadString { at, reason: e.to_string() })?)
        }
        Kind::Octets(count) => {
            let n = get_count(node, *count, 1, dec)?;
            Value::Bytes(dec.take(n)?.to_vec())
        }
        Kind::Array { count, elem } => {
            let n = get_count(node, *count, elem.min_size, dec)?;
            let mut items = Vec::with_capacity(n.min(dec.remaining() + 1));
            for _ in 0..n {
                items.push(decode(elem, dec)?);
            }
            Value::Array(items)
        }
        Kind::Record(fields) => {
            let mut vals = Vec::with_capacity(fields.len());
            for (_, field) in fields {
                vals.push(decode(field, dec)?);
            }
            Value::Record(vals)
        }
        Kind::Variant(plan) => decode_variant(node, plan, dec)?,
        Kind::Rest => Value::Bytes(dec.take(dec.remaining())?.to_vec()),
    })
}

fn decode_variant(node: &Node, plan: &VariantPlan, dec: &mut Decoder<'_>) -> Result<Value, DecodeError> {
    let at = dec.position();
    let discriminant = enum_value(plan.disc, get_int(plan.disc, dec)?);
    let selected = plan.select(discriminant);
    if !plan.extendable {
        let alt = selected.ok_or_else(|| DecodeError::BadDiscriminant {
            at,
            value: discriminant,
            datatype: node.name.to_string(),
        })?;
        let alternative = match &alt.node {
            Some(n) => {
                dec.align(plan.alt_boundary)?;
                Some(Box::new(decode(n, dec)?))
            }
            None => None,
        };
        return Ok(Value::Variant { discriminant, alternative });
    }
    dec.align(4)?;
    let len_at = dec.position();
    let raw_len = dec.get_i32_be()?;
    let len = usize::try_from(raw_len)
        .ok()
        .filter(|&l| l <= dec.remaining())
        .ok_or(DecodeError::BadCount { at: len_at, count: i64::from(raw_len) })?;
    let alternative = match selected.map(|a| &a.node) {
        Some(Some(n)) => {
            dec.align(plan.alt_boundary)?;
            let start = dec.position();
            let v = decode(n, dec)?;
            let used = dec.position() - start;
            if used > len {
                return Err(DecodeError::Invalid(format!(
                    "`{}`: alternative at byte {start} is {used} octets, its length says {len}",
                    node.name
                )));
            }
            // A newer sender may have extended the alternative: skip what we do not know.
            dec.take(len - used)?;
            Some(Box::new(v))
        }
        Some(None) => {
            if len > 0 {
                dec.align(plan.alt_boundary)?;
                dec.take(len)?;
            }
            None
        }
        None => {
            if len > 0 {
                dec.align(plan.alt_boundary)?;
            }
            Some(Box::new(Value::Bytes(dec.take(len)?.to_vec())))
        }
    };
    Ok(Value::Variant { discriminant, alternative })
}
