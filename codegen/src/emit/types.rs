//! The `types` module: one Rust type per FOM datatype, plus `types::codec` with an
//! `encode_X`/`decode_X` pair for every datatype (aliases such as `pub type Foo = i32;`
//! cannot implement a trait, so the functions are what the rest of the output calls).
//!
//! Alignment is never precomputed as a layout: every function aligns itself to its
//! datatype's boundary at the current position, which is what makes records holding
//! strings or arrays encode right (fom-encoding.md §2.3).

use std::collections::BTreeSet;
use std::fmt::Write as _;

use cb3a_fom::{DataType, EnumeratedData, EnumeratorSelector, VariantRecordData};

use super::{Ctx, RT, doc};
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

fn shape<'a>(ctx: &Ctx<'a>, i: usize) -> &'a Shape {
    static OPAQUE: Shape = Shape::Opaque { why: String::new() };
    ctx.shapes.shapes.get(i).unwrap_or(&OPAQUE)
}

fn boundary(ctx: &Ctx<'_>, i: usize) -> usize {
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
        (Shape::Variant { .. }, DataType::VariantRecord(v)) => variant_type(ctx, i, v, out),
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
fn enum_values(e: &EnumeratedData, n: Num) -> Vec<Vec<i64>> {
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

/// How one alternative of a variant record is represented.
struct Alt {
    ident: String,
    /// Datatype index of the value, `None` for `NA` (or an undeclared type: raw bytes).
    value: Option<Option<usize>>,
    /// The one enumerator (as a Rust path) selecting it, when the Rust variant can imply
    /// the discriminant; otherwise the variant carries the discriminant.
    implied: Option<String>,
    /// Wire values selecting it (first alternative wins a value); empty for HLAother.
    values: Vec<i64>,
    other: bool,
}

fn alternatives(ctx: &Ctx<'_>, i: usize, v: &VariantRecordData) -> Vec<Alt> {
    let disc = ctx.type_index(&v.discriminant_type);
    let disc_dt = disc.map(|d| ctx.shapes.resolve(d));
    let enumerated = match disc_dt.and_then(|d| ctx.model.datatypes.get(d)) {
        Some(DataType::Enumerated(e)) => Some(e),
        _ => None,
    };
    let disc_shape = disc_dt.map(|d| shape(ctx, d).clone());
    let disc_values: Vec<Vec<i64>> = match (enumerated, &disc_shape) {
        (Some(e), Some(Shape::Enum(n) | Shape::Bool(n))) => enum_values(e, *n),
        _ => Vec::new(),
    };
    let idents = ctx.names.members.get(i).map(Vec::as_slice).unwrap_or_default();
    let mut taken = BTreeSet::new();
    let mut out = Vec::new();
    for (a, ident) in v.alternatives.iter().zip(idents) {
        let mut values = Vec::new();
        let mut other = false;
        for sel in &a.selectors {
            let position =
                |name: &str| enumerated.and_then(|e| e.enumerators.iter().position(|x| x.name == name));
            match sel {
                EnumeratorSelector::Name(name) => match position(name) {
                    Some(p) => values.extend(disc_values.get(p).into_iter().flatten().copied()),
                    None => values.extend(name.trim().parse::<i64>().ok()),
                },
                EnumeratorSelector::Range(first, last) => {
                    if let (Some(p), Some(q)) = (position(first), position(last)) {
                        let run = disc_values.get(p.min(q)..=p.max(q)).unwrap_or_default();
                        values.extend(run.iter().flatten().copied());
                    }
                }
                EnumeratorSelector::Other => other = true,
            }
        }
        values.retain(|x| taken.insert(*x));
        let disc_id = disc.map(|d| ctx.type_ident(d)).unwrap_or_default();
        let implied = match (&a.selectors[..], &disc_shape, enumerated) {
            ([EnumeratorSelector::Name(name)], Some(Shape::Enum(_)), Some(e)) if !other => e
                .enumerators
                .iter()
                .position(|x| &x.name == name)
                .filter(|&p| disc_values.get(p).is_some_and(|vals| !vals.is_empty()))
                .and_then(|p| {
                    ctx.names.members.get(ctx.shapes.resolve(disc.unwrap_or(0))).and_then(|m| m.get(p))
                })
                .map(|variant| format!("super::{disc_id}::{variant}")),
            ([EnumeratorSelector::Name(name)], Some(Shape::Bool(_)), Some(e)) if !other => e
                .enumerators
                .iter()
                .position(|x| &x.name == name)
                .and_then(|p| disc_values.get(p).and_then(|vals| vals.first()))
                .map(|&raw| (raw != 0).to_string()),
            _ => None,
        };
        out.push(Alt {
            ident: ident.clone(),
            value: a.datatype.as_deref().map(|d| ctx.type_index(d)),
            implied,
            values,
            other,
        });
    }
    out
}

fn variant_type(ctx: &Ctx<'_>, i: usize, v: &VariantRecordData, out: &mut String) {
    let id = ctx.type_ident(i);
    let disc =
        ctx.type_index(&v.discriminant_type).map(|d| ctx.type_ident(d).to_string()).unwrap_or_default();
    let alts = alternatives(ctx, i, v);
    let _ = writeln!(out, "    #[derive(Debug, Clone, PartialEq)]");
    let _ = writeln!(out, "    pub enum {id} {{");
    for (alt, a) in alts.iter().zip(&v.alternatives) {
        doc(
            out,
            "        ",
            &format!("{} ({})", a.name, a.datatype.as_deref().unwrap_or("NA")),
            &a.semantics,
            ctx.docs,
        );
        let ty =
            alt.value.map(|t| t.map_or("::std::vec::Vec<u8>".to_string(), |t| ctx.type_ident(t).to_string()));
        let fields = match (&alt.implied, ty) {
            (Some(_), None) => String::new(),
            (Some(_), Some(ty)) => format!("({ty})"),
            (None, None) => format!("({disc})"),
            (None, Some(ty)) => format!("({disc}, {ty})"),
        };
        let _ = writeln!(out, "        {}{fields},", alt.ident);
    }
    if !alts.iter().any(|a| a.other) {
        let _ = writeln!(
            out,
            "        /// A discriminant no alternative names, with the bytes that followed it."
        );
        let _ = writeln!(out, "        Unknown({disc}, ::std::vec::Vec<u8>),");
    }
    out.push_str("    }\n");
    // Default: the first alternative that is not HLAother, with a default value.
    let first = alts.iter().find(|a| !a.other).or(alts.first());
    let dflt = "::core::default::Default::default()";
    let default = match first {
        Some(a) => {
            let disc_value = a.values.first().map_or(dflt.to_string(), |&x| disc_literal(ctx, v, &disc, x));
            match (&a.implied, a.value) {
                (Some(_), None) => a.ident.clone(),
                (Some(_), Some(_)) => format!("{}({dflt})", a.ident),
                (None, None) => format!("{}({disc_value})", a.ident),
                (None, Some(_)) => format!("{}({disc_value}, {dflt})", a.ident),
            }
        }
        None => format!("Unknown({dflt}, ::std::vec::Vec::new())"),
    };
    let _ = writeln!(
        out,
        "    impl ::core::default::Default for {id} {{\n        fn default() -> Self {{ Self::{default} }}\n    }}"
    );
}

/// A discriminant value as a Rust expression of the discriminant's type.
fn disc_literal(ctx: &Ctx<'_>, v: &VariantRecordData, disc: &str, raw: i64) -> String {
    let d = ctx.type_index(&v.discriminant_type).map(|d| ctx.shapes.resolve(d));
    match d.map(|d| shape(ctx, d)) {
        Some(Shape::Enum(_)) => format!("{disc}::from_raw({raw})"),
        Some(Shape::Bool(_)) => (raw != 0).to_string(),
        _ => raw.to_string(),
    }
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
            variant_fns(ctx, i, v, *extendable, &ae, &ad)
        }
        _ => (format!("{ae}e.put_bytes(&v.0);"), format!("{ad}{RT}::decode_rest(d).map(super::{id})")),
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

/// The discriminant as an `i64`, to match against the FOM's values.
fn raw_of(ctx: &Ctx<'_>, v: &VariantRecordData) -> String {
    let d = ctx.type_index(&v.discriminant_type).map(|d| ctx.shapes.resolve(d));
    match d.map(|d| shape(ctx, d)) {
        Some(Shape::Enum(n)) if n.rust == "u64" => {
            "i64::from_ne_bytes(disc.to_raw().to_ne_bytes())".to_string()
        }
        Some(Shape::Enum(_)) => "i64::from(disc.to_raw())".to_string(),
        Some(Shape::Num(n)) if n.rust == "u64" => "i64::from_ne_bytes(disc.to_ne_bytes())".to_string(),
        _ => "i64::from(disc)".to_string(),
    }
}

fn variant_fns(
    ctx: &Ctx<'_>,
    i: usize,
    v: &VariantRecordData,
    extendable: bool,
    ae: &str,
    ad: &str,
) -> (String, String) {
    let id = ctx.type_ident(i);
    let disc =
        ctx.type_index(&v.discriminant_type).map(|d| ctx.type_ident(d).to_string()).unwrap_or_default();
    let ab = ctx.shapes.variant_alternatives_boundary(ctx.model, i);
    let alts = alternatives(ctx, i, v);
    let fns = |t: Option<usize>| match t {
        Some(t) => (format!("encode_{}", ctx.type_ident(t)), format!("decode_{}", ctx.type_ident(t))),
        None => (format!("{RT}::encode_rest"), format!("{RT}::decode_rest")),
    };
    let mut enc = format!("{ae}match v {{ ");
    for a in &alts {
        let (pattern, disc_expr) = match (&a.implied, a.value) {
            (Some(k), None) => (a.ident.clone(), format!("&{k}")),
            (Some(k), Some(_)) => (format!("{}(x)", a.ident), format!("&{k}")),
            (None, None) => (format!("{}(disc)", a.ident), "disc".to_string()),
            (None, Some(_)) => (format!("{}(disc, x)", a.ident), "disc".to_string()),
        };
        let body = match (a.value, extendable) {
            (None, false) => String::new(),
            (None, true) => format!("{RT}::encode_extendable_body(&[], {ab}, e);"),
            (Some(t), false) => format!("e.align({ab}); {}(x, e);", fns(t).0),
            (Some(t), true) => {
                format!("{RT}::encode_extendable_body(&{RT}::encode_value(x, {}), {ab}, e);", fns(t).0)
            }
        };
        let _ = write!(enc, "super::{id}::{pattern} => {{ encode_{disc}({disc_expr}, e); {body} }} ");
    }
    let has_other = alts.iter().any(|a| a.other);
    if !has_other {
        let body = if extendable {
            format!("{RT}::encode_extendable_body(raw, {ab}, e);")
        } else {
            "e.put_bytes(raw);".to_string()
        };
        let _ = write!(enc, "super::{id}::Unknown(disc, raw) => {{ encode_{disc}(disc, e); {body} }} ");
    }
    enc.push('}');

    let mut dec = format!("{ad}let disc = decode_{disc}(d)?; ");
    if extendable {
        // `let _` keeps `body` used when every alternative is `NA`.
        let _ = write!(dec, "let body = {RT}::decode_extendable_body(d, {ab})?; let _ = body; ");
    }
    let _ = write!(dec, "let raw: i64 = {}; Ok(match raw {{ ", raw_of(ctx, v));
    let arm = |a: &Alt| -> String {
        let value = match (a.value, extendable) {
            (None, _) => None,
            (Some(t), false) => Some(format!("{{ d.align({ab})?; {}(d)? }}", fns(t).1)),
            (Some(t), true) => Some(format!("{RT}::decode_value(body, {})?", fns(t).1)),
        };
        match (&a.implied, value) {
            (Some(_), None) => format!("super::{id}::{}", a.ident),
            (Some(_), Some(x)) => format!("super::{id}::{}({x})", a.ident),
            (None, None) => format!("super::{id}::{}(disc)", a.ident),
            (None, Some(x)) => format!("super::{id}::{}(disc, {x})", a.ident),
        }
    };
    for a in alts.iter().filter(|a| !a.values.is_empty()) {
        let pats: Vec<String> = a.values.iter().map(i64::to_string).collect();
        let _ = write!(dec, "{} => {}, ", pats.join(" | "), arm(a));
    }
    match alts.iter().find(|a| a.other) {
        Some(a) => {
            let _ = write!(dec, "_ => {}, ", arm(a));
        }
        None if extendable => {
            let _ = write!(dec, "_ => super::{id}::Unknown(disc, body.to_vec()), ");
        }
        None => {
            let _ = write!(dec, "_ => super::{id}::Unknown(disc, {RT}::decode_rest(d)?), ");
        }
    }
    dec.push_str("})");
    (enc, dec)
}
