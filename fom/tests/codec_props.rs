//! Property tests of the model-driven codec over generated datatypes and values: random
//! nested records, arrays, variants (plain and extendable, with `NA` and `HLAother`), open
//! enumerations and strings, at most 3 levels deep.
//!
//! * `decode(encode(v)) == v` for every value of every generated datatype;
//! * dropping any number of trailing octets of a valid encoding makes decoding fail (the
//!   decoder reads every octet the encoder wrote, padding included, and none of these
//!   datatypes is a custom "rest of the value" encoding, whose truncation is undetectable);
//! * garbage, or a valid encoding with corrupted octets, decodes to a value or an error,
//!   never a panic.
#![allow(clippy::unwrap_used)]

use cb3a_fom::codec::{Profile, TypeCodec, Value};
use cb3a_fom::{
    Alternative, ArrayData, ArrayEncoding, BasicData, BasicKind, Cardinality, DataType, Dialect, Endian,
    EnumeratedData, Enumerator, EnumeratorSelector, Field, FixedRecordData, ObjectModel, RecordEncoding,
    SimpleData, VariantEncoding, VariantRecordData,
};
use proptest::prelude::*;
use proptest::strategy::Union;

/// Basic representations the generator draws from: name, bits, endian, kind.
const BASICS: &[(&str, u32, Endian, BasicKind)] = &[
    ("HLAoctet", 8, Endian::Big, BasicKind::Opaque),
    ("HLAoctetPairBE", 16, Endian::Big, BasicKind::Opaque),
    ("HLAinteger16BE", 16, Endian::Big, BasicKind::SignedInteger),
    ("HLAinteger16LE", 16, Endian::Little, BasicKind::SignedInteger),
    ("HLAinteger32BE", 32, Endian::Big, BasicKind::SignedInteger),
    ("HLAinteger32LE", 32, Endian::Little, BasicKind::SignedInteger),
    ("HLAinteger64BE", 64, Endian::Big, BasicKind::SignedInteger),
    ("HLAinteger64LE", 64, Endian::Little, BasicKind::SignedInteger),
    ("U16BE", 16, Endian::Big, BasicKind::UnsignedInteger),
    ("U32LE", 32, Endian::Little, BasicKind::UnsignedInteger),
    ("U64BE", 64, Endian::Big, BasicKind::UnsignedInteger),
    ("HLAfloat32BE", 32, Endian::Big, BasicKind::Float),
    ("HLAfloat32LE", 32, Endian::Little, BasicKind::Float),
    ("HLAfloat64BE", 64, Endian::Big, BasicKind::Float),
    ("HLAfloat64LE", 64, Endian::Little, BasicKind::Float),
];

/// Enumeration and discriminant representations (index into [`BASICS`]).
const ENUM_REPS: &[usize] = &[0, 2, 5];

/// Discriminant values no alternative names (they select `HLAother` or an unknown alternative).
const UNNAMED: std::ops::Range<i64> = 100..120;

/// The shape of a generated datatype.
#[derive(Debug, Clone)]
enum Ty {
    Basic(usize),
    Enum {
        rep: usize,
        enumerators: usize,
    },
    Bool,
    Ascii,
    Unicode,
    /// Octets: `Some(n)` fixed array of n, `None` HLAopaqueData.
    Octets(Option<usize>),
    Fixed(Box<Ty>, usize),
    Var(Box<Ty>),
    Record(Vec<Ty>),
    Variant {
        alts: Vec<Option<Ty>>,
        extendable: bool,
        other: bool,
        rep: usize,
    },
}

fn ty_strategy() -> impl Strategy<Value = Ty> {
    let leaf = prop_oneof![
        (0..BASICS.len()).prop_map(Ty::Basic),
        (0..ENUM_REPS.len(), 1..4usize).prop_map(|(rep, enumerators)| Ty::Enum { rep, enumerators }),
        Just(Ty::Bool),
        Just(Ty::Ascii),
        Just(Ty::Unicode),
        proptest::option::of(0..4usize).prop_map(Ty::Octets),
    ];
    leaf.prop_recursive(3, 24, 4, |inner| {
        prop_oneof![
            (inner.clone(), 0..3usize).prop_map(|(t, n)| Ty::Fixed(Box::new(t), n)),
            inner.clone().prop_map(|t| Ty::Var(Box::new(t))),
            proptest::collection::vec(inner.clone(), 0..4).prop_map(Ty::Record),
            (
                proptest::collection::vec(proptest::option::of(inner), 1..4),
                any::<bool>(),
                any::<bool>(),
                0..ENUM_REPS.len()
            )
                .prop_map(|(alts, extendable, other, rep)| Ty::Variant {
                    alts,
                    extendable,
                    other,
                    rep
                }),
        ]
    })
}

