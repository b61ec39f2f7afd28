//! Encode + decode of an RPR-like `SpatialStruct` (variant on the dead-reckoning algorithm,
//! the `DRM_FPW` alternative: world location, frozen flag, orientation, velocity) through the
//! model-driven [`TypeCodec`], against the same bytes written and read by a hand-written
//! [`Encoder`]/[`Decoder`] sequence (what generated code does), measured in the same run.
//!
//! Run: `cargo bench -p cb3a-fom --bench codec` (optionally `-- 500000` iterations).
#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::time::Instant;

use cb3a_fom::codec::{Decoder, Encoder, TypeCodec, Value};
use cb3a_fom::{
    Alternative, DataType, Dialect, EnumeratedData, Enumerator, EnumeratorSelector, Field, FixedRecordData,
    ObjectModel, RecordEncoding, VariantEncoding, VariantRecordData,
};

fn record(name: &str, fields: &[(&str, &str)]) -> DataType {
    DataType::FixedRecord(FixedRecordData {
        name: name.into(),
        encoding: RecordEncoding::Fixed,
        fields: fields
            .iter()
            .map(|(n, d)| Field { name: (*n).into(), datatype: (*d).into(), semantics: String::new() })
            .collect(),
        semantics: String::new(),
        location: Default::default(),
    })
}

fn enumeration(name: &str, rep: &str, items: &[(&str, i64)]) -> DataType {
    DataType::Enumerated(EnumeratedData {
        name: name.into(),
        representation: rep.into(),
        enumerators: items.iter().map(|(n, v)| Enumerator { name: (*n).into(), values: vec![*v] }).collect(),
        semantics: String::new(),
        location: Default::default(),
    })
}

/// The shape of RPR FOM 2.0's `SpatialStruct`, trimmed to three alternatives.
fn spatial_model() -> ObjectModel {
    let alt = |enumerator: &str, dt: &str| Alternative {
        selectors: vec![EnumeratorSelector::Name(enumerator.into())],
        name: format!("Spatial{enumerator}"),
        datatype: Some(dt.into()),
        semantics: String::new(),
    };
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    m.datatypes = vec![
        enumeration("HLAboolean", "HLAinteger32BE", &[("HLAfalse", 0), ("HLAtrue", 1)]),
        enumeration(
            "DeadReckoningAlgorithmEnum8",
            "HLAoctet",
            &[("Static", 1), ("DRM_FPW", 2), ("DRM_RVW", 4)],
        ),
        record("WorldLocationStruct", &[("X", "HLAfloat64BE"), ("Y", "HLAfloat64BE"), ("Z", "HLAfloat64BE")]),
        record(
            "OrientationStruct",
            &[("Psi", "HLAfloat32BE"), ("Theta", "HLAfloat32BE"), ("Phi", "HLAfloat32BE")],
        ),
        record(
            "VelocityVectorStruct",
            &[("X", "HLAfloat32BE"), ("Y", "HLAfloat32BE"), ("Z", "HLAfloat32BE")],
        ),
        record(
            "SpatialStaticStruct",
            &[
                ("WorldLocation", "WorldLocationStruct"),
                ("IsFrozen", "HLAboolean"),
                ("Orientation", "OrientationStruct"),
            ],
        ),
        record(
            "SpatialFPStruct",
            &[
                ("WorldLocation", "WorldLocationStruct"),
                ("IsFrozen", "HLAboolean"),
                ("Orientation", "OrientationStruct"),
                ("VelocityVector", "VelocityVectorStruct"),
            ],
        ),
        record(
            "SpatialRVStruct",
            &[
                ("WorldLocation", "WorldLocationStruct"),
                ("IsFrozen", "HLAboolean"),
                ("Orientation", "OrientationStruct"),
                ("VelocityVector", "VelocityVectorStruct"),
                ("AccelerationVector", "VelocityVectorStruct"),
                ("AngularVelocity", "VelocityVectorStruct"),
            ],
        ),
        DataType::VariantRecord(VariantRecordData {
            name: "SpatialStruct".into(),
            discriminant: "DeadReckoningAlgorithm".into(),
            discriminant_type: "DeadReckoningAlgorithmEnum8".into(),
            alternatives: vec![
                alt("Static", "SpatialStaticStruct"),
                alt("DRM_FPW", "SpatialFPStruct"),
                alt("DRM_RVW", "SpatialRVStruct"),
            ],
            encoding: VariantEncoding::Variant,
            semantics: String::new(),
            location: Default::default(),
        }),
    ];
    m.reindex();
    m
}

/// What generated code would hold for the `DRM_FPW` alternative.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SpatialFp {
    location: [f64; 3],
    frozen: bool,
    orientation: [f32; 3],
    velocity: [f32; 3],
}

