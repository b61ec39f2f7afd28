//! The byte-level primitives every HLA codec is built from: an [`Encoder`] that writes
//! with alignment padding, and a [`Decoder`] that reads with bounds checks.
//!
//! Offsets are relative to the start of the attribute or parameter value: a container
//! always aligns itself to its own boundary, which is at least that of every member, so
//! relative and absolute alignment coincide (IEEE 1516.2 §4.13, as OpenRTI and Pitch do).

use super::DecodeError;

/// Writes an HLA-encoded value. Padding bytes are zero.
#[derive(Debug, Default, Clone)]
pub struct Encoder {
    buf: Vec<u8>,
    /// Levels of a recursive datatype the dynamic codec is inside (bounded like decoding).
    depth: usize,
}

macro_rules! put_num {
    ($($be:ident, $le:ident, $t:ty;)*) => {$(
        #[doc = concat!("Writes a big-endian `", stringify!($t), "` (no alignment).")]
        #[inline]
        pub fn $be(&mut self, v: $t) { self.buf.extend_from_slice(&v.to_be_bytes()); }
        #[doc = concat!("Writes a little-endian `", stringify!($t), "` (no alignment).")]
        #[inline]
        pub fn $le(&mut self, v: $t) { self.buf.extend_from_slice(&v.to_le_bytes()); }
    )*};
}

impl Encoder {
    pub fn new() -> Self {
        Encoder { buf: Vec::new(), depth: 0 }
    }

    pub fn with_capacity(n: usize) -> Self {
        Encoder { buf: Vec::with_capacity(n), depth: 0 }
    }

    /// Enters one more level of a recursive datatype: false past [`MAX_RECURSION_DEPTH`].
    pub(crate) fn enter(&mut self) -> bool {
        let ok = self.depth < MAX_RECURSION_DEPTH;
        self.depth += usize::from(ok);
        ok
    }

    pub(crate) fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    /// Current offset from the start of the value.
    #[inline]
    pub fn position(&self) -> usize {
        self.buf.len()
    }

    /// Pads with zeros up to the next multiple of `boundary` (1, 2, 4 or 8).
    #[inline]
    pub fn align(&mut self, boundary: usize) {
        let pad = padding(self.buf.len(), boundary);
        if pad > 0 {
            self.buf.resize(self.buf.len() + pad, 0);
        }
    }

    #[inline]
    pub fn put_u8(&mut self, v: u8) {
        self.buf.push(v);
    }

    #[inline]
    pub fn put_bytes(&mut self, v: &[u8]) {
        self.buf.extend_from_slice(v);
    }

    put_num! {
        put_u16_be, put_u16_le, u16;
        put_i16_be, put_i16_le, i16;
        put_u32_be, put_u32_le, u32;
        put_i32_be, put_i32_le, i32;
        put_u64_be, put_u64_le, u64;
        put_i64_be, put_i64_le, i64;
        put_f32_be, put_f32_le, f32;
        put_f64_be, put_f64_le, f64;
    }

    /// Overwrites 4 bytes at `at` with a big-endian `u32` (used to back-patch lengths).
    pub fn patch_u32_be(&mut self, at: usize, v: u32) {
        if let Some(slot) = self.buf.get_mut(at..at + 4) {
            slot.copy_from_slice(&v.to_be_bytes());
        }
    }

    pub fn as_bytes(&self) -> &[u8] {
        &self.buf
    }

    pub fn into_bytes(self) -> Vec<u8> {
        self.buf
    }

    /// Empties the buffer, keeping its allocation (for hot publish loops).
    pub fn clear(&mut self) {
        self.buf.clear();
    }
}

/// Reads an HLA-encoded value. Every read is bounds-checked; nothing panics on bad input.
#[derive(Debug, Clone)]
pub struct Decoder<'a> {
    buf: &'a [u8],
    pos: usize,
    /// Levels of a recursive datatype entered and not yet left (see [`Decoder::enter`]).
    depth: usize,
    /// Where the last empty variable array ended, and its element boundary: OpenRTI pads
    /// after a zero count to that boundary, so [`Decoder::finish`] forgives that padding
    /// when nothing was read after the array.
    empty_array_end: Option<(usize, usize)>,
}

/// Deepest nesting of a recursive datatype (a record holding a variable array of itself)
/// that either codec decodes or encodes. Decoding recurses once per level: without a bound,
/// a value of a few hundred kilobytes nested a hundred thousand deep overflows the stack of
/// any federate that subscribes to it. Real trees (routes of waypoints of ...) stay shallow.
pub const MAX_RECURSION_DEPTH: usize = 128;

macro_rules! get_num {
    ($($be:ident, $le:ident, $t:ty, $n:literal;)*) => {$(
        #[doc = concat!("Reads a big-endian `", stringify!($t), "` (no alignment).")]
        #[inline]
        pub fn $be(&mut self) -> Result<$t, DecodeError> { Ok(<$t>::from_be_bytes(self.array::<$n>()?)) }
        #[doc = concat!("Reads a little-endian `", stringify!($t), "` (no alignment).")]
        #[inline]
        pub fn $le(&mut self) -> Result<$t, DecodeError> { Ok(<$t>::from_le_bytes(self.array::<$n>()?)) }
    )*};
}

impl<'a> Decoder<'a> {
    pub fn new(buf: &'a [u8]) -> Self {
        Decoder { buf, pos: 0, depth: 0, empty_array_end: None }
    }

