//! The two encoders of the UAVSim FOM must agree byte for byte: the structs `cb3a-codegen`
//! generated into `cb3a_federates::messages` (what the components send) and the model-driven
//! `cb3a_fom::codec::TypeCodec` (what tools, loggers and foreign-language federates use).
//! If they drift apart, a federate built on one cannot read the other, so every value here
//! is encoded by both, compared, and decoded by the other side.
#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use cb3a_federates::messages::{ClassKind, MessageKind, interactions, objects, types};
use cb3a_fom::ObjectModel;
use cb3a_fom::codec::{HlaCodec, TypeCodec, Value};
use cb3a_fom::typed::{HlaAttributeUpdate, HlaInteractionClass, HlaObjectClass};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn uavsim() -> ObjectModel {
    // The FOM lives in the repository (not /work/shared): it is what build.rs generated from.
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../federations/uavsim/UAVSim.xml");
    cb3a_fom::load_modules(&[path]).unwrap()
}

fn waypoint_value(w: &types::Waypoint) -> Value {
    Value::Record(vec![
        Value::Int(i64::from(w.id)),
        Value::Enum(i64::from(w.kind.to_raw())),
        Value::Enum(i64::from(w.leg.to_raw())),
        Value::Float(w.latitude),
        Value::Float(w.longitude),
        Value::Float(w.altitude),
        Value::Float(w.speed),
        Value::Float(w.start_latitude),
        Value::Float(w.start_longitude),
    ])
}

fn random_waypoint(rng: &mut ChaCha8Rng) -> types::Waypoint {
    types::Waypoint {
        id: rng.random(),
        // Raw values past the named enumerators too: both sides must keep them (open enums).
        kind: types::WaypointKindEnum::from_raw(rng.random_range(0..4)),
        leg: types::LegKindEnum::from_raw(rng.random_range(0..7)),
        latitude: rng.random_range(-90.0..90.0),
        longitude: rng.random_range(-180.0..180.0),
        altitude: rng.random_range(-100.0..5000.0),
        speed: rng.random_range(0.0..80.0),
        start_latitude: rng.random_range(-90.0..90.0),
        start_longitude: rng.random_range(-180.0..180.0),
    }
}

/// The datatype the model gives parameter `name` of interaction class `class`.
fn parameter_datatype(model: &ObjectModel, class: &str, name: &str) -> String {
    let ic = model.interaction_class(class).unwrap();
    let p = model.all_parameters(ic).into_iter().find(|p| p.name == name);
    p.unwrap_or_else(|| panic!("{class} has no parameter {name}")).datatype.clone()
}

fn attribute_datatype(model: &ObjectModel, class: &str, name: &str) -> String {
    let oc = model.object_class(class).unwrap();
    let a = model.all_attributes(oc).into_iter().find(|a| a.name == name);
    a.unwrap_or_else(|| panic!("{class} has no attribute {name}")).datatype.clone()
}

#[test]
fn a_waypoint_record_encodes_to_the_same_bytes_both_ways() {
    let model = uavsim();
    let codec = TypeCodec::new(&model, "Waypoint").unwrap();
    assert_eq!(codec.octet_boundary(), types::Waypoint::OCTET_BOUNDARY);
    let w = types::Waypoint {
        id: 7,
        kind: types::WaypointKindEnum::Temporary,
        leg: types::LegKindEnum::Survey,
        latitude: 45.4,
        longitude: -75.7,
        altitude: 70.0,
        speed: 28.0,
        start_latitude: 45.39,
        start_longitude: -75.69,
    };
    let generated = w.to_hla_bytes();
    let dynamic = codec.encode(&waypoint_value(&w)).unwrap();
    assert_eq!(generated, dynamic);
    // Id (4), the two octet enums, 2 octets of padding to the 8-octet floats, 6 floats.
    assert_eq!(generated.len(), 4 + 1 + 1 + 2 + 6 * 8);
    assert_eq!(codec.decode(&generated).unwrap(), waypoint_value(&w));
    assert_eq!(types::Waypoint::from_hla_bytes(&dynamic).unwrap(), w);
}

