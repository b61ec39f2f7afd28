//! The FOM of thesis Fig. 5.6 (IEEE 1516-2000 DTD style), written for this test from the
//! facts in brief/cb3a.md. As printed in the thesis the `<objectModel` start tag lacks its
//! `>` after `sponsor="Bassett"`: that text must be rejected at that line; fixed, it loads.
#![allow(clippy::unwrap_used)]

use cb3a_fom::{Dialect, FomErrorKind, Order, Sharing};

/// The sponsor line is line 4 of this text (1-based).
const AS_PRINTED: &str = r#"<?xml version="1.0"?>
<!DOCTYPE objectModel SYSTEM "HLA.dtd">
<objectModel DTDversion="1516.2" name="UAVSimTestbed" type="FOM" version="1.1" date="2008/3/24"
    sponsor="Bassett"
  <objects>
    <objectClass name="HLAobjectRoot">
      <attribute name="HLAprivilegeToDeleteObject"/>
      <objectClass name="GPSENSOR" sharing="PublishSubscribe">
        <attribute name="Longitude" dataType="HLAfloat64BE" updateType="Periodic" ownership="NoTransfer"
            sharing="PublishSubscribe" transportation="HLAbestEffort" order="Receive"/>
        <attribute name="Latitude" dataType="HLAfloat64BE" updateType="Periodic" ownership="NoTransfer"
            sharing="PublishSubscribe" transportation="HLAbestEffort" order="Receive"/>
        <attribute name="Altitude" dataType="HLAfloat64BE" updateType="Periodic" ownership="NoTransfer"
            sharing="PublishSubscribe" transportation="HLAbestEffort" order="Receive"/>
        <attribute name="Heading" dataType="HLAfloat64BE" updateType="Periodic" ownership="NoTransfer"
            sharing="PublishSubscribe" transportation="HLAbestEffort" order="Receive"/>
        <attribute name="GroundSpeed" dataType="HLAfloat64BE" updateType="Periodic" ownership="NoTransfer"
            sharing="PublishSubscribe" transportation="HLAbestEffort" order="Receive"/>
        <attribute name="Track" dataType="HLAfloat64BE" updateType="Periodic" ownership="NoTransfer"
            sharing="PublishSubscribe" transportation="HLAbestEffort" order="Receive"/>
      </objectClass>
    </objectClass>
  </objects>
</objectModel>
"#;

fn fixed() -> String {
    AS_PRINTED.replace("sponsor=\"Bassett\"\n", "sponsor=\"Bassett\">\n")
}

#[test]
fn as_printed_is_rejected_at_the_sponsor_line() {
    let err = cb3a_fom::parse_str(AS_PRINTED, "fig5.6.xml").unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::NotWellFormed { .. }), "{err}");
    assert_eq!(err.location.line, 4, "{err}");
    let msg = err.to_string();
    assert!(msg.starts_with("fig5.6.xml:4:"), "{msg}");
    assert!(msg.contains("objectModel") && msg.contains('>'), "says which tag lacks its `>`: {msg}");
}

#[test]
fn with_the_missing_bracket_it_loads() {
    let text = fixed();
    let module = cb3a_fom::parse_str(&text, "fig5.6.xml").unwrap();
    assert_eq!(module.dialect, Dialect::Ieee1516_2000);
    assert_eq!(module.identification.name, "UAVSimTestbed");
    assert_eq!(module.identification.model_type, "FOM");
    assert_eq!(module.identification.version, "1.1");
    assert_eq!(module.identification.date, "2008/3/24");
    assert_eq!(module.identification.sponsor, "Bassett");

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("UAVSimTestbed.xml");
    std::fs::write(&path, &text).unwrap();
    let fom = cb3a_fom::load_modules(&[&path]).unwrap();
    let gps = fom.object_class("GPSENSOR").expect("GPSENSOR under HLAobjectRoot");
    assert_eq!(fom.object_classes[gps].qualified_name, "HLAobjectRoot.GPSENSOR");
    assert_eq!(fom.object_classes[gps].sharing, Sharing::PublishSubscribe);
    let own: Vec<&str> = fom.object_classes[gps].attributes.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(own, ["Longitude", "Latitude", "Altitude", "Heading", "GroundSpeed", "Track"]);
    let all: Vec<&str> = fom.all_attributes(gps).iter().map(|a| a.name.as_str()).collect();
    assert_eq!(all.first(), Some(&"HLAprivilegeToDeleteObject"));
    assert_eq!(all.len(), 7);
    let lon = &fom.object_classes[gps].attributes[0];
    assert_eq!(
        (lon.datatype.as_str(), lon.transportation.as_str(), lon.order),
        ("HLAfloat64BE", "HLAbestEffort", Order::Receive)
    );
}
