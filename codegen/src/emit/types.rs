//! The `types` module: one Rust type per FOM datatype, plus `types::codec` with an
//! `encode_X`/`decode_X` pair for every datatype (aliases such as `pub type Foo = i32;`
//! cannot implement a trait, so the functions are what the rest of the output calls).
//!
//! Alignment is never precomputed as a layout: every function aligns itself to its
//! datatype's boundary at the current position, which is what makes records holding
//! strings or arrays encode right (fom-encoding.md §2.3).

use std::collections::BTreeSet;
use std::fmt::Write as _;

use cb3a_fom::{DataType, EnumeratedData};

use super::{Ctx, RT, doc, variant};
use crate::shape::{MAX_ARRAY_LEN, Num, Shape};

pub fn emit(ctx: &Ctx<'_>, out: &mut String) {
    for (i, dt) in ctx.model.datatypes.iter().enumerate() {
        definition(ctx, i, dt, out);
    }
    let _ = writeln!(out, "    /// Encode and decode functions for every datatype, aliases included.");
    let _ = writeln!(out, "    pub mod codec {{");
    for (i, dt) in ctx.model.datatypes.iter().enumerate() {
        functions(ctx, i, dt, out);
    }
    out.push_str("    }\n");
}

pub(super) fn shape<'a>(ctx: &Ctx<'a>, i: usize) -> &'a Shape {
    static OPAQUE: Shape = Shape::Opaque { why: String::new() };
    ctx.shapes.shapes.get(i).unwrap_or(&OPAQUE)
}

pub(super) fn boundary(ctx: &Ctx<'_>, i: usize) -> usize {
    ctx.shapes.boundary.get(i).copied().unwrap_or(1)
}

/// The Rust type of datatype `i` inside the `types` module.
fn rust_type(ctx: &Ctx<'_>, i: usize) -> String {
    match shape(ctx, i) {
        Shape::Num(n) => n.rust.to_string(),
        Shape::RawBasic { bytes } => format!("[u8; {bytes}]"),
        Shape::Alias(t) => ctx.type_ident(*t).to_string(),
        Shape::Bool(_) => "bool".to_string(),
        Shape::AsciiString | Shape::UnicodeString => "::std::string::String".to_string(),
        Shape::Bytes => "::std::vec::Vec<u8>".to_string(),
        Shape::FixedBytes { n } if *n <= MAX_ARRAY_LEN => format!("[u8; {n}]"),
        Shape::FixedBytes { .. } => "::std::vec::Vec<u8>".to_string(),
        Shape::FixedArray { elem, n } if *n <= MAX_ARRAY_LEN => format!("[{}; {n}]", ctx.type_ident(*elem)),
        Shape::FixedArray { elem, .. } | Shape::VarArray { elem } => {
            format!("::std::vec::Vec<{}>", ctx.type_ident(*elem))
        }
        Shape::Enum(_)
        | Shape::Record
        | Shape::Variant { .. }
        | Shape::Opaque { .. }
        | Shape::NullTerminated
        | Shape::PaddingTo(_) => ctx.type_ident(i).to_string(),
    }
}

