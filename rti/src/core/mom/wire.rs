//! The MIM datatypes the MOM sends and reads, in the HLA 1516.2 encoding.
//!
//! Handles travel as `HLAhandle` (a variable array of octets) holding the handle's
//! big-endian integer: 4 octets for federate, class, attribute and interaction handles,
//! as the Federate Protocol encodes them. Times are
//! `HLAlogicalTime` octets of an `HLAinteger64Time` (microseconds, big-endian).

use cb3a_fom::codec::support::{encode_boolean, encode_unicode_string};
use cb3a_fom::codec::{DecodeError, Decoder, Encoder};
use prost::bytes::Bytes;

use crate::types::FederateHandle;

fn finish(enc: Encoder) -> Bytes {
    Bytes::from(enc.into_bytes())
}

fn put_handle(enc: &mut Encoder, raw: &[u8]) {
    enc.align(4);
    enc.put_i32_be(raw.len() as i32);
    enc.put_bytes(raw);
}

/// `HLAhandle` of a 4-octet handle.
pub fn handle(v: u32) -> Bytes {
    let mut enc = Encoder::new();
    put_handle(&mut enc, &v.to_be_bytes());
    finish(enc)
}

/// `HLAhandleList` of 4-octet handles.
pub fn handle_list(items: impl ExactSizeIterator<Item = u32>) -> Bytes {
    let mut enc = Encoder::new();
    enc.put_i32_be(items.len() as i32);
    for v in items {
        put_handle(&mut enc, &v.to_be_bytes());
    }
    finish(enc)
}

/// `HLAunicodeString`.
pub fn string(s: &str) -> Bytes {
    let mut enc = Encoder::new();
    encode_unicode_string(s, &mut enc);
    finish(enc)
}

/// A variable array of `HLAunicodeString` (`HLAargumentList`, `HLAmoduleDesignatorList`).
pub fn string_list<'a>(items: impl ExactSizeIterator<Item = &'a str>) -> Bytes {
    let mut enc = Encoder::new();
    enc.put_i32_be(items.len() as i32);
    for s in items {
        encode_unicode_string(s, &mut enc);
    }
    finish(enc)
}

/// `HLAboolean`.
pub fn boolean(v: bool) -> Bytes {
    let mut enc = Encoder::new();
    encode_boolean(v, &mut enc);
    finish(enc)
}

/// Any `HLAinteger32BE`-based value: `HLAcount`, `HLAswitch`, the MIM enumerations.
pub fn int32(v: i32) -> Bytes {
    Bytes::copy_from_slice(&v.to_be_bytes())
}

/// `HLAlogicalTime` / `HLAtimeInterval` of an `HLAinteger64Time` value.
pub fn time(v: i64) -> Bytes {
    let mut enc = Encoder::new();
    put_handle(&mut enc, &v.to_be_bytes());
    finish(enc)
}

/// `HLAinteractionSubList`: (`HLAhandle` class, `HLAboolean` active) records.
pub fn interaction_sub_list(items: impl ExactSizeIterator<Item = (u32, bool)>) -> Bytes {
    let mut enc = Encoder::new();
    enc.put_i32_be(items.len() as i32);
    for (class, active) in items {
        put_handle(&mut enc, &class.to_be_bytes());
        encode_boolean(active, &mut enc);
    }
    finish(enc)
}

fn whole<T>(
    bytes: &[u8],
    read: impl FnOnce(&mut Decoder<'_>) -> Result<T, DecodeError>,
) -> Result<T, String> {
    let mut dec = Decoder::new(bytes);
    let v = read(&mut dec).map_err(|e| e.to_string())?;
    dec.finish().map_err(|e| e.to_string())?;
    Ok(v)
}

/// Reads an `HLAfederate` parameter: an `HLAhandle` of 4 octets.
pub fn read_federate(bytes: &[u8]) -> Result<FederateHandle, String> {
    whole(bytes, |dec| {
        let n = dec.get_count(1)?;
        let raw = dec.take(n)?;
        let raw: [u8; 4] = raw
            .try_into()
            .map_err(|_| DecodeError::Invalid(format!("a federate handle has 4 octets, not {n}")))?;
        Ok(FederateHandle(u32::from_be_bytes(raw)))
    })
}

/// Reads an `HLAinteger32BE`-based value (`HLAswitch`, `HLAresignAction`, `HLAboolean`).
pub fn read_int32(bytes: &[u8]) -> Result<i32, String> {
    whole(bytes, |dec| dec.get_i32_be())
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use cb3a_fom::codec::{TypeCodec, Value};

    fn decode(datatype: &str, bytes: &[u8]) -> Value {
        let mim = cb3a_fom::merge(&[cb3a_fom::standard_mim()]).unwrap();
        TypeCodec::new(&mim, datatype).unwrap().decode(bytes).unwrap()
    }

    #[test]
    fn string_lists_pad_between_strings_as_the_mim_codec_reads_them() {
        // "abc" is 3 code units (6 octets): the next string starts on a 4-octet boundary.
        let bytes = string_list(["abc", "", "hello"].into_iter());
        let want = Value::Array(["abc", "", "hello"].map(|s| Value::String(s.into())).to_vec());
        assert_eq!(decode("HLAargumentList", &bytes), want);
        assert_eq!(decode("HLAmoduleDesignatorList", &string_list(std::iter::empty())), Value::Array(vec![]));
    }

    #[test]
    fn times_and_handles_read_back() {
        assert_eq!(decode("HLAlogicalTime", &time(-2)), Value::Bytes((-2i64).to_be_bytes().to_vec()));
        assert_eq!(read_federate(&handle(7)).unwrap(), FederateHandle(7));
        assert_eq!(read_int32(&int32(-5)).unwrap(), -5);
        assert!(read_federate(&time(1)).is_err(), "an 8-octet handle is no federate handle");
        assert!(read_int32(&[0, 0, 1]).is_err());
        assert!(read_federate(&[0xff, 0xff, 0xff, 0xff]).is_err(), "a negative count is refused");
    }
}
