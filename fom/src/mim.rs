//! The standard Management Initiation Module (IEEE 1516-2010), built in: every federation
//! starts from it, so modules may use `HLAinteger32BE`, `HLAunicodeString`, `HLAobjectRoot`...
//! without declaring them.

use crate::{Dialect, ObjectModel};
use std::sync::OnceLock;

/// The file name MIM locations carry.
pub(crate) const MIM_FILE: &str = "<built-in HLAstandardMIM.xml>";

const MIM_XML: &str = include_str!("mim/HLAstandardMIM.xml");

/// The standard MIM as a parsed module (parsed once, then cloned).
pub fn standard_mim() -> ObjectModel {
    static MIM: OnceLock<ObjectModel> = OnceLock::new();
    MIM.get_or_init(|| match crate::parse_str(MIM_XML, MIM_FILE) {
        Ok(m) => m,
        // The embedded text is ours and tested below; an empty model keeps this panic-free.
        Err(_) => {
            let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
            m.sources.push(MIM_FILE.into());
            m
        }
    })
    .clone()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BasicKind, DataType, Endian};

    #[test]
    fn embedded_mim_parses_and_validates() {
        let m = crate::parse_str(MIM_XML, MIM_FILE).expect("built-in MIM parses");
        crate::merge(std::slice::from_ref(&m)).expect("built-in MIM references resolve");
        assert_eq!(m.dialect, Dialect::Ieee1516_2010);
        let root = m.object_class("HLAobjectRoot").expect("root");
        assert_eq!(m.object_classes[root].attributes[0].name, "HLAprivilegeToDeleteObject");
        assert!(m.object_class("HLAmanager.HLAfederate").is_some());
        assert!(m.object_class("HLAmanager.HLAfederation").is_some());
        assert!(m.interaction_class("HLAmanager.HLAfederate.HLAreport.HLAreportServiceInvocation").is_some());
        assert!(m.interaction_class("HLAmanager.HLAfederation.HLAadjust.HLAsetSwitches").is_some());
        assert_eq!(m.interaction_classes.len(), 85, "the 2010 MIM has 85 interaction classes");
        for (name, bits, endian, kind) in [
            ("HLAoctet", 8, Endian::Big, BasicKind::Opaque),
            ("HLAinteger16LE", 16, Endian::Little, BasicKind::SignedInteger),
            ("HLAinteger64BE", 64, Endian::Big, BasicKind::SignedInteger),
            ("HLAfloat32LE", 32, Endian::Little, BasicKind::Float),
            ("HLAoctetPairBE", 16, Endian::Big, BasicKind::Opaque),
        ] {
            match m.datatype(name) {
                Some(DataType::Basic(b)) => {
                    assert_eq!((b.size_bits, b.endian, b.kind), (bits, endian, kind), "{name}")
                }
                other => panic!("{name}: {other:?}"),
            }
        }
        for name in
            ["HLAASCIIstring", "HLAunicodeString", "HLAopaqueData", "HLAtoken", "HLAboolean", "HLAbyte"]
        {
            assert!(m.datatype(name).is_some(), "{name}");
        }
        assert_eq!(
            m.transportations.iter().map(|t| (t.name.as_str(), t.reliable)).collect::<Vec<_>>(),
            [("HLAreliable", true), ("HLAbestEffort", false)]
        );
    }

    #[test]
    fn standard_mim_is_the_parsed_text() {
        assert_eq!(standard_mim(), crate::parse_str(MIM_XML, MIM_FILE).expect("parses"));
    }
}