fn definition(ctx: &Ctx<'_>, i: usize, dt: &DataType, out: &mut String) {
    let id = ctx.type_ident(i);
    let semantics = match dt {
        DataType::Basic(b) => b.interpretation.as_str(),
        DataType::Simple(s) => &s.semantics,
        DataType::Enumerated(e) => &e.semantics,
        DataType::Array(a) => &a.semantics,
        DataType::FixedRecord(r) => &r.semantics,
        DataType::VariantRecord(v) => &v.semantics,
    };
    let mut heading = format!("{} ({})", dt.name(), dt.table());
    match shape(ctx, i) {
        Shape::Opaque { why } => heading.push_str(&format!(
            "\nOpaque: {why}. The value's bytes as received (after alignment), for a hand-written codec."
        )),
        Shape::NullTerminated => heading.push_str("\nThe octets before the zero terminator."),
        Shape::PaddingTo(b) => heading.push_str(&format!("\nZero octets up to the next {b}-octet boundary.")),
        _ => {}
    }
    doc(out, "    ", &heading, semantics, ctx.docs);
    let b = boundary(ctx, i);
    match (shape(ctx, i), dt) {
        (Shape::Record, DataType::FixedRecord(r)) => {
            let _ = writeln!(out, "    #[derive(Debug, Clone, PartialEq, Default)]");
            let _ = writeln!(out, "    pub struct {id} {{");
            let fields = ctx.names.members.get(i).map(Vec::as_slice).unwrap_or_default();
            for (f, fid) in r.fields.iter().zip(fields) {
                doc(out, "        ", &format!("{} ({})", f.name, f.datatype), &f.semantics, ctx.docs);
                let ty = match ctx.type_index(&f.datatype) {
                    Some(t) => ctx.type_ident(t).to_string(),
                    None => "::std::vec::Vec<u8>".to_string(),
                };
                let _ = writeln!(out, "        pub {fid}: {ty},");
            }
            out.push_str("    }\n");
        }
        (Shape::Enum(n), DataType::Enumerated(e)) => enumeration(ctx, i, e, *n, out),
        (Shape::Variant { .. }, DataType::VariantRecord(v)) => variant::definition(ctx, i, v, out),
        (Shape::Opaque { .. } | Shape::NullTerminated, _) => {
            let _ = writeln!(out, "    #[derive(Debug, Clone, PartialEq, Eq, Default)]");
            let _ = writeln!(out, "    pub struct {id}(pub ::std::vec::Vec<u8>);");
        }
        (Shape::PaddingTo(_), _) => {
            let _ = writeln!(out, "    #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]");
            let _ = writeln!(out, "    pub struct {id};");
        }
        _ => {
            let _ = writeln!(out, "    pub type {id} = {};", rust_type(ctx, i));
            return;
        }
    }
    let _ = writeln!(
        out,
        "    impl {RT}::HlaCodec for {id} {{\n        const OCTET_BOUNDARY: usize = {b};\n        \
         fn encode_into(&self, enc: &mut {RT}::Encoder) {{ codec::encode_{id}(self, enc) }}\n        \
         fn decode_from(dec: &mut {RT}::Decoder<'_>) -> ::core::result::Result<Self, {RT}::DecodeError> {{ \
         codec::decode_{id}(dec) }}\n    }}"
    );
}

/// Enumerator values that fit the representation, first declaration winning a value.
pub(super) fn enum_values(e: &EnumeratedData, n: Num) -> Vec<Vec<i64>> {
    let (lo, hi) = range(n);
    let mut seen = BTreeSet::new();
    e.enumerators
        .iter()
        .map(|x| {
            x.values
                .iter()
                .copied()
                .filter(|v| (lo..=hi).contains(&i128::from(*v)) && seen.insert(*v))
                .collect()
        })
        .collect()
}

fn range(n: Num) -> (i128, i128) {
    let bits = n.bytes as u32 * 8;
    if n.rust.starts_with('i') {
        (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1)
    } else {
        (0, (1i128 << bits) - 1)
    }
}

fn enumeration(ctx: &Ctx<'_>, i: usize, e: &EnumeratedData, n: Num, out: &mut String) {
    let id = ctx.type_ident(i);
    let raw = n.rust;
    let variants = ctx.names.members.get(i).map(Vec::as_slice).unwrap_or_default();
    let values = enum_values(e, n);
    // An enumerator whose every value is out of range or taken cannot be encoded.
    let live: Vec<(&str, &str, i64)> = e
        .enumerators
        .iter()
        .zip(variants)
        .zip(&values)
        .filter_map(|((x, v), vals)| vals.first().map(|first| (x.name.as_str(), v.as_str(), *first)))
        .collect();
    let _ = writeln!(out, "    #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]");
    let _ = writeln!(out, "    pub enum {id} {{");
    for (fom, v, value) in &live {
        let _ = writeln!(out, "        #[doc = {:?}]", format!("```text\n{fom} = {value}\n```"));
        let _ = writeln!(out, "        {v},");
    }
    let _ = writeln!(out, "        /// A value the FOM does not name (kept, so it is sent back unchanged).");
    let _ = writeln!(out, "        Unknown({raw}),");
    out.push_str("    }\n");
    let default = live.first().map_or_else(|| "Unknown(0)".to_string(), |(_, v, _)| (*v).to_string());
    let _ = writeln!(
        out,
        "    impl ::core::default::Default for {id} {{\n        fn default() -> Self {{ Self::{default} }}\n    }}"
    );
    let _ = writeln!(out, "    impl {id} {{");
    let _ = writeln!(out, "        /// The value on the wire.");
    let _ = writeln!(out, "        pub const fn to_raw(self) -> {raw} {{\n            match self {{");
    for (_, v, value) in &live {
        let _ = writeln!(out, "                Self::{v} => {value},");
    }
    let _ = writeln!(out, "                Self::Unknown(raw) => raw,\n            }}\n        }}");
    let _ = writeln!(
        out,
        "        /// The enumerator of a wire value; `Unknown` keeps values the FOM does not name."
    );
    let _ = writeln!(out, "        pub const fn from_raw(raw: {raw}) -> Self {{\n            match raw {{");
    let live_values = e.enumerators.iter().zip(variants).zip(&values).filter(|(_, vals)| !vals.is_empty());
    for ((_, v), vals) in live_values {
        let pats: Vec<String> = vals.iter().map(i64::to_string).collect();
        let _ = writeln!(out, "                {} => Self::{v},", pats.join(" | "));
    }
    let _ = writeln!(out, "                _ => Self::Unknown(raw),\n            }}\n        }}");
    let _ = writeln!(out, "        /// The enumerator's FOM name, `None` for `Unknown`.");
    let _ = writeln!(
        out,
        "        pub const fn fom_name(self) -> ::core::option::Option<&'static str> {{\n            match self {{"
    );
    for (fom, v, _) in &live {
        let _ = writeln!(out, "                Self::{v} => ::core::option::Option::Some({fom:?}),");
    }
    let _ = writeln!(
        out,
        "                Self::Unknown(_) => ::core::option::Option::None,\n            }}\n        }}"
    );
    out.push_str("    }\n");
    let _ = writeln!(
        out,
        "    impl ::core::convert::From<{raw}> for {id} {{\n        fn from(raw: {raw}) -> Self {{ Self::from_raw(raw) }}\n    }}\n    \
         impl ::core::convert::From<{id}> for {raw} {{\n        fn from(v: {id}) -> Self {{ v.to_raw() }}\n    }}"
    );
}

