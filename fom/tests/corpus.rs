//! Every FOM file of `$FOM_CORPUS` parses, or fails with the error its defect calls for;
//! per-file declaration counts match `STATS.jsonl`.
#![allow(clippy::unwrap_used)]

mod common;

use cb3a_fom::{FomError, FomErrorKind, ObjectModel};
use std::collections::BTreeSet;
use std::path::Path;

fn kind(k: &FomErrorKind) -> &'static str {
    match k {
        FomErrorKind::Io { .. } => "Io",
        FomErrorKind::NotWellFormed { .. } => "NotWellFormed",
        FomErrorKind::UnsupportedFormat { .. } => "UnsupportedFormat",
        FomErrorKind::FedSyntax { .. } => "FedSyntax",
        FomErrorKind::TooDeep { .. } => "TooDeep",
        FomErrorKind::Missing { .. } => "Missing",
        FomErrorKind::Empty { .. } => "Empty",
        FomErrorKind::BadNumber { .. } => "BadNumber",
        FomErrorKind::BadCardinality { .. } => "BadCardinality",
        FomErrorKind::BadEndian { .. } => "BadEndian",
        FomErrorKind::BadValue { .. } => "BadValue",
        FomErrorKind::Duplicate { .. } => "Duplicate",
        FomErrorKind::UnresolvedDatatype { .. } => "UnresolvedDatatype",
        FomErrorKind::WrongDatatypeKind { .. } => "WrongDatatypeKind",
        FomErrorKind::UnresolvedEnumerator { .. } => "UnresolvedEnumerator",
        FomErrorKind::Undefined { .. } => "Undefined",
        FomErrorKind::ConflictingDefinition { .. } => "ConflictingDefinition",
        FomErrorKind::EnumeratorOutOfRange { .. } => "EnumeratorOutOfRange",
        FomErrorKind::OverlappingAlternatives { .. } => "OverlappingAlternatives",
        FomErrorKind::BackwardRange { .. } => "BackwardRange",
        FomErrorKind::ContainsItself { .. } => "ContainsItself",
        FomErrorKind::UnknownElement { .. } => "UnknownElement",
    }
}

const DT: &str = "portico/resources/test-data/fom/ieee1516e/datatypes/";

/// Files that must not parse: (path, error kind, line, text the message must contain).
/// The Portico datatypes/ files have one defect each; the others are named in foms/README.md
/// as broken, or are justified below.
const BROKEN: &[(&str, &str, u32, &str)] = &[
    (
        "certi/test/testFederate/testFederation1516-2010.xml",
        "NotWellFormed",
        61,
        "expected </interactions>, found </interactionClass>",
    ),
    ("portico/resources/test-data/fom/testfom-invalid.xml", "Missing", 17, "<objectClass> has no name"),
    (
        "portico/resources/test-data/fom/testfom-unbalanced.fed",
        "FedSyntax",
        6,
        "expected a keyword after `(`",
    ),
    (
        "portico/resources/test-data/cpptest/hla13/etc/testfom-invalid.fed",
        "FedSyntax",
        6,
        "expected a keyword",
    ),
    (
        "portico/resources/test-data/cpptest/ieee1516/etc/testfom-invalid.fed",
        "FedSyntax",
        6,
        "expected a keyword",
    ),
    (
        "portico/resources/test-data/cpptest/ieee1516e/etc/testfom-invalid.fed",
        "FedSyntax",
        6,
        "expected a keyword",
    ),
    (
        "portico/resources/test-data/fom/testfom-badcomment.fed",
        "FedSyntax",
        9,
        "comment must start with `;;`",
    ),
    ("portico/resources/test-data/fom/testfom-randomtext.fed", "FedSyntax", 9, "unexpected text `RANDOM`"),
    ("portico/resources/test-data/fom/testfom-undefinedAttributeOrder.fed", "BadValue", 14, "NoSuchOrder"),
    (
        "portico/resources/test-data/fom/testfom-undefinedAttributeSpace.fed",
        "Undefined",
        14,
        "routing space `NoSuchSpace`",
    ),
    (
        "portico/resources/test-data/fom/testfom-undefinedAttributeTransport.fed",
        "BadValue",
        14,
        "noSuchTransport",
    ),
    ("portico/resources/test-data/fom/testfom-undefinedInteractionOrder.fed", "BadValue", 18, "NoSuchOrder"),
    ("portico/resources/test-data/fom/testfom-undefinedInteractionSpace.fed", "Undefined", 18, "NoSuchSpace"),
    (
        "portico/resources/test-data/fom/testfom-undefinedInteractionTransport.fed",
        "BadValue",
        18,
        "NoSuchTransport",
    ),
    // Justified: the IEEE DIF template itself, all placeholders (sharing="xxx", size="").
    ("certi/xml/ieee1516-2000/1516_2-2000/OMT-DIF.xml", "BadValue", 34, "bad sharing `xxx`"),
    // Justified: CERTI pasted the DIF template's datatype table (name="nmtoken" size="").
    ("certi/test/testFederate/testFederation.xml", "Empty", 81, "<basicData> has an empty size"),
    ("certi/test/utility/T2000.xml", "Empty", 81, "<basicData> has an empty size"),
    // Justified: enumeratedData ASNflightRule has no representation (OpenRTI ignores datatypes).
    ("openrti/tests/rti1516/fdd.xml", "Missing", 2338, "<enumeratedData> has no representation"),
];