fn int_range(bits: u32, signed: bool) -> (i128, i128) {
    if signed { (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1) } else { (0, (1i128 << bits) - 1) }
}

fn basic_value(i: usize) -> BoxedStrategy<Value> {
    let (_, bits, _, kind) = BASICS[i];
    match kind {
        BasicKind::Opaque if bits == 8 => (0u64..=255).prop_map(Value::UInt).boxed(),
        BasicKind::Opaque => {
            proptest::collection::vec(any::<u8>(), (bits / 8) as usize).prop_map(Value::Bytes).boxed()
        }
        BasicKind::SignedInteger => {
            let (lo, hi) = int_range(bits, true);
            (lo as i64..=hi as i64).prop_map(Value::Int).boxed()
        }
        BasicKind::UnsignedInteger => {
            let (_, hi) = int_range(bits, false);
            (0..=hi as u64).prop_map(Value::UInt).boxed()
        }
        BasicKind::Float if bits == 32 => any::<f32>()
            .prop_filter("NaN never equals itself", |f| !f.is_nan())
            .prop_map(|f| Value::Float(f64::from(f)))
            .boxed(),
        BasicKind::Float => any::<f64>()
            .prop_filter("NaN never equals itself", |f| !f.is_nan())
            .prop_map(Value::Float)
            .boxed(),
    }
}

/// The discriminant value naming alternative `i`.
fn disc_value(i: usize) -> i64 {
    i as i64 * 3 + 1
}

fn value_strategy(ty: &Ty) -> BoxedStrategy<Value> {
    use proptest::collection::vec;
    match ty {
        Ty::Basic(i) => basic_value(*i),
        Ty::Enum { rep, .. } => {
            // Any value the representation holds: enumerations are open.
            let (lo, hi) =
                int_range(BASICS[ENUM_REPS[*rep]].1, BASICS[ENUM_REPS[*rep]].3 != BasicKind::Opaque);
            (lo as i64..=hi as i64).prop_map(Value::Enum).boxed()
        }
        Ty::Bool => any::<bool>().prop_map(Value::Bool).boxed(),
        Ty::Ascii => vec(any::<u8>(), 0..8)
            .prop_map(|b| Value::String(b.into_iter().map(char::from).collect()))
            .boxed(),
        Ty::Unicode => vec(any::<char>(), 0..6).prop_map(|c| Value::String(c.into_iter().collect())).boxed(),
        Ty::Octets(Some(n)) => vec(any::<u8>(), *n).prop_map(Value::Bytes).boxed(),
        Ty::Octets(None) => vec(any::<u8>(), 0..6).prop_map(Value::Bytes).boxed(),
        // Arrays of HLAoctet are octet strings, whatever their encoding.
        Ty::Fixed(t, n) if matches!(**t, Ty::Basic(0)) => vec(any::<u8>(), *n).prop_map(Value::Bytes).boxed(),
        Ty::Var(t) if matches!(**t, Ty::Basic(0)) => vec(any::<u8>(), 0..6).prop_map(Value::Bytes).boxed(),
        Ty::Fixed(t, n) => vec(value_strategy(t), *n).prop_map(Value::Array).boxed(),
        Ty::Var(t) => vec(value_strategy(t), 0..4).prop_map(Value::Array).boxed(),
        Ty::Record(fields) => {
            fields.iter().map(value_strategy).collect::<Vec<_>>().prop_map(Value::Record).boxed()
        }
        Ty::Variant { alts, extendable, other, .. } => {
            let mut options: Vec<BoxedStrategy<Value>> = alts
                .iter()
                .enumerate()
                .map(|(i, alt)| {
                    let d = disc_value(i);
                    match alt {
                        Some(t) => value_strategy(t).prop_map(move |v| Value::variant(d, v)).boxed(),
                        None => Just(Value::Variant { discriminant: d, alternative: None }).boxed(),
                    }
                })
                .collect();
            if *other {
                // HLAother carries an HLAinteger16BE.
                options.push((UNNAMED, basic_value(2)).prop_map(|(d, v)| Value::variant(d, v)).boxed());
            } else if *extendable {
                // An alternative this receiver does not know: kept as raw octets.
                options.push(
                    (UNNAMED, vec(any::<u8>(), 0..5))
                        .prop_map(|(d, b)| Value::variant(d, Value::Bytes(b)))
                        .boxed(),
                );
            }
            Union::new(options).boxed()
        }
    }
}

