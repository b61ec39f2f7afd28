//! The messages CB3A components exchange, typed from the UAVSim FOM.
//!
//! `build.rs` generates [`fom`] from `federations/uavsim/UAVSim.xml`; this module lists which
//! of its classes are component messages and gives them one enum, [`Message`], so that a
//! wrapper can carry any of them without knowing which. Object classes travel as
//! attribute updates (the thesis's mapping: one object instance per publisher), interaction
//! classes as interactions. Either way the values are HLA-encoded `(index, bytes)` pairs,
//! indices into the class's FOM attribute/parameter names.

use cb3a_fom::codec::DecodeError;
use cb3a_fom::typed::{HlaAttributeUpdate, HlaInteractionClass, HlaObjectClass};

/// Generated from the UAVSim FOM (and the standard MIM it is merged with).
#[allow(clippy::all, missing_docs)]
pub mod fom {
    cb3a_fom::include_fom!("uavsim");
}

pub use fom::{interactions, objects, types};

/// Whether a message kind maps to an object class or an interaction class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClassKind {
    Object,
    Interaction,
}

macro_rules! messages {
    (
        objects { $($ov:ident($ot:ty),)* }
        interactions { $($iv:ident($it:ty),)* }
    ) => {
        /// One message of any kind, with its typed content.
        #[derive(Debug, Clone, PartialEq)]
        pub enum Message {
            $($ov($ot),)*
            $($iv($it),)*
        }

        /// The kind of a [`Message`], without content: what components declare they
        /// publish and subscribe.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum MessageKind {
            $($ov,)*
            $($iv,)*
        }

        impl MessageKind {
            /// Every kind, in declaration order.
            pub const ALL: &'static [MessageKind] = &[$(MessageKind::$ov,)* $(MessageKind::$iv,)*];

            /// The FOM class name (fully qualified), used for RTI handle lookups.
            pub fn fom_class(self) -> &'static str {
                match self {
                    $(MessageKind::$ov => <$ot as HlaObjectClass>::CLASS_NAME,)*
                    $(MessageKind::$iv => <$it as HlaInteractionClass>::CLASS_NAME,)*
                }
            }

            /// Attribute names (objects) or parameter names (interactions), FOM spelling;
            /// the indices of encoded values refer to this list.
            pub fn field_names(self) -> &'static [&'static str] {
                match self {
                    $(MessageKind::$ov => <$ot as HlaObjectClass>::ATTRIBUTE_NAMES,)*
                    $(MessageKind::$iv => <$it as HlaInteractionClass>::PARAMETER_NAMES,)*
                }
            }

            pub fn class_kind(self) -> ClassKind {
                match self {
                    $(MessageKind::$ov => ClassKind::Object,)*
                    $(MessageKind::$iv => ClassKind::Interaction,)*
                }
            }

            /// The short name used on name-based middleware (IPC message names, logs).
            pub fn name(self) -> &'static str {
                match self {
                    $(MessageKind::$ov => stringify!($ov),)*
                    $(MessageKind::$iv => stringify!($iv),)*
                }
            }

            /// The kind whose [`MessageKind::name`] or FOM class name is `name`.
            pub fn from_name(name: &str) -> Option<MessageKind> {
                Self::ALL.iter().copied().find(|k| k.name() == name || k.fom_class() == name)
            }

            /// Decodes received values. For object classes the values are applied on top of
            /// `previous` (the last state of that instance), because an HLA update may carry
            /// only some attributes.
            pub fn decode(self, values: &[(usize, &[u8])], previous: Option<&Message>) -> Result<Message, DecodeError> {
                match self {
                    $(MessageKind::$ov => {
                        let update = <<$ot as HlaObjectClass>::Update as HlaAttributeUpdate>::decode_attributes(values)?;
                        let mut state = match previous {
                            Some(Message::$ov(prev)) => prev.clone(),
                            _ => <$ot>::default(),
                        };
                        state.apply(&update);
                        Ok(Message::$ov(state))
                    })*
                    $(MessageKind::$iv => Ok(Message::$iv(<$it as HlaInteractionClass>::decode_parameters(values)?)),)*
                }
            }
        }

        impl MessageKind {
            /// As [`MessageKind::decode`], onto `state` in place (an instance's kept last
            /// state, `None` before its first update): no copy of the whole message per
            /// update. When the values do not decode, `state` is left as it was.
            pub fn decode_onto(self, values: &[(usize, &[u8])], state: &mut Option<Message>) -> Result<(), DecodeError> {
                match self {
                    $(MessageKind::$ov => {
                        let update = <<$ot as HlaObjectClass>::Update as HlaAttributeUpdate>::decode_attributes(values)?;
                        match state {
                            Some(Message::$ov(prev)) => prev.apply(&update),
                            _ => {
                                let mut fresh = <$ot>::default();
                                fresh.apply(&update);
                                *state = Some(Message::$ov(fresh));
                            }
                        }
                    })*
                    $(MessageKind::$iv => {
                        *state = Some(Message::$iv(<$it as HlaInteractionClass>::decode_parameters(values)?));
                    })*
                }
                Ok(())
            }
        }

        impl Message {
            pub fn kind(&self) -> MessageKind {
                match self {
                    $(Message::$ov(_) => MessageKind::$ov,)*
                    $(Message::$iv(_) => MessageKind::$iv,)*
                }
            }

            /// Appends every value as `(index into field_names, HLA bytes)`.
            pub fn encode(&self, out: &mut Vec<(usize, Vec<u8>)>) {
                match self {
                    $(Message::$ov(m) => m.to_update().encode_attributes(out),)*
                    $(Message::$iv(m) => m.encode_parameters(out),)*
                }
            }

            /// Every value into one buffer, `spans` saying where each lies: the same bytes
            /// as [`Message::encode`] with one allocation per message instead of one per field.
            pub fn encode_packed(&self, enc: &mut cb3a_fom::codec::Encoder, spans: &mut cb3a_fom::typed::PackedSpans) {
                match self {
                    $(Message::$ov(m) => m.to_update().encode_attributes_packed(enc, spans),)*
                    $(Message::$iv(m) => m.encode_parameters_packed(enc, spans),)*
                }
            }
        }
    };
}

