//! What users see when a FOM is wrong: `file:line:col: message`, naming the culprit.
#![allow(clippy::unwrap_used)]

use cb3a_fom::{DataType, EnumeratorSelector, FomErrorKind, Order, parse_file, parse_str};

#[test]
fn display_is_file_line_column_message() {
    let err =
        parse_str("<objectModel>\n  <objects>\n    <objectClass>\n  </objects>\n</objectModel>", "bad.xml")
            .unwrap_err();
    assert_eq!(
        err.to_string(),
        "bad.xml:4:3: XML is not well-formed: expected </objectClass>, found </objects>"
    );
}

#[test]
fn unclosed_document_names_the_open_element_and_its_line() {
    let err = parse_str("<objectModel>\n<objects>\n", "cut.xml").unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::NotWellFormed { .. }));
    assert!(err.to_string().contains("<objects> opened at line 2 is never closed"), "{err}");
}

#[test]
fn unsupported_formats_say_what_the_file_is() {
    let xsd = parse_str("<xs:schema xmlns:xs=\"http://www.w3.org/2001/XMLSchema\"/>", "omt.xsd").unwrap_err();
    assert!(
        matches!(&xsd.kind, FomErrorKind::UnsupportedFormat { found } if found.contains("XML Schema")),
        "{xsd}"
    );
    let omt = parse_str("(DIF HLA-OMT v1.3 (TYPE Single))\n(ObjectModel (Name \"x\"))", "x.omt").unwrap_err();
    assert!(omt.to_string().contains("OMT 1.3"), "{omt}");
    let text = parse_str("hello", "x.txt").unwrap_err();
    assert!(text.to_string().contains("neither XML nor an HLA 1.3 FED file"), "{text}");
    let io = parse_file("/nonexistent/dir/fom.xml").unwrap_err();
    assert!(
        matches!(io.kind, FomErrorKind::Io { .. })
            && io.to_string().starts_with("/nonexistent/dir/fom.xml: cannot read file"),
        "{io}"
    );
}

#[test]
fn bad_values_are_named_with_their_place() {
    let text = "<objectModel>\n<dataTypes><arrayDataTypes>\n<arrayData name=\"A\" dataType=\"HLAbyte\"\n  cardinality=\"[9..2]\"/>\n</arrayDataTypes></dataTypes></objectModel>";
    let err = parse_str(text, "card.xml").unwrap_err();
    assert_eq!(err.kind, FomErrorKind::BadCardinality { value: "[9..2]".into() });
    assert_eq!(err.location.line, 3);
    let text = "<objectModel><dataTypes><basicDataRepresentations>\n<basicData><name>B</name><size>16</size>\n<endian>Middle</endian></basicData></basicDataRepresentations></dataTypes></objectModel>";
    let err = parse_str(text, "endian.xml").unwrap_err();
    assert_eq!(
        (err.kind.clone(), err.location.line),
        (FomErrorKind::BadEndian { value: "Middle".into() }, 3)
    );
    let text = "<objectModel><objects><objectClass><name>HLAobjectRoot</name>\n<attribute><name>a</name><order>Sometimes</order></attribute></objectClass></objects></objectModel>";
    let err = parse_str(text, "order.xml").unwrap_err();
    assert!(
        matches!(&err.kind, FomErrorKind::BadValue { field, value, .. } if field == "order" && value == "Sometimes"),
        "{err}"
    );
}