    /// Notes that a variable array with zero elements of boundary `element_boundary` ended
    /// here (see [`Decoder::finish`]).
    #[inline]
    pub fn ended_empty_array(&mut self, element_boundary: usize) {
        self.empty_array_end = Some((self.pos, element_boundary));
    }

    /// Enters one more level of a recursive datatype; refused past [`MAX_RECURSION_DEPTH`].
    /// Each successful call is paired with [`Decoder::leave`] once the level is read.
    #[inline]
    pub fn enter(&mut self) -> Result<(), DecodeError> {
        if self.depth >= MAX_RECURSION_DEPTH {
            return Err(DecodeError::TooDeep { at: self.pos, limit: MAX_RECURSION_DEPTH });
        }
        self.depth += 1;
        Ok(())
    }

    /// Leaves a level entered with [`Decoder::enter`].
    #[inline]
    pub fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    /// Current offset from the start of the value.
    #[inline]
    pub fn position(&self) -> usize {
        self.pos
    }

    #[inline]
    pub fn remaining(&self) -> usize {
        self.buf.len() - self.pos
    }

    /// Skips padding up to the next multiple of `boundary`. Padding content is not checked
    /// (senders must write zeros; receivers tolerate anything, as OpenRTI and Pitch do).
    /// Padding that runs past the end is an error: an encoder only pads before a member.
    #[inline]
    pub fn align(&mut self, boundary: usize) -> Result<(), DecodeError> {
        let pad = padding(self.pos, boundary);
        self.take(pad)?;
        Ok(())
    }

    /// Takes the next `n` bytes.
    #[inline]
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], DecodeError> {
        // `ok_or_else`: this runs for every field read, and the error is the rare case.
        let end = self.pos.checked_add(n).filter(|&e| e <= self.buf.len()).ok_or_else(|| {
            DecodeError::Truncated { at: self.pos, needed: n, available: self.buf.len() - self.pos }
        })?;
        let out = &self.buf[self.pos..end];
        self.pos = end;
        Ok(out)
    }

    #[inline]
    fn array<const N: usize>(&mut self) -> Result<[u8; N], DecodeError> {
        let mut out = [0u8; N];
        out.copy_from_slice(self.take(N)?);
        Ok(out)
    }

    #[inline]
    pub fn get_u8(&mut self) -> Result<u8, DecodeError> {
        Ok(self.array::<1>()?[0])
    }

    get_num! {
        get_u16_be, get_u16_le, u16, 2;
        get_i16_be, get_i16_le, i16, 2;
        get_u32_be, get_u32_le, u32, 4;
        get_i32_be, get_i32_le, i32, 4;
        get_u64_be, get_u64_le, u64, 8;
        get_i64_be, get_i64_le, i64, 8;
        get_f32_be, get_f32_le, f32, 4;
        get_f64_be, get_f64_le, f64, 8;
    }

    /// Reads a variable-array element count (HLAinteger32BE) and checks it against what
    /// is left, so a garbage count cannot make the caller allocate gigabytes.
    /// `min_element_size` is the smallest encoded size of one element (0 allowed).
    pub fn get_count(&mut self, min_element_size: usize) -> Result<usize, DecodeError> {
        let at = self.pos;
        let raw = self.get_i32_be()?;
        let count = usize::try_from(raw).map_err(|_| DecodeError::BadCount { at, count: i64::from(raw) })?;
        if min_element_size > 0 && count.saturating_mul(min_element_size) > self.remaining() {
            return Err(DecodeError::BadCount { at, count: i64::from(raw) });
        }
        Ok(count)
    }

    /// Succeeds only when every byte was consumed, or when what is left is the padding
    /// OpenRTI writes after the zero count of an empty array of 8-octet elements that ends
    /// the value (the count is aligned to 4, the elements would start on 8; 1516.2 puts no
    /// padding after the last element, so encoders here write none).
    pub fn finish(&self) -> Result<(), DecodeError> {
        let left = self.buf.len() - self.pos;
        let forgiven = match self.empty_array_end {
            Some((end, boundary)) if end == self.pos => padding(end, boundary),
            _ => 0,
        };
        if left <= forgiven {
            Ok(())
        } else {
            Err(DecodeError::TrailingBytes { at: self.pos, count: self.buf.len() - self.pos })
        }
    }
}

/// Zero bytes needed after `offset` to reach a multiple of `boundary`.
#[inline]
pub fn padding(offset: usize, boundary: usize) -> usize {
    if boundary <= 1 {
        0
    } else if boundary.is_power_of_two() {
        // Every standard boundary: a mask instead of a division, which dominated the
        // dynamic codec's per-member cost when the boundary is not a compile-time constant.
        offset.wrapping_neg() & (boundary - 1)
    } else {
        (boundary - offset % boundary) % boundary
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn padding_reaches_the_next_multiple() {
        for boundary in 1..=16 {
            for offset in 0..64 {
                let pad = padding(offset, boundary);
                assert!(pad < boundary, "offset {offset} boundary {boundary}");
                assert_eq!((offset + pad) % boundary, 0, "offset {offset} boundary {boundary}");
            }
        }
    }

    #[test]
    fn decoder_reads_are_bounds_checked() {
        let mut d = Decoder::new(&[1, 2, 3]);
        assert_eq!(d.get_u16_be().unwrap(), 0x0102);
        assert!(matches!(d.get_u32_le(), Err(DecodeError::Truncated { at: 2, needed: 4, available: 1 })));
        assert!(matches!(d.align(4), Err(DecodeError::Truncated { .. })));
        assert_eq!(d.get_u8().unwrap(), 3);
        d.finish().unwrap();
    }
}
