//! Module merging: scaffolding, extension, identical re-declaration, conflicts, and the
//! real module sets (RPR 2.0 Annex A, NETN v4 on RPR, the NETN+RPR merged file).
#![allow(clippy::unwrap_used)]

mod common;

use cb3a_fom::{FomErrorKind, ObjectModel, merge, parse_str, standard_mim};
use std::path::{Path, PathBuf};

fn module(file: &str, objects: &str, datatypes: &str) -> ObjectModel {
    let text = format!(
        r#"<?xml version="1.0"?>
<objectModel xmlns="http://standards.ieee.org/IEEE1516-2010">
  <modelIdentification><name>{file}</name><type>FOM</type><version>1</version></modelIdentification>
  <objects>
    <objectClass><name>HLAobjectRoot</name>
{objects}
    </objectClass>
  </objects>
  <dataTypes><simpleDataTypes>
{datatypes}
  </simpleDataTypes></dataTypes>
</objectModel>
"#
    );
    parse_str(&text, file).unwrap_or_else(|e| panic!("{e}"))
}

fn attr(name: &str, datatype: &str) -> String {
    format!(
        "<attribute><name>{name}</name><dataType>{datatype}</dataType><updateType>Conditional</updateType><transportation>HLAreliable</transportation><order>Receive</order><semantics>about {name}</semantics></attribute>"
    )
}

fn simple(name: &str, representation: &str, semantics: &str) -> String {
    format!(
        "<simpleData><name>{name}</name><representation>{representation}</representation><units>m</units><semantics>{semantics}</semantics></simpleData>"
    )
}

#[test]
fn scaffolding_and_extension_unify_by_qualified_name() {
    let a = module(
        "a.xml",
        &format!("<objectClass><name>Vehicle</name>{}</objectClass>", attr("Speed", "HLAfloat64BE")),
        "",
    );
    // b re-declares Vehicle with nothing (scaffolding), adds an attribute to it and a subclass.
    let b = module(
        "b.xml",
        &format!(
            "<objectClass><name>Vehicle</name>{}<objectClass><name>Truck</name>{}</objectClass></objectClass>",
            attr("Colour", "HLAunicodeString"),
            attr("Load", "HLAinteger32BE")
        ),
        "",
    );
    let c = module("c.xml", "<objectClass><name>Vehicle</name></objectClass>", "");
    let fom = merge(&[standard_mim(), a, b, c]).unwrap();
    assert_eq!(fom.object_classes.iter().filter(|c| c.name == "Vehicle").count(), 1);
    let truck = fom.object_class("Vehicle.Truck").unwrap();
    let names: Vec<&str> = fom.all_attributes(truck).iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["HLAprivilegeToDeleteObject", "Speed", "Colour", "Load"]);
    let vehicle = fom.object_class("Vehicle").unwrap();
    assert_eq!(fom.object_classes[truck].parent, Some(vehicle));
    assert_eq!(
        fom.object_classes[vehicle].location.file.as_ref(),
        "a.xml",
        "first declaration keeps its place"
    );
    assert_eq!(fom.sources.len(), 4);
    assert_eq!(fom.identification.name, "a.xml", "named by its first own module, not the MIM");
}

#[test]
fn identical_redefinitions_merge_and_different_ones_name_both_files() {
    let one = module(
        "one.xml",
        &format!("<objectClass><name>P</name>{}</objectClass>", attr("X", "Meters")),
        &simple("Meters", "HLAfloat64BE", "metres"),
    );
    // Same wire meaning, different prose and layout: fine.
    let same = module(
        "same.xml",
        &format!("<objectClass><name>P</name>{}</objectClass>", attr("X", "Meters")),
        &simple("Meters", "HLAfloat64BE", "distance in   metres"),
    );
    merge(&[standard_mim(), one.clone(), same]).unwrap();

    let other_type = module("two.xml", "", &simple("Meters", "HLAfloat32BE", "metres"));
    let err = merge(&[standard_mim(), one.clone(), other_type]).unwrap_err();
    match &err.kind {
        FomErrorKind::ConflictingDefinition { what, name, first } => {
            assert_eq!((*what, name.as_str(), first.file.as_ref()), ("datatype", "Meters", "one.xml"));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(err.location.file.as_ref(), "two.xml");
    let msg = err.to_string();
    assert!(msg.starts_with("two.xml:") && msg.contains("one.xml:"), "names both files: {msg}");

    let other_attr = module(
        "three.xml",
        &format!("<objectClass><name>P</name>{}</objectClass>", attr("X", "HLAinteger32BE")),
        "",
    );
    let err = merge(&[standard_mim(), one, other_attr]).unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::ConflictingDefinition { what: "attribute", .. }), "{err}");
    let msg = err.to_string();
    assert!(
        msg.contains("HLAobjectRoot.P.X") && msg.contains("three.xml") && msg.contains("one.xml"),
        "{msg}"
    );
}