messages! {
    objects {
        Gps(objects::Gpsensor),
        AircraftState(objects::AircraftState),
        PositionUpdate(objects::PositionUpdate),
        AutopilotOutput(objects::AutopilotOutput),
        UavStatus(objects::UavStatus),
    }
    interactions {
        FlyDirect(interactions::FlyDirect),
        FlyLeg(interactions::FlyLeg),
        FlyOrbit(interactions::FlyOrbit),
        WingsLevel(interactions::WingsLevel),
        Launch(interactions::Launch),
        WaypointReached(interactions::WaypointReached),
        ObstacleDetected(interactions::ObstacleDetected),
        UpdateRoute(interactions::UpdateRoute),
        EngineCommand(interactions::EngineCommand),
        ParachuteCommand(interactions::ParachuteCommand),
        RecoveryActuation(interactions::RecoveryActuation),
        SensorCommand(interactions::SensorCommand),
        OperatorOverride(interactions::OperatorOverride),
        CriticalFailure(interactions::CriticalFailure),
        MissionEvent(interactions::MissionEvent),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_round_trips_through_its_encoding() {
        for &kind in MessageKind::ALL {
            let original = kind.decode(&[], None).unwrap();
            let mut wire = Vec::new();
            original.encode(&mut wire);
            let borrowed: Vec<(usize, &[u8])> = wire.iter().map(|(i, b)| (*i, b.as_slice())).collect();
            assert_eq!(kind.decode(&borrowed, None).unwrap(), original, "{kind:?}");
            assert_eq!(MessageKind::from_name(kind.name()), Some(kind));
            assert_eq!(MessageKind::from_name(kind.fom_class()), Some(kind));
        }
    }

    #[test]
    fn the_packed_encoding_holds_the_same_bytes_as_one_buffer_per_field() {
        let mut rng = cb3a_test_support::Rng::new(7);
        for &kind in MessageKind::ALL {
            // Defaults, then the same kind with every field drawn at random through a
            // round trip of random bytes where they decode (strings and arrays vary length).
            let mut messages = vec![kind.decode(&[], None).unwrap()];
            for _ in 0..50 {
                let mut wire = Vec::new();
                messages[0].encode(&mut wire);
                for (_, bytes) in &mut wire {
                    for b in bytes.iter_mut() {
                        *b = rng.next_u64() as u8;
                    }
                }
                let borrowed: Vec<(usize, &[u8])> = wire.iter().map(|(i, b)| (*i, b.as_slice())).collect();
                if let Ok(m) = kind.decode(&borrowed, None) {
                    messages.push(m);
                }
            }
            for msg in &messages {
                let mut separate = Vec::new();
                msg.encode(&mut separate);
                let mut enc = cb3a_fom::codec::Encoder::new();
                let mut spans = Vec::new();
                msg.encode_packed(&mut enc, &mut spans);
                let packed: Vec<(usize, Vec<u8>)> =
                    spans.iter().map(|(i, r)| (*i, enc.as_bytes()[r.clone()].to_vec())).collect();
                assert_eq!(packed, separate, "{kind:?}");
            }
        }
    }

    #[test]
    fn decoding_onto_the_kept_state_equals_decoding_on_top_of_it() {
        let mut rng = cb3a_test_support::Rng::new(11);
        for &kind in MessageKind::ALL {
            let mut wire = Vec::new();
            kind.decode(&[], None).unwrap().encode(&mut wire);
            let mut kept: Option<Message> = None;
            for round in 0..40 {
                // A random subset of the fields with random bytes: some decode, some not.
                let mut values: Vec<(usize, Vec<u8>)> = Vec::new();
                for (i, bytes) in &wire {
                    if rng.next_u64() % 2 == 0 {
                        values.push((*i, bytes.iter().map(|_| rng.next_u64() as u8).collect()));
                    }
                }
                let borrowed: Vec<(usize, &[u8])> = values.iter().map(|(i, b)| (*i, b.as_slice())).collect();
                let expected = kind.decode(&borrowed, kept.as_ref());
                let before = kept.clone();
                let got = kind.decode_onto(&borrowed, &mut kept);
                // Compared as text: random bytes may decode to NaN, which is not equal to itself.
                match expected {
                    Ok(m) => {
                        assert_eq!(format!("{kept:?}"), format!("{:?}", Some(m)), "{kind:?} round {round}")
                    }
                    Err(_) => {
                        assert!(got.is_err(), "{kind:?} round {round}");
                        let (kept, before) = (format!("{kept:?}"), format!("{before:?}"));
                        assert_eq!(kept, before, "{kind:?} round {round}: a failed decode changed the state");
                    }
                }
            }
        }
    }

    #[test]
    fn a_partial_update_keeps_the_other_attributes() {
        let gps = objects::Gpsensor { latitude: 45.0, longitude: -75.0, ..Default::default() };
        let before = Message::Gps(gps.clone());
        let lat_index = objects::Gpsensor::ATTRIBUTE_NAMES.iter().position(|n| *n == "Latitude").unwrap();
        let mut enc = cb3a_fom::codec::Encoder::new();
        types::codec::encode_AngleDegrees(&46.5, &mut enc);
        let bytes = enc.into_bytes();
        let after = MessageKind::Gps.decode(&[(lat_index, &bytes)], Some(&before)).unwrap();
        let Message::Gps(after) = after else { panic!("kind changed") };
        assert_eq!(after.latitude, 46.5);
        assert_eq!(after.longitude, -75.0);
    }

    #[test]
    fn the_thesis_gpsensor_class_has_its_six_attributes() {
        let names = MessageKind::Gps.field_names();
        for attr in ["Longitude", "Latitude", "Altitude", "Heading", "GroundSpeed", "Track"] {
            assert!(names.contains(&attr), "{attr} missing from {names:?}");
        }
        assert_eq!(MessageKind::Gps.fom_class(), "HLAobjectRoot.GPSENSOR");
    }
}