#[test]
fn a_module_may_not_define_one_name_two_ways() {
    let text = "<objectModel><dataTypes><simpleDataTypes>\n<simpleData name=\"T\" representation=\"HLAoctet\"/>\n<simpleData name=\"T\" representation=\"HLAoctet\" semantics=\"same\"/>\n<simpleData name=\"T\" representation=\"HLAinteger32BE\"/>\n</simpleDataTypes></dataTypes></objectModel>";
    let err = parse_str(text, "dup.xml").unwrap_err();
    match &err.kind {
        FomErrorKind::Duplicate { what: "datatype", name, first } => {
            assert_eq!((name.as_str(), first.line), ("T", 2))
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(err.location.line, 4, "points at the second, different definition");
}

#[test]
fn both_styles_mix_per_element() {
    // CERTI mixes attribute-style and element-style members in one file.
    let text = r#"<objectModel>
  <interactions><interactionClass><name>HLAinteractionRoot</name>
    <interactionClass name="Ping" order="TimeStamp" transportation="HLAbestEffort">
      <parameter><name>Seq</name><dataType>HLAinteger32BE</dataType></parameter>
      <parameter name="Stamp" dataType="HLAfloat64BE"/>
    </interactionClass>
  </interactionClass></interactions>
  <dataTypes><enumeratedDataTypes>
    <enumeratedData name="Mode" representation="HLAoctet">
      <enumerator name="Off" values="0"/>
      <enumerator><name>On</name><value>1</value><value>2</value></enumerator>
    </enumeratedData>
  </enumeratedDataTypes><variantRecordDataTypes>
    <variantRecordData name="V" discriminant="M" dataType="Mode" encoding="HLAvariantRecord">
      <alternative enumerator="On" name="level" dataType="HLAoctet"/>
      <alternative enumerator="HLAother" name="none" dataType="NA"/>
    </variantRecordData>
  </variantRecordDataTypes></dataTypes>
</objectModel>"#;
    let m = parse_str(text, "mixed.xml").unwrap();
    let ping = &m.interaction_classes[m.interaction_class("Ping").unwrap()];
    assert_eq!((ping.order, ping.transportation.as_str()), (Order::TimeStamp, "HLAbestEffort"));
    let names: Vec<_> = ping.parameters.iter().map(|p| (p.name.as_str(), p.datatype.as_str())).collect();
    assert_eq!(names, [("Seq", "HLAinteger32BE"), ("Stamp", "HLAfloat64BE")]);
    match m.datatype("Mode") {
        Some(DataType::Enumerated(e)) => assert_eq!(e.enumerators[1].values, [1, 2]),
        other => panic!("{other:?}"),
    }
    match m.datatype("V") {
        Some(DataType::VariantRecord(v)) => {
            assert_eq!(v.alternatives[0].selectors, [EnumeratorSelector::Name("On".into())]);
            assert_eq!(
                (v.alternatives[1].selectors.as_slice(), v.alternatives[1].datatype.as_ref()),
                (&[EnumeratorSelector::Other][..], None)
            );
        }
        other => panic!("{other:?}"),
    }
    cb3a_fom::merge(&[cb3a_fom::standard_mim(), m]).unwrap();
}

#[test]
fn fed_files_become_models_without_datatypes() {
    let text = ";; a federation\n(FED\n  (Federation Demo)\n  (FEDversion v1.3)\n  (spaces (space Geo (dimension X) (dimension Y)))\n  (objects\n    (class ObjectRoot\n      (attribute privilegeToDelete reliable timestamp)\n      (class Plane (attribute Pos best_effort receive Geo))))\n  (interactions\n    (class InteractionRoot reliable timestamp\n      (class Fire reliable receive (parameter Target)))))\n";
    let m = parse_str(text, "demo.fed").unwrap();
    assert_eq!(m.dialect, cb3a_fom::Dialect::Hla13Fed);
    assert_eq!(m.identification.name, "Demo");
    let plane = &m.object_classes
        [m.object_classes.iter().position(|c| c.qualified_name == "ObjectRoot.Plane").unwrap()];
    let pos = &plane.attributes[0];
    assert_eq!(
        (pos.datatype.as_str(), pos.transportation.as_str(), pos.order),
        ("", "HLAbestEffort", Order::Receive)
    );
    assert_eq!(pos.dimensions, ["X", "Y"]);
    assert_eq!(pos.location.line, 9);
    let fire = m.interaction_classes.iter().find(|c| c.name == "Fire").unwrap();
    assert_eq!(fire.parameters[0].name, "Target");
    let err = parse_str("(FED (objects (class ObjectRoot (attribute a reliable timestamp)))", "short.fed")
        .unwrap_err();
    assert!(err.to_string().contains("`(FED` opened at line 1 is never closed"), "{err}");
}

#[test]
fn undeclared_transportation_and_dimension_are_named() {
    let with = |transport: &str, dims: &str| {
        format!(
            "<objectModel>\n<objects><objectClass name=\"HLAobjectRoot\">\n<attribute name=\"a\" dataType=\"HLAoctet\" transportation=\"{transport}\" dimensions=\"{dims}\"/>\n</objectClass></objects></objectModel>"
        )
    };
    let load =
        |text: String| cb3a_fom::merge(&[cb3a_fom::standard_mim(), parse_str(&text, "t.xml").unwrap()]);
    load(with("HLAbestEffort", "HLAfederate")).unwrap();
    let err = load(with("HLAcarrierPigeon", "NA")).unwrap_err();
    assert_eq!(err.kind, FomErrorKind::Undefined { what: "transportation", name: "HLAcarrierPigeon".into() });
    assert_eq!(err.location.line, 3);
    let err = load(with("HLAreliable", "Altitude")).unwrap_err();
    assert_eq!(err.kind, FomErrorKind::Undefined { what: "dimension", name: "Altitude".into() });
}

/// A hostile file of a few hundred kilobytes of open tags or parentheses used to overflow
/// the stack (an abort, not even a panic). It must be refused at the tag that goes too deep,
/// while the nesting real FOMs use still loads.
#[test]
fn nesting_beyond_the_limit_is_refused_where_it_happens() {
    let classes = |depth: usize| {
        let mut x = String::from("<objectModel><objects>\n<objectClass name=\"HLAobjectRoot\">\n");
        for i in 0..depth {
            x.push_str(&format!("<objectClass name=\"C{i}\">\n"));
        }
        x.push_str(&"</objectClass>".repeat(depth));
        x + "</objectClass></objects></objectModel>"
    };
    let ok = parse_str(&classes(40), "ok.xml").unwrap();
    assert_eq!(ok.object_classes.len(), 41);
    let err = parse_str(&classes(100_000), "deep.xml").unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::TooDeep { .. }), "{err}");
    // Line 1 opens the root and <objects>, line 2 HLAobjectRoot, line i + 3 class Ci: C253
    // on line 256 would be the 257th open element.
    assert_eq!(err.location.line, 256, "{err}");

    let mut leaf = String::from("<objectModel><dataTypes><basicDataRepresentations><basicData>");
    leaf.push_str(&"<x>".repeat(100_000));
    assert!(matches!(parse_str(&leaf, "leaf.xml").unwrap_err().kind, FomErrorKind::TooDeep { .. }));

    let mut fed = String::from("(FED (Federation x) (FEDversion v1.3) (objects (class ObjectRoot\n");
    fed.push_str(&"(class C ".repeat(100_000));
    let err = parse_str(&fed, "deep.fed").unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::TooDeep { .. }), "{err}");
    assert_eq!(err.location.line, 2, "{err}");
}
