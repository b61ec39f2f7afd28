//! Behaviour of the model-driven codec beyond the measured vectors: octet boundaries, variant
//! selection (ranges, lists, several values, `HLAother`, `NA`), open enumerations, extendable
//! variants that keep unknown alternatives, strings, custom encodings, and the errors that
//! name where a model or a value is wrong.
#![allow(clippy::unwrap_used)]

mod common;

use common::datatypes::*;

use cb3a_fom::codec::{
    DecodeError, EncodeErrorKind, MAX_ZERO_SIZE_ELEMENTS, PlanError, TypeCodec, Value, octet_boundary,
};
use cb3a_fom::{
    Alternative, ArrayData, ArrayEncoding, BasicKind, Cardinality, DataType, Dialect, Endian, EnumeratedData,
    Enumerator, EnumeratorSelector, ObjectModel, VariantEncoding, VariantRecordData,
};

fn model(types: Vec<DataType>) -> ObjectModel {
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    m.datatypes = types;
    m.reindex();
    m
}

fn codec(m: &ObjectModel, name: &str) -> TypeCodec {
    TypeCodec::new(m, name).unwrap()
}

fn alt(selectors: Vec<EnumeratorSelector>, name: &str, datatype: Option<&str>) -> Alternative {
    Alternative { selectors, name: name.into(), datatype: datatype.map(Into::into), semantics: String::new() }
}

fn variant_of(name: &str, disc: &str, alternatives: Vec<Alternative>, encoding: VariantEncoding) -> DataType {
    DataType::VariantRecord(VariantRecordData {
        name: name.into(),
        discriminant: "Kind".into(),
        discriminant_type: disc.into(),
        alternatives,
        encoding,
        semantics: String::new(),
        location: Default::default(),
    })
}

fn name(n: &str) -> EnumeratorSelector {
    EnumeratorSelector::Name(n.into())
}

