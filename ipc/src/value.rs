//! Dynamic values and the packed marshaller (`IPC_publishData` / `IPC_unmarshallData`).
//!
//! Wire rules: packed, no alignment; numbers in the sender's byte order; `string` =
//! int32 length + bytes without NUL, and the empty string is length 0 followed by one
//! `'Z'` byte; a pointer is one flag byte (0 = NULL, `'Z'` = present) then the target;
//! a variable array is an int32 element count then the elements; enums are int32.

use std::fmt;

use crate::error::MarshalError;
use crate::format::{Format, Prim};
use crate::wire::ByteOrder;

/// A value of some [`Format`]. Signed integer types (`int short long byte`) use `Int`,
/// unsigned ones (`uint ushort ulong ubyte`) use `UInt`.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Int(i64),
    UInt(u64),
    Float(f32),
    Double(f64),
    Char(u8),
    Bool(bool),
    String(String),
    Struct(Vec<Value>),
    Array(Vec<Value>),
    Enum(u32),
    /// A NULL pointer.
    Null,
    /// A present pointer.
    Pointer(Box<Value>),
}

impl Value {
    fn kind(&self) -> String {
        match self {
            Value::Int(v) => format!("Int({v})"),
            Value::UInt(v) => format!("UInt({v})"),
            Value::Float(_) => "Float".into(),
            Value::Double(_) => "Double".into(),
            Value::Char(_) => "Char".into(),
            Value::Bool(_) => "Bool".into(),
            Value::String(_) => "String".into(),
            Value::Struct(v) => format!("Struct of {}", v.len()),
            Value::Array(v) => format!("Array of {}", v.len()),
            Value::Enum(v) => format!("Enum({v})"),
            Value::Null => "Null".into(),
            Value::Pointer(_) => "Pointer".into(),
        }
    }

    fn as_count(&self) -> Option<i128> {
        match self {
            Value::Int(v) => Some(i128::from(*v)),
            Value::UInt(v) => Some(i128::from(*v)),
            Value::Char(c) => Some(i128::from(*c)),
            _ => None,
        }
    }
}

/// Where in a value we are, built on the stack and only rendered for error messages.
#[derive(Clone, Copy)]
enum Seg {
    Root,
    Field(usize),
    Index(usize),
    Deref,
}

#[derive(Clone, Copy)]
struct Path<'a> {
    parent: Option<&'a Path<'a>>,
    seg: Seg,
}

impl<'a> Path<'a> {
    const ROOT: Path<'static> = Path { parent: None, seg: Seg::Root };
    fn child(&'a self, seg: Seg) -> Path<'a> {
        Path { parent: Some(self), seg }
    }
}

impl fmt::Display for Path<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(p) = self.parent {
            write!(f, "{p}")?;
        }
        match self.seg {
            Seg::Root => f.write_str("$"),
            Seg::Field(i) => write!(f, ".{i}"),
            Seg::Index(i) => write!(f, "[{i}]"),
            Seg::Deref => f.write_str("*"),
        }
    }
}

fn mismatch(path: &Path<'_>, fmt: &Format, v: &Value) -> MarshalError {
    MarshalError::Mismatch { path: path.to_string(), expected: fmt.to_string(), found: v.kind() }
}

struct Writer<'o> {
    out: &'o mut Vec<u8>,
    order: ByteOrder,
}

macro_rules! put_num {
    ($w:expr, $v:expr) => {
        match $w.order {
            ByteOrder::Big => $w.out.extend_from_slice(&$v.to_be_bytes()),
            ByteOrder::Little => $w.out.extend_from_slice(&$v.to_le_bytes()),
        }
    };
}

/// Marshals `value` as `format` in `order`, appending to `out`. On error `out` may hold a
/// partial encoding; callers discard it.
pub fn marshal(
    format: &Format,
    value: &Value,
    order: ByteOrder,
    out: &mut Vec<u8>,
) -> Result<(), MarshalError> {
    let mut w = Writer { out, order };
    put_value(&mut w, format, value, &Path::ROOT, None)
}