#[test]
fn mim_types_may_be_redeclared_identically() {
    let m = module(
        "redecl.xml",
        "",
        "<simpleData><name>HLAbyte</name><representation>HLAoctet</representation><semantics>Our words</semantics></simpleData>",
    );
    merge(&[standard_mim(), m]).unwrap();
    let bad = module(
        "bad.xml",
        "",
        "<simpleData><name>HLAbyte</name><representation>HLAinteger16BE</representation></simpleData>",
    );
    let err = merge(&[standard_mim(), bad]).unwrap_err();
    assert!(err.to_string().contains("<built-in HLAstandardMIM.xml>"), "{err}");
}

#[test]
fn unresolved_reference_names_reference_file_and_line() {
    let text = "<objectModel>\n<objects>\n<objectClass name=\"HLAobjectRoot\">\n  <objectClass name=\"Radar\">\n    <attribute name=\"Range\" dataType=\"Kilometres\"/>\n  </objectClass>\n</objectClass>\n</objects>\n</objectModel>\n";
    let m = parse_str(text, "radar.xml").unwrap();
    let err = merge(&[standard_mim(), m]).unwrap_err();
    match &err.kind {
        FomErrorKind::UnresolvedDatatype { name, used_by } => {
            assert_eq!(name, "Kilometres");
            assert_eq!(used_by, "attribute HLAobjectRoot.Radar.Range");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        err.to_string(),
        "radar.xml:5:5: unresolved datatype `Kilometres` referenced by attribute HLAobjectRoot.Radar.Range"
    );
}

fn xml_files(dir: &Path) -> Vec<PathBuf> {
    common::fom_files(dir).into_iter().filter(|p| p.extension().is_some_and(|e| e == "xml")).collect()
}

#[test]
fn rpr_annex_a_modules_merge_into_the_monolithic_fom() {
    let Some(root) = common::corpus() else { return };
    let modules = xml_files(&root.join("rpr2.0-siso/annexA-normative-modules-1516-2010"));
    assert_eq!(modules.len(), 14);
    let fom = cb3a_fom::load_modules(&modules).unwrap_or_else(|e| panic!("{e}"));
    let mono =
        cb3a_fom::load_modules(&[root.join("rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2010.xml")])
            .unwrap();
    for c in &mono.object_classes {
        let Some(i) = fom.object_class(&c.qualified_name) else {
            panic!("modules lack {}", c.qualified_name)
        };
        let mine: Vec<_> = fom.object_classes[i].attributes.iter().map(|a| (&a.name, &a.datatype)).collect();
        let theirs: Vec<_> = c.attributes.iter().map(|a| (&a.name, &a.datatype)).collect();
        assert_eq!(mine, theirs, "{}", c.qualified_name);
    }
    let aircraft = fom.object_class("BaseEntity.PhysicalEntity.Platform.Aircraft").unwrap();
    let all: Vec<&str> = fom.all_attributes(aircraft).iter().map(|a| a.name.as_str()).collect();
    assert!(
        all.contains(&"EntityType") && all.contains(&"Spatial") && all.contains(&"AfterburnerOn"),
        "{all:?}"
    );
}

#[test]
fn netn_merged_with_rpr_loads() {
    let Some(root) = common::corpus() else { return };
    let dir = root.join("netn/merged-1516-2010");
    // The merged file uses EpochTime & co. from its companion NETN-MIM.xml.
    let fom = cb3a_fom::load_modules(&[dir.join("NETN-MIM.xml"), dir.join("NETN-Merged-With-RPR.xml")])
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(fom.object_classes.len() >= 110 && fom.interaction_classes.len() >= 194);
    let alone = cb3a_fom::load_modules(&[dir.join("NETN-Merged-With-RPR.xml")]).unwrap_err();
    assert!(
        matches!(&alone.kind, FomErrorKind::UnresolvedDatatype { name, .. } if name == "EpochTime"),
        "{alone}"
    );
}

fn netn_v4(root: &Path, names: &[&str]) -> Vec<PathBuf> {
    let mut files = xml_files(&root.join("rpr2.0-siso/annexA-normative-modules-1516-2010"));
    files.extend(names.iter().map(|n| root.join("netn/v4.0-1516-2010").join(n)));
    files
}

#[test]
fn netn_v4_adds_attributes_to_rpr_classes() {
    let Some(root) = common::corpus() else { return };
    let fom = cb3a_fom::load_modules(&netn_v4(&root, &["NETN-BASE.xml", "NETN-ENTITY.xml"]))
        .unwrap_or_else(|e| panic!("{e}"));
    // NETN-BASE adds UniqueId to HLAobjectRoot; NETN-ENTITY adds to RPR's BaseEntity.
    let root_class = fom.object_class("HLAobjectRoot").unwrap();
    assert!(fom.object_classes[root_class].attributes.iter().any(|a| a.name == "UniqueId"));
    let base = fom.object_class("BaseEntity").unwrap();
    let own = &fom.object_classes[base].attributes;
    assert!(own.iter().any(|a| a.location.file.contains("RPR-Base")), "RPR's own attributes stay");
    assert!(own.iter().any(|a| a.location.file.contains("NETN-ENTITY")), "NETN-ENTITY's are added");
}

/// NETN v4 modules each extend `EntityControlActionEnum` with their own enumerators: HLA 4
/// style, not expressible in 1516-2010 merging, which is why AMSP-04 ships a merged file.
#[test]
fn netn_v4_enumeration_extensions_conflict_naming_both_files() {
    let Some(root) = common::corpus() else { return };
    let all: Vec<String> = xml_files(&root.join("netn/v4.0-1516-2010"))
        .iter()
        .filter_map(|p| Some(p.file_name()?.to_str()?.to_string()))
        .collect();
    let names: Vec<&str> = all.iter().map(String::as_str).collect();
    let err = cb3a_fom::load_modules(&netn_v4(&root, &names)).unwrap_err();
    match &err.kind {
        FomErrorKind::ConflictingDefinition { what: "datatype", name, first } => {
            assert_eq!(name, "EntityControlActionEnum");
            assert!(first.file.ends_with("NETN-AIS.xml"), "{err}");
        }
        other => panic!("{other:?}"),
    }
    assert!(err.location.file.ends_with("NETN-CBRN.xml"), "{err}");
}

#[test]
fn built_in_mim_agrees_with_the_standard_mim_files() {
    let Some(root) = common::corpus() else { return };
    for file in [
        "openrti/share/rti1516e/HLAstandardMIM.xml",
        "portico/resources/test-data/fom/ieee1516e/HLAstandardMIM.xml",
        "certi/xml/ieee1516-2010/1516_1-2010/HLAstandardMIM.xml",
    ] {
        let theirs = cb3a_fom::parse_file(root.join(file)).unwrap();
        // Merging re-declares every class, attribute, parameter and datatype: any difference
        // in meaning would be a ConflictingDefinition.
        let fom = merge(&[standard_mim(), theirs.clone()]).unwrap_or_else(|e| panic!("{file}: {e}"));
        let mine = standard_mim();
        assert_eq!(fom.object_classes.len(), mine.object_classes.len(), "{file}");
        assert_eq!(fom.interaction_classes.len(), mine.interaction_classes.len(), "{file}");
        for c in &theirs.interaction_classes {
            assert!(mine.interaction_class(&c.qualified_name).is_some(), "{file}: {}", c.qualified_name);
        }
    }
}

#[test]
fn space_fom_modules_resolve_each_other() {
    let Some(root) = common::corpus() else { return };
    let dir = root.join("trickhla/FOMs/SpaceFOM");
    let files: Vec<PathBuf> = ["datatypes", "switches", "environment", "entity", "management"]
        .iter()
        .map(|m| dir.join(format!("SISO_SpaceFOM_{m}.xml")))
        .collect();
    // Alone, the entity module lacks the datatypes module's types...
    let alone = cb3a_fom::load_modules(&files[3..4]).unwrap_err();
    assert!(matches!(alone.kind, FomErrorKind::UnresolvedDatatype { .. }), "{alone}");
    // ...together they form a complete federation.
    let fom = cb3a_fom::load_modules(&files).unwrap_or_else(|e| panic!("{e}"));
    assert!(fom.object_class("PhysicalEntity").is_some());
}

/// A 1516-2000 FOM carries the 2000 edition of the MIM (no MOM dimensions, older types);
/// loading it keeps the built-in 2010 MIM's definitions instead of calling them conflicts.
#[test]
fn rpr_1516_2000_fom_loads_over_the_2010_mim() {
    let Some(root) = common::corpus() else { return };
    let path = root.join("rpr2.0-siso/annexB-informative/RPR_FOM_v2.0_1516-2000.xml");
    let fom = cb3a_fom::load_modules(&[&path]).unwrap_or_else(|e| panic!("{e}"));
    let federate = fom.object_class("HLAmanager.HLAfederate").unwrap();
    let handle =
        fom.object_classes[federate].attributes.iter().find(|a| a.name == "HLAfederateHandle").unwrap();
    assert_eq!(&*handle.location.file, "<built-in HLAstandardMIM.xml>");
    assert!(fom.object_class("BaseEntity.PhysicalEntity.Platform.Aircraft").is_some());
    // A 2010 module gets no such licence: see identical_redefinitions_merge_and_different_ones_name_both_files.
}
