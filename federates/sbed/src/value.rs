//! Runtime values of the expression language: a small, JSON-shaped subset of ECMAScript values.

use std::collections::BTreeMap;
use std::fmt;

/// A datamodel value. Numbers are `f64` (integers are exact up to 2^53), objects keep their keys
/// sorted so printing and logs are deterministic.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum Value {
    /// A declared variable without a value, or a missing object field.
    #[default]
    Undefined,
    /// The explicit `null` literal.
    Null,
    Bool(bool),
    Number(f64),
    String(String),
    Array(Vec<Value>),
    Object(BTreeMap<String, Value>),
}

impl Value {
    /// ECMAScript truthiness: `false`, `0`, `NaN`, `""`, `null` and `undefined` are false.
    pub fn truthy(&self) -> bool {
        match self {
            Value::Undefined | Value::Null => false,
            Value::Bool(b) => *b,
            Value::Number(n) => *n != 0.0 && !n.is_nan(),
            Value::String(s) => !s.is_empty(),
            Value::Array(_) | Value::Object(_) => true,
        }
    }

    /// The number inside, if this is a number.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Number(n) => Some(*n),
            _ => None,
        }
    }

    /// The text inside, if this is a string.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    /// A field of an object (`Undefined` when absent or when this is not an object).
    pub fn field(&self, name: &str) -> Value {
        match self {
            Value::Object(map) => map.get(name).cloned().unwrap_or(Value::Undefined),
            Value::Array(items) if name == "length" => Value::Number(items.len() as f64),
            Value::String(s) if name == "length" => Value::Number(s.chars().count() as f64),
            _ => Value::Undefined,
        }
    }

    /// Builds an object from `(key, value)` pairs.
    pub fn object<K: Into<String>>(pairs: impl IntoIterator<Item = (K, Value)>) -> Value {
        Value::Object(pairs.into_iter().map(|(k, v)| (k.into(), v)).collect())
    }

    /// Makes this value the object of `pairs` (as [`Value::object`] builds it), reusing its
    /// map, keys and nodes when it already is an object with exactly these keys: a host that
    /// refreshes the same fields every step then allocates nothing. Fastest with `pairs` in key
    /// order (the map's own order): the keys are then checked in one walk, not looked up.
    pub fn refill_object<const N: usize>(&mut self, pairs: [(&str, Value); N]) {
        let Value::Object(map) = self else {
            *self = Value::object(pairs);
            return;
        };
        let keys = pairs.each_ref().map(|(k, _)| *k);
        let mut pairs = pairs.into_iter();
        if map.len() == N {
            // While the map's keys (in order) are the pairs' keys, the values go in on the walk.
            for (key, slot) in map.iter_mut() {
                if pairs.as_slice().first().is_none_or(|(k, _)| key != k) {
                    break;
                }
                if let Some((_, v)) = pairs.next() {
                    *slot = v;
                }
            }
        }
        if pairs.len() == 0 {
            return;
        }
        for (k, v) in pairs {
            match map.get_mut(k) {
                Some(slot) => *slot = v,
                None => {
                    map.insert(k.to_owned(), v);
                }
            }
        }
        // Keys of an earlier object go (a key given twice keeps its last value).
        map.retain(|k, _| keys.contains(&k.as_str()));
    }

    /// The name of this value's type, for error messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Undefined => "undefined",
            Value::Null => "null",
            Value::Bool(_) => "boolean",
            Value::Number(_) => "number",
            Value::String(_) => "string",
            Value::Array(_) => "array",
            Value::Object(_) => "object",
        }
    }

    /// Converts to JSON; `undefined` becomes `null` and non-finite numbers become `null`.
    pub fn to_json(&self) -> serde_json::Value {
        match self {
            Value::Undefined | Value::Null => serde_json::Value::Null,
            Value::Bool(b) => serde_json::Value::Bool(*b),
            Value::Number(n) => {
                if n.fract() == 0.0 && n.abs() < 9.0e15 {
                    serde_json::Value::from(*n as i64)
                } else {
                    serde_json::Number::from_f64(*n)
                        .map_or(serde_json::Value::Null, serde_json::Value::Number)
                }
            }
            Value::String(s) => serde_json::Value::String(s.clone()),
            Value::Array(items) => serde_json::Value::Array(items.iter().map(Value::to_json).collect()),
            Value::Object(map) => {
                serde_json::Value::Object(map.iter().map(|(k, v)| (k.clone(), v.to_json())).collect())
            }
        }
    }

    /// Converts from JSON.
    pub fn from_json(json: &serde_json::Value) -> Value {
        match json {
            serde_json::Value::Null => Value::Null,
            serde_json::Value::Bool(b) => Value::Bool(*b),
            serde_json::Value::Number(n) => Value::Number(n.as_f64().unwrap_or(f64::NAN)),
            serde_json::Value::String(s) => Value::String(s.clone()),
            serde_json::Value::Array(items) => Value::Array(items.iter().map(Value::from_json).collect()),
            serde_json::Value::Object(map) => {
                Value::Object(map.iter().map(|(k, v)| (k.clone(), Value::from_json(v))).collect())
            }
        }
    }
}

impl fmt::Display for Value {
    /// ECMAScript-like string conversion: integers print without a fraction, strings unquoted.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Undefined => f.write_str("undefined"),
            Value::Null => f.write_str("null"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Number(n) => {
                if n.fract() == 0.0 && n.abs() < 1.0e21 {
                    write!(f, "{}", *n as i128)
                } else {
                    write!(f, "{n}")
                }
            }
            Value::String(s) => f.write_str(s),
            Value::Array(_) | Value::Object(_) => write!(f, "{}", self.to_json()),
        }
    }
}

impl From<f64> for Value {
    fn from(n: f64) -> Self {
        Value::Number(n)
    }
}
impl From<i64> for Value {
    fn from(n: i64) -> Self {
        Value::Number(n as f64)
    }
}
impl From<bool> for Value {
    fn from(b: bool) -> Self {
        Value::Bool(b)
    }
}
impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::String(s.to_owned())
    }
}
impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::String(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refill_object_gives_the_object_of_its_pairs_whatever_was_there() {
        let pairs = || [("b", Value::from(2.0)), ("a", Value::from("x")), ("c", Value::Null)];
        let sorted = || [("a", Value::from("x")), ("b", Value::from(2.0)), ("c", Value::Null)];
        let want = Value::object(pairs());
        let before = [
            Value::Undefined,
            Value::from(3.0),
            Value::object([("a", Value::from(1.0)), ("b", Value::from(1.0)), ("c", Value::from(1.0))]),
            Value::object([("a", Value::from(1.0)), ("z", Value::from(1.0)), ("c", Value::from(1.0))]),
            Value::object([("a", Value::from(1.0)), ("q", Value::from(1.0))]),
            Value::object([
                ("a", Value::from(1.0)),
                ("b", Value::from(1.0)),
                ("c", Value::from(1.0)),
                ("d", Value::Null),
            ]),
        ];
        for old in before {
            let mut v = old.clone();
            v.refill_object(pairs());
            assert_eq!(v, want, "refilled from {old:?}");
            let mut v = old.clone();
            v.refill_object(sorted());
            assert_eq!(v, want, "refilled in key order from {old:?}");
        }
        let mut v = Value::object([("a", Value::from(1.0)), ("b", Value::from(1.0))]);
        v.refill_object([("a", Value::from(5.0)), ("a", Value::from(6.0))]);
        assert_eq!(v, Value::object([("a", Value::from(5.0)), ("a", Value::from(6.0))]));
    }
}
