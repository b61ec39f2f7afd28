//! Compiles the checked-in output for the small FOM (tests/expected/small.rs, kept in sync by
//! `expected_output.rs`) and checks that its values encode to the bytes IEEE 1516.2 gives.
#![allow(clippy::unwrap_used)]
#![deny(warnings)]

mod small {
    include!("expected/small.rs");
}

use cb3a_fom::codec::HlaCodec;
use cb3a_fom::typed::{HlaAttributeUpdate, HlaInteractionClass, HlaObjectClass};
use small::{interactions, objects, types};

fn hex(s: &str) -> Vec<u8> {
    let s: String = s.chars().filter(|c| !c.is_whitespace() && *c != '|').collect();
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap()).collect()
}

fn round_trip<T: HlaCodec + PartialEq + std::fmt::Debug>(v: &T) -> Vec<u8> {
    let bytes = v.to_hla_bytes();
    assert_eq!(&T::from_hla_bytes(&bytes).unwrap(), v);
    bytes
}

#[test]
fn record_pads_each_field_to_its_boundary_and_not_after_the_last() {
    // fom-encoding.md §2.5, OpenRTI and Pitch: {octet 1; i32 2; f64 1.0}.
    let r = types::Result { a: 1, b: 2, c: 1.0 };
    assert_eq!(round_trip(&r), hex("01 000000 | 00000002 | 3ff0000000000000"));
    assert_eq!(<types::Result as HlaCodec>::OCTET_BOUNDARY, 8);
}

