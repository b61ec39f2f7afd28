//! Element names: a misspelt OMT element is an error naming its place and the name meant;
//! an element no OMT edition defines is kept as a warning; other namespaces are left alone.
#![allow(clippy::unwrap_used)]

use cb3a_fom::{FomErrorKind, load_modules, parse_str};

fn with_attribute(attribute: &str) -> String {
    format!(
        "<objectModel xmlns=\"http://standards.ieee.org/IEEE1516-2010\" xmlns:x=\"urn:vendor\">\n<objects>\n<objectClass>\n<name>HLAobjectRoot</name>\n<objectClass>\n<name>Plane</name>\n<attribute>\n<name>Speed</name>\n  {attribute}\n</attribute>\n</objectClass>\n</objectClass>\n</objects>\n</objectModel>\n"
    )
}

#[test]
fn a_misspelt_element_is_an_error_naming_line_column_and_the_known_name() {
    let err = parse_str(&with_attribute("<datatype>HLAfloat64BE</datatype>"), "typo.xml").unwrap_err();
    assert_eq!(
        err.kind,
        FomErrorKind::UnknownElement { name: "datatype".into(), suggestion: Some("dataType") }
    );
    assert_eq!((err.location.line, err.location.column), (9, 3), "{err}");
    assert_eq!(err.to_string(), "typo.xml:9:3: unknown OMT element <datatype>: did you mean <dataType>?");
    let err = parse_str(&with_attribute("<sharng>Publish</sharng>"), "typo.xml").unwrap_err();
    assert!(err.to_string().contains("did you mean <sharing>?"), "{err}");
}

#[test]
fn an_element_no_edition_defines_is_a_warning_and_foreign_namespaces_are_ignored() {
    let text = with_attribute("<dataType>HLAfloat64BE</dataType><vendorExtension>1</vendorExtension>");
    let model = parse_str(&text, "new.xml").unwrap();
    assert_eq!(model.warnings.len(), 1, "{:?}", model.warnings);
    let w = &model.warnings[0];
    assert!(
        matches!(&w.kind, FomErrorKind::UnknownElement { name, suggestion: None } if name == "vendorExtension")
    );
    assert_eq!(w.location.line, 9);
    // Warnings survive the merge, so `check` and `build.rs` can show them.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("new.xml");
    std::fs::write(&path, &text).unwrap();
    assert_eq!(load_modules(&[&path]).unwrap().warnings.len(), 1);
    let foreign = with_attribute("<dataType>HLAfloat64BE</dataType><x:datatype>whatever</x:datatype>");
    assert!(parse_str(&foreign, "foreign.xml").unwrap().warnings.is_empty());
}

#[test]
fn elements_of_every_edition_are_known() {
    // 2025 (HLA 4) additions and tool-written ones that real files carry.
    for element in
        ["<valueRequired>false</valueRequired>", "<copyright>c</copyright>", "<nameNotes>n</nameNotes>"]
    {
        let text = with_attribute(&format!("<dataType>HLAfloat64BE</dataType>{element}"));
        let model = parse_str(&text, "known.xml").unwrap();
        assert!(model.warnings.is_empty(), "{element}: {:?}", model.warnings);
    }
}
