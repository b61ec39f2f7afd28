//! Datatype definitions that parse but cannot mean anything on the wire are refused when
//! the modules are merged (what `cb3a fom check` and every `build.rs` do), naming the line.
#![allow(clippy::unwrap_used)]

use cb3a_fom::{FomError, FomErrorKind, ObjectModel, merge, parse_str, standard_mim};

/// A module holding `types` (a `<dataTypes>` body), merged after the MIM.
fn load(types: &str) -> Result<ObjectModel, FomError> {
    let text = format!(
        "<objectModel xmlns=\"http://standards.ieee.org/IEEE1516-2010\">\n<dataTypes>\n{types}\n</dataTypes>\n</objectModel>\n"
    );
    merge(&[standard_mim(), parse_str(&text, "defs.xml")?])
}

fn enumeration(name: &str, representation: &str, enumerators: &[(&str, &str)]) -> String {
    let items: String = enumerators
        .iter()
        .map(|(n, v)| format!("<enumerator><name>{n}</name><value>{v}</value></enumerator>\n"))
        .collect();
    format!(
        "<enumeratedDataTypes>\n<enumeratedData><name>{name}</name><representation>{representation}</representation>\n{items}</enumeratedData>\n</enumeratedDataTypes>"
    )
}

#[test]
fn unsigned_64_bit_enumerators_reach_two_to_the_64_minus_one() {
    let types = enumeration(
        "Big",
        "HLAinteger64BE",
        &[("Low", "0"), ("Half", "9223372036854775808"), ("Top", "18446744073709551615")],
    )
    .replace("HLAinteger64BE", "UInt64");
    let types = format!(
        "<basicDataRepresentations><basicData><name>UInt64</name><size>64</size><interpretation>unsigned integer</interpretation><endian>Big</endian></basicData></basicDataRepresentations>\n{types}"
    );
    let model = load(&types).unwrap();
    let Some(cb3a_fom::DataType::Enumerated(e)) = model.datatype("Big") else { panic!("no Big") };
    let values: Vec<u64> = e.enumerators.iter().map(|x| x.values[0] as u64).collect();
    assert_eq!(values, [0, 1 << 63, u64::MAX]);
}

#[test]
fn an_enumerator_too_big_for_its_representation_is_refused_naming_the_line() {
    let err = load(&enumeration("Small", "HLAoctet", &[("A", "0"), ("B", "256")])).unwrap_err();
    assert!(
        matches!(&err.kind, FomErrorKind::EnumeratorOutOfRange { enumerator, value, .. } if enumerator == "Small.B" && value == "256"),
        "{err}"
    );
    assert_eq!((&*err.location.file, err.location.line), ("defs.xml", 4), "{err}");
    let err = load(&enumeration("Signed", "HLAinteger16BE", &[("A", "-32769")])).unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::EnumeratorOutOfRange { .. }), "{err}");
    let err = load(&enumeration("Neg", "HLAoctet", &[("A", "-1")])).unwrap_err();
    assert!(err.to_string().contains("HLAoctet (8-bit unsigned)"), "{err}");
    // The edges fit.
    load(&enumeration("Edges", "HLAinteger16BE", &[("A", "-32768"), ("B", "32767")])).unwrap();
    let err = load(&enumeration("Huge", "HLAinteger64BE", &[("A", "18446744073709551616")])).unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::BadNumber { .. }), "{err}");
}

#[test]
fn the_same_enumerator_twice_is_refused_naming_both_lines() {
    let err = load(&enumeration("Twice", "HLAoctet", &[("A", "0"), ("B", "1"), ("A", "0")])).unwrap_err();
    match &err.kind {
        FomErrorKind::Duplicate { what: "enumerator", name, first } => {
            assert_eq!((name.as_str(), first.line), ("A", 5), "{err}");
        }
        other => panic!("{other}"),
    }
    assert_eq!(err.location.line, 7, "{err}");
    // One name for two values is what RPR drafts write; it stays readable.
    load(&enumeration("Reused", "HLAoctet", &[("A", "0"), ("A", "2")])).unwrap();
}