/// Declares the datatypes of a [`Ty`] tree in a model.
struct Declarer {
    types: Vec<DataType>,
    next: usize,
}

impl Declarer {
    fn new() -> Self {
        let mut types: Vec<DataType> = BASICS
            .iter()
            .map(|&(name, size_bits, endian, kind)| {
                DataType::Basic(BasicData {
                    name: name.into(),
                    size_bits,
                    interpretation: String::new(),
                    endian,
                    encoding: String::new(),
                    kind,
                    location: Default::default(),
                })
            })
            .collect();
        let simple = |name: &str, rep: &str| {
            DataType::Simple(SimpleData {
                name: name.into(),
                representation: rep.into(),
                units: String::new(),
                resolution: String::new(),
                accuracy: String::new(),
                semantics: String::new(),
                location: Default::default(),
            })
        };
        types.push(simple("HLAASCIIchar", "HLAoctet"));
        types.push(simple("HLAunicodeChar", "HLAoctetPairBE"));
        types.push(simple("HLAbyte", "HLAoctet"));
        let mut d = Declarer { types, next: 0 };
        for (name, elem) in [
            ("HLAASCIIstring", "HLAASCIIchar"),
            ("HLAunicodeString", "HLAunicodeChar"),
            ("HLAopaqueData", "HLAbyte"),
        ] {
            d.array(name.into(), elem.into(), Cardinality::Dynamic, ArrayEncoding::Variable);
        }
        d.enumeration("HLAboolean".into(), "HLAinteger32BE", &["HLAfalse", "HLAtrue"], |i| i as i64);
        d
    }

    fn fresh(&mut self, prefix: &str) -> String {
        self.next += 1;
        format!("{prefix}{}", self.next)
    }

    fn array(
        &mut self,
        name: String,
        element_type: String,
        cardinality: Cardinality,
        encoding: ArrayEncoding,
    ) -> String {
        self.types.push(DataType::Array(ArrayData {
            name: name.clone(),
            element_type,
            cardinality: vec![cardinality],
            encoding,
            semantics: String::new(),
            location: Default::default(),
        }));
        name
    }

    fn enumeration(
        &mut self,
        name: String,
        rep: &str,
        names: &[&str],
        value: impl Fn(usize) -> i64,
    ) -> String {
        self.types.push(DataType::Enumerated(EnumeratedData {
            name: name.clone(),
            representation: rep.into(),
            enumerators: names
                .iter()
                .enumerate()
                .map(|(i, n)| Enumerator { name: (*n).into(), values: vec![value(i)] })
                .collect(),
            semantics: String::new(),
            location: Default::default(),
        }));
        name
    }

    fn declare(&mut self, ty: &Ty) -> String {
        match ty {
            Ty::Basic(i) => BASICS[*i].0.into(),
            Ty::Enum { rep, enumerators } => {
                let names: Vec<String> = (0..*enumerators).map(|i| format!("E{i}")).collect();
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                let name = self.fresh("Enum");
                self.enumeration(name, BASICS[ENUM_REPS[*rep]].0, &names, |i| i as i64 * 7)
            }
            Ty::Bool => "HLAboolean".into(),
            Ty::Ascii => "HLAASCIIstring".into(),
            Ty::Unicode => "HLAunicodeString".into(),
            Ty::Octets(None) => "HLAopaqueData".into(),
            Ty::Octets(Some(n)) => {
                let name = self.fresh("Octets");
                self.array(name, "HLAoctet".into(), Cardinality::Fixed(*n as u64), ArrayEncoding::Fixed)
            }
            Ty::Fixed(t, n) => {
                let elem = self.declare(t);
                let name = self.fresh("Fixed");
                self.array(name, elem, Cardinality::Fixed(*n as u64), ArrayEncoding::Fixed)
            }
            Ty::Var(t) => {
                let elem = self.declare(t);
                let name = self.fresh("Var");
                self.array(name, elem, Cardinality::Dynamic, ArrayEncoding::Variable)
            }
            Ty::Record(fields) => {
                let fields = fields
                    .iter()
                    .enumerate()
                    .map(|(i, f)| Field {
                        name: format!("f{i}"),
                        datatype: self.declare(f),
                        semantics: String::new(),
                    })
                    .collect();
                let name = self.fresh("Rec");
                self.types.push(DataType::FixedRecord(FixedRecordData {
                    name: name.clone(),
                    encoding: RecordEncoding::Fixed,
                    fields,
                    semantics: String::new(),
                    location: Default::default(),
                }));
                name
            }
            Ty::Variant { alts, extendable, other, rep } => {
                let names: Vec<String> = (0..alts.len()).map(|i| format!("A{i}")).collect();
                let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
                let disc_name = self.fresh("Disc");
                let disc = self.enumeration(disc_name, BASICS[ENUM_REPS[*rep]].0, &name_refs, disc_value);
                let mut alternatives: Vec<Alternative> = alts
                    .iter()
                    .zip(&names)
                    .map(|(alt, n)| Alternative {
                        selectors: vec![EnumeratorSelector::Name(n.clone())],
                        name: format!("Alt{n}"),
                        datatype: alt.as_ref().map(|t| self.declare(t)),
                        semantics: String::new(),
                    })
                    .collect();
                if *other {
                    alternatives.push(Alternative {
                        selectors: vec![EnumeratorSelector::Other],
                        name: "Else".into(),
                        datatype: Some(BASICS[2].0.into()),
                        semantics: String::new(),
                    });
                }
                let name = self.fresh("Variant");
                self.types.push(DataType::VariantRecord(VariantRecordData {
                    name: name.clone(),
                    discriminant: "Kind".into(),
                    discriminant_type: disc,
                    alternatives,
                    encoding: if *extendable {
                        VariantEncoding::Extendable
                    } else {
                        VariantEncoding::Variant
                    },
                    semantics: String::new(),
                    location: Default::default(),
                }));
                name
            }
        }
    }
}

