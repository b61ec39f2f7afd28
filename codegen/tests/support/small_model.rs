//! A small FOM built by hand (independent of the XML parser), holding one of each datatype
//! kind and the identifier hazards of fom-encoding.md §4.2.

use cb3a_fom::*;

fn basic(name: &str, bits: u32, endian: Endian, kind: BasicKind) -> DataType {
    DataType::Basic(BasicData {
        name: name.into(),
        size_bits: bits,
        interpretation: String::new(),
        endian,
        encoding: String::new(),
        kind,
        location: Location::default(),
    })
}

fn simple(name: &str, repr: &str) -> DataType {
    DataType::Simple(SimpleData {
        name: name.into(),
        representation: repr.into(),
        units: String::new(),
        resolution: String::new(),
        accuracy: String::new(),
        semantics: String::new(),
        location: Location::default(),
    })
}

fn enumeration(name: &str, repr: &str, items: &[(&str, i64)]) -> DataType {
    DataType::Enumerated(EnumeratedData {
        name: name.into(),
        representation: repr.into(),
        enumerators: items.iter().map(|(n, v)| Enumerator { name: (*n).into(), values: vec![*v] }).collect(),
        semantics: String::new(),
        location: Location::default(),
    })
}

fn array(name: &str, elem: &str, card: Cardinality, encoding: ArrayEncoding) -> DataType {
    DataType::Array(ArrayData {
        name: name.into(),
        element_type: elem.into(),
        cardinality: vec![card],
        encoding,
        semantics: String::new(),
        location: Location::default(),
    })
}

fn record(name: &str, fields: &[(&str, &str)], semantics: &str) -> DataType {
    DataType::FixedRecord(FixedRecordData {
        name: name.into(),
        encoding: RecordEncoding::Fixed,
        fields: fields
            .iter()
            .map(|(n, t)| Field { name: (*n).into(), datatype: (*t).into(), semantics: String::new() })
            .collect(),
        semantics: semantics.into(),
        location: Location::default(),
    })
}

fn alt(selectors: Vec<EnumeratorSelector>, name: &str, datatype: Option<&str>) -> Alternative {
    Alternative { selectors, name: name.into(), datatype: datatype.map(Into::into), semantics: String::new() }
}

fn variant(name: &str, disc_type: &str, alts: Vec<Alternative>, encoding: VariantEncoding) -> DataType {
    DataType::VariantRecord(VariantRecordData {
        name: name.into(),
        discriminant: "Kind".into(),
        discriminant_type: disc_type.into(),
        alternatives: alts,
        encoding,
        semantics: String::new(),
        location: Location::default(),
    })
}

fn attribute(name: &str, datatype: &str) -> Attribute {
    Attribute {
        name: name.into(),
        datatype: datatype.into(),
        update_type: UpdateType::Conditional,
        update_condition: String::new(),
        ownership: String::new(),
        sharing: Sharing::PublishSubscribe,
        transportation: "HLAreliable".into(),
        order: Order::Receive,
        dimensions: Vec::new(),
        semantics: String::new(),
        location: Location::default(),
    }
}

fn object(qualified: &str, parent: Option<usize>, attrs: Vec<Attribute>, semantics: &str) -> ObjectClass {
    ObjectClass {
        name: qualified.rsplit('.').next().unwrap_or(qualified).into(),
        qualified_name: qualified.into(),
        parent,
        sharing: Sharing::PublishSubscribe,
        semantics: semantics.into(),
        attributes: attrs,
        location: Location::default(),
    }
}

fn interaction(qualified: &str, parent: Option<usize>, params: &[(&str, &str)]) -> InteractionClass {
    InteractionClass {
        name: qualified.rsplit('.').next().unwrap_or(qualified).into(),
        qualified_name: qualified.into(),
        parent,
        sharing: Sharing::PublishSubscribe,
        transportation: "HLAreliable".into(),
        order: Order::Receive,
        dimensions: Vec::new(),
        semantics: String::new(),
        parameters: params
            .iter()
            .map(|(n, t)| Parameter {
                name: (*n).into(),
                datatype: (*t).into(),
                semantics: String::new(),
                location: Location::default(),
            })
            .collect(),
        location: Location::default(),
    }
}

