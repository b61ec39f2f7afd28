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
    if count == 0 {
        dec.ended_empty_array(element_boundary);
    }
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

/// HLAASCIIstring: a variable array of HLAoctet. Received octets above 0x7F are read as
/// Latin-1, so characters up to U+00FF are sent as that octet (and survive a round trip);
/// characters beyond, which the type cannot carry, are sent as `?`.
pub fn encode_ascii_string(s: &str, enc: &mut Encoder) {
    enc.align(4);
    let len = s.chars().count();
    enc.put_i32_be(i32::try_from(len).unwrap_or(i32::MAX));
    for c in s.chars() {
        enc.put_u8(u8::try_from(u32::from(c)).unwrap_or(b'?'));
    }
}

pub fn decode_ascii_string(dec: &mut Decoder<'_>) -> Result<String, DecodeError> {
    dec.align(4)?;
    let n = dec.get_count(1)?;
    Ok(dec.take(n)?.iter().map(|&b| char::from(b)).collect())
}

/// HLAunicodeString: a variable array of HLAunicodeChar (UTF-16 code units, big-endian,
/// count = code units, no byte-order mark). Receivers drop a leading U+FEFF as a Portico
/// byte-order mark, so a string that really starts with U+FEFF is sent with one more.
pub fn encode_unicode_string(s: &str, enc: &mut Encoder) {
    enc.align(4);
    let at = enc.position();
    enc.put_i32_be(0);
    let mut n: u32 = 0;
    let escape = s.starts_with('\u{feff}').then_some(0xFEFF);
    for unit in escape.into_iter().chain(s.encode_utf16()) {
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
    let raw = dec.take(n.saturating_mul(2))?;
    let mut units = raw.chunks_exact(2).map(|c| u16::from_be_bytes([c[0], c[1]])).peekable();
    units.next_if_eq(&0xFEFF);
    char::decode_utf16(units)
        .collect::<Result<String, _>>()
        .map_err(|e| DecodeError::BadString { at, reason: e.to_string() })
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn unicode_round_trip(s: &str) -> (Vec<u8>, String) {
        let mut enc = Encoder::new();
        encode_unicode_string(s, &mut enc);
        let bytes = enc.into_bytes();
        let mut dec = Decoder::new(&bytes);
        let back = decode_unicode_string(&mut dec).unwrap();
        dec.finish().unwrap();
        (bytes, back)
    }

    #[test]
    fn non_bmp_characters_are_two_code_units() {
        let (bytes, back) = unicode_round_trip("\u{1F600}x");
        assert_eq!(bytes, [0, 0, 0, 3, 0xd8, 0x3d, 0xde, 0x00, 0, b'x']);
        assert_eq!(back, "\u{1F600}x");
    }

    #[test]
    fn portico_byte_order_mark_is_dropped_and_a_real_one_survives() {
        // Portico's "hi": count 3 including the BOM.
        let portico = [0, 0, 0, 3, 0xfe, 0xff, 0, b'h', 0, b'i'];
        assert_eq!(decode_unicode_string(&mut Decoder::new(&portico)).unwrap(), "hi");
        let (bytes, back) = unicode_round_trip("\u{feff}z");
        assert_eq!(bytes, [0, 0, 0, 3, 0xfe, 0xff, 0xfe, 0xff, 0, b'z']);
        assert_eq!(back, "\u{feff}z");
    }

    #[test]
    fn unpaired_surrogates_are_rejected() {
        let bytes = [0, 0, 0, 1, 0xdc, 0x00];
        assert!(matches!(
            decode_unicode_string(&mut Decoder::new(&bytes)),
            Err(DecodeError::BadString { at: 0, .. })
        ));
    }

    #[test]
    fn counts_are_bounded_by_the_bytes_left() {
        // 2 code units announced, 1 present: refused before reading.
        let bytes = [0, 0, 0, 2, 0, b'a'];
        assert!(matches!(
            decode_unicode_string(&mut Decoder::new(&bytes)),
            Err(DecodeError::BadCount { at: 0, count: 2 })
        ));
        let bytes = [0x7f, 0xff, 0xff, 0xff, b'a'];
        assert!(matches!(decode_ascii_string(&mut Decoder::new(&bytes)), Err(DecodeError::BadCount { .. })));
        let bytes = [0xff, 0xff, 0xff, 0xff];
        let got = decode_variable_array(&mut Decoder::new(&bytes), 1, 1, |d| d.get_u8());
        assert!(matches!(got, Err(DecodeError::BadCount { count: -1, .. })));
    }

    #[test]
    fn ascii_strings_carry_latin1_and_replace_the_rest() {
        let mut enc = Encoder::new();
        encode_ascii_string("a\u{e9}\u{20ac}", &mut enc);
        assert_eq!(enc.as_bytes(), [0, 0, 0, 3, b'a', 0xe9, b'?']);
        let back = decode_ascii_string(&mut Decoder::new(enc.as_bytes())).unwrap();
        assert_eq!(back, "a\u{e9}?");
    }

    #[test]
    fn arrays_pad_between_elements_not_after() {
        let mut enc = Encoder::new();
        enc.put_u8(7);
        encode_variable_array(&[1.0f64, 2.0], 8, &mut enc, |v, e| {
            e.align(8);
            e.put_f64_be(*v);
        });
        let b = enc.into_bytes();
        // octet, pad to the array's boundary max(4, 8), count, pad to 8, two doubles: 32
        // octets, nothing after the last.
        assert_eq!(b.len(), 32);
        assert_eq!(&b[8..12], [0, 0, 0, 2]);
        let mut dec = Decoder::new(&b);
        dec.get_u8().unwrap();
        let got = decode_variable_array(&mut dec, 8, 8, |d| {
            d.align(8)?;
            d.get_f64_be()
        })
        .unwrap();
        assert_eq!(got, [1.0, 2.0]);
        dec.finish().unwrap();
    }

    #[test]
    fn booleans_read_any_non_zero_as_true() {
        let mut enc = Encoder::new();
        encode_boolean(true, &mut enc);
        assert_eq!(enc.as_bytes(), [0, 0, 0, 1]);
        assert!(decode_boolean(&mut Decoder::new(&[0, 0, 0, 9])).unwrap());
        assert!(!decode_boolean(&mut Decoder::new(&[0, 0, 0, 0])).unwrap());
    }
}