/// Portico datatypes/ files with a defect the parser sees: (file, kind, line, message text).
const BROKEN_DATATYPES: &[(&str, &str, u32, &str)] = &[
    ("arrayCardinalityEmpty.xml", "Empty", 25, "empty cardinality"),
    ("arrayCardinalityMissing.xml", "Missing", 21, "has no cardinality"),
    ("arrayCardinalityNegative.xml", "BadCardinality", 24, "`-6`"),
    ("arrayCardinalityNonNumeric.xml", "BadCardinality", 24, "`four`"),
    ("arrayDatatypeEmpty.xml", "Empty", 24, "<arrayData> has an empty dataType"),
    ("arrayDatatypeMissing.xml", "Missing", 21, "<arrayData> has no dataType"),
    ("arrayNameEmpty.xml", "Empty", 23, "<arrayData> has an empty name"),
    ("arrayNameMissing.xml", "Missing", 21, "<arrayData> has no name"),
    ("basicNameEmpty.xml", "Empty", 20, "<basicData> has an empty name"),
    ("basicNameMissing.xml", "Missing", 18, "<basicData> has no name"),
    ("basicSizeEmpty.xml", "Empty", 21, "<basicData> has an empty size"),
    ("basicSizeMissing.xml", "Missing", 18, "<basicData> has no size"),
    ("basicSizeNegative.xml", "BadNumber", 21, "`-16`"),
    ("basicSizeNonNumeric.xml", "BadNumber", 21, "`sixteen`"),
    ("enumeratedEnumeratorNameEmpty.xml", "Empty", 26, "<enumerator> has an empty name"),
    ("enumeratedEnumeratorNameMissing.xml", "Missing", 24, "<enumerator> has no name"),
    ("enumeratedEnumeratorValueEmpty.xml", "Empty", 27, "<enumerator> has an empty value"),
    ("enumeratedEnumeratorValueMissing.xml", "Missing", 24, "<enumerator> has no value"),
    ("enumeratedEnumeratorValueNonNumeric.xml", "BadNumber", 26, "`one`"),
    ("enumeratedNameEmpty.xml", "Empty", 22, "<enumeratedData> has an empty name"),
    ("enumeratedNameMissing.xml", "Missing", 20, "<enumeratedData> has no name"),
    ("enumeratedNoEnumerators.xml", "Missing", 20, "has no enumerator"),
    ("enumeratedRepresentationEmpty.xml", "Empty", 23, "empty representation"),
    ("enumeratedRepresentationMissing.xml", "Missing", 20, "has no representation"),
    ("fixedRecordFieldDatatypeEmpty.xml", "Empty", 29, "<field> has an empty dataType"),
    ("fixedRecordFieldDatatypeMissing.xml", "Missing", 26, "<field> has no dataType"),
    ("fixedRecordFieldNameEmpty.xml", "Empty", 28, "<field> has an empty name"),
    ("fixedRecordFieldNameMissing.xml", "Missing", 26, "<field> has no name"),
    ("fixedRecordNameEmpty.xml", "Empty", 24, "<fixedRecordData> has an empty name"),
    ("fixedRecordNameMissing.xml", "Missing", 22, "<fixedRecordData> has no name"),
    ("simpleNameEmpty.xml", "Empty", 21, "<simpleData> has an empty name"),
    ("simpleNameMissing.xml", "Missing", 20, "<simpleData> has no name"),
    ("simpleRepresentationEmpty.xml", "Empty", 23, "empty representation"),
    ("simpleRepresentationMissing.xml", "Missing", 20, "has no representation"),
    ("variantRecordAlternativeDatatypeEmpty.xml", "Empty", 31, "<alternative> has an empty dataType"),
    ("variantRecordAlternativeDatatypeMissing.xml", "Missing", 27, "<alternative> has no dataType"),
    ("variantRecordAlternativeEnumeratorEmpty.xml", "Empty", 29, "<alternative> has an empty enumerator"),
    ("variantRecordAlternativeEnumeratorMissing.xml", "Missing", 27, "<alternative> has no enumerator"),
    ("variantRecordAlternativeNameEmpty.xml", "Empty", 30, "<alternative> has an empty name"),
    ("variantRecordAlternativeNameMissing.xml", "Missing", 27, "<alternative> has no name"),
];