fn variant(alternatives: &[(&str, &str)]) -> String {
    let kinds = enumeration("Kind", "HLAoctet", &[("A", "0"), ("B", "1"), ("C", "2"), ("D", "3")]);
    let alts: String = alternatives
        .iter()
        .map(|(sel, name)| {
            format!("<alternative><enumerator>{sel}</enumerator><name>{name}</name><dataType>HLAoctet</dataType></alternative>\n")
        })
        .collect();
    format!(
        "{kinds}\n<variantRecordDataTypes>\n<variantRecordData><name>V</name><discriminant>k</discriminant><dataType>Kind</dataType>\n{alts}<encoding>HLAvariantRecord</encoding></variantRecordData>\n</variantRecordDataTypes>"
    )
}

#[test]
fn overlapping_variant_alternatives_are_refused() {
    let err = load(&variant(&[("[A..C]", "First"), ("C", "Second")])).unwrap_err();
    assert_eq!(
        err.kind,
        FomErrorKind::OverlappingAlternatives {
            variant: "V".into(),
            selector: "C".into(),
            alternatives: Box::new(["First".into(), "Second".into()]),
        }
    );
    assert_eq!(err.location.line, 12, "{err}");
    let err = load(&variant(&[("HLAother", "One"), ("A", "Two"), ("HLAother", "Three")])).unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::OverlappingAlternatives { .. }), "{err}");
    load(&variant(&[("[A..B]", "First"), ("C, D", "Second")])).unwrap();
}

#[test]
fn a_backward_selector_range_is_refused() {
    let err = load(&variant(&[("[C..A]", "Back"), ("D", "Other")])).unwrap_err();
    assert!(matches!(&err.kind, FomErrorKind::BackwardRange { range, .. } if range == "[C .. A]"), "{err}");
    assert_eq!(err.location.line, 12, "{err}");
}

fn record(name: &str, fields: &[(&str, &str)]) -> String {
    let fields: String = fields
        .iter()
        .map(|(n, t)| format!("<field><name>{n}</name><dataType>{t}</dataType></field>"))
        .collect();
    format!("<fixedRecordData><name>{name}</name>{fields}</fixedRecordData>\n")
}

fn array(name: &str, elem: &str, cardinality: &str) -> String {
    format!(
        "<arrayData><name>{name}</name><dataType>{elem}</dataType><cardinality>{cardinality}</cardinality><encoding>HLAvariableArray</encoding></arrayData>\n"
    )
}

#[test]
fn a_record_containing_itself_by_value_is_refused() {
    let direct = format!(
        "<fixedRecordDataTypes>\n{}</fixedRecordDataTypes>",
        record("Node", &[("value", "HLAinteger32BE"), ("next", "Node")])
    );
    let err = load(&direct).unwrap_err();
    assert!(
        matches!(&err.kind, FomErrorKind::ContainsItself { name, cycle } if name == "Node" && cycle == "Node -> Node"),
        "{err}"
    );
    assert_eq!(err.location.line, 4, "{err}");
    // Through another record and an array that can never be empty.
    let indirect = format!(
        "<arrayDataTypes>\n{}</arrayDataTypes>\n<fixedRecordDataTypes>\n{}{}</fixedRecordDataTypes>",
        array("AtLeastOne", "Outer", "[1..8]"),
        record("Outer", &[("inner", "Inner")]),
        record("Inner", &[("more", "AtLeastOne")])
    );
    let err = load(&indirect).unwrap_err();
    assert!(err.to_string().contains("AtLeastOne -> Outer -> Inner -> AtLeastOne"), "{err}");
}

#[test]
fn a_record_holding_itself_through_a_variable_array_is_a_recursive_type() {
    let tree = format!(
        "<arrayDataTypes>\n{}{}</arrayDataTypes>\n<fixedRecordDataTypes>\n{}</fixedRecordDataTypes>",
        array("Children", "Tree", "Dynamic"),
        array("Few", "Tree", "[0..4]"),
        record("Tree", &[("label", "HLAinteger32BE"), ("children", "Children"), ("few", "Few")])
    );
    load(&tree).unwrap();
}
