//! Encoding a [`Value`] along a compiled plan.
//!
//! Every node aligns itself to its own octet boundary before its first octet (as
//! [`HlaCodec`](super::HlaCodec) implementations do), so padding between members, after a
//! variable-array count and after a variant discriminant falls out of the members'
//! boundaries; nothing is written after the last member.

use std::sync::{Arc, OnceLock, Weak};

use super::dynamic::Profile;
use super::plan::{Count, IntRep, Kind, Node, VariantPlan};
use super::value::{EncodeError, EncodeErrorKind, Value};
use super::{Encoder, MAX_RECURSION_DEPTH};

/// A receiver drops one leading U+FEFF as a byte-order mark (Portico sends one).
const BOM: char = '\u{feff}';

/// Alignment padding, which the Portico profile leaves out.
fn pad(enc: &mut Encoder, p: Profile, boundary: usize) {
    if p == Profile::Standard {
        enc.align(boundary);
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
fn put_count(node: &Node, count: Count, n: usize, enc: &mut Encoder, p: Profile) -> Result<(), EncodeError> {
    match count {
        Count::Fixed(want) if want == n => {
            if p == Profile::PorticoCompat {
                let wire = i32::try_from(n).map_err(|_| length(node, count, n))?;
                enc.put_i32_be(wire);
            }
            Ok(())
        }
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

/// Enumerations and discriminants travel as `i64`; an unsigned 64-bit representation keeps
/// its bits (values above `i64::MAX` appear negative) so that no wire value is lost.
fn enum_bits(rep: IntRep, v: i64) -> Option<u64> {
    if rep.size == 8 && !rep.signed { Some(v as u64) } else { int_bits(rep, i128::from(v)) }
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

/// Recursion runs through the containers only, which keep small frames (the leaves'
/// temporaries live in `encode_leaf`'s), so deep values need little stack per level.
pub(crate) fn encode(node: &Node, value: &Value, enc: &mut Encoder, p: Profile) -> Result<(), EncodeError> {
    if !matches!(node.kind, Kind::Rest) {
        pad(enc, p, node.boundary);
    }
    match (&node.kind, value) {
        (Kind::Array { count, elem }, Value::Array(items)) => encode_array(node, *count, elem, items, enc, p),
        (Kind::Record(fields), Value::Record(vals)) => encode_record(node, fields, vals, enc, p),
        (Kind::Variant(plan), Value::Variant { discriminant, alternative }) => {
            encode_variant(node, plan, *discriminant, alternative.as_deref(), enc, p)
        }
        (Kind::Recursive(target), v) => encode_recursive(node, target, v, enc, p),
        _ => encode_leaf(node, value, enc, p),
    }
}

fn encode_array(
    node: &Node,
    count: Count,
    elem: &Node,
    items: &[Value],
    enc: &mut Encoder,
    p: Profile,
) -> Result<(), EncodeError> {
    put_count(node, count, items.len(), enc, p)?;
    for (i, item) in items.iter().enumerate() {
        encode(elem, item, enc, p).map_err(|e| e.within(&format!("[{i}]")))?;
    }
    Ok(())
}

fn encode_record(
    node: &Node,
    fields: &[(Arc<str>, Arc<Node>)],
    vals: &[Value],
    enc: &mut Encoder,
    p: Profile,
) -> Result<(), EncodeError> {
    if vals.len() != fields.len() {
        return Err(length(node, Count::Fixed(fields.len()), vals.len()));
    }
    for ((name, field), v) in fields.iter().zip(vals) {
        encode(field, v, enc, p).map_err(|e| e.within(name))?;
    }
    Ok(())
}

fn encode_recursive(
    node: &Node,
    target: &OnceLock<Weak<Node>>,
    value: &Value,
    enc: &mut Encoder,
    p: Profile,
) -> Result<(), EncodeError> {
    let inner = target.get().and_then(Weak::upgrade).ok_or_else(|| unlinked(node))?;
    if !enc.enter() {
        return Err(EncodeError::new(EncodeErrorKind::TooDeep {
            datatype: node.name.to_string(),
            limit: MAX_RECURSION_DEPTH,
        }));
    }
    let r = encode(&inner, value, enc, p);
    enc.leave();
    r
}

#[inline(never)]
fn encode_leaf(node: &Node, value: &Value, enc: &mut Encoder, p: Profile) -> Result<(), EncodeError> {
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
            put_count(node, *count, s.chars().count(), enc, p)?;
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
            let escape = s.starts_with(BOM) || p == Profile::PorticoCompat;
            put_count(node, *count, s.encode_utf16().count() + usize::from(escape), enc, p)?;
            if escape {
                enc.put_u16_be(0xFEFF);
            }
            for unit in s.encode_utf16() {
                enc.put_u16_be(unit);
            }
        }
        (Kind::Ascii(_) | Kind::Unicode(_), v) => return Err(shape(node, "String", v)),
        (Kind::Octets(count), Value::Bytes(b)) => {
            put_count(node, *count, b.len(), enc, p)?;
            enc.put_bytes(b);
        }
        (Kind::Octets(_), v) => return Err(shape(node, "Bytes", v)),
        (Kind::Array { .. }, v) => return Err(shape(node, "Array", v)),
        (Kind::Record(_), v) => return Err(shape(node, "Record", v)),
        (Kind::Variant(_), v) => return Err(shape(node, "Variant", v)),
        (Kind::Rest, Value::Bytes(b)) => enc.put_bytes(b),
        (Kind::Rest, v) => return Err(shape(node, "Bytes", v)),
        // Dispatched by `encode` before reaching here.
        (Kind::Recursive(_), v) => return encode(node, v, enc, p),
    }
    Ok(())
}

/// A back reference whose datatype failed to compile (its codec was never handed out).
fn unlinked(node: &Node) -> EncodeError {
    EncodeError::new(EncodeErrorKind::Shape {
        datatype: node.name.to_string(),
        expected: "a datatype that compiled",
        found: "a recursive reference left unresolved",
    })
}

fn encode_variant(
    node: &Node,
    plan: &VariantPlan,
    discriminant: i64,
    alternative: Option<&Value>,
    enc: &mut Encoder,
    p: Profile,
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
        pad(enc, p, 4);
        let at = enc.position();
        enc.put_i32_be(0);
        Some(at)
    } else {
        None
    };
    let start = match (selected, alternative) {
        (Some(alt), Some(v)) => {
            let Some(alt_node) = &alt.node else { return Err(alt_err(&alt.name, "carries no value")) };
            pad(enc, p, plan.alt_boundary);
            let start = enc.position();
            encode(alt_node, v, enc, p).map_err(|e| e.within(&format!("<{}>", alt.name)))?;
            start
        }
        (Some(alt), None) if alt.node.is_some() => return Err(alt_err(&alt.name, "needs a value")),
        (Some(_), None) => enc.position(),
        // Extendable and unknown: the raw alternative bytes kept by a decode.
        (None, Some(Value::Bytes(raw))) => {
            if !raw.is_empty() {
                pad(enc, p, plan.alt_boundary);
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