/// Marshals into a fresh buffer.
pub fn marshal_to_vec(format: &Format, value: &Value, order: ByteOrder) -> Result<Vec<u8>, MarshalError> {
    let mut out = Vec::new();
    marshal(format, value, order, &mut out)?;
    Ok(out)
}

fn int_in(path: &Path<'_>, v: i128, lo: i128, hi: i128, ty: &'static str) -> Result<i128, MarshalError> {
    if v < lo || v > hi {
        return Err(MarshalError::OutOfRange { path: path.to_string(), value: v, ty });
    }
    Ok(v)
}

fn put_prim(
    w: &mut Writer<'_>,
    p: Prim,
    fmt: &Format,
    v: &Value,
    path: &Path<'_>,
) -> Result<(), MarshalError> {
    let signed = |v: &Value| match v {
        Value::Int(x) => Some(i128::from(*x)),
        Value::UInt(x) => Some(i128::from(*x)),
        _ => None,
    };
    match (p, v) {
        (Prim::Int, _) | (Prim::Short, _) | (Prim::Long, _) | (Prim::Byte, _) if signed(v).is_some() => {
            let x = signed(v).unwrap_or_default();
            match p {
                Prim::Int => put_num!(w, int_in(path, x, i32::MIN.into(), i32::MAX.into(), "int")? as i32),
                Prim::Short => {
                    put_num!(w, int_in(path, x, i16::MIN.into(), i16::MAX.into(), "short")? as i16)
                }
                Prim::Long => put_num!(w, int_in(path, x, i64::MIN.into(), i64::MAX.into(), "long")? as i64),
                _ => put_num!(w, int_in(path, x, i8::MIN.into(), i8::MAX.into(), "byte")? as i8),
            }
        }
        (Prim::UInt, _) | (Prim::UShort, _) | (Prim::ULong, _) | (Prim::UByte, _) if signed(v).is_some() => {
            let x = signed(v).unwrap_or_default();
            match p {
                Prim::UInt => put_num!(w, int_in(path, x, 0, u32::MAX.into(), "uint")? as u32),
                Prim::UShort => put_num!(w, int_in(path, x, 0, u16::MAX.into(), "ushort")? as u16),
                Prim::ULong => put_num!(w, int_in(path, x, 0, u64::MAX.into(), "ulong")? as u64),
                _ => put_num!(w, int_in(path, x, 0, u8::MAX.into(), "ubyte")? as u8),
            }
        }
        (Prim::Char, Value::Char(c)) => w.out.push(*c),
        (Prim::Boolean, Value::Bool(b)) => put_num!(w, i32::from(*b)),
        (Prim::Float, Value::Float(x)) => put_num!(w, x.to_bits()),
        (Prim::Double, Value::Double(x)) => put_num!(w, x.to_bits()),
        (Prim::String, Value::String(s)) => {
            let len = i32::try_from(s.len()).map_err(|_| MarshalError::BadLength {
                path: path.to_string(),
                offset: w.out.len(),
                length: s.len() as i64,
            })?;
            put_num!(w, len);
            if s.is_empty() {
                w.out.push(b'Z');
            } else {
                w.out.extend_from_slice(s.as_bytes());
            }
        }
        _ => return Err(mismatch(path, fmt, v)),
    }
    Ok(())
}

