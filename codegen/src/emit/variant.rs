//! Variant records (HLAvariantRecord and HLAextendableVariantRecord): a Rust enum with one
//! variant per alternative, and its codec. The discriminant is matched as an `i64` against
//! every value its selectors name (ranges and lists expanded, first alternative winning a
//! value), so `HLAother` and unknown discriminants need no special wire handling.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use cb3a_fom::{DataType, EnumeratorSelector, VariantRecordData};

use super::types::{enum_values, shape};
use super::{Ctx, RT, doc};
use crate::shape::Shape;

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

pub(super) fn definition(ctx: &Ctx<'_>, i: usize, v: &VariantRecordData, out: &mut String) {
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

pub(super) fn functions(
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