/// Portico datatypes/ files that parse (one module need not be complete) but whose
/// references fail once merged: (file, kind, text the message must contain).
const BROKEN_REFERENCES: &[(&str, &str, &str)] = &[
    (
        "arrayDatatypeDoesntExist.xml",
        "UnresolvedDatatype",
        "`DoesNotExist` referenced by element type of array datatype FixedArray",
    ),
    (
        "enumeratedRepresentationDoesntExist.xml",
        "UnresolvedDatatype",
        "`DoesNotExist` referenced by representation of enumerated datatype WaiterTasks",
    ),
    (
        "fixedRecordFieldDatatypeDoesntExist.xml",
        "UnresolvedDatatype",
        "`DoesNotExist` referenced by field FirstField of fixed record FixedRecordExample",
    ),
    (
        "simpleRepresentationDoesntExist.xml",
        "UnresolvedDatatype",
        "`NotMyType` referenced by representation of simple datatype int16",
    ),
    (
        "variantRecordAlternativeDatatypeDoesntExist.xml",
        "UnresolvedDatatype",
        "`DoesNotExist` referenced by alternative AlternativeOne",
    ),
    (
        "variantRecordAlternativeEnumeratorDoesntExist.xml",
        "UnresolvedEnumerator",
        "enumerator `DoesNotExist` is not in `WaiterTasks`",
    ),
    ("enumeratedRepresentationNotABasicType.xml", "WrongDatatypeKind", "`HLAhandleList`"),
    ("simpleRepresentationNotABasicType.xml", "WrongDatatypeKind", "`HLAboolean`"),
];

fn rel(root: &Path, p: &Path) -> String {
    p.strip_prefix(root).unwrap_or(p).to_string_lossy().replace('\\', "/")
}