fn put_value(
    w: &mut Writer<'_>,
    fmt: &Format,
    v: &Value,
    path: &Path<'_>,
    siblings: Option<&[Value]>,
) -> Result<(), MarshalError> {
    match fmt {
        Format::Prim(p) => put_prim(w, *p, fmt, v, path),
        Format::Enum { max, .. } => match v {
            Value::Enum(e) if *e <= *max => {
                put_num!(w, *e as i32);
                Ok(())
            }
            Value::Enum(e) => {
                Err(MarshalError::EnumRange { path: path.to_string(), value: i64::from(*e), max: *max })
            }
            _ => Err(mismatch(path, fmt, v)),
        },
        Format::Struct(fs) => match v {
            Value::Struct(vs) if vs.len() == fs.len() => {
                for (i, (f, x)) in fs.iter().zip(vs).enumerate() {
                    put_value(w, f, x, &path.child(Seg::Field(i)), Some(vs))?;
                }
                Ok(())
            }
            _ => Err(mismatch(path, fmt, v)),
        },
        Format::Pointer(inner) => match v {
            Value::Null => {
                w.out.push(0);
                Ok(())
            }
            Value::Pointer(x) => {
                w.out.push(b'Z');
                put_value(w, inner, x, &path.child(Seg::Deref), None)
            }
            _ => Err(mismatch(path, fmt, v)),
        },
        Format::FixedArray { elem, dims } => {
            let want = dims.iter().fold(1usize, |a, d| a.saturating_mul(*d as usize));
            put_array(w, fmt, elem, v, want, path)
        }
        Format::VarArray { elem, fields } => {
            let mut want: i128 = 1;
            for k in fields {
                let n = siblings
                    .and_then(|s| s.get((*k as usize).wrapping_sub(1)))
                    .and_then(Value::as_count)
                    .ok_or_else(|| mismatch(path, fmt, v))?;
                want = want.saturating_mul(n);
            }
            let want = usize::try_from(want).map_err(|_| MarshalError::BadLength {
                path: path.to_string(),
                offset: w.out.len(),
                length: want.clamp(i64::MIN.into(), i64::MAX.into()) as i64,
            })?;
            let count = i32::try_from(want).map_err(|_| MarshalError::BadLength {
                path: path.to_string(),
                offset: w.out.len(),
                length: want as i64,
            })?;
            put_num!(w, count);
            put_array(w, fmt, elem, v, want, path)
        }
    }
}

fn put_array(
    w: &mut Writer<'_>,
    fmt: &Format,
    elem: &Format,
    v: &Value,
    want: usize,
    path: &Path<'_>,
) -> Result<(), MarshalError> {
    let Value::Array(items) = v else { return Err(mismatch(path, fmt, v)) };
    if items.len() != want {
        return Err(MarshalError::ArrayLength { path: path.to_string(), expected: want, found: items.len() });
    }
    for (i, x) in items.iter().enumerate() {
        put_value(w, elem, x, &path.child(Seg::Index(i)), None)?;
    }
    Ok(())
}

struct Reader<'b> {
    bytes: &'b [u8],
    pos: usize,
    order: ByteOrder,
}

macro_rules! get_num {
    ($r:expr, $t:ty, $path:expr) => {{
        const N: usize = std::mem::size_of::<$t>();
        let mut b = [0u8; N];
        b.copy_from_slice($r.take(N, $path)?);
        match $r.order {
            ByteOrder::Big => <$t>::from_be_bytes(b),
            ByteOrder::Little => <$t>::from_le_bytes(b),
        }
    }};
}

