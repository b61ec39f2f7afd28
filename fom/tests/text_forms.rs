//! The forms a FOM's text arrives in from other tools: byte-order marks, Windows line ends.
#![allow(clippy::unwrap_used)]

use cb3a_fom::{FomErrorKind, parse_file, parse_str};

const SMALL: &str = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<objectModel xmlns=\"http://standards.ieee.org/IEEE1516-2010\">\n  <objects>\n    <objectClass>\n      <name>HLAobjectRoot</name>\n      <objectClass>\n        <name>Plane</name>\n        <attribute><name>Speed</name><dataType>HLAfloat64BE</dataType></attribute>\n      </objectClass>\n    </objectClass>\n  </objects>\n</objectModel>\n";

#[test]
fn a_byte_order_mark_is_read_past_with_either_line_end() {
    for (label, text) in [("LF", SMALL.to_string()), ("CRLF", SMALL.replace('\n', "\r\n"))] {
        let with_bom = format!("\u{feff}{text}");
        let model = parse_str(&with_bom, "bom.xml").unwrap_or_else(|e| panic!("{label}: {e}"));
        let plane = model.object_classes.iter().find(|c| c.name == "Plane").unwrap();
        assert_eq!(plane.attributes[0].datatype, "HLAfloat64BE", "{label}");
        // Lines are still counted from the file's first line.
        assert_eq!(plane.location.line, 6, "{label}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bom.xml");
        std::fs::write(&path, with_bom.as_bytes()).unwrap();
        parse_file(&path).unwrap_or_else(|e| panic!("{label} from a file: {e}"));
    }
}

#[test]
fn a_byte_order_mark_does_not_hide_a_real_error_later() {
    let broken = SMALL.replace("<name>Plane</name>", "<name>Plane</nam>");
    let err = parse_str(&format!("\u{feff}{broken}"), "bom.xml").unwrap_err();
    assert!(matches!(err.kind, FomErrorKind::NotWellFormed { .. }), "{err}");
    assert_eq!(err.location.line, 7, "{err}");
    assert!(err.to_string().contains("</nam>"), "{err}");
}
