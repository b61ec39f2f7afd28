//! Small datatype builders for codec tests: each makes one model entry, with empty texts.

use cb3a_fom::{
    Alternative, ArrayData, ArrayEncoding, BasicData, BasicKind, Cardinality, DataType, Endian,
    EnumeratedData, Enumerator, EnumeratorSelector, Field, FixedRecordData, RecordEncoding, SimpleData,
    VariantEncoding, VariantRecordData,
};

pub fn basic(name: &str, bits: u32, endian: Endian, kind: BasicKind) -> DataType {
    DataType::Basic(BasicData {
        name: name.into(),
        size_bits: bits,
        interpretation: String::new(),
        endian,
        encoding: String::new(),
        kind,
        location: Default::default(),
    })
}

pub fn simple(name: &str, rep: &str) -> DataType {
    DataType::Simple(SimpleData {
        name: name.into(),
        representation: rep.into(),
        units: String::new(),
        resolution: String::new(),
        accuracy: String::new(),
        semantics: String::new(),
        location: Default::default(),
    })
}

pub fn enumerated(name: &str, rep: &str, items: &[(&str, i64)]) -> DataType {
    DataType::Enumerated(EnumeratedData {
        name: name.into(),
        representation: rep.into(),
        enumerators: items.iter().map(|(n, v)| Enumerator { name: (*n).into(), values: vec![*v] }).collect(),
        semantics: String::new(),
        location: Default::default(),
    })
}

pub fn array(name: &str, elem: &str, cardinality: Cardinality, encoding: ArrayEncoding) -> DataType {
    DataType::Array(ArrayData {
        name: name.into(),
        element_type: elem.into(),
        cardinality: vec![cardinality],
        encoding,
        semantics: String::new(),
        location: Default::default(),
    })
}

pub fn record(name: &str, fields: &[(&str, &str)]) -> DataType {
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

pub fn variant(name: &str, disc_type: &str, alts: &[(&str, &str)], encoding: VariantEncoding) -> DataType {
    DataType::VariantRecord(VariantRecordData {
        name: name.into(),
        discriminant: "Kind".into(),
        discriminant_type: disc_type.into(),
        alternatives: alts
            .iter()
            .map(|(enumerator, dt)| Alternative {
                selectors: vec![EnumeratorSelector::Name((*enumerator).into())],
                name: format!("Alt{enumerator}"),
                datatype: Some((*dt).into()),
                semantics: String::new(),
            })
            .collect(),
        encoding,
        semantics: String::new(),
        location: Default::default(),
    })
}