fn codec_for(ty: &Ty) -> TypeCodec {
    let mut d = Declarer::new();
    let root = d.declare(ty);
    let mut model = ObjectModel::empty(Dialect::Ieee1516_2010);
    model.datatypes = d.types;
    model.reindex();
    TypeCodec::new(&model, &root).unwrap()
}

fn type_and_value() -> impl Strategy<Value = (Ty, Value)> {
    ty_strategy().prop_flat_map(|ty| {
        let values = value_strategy(&ty);
        (Just(ty), values)
    })
}

proptest! {
    #[test]
    fn decode_inverts_encode((ty, value) in type_and_value()) {
        let codec = codec_for(&ty);
        let bytes = codec.encode(&value).unwrap();
        prop_assert!(bytes.len() >= codec.min_encoded_size());
        prop_assert_eq!(&codec.decode(&bytes).unwrap(), &value);
        let portico = codec.with_profile(Profile::PorticoCompat);
        prop_assert_eq!(portico.decode(&portico.encode(&value).unwrap()).unwrap(), value);
    }

    #[test]
    fn default_values_encode_and_round_trip(ty in ty_strategy()) {
        let codec = codec_for(&ty);
        let value = codec.default_value();
        let bytes = codec.encode(&value).unwrap();
        prop_assert!(bytes.len() >= codec.min_encoded_size());
        prop_assert_eq!(codec.decode(&bytes).unwrap(), value);
        prop_assert!(!codec.has_opaque_parts());
    }

    #[test]
    fn truncated_encodings_fail((ty, value) in type_and_value()) {
        let codec = codec_for(&ty);
        let bytes = codec.encode(&value).unwrap();
        for cut in 0..bytes.len() {
            prop_assert!(codec.decode(&bytes[..cut]).is_err(), "{} of {} octets decoded", cut, bytes.len());
        }
        let portico = codec.with_profile(Profile::PorticoCompat);
        let bytes = portico.encode(&value).unwrap();
        for cut in 0..bytes.len() {
            prop_assert!(portico.decode(&bytes[..cut]).is_err(), "Portico: {} of {} octets", cut, bytes.len());
        }
    }

    #[test]
    fn garbage_never_panics(ty in ty_strategy(), garbage in proptest::collection::vec(any::<u8>(), 0..64)) {
        let codec = codec_for(&ty);
        let _ = codec.decode(&garbage);
        let _ = codec.with_profile(Profile::PorticoCompat).decode(&garbage);
    }

    #[test]
    fn corrupted_encodings_never_panic(
        (ty, value) in type_and_value(),
        flips in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..4),
    ) {
        let codec = codec_for(&ty);
        let mut bytes = codec.encode(&value).unwrap();
        if !bytes.is_empty() {
            for (at, x) in flips {
                let i = at.index(bytes.len());
                bytes[i] ^= x;
            }
        }
        // A value re-encodes to something that decodes again: corrupted input never poisons.
        if let Ok(v) = codec.decode(&bytes) {
            let again = codec.encode(&v).unwrap();
            prop_assert!(codec.decode(&again).is_ok());
        }
    }
}
