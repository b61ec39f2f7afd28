//! Decoding a [`Value`] along a compiled plan: the mirror of `encode.rs`, reading every
//! octet the encoder writes (padding included) and checking every count against what is left.

use std::sync::{OnceLock, Weak};

use super::dynamic::{MAX_ZERO_SIZE_ELEMENTS, Profile};
use super::plan::{Count, IntRep, Kind, Node, VariantPlan};
use super::value::Value;
use super::{DecodeError, Decoder};

/// Skips alignment padding, which the Portico profile has none of.
fn skip_pad(dec: &mut Decoder<'_>, p: Profile, boundary: usize) -> Result<(), DecodeError> {
    if p == Profile::Standard { dec.align(boundary) } else { Ok(()) }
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

pub(crate) fn enum_value(rep: IntRep, raw: i128) -> i64 {
    if rep.size == 8 && !rep.signed { raw as u64 as i64 } else { raw as i64 }
}

/// Reads and checks an element count (or takes the fixed one).
fn get_count(
    node: &Node,
    count: Count,
    min_elem: usize,
    dec: &mut Decoder<'_>,
    p: Profile,
) -> Result<usize, DecodeError> {
    match count {
        Count::Fixed(n) => {
            // Portico counts fixed arrays too; the count must then be the cardinality.
            if p == Profile::PorticoCompat {
                let at = dec.position();
                let raw = dec.get_i32_be()?;
                if usize::try_from(raw).ok() != Some(n) {
                    return Err(DecodeError::BadCount { at, count: i64::from(raw) });
                }
            }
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

/// Recursion runs through the containers only: this dispatcher and their functions keep
/// small frames (the leaves' temporaries live in `decode_leaf`'s), so the stack a nested
/// value needs per level stays small even in debug builds.
pub(crate) fn decode(node: &Node, dec: &mut Decoder<'_>, p: Profile) -> Result<Value, DecodeError> {
    if !matches!(node.kind, Kind::Rest) {
        skip_pad(dec, p, node.boundary)?;
    }
    match &node.kind {
        Kind::Array { count, elem } => decode_array(node, *count, elem, dec, p),
        Kind::Record(fields) => {
            let mut vals = Vec::with_capacity(fields.len());
            for (_, field) in fields {
                vals.push(decode(field, dec, p)?);
            }
            Ok(Value::Record(vals))
        }
        Kind::Variant(plan) => decode_variant(node, plan, dec, p),
        Kind::Recursive(target) => decode_recursive(node, target, dec, p),
        _ => decode_leaf(node, dec, p),
    }
}

fn decode_array(
    node: &Node,
    count: Count,
    elem: &Node,
    dec: &mut Decoder<'_>,
    p: Profile,
) -> Result<Value, DecodeError> {
    let n = get_count(node, count, elem.min_size, dec, p)?;
    if n == 0 && matches!(count, Count::Variable { .. }) {
        dec.ended_empty_array(elem.boundary);
    }
    let mut items = Vec::with_capacity(n.min(dec.remaining() + 1));
    for _ in 0..n {
        items.push(decode(elem, dec, p)?);
    }
    Ok(Value::Array(items))
}

fn decode_recursive(
    node: &Node,
    target: &OnceLock<Weak<Node>>,
    dec: &mut Decoder<'_>,
    p: Profile,
) -> Result<Value, DecodeError> {
    let inner = target.get().and_then(Weak::upgrade).ok_or_else(|| {
        DecodeError::Invalid(format!("`{}`: recursive reference left unresolved", node.name))
    })?;
    dec.enter()?;
    let v = decode(&inner, dec, p);
    dec.leave();
    v
}

#[inline(never)]
fn decode_leaf(node: &Node, dec: &mut Decoder<'_>, p: Profile) -> Result<Value, DecodeError> {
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
            let n = get_count(node, *count, 1, dec, p)?;
            Value::String(dec.take(n)?.iter().map(|&b| char::from(b)).collect())
        }
        Kind::Unicode(count) => {
            let at = dec.position();
            let n = get_count(node, *count, 2, dec, p)?;
            let raw = dec.take(n.saturating_mul(2))?;
            let units = raw.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]]));
            let mut units = units.peekable();
            // Portico peers send a byte-order mark; the standard has none.
            units.next_if_eq(&0xFEFF);
            let s: Result<String, _> = char::decode_utf16(units).collect();
            Value::String(s.map_err(|e| DecodeError::BadString { at, reason: e.to_string() })?)
        }
        Kind::Octets(count) => {
            let n = get_count(node, *count, 1, dec, p)?;
            Value::Bytes(dec.take(n)?.to_vec())
        }
        Kind::Rest => Value::Bytes(dec.take(dec.remaining())?.to_vec()),
        Kind::Array { .. } | Kind::Record(_) | Kind::Variant(_) | Kind::Recursive(_) => {
            return decode(node, dec, p);
        }
    })
}

fn decode_variant(
    node: &Node,
    plan: &VariantPlan,
    dec: &mut Decoder<'_>,
    p: Profile,
) -> Result<Value, DecodeError> {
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
                skip_pad(dec, p, plan.alt_boundary)?;
                Some(Box::new(decode(n, dec, p)?))
            }
            None => None,
        };
        return Ok(Value::Variant { discriminant, alternative });
    }
    skip_pad(dec, p, 4)?;
    let len_at = dec.position();
    let raw_len = dec.get_i32_be()?;
    let len = usize::try_from(raw_len)
        .ok()
        .filter(|&l| l <= dec.remaining())
        .ok_or(DecodeError::BadCount { at: len_at, count: i64::from(raw_len) })?;
    let alternative = match selected.map(|a| &a.node) {
        Some(Some(n)) => {
            skip_pad(dec, p, plan.alt_boundary)?;
            let start = dec.position();
            let v = decode(n, dec, p)?;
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
                skip_pad(dec, p, plan.alt_boundary)?;
                dec.take(len)?;
            }
            None
        }
        None => {
            if len > 0 {
                skip_pad(dec, p, plan.alt_boundary)?;
            }
            Some(Box::new(Value::Bytes(dec.take(len)?.to_vec())))
        }
    };
    Ok(Value::Variant { discriminant, alternative })
}