#[test]
fn padding_follows_the_run_time_position_after_a_string() {
    // §2.5: {octet 7; HLAASCIIstring "ab"; octet 9; f64 2.0} is 24 bytes.
    let m = types::MixedStruct { r#type: 7, name: "ab".into(), type_2: 9, value: 2.0 };
    assert_eq!(round_trip(&m), hex("07 000000 | 00000002 6162 | 09 | 00 00000000 | 4000000000000000"));
    let long = types::MixedStruct { name: "abcdefgh".into(), ..m };
    assert_eq!(round_trip(&long).len(), 32);
}

#[test]
fn rpr_padding_and_null_terminated_arrays_have_their_layout() {
    let r = types::RprLike { a: 1, pad: types::Pad32, id: types::ObjectId(b"x".to_vec()), b: 0x0102 };
    assert_eq!(round_trip(&r), hex("01 000000 | 7800 | 0201"));
    let longer = types::RprLike { id: types::ObjectId(b"xy".to_vec()), ..r };
    assert_eq!(round_trip(&longer), hex("01 000000 | 787900 | 00 | 0201"));
}

#[test]
fn a_record_without_fields_is_empty_on_the_wire() {
    assert!(round_trip(&types::EmptyStruct {}).is_empty());
    assert!(types::EmptyStruct::from_hla_bytes(&[0]).is_err());
}

#[test]
fn little_endian_basics_encode_little_endian() {
    let l = types::LittleStruct { x: 0x0102_0304, y: 0x0102, ok: true };
    assert_eq!(round_trip(&l), hex("04030201 | 0201 | 0000 | 00000001"));
}

#[test]
fn enumerations_keep_unknown_values() {
    assert_eq!(round_trip(&types::RangeEnum8::_40km), [1]);
    assert_eq!(types::RangeEnum8::from_hla_bytes(&[200]).unwrap(), types::RangeEnum8::Unknown(200));
    assert_eq!(round_trip(&types::RangeEnum8::Unknown(200)), [200]);
    assert_eq!(types::RangeEnum8::EntityTypeKind_5.fom_name(), Some("Entity_Type_Kind"));
    assert_eq!(types::RangeEnum8::Unknown_3.to_raw(), 3);
    assert_eq!(types::ColourEnum16::default(), types::ColourEnum16::Red);
    assert_eq!(round_trip(&types::ColourEnum16::Blue), [0, 3]);
}

#[test]
fn variant_pads_to_the_widest_alternative_and_keeps_other_values() {
    use types::{ColourEnum16 as C, ValueVariant as V};
    assert_eq!(round_trip(&V::RedValue(1.0)), hex("0001 000000000000 3ff0000000000000"));
    assert_eq!(round_trip(&V::Anything(C::Unknown(9), 0xab)), hex("0009 000000000000 ab"));
    // NA: the discriminant only.
    assert_eq!(round_trip(&V::Nothing), hex("0002"));
    // A range selector carries the discriminant it was received with.
    let near = types::RangeVariant::Near(types::RangeEnum8::_80lm, 5);
    assert_eq!(round_trip(&near), hex("02 000000 00000005"));
    let unknown = types::RangeVariant::from_hla_bytes(&hex("63 aabb")).unwrap();
    assert_eq!(unknown, types::RangeVariant::Unknown(types::RangeEnum8::Unknown(0x63), vec![0xaa, 0xbb]));
    assert_eq!(round_trip(&unknown), hex("63 aabb"));
}

#[test]
fn extendable_variant_carries_the_length_so_unknown_alternatives_are_skipped() {
    use types::GrowingVariant as G;
    assert_eq!(round_trip(&G::Small(0x0102)), hex("0003 0000 00000002 0201"));
    assert_eq!(round_trip(&G::Wide(1.0)), hex("0001 0000 00000008 3ff0000000000000"));
    let unknown = G::from_hla_bytes(&hex("0002 0000 00000003 aabbcc")).unwrap();
    assert_eq!(unknown, G::Unknown(types::ColourEnum16::Green, vec![0xaa, 0xbb, 0xcc]));
}

#[test]
fn truncated_or_garbage_bytes_are_errors() {
    assert!(types::Result::from_hla_bytes(&hex("01 000000 000000")).is_err());
    assert!(types::MixedStruct::from_hla_bytes(&hex("07 000000 7fffffff")).is_err());
    assert!(types::Result::from_hla_bytes(&hex("01 000000 00000002 3ff0000000000000 00")).is_err());
}

#[test]
fn object_class_keeps_fom_names_and_inherited_attributes_first() {
    assert_eq!(<objects::Vehicle as HlaObjectClass>::CLASS_NAME, "HLAobjectRoot.Vehicle");
    assert_eq!(
        <objects::Result as HlaObjectClass>::ATTRIBUTE_NAMES,
        ["HLAprivilegeToDeleteObject", "type", "Position", "1", "Payload", "Colour"]
    );
    assert_eq!(objects::Vehicle::TYPE, "type");
    assert_eq!(objects::Vehicle::_1, "1");
    assert_eq!(objects::Vehicle::FOM_NAME, "HLAobjectRoot.Vehicle");
    assert_eq!(
        <objects::FederateHlaAdjust as HlaObjectClass>::CLASS_NAME,
        "HLAobjectRoot.Federate.HLAadjust"
    );
    assert_eq!(<objects::ManagerHlaAdjust as HlaObjectClass>::CLASS_NAME, "HLAobjectRoot.Manager.HLAadjust");
}

#[test]
fn updates_carry_any_subset_by_index() {
    let state = objects::Result {
        r#type: types::RangeEnum8::_80lm,
        position: types::Result { a: 1, b: 2, c: 1.0 },
        colour: types::ColourEnum16::Unknown(77),
        payload: vec![1, 2, 3],
        ..Default::default()
    };
    let mut wire = Vec::new();
    state.to_update().encode_attributes(&mut wire);
    assert_eq!(wire.len(), 6);
    assert_eq!(wire[1], (1, vec![2]));
    assert_eq!(wire[2].1, hex("01 000000 00000002 3ff0000000000000"));
    // Only two attributes arrive; the rest of the state stays.
    let pairs: Vec<(usize, &[u8])> = vec![(1, &wire[1].1), (5, &wire[5].1)];
    let update = objects::ResultUpdate::decode_attributes(&pairs).unwrap();
    assert_eq!(update.colour, Some(types::ColourEnum16::Unknown(77)));
    assert!(update.position.is_none() && !update.is_empty());
    let mut other = objects::Result { payload: vec![9], ..Default::default() };
    other.apply(&update);
    assert_eq!((other.r#type, other.colour, other.payload), (state.r#type, state.colour, vec![9]));
    let mut u = objects::ResultUpdate::default();
    assert!(u.is_empty());
    assert!(u.decode_attribute(6, &[]).is_err());
    assert!(u.decode_attribute(2, &[1, 2]).is_err());
}

#[test]
fn interactions_default_missing_parameters_and_reject_unknown_ones() {
    let stop = interactions::Stop {
        speed: 3.5,
        self_: types::LittleStruct { x: 1, y: 2, ok: false },
        r#where: types::RangeVariant::Myself("here".into()),
        growth: types::GrowingVariant::Small(7),
    };
    let mut wire = Vec::new();
    stop.encode_parameters(&mut wire);
    let pairs: Vec<(usize, &[u8])> = wire.iter().map(|(i, b)| (*i, b.as_slice())).collect();
    assert_eq!(interactions::Stop::decode_parameters(&pairs).unwrap(), stop);
    let partial = interactions::Stop::decode_parameters(&pairs[..1]).unwrap();
    assert_eq!(partial, interactions::Stop { speed: 3.5, ..Default::default() });
    assert!(interactions::Stop::decode_parameters(&[(4, &[][..])]).is_err());
    assert!(interactions::HlaInteractionRoot::decode_parameters(&[(0, &[][..])]).is_err());
    assert_eq!(
        <interactions::Stop as HlaInteractionClass>::PARAMETER_NAMES,
        ["Speed", "self", "Where", "Growth"]
    );
}
