//! Values of generated types survive encode/decode, and some match bytes worked out by
//! hand from IEEE 1516.2 (fom-encoding.md §2). The RPR, MIM and NETN parts exist only when
//! the build saw FOM_CORPUS (the `fom_corpus` cfg set by build.rs).
#![allow(clippy::unwrap_used)]

use cb3a_fom::codec::HlaCodec;
use cb3a_fom::typed::{HlaAttributeUpdate, HlaInteractionClass, HlaObjectClass};

fn round_trip<T: HlaCodec + PartialEq + std::fmt::Debug>(v: &T) -> Vec<u8> {
    let bytes = v.to_hla_bytes();
    assert_eq!(&T::from_hla_bytes(&bytes).unwrap(), v);
    bytes
}

fn update_round_trip<U: HlaAttributeUpdate + PartialEq + std::fmt::Debug>(u: &U) -> Vec<(usize, Vec<u8>)> {
    let mut wire = Vec::new();
    u.encode_attributes(&mut wire);
    let pairs: Vec<(usize, &[u8])> = wire.iter().map(|(i, b)| (*i, b.as_slice())).collect();
    assert_eq!(&U::decode_attributes(&pairs).unwrap(), u);
    wire
}

#[test]
fn awkward_names_compile_and_round_trip() {
    use cb3a_codegen_corpus_compile::awkward::{interactions, objects, types};
    // {octet; i32 LE; f64}: 1, pad 3, LE int, f64 at 8.
    let v = types::Vehicle { kind: 1, distance: 0x0102_0304, speed: 1.0 };
    assert_eq!(round_trip(&v), [1, 0, 0, 0, 4, 3, 2, 1, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(round_trip(&types::RangeEnum::Unknown(99)), [99]);
    assert_eq!(types::RangeEnum::_40km.fom_name(), Some("40km"));
    assert_eq!(types::RangeEnum::Unknown_3.to_raw(), 3);
    let near = types::ValueVariant::Near(2.0);
    assert_eq!(round_trip(&near), [1, 0, 0, 0, 0, 0, 0, 0, 0x40, 0, 0, 0, 0, 0, 0, 0]);
    assert_eq!(
        round_trip(&types::ValueVariant::Anything(types::RangeEnum::Unknown(7), 0xab)),
        [7, 0, 0, 0, 0, 0, 0, 0, 0xab]
    );
    let update = objects::VehicleUpdate {
        r#type: Some("car".into()),
        value: Some(types::ValueVariant::Nothing),
        raw: Some(types::LengthlessOctets(vec![1, 2, 3])),
        ..Default::default()
    };
    let wire = update_round_trip(&update);
    let names = <objects::Vehicle as HlaObjectClass>::ATTRIBUTE_NAMES;
    let sent: Vec<&str> = wire.iter().map(|(i, _)| names[*i]).collect();
    assert_eq!(sent, ["type", "Value", "Raw"]);
    assert_eq!(objects::Result::TYPE, "type");
    assert_eq!(<objects::FederateAdjust as HlaObjectClass>::CLASS_NAME, "HLAobjectRoot.Federate.Adjust");
    let r = interactions::Result { r#match: -2, self_: v };
    let mut params = Vec::new();
    r.encode_parameters(&mut params);
    assert_eq!(params[0].1, [0xfe, 0xff, 0xff, 0xff]);
    let pairs: Vec<(usize, &[u8])> = params.iter().map(|(i, b)| (*i, b.as_slice())).collect();
    assert_eq!(interactions::Result::decode_parameters(&pairs).unwrap(), r);
}

#[test]
fn the_project_fom_generates_the_gps_sensor_class() {
    use cb3a_codegen_corpus_compile::uavsim::objects::{Gpsensor, GpsensorUpdate};
    assert_eq!(
        <Gpsensor as HlaObjectClass>::ATTRIBUTE_NAMES,
        [
            "HLAprivilegeToDeleteObject",
            "Longitude",
            "Latitude",
            "Altitude",
            "Heading",
            "GroundSpeed",
            "Track"
        ]
    );
    let update = GpsensorUpdate { latitude: Some(1.0), ..Default::default() };
    let wire = update_round_trip(&update);
    assert_eq!(wire, [(2, 1.0f64.to_be_bytes().to_vec())]);
}

#[cfg(fom_corpus)]
mod corpus {
    use super::*;
    use cb3a_codegen_corpus_compile::{mim, netn, rpr};

    #[test]
    fn rpr_record_matches_hand_computed_bytes() {
        use rpr::types::*;
        let t = EntityTypeStruct {
            entity_kind: 1,
            domain: 2,
            country_code: 0x00e1,
            category: 3,
            subcategory: 4,
            specific: 5,
            extra: 6,
        };
        // octet, octet, u16 BE (aligned to 2: already), then four octets.
        assert_eq!(round_trip(&t), [1, 2, 0x00, 0xe1, 3, 4, 5, 6]);
        let id = EntityIdentifierStruct {
            federate_identifier: FederateIdentifierStruct { site_id: 1, application_id: 2 },
            entity_number: 3,
        };
        assert_eq!(round_trip(&id), [0, 1, 0, 2, 0, 3]);
    }

    #[test]
    fn rpr_enum_keeps_unknown_values() {
        use rpr::types::ForceIdentifierEnum8 as F;
        assert_eq!(round_trip(&F::Friendly), [1]);
        assert_eq!(F::from_hla_bytes(&[0xee]).unwrap(), F::Unknown(0xee));
        assert_eq!(round_trip(&F::Unknown(0xee)), [0xee]);
    }

    #[test]
    fn rpr_spatial_variant_pads_after_the_discriminant() {
        use rpr::types::*;
        let s = SpatialVariantStruct::SpatialStatic(SpatialStaticStruct {
            world_location: WorldLocationStruct { x: 1.0, y: 2.0, z: 3.0 },
            is_frozen: RprBoolean::True,
            orientation: OrientationStruct { psi: 1.0, theta: 0.0, phi: -1.0 },
        });
        let bytes = round_trip(&s);
        // disc (octet) 1, 7 pad, 3 x f64, frozen octet at 32, 3 pad, 3 x f32 from 36.
        assert_eq!(bytes.len(), 48);
        assert_eq!(bytes[..8], [1, 0, 0, 0, 0, 0, 0, 0]);
        assert_eq!(bytes[8..16], 1.0f64.to_be_bytes());
        assert_eq!(bytes[32..36], [1, 0, 0, 0]);
        assert_eq!(bytes[36..40], 1.0f32.to_be_bytes());
        assert_eq!(bytes[44..48], (-1.0f32).to_be_bytes());
        // A dead-reckoning algorithm RPR does not list: kept with its bytes.
        let unknown = SpatialVariantStruct::from_hla_bytes(&[200, 9, 9]).unwrap();
        assert_eq!(
            unknown,
            SpatialVariantStruct::Unknown(DeadReckoningAlgorithmEnum8::Unknown(200), vec![9, 9])
        );
    }

    #[test]
    fn rpr_object_update_round_trips_by_index() {
        use rpr::objects::*;
        assert_eq!(<BaseEntity as HlaObjectClass>::CLASS_NAME, "HLAobjectRoot.BaseEntity");
        let mut entity = BaseEntity::default();
        entity.entity_type.country_code = 225;
        entity.spatial = rpr::types::SpatialVariantStruct::SpatialStatic(Default::default());
        let full = entity.to_update();
        let wire = update_round_trip(&full);
        assert_eq!(wire.len(), <BaseEntity as HlaObjectClass>::ATTRIBUTE_NAMES.len());
        let partial =
            BaseEntityUpdate { entity_type: Some(entity.entity_type.clone()), ..Default::default() };
        let wire = update_round_trip(&partial);
        let names = <BaseEntity as HlaObjectClass>::ATTRIBUTE_NAMES;
        assert_eq!(names[wire[0].0], BaseEntity::ENTITY_TYPE);
        let mut fresh = BaseEntity::default();
        fresh.apply(&partial);
        assert_eq!(fresh.entity_type, entity.entity_type);
    }

    #[test]
    fn mim_alone_has_the_standard_classes() {
        use mim::objects::*;
        assert_eq!(<HlaObjectRoot as HlaObjectClass>::ATTRIBUTE_NAMES, ["HLAprivilegeToDeleteObject"]);
        let f = HlaFederateUpdate { hla_federate_name: Some("uav-1".into()), ..Default::default() };
        let wire = update_round_trip(&f);
        assert_eq!(wire.len(), 1);
        assert_eq!(wire[0].1[..4], [0, 0, 0, 5]);
    }

    #[test]
    fn netn_merged_classes_round_trip() {
        use netn::objects::*;
        assert_eq!(<BaseEntity as HlaObjectClass>::CLASS_NAME, "HLAobjectRoot.BaseEntity");
        let update = BaseEntity::default().to_update();
        update_round_trip(&update);
    }
}

/// `n` levels of a tree with one child each, as bytes: label, count 1, ..., then count 0.
fn chain_bytes(levels: usize) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(levels * 8);
    for level in 0..levels {
        bytes.extend_from_slice(&(level as i32).to_be_bytes());
        bytes.extend_from_slice(&[0, 0, 0, u8::from(level + 1 < levels)]);
    }
    bytes
}

#[test]
fn a_recursive_record_round_trips_and_its_depth_is_bounded() {
    use cb3a_codegen_corpus_compile::awkward::types::Tree;
    use cb3a_fom::codec::{DecodeError, MAX_RECURSION_DEPTH};
    let leaf = |label| Tree { label, children: vec![] };
    let tree = Tree { label: 1, children: vec![leaf(2), Tree { label: 3, children: vec![leaf(4)] }] };
    round_trip(&tree);
    assert_eq!(Tree::from_hla_bytes(&chain_bytes(MAX_RECURSION_DEPTH)).unwrap().label, 0);
    // 1.6 MB nested 200,000 deep: an error, not a stack overflow.
    let err = Tree::from_hla_bytes(&chain_bytes(200_000)).unwrap_err();
    assert!(matches!(err, DecodeError::TooDeep { limit: MAX_RECURSION_DEPTH, .. }), "{err}");
    assert!(matches!(
        Tree::from_hla_bytes(&chain_bytes(MAX_RECURSION_DEPTH + 1)),
        Err(DecodeError::TooDeep { .. })
    ));
}
