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
//! - enum: `{8, 2 + n, max}` then the n names as strings (int32 length + bytes);
//!   `{enum : 7}` -> `08 02 07`, `{enum RED, GREEN, BLUE}` -> `08 05 02 "RED" "GREEN" "BLUE"`
//!   (observed from the real 3.9.1 central)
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

/// Formatter kind of an enum (`EnumFMT` in the real library).
const ENUM_KIND: i32 = 8;

fn node(f: &Format, order: ByteOrder, out: &mut Vec<u8>) {
    match f {
        Format::Prim(p) => {
            put(out, 0, order);
            put(out, p.ipc_id(), order);
        }
        Format::Enum { names, max } => {
            put(out, ENUM_KIND, order);
            put(out, names.len() as i32 + 2, order);
            put(out, *max as i32, order);
            for n in names {
                put(out, n.len() as i32, order);
                out.extend_from_slice(n.as_bytes());
            }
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

/// Reads a serialized formatter back (what a client learns from a msgInfo reply).
/// Returns the format (`None` for the NULL marker) and the bytes it used.
pub fn deserialize_formatter(bytes: &[u8], order: ByteOrder) -> Result<(Option<Format>, usize), String> {
    let mut r = Reader { bytes, at: 0, order };
    if r.peek_int() == Some(-1) {
        return Ok((None, 4));
    }
    let f = r.node(0)?;
    Ok((Some(f), r.at))
}

/// Nesting a formatter may have; deeper input is treated as hostile.
const MAX_DEPTH: usize = 64;

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    order: ByteOrder,
}

impl Reader<'_> {
    fn peek_int(&self) -> Option<i32> {
        let b: [u8; 4] = self.bytes.get(self.at..self.at + 4)?.try_into().ok()?;
        Some(match self.order {
            ByteOrder::Big => i32::from_be_bytes(b),
            ByteOrder::Little => i32::from_le_bytes(b),
        })
    }

    fn int(&mut self) -> Result<i32, String> {
        let v = self.peek_int().ok_or_else(|| format!("formatter truncated at byte {}", self.at))?;
        self.at += 4;
        Ok(v)
    }

    fn count(&mut self, what: &str) -> Result<usize, String> {
        let at = self.at;
        let n = self.int()?;
        // Every entry takes at least 4 bytes, so a count beyond the rest is corrupt.
        usize::try_from(n)
            .ok()
            .filter(|n| n.saturating_mul(4) <= self.bytes.len().saturating_sub(self.at))
            .ok_or_else(|| format!("formatter {what} {n} at byte {at} is impossible"))
    }

    fn node(&mut self, depth: usize) -> Result<Format, String> {
        if depth > MAX_DEPTH {
            return Err(format!("formatter nests deeper than {MAX_DEPTH}"));
        }
        let at = self.at;
        match self.int()? {
            0 => {
                let id = self.int()?;
                Prim::ALL
                    .into_iter()
                    .find(|p| p.ipc_id() == id)
                    .map(Format::Prim)
                    .ok_or_else(|| format!("unknown primitive formatter {id} at byte {at}"))
            }
            2 => {
                let n = self.count("struct size")?;
                let fields = (1..n).map(|_| self.node(depth + 1)).collect::<Result<_, _>>()?;
                Ok(Format::Struct(fields))
            }
            3 => {
                match self.bytes.get(self.at) {
                    Some(b'Z') => self.at += 1,
                    other => return Err(format!("pointer formatter at byte {at}: flag {other:?}")),
                }
                Ok(Format::Pointer(Box::new(self.node(depth + 1)?)))
            }
            kind @ (4 | 5) => {
                let n = self.count("array size")?;
                let elem = Box::new(self.node(depth + 1)?);
                let mut dims = Vec::new();
                for _ in 2..n.max(2) {
                    let d = self.int()?;
                    dims.push(u32::try_from(d).map_err(|_| format!("array dimension {d} near byte {at}"))?);
                }
                Ok(if kind == 4 {
                    Format::FixedArray { elem, dims }
                } else {
                    Format::VarArray { elem, fields: dims }
                })
            }
            ENUM_KIND => {
                let n = self.count("enum size")?;
                let max = self.int()?;
                let max = u32::try_from(max).map_err(|_| format!("enum maximum {max} at byte {at}"))?;
                let mut names = Vec::new();
                for _ in 2..n.max(2) {
                    let len = self.count("enum name length")?;
                    let b = self.bytes.get(self.at..self.at + len).ok_or("enum name truncated")?;
                    names.push(String::from_utf8_lossy(b).into_owned());
                    self.at += len;
                }
                Ok(Format::Enum { names, max })
            }
            k => Err(format!("unknown formatter kind {k} at byte {at}")),
        }
    }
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
    fn deserializing_gives_back_the_format() {
        for text in [
            "{int, <byte:1>}",
            "*{int, string, int, format, format}",
            "{int, {enum RED, GREEN, BLUE}, {enum : 7}, double}",
            "{int, [double:2,3], <{int, string}:1>}",
        ] {
            let f = parse_format(text).unwrap();
            let mut out = Vec::new();
            serialize_formatter(Some(&f), ByteOrder::Little, &mut out);
            out.extend_from_slice(b"tail");
            assert_eq!(deserialize_formatter(&out, ByteOrder::Little).unwrap(), (Some(f), out.len() - 4));
        }
        assert_eq!(deserialize_formatter(&(-1i32).to_le_bytes(), ByteOrder::Little).unwrap(), (None, 4));
        assert!(deserialize_formatter(&[2, 0, 0, 0, 0xff, 0xff, 0xff, 0x7f], ByteOrder::Little).is_err());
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
        // Enums, as the real central announced them in a msgInfo reply.
        assert_eq!(
            ser("{int, {enum RED, GREEN, BLUE}, {enum : 7}, double}"),
            "020000000500000000000000010000000800000005000000020000000300000052454405000000475245454e04000000424c55450800000002000000070000000000000004000000"
        );
        // A fixed-length message's transport format.
        assert_eq!(ser("[byte:12]"), "04000000030000000000000005000000".to_string() + "0c000000");
        // newModuleConnect reply format (nested struct, boolean).
        assert_eq!(
            ser("{{int, int}, boolean}"),
            "02000000030000000200000003000000000000000100000000000000010000000000000002000000"
        );
    }
}
