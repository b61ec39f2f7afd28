//! Recursive datatypes in the model-driven codec: a record holding a variable array of
//! itself is a tree the codec encodes and decodes like generated code does, and nesting is
//! bounded with a typed error in both directions, so hostile input cannot overflow the stack.
#![allow(clippy::unwrap_used)]

mod common;

use common::datatypes::*;

use cb3a_fom::codec::{DecodeError, EncodeErrorKind, MAX_RECURSION_DEPTH, TypeCodec, Value};
use cb3a_fom::{ArrayEncoding, Cardinality, DataType, Dialect, ObjectModel};

fn model(types: Vec<DataType>) -> ObjectModel {
    let mut m = ObjectModel::empty(Dialect::Ieee1516_2010);
    m.datatypes = types;
    m.reindex();
    m
}

/// Tree = {Label: i32, Weight: f64, Children: variable array of Tree}: boundary 8.
fn trees() -> ObjectModel {
    model(vec![
        record("Tree", &[("Label", "HLAinteger32BE"), ("Weight", "HLAfloat64BE"), ("Children", "Subtrees")]),
        array("Subtrees", "Tree", Cardinality::Dynamic, ArrayEncoding::Variable),
    ])
}

fn tree(label: i64, children: Vec<Value>) -> Value {
    Value::Record(vec![Value::Int(label), Value::Float(0.5), Value::Array(children)])
}

#[test]
fn a_record_holding_a_variable_array_of_itself_round_trips() {
    let m = trees();
    let codec = TypeCodec::new(&m, "Tree").unwrap();
    assert_eq!(codec.octet_boundary(), 8, "the f64 counts, through the cycle too");
    let value = tree(1, vec![tree(2, vec![]), tree(3, vec![tree(4, vec![])])]);
    let bytes = codec.encode(&value).unwrap();
    assert_eq!(codec.decode(&bytes).unwrap(), value);
    // Label, pad, weight, count 2, pad to the elements' 8, first child (label, pad, weight, count 0)...
    assert_eq!(&bytes[..24], &[0, 0, 0, 1, 0, 0, 0, 0, 0x3f, 0xe0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0]);
    let zero = Value::Record(vec![Value::Int(0), Value::Float(0.0), Value::Array(vec![])]);
    assert_eq!(codec.default_value(), zero);
    // The codec of the array alone holds the tree's plan alive by itself.
    let subtrees = TypeCodec::new(&m, "Subtrees").unwrap();
    drop(codec);
    let forest = Value::Array(vec![tree(5, vec![])]);
    assert_eq!(subtrees.decode(&subtrees.encode(&forest).unwrap()).unwrap(), forest);
}

/// `levels` trees of one child each, as bytes: label, pad, weight, count 1, pad, ...
fn chain_bytes(levels: usize) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(levels * 24);
    for level in 0..levels {
        bytes.extend_from_slice(&(level as i32).to_be_bytes());
        bytes.extend_from_slice(&[0; 4]);
        bytes.extend_from_slice(&0.5f64.to_be_bytes());
        let last = level + 1 == levels;
        bytes.extend_from_slice(&[0, 0, 0, u8::from(!last)]);
        if !last {
            bytes.extend_from_slice(&[0; 4]);
        }
    }
    bytes
}

#[test]
fn decoding_a_tree_nested_200_000_deep_is_an_error_not_a_stack_overflow() {
    let codec = TypeCodec::new(&trees(), "Tree").unwrap();
    codec.decode(&chain_bytes(MAX_RECURSION_DEPTH)).unwrap();
    let err = codec.decode(&chain_bytes(MAX_RECURSION_DEPTH + 1)).unwrap_err();
    assert!(matches!(err, DecodeError::TooDeep { limit: MAX_RECURSION_DEPTH, .. }), "{err}");
    let err = codec.decode(&chain_bytes(200_000)).unwrap_err();
    assert!(matches!(err, DecodeError::TooDeep { .. }), "{err}");
}