impl<'b> Reader<'b> {
    fn take(&mut self, n: usize, path: &Path<'_>) -> Result<&'b [u8], MarshalError> {
        let available = self.bytes.len() - self.pos;
        if n > available {
            return Err(MarshalError::Truncated {
                path: path.to_string(),
                offset: self.pos,
                needed: n,
                available,
            });
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
}

/// Unmarshals exactly one value of `format` from `bytes`; leftover bytes are an error
/// because they mean sender and receiver disagree on the format.
pub fn unmarshal(format: &Format, bytes: &[u8], order: ByteOrder) -> Result<Value, MarshalError> {
    let (v, used) = unmarshal_prefix(format, bytes, order)?;
    if used != bytes.len() {
        return Err(MarshalError::Trailing { trailing: bytes.len() - used });
    }
    Ok(v)
}

/// Unmarshals one value from the front of `bytes`, returning it and the bytes used.
pub fn unmarshal_prefix(
    format: &Format,
    bytes: &[u8],
    order: ByteOrder,
) -> Result<(Value, usize), MarshalError> {
    let mut r = Reader { bytes, pos: 0, order };
    let v = get_value(&mut r, format, &Path::ROOT)?;
    Ok((v, r.pos))
}

fn get_prim(r: &mut Reader<'_>, p: Prim, path: &Path<'_>) -> Result<Value, MarshalError> {
    Ok(match p {
        Prim::Int => Value::Int(get_num!(r, i32, path).into()),
        Prim::Short => Value::Int(get_num!(r, i16, path).into()),
        Prim::Long => Value::Int(get_num!(r, i64, path)),
        Prim::Byte => Value::Int(get_num!(r, i8, path).into()),
        Prim::UInt => Value::UInt(get_num!(r, u32, path).into()),
        Prim::UShort => Value::UInt(get_num!(r, u16, path).into()),
        Prim::ULong => Value::UInt(get_num!(r, u64, path)),
        Prim::UByte => Value::UInt(get_num!(r, u8, path).into()),
        Prim::Char => Value::Char(get_num!(r, u8, path)),
        Prim::Boolean => Value::Bool(get_num!(r, i32, path) != 0),
        Prim::Float => Value::Float(f32::from_bits(get_num!(r, u32, path))),
        Prim::Double => Value::Double(f64::from_bits(get_num!(r, u64, path))),
        Prim::String => {
            let offset = r.pos;
            let len = get_num!(r, i32, path);
            let len = usize::try_from(len).map_err(|_| MarshalError::BadLength {
                path: path.to_string(),
                offset,
                length: i64::from(len),
            })?;
            if len == 0 {
                // The empty string carries one filler byte ('Z'; a NULL char* sends 0).
                r.take(1, path)?;
                Value::String(String::new())
            } else {
                let bytes = r.take(len, path)?;
                let s = std::str::from_utf8(bytes)
                    .map_err(|_| MarshalError::NotUtf8 { path: path.to_string() })?;
                Value::String(s.to_string())
            }
        }
        Prim::Format => {
            return Err(MarshalError::Mismatch {
                path: path.to_string(),
                expected: "format".into(),
                found: "format values are only read by central's own code".into(),
            });
        }
    })
}

fn get_value(r: &mut Reader<'_>, fmt: &Format, path: &Path<'_>) -> Result<Value, MarshalError> {
    match fmt {
        Format::Prim(p) => get_prim(r, *p, path),
        Format::Enum { max, .. } => {
            let e = get_num!(r, i32, path);
            match u32::try_from(e) {
                Ok(e) if e <= *max => Ok(Value::Enum(e)),
                _ => Err(MarshalError::EnumRange { path: path.to_string(), value: i64::from(e), max: *max }),
            }
        }
        Format::Struct(fs) => {
            let mut vs = Vec::with_capacity(fs.len());
            for (i, f) in fs.iter().enumerate() {
                let p = path.child(Seg::Field(i));
                let v = match f {
                    Format::VarArray { elem, fields } => get_var_array(r, elem, fields, &vs, &p)?,
                    _ => get_value(r, f, &p)?,
                };
                vs.push(v);
            }
            Ok(Value::Struct(vs))
        }
        Format::Pointer(inner) => {
            let offset = r.pos;
            match get_num!(r, u8, path) {
                0 => Ok(Value::Null),
                b'Z' => Ok(Value::Pointer(Box::new(get_value(r, inner, &path.child(Seg::Deref))?))),
                flag => Err(MarshalError::BadPointerFlag { path: path.to_string(), offset, flag }),
            }
        }
        Format::FixedArray { elem, dims } => {
            let n = dims.iter().fold(1usize, |a, d| a.saturating_mul(*d as usize));
            get_items(r, elem, n, path)
        }
        // The parser only accepts variable arrays inside structs, which are handled above.
        Format::VarArray { .. } => Err(MarshalError::Mismatch {
            path: path.to_string(),
            expected: fmt.to_string(),
            found: "a variable array outside a struct".into(),
        }),
    }
}

fn get_var_array(
    r: &mut Reader<'_>,
    elem: &Format,
    fields: &[u32],
    earlier: &[Value],
    path: &Path<'_>,
) -> Result<Value, MarshalError> {
    let offset = r.pos;
    let count = get_num!(r, i32, path);
    let mut want: i128 = 1;
    for k in fields {
        want = want.saturating_mul(
            earlier.get((*k as usize).wrapping_sub(1)).and_then(Value::as_count).unwrap_or(-1),
        );
    }
    if i128::from(count) != want || count < 0 {
        return Err(MarshalError::BadLength { path: path.to_string(), offset, length: i64::from(count) });
    }
    get_items(r, elem, count as usize, path)
}

fn get_items(r: &mut Reader<'_>, elem: &Format, n: usize, path: &Path<'_>) -> Result<Value, MarshalError> {
    // Refuse counts the remaining bytes cannot possibly hold before allocating for them.
    // Every parsed format takes at least one byte per element, so this bounds the work.
    let min = elem.min_wire_size().max(1) as u128;
    let left = (r.bytes.len() - r.pos) as u128;
    if (n as u128) * min > left {
        return Err(MarshalError::Truncated {
            path: path.to_string(),
            offset: r.pos,
            needed: (n as u128 * min).min(usize::MAX as u128) as usize,
            available: left as usize,
        });
    }
    let mut items = Vec::with_capacity(n.min(1 << 16));
    for i in 0..n {
        items.push(get_value(r, elem, &path.child(Seg::Index(i)))?);
    }
    Ok(Value::Array(items))
}

/// Checks that `bytes` hold exactly one value of `format`, with the errors
/// [`unmarshal`] would give, but without building the value: central validates every
/// routed body this way and forwards the bytes untouched.
pub fn check(format: &Format, bytes: &[u8], order: ByteOrder) -> Result<(), MarshalError> {
    let mut r = Reader { bytes, pos: 0, order };
    skip_value(&mut r, format, &Path::ROOT)?;
    if r.pos != bytes.len() {
        return Err(MarshalError::Trailing { trailing: bytes.len() - r.pos });
    }
    Ok(())
}

fn skip_prim(r: &mut Reader<'_>, p: Prim, path: &Path<'_>) -> Result<(), MarshalError> {
    match (p, p.wire_size()) {
        (Prim::String, _) => {
            let offset = r.pos;
            let len = get_num!(r, i32, path);
            let len = usize::try_from(len).map_err(|_| MarshalError::BadLength {
                path: path.to_string(),
                offset,
                length: i64::from(len),
            })?;
            if len == 0 {
                r.take(1, path)?;
            } else {
                std::str::from_utf8(r.take(len, path)?)
                    .map_err(|_| MarshalError::NotUtf8 { path: path.to_string() })?;
            }
            Ok(())
        }
        (Prim::Format, _) | (_, None) => get_prim(r, p, path).map(drop),
        (_, Some(n)) => r.take(n, path).map(drop),
    }
}

fn skip_value(r: &mut Reader<'_>, fmt: &Format, path: &Path<'_>) -> Result<(), MarshalError> {
    match fmt {
        Format::Prim(p) => skip_prim(r, *p, path),
        Format::Struct(fs) if fs.iter().any(|f| matches!(f, Format::VarArray { .. })) => {
            // Variable arrays take their lengths from earlier fields' values: read those.
            get_value(r, fmt, path).map(drop)
        }
        Format::Struct(fs) => {
            for (i, f) in fs.iter().enumerate() {
                skip_value(r, f, &path.child(Seg::Field(i)))?;
            }
            Ok(())
        }
        Format::Pointer(inner) => {
            let offset = r.pos;
            match get_num!(r, u8, path) {
                0 => Ok(()),
                b'Z' => skip_value(r, inner, &path.child(Seg::Deref)),
                flag => Err(MarshalError::BadPointerFlag { path: path.to_string(), offset, flag }),
            }
        }
        Format::FixedArray { elem, dims } => {
            let n = dims.iter().fold(1usize, |a, d| a.saturating_mul(*d as usize));
            let min = elem.min_wire_size().max(1) as u128;
            let left = (r.bytes.len() - r.pos) as u128;
            if (n as u128) * min > left {
                return Err(MarshalError::Truncated {
                    path: path.to_string(),
                    offset: r.pos,
                    needed: (n as u128 * min).min(usize::MAX as u128) as usize,
                    available: left as usize,
                });
            }
            for i in 0..n {
                skip_value(r, elem, &path.child(Seg::Index(i)))?;
            }
            Ok(())
        }
        Format::Enum { .. } | Format::VarArray { .. } => get_value(r, fmt, path).map(drop),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::format::parse_format;

    fn hex(b: &[u8]) -> String {
        b.iter().map(|x| format!("{x:02x}")).collect()
    }

    #[test]
    fn captured_bulk_payload() {
        // Inner payload of the captured BULK broadcast {int 1, double 1.0, "hello-uav"}.
        let f = parse_format("{int, double, string}").unwrap();
        let v = Value::Struct(vec![Value::Int(1), Value::Double(1.0), Value::String("hello-uav".into())]);
        let b = marshal_to_vec(&f, &v, ByteOrder::Little).unwrap();
        assert_eq!(hex(&b), "01000000000000000000f03f0900000068656c6c6f2d756176");
        assert_eq!(unmarshal(&f, &b, ByteOrder::Little).unwrap(), v);
    }

    #[test]
    fn captured_broadcast_var_with_empty_strings() {
        // V_watch_X_IPC_BROADCAST_MSG_VAR body sent to c2 after c1 left.
        let f = parse_format("{int, int, <string:2>}").unwrap();
        let names = ["V_watch_X_IPC_BROADCAST_MSG_VAR", "", "", ""];
        let v = Value::Struct(vec![
            Value::Int(1),
            Value::Int(4),
            Value::Array(names.iter().map(|s| Value::String(s.to_string())).collect()),
        ]);
        let b = marshal_to_vec(&f, &v, ByteOrder::Little).unwrap();
        assert_eq!(
            hex(&b),
            "0100000004000000040000001f000000565f77617463685f585f4950435f42524f4144434153545f4d53475f564152000000005a000000005a000000005a"
        );
    }

    #[test]
    fn big_endian_and_pointers() {
        let f = parse_format("{*int, *double, ushort}").unwrap();
        let v = Value::Struct(vec![Value::Pointer(Box::new(Value::Int(-2))), Value::Null, Value::UInt(258)]);
        let b = marshal_to_vec(&f, &v, ByteOrder::Big).unwrap();
        assert_eq!(hex(&b), "5afffffffe000102");
        assert_eq!(unmarshal(&f, &b, ByteOrder::Big).unwrap(), v);
        assert!(matches!(
            unmarshal(&f, &[7], ByteOrder::Big),
            Err(MarshalError::BadPointerFlag { flag: 7, .. })
        ));
    }

    #[test]
    fn mismatches_are_typed_and_located() {
        let f = parse_format("{int, {double, string}}").unwrap();
        let v = Value::Struct(vec![Value::Int(1), Value::Struct(vec![Value::Double(1.0), Value::Int(3)])]);
        let e = marshal_to_vec(&f, &v, ByteOrder::Little).unwrap_err();
        assert!(matches!(&e, MarshalError::Mismatch { path, .. } if path == "$.1.1"), "{e}");
        let e = marshal_to_vec(&parse_format("short").unwrap(), &Value::Int(70000), ByteOrder::Little)
            .unwrap_err();
        assert!(matches!(e, MarshalError::OutOfRange { ty: "short", .. }));
        let f = parse_format("{int, <double:1>}").unwrap();
        let v = Value::Struct(vec![Value::Int(2), Value::Array(vec![Value::Double(0.0)])]);
        assert!(matches!(
            marshal_to_vec(&f, &v, ByteOrder::Little),
            Err(MarshalError::ArrayLength { expected: 2, found: 1, .. })
        ));
    }

    #[test]
    fn absurd_var_array_count_is_rejected_without_allocating() {
        let f = parse_format("{int, <double:1>}").unwrap();
        let mut b = Vec::new();
        b.extend_from_slice(&i32::MAX.to_le_bytes());
        b.extend_from_slice(&i32::MAX.to_le_bytes());
        assert!(matches!(unmarshal(&f, &b, ByteOrder::Little), Err(MarshalError::Truncated { .. })));
        let mut b = Vec::new();
        b.extend_from_slice(&3i32.to_le_bytes());
        b.extend_from_slice(&2i32.to_le_bytes());
        assert!(matches!(
            unmarshal(&f, &b, ByteOrder::Little),
            Err(MarshalError::BadLength { length: 2, .. })
        ));
    }
}
