//! Property tests of the marshaller: random formats with matching values round-trip in
//! both byte orders; cut-short or random bytes give errors, never panics.
#![allow(clippy::unwrap_used)]

use cb3a_ipc::format::{Format, Prim};
use cb3a_ipc::value::{Value, check, marshal_to_vec, unmarshal};
use cb3a_ipc::{ByteOrder, parse_format};
use proptest::prelude::*;

fn prim() -> impl Strategy<Value = Prim> {
    // Every user primitive; `format` only appears in central's own messages.
    prop::sample::select(Prim::ALL.iter().copied().filter(|p| *p != Prim::Format).collect::<Vec<_>>())
}

/// Formats of the supported subset. A struct may end in a variable array whose length is
/// its first field (made an `int` for that purpose).
fn format() -> impl Strategy<Value = Format> {
    let leaf = prop_oneof![
        prim().prop_map(Format::Prim),
        (0u32..5).prop_map(|max| Format::Enum { names: Vec::new(), max }),
    ];
    leaf.prop_recursive(4, 24, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..4).prop_map(Format::Struct),
            (inner.clone(), prop::collection::vec(1u32..3, 1..3))
                .prop_map(|(e, dims)| Format::FixedArray { elem: Box::new(e), dims }),
            inner.clone().prop_map(|e| Format::Pointer(Box::new(e))),
            (prop::collection::vec(inner.clone(), 0..3), inner).prop_map(|(mut fs, e)| {
                fs.insert(0, Format::Prim(Prim::Int));
                fs.push(Format::VarArray { elem: Box::new(e), fields: vec![1] });
                Format::Struct(fs)
            }),
        ]
    })
}

fn prim_value(p: Prim) -> BoxedStrategy<Value> {
    match p {
        Prim::Int => any::<i32>().prop_map(|v| Value::Int(v.into())).boxed(),
        Prim::Short => any::<i16>().prop_map(|v| Value::Int(v.into())).boxed(),
        Prim::Long => any::<i64>().prop_map(Value::Int).boxed(),
        Prim::Byte => any::<i8>().prop_map(|v| Value::Int(v.into())).boxed(),
        Prim::UInt => any::<u32>().prop_map(|v| Value::UInt(v.into())).boxed(),
        Prim::UShort => any::<u16>().prop_map(|v| Value::UInt(v.into())).boxed(),
        Prim::ULong => any::<u64>().prop_map(Value::UInt).boxed(),
        Prim::UByte => any::<u8>().prop_map(|v| Value::UInt(v.into())).boxed(),
        Prim::Char => any::<u8>().prop_map(Value::Char).boxed(),
        Prim::Boolean => any::<bool>().prop_map(Value::Bool).boxed(),
        Prim::Float => any::<f32>().prop_map(Value::Float).boxed(),
        Prim::Double => any::<f64>().prop_map(Value::Double).boxed(),
        Prim::String | Prim::Format => "[a-zA-Z0-9 é]{0,12}".prop_map(Value::String).boxed(),
    }
}

fn value(f: &Format) -> BoxedStrategy<Value> {
    match f {
        Format::Prim(p) => prim_value(*p),
        Format::Enum { max, .. } => (0..=*max).prop_map(Value::Enum).boxed(),
        Format::Pointer(inner) => {
            prop_oneof![Just(Value::Null), value(inner).prop_map(|v| Value::Pointer(Box::new(v)))].boxed()
        }
        Format::FixedArray { elem, dims } => {
            let n: usize = dims.iter().map(|d| *d as usize).product();
            prop::collection::vec(value(elem), n).prop_map(Value::Array).boxed()
        }
        Format::VarArray { elem, .. } => {
            prop::collection::vec(value(elem), 0..4).prop_map(Value::Array).boxed()
        }
        Format::Struct(fs) => {
            let parts: Vec<BoxedStrategy<Value>> = fs.iter().map(value).collect();
            let fs = fs.clone();
            parts
                .prop_map(move |mut vs| {
                    // The length field of a trailing variable array must equal its length.
                    if let (Some(Format::VarArray { .. }), Some(Value::Array(items))) = (fs.last(), vs.last())
                    {
                        let n = items.len() as i64;
                        vs[0] = Value::Int(n);
                    }
                    Value::Struct(vs)
                })
                .boxed()
        }
    }
}

fn format_and_value() -> impl Strategy<Value = (Format, Value, ByteOrder)> {
    (format(), prop::sample::select(vec![ByteOrder::Little, ByteOrder::Big]))
        .prop_flat_map(|(f, o)| (Just(f.clone()), value(&f), Just(o)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn round_trip((f, v, order) in format_and_value()) {
        let bytes = marshal_to_vec(&f, &v, order).unwrap();
        let back = unmarshal(&f, &bytes, order).unwrap();
        // Compare re-marshalled bytes so NaN payloads count as equal.
        prop_assert_eq!(marshal_to_vec(&f, &back, order).unwrap(), bytes);
        // The format string survives printing and parsing.
        prop_assert_eq!(parse_format(&f.to_string()).unwrap(), f);
    }

    #[test]
    fn every_cut_short_encoding_is_an_error((f, v, order) in format_and_value()) {
        let bytes = marshal_to_vec(&f, &v, order).unwrap();
        for cut in 0..bytes.len() {
            prop_assert!(unmarshal(&f, &bytes[..cut], order).is_err(), "prefix {} of {}", cut, bytes.len());
        }
    }

    #[test]
    fn garbage_never_panics(f in format(), junk in prop::collection::vec(any::<u8>(), 0..64), big in any::<bool>()) {
        let order = if big { ByteOrder::Big } else { ByteOrder::Little };
        let _ = unmarshal(&f, &junk, order);
    }

    /// Central validates routed bodies with `check`: it must accept and refuse exactly
    /// what `unmarshal` does, with the same error.
    #[test]
    fn check_agrees_with_unmarshal((f, v, order) in format_and_value(), junk in prop::collection::vec(any::<u8>(), 0..64), cut in any::<prop::sample::Index>()) {
        let bytes = marshal_to_vec(&f, &v, order).unwrap();
        prop_assert_eq!(check(&f, &bytes, order), Ok(()));
        let short = &bytes[..cut.index(bytes.len() + 1)];
        prop_assert_eq!(check(&f, short, order), unmarshal(&f, short, order).map(drop));
        prop_assert_eq!(check(&f, &junk, order), unmarshal(&f, &junk, order).map(drop));
    }

    #[test]
    fn byte_orders_differ_only_in_byte_order(v in any::<i32>(), d in any::<f64>()) {
        let f = parse_format("{int, double}").unwrap();
        let val = Value::Struct(vec![Value::Int(v.into()), Value::Double(d)]);
        let le = marshal_to_vec(&f, &val, ByteOrder::Little).unwrap();
        let be = marshal_to_vec(&f, &val, ByteOrder::Big).unwrap();
        let mut swapped = be[..4].to_vec();
        swapped.reverse();
        let mut dd = be[4..].to_vec();
        dd.reverse();
        swapped.extend(dd);
        prop_assert_eq!(le, swapped);
    }
}
