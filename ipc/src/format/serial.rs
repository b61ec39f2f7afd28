//! Serialized formatters: how central describes a format inside a reply (the `format`
//! primitive) and in its bootstrap blob.
//!
//! Layout, reverse-engineered from the capture (all ints in the body's byte order):
//! - primitive: `{0, primitive id}`
//! - struct: `{2, fields + 1}` then each field
//! - pointer: `3`, the byte `'Z'`, then the target
//! - variable array: `{5, 2 + n}`, the element, then the n field numbers as bare ints
//!   (`<byte:1>` -> `05 03 | 00 05 | 01`)
//! - fixed array: `{4, 2 + n}`, the element, then the n dimensions (by analogy; unverified)
//! - enum: announced as `int` (identical data on the wire; names are not transmitted;
//!   unverified)
//! - no format (NULL): the single int `-1`.

use super::{Format, Prim};
use crate::wire::ByteOrder;

fn put(out: &mut Vec<u8>, v: i32, order: ByteOrder) {
    match order {
        ByteOrder::Big => out.extend_from_slice(&v.to_be_bytes()),
        ByteOrder::Little => out.extend_from_slice(&v.to_le_bytes()),
    }
}

/// Appends the serialized formatter of `format` (or the NULL marker) to `out`.
pub fn serialize_formatter(format: Option<&Format>, order: ByteOrder, out: &mut Vec<u8>) {
    match format {
        None => put(out, -1, order),
        Some(f) => node(f, order, out),
    }
}

fn node(f: &Format, order: ByteOrder, out: &mut Vec<u8>) {
    match f {
        Format::Prim(p) => {
            put(out, 0, order);
            put(out, p.ipc_id(), order);
        }
        Format::Enum { .. } => {
            put(out, 0, order);
            put(out, Prim::Int.ipc_id(), order);
        }
        Format::Struct(fs) => {
            put(out, 2, order);
            put(out, fs.len() as i32 + 1, order);
            fs.iter().for_each(|x| node(x, order, out));
        }
        Format::Pointer(inner) => {
            put(out, 3, order);
            out.push(b'Z');
            node(inner, order, out);
        }
        Format::FixedArray { elem, dims } => array(4, elem, dims, order, out),
        Format::VarArray { elem, fields } => array(5, elem, fields, order, out),
    }
}

fn array(kind: i32, elem: &Format, dims: &[u32], order: ByteOrder, out: &mut Vec<u8>) {
    put(out, kind, order);
    put(out, dims.len() as i32 + 2, order);
    node(elem, order, out);
    dims.iter().for_each(|d| put(out, *d as i32, order));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::parse_format;

    fn ser(s: &str) -> String {
        let mut out = Vec::new();
        serialize_formatter(Some(&parse_format(s).unwrap()), ByteOrder::Little, &mut out);
        out.iter().map(|b| format!("{b:02x}")).collect()
    }

    #[test]
    fn matches_formatters_seen_in_the_capture() {
        // BULK's msgInfo reply: transport then user format.
        assert_eq!(
            ser("{int, <byte:1>}"),
            "020000000300000000000000010000000500000003000000000000000500000001000000"
        );
        assert_eq!(
            ser("{int, double, string}"),
            "0200000004000000000000000100000000000000040000000000000007000000"
        );
        // Bootstrap: msgInfo's reply format.
        assert_eq!(
            ser("*{int, string, int, format, format}"),
            "030000005a020000000600000000000000010000000000000007000000000000000100000000000000080000000000000008000000"
        );
        // newModuleConnect reply format (nested struct, boolean).
        assert_eq!(
            ser("{{int, int}, boolean}"),
            "02000000030000000200000003000000000000000100000000000000010000000000000002000000"
        );
    }
}