fn encode_by_hand(s: &SpatialFp, enc: &mut Encoder) {
    enc.align(8);
    enc.put_u8(2);
    enc.align(8);
    for v in s.location {
        enc.put_f64_be(v);
    }
    enc.put_i32_be(i32::from(s.frozen));
    for v in s.orientation.iter().chain(&s.velocity) {
        enc.put_f32_be(*v);
    }
}

fn decode_by_hand(bytes: &[u8]) -> Option<SpatialFp> {
    let mut d = Decoder::new(bytes);
    if d.get_u8().ok()? != 2 {
        return None;
    }
    d.align(8).ok()?;
    let mut s = SpatialFp { location: [0.0; 3], frozen: false, orientation: [0.0; 3], velocity: [0.0; 3] };
    for v in &mut s.location {
        *v = d.get_f64_be().ok()?;
    }
    s.frozen = d.get_i32_be().ok()? != 0;
    for v in s.orientation.iter_mut().chain(&mut s.velocity) {
        *v = d.get_f32_be().ok()?;
    }
    d.finish().ok()?;
    Some(s)
}

fn to_value(s: &SpatialFp) -> Value {
    let f64s = |a: [f64; 3]| Value::Record(a.iter().map(|v| Value::Float(*v)).collect());
    let f32s = |a: [f32; 3]| Value::Record(a.iter().map(|v| Value::Float(f64::from(*v))).collect());
    Value::variant(
        2,
        Value::Record(vec![f64s(s.location), Value::Bool(s.frozen), f32s(s.orientation), f32s(s.velocity)]),
    )
}

/// Nanoseconds per call over `n` calls.
fn ns_per_op(n: u32, f: &mut dyn FnMut()) -> f64 {
    let t = Instant::now();
    for _ in 0..n {
        f();
    }
    t.elapsed().as_nanos() as f64 / f64::from(n)
}

/// The best of `rounds` measurements of each case, the cases interleaved within every round
/// so that load from other processes falls on all of them alike.
fn best_interleaved<const N: usize>(rounds: u32, n: u32, cases: &mut [&mut dyn FnMut(); N]) -> [f64; N] {
    let mut best = [f64::INFINITY; N];
    for _ in 0..rounds {
        for (b, case) in best.iter_mut().zip(cases.iter_mut()) {
            *b = b.min(ns_per_op(n, *case));
        }
    }
    best
}

fn main() {
    let n: u32 = std::env::args().skip(1).find_map(|a| a.parse().ok()).unwrap_or(200_000);
    let model = spatial_model();
    let codec = TypeCodec::new(&model, "SpatialStruct").unwrap();
    let sample = SpatialFp {
        location: [4_000_000.5, 300_000.25, 4_900_000.125],
        frozen: false,
        orientation: [0.5, -0.25, 1.0],
        velocity: [120.0, -3.5, 0.0],
    };
    let value = to_value(&sample);

    let mut hand = Encoder::with_capacity(64);
    encode_by_hand(&sample, &mut hand);
    let bytes = hand.as_bytes().to_vec();
    assert_eq!(codec.encode(&value).unwrap(), bytes, "dynamic and hand-written bytes must agree");
    assert_eq!(codec.decode(&bytes).unwrap(), value);
    assert_eq!(decode_by_hand(&bytes), Some(sample));

    let mut enc = Encoder::with_capacity(64);
    let mut enc2 = Encoder::with_capacity(64);
    let [hand_enc, dyn_enc, hand_dec, dyn_dec] = best_interleaved(
        7,
        n,
        &mut [
            &mut || {
                enc.clear();
                encode_by_hand(black_box(&sample), &mut enc);
                black_box(enc.as_bytes());
            },
            &mut || {
                enc2.clear();
                codec.encode_into(black_box(&value), &mut enc2).unwrap();
                black_box(enc2.as_bytes());
            },
            &mut || {
                black_box(decode_by_hand(black_box(&bytes)));
            },
            &mut || {
                black_box(codec.decode(black_box(&bytes)).unwrap());
            },
        ],
    );
    println!("SpatialStruct/DRM_FPW, {} octets, {n} iterations, best of 7 interleaved rounds", bytes.len());
    println!(
        "encode: hand-written {hand_enc:8.1} ns/op, TypeCodec {dyn_enc:8.1} ns/op, ratio {:.2}",
        dyn_enc / hand_enc
    );
    println!(
        "decode: hand-written {hand_dec:8.1} ns/op, TypeCodec {dyn_dec:8.1} ns/op, ratio {:.2}",
        dyn_dec / hand_dec
    );
}