/// Takes a deep chain apart one level at a time: dropping it whole would recurse per level.
fn dismantle(mut value: Value) {
    loop {
        let next = match &mut value {
            Value::Record(fields) => match fields.get_mut(2) {
                Some(Value::Array(children)) => children.pop(),
                _ => None,
            },
            _ => None,
        };
        match next {
            Some(child) => value = child,
            None => return,
        }
    }
}

#[test]
fn encoding_a_tree_nested_200_000_deep_is_an_error_not_a_stack_overflow() {
    let codec = TypeCodec::new(&trees(), "Tree").unwrap();
    let mut deep = tree(0, vec![]);
    for label in 1..200_000 {
        deep = tree(label, vec![deep]);
    }
    let err = codec.encode(&deep).unwrap_err();
    assert!(matches!(err.kind, EncodeErrorKind::TooDeep { limit: MAX_RECURSION_DEPTH, .. }), "{}", err.kind);
    dismantle(deep);
}

#[test]
fn an_empty_array_of_8_octet_elements_forgives_the_padding_openrti_sends_after_it() {
    let m = model(vec![
        array("Doubles", "HLAfloat64BE", Cardinality::Dynamic, ArrayEncoding::Variable),
        array("Ints", "HLAinteger32BE", Cardinality::Dynamic, ArrayEncoding::Variable),
        record("Tail", &[("a", "HLAinteger32BE"), ("b", "Doubles")]),
        record("Middle", &[("b", "Doubles"), ("a", "HLAinteger32BE")]),
    ]);
    let doubles = TypeCodec::new(&m, "Doubles").unwrap();
    // Encoding stays as 1516.2 says: no padding after the count of an empty array.
    assert_eq!(doubles.encode(&Value::Array(vec![])).unwrap(), [0, 0, 0, 0]);
    assert_eq!(doubles.decode(&[0, 0, 0, 0, 0, 0, 0, 0]).unwrap(), Value::Array(vec![]));
    assert!(matches!(doubles.decode(&[0; 9]), Err(DecodeError::TrailingBytes { .. })));
    // As the last field of a record too.
    let tail = TypeCodec::new(&m, "Tail").unwrap();
    let empty_tail = Value::Record(vec![Value::Int(7), Value::Array(vec![])]);
    assert_eq!(tail.decode(&[0, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0]).unwrap(), empty_tail);
    assert_eq!(tail.decode(&[0, 0, 0, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]).unwrap(), empty_tail);
    // Only 8-octet elements leave such padding, and only at the end of the value.
    let ints = TypeCodec::new(&m, "Ints").unwrap();
    assert!(matches!(ints.decode(&[0; 8]), Err(DecodeError::TrailingBytes { .. })));
    let middle = TypeCodec::new(&m, "Middle").unwrap();
    let value = Value::Record(vec![Value::Array(vec![]), Value::Int(9)]);
    assert_eq!(middle.decode(&[0, 0, 0, 0, 0, 0, 0, 9]).unwrap(), value);
    assert!(matches!(
        middle.decode(&[0, 0, 0, 0, 0, 0, 0, 9, 0, 0, 0, 0]),
        Err(DecodeError::TrailingBytes { .. })
    ));
    assert!(doubles.decode(&doubles.encode(&Value::Array(vec![Value::Float(1.0)])).unwrap()).is_ok());
    // Generated code reads arrays through the same support functions and the same finish.
    let generated = |bytes: &[u8]| {
        cb3a_fom::__codegen::decode_value(bytes, |d| {
            cb3a_fom::__codegen::support::decode_variable_array(d, 8, 8, |d| d.get_f64_be())
        })
    };
    assert_eq!(generated(&[0; 8]), Ok(vec![]));
    assert!(matches!(generated(&[0; 12]), Err(DecodeError::TrailingBytes { .. })));
    let one = [0, 0, 0, 1, 0, 0, 0, 0, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
    assert!(
        matches!(doubles.decode(&one), Err(DecodeError::TrailingBytes { .. })),
        "only after a zero count"
    );
}