fn counts(m: &ObjectModel) -> [u64; 4] {
    [
        m.object_classes.len() as u64,
        m.object_classes.iter().map(|c| c.attributes.len() as u64).sum(),
        m.interaction_classes.len() as u64,
        m.interaction_classes.iter().map(|c| c.parameters.len() as u64).sum(),
    ]
}

fn check_error(file: &str, err: &FomError, want_kind: &str, want_line: Option<u32>, want_text: &str) {
    assert_eq!(kind(&err.kind), want_kind, "{file}: {err}");
    if let Some(line) = want_line {
        assert_eq!(err.location.line, line, "{file}: {err}");
    }
    let msg = err.to_string();
    assert!(msg.contains(want_text), "{file}: message should contain {want_text:?}: {msg}");
    assert!(msg.contains(&format!(":{}:", err.location.line)), "message carries file:line:col: {msg}");
}

fn broken_entry(file: &str) -> Option<(&'static str, u32, &'static str)> {
    BROKEN.iter().find(|b| b.0 == file).map(|b| (b.1, b.2, b.3)).or_else(|| {
        let name = file.strip_prefix(DT)?;
        BROKEN_DATATYPES.iter().find(|b| b.0 == name).map(|b| (b.1, b.2, b.3))
    })
}

#[test]
fn every_stats_file_parses_with_the_declared_counts_or_fails_as_it_should() {
    let Some(root) = common::corpus() else { return };
    let stats = std::fs::read_to_string(root.join("STATS.jsonl")).unwrap();
    let mut checked = 0;
    for line in stats.lines().filter(|l| !l.trim().is_empty()) {
        let v: serde_json::Value = serde_json::from_str(line).unwrap();
        let file = v["file"].as_str().unwrap().trim_start_matches("./").to_string();
        if !(file.ends_with(".xml") || file.ends_with(".fed")) {
            continue;
        }
        checked += 1;
        let result = cb3a_fom::parse_file(root.join(&file));
        if let Some((k, line, text)) = broken_entry(&file) {
            let err = result.expect_err(&file);
            check_error(&file, &err, k, Some(line), text);
            continue;
        }
        let m = result.unwrap_or_else(|e| panic!("{file}: {e}"));
        let want = ["objectClasses", "attributes", "interactionClasses", "parameters"]
            .map(|k| v[k].as_u64().unwrap_or_else(|| panic!("{file}: STATS has no {k}")));
        assert_eq!(counts(&m), want, "{file}: [object classes, attributes, interactions, parameters]");
        assert!(m.sources.iter().any(|s| s.ends_with(&file)), "{file}: sources {:?}", m.sources);
    }
    cb3a_test_support::fixtures::ran("FOM corpus (STATS.jsonl)", checked, "FOM files");
    assert!(checked >= 220, "STATS.jsonl lists {checked} FOM files");
}

#[test]
fn files_beyond_stats_parse_too() {
    let Some(root) = common::corpus() else { return };
    let stats = std::fs::read_to_string(root.join("STATS.jsonl")).unwrap();
    let listed: BTreeSet<String> = stats
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter_map(|v| Some(v["file"].as_str()?.trim_start_matches("./").to_string()))
        .collect();
    let extra: Vec<_> =
        common::fom_files(&root).into_iter().filter(|p| !listed.contains(&rel(&root, p))).collect();
    for p in &extra {
        let m = cb3a_fom::parse_file(p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.sources.len(), 1, "{}", p.display());
    }
    println!("{} files not in STATS.jsonl parsed", extra.len());
}

