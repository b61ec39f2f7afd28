//! Building blocks for codecs of constructed types: arrays, strings, HLAboolean.
//!
//! Generated code (see `cb3a-codegen`) calls these; so does the model-driven codec. Each
//! function aligns where the standard says a container aligns, and never pads after the
//! last element.

use super::{DecodeError, Decoder, Encoder};

/// Octet boundary of an HLAvariableArray whose elements have boundary `element`.
pub const fn variable_array_boundary(element: usize) -> usize {
    if element > 4 { element } else { 4 }
}

/// Writes an HLAvariableArray: HLAinteger32BE count, padding to the element boundary,
/// then the elements with padding between them (none after the last).
pub fn encode_variable_array<T>(
    items: &[T],
    element_boundary: usize,
    enc: &mut Encoder,
    mut encode_one: impl FnMut(&T, &mut Encoder),
) {
    enc.align(variable_array_boundary(element_boundary));
    // Counts beyond i32::MAX cannot be expressed on the wire; such a Vec cannot be built in
    // practice (it would need > 2 GiB), so saturate rather than panic.
    enc.put_i32_be(i32::try_from(items.len()).unwrap_or(i32::MAX));
    encode_fixed_array(items, element_boundary, enc, &mut encode_one);
}

/// Reads an HLAvariableArray. `min_element_size` (encoded bytes of the smallest element,
/// 0 if unknown) bounds the count by what is left, so garbage cannot force a huge allocation.
pub fn decode_variable_array<T>(
    dec: &mut Decoder<'_>,
    element_boundary: usize,
    min_element_size: usize,
    decode_one: impl FnMut(&mut Decoder<'_>) -> Result<T, DecodeError>,
) -> Result<Vec<T>, DecodeError> {
    dec.align(variable_array_boundary(element_boundary))?;
    let count = dec.get_count(min_element_size)?;
    decode_fixed_array(dec, count, element_boundary, decode_one)
}

/// Writes an HLAfixedArray: elements back to back, each aligned to `element_boundary`.
pub fn encode_fixed_array<T>(
    items: &[T],
    element_boundary: usize,
    enc: &mut Encoder,
    mut encode_one: impl FnMut(&T, &mut Encoder),
) {
    for item in items {
        enc.align(element_boundary);
        encode_one(item, enc);
    }
}

/// Reads an HLAfixedArray of `count` elements.
pub fn decode_fixed_array<T>(
    dec: &mut Decoder<'_>,
    count: usize,
    element_boundary: usize,
    mut decode_one: impl FnMut(&mut Decoder<'_>) -> Result<T, DecodeError>,
) -> Result<Vec<T>, DecodeError> {
    // Cap the pre-allocation: `count` may come from a fixed-array cardinality in a FOM.
    let mut out = Vec::with_capacity(count.min(dec.remaining() + 1));
    for _ in 0..count {
        dec.align(element_boundary)?;
        out.push(decode_one(dec)?);
    }
    Ok(out)
}

/// HLAASCIIstring: a variable array of HLAoctet. Characters outside ASCII are sent as `?`
/// (the type cannot carry them); received octets above 0x7F are read as Latin-1.
pub fn encode_ascii_string(s: &str, enc: &mut Encoder) {
    enc.align(4);
    let len = s.chars().count();
    enc.put_i32_be(i32::try_from(len).unwrap_or(i32::MAX));
    for c in s.chars() {
        enc.put_u8(if c.is_ascii() { c as u8 } else { b'?' });
    }
}

pub fn decode_ascii_string(dec: &mut Decoder<'_>) -> Result<String, DecodeError> {
    dec.align(4)?;
    let n = dec.get_count(1)?;
    Ok(dec.take(n)?.iter().map(|&b| char::from(b)).collect())
}

/// HLAunicodeString: a variable array of HLAunicodeChar (UTF-16 code units, big-endian,
/// count = code units, no byte-order mark).
pub fn encode_unicode_string(s: &str, enc: &mut Encoder) {
    enc.align(4);
    let at = enc.position();
    enc.put_i32_be(0);
    let mut n: u32 = 0;
    for unit in s.encode_utf16() {
        enc.put_u16_be(unit);
        n = n.saturating_add(1);
    }
    enc.patch_u32_be(at, n);
}

/// Strict UTF-16: an unpaired surrogate is an error. A leading U+FEFF (sent by Portico
/// peers) is dropped.
pub fn decode_unicode_string(dec: &mut Decoder<'_>) -> Result<String, DecodeError> {
    dec.align(4)?;
    let at = dec.position();
    let n = dec.get_count(2)?;
    let mut units = Vec::with_capacity(n);
    for _ in 0..n {
        units.push(dec.get_u16_be()?);
    }
    let body = match units.first() {
        Some(0xFEFF) => &units[1..],
        _ => &units[..],
    };
    String::from_utf16(body).map_err(|e| DecodeError::BadString { at, reason: e.to_string() })
}

/// HLAboolean: HLAinteger32BE 0/1 on the wire; any non-zero value reads as true
/// (OpenRTI's reading; Portico would reject it, Pitch would read false).
pub fn encode_boolean(v: bool, enc: &mut Encoder) {
    enc.align(4);
    enc.put_i32_be(i32::from(v));
}

pub fn decode_boolean(dec: &mut Decoder<'_>) -> Result<bool, DecodeError> {
    dec.align(4)?;
    Ok(dec.get_i32_be()? != 0)
}