#[test]
fn random_waypoints_agree_and_cross_decode() {
    let model = uavsim();
    let codec = TypeCodec::new(&model, "Waypoint").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0x0cb3a);
    for round in 0..300 {
        let w = random_waypoint(&mut rng);
        let generated = w.to_hla_bytes();
        assert_eq!(generated, codec.encode(&waypoint_value(&w)).unwrap(), "round {round}: {w:?}");
        assert_eq!(codec.decode(&generated).unwrap(), waypoint_value(&w), "round {round}");
        assert_eq!(types::Waypoint::from_hla_bytes(&generated).unwrap(), w, "round {round}");
    }
}

#[test]
fn update_route_parameters_agree_including_the_waypoint_array() {
    let model = uavsim();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for len in [0usize, 1, 3, 17] {
        let route = interactions::UpdateRoute {
            cur_id: 42,
            waypoints: (0..len).map(|_| random_waypoint(&mut rng)).collect(),
        };
        let mut wire = Vec::new();
        route.encode_parameters(&mut wire);
        assert_eq!(wire.len(), 2, "CurID and Waypoints are always sent");
        for (index, bytes) in &wire {
            let name = interactions::UpdateRoute::PARAMETER_NAMES[*index];
            let datatype = parameter_datatype(&model, "UpdateRoute", name);
            let codec = TypeCodec::new(&model, &datatype).unwrap();
            let expected = match name {
                "CurID" => Value::Int(42),
                "Waypoints" => Value::Array(route.waypoints.iter().map(waypoint_value).collect()),
                other => panic!("unexpected parameter {other}"),
            };
            assert_eq!(&codec.encode(&expected).unwrap(), bytes, "{name} with {len} waypoints");
            assert_eq!(codec.decode(bytes).unwrap(), expected, "{name} with {len} waypoints");
        }
        // And the other way: parameters the dynamic codec built, read by the generated struct.
        let array = TypeCodec::new(&model, "WaypointArray").unwrap();
        let id = TypeCodec::new(&model, "WaypointId").unwrap();
        let dynamic = [
            (0, id.encode(&Value::Int(42)).unwrap()),
            (1, array.encode(&Value::Array(route.waypoints.iter().map(waypoint_value).collect())).unwrap()),
        ];
        let borrowed: Vec<(usize, &[u8])> = dynamic.iter().map(|(i, b)| (*i, b.as_slice())).collect();
        assert_eq!(interactions::UpdateRoute::decode_parameters(&borrowed).unwrap(), route);
    }
}

#[test]
fn enumerations_agree_on_every_octet_value() {
    let model = uavsim();
    let codec = TypeCodec::new(&model, "FlightPhaseEnum").unwrap();
    for raw in 0..=u8::MAX {
        let phase = types::FlightPhaseEnum::from_raw(raw);
        let generated = phase.to_hla_bytes();
        assert_eq!(generated, codec.encode(&Value::Enum(i64::from(raw))).unwrap(), "raw {raw}");
        assert_eq!(codec.decode(&generated).unwrap(), Value::Enum(i64::from(raw)));
        assert_eq!(types::FlightPhaseEnum::from_hla_bytes(&generated).unwrap(), phase);
    }
}

#[test]
fn gpsensor_attributes_agree() {
    let model = uavsim();
    let gps = objects::Gpsensor {
        longitude: -75.696,
        latitude: 45.3876,
        altitude: 120.5,
        heading: 359.9,
        ground_speed: 31.25,
        track: 12.0,
        ..Default::default()
    };
    let mut wire = Vec::new();
    gps.to_update().encode_attributes(&mut wire);
    let mut seen = Vec::new();
    for (index, bytes) in &wire {
        let name = objects::Gpsensor::ATTRIBUTE_NAMES[*index];
        let codec = TypeCodec::new(&model, &attribute_datatype(&model, "GPSENSOR", name)).unwrap();
        let decoded = codec.decode(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&codec.encode(&decoded).unwrap(), bytes, "{name} does not re-encode identically");
        let expected = match name {
            "Longitude" => Some(gps.longitude),
            "Latitude" => Some(gps.latitude),
            "Altitude" => Some(gps.altitude),
            "Heading" => Some(gps.heading),
            "GroundSpeed" => Some(gps.ground_speed),
            "Track" => Some(gps.track),
            _ => None, // inherited MIM attributes: checked by the re-encode above
        };
        if let Some(v) = expected {
            assert_eq!(decoded, Value::Float(v), "{name}");
            seen.push(name);
        }
    }
    assert_eq!(seen.len(), 6, "the six thesis attributes were sent: {seen:?}");
}