fn put(n: Num, val: &str) -> String {
    match n.rust {
        "u8" => format!("e.put_u8({val});"),
        "i8" => format!("e.put_bytes(&{val}.to_ne_bytes());"),
        r => format!("e.put_{r}_{}({val});", if n.big_endian { "be" } else { "le" }),
    }
}

fn get(n: Num) -> String {
    match n.rust {
        "u8" => "d.get_u8()".to_string(),
        "i8" => "d.get_u8().map(|b| i8::from_ne_bytes([b]))".to_string(),
        r => format!("d.get_{r}_{}()", if n.big_endian { "be" } else { "le" }),
    }
}

fn align_enc(b: usize) -> String {
    if b > 1 { format!("e.align({b}); ") } else { String::new() }
}

fn align_dec(b: usize) -> String {
    if b > 1 { format!("d.align({b})?; ") } else { String::new() }
}

fn functions(ctx: &Ctx<'_>, i: usize, dt: &DataType, out: &mut String) {
    let id = ctx.type_ident(i);
    let b = boundary(ctx, i);
    let (ae, ad) = (align_enc(b), align_dec(b));
    let (enc, dec): (String, String) = match (shape(ctx, i), dt) {
        (Shape::Num(n), _) => (format!("{ae}{}", put(*n, "*v")), format!("{ad}{}", get(*n))),
        (Shape::RawBasic { bytes }, _) => raw_bytes(*bytes as u64, &ae, &ad),
        (Shape::FixedBytes { n }, _) if *n <= MAX_ARRAY_LEN => raw_bytes(*n, "", ""),
        (Shape::FixedBytes { n }, _) => (
            format!("let mut b = v.clone(); b.resize({n}, 0); e.put_bytes(&b);"),
            format!("Ok(d.take({n})?.to_vec())"),
        ),
        (Shape::Alias(t), _) => {
            let t = ctx.type_ident(*t);
            (format!("encode_{t}(v, e)"), format!("decode_{t}(d)"))
        }
        (Shape::Bool(n), _) => (
            format!("{ae}{}", put(*n, &format!("{}::from(*v)", n.rust))),
            format!("{ad}Ok({}? != 0)", get(*n)),
        ),
        (Shape::AsciiString, _) => (
            format!("{RT}::support::encode_ascii_string(v, e)"),
            format!("{RT}::support::decode_ascii_string(d)"),
        ),
        (Shape::UnicodeString, _) => (
            format!("{RT}::support::encode_unicode_string(v, e)"),
            format!("{RT}::support::decode_unicode_string(d)"),
        ),
        (Shape::Bytes, _) => (
            "e.align(4); e.put_i32_be(i32::try_from(v.len()).unwrap_or(i32::MAX)); e.put_bytes(v);"
                .to_string(),
            "d.align(4)?; let n = d.get_count(1)?; Ok(d.take(n)?.to_vec())".to_string(),
        ),
        (Shape::FixedArray { elem, n }, _) => {
            let (eb, el) = (boundary(ctx, *elem), ctx.type_ident(*elem));
            if *n <= MAX_ARRAY_LEN {
                (
                    format!("{RT}::support::encode_fixed_array(v, {eb}, e, encode_{el})"),
                    format!(
                        "let items = {RT}::support::decode_fixed_array(d, {n}, {eb}, decode_{el})?; \
                         <[super::{el}; {n}]>::try_from(items).map_err(|_| {RT}::DecodeError::Invalid(\
                         ::std::string::String::from(\"fixed array length\")))"
                    ),
                )
            } else {
                (
                    format!(
                        "let dflt = <super::{el} as ::core::default::Default>::default(); \
                         for i in 0..{n}usize {{ e.align({eb}); encode_{el}(v.get(i).unwrap_or(&dflt), e); }}"
                    ),
                    format!("{RT}::support::decode_fixed_array(d, {n}, {eb}, decode_{el})"),
                )
            }
        }
        (Shape::VarArray { elem }, _) => {
            let (eb, el) = (boundary(ctx, *elem), ctx.type_ident(*elem));
            let min = ctx.shapes.min_size.get(*elem).copied().unwrap_or(0);
            (
                format!("{RT}::support::encode_variable_array(v, {eb}, e, encode_{el})"),
                format!("{RT}::support::decode_variable_array(d, {eb}, {min}, decode_{el})"),
            )
        }
        (Shape::Record, DataType::FixedRecord(r)) => record_fns(ctx, i, r, &ae, &ad),
        (Shape::NullTerminated, _) => (
            format!("{RT}::encode_null_terminated(&v.0, e)"),
            format!("{RT}::decode_null_terminated(d).map(super::{id})"),
        ),
        (Shape::PaddingTo(b), _) => {
            (format!("let _ = v; e.align({b});"), format!("d.align({b})?; Ok(super::{id})"))
        }
        (Shape::Enum(n), _) => {
            (format!("{ae}{}", put(*n, "v.to_raw()")), format!("{ad}{}.map(super::{id}::from_raw)", get(*n)))
        }
        (Shape::Variant { extendable }, DataType::VariantRecord(v)) => {
            variant::functions(ctx, i, v, *extendable, &ae, &ad)
        }
        _ => (format!("{ae}e.put_bytes(&v.0);"), format!("{ad}{RT}::decode_rest(d).map(super::{id})")),
    };
    // A recursive datatype counts its levels, so a value nested a hundred thousand deep is
    // an error instead of a stack overflow (the runtime's `Decoder::enter` bounds it).
    let dec = if ctx.shapes.recursive.get(i).copied().unwrap_or(false) {
        format!(
            "d.enter()?; let r = (|d: &mut {RT}::Decoder<'_>| -> ::core::result::Result<super::{id}, {RT}::DecodeError> {{ {dec} }})(d); d.leave(); r"
        )
    } else {
        dec
    };
    let _ = writeln!(
        out,
        "        pub fn encode_{id}(v: &super::{id}, e: &mut {RT}::Encoder) {{ {enc} }}\n        \
         pub fn decode_{id}(d: &mut {RT}::Decoder<'_>) -> ::core::result::Result<super::{id}, {RT}::DecodeError> {{ {dec} }}"
    );
}

