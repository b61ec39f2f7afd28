//! The byte vectors measured from OpenRTI and Pitch FedPro (`brief/vectors/`) reproduced by
//! the model-driven codec, byte for byte, and decoded back.
//!
//! Each vector line is `label (len) hex...`; the label names the datatype and value, which
//! [`case`] builds as a small model and a [`Value`]. The same expectations are hard-coded in
//! [`EXPECTED`] so they are checked without the shared folder; with `CB3A_SHARED` set the
//! files themselves are parsed, so a changed or added vector fails here.
#![allow(clippy::unwrap_used)]

mod common;

use common::datatypes::*;

use std::path::PathBuf;

use cb3a_fom::codec::{Profile, TypeCodec, Value};
use cb3a_fom::{
    ArrayEncoding, BasicKind, Cardinality, DataType, Dialect, Endian, ObjectModel, VariantEncoding,
};

/// The MIM types the vectors use, declared as the MIM declares them.
fn mim() -> Vec<DataType> {
    use BasicKind::*;
    use Endian::*;
    vec![
        basic("HLAoctet", 8, Big, Opaque),
        basic("HLAoctetPairBE", 16, Big, Opaque),
        basic("HLAinteger16BE", 16, Big, SignedInteger),
        basic("HLAinteger16LE", 16, Little, SignedInteger),
        basic("HLAinteger32BE", 32, Big, SignedInteger),
        basic("HLAinteger32LE", 32, Little, SignedInteger),
        basic("HLAinteger64BE", 64, Big, SignedInteger),
        basic("HLAfloat32BE", 32, Big, Float),
        basic("HLAfloat32LE", 32, Little, Float),
        basic("HLAfloat64BE", 64, Big, Float),
        basic("HLAunsignedInteger16BE", 16, Big, UnsignedInteger),
        simple("HLAASCIIchar", "HLAoctet"),
        simple("HLAunicodeChar", "HLAoctetPairBE"),
        array("HLAASCIIstring", "HLAASCIIchar", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("HLAunicodeString", "HLAunicodeChar", Cardinality::Dynamic, ArrayEncoding::Variable),
        enumerated("HLAboolean", "HLAinteger32BE", &[("HLAfalse", 0), ("HLAtrue", 1)]),
    ]
}

/// One model holding every datatype a vector label names.
fn model() -> ObjectModel {
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    m.datatypes = mim();
    m.datatypes.extend([
        record("RecOIF", &[("a", "HLAoctet"), ("b", "HLAinteger32BE"), ("c", "HLAfloat64BE")]),
        record("RecOFI", &[("a", "HLAoctet"), ("c", "HLAfloat64BE"), ("b", "HLAinteger32BE")]),
        array("VarRecOFI", "RecOFI", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("VarF64", "HLAfloat64BE", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("Octets3", "HLAoctet", Cardinality::Fixed(3), ArrayEncoding::Fixed),
        record(
            "RecStr",
            &[("a", "HLAoctet"), ("s", "HLAASCIIstring"), ("b", "HLAoctet"), ("c", "HLAfloat64BE")],
        ),
        enumerated("Kind32", "HLAinteger32BE", &[("One", 1), ("Two", 2)]),
        enumerated("Kind8", "HLAoctet", &[("One", 1)]),
        variant(
            "VarF64Oct",
            "Kind32",
            &[("One", "HLAfloat64BE"), ("Two", "HLAoctet")],
            VariantEncoding::Variant,
        ),
        variant("VarOctI32", "Kind8", &[("One", "HLAinteger32BE")], VariantEncoding::Variant),
        variant("VarOctF64", "Kind8", &[("One", "HLAfloat64BE")], VariantEncoding::Variant),
        record("RecVar", &[("a", "HLAoctet"), ("v", "VarOctF64")]),
        record("RecFO", &[("x", "HLAfloat64BE"), ("y", "HLAoctet")]),
        array("FixRecFO2", "RecFO", Cardinality::Fixed(2), ArrayEncoding::Fixed),
        variant(
            "ExtF64Oct",
            "Kind32",
            &[("One", "HLAfloat64BE"), ("Two", "HLAoctet")],
            VariantEncoding::Extendable,
        ),
        variant("ExtOctI16", "Kind8", &[("One", "HLAinteger16BE")], VariantEncoding::Extendable),
    ]);
    m.reindex();
    m
}

/// The datatype and value a vector label describes; `None` for a label nobody taught us.
fn case(label: &str) -> Option<(&'static str, Value)> {
    use Value::*;
    let rec_ofi = || Record(vec![UInt(1), Float(1.0), Int(2)]);
    Some(match label {
        "rec{octet,int32BE,float64BE}" => ("RecOIF", Record(vec![UInt(1), Int(2), Float(1.0)])),
        "rec{octet,float64BE,int32BE}" => ("RecOFI", rec_ofi()),
        "vararray[2] of rec{octet,f64,i32}" => ("VarRecOFI", Array(vec![rec_ofi(), rec_ofi()])),
        "vararray[1] of float64BE" => ("VarF64", Array(vec![Float(1.0)])),
        "fixedarray[3] of octet" => ("Octets3", Bytes(vec![0xaa, 0xbb, 0xcc])),
        "HLAASCIIstring \"hi\"" => ("HLAASCIIstring", String("hi".into())),
        "HLAunicodeString \"hi\"" => ("HLAunicodeString", String("hi".into())),
        "HLAboolean true" => ("HLAboolean", Bool(true)),
        "HLAinteger16LE 0x0102" => ("HLAinteger16LE", Int(0x0102)),
        "HLAinteger32LE 0x01020304" => ("HLAinteger32LE", Int(0x0102_0304)),
        "HLAfloat32BE 1.0" => ("HLAfloat32BE", Float(1.0)),
        "HLAfloat32LE 1.0" => ("HLAfloat32LE", Float(1.0)),
        "HLAinteger64BE -2" => ("HLAinteger64BE", Int(-2)),
        "rec{octet,ASCIIstring,octet,f64}" => {
            ("RecStr", Record(vec![UInt(7), String("ab".into()), UInt(9), Float(2.0)]))
        }
        "variant{i32 disc=1 -> f64 1.0 | 2 -> octet}" => ("VarF64Oct", Value::variant(1, Float(1.0))),
        "variant{i32 disc=2 -> octet 0xab}" | "variant(2025){i32 disc=2 -> octet 0xab}" => {
            ("VarF64Oct", Value::variant(2, UInt(0xab)))
        }
        "variant{octet disc=1 -> i32 5}" => ("VarOctI32", Value::variant(1, Int(5))),
        "rec{octet, variant{octet disc=1 -> f64 1.0}}" => {
            ("RecVar", Record(vec![UInt(0xee), Value::variant(1, Float(1.0))]))
        }
        "fixedarray[2] of rec{f64,octet}" => {
            let r = || Record(vec![Float(1.0), UInt(0x55)]);
            ("FixRecFO2", Array(vec![r(), r()]))
        }
        "extVariant{i32 disc=1 -> f64 1.0 | 2 -> octet}" => ("ExtF64Oct", Value::variant(1, Float(1.0))),
        "extVariant{i32 disc=2 -> octet 0xab}" => ("ExtF64Oct", Value::variant(2, UInt(0xab))),
        "extVariant{octet disc=1 -> i16 0x0102}" => ("ExtOctI16", Value::variant(1, Int(0x0102))),
        "HLAunsignedInteger16BE 0xfffe" => ("HLAunsignedInteger16BE", UInt(0xfffe)),
        _ => return None,
    })
}

/// Every label of the OpenRTI and Pitch files with its bytes, as measured (brief/vectors).
const EXPECTED: &[(&str, &str)] = &[
    ("rec{octet,int32BE,float64BE}", "01000000 00000002 3ff00000 00000000"),
    ("rec{octet,float64BE,int32BE}", "01000000 00000000 3ff00000 00000000 00000002"),
    (
        "vararray[2] of rec{octet,f64,i32}",
        "00000002 00000000 01000000 00000000 3ff00000 00000000 00000002 00000000 01000000 00000000 \
         3ff00000 00000000 00000002",
    ),
    ("vararray[1] of float64BE", "00000001 00000000 3ff00000 00000000"),
    ("fixedarray[3] of octet", "aabbcc"),
    ("HLAASCIIstring \"hi\"", "00000002 6869"),
    ("HLAunicodeString \"hi\"", "00000002 00680069"),
    ("HLAboolean true", "00000001"),
    ("HLAinteger16LE 0x0102", "0201"),
    ("HLAinteger32LE 0x01020304", "04030201"),
    ("HLAfloat32BE 1.0", "3f800000"),
    ("HLAfloat32LE 1.0", "0000803f"),
    ("HLAinteger64BE -2", "ffffffff fffffffe"),
    ("rec{octet,ASCIIstring,octet,f64}", "07000000 00000002 61620900 00000000 40000000 00000000"),
    ("variant{i32 disc=1 -> f64 1.0 | 2 -> octet}", "00000001 00000000 3ff00000 00000000"),
    ("variant{i32 disc=2 -> octet 0xab}", "00000002 00000000 ab"),
    ("variant{octet disc=1 -> i32 5}", "01000000 00000005"),
    ("rec{octet, variant{octet disc=1 -> f64 1.0}}", "ee000000 00000000 01000000 00000000 3ff00000 00000000"),
    ("fixedarray[2] of rec{f64,octet}", "3ff00000 00000000 55000000 00000000 3ff00000 00000000 55"),
    ("extVariant{i32 disc=1 -> f64 1.0 | 2 -> octet}", "00000001 00000008 3ff00000 00000000"),
    ("extVariant{i32 disc=2 -> octet 0xab}", "00000002 00000001 ab"),
    ("extVariant{octet disc=1 -> i16 0x0102}", "01000000 00000002 0102"),
    ("variant(2025){i32 disc=2 -> octet 0xab}", "00000002 00000000 ab"),
    ("HLAunsignedInteger16BE 0xfffe", "fffe"),
];

fn unhex(text: &str) -> Result<Vec<u8>, String> {
    let digits: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    if digits.len() % 2 != 0 {
        return Err(format!("odd number of hex digits in {text:?}"));
    }
    digits
        .chunks(2)
        .map(|pair| {
            let s = std::str::from_utf8(pair).map_err(|e| e.to_string())?;
            u8::from_str_radix(s, 16).map_err(|e| format!("{s:?}: {e}"))
        })
        .collect()
}

/// Encodes the labelled value, compares with `bytes`, and decodes `bytes` back.
fn check(model: &ObjectModel, label: &str, bytes: &[u8], origin: &str, profile: Profile) {
    let (datatype, value) =
        case(label).unwrap_or_else(|| panic!("{origin}: no expectation for vector label {label:?}"));
    let codec = TypeCodec::new(model, datatype).unwrap().with_profile(profile);
    let encoded = codec.encode(&value).unwrap();
    assert_eq!(encoded, bytes, "{origin}: encoding of {label}");
    assert_eq!(codec.decode(bytes).unwrap(), value, "{origin}: decoding of {label}");
}

#[test]
fn hard_coded_vectors_reproduced() {
    let model = model();
    for (label, hex) in EXPECTED {
        check(&model, label, &unhex(hex).unwrap(), "EXPECTED", Profile::Standard);
    }
}

/// One parsed line of a vector file.
struct Line {
    label: String,
    bytes: Vec<u8>,
}

/// `label (len) hex`: the label is everything before the last `(`, which opens the length.
fn parse_vectors(text: &str, file: &str) -> Vec<Line> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        if raw.trim().is_empty() {
            continue;
        }
        let at = format!("{file}:{}", i + 1);
        let open = raw.rfind('(').unwrap_or_else(|| panic!("{at}: no (len)"));
        let close = raw[open..].find(')').map(|c| c + open).unwrap_or_else(|| panic!("{at}: no ')'"));
        let len: usize = raw[open + 1..close].trim().parse().unwrap_or_else(|e| panic!("{at}: length: {e}"));
        let bytes = unhex(&raw[close + 1..]).unwrap_or_else(|e| panic!("{at}: {e}"));
        assert_eq!(bytes.len(), len, "{at}: hex disagrees with the stated length");
        out.push(Line { label: raw[..open].trim().to_string(), bytes });
    }
    out
}

/// `$CB3A_SHARED/brief/vectors`, relative paths taken from the workspace root.
fn vectors_dir() -> Option<PathBuf> {
    Some(common::shared()?.join("brief").join("vectors"))
}

#[test]
fn openrti_and_pitch_vector_files_reproduced() {
    let Some(dir) = vectors_dir() else { return };
    let model = model();
    let mut seen = std::collections::BTreeSet::new();
    let mut vectors = 0;
    for file in ["openrti_2023_vectors.txt", "pitch_fedpro_2010_vectors.txt", "pitch_fedpro_2025_vectors.txt"]
    {
        let path = dir.join(file);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let lines = parse_vectors(&text, file);
        assert!(!lines.is_empty(), "{file}: no vectors");
        for line in lines {
            check(&model, &line.label, &line.bytes, file, Profile::Standard);
            seen.insert(line.label);
            vectors += 1;
        }
    }
    cb3a_test_support::fixtures::ran("OpenRTI and Pitch encoding vectors", vectors, "vectors");
    // Every hard-coded expectation is one the files state (no stale or invented entries).
    for (label, _) in EXPECTED {
        assert!(seen.contains(*label), "EXPECTED has {label:?}, which no vector file states");
    }
}

/// What Portico (Java, 2026) sends for the labels it was measured on: not the reference,
/// reproduced by the opt-in [`Profile::PorticoCompat`].
const PORTICO_EXPECTED: &[(&str, &str)] = &[
    ("rec{octet,int32BE,float64BE}", "01000000 023ff000 00000000 00"),
    ("fixedarray[3] of octet", "00000003 aabbcc"),
    ("HLAASCIIstring \"hi\"", "00000002 6869"),
    ("HLAunicodeString \"hi\"", "00000003 feff0068 0069"),
    ("HLAboolean true", "00000001"),
    ("vararray[1] of float64BE", "00000001 3ff00000 00000000"),
];

#[test]
fn portico_profile_reproduces_portico() {
    let model = model();
    for (label, hex) in PORTICO_EXPECTED {
        check(&model, label, &unhex(hex).unwrap(), "PORTICO_EXPECTED", Profile::PorticoCompat);
    }
}

/// Portico is not the reference: where it encodes a composite type its bytes differ from the
/// standard's (no padding, counted fixed arrays, BOM in strings: fom-encoding.md §2.6); the
/// Portico profile reproduces the file line by line.
#[test]
fn portico_vector_file_deviates_and_the_profile_matches_it() {
    let Some(dir) = vectors_dir() else { return };
    let model = model();
    let text = std::fs::read_to_string(dir.join("portico_java_2026_vectors.txt")).unwrap();
    let lines = parse_vectors(&text, "portico");
    assert_eq!(lines.len(), PORTICO_EXPECTED.len(), "every Portico line is hard-coded too");
    let mut deviating = 0;
    for line in &lines {
        let (datatype, value) = case(&line.label).unwrap();
        let standard = TypeCodec::new(&model, datatype).unwrap();
        if standard.encode(&value).unwrap() != line.bytes {
            deviating += 1;
        }
        check(&model, &line.label, &line.bytes, "portico", Profile::PorticoCompat);
        // The standard decoder still accepts Portico's byte-order mark.
        if datatype == "HLAunicodeString" {
            assert_eq!(standard.decode(&line.bytes).unwrap(), value, "Portico unicode string");
        }
    }
    assert_eq!(deviating, 4, "record, fixed array, unicode string and variable array differ");
}
