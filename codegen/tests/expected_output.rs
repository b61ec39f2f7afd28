//! The generator's output for a small hand-built FOM, compared with a checked-in file.
//! `CB3A_BLESS=1 cargo test -p cb3a-codegen --test expected_output` rewrites the file after
//! an intended change; review its diff like code (it is compiled by `generated_small.rs`).
#![allow(clippy::unwrap_used)]

#[path = "support/small_model.rs"]
mod small_model;

use std::path::Path;

#[test]
fn small_fom_generates_the_checked_in_source() {
    let model = small_model::small_model();
    let generated = cb3a_codegen::generate(&model, &cb3a_codegen::Options::default()).unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/expected/small.rs");
    if std::env::var_os("CB3A_BLESS").is_some() {
        std::fs::write(&path, &generated.source).unwrap();
    }
    let expected = std::fs::read_to_string(&path).unwrap();
    assert!(
        generated.source == expected,
        "generated source differs from {}; rerun with CB3A_BLESS=1",
        path.display()
    );
}

#[test]
fn clashes_are_reported_with_their_resolution() {
    let model = small_model::small_model();
    let generated = cb3a_codegen::generate(&model, &cb3a_codegen::Options::default()).unwrap();
    let w = generated.warnings.join("\n");
    assert!(w.contains("enumerator of `RangeEnum8` `Entity_Type_Kind` is `EntityTypeKind_5`"), "{w}");
    assert!(w.contains("enumerator of `RangeEnum8` `Unknown` is `Unknown_3`"), "{w}");
    assert!(w.contains("field of `MixedStruct` `Type` is `type_2`"), "{w}");
    assert!(
        w.contains("object class `HLAobjectRoot.Manager.HLAadjust` is `objects::ManagerHlaAdjust`"),
        "{w}"
    );
    assert!(
        w.contains("object class `HLAobjectRoot.Federate.HLAadjust` is `objects::FederateHlaAdjust`"),
        "{w}"
    );
    assert!(
        generated.notes.iter().any(|n| n.contains("LengthlessArray") && n.contains("RPRlengthlessArray"))
    );
}

#[test]
fn output_is_deterministic() {
    let model = small_model::small_model();
    let a = cb3a_codegen::generate_source(&model, &cb3a_codegen::Options::default()).unwrap();
    let b = cb3a_codegen::generate_source(&model, &cb3a_codegen::Options::default()).unwrap();
    assert_eq!(a, b);
    assert!(a.starts_with("// @generated"));
}

#[test]
fn semantics_can_be_left_out_but_fom_names_stay_in_the_docs() {
    let model = small_model::small_model();
    let with = cb3a_codegen::generate_source(&model, &cb3a_codegen::Options::default()).unwrap();
    let without = cb3a_codegen::generate_source(&model, &cb3a_codegen::Options { docs: false }).unwrap();
    assert!(with.contains("A record named like std's Result."));
    assert!(!without.contains("A record named like std's Result."));
    assert!(without.contains("#[doc = \"Result (fixedRecordData)\"]"));
}