#[test]
fn octet_boundaries_follow_the_standard_rules() {
    let m = model(vec![
        simple("Meters", "HLAfloat32BE"),
        enumerated("Small", "HLAinteger16BE", &[("A", 0)]),
        array("Octets", "HLAoctet", Cardinality::Fixed(4), ArrayEncoding::Fixed),
        array("DynOctets", "HLAoctet", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("DynF64", "HLAfloat64BE", Cardinality::Dynamic, ArrayEncoding::Variable),
        record("Mixed", &[("a", "HLAoctet"), ("b", "Small")]),
        enumerated("Disc8", "HLAoctet", &[("A", 0), ("B", 1)]),
        variant("Var", "Disc8", &[("A", "HLAoctet"), ("B", "Meters")], VariantEncoding::Variant),
        variant("Ext", "Disc8", &[("A", "HLAoctet")], VariantEncoding::Extendable),
    ]);
    let b = |n: &str| octet_boundary(&m, n).unwrap();
    assert_eq!((b("HLAoctet"), b("HLAinteger64LE"), b("Meters"), b("Small")), (1, 8, 4, 2));
    assert_eq!((b("Octets"), b("DynOctets"), b("DynF64")), (1, 4, 8));
    assert_eq!(b("Mixed"), 2);
    // Every alternative counts, not only the selected one; extendable adds its 4-octet length.
    assert_eq!((b("Var"), b("Ext")), (4, 4));
}

#[test]
fn unknown_and_recursive_datatypes_are_named() {
    let m = model(vec![
        record("Outer", &[("x", "Missing")]),
        // By value, through an array that always holds one: no finite value.
        record("Node", &[("v", "HLAoctet"), ("next", "NodeList")]),
        array("NodeList", "Node", Cardinality::Range(1, 4), ArrayEncoding::Variable),
    ]);
    match TypeCodec::new(&m, "Outer").unwrap_err() {
        PlanError::Unknown { name, used_by } => {
            assert_eq!((name.as_str(), used_by.as_str()), ("Missing", "Outer"))
        }
        e => panic!("{e}"),
    }
    match TypeCodec::new(&m, "Node").unwrap_err() {
        PlanError::Recursive { name, cycle } => {
            assert_eq!(name, "Node");
            assert_eq!(cycle, "Node -> NodeList -> Node");
        }
        e => panic!("{e}"),
    }
}

/// A chain of thousands of array types (a small hostile FOM) used to overflow the stack
/// while the codec was built; it must be refused, and a realistic depth still works.
#[test]
fn absurdly_deep_datatype_chains_are_refused() {
    let chain = |depth: usize| {
        let mut types = vec![array("A0", "HLAoctet", Cardinality::Dynamic, ArrayEncoding::Variable)];
        for i in 1..depth {
            let elem = format!("A{}", i - 1);
            types.push(array(&format!("A{i}"), &elem, Cardinality::Dynamic, ArrayEncoding::Variable));
        }
        model(types)
    };
    let shallow = TypeCodec::new(&chain(20), "A19").unwrap();
    assert_eq!(shallow.decode(&[0, 0, 0, 0]).unwrap(), Value::Array(vec![]));
    match TypeCodec::new(&chain(20_000), "A19999").unwrap_err() {
        PlanError::Invalid { name, reason } => {
            assert!(name.starts_with('A') && reason.contains("deep") && reason.contains("A19999"), "{reason}")
        }
        e => panic!("{e}"),
    }
}

/// Enumerators declared out of numeric order, one with two values: ranges follow declaration
/// order, lists are several selectors, `HLAother` takes the rest, `NA` carries nothing.
fn selection_model() -> ObjectModel {
    let grade = DataType::Enumerated(EnumeratedData {
        name: "Grade".into(),
        representation: "HLAinteger16BE".into(),
        enumerators: vec![
            Enumerator { name: "Apprentice".into(), values: vec![10] },
            Enumerator { name: "Junior".into(), values: vec![3, 4] },
            Enumerator { name: "Senior".into(), values: vec![7] },
            Enumerator { name: "Master".into(), values: vec![1] },
            Enumerator { name: "Retired".into(), values: vec![0] },
            Enumerator { name: "Guest".into(), values: vec![20] },
        ],
        semantics: String::new(),
        location: Default::default(),
    });
    let alts = |other| {
        let mut v = vec![
            alt(
                vec![EnumeratorSelector::Range("Apprentice".into(), "Senior".into()), name("Master")],
                "Staff",
                Some("HLAinteger32BE"),
            ),
            alt(vec![name("Retired")], "Nothing", None),
        ];
        if other {
            v.push(alt(vec![EnumeratorSelector::Other], "Else", Some("HLAoctet")));
        }
        v
    };
    model(vec![
        grade,
        variant_of("Employee", "Grade", alts(true), VariantEncoding::Variant),
        variant_of("Closed", "Grade", alts(false), VariantEncoding::Variant),
    ])
}

#[test]
fn variant_selectors_ranges_lists_other_and_na() {
    let m = selection_model();
    let c = codec(&m, "Employee");
    // Apprentice(10), Junior(3 and 4), Senior(7) and Master(1) select Staff: disc, pad to 4, i32.
    for disc in [10, 3, 4, 7, 1] {
        let v = Value::variant(disc, Value::Int(-1));
        let bytes = c.encode(&v).unwrap();
        assert_eq!(&bytes[..2], &(disc as i16).to_be_bytes(), "disc {disc}");
        assert_eq!(&bytes[2..], [0, 0, 0xff, 0xff, 0xff, 0xff], "disc {disc}");
        assert_eq!(c.decode(&bytes).unwrap(), v);
    }
    // NA: the discriminant alone, no padding.
    let na = Value::Variant { discriminant: 0, alternative: None };
    assert_eq!(c.encode(&na).unwrap(), [0, 0]);
    assert_eq!(c.decode(&[0, 0]).unwrap(), na);
    // Guest and values no enumerator names fall to HLAother.
    for disc in [20, 99, -5] {
        let v = Value::variant(disc, Value::UInt(0x42));
        let bytes = c.encode(&v).unwrap();
        assert_eq!(bytes.len(), 5, "padding goes to the largest alternative boundary (4)");
        assert_eq!(c.decode(&bytes).unwrap(), v);
    }
}

#[test]
fn discriminant_selecting_nothing_is_an_error_both_ways() {
    let m = selection_model();
    let c = codec(&m, "Closed");
    let err = c.encode(&Value::variant(20, Value::UInt(1))).unwrap_err();
    assert_eq!(err.path, "Closed");
    assert!(matches!(err.kind, EncodeErrorKind::NoAlternative { discriminant: 20, .. }), "{err}");
    match c.decode(&[0, 20, 0, 0, 0, 0, 0, 1]).unwrap_err() {
        DecodeError::BadDiscriminant { at: 0, value: 20, datatype } => assert_eq!(datatype, "Closed"),
        e => panic!("{e}"),
    }
    // An alternative's presence must match its datatype.
    let err = c.encode(&Value::variant(0, Value::UInt(1))).unwrap_err();
    assert!(matches!(err.kind, EncodeErrorKind::Alternative { .. }), "{err}");
    let err = c.encode(&Value::Variant { discriminant: 1, alternative: None }).unwrap_err();
    assert!(matches!(err.kind, EncodeErrorKind::Alternative { .. }), "{err}");
}

#[test]
fn selectors_naming_missing_enumerators_are_rejected() {
    let mut m = selection_model();
    m.datatypes.push(variant_of(
        "Typo",
        "Grade",
        vec![alt(vec![EnumeratorSelector::Range("Senior".into(), "Apprentice".into())], "Back", None)],
        VariantEncoding::Variant,
    ));
    m.datatypes.push(variant_of(
        "Typo2",
        "Grade",
        vec![alt(vec![name("Boss")], "B", None)],
        VariantEncoding::Variant,
    ));
    m.reindex();
    for (ty, needle) in [("Typo", "backwards"), ("Typo2", "Boss")] {
        match TypeCodec::new(&m, ty).unwrap_err() {
            PlanError::Invalid { name, reason } => {
                assert_eq!(name, ty);
                assert!(reason.contains(needle), "{reason}");
            }
            e => panic!("{e}"),
        }
    }
}

#[test]
fn enumerations_are_open() {
    let m = model(vec![enumerated("Color", "HLAoctet", &[("Red", 1), ("Green", 2)])]);
    let c = codec(&m, "Color");
    assert_eq!(c.decode(&[200]).unwrap(), Value::Enum(200), "an unknown value survives");
    assert_eq!(c.encode(&Value::Enum(200)).unwrap(), [200]);
    let err = c.encode(&Value::Enum(256)).unwrap_err();
    assert!(matches!(err.kind, EncodeErrorKind::OutOfRange { .. }), "{err}");
}

#[test]
fn extendable_variants_keep_unknown_alternatives_and_skip_extensions() {
    let m = model(vec![
        enumerated("Disc", "HLAinteger32BE", &[("A", 1)]),
        variant("Ext", "Disc", &[("A", "HLAfloat64BE")], VariantEncoding::Extendable),
    ]);
    let c = codec(&m, "Ext");
    // Discriminant 9 is unknown to us: its 3 octets come back as Bytes and re-encode identically.
    let wire = [0, 0, 0, 9, 0, 0, 0, 3, 0xa, 0xb, 0xc];
    let v = c.decode(&wire).unwrap();
    assert_eq!(v, Value::variant(9, Value::Bytes(vec![0xa, 0xb, 0xc])));
    assert_eq!(c.encode(&v).unwrap(), wire);
    // A newer sender appended 2 octets to alternative A: we read the f64 and skip the rest.
    let mut longer = vec![0, 0, 0, 1, 0, 0, 0, 10];
    longer.extend_from_slice(&1.5f64.to_be_bytes());
    longer.extend_from_slice(&[7, 7]);
    assert_eq!(c.decode(&longer).unwrap(), Value::variant(1, Value::Float(1.5)));
    // A length beyond the buffer, or shorter than the alternative, is an error.
    assert!(c.decode(&[0, 0, 0, 9, 0, 0, 0, 50, 1]).is_err());
    let mut short = vec![0, 0, 0, 1, 0, 0, 0, 4];
    short.extend_from_slice(&1.5f64.to_be_bytes());
    assert!(c.decode(&short).is_err());
}

#[test]
fn encode_errors_name_the_path_to_the_bad_value() {
    let m = model(vec![
        basic("U8", 8, Endian::Big, BasicKind::UnsignedInteger),
        record("Point", &[("x", "HLAfloat64BE"), ("tag", "U8")]),
        array("Route", "Point", Cardinality::Range(1, 3), ArrayEncoding::Variable),
        array("Pair", "Point", Cardinality::Fixed(2), ArrayEncoding::Fixed),
        record("Plan", &[("id", "HLAinteger32BE"), ("route", "Route")]),
    ]);
    let p = |x: f64, tag| Value::Record(vec![Value::Float(x), tag]);
    let plan = |route| Value::Record(vec![Value::Int(1), Value::Array(route)]);
    let c = codec(&m, "Plan");
    let err = c.encode(&plan(vec![p(1.0, Value::UInt(1)), p(2.0, Value::UInt(300))])).unwrap_err();
    assert_eq!(err.path, "Plan.route[1].tag");
    assert!(matches!(err.kind, EncodeErrorKind::OutOfRange { .. }), "{err}");
    let err = c.encode(&plan(vec![p(1.0, Value::Float(1.0))])).unwrap_err();
    assert_eq!(err.path, "Plan.route[0].tag");
    assert!(
        matches!(err.kind, EncodeErrorKind::Shape { expected: "Int or UInt", found: "Float", .. }),
        "{err}"
    );
    // Cardinality [1..3] is enforced on encode and on decode.
    let err = c.encode(&plan(vec![])).unwrap_err();
    assert_eq!(err.path, "Plan.route");
    assert!(matches!(err.kind, EncodeErrorKind::Length { found: 0, .. }), "{err}");
    // id, 4 octets of padding (route has the 8-octet boundary of its points), count 0.
    let wire = [0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0];
    assert!(matches!(c.decode(&wire), Err(DecodeError::BadCount { at: 8, count: 0 })));
    let err = codec(&m, "Pair").encode(&Value::Array(vec![p(1.0, Value::UInt(1))])).unwrap_err();
    assert!(matches!(err.kind, EncodeErrorKind::Length { found: 1, .. }), "{err}");
    assert_eq!(err.to_string(), "Pair: datatype `Pair` needs 2 elements, got 1");
}

#[test]
fn strings_by_name_and_by_structure() {
    let m = model(vec![
        simple("MyChar", "HLAoctet"),
        simple("WideChar", "HLAoctetPairBE"),
        simple("HLAbyte", "HLAoctet"),
        array("Name", "MyChar", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("Wide", "WideChar", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("Blob", "HLAbyte", Cardinality::Dynamic, ArrayEncoding::Variable),
    ]);
    assert_eq!(codec(&m, "Name").encode(&Value::String("ok".into())).unwrap(), [0, 0, 0, 2, b'o', b'k']);
    // Latin-1 characters fit an octet and come back; others cannot be sent.
    let c = codec(&m, "Name");
    assert_eq!(c.decode(&c.encode(&Value::String("é".into())).unwrap()).unwrap(), Value::String("é".into()));
    assert!(matches!(
        c.encode(&Value::String("€".into())).unwrap_err().kind,
        EncodeErrorKind::Char { ch: '€', .. }
    ));
    // UTF-16: a non-BMP character is two code units, counted as two.
    let w = codec(&m, "Wide");
    let bytes = w.encode(&Value::String("a😀".into())).unwrap();
    assert_eq!(bytes, [0, 0, 0, 3, 0, 0x61, 0xd8, 0x3d, 0xde, 0x00]);
    assert_eq!(w.decode(&bytes).unwrap(), Value::String("a😀".into()));
    // Strict: an unpaired surrogate is an error, not a replacement character.
    assert!(matches!(w.decode(&[0, 0, 0, 1, 0xd8, 0x3d]), Err(DecodeError::BadString { at: 0, .. })));
    // A variable array of bytes that are not characters is opaque data.
    let blob = codec(&m, "Blob");
    assert_eq!(blob.encode(&Value::Bytes(vec![1, 2])).unwrap(), [0, 0, 0, 2, 1, 2]);
    assert!(blob.encode(&Value::String("x".into())).is_err());
}

#[test]
fn custom_encodings_and_datatype_less_attributes_are_raw_bytes() {
    let m = model(vec![
        array(
            "Lengthless",
            "HLAfloat32BE",
            Cardinality::Dynamic,
            ArrayEncoding::Custom("RPRlengthlessArray".into()),
        ),
        record("Appearance", &[("count", "HLAoctet"), ("items", "Lengthless")]),
        array("Hooked", "NotDeclaredAnywhere", Cardinality::Dynamic, ArrayEncoding::Custom("Mine".into())),
    ]);
    let c = codec(&m, "Appearance");
    let wire = [2, 0, 0, 0, 0x3f, 0x80, 0, 0, 0x40, 0, 0, 0];
    let v = c.decode(&wire).unwrap();
    // The custom member takes the rest as it came, padding included, and goes back unchanged.
    assert_eq!(v, Value::Record(vec![Value::UInt(2), Value::Bytes(wire[1..].to_vec())]));
    assert_eq!(c.encode(&v).unwrap(), wire);
    assert_eq!(octet_boundary(&m, "Appearance").unwrap(), 4, "the element boundary still counts");
    assert!(c.has_opaque_parts());
    // A custom encoding never fails to compile, even when its members do not resolve.
    let hooked = codec(&m, "Hooked");
    assert_eq!(hooked.decode(&[1, 2]).unwrap(), Value::Bytes(vec![1, 2]));
    assert!(!codec(&m, "HLAoctet").has_opaque_parts());
    for hla13 in ["", "NA"] {
        let raw = codec(&m, hla13);
        assert_eq!(raw.decode(b"any bytes").unwrap(), Value::Bytes(b"any bytes".to_vec()));
        assert_eq!(raw.encode(&Value::Bytes(vec![1, 2, 3])).unwrap(), [1, 2, 3]);
    }
}

#[test]
fn multi_dimensional_arrays_nest_outermost_first() {
    let grid = DataType::Array(ArrayData {
        name: "Grid".into(),
        element_type: "HLAinteger16BE".into(),
        cardinality: vec![Cardinality::Fixed(2), Cardinality::Fixed(3)],
        encoding: ArrayEncoding::Fixed,
        semantics: String::new(),
        location: Default::default(),
    });
    let jagged = DataType::Array(ArrayData {
        name: "Jagged".into(),
        element_type: "HLAoctet".into(),
        cardinality: vec![Cardinality::Dynamic, Cardinality::Dynamic],
        encoding: ArrayEncoding::Variable,
        semantics: String::new(),
        location: Default::default(),
    });
    let m = model(vec![grid, jagged]);
    let row = |a: i64| Value::Array(vec![Value::Int(a), Value::Int(a + 1), Value::Int(a + 2)]);
    let v = Value::Array(vec![row(1), row(4)]);
    let c = codec(&m, "Grid");
    assert_eq!(c.encode(&v).unwrap(), [0, 1, 0, 2, 0, 3, 0, 4, 0, 5, 0, 6]);
    assert_eq!(c.decode(&c.encode(&v).unwrap()).unwrap(), v);
    // Each dynamic dimension carries its own count.
    let j = codec(&m, "Jagged");
    let v = Value::Array(vec![Value::Array(vec![Value::UInt(9)]), Value::Array(vec![])]);
    assert_eq!(j.encode(&v).unwrap(), [0, 0, 0, 2, 0, 0, 0, 1, 9, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(j.decode(&j.encode(&v).unwrap()).unwrap(), v);
}

#[test]
fn decode_rejects_trailing_bytes_and_huge_counts() {
    let m = model(vec![
        record("Empty", &[]),
        array("Tokens", "Empty", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("Doubles", "HLAfloat64BE", Cardinality::Dynamic, ArrayEncoding::Variable),
    ]);
    assert!(matches!(
        codec(&m, "HLAinteger16BE").decode(&[0, 1, 2]),
        Err(DecodeError::TrailingBytes { at: 2, count: 1 })
    ));
    // A count the bytes left cannot hold fails before anything is allocated.
    assert!(matches!(
        codec(&m, "Doubles").decode(&[0x7f, 0, 0, 0, 0, 0, 0, 0]),
        Err(DecodeError::BadCount { .. })
    ));
    // Zero-size elements cannot be checked against the bytes left: their count is capped.
    let t = codec(&m, "Tokens");
    let max = i32::try_from(MAX_ZERO_SIZE_ELEMENTS).unwrap();
    assert_eq!(
        t.decode(&max.to_be_bytes()).unwrap(),
        Value::Array(vec![Value::Record(vec![]); MAX_ZERO_SIZE_ELEMENTS])
    );
    assert!(matches!(t.decode(&(max + 1).to_be_bytes()), Err(DecodeError::BadCount { .. })));
    assert!(matches!(t.decode(&(-1i32).to_be_bytes()), Err(DecodeError::BadCount { .. })));
}

#[test]
fn basics_booleans_and_mim_fallback() {
    // A lone module need not declare the MIM's basic representations.
    let m = model(vec![
        basic("U64", 64, Endian::Little, BasicKind::UnsignedInteger),
        basic("Pair", 16, Endian::Big, BasicKind::Opaque),
        enumerated("HLAboolean", "HLAinteger32BE", &[("HLAfalse", 0), ("HLAtrue", 1)]),
    ]);
    assert_eq!(codec(&m, "U64").encode(&Value::UInt(u64::MAX)).unwrap(), [0xff; 8]);
    assert_eq!(codec(&m, "U64").decode(&[0xff; 8]).unwrap(), Value::UInt(u64::MAX));
    assert!(codec(&m, "U64").encode(&Value::Int(-1)).is_err());
    assert_eq!(codec(&m, "Pair").decode(&[1, 2]).unwrap(), Value::Bytes(vec![1, 2]));
    let b = codec(&m, "HLAboolean");
    assert_eq!(b.encode(&Value::Bool(false)).unwrap(), [0, 0, 0, 0]);
    // Any non-zero value reads as true (OpenRTI's reading).
    assert_eq!(b.decode(&[0, 0, 0, 2]).unwrap(), Value::Bool(true));
    assert_eq!(codec(&m, "HLAfloat32LE").encode(&Value::Float(1.0)).unwrap(), [0, 0, 0x80, 0x3f]);
}