#[test]
fn reference_defects_are_found_when_merged() {
    let Some(root) = common::corpus() else { return };
    let dir = root.join(DT);
    // Portico's own complete test module supplies what each one-defect file leaves out.
    let complete = cb3a_fom::parse_file(dir.join("datatypes.xml")).unwrap();
    cb3a_fom::merge(&[cb3a_fom::standard_mim(), complete.clone()]).expect("datatypes.xml itself is complete");
    for (name, want_kind, text) in BROKEN_REFERENCES {
        let module =
            cb3a_fom::parse_file(dir.join(name)).unwrap_or_else(|e| panic!("{name} parses alone: {e}"));
        let mut helper = complete.clone();
        helper.object_classes.clear();
        helper.interaction_classes.clear();
        helper.datatypes.retain(|d| module.datatype(d.name()).is_none());
        helper.reindex();
        let err = cb3a_fom::merge(&[cb3a_fom::standard_mim(), module, helper]).expect_err(name);
        check_error(name, &err, want_kind, None, text);
        assert!(err.location.file.ends_with(name), "{name}: error points into the broken file: {err}");
    }
}

#[test]
fn dialects_are_sniffed_from_content() {
    use cb3a_fom::Dialect::*;
    let Some(root) = common::corpus() else { return };
    for (file, dialect) in [
        ("certi/test/InteractiveFederate/1516-2010/Certi-Test-02.xml", Ieee1516_2000),
        ("certi/test/utility/T2010.xml", Ieee1516_2010),
        // No namespace, no DTDversion: attribute style decides.
        ("certi/scripts/HLAstandardMIM.xml", Ieee1516_2000),
        ("trickhla/sims/TrickHLA/SIM_sine/FOMs/S_FOMfile.xml", Ieee1516_2010),
        ("netn/v4.0-HLA4-1516-2025/NETN-BASE.xml", Ieee1516_2025),
        ("rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2000.xml", Ieee1516_2000),
        ("rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1.3.fed", Hla13Fed),
    ] {
        let m = cb3a_fom::parse_file(root.join(file)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(m.dialect, dialect, "{file}");
    }
    let omt =
        cb3a_fom::parse_file(root.join("rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1.3.omt")).unwrap_err();
    assert_eq!(kind(&omt.kind), "UnsupportedFormat", "{omt}");
    assert!(omt.to_string().contains("OMT 1.3"), "{omt}");
}

#[test]
fn real_file_quirks_are_read_faithfully() {
    use cb3a_fom::{Cardinality, DataType, EnumeratorSelector};
    let Some(root) = common::corpus() else { return };
    let restaurant =
        cb3a_fom::parse_file(root.join("certi/xml/ieee1516-2010/1516_2-2010/RestaurantFOMmodule.xml"))
            .unwrap();
    let variant = restaurant
        .datatypes
        .iter()
        .find_map(|d| match d {
            DataType::VariantRecord(v) if v.alternatives.iter().any(|a| a.name == "Rating") => Some(v),
            _ => None,
        })
        .expect("Restaurant's employee variant");
    let rating = variant.alternatives.iter().find(|a| a.name == "Rating").unwrap();
    assert_eq!(
        rating.selectors,
        [
            EnumeratorSelector::Range("Apprentice".into(), "Senior".into()),
            EnumeratorSelector::Name("Master".into())
        ]
    );
    let other = variant.alternatives.last().unwrap();
    assert_eq!(
        (other.selectors.as_slice(), other.datatype.as_deref()),
        (&[EnumeratorSelector::Other][..], None)
    );
    // Pretty-printed semantics come out as one line.
    for c in &restaurant.object_classes {
        assert!(!c.semantics.contains("  ") && !c.semantics.contains('\n'), "{}: {:?}", c.name, c.semantics);
    }

    let mim = cb3a_fom::parse_file(root.join("openrti/share/rti1516e/HLAstandardMIM.xml")).unwrap();
    match mim.datatype("HLAtoken") {
        Some(DataType::Array(a)) => assert_eq!(a.cardinality, [Cardinality::Fixed(0)]),
        other => panic!("HLAtoken: {other:?}"),
    }
    let edge = cb3a_fom::parse_file(
        root.join("portico/resources/test-data/cpptest/ieee1516e/etc/datatypeEdgecases.xml"),
    );
    assert!(edge.is_ok(), "{edge:?}");
}