pub fn small_model() -> ObjectModel {
    use ArrayEncoding::{Fixed, Variable};
    use BasicKind::*;
    use Cardinality::{Dynamic, Fixed as N};
    use Endian::{Big, Little};
    use EnumeratorSelector::{Name, Other, Range};
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    m.sources.push("tests/support/small.xml".into());
    m.datatypes = vec![
        basic("HLAoctet", 8, Big, UnsignedInteger),
        basic("HLAinteger16LE", 16, Little, SignedInteger),
        basic("HLAinteger32BE", 32, Big, SignedInteger),
        basic("HLAinteger32LE", 32, Little, SignedInteger),
        basic("HLAfloat64BE", 64, Big, Float),
        basic("RPRunsignedInteger16BE", 16, Big, UnsignedInteger),
        simple("HLAASCIIchar", "HLAoctet"),
        simple("HLAbyte", "HLAoctet"),
        simple("MetersLE", "HLAinteger32LE"),
        enumeration("HLAboolean", "HLAinteger32BE", &[("HLAfalse", 0), ("HLAtrue", 1)]),
        array("HLAASCIIstring", "HLAASCIIchar", Dynamic, Variable),
        array("HLAopaqueData", "HLAbyte", Dynamic, Variable),
        // Awkward enumerators: a leading digit, our `Unknown`, a spelling clash, `Self`.
        enumeration(
            "RangeEnum8",
            "HLAoctet",
            &[
                ("40km", 1),
                ("80lm", 2),
                ("Unknown", 3),
                ("Entity_Type-Kind", 4),
                ("Entity_Type_Kind", 5),
                ("Self", 6),
            ],
        ),
        enumeration("ColourEnum16", "RPRunsignedInteger16BE", &[("Red", 1), ("Green", 2), ("Blue", 3)]),
        // fom-encoding.md §2.5: {a octet; b i32; c f64} is 16 bytes.
        record(
            "Result",
            &[("a", "HLAoctet"), ("b", "HLAinteger32BE"), ("c", "HLAfloat64BE")],
            "A record named like std's Result.\n    Indented `code` [link] <b>html</b>\n        fn main() {}",
        ),
        record(
            "MixedStruct",
            &[
                ("type", "HLAoctet"),
                ("name", "HLAASCIIstring"),
                ("Type", "HLAoctet"),
                ("value", "HLAfloat64BE"),
            ],
            "",
        ),
        record("LittleStruct", &[("x", "MetersLE"), ("y", "HLAinteger16LE"), ("ok", "HLAboolean")], ""),
        array("ResultArray2", "Result", N(2), Fixed),
        array("ResultList", "Result", Dynamic, Variable),
        array("Octets3", "HLAoctet", N(3), Fixed),
        array("LengthlessArray", "HLAoctet", Dynamic, ArrayEncoding::Custom("RPRlengthlessArray".into())),
        variant(
            "ValueVariant",
            "ColourEnum16",
            vec![
                alt(vec![Name("Red".into())], "RedValue", Some("HLAfloat64BE")),
                alt(vec![Name("Green".into())], "Nothing", None),
                alt(vec![Other], "Anything", Some("HLAoctet")),
            ],
            VariantEncoding::Variant,
        ),
        variant(
            "RangeVariant",
            "RangeEnum8",
            vec![
                alt(vec![Range("40km".into(), "Unknown".into())], "Near", Some("HLAinteger32BE")),
                alt(vec![Name("Self".into())], "Myself", Some("HLAASCIIstring")),
            ],
            VariantEncoding::Variant,
        ),
        variant(
            "GrowingVariant",
            "ColourEnum16",
            vec![
                alt(vec![Name("Red".into())], "Wide", Some("HLAfloat64BE")),
                alt(vec![Name("Blue".into())], "Small", Some("HLAinteger16LE")),
            ],
            VariantEncoding::Extendable,
        ),
        // RPR's custom encodings with a known layout.
        array("Pad32", "HLAoctet", Dynamic, ArrayEncoding::Custom("RPRpaddingTo32Array".into())),
        array("ObjectId", "HLAASCIIchar", Dynamic, ArrayEncoding::Custom("RPRnullTerminatedArray".into())),
        record(
            "RprLike",
            &[("a", "HLAoctet"), ("pad", "Pad32"), ("id", "ObjectId"), ("b", "HLAinteger16LE")],
            "",
        ),
        // NETN has records without fields.
        record("EmptyStruct", &[], ""),
        // A datatype named like a class, in its own namespace.
        simple("Vehicle", "HLAinteger32BE"),
    ];
    m.reindex();
    m.object_classes = vec![
        object("HLAobjectRoot", None, vec![attribute("HLAprivilegeToDeleteObject", "Octets3")], ""),
        object(
            "HLAobjectRoot.Vehicle",
            Some(0),
            vec![
                attribute("type", "RangeEnum8"),
                attribute("Position", "Result"),
                attribute("1", "HLAASCIIstring"),
                attribute("Payload", "NoSuchType"),
            ],
            "A vehicle. See [the spec] and <this>.",
        ),
        object("HLAobjectRoot.Vehicle.Result", Some(1), vec![attribute("Colour", "ColourEnum16")], ""),
        object("HLAobjectRoot.Manager.HLAadjust", Some(0), vec![], ""),
        object("HLAobjectRoot.Federate.HLAadjust", Some(0), vec![attribute("Value", "ValueVariant")], ""),
    ];
    m.interaction_classes = vec![
        interaction("HLAinteractionRoot", None, &[]),
        interaction(
            "HLAinteractionRoot.Vehicle",
            Some(0),
            &[("Speed", "HLAfloat64BE"), ("self", "LittleStruct")],
        ),
        interaction(
            "HLAinteractionRoot.Vehicle.Stop",
            Some(1),
            &[("Where", "RangeVariant"), ("Growth", "GrowingVariant")],
        ),
    ];
    m
}