#[test]
fn both_sides_reject_every_truncation_of_a_waypoint() {
    let model = uavsim();
    let codec = TypeCodec::new(&model, "Waypoint").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let bytes = random_waypoint(&mut rng).to_hla_bytes();
    for cut in 0..bytes.len() {
        let short = &bytes[..cut];
        assert!(codec.decode(short).is_err(), "TypeCodec accepted {cut} of {} bytes", bytes.len());
        assert!(types::Waypoint::from_hla_bytes(short).is_err(), "generated accepted {cut} bytes");
    }
    let mut long = bytes.clone();
    long.push(0);
    assert!(codec.decode(&long).is_err(), "TypeCodec accepted a trailing byte");
    assert!(types::Waypoint::from_hla_bytes(&long).is_err(), "generated accepted a trailing byte");
}

/// The datatype of field `index` of a message kind, from the model.
fn field_datatype(model: &ObjectModel, kind: MessageKind, index: usize) -> String {
    let name = kind.field_names()[index];
    match kind.class_kind() {
        ClassKind::Object => attribute_datatype(model, kind.fom_class(), name),
        ClassKind::Interaction => parameter_datatype(model, kind.fom_class(), name),
    }
}

/// Byte strings worth trying for a field: random ones around the datatype's size, and the
/// field's real encoding with a byte or two changed.
fn candidates(rng: &mut ChaCha8Rng, valid: &[u8], min_size: usize) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for len in [0, min_size.saturating_sub(1), min_size, min_size + 1, rng.random_range(0..64)] {
        out.push((0..len).map(|_| rng.random::<u8>()).collect());
    }
    for _ in 0..4 {
        let mut b = valid.to_vec();
        if !b.is_empty() {
            for _ in 0..rng.random_range(1..3) {
                let at = rng.random_range(0..b.len());
                b[at] = rng.random();
            }
        }
        out.push(b);
    }
    out
}

#[test]
fn generated_and_dynamic_decoders_agree_on_garbage_for_every_field_of_every_message() {
    let model = uavsim();
    let mut rng = ChaCha8Rng::seed_from_u64(0xbad);
    let mut checked = 0;
    for &kind in MessageKind::ALL {
        let mut defaults = Vec::new();
        kind.decode(&[], None).unwrap().encode(&mut defaults);
        for (index, valid) in &defaults {
            let datatype = field_datatype(&model, kind, *index);
            let codec = TypeCodec::new(&model, &datatype).unwrap();
            for _ in 0..40 {
                for bytes in candidates(&mut rng, valid, codec.min_encoded_size()) {
                    let generated = kind.decode(&[(*index, &bytes)], None);
                    let dynamic = codec.decode(&bytes);
                    let what =
                        format!("{kind:?}.{} ({datatype}) from {bytes:02x?}", kind.field_names()[*index]);
                    match (generated, dynamic) {
                        (Ok(message), Ok(value)) => {
                            // Compare re-encodings, not values: NaN payloads survive, NaN != NaN.
                            let mut wire = Vec::new();
                            message.encode(&mut wire);
                            let field = wire.iter().find(|(i, _)| i == index).map(|(_, b)| b.clone());
                            assert_eq!(field, Some(codec.encode(&value).unwrap()), "{what}");
                        }
                        (Err(_), Err(_)) => {}
                        (g, d) => panic!("{what}: generated {g:?}, dynamic {d:?}"),
                    }
                    checked += 1;
                }
            }
        }
    }
    assert!(checked > 10_000, "only {checked} byte strings tried");
}