fn raw_bytes(n: u64, ae: &str, ad: &str) -> (String, String) {
    (
        format!("{ae}e.put_bytes(v);"),
        format!("{ad}let s = d.take({n})?; let mut a = [0u8; {n}]; a.copy_from_slice(s); Ok(a)"),
    )
}

fn record_fns(
    ctx: &Ctx<'_>,
    i: usize,
    r: &cb3a_fom::FixedRecordData,
    ae: &str,
    ad: &str,
) -> (String, String) {
    let id = ctx.type_ident(i);
    let fields = ctx.names.members.get(i).map(Vec::as_slice).unwrap_or_default();
    let mut enc = ae.to_string();
    let mut dec = format!("{ad}Ok(super::{id} {{ ");
    for (f, fid) in r.fields.iter().zip(fields) {
        let (fe, fd) = match ctx.type_index(&f.datatype) {
            Some(t) => (format!("encode_{}", ctx.type_ident(t)), format!("decode_{}", ctx.type_ident(t))),
            None => (format!("{RT}::encode_rest"), format!("{RT}::decode_rest")),
        };
        let _ = write!(enc, "{fe}(&v.{fid}, e); ");
        let _ = write!(dec, "{fid}: {fd}(d)?, ");
    }
    if r.fields.is_empty() {
        // Nothing to read or write, and nothing to align: keep the parameters used.
        enc.push_str("let _ = (v, e);");
        dec.insert_str(0, "let _ = &d; ");
    }
    dec.push_str("})");
    (enc, dec)
}
