//! Checks on a merged model's datatype definitions that no single reference check sees:
//! enumerator values fit their representation, variant alternatives select disjoint values,
//! and no datatype contains itself by value (such a value would be infinitely large).

use std::collections::{BTreeMap, HashMap};

use crate::*;

pub(super) fn definitions(m: &ObjectModel) -> Result<(), FomError> {
    for dt in &m.datatypes {
        match dt {
            DataType::Enumerated(e) => enumerator_values_fit(m, e)?,
            DataType::VariantRecord(v) => alternatives_are_disjoint(m, v)?,
            _ => {}
        }
    }
    no_datatype_contains_itself(m)
}

/// The integer range of a representation (through simple types), or `None` when it is not
/// an integer the size of which is known (floats and odd sizes are refused elsewhere).
fn integer_range(m: &ObjectModel, representation: &str) -> Option<(i128, i128, String)> {
    let mut name = representation;
    for _ in 0..16 {
        match m.datatype(name) {
            Some(DataType::Simple(s)) => name = &s.representation,
            Some(DataType::Basic(b)) => {
                let bits = b.size_bits;
                if !matches!(bits, 8 | 16 | 32 | 64) || b.kind == BasicKind::Float {
                    return None;
                }
                let signed = b.kind == BasicKind::SignedInteger;
                let what = format!("{bits}-bit {}", if signed { "signed" } else { "unsigned" });
                return Some(if signed {
                    (-(1i128 << (bits - 1)), (1i128 << (bits - 1)) - 1, what)
                } else {
                    (0, (1i128 << bits) - 1, what)
                });
            }
            _ => return None,
        }
    }
    None
}

/// Values are stored as `i64`, an unsigned 64-bit one above `i64::MAX` with its bits
/// reinterpreted; which reading applies depends on the representation.
fn enumerator_values_fit(m: &ObjectModel, e: &EnumeratedData) -> Result<(), FomError> {
    let Some((lo, hi, what)) = integer_range(m, &e.representation) else { return Ok(()) };
    for x in &e.enumerators {
        for &v in &x.values {
            let value = if hi == i128::from(u64::MAX) { i128::from(v as u64) } else { i128::from(v) };
            if !(lo..=hi).contains(&value) {
                return Err(FomError::new(
                    e.location.clone(),
                    FomErrorKind::EnumeratorOutOfRange {
                        enumerator: format!("{}.{}", e.name, x.name),
                        value: value.to_string(),
                        representation: format!("{} ({what})", e.representation),
                    },
                ));
            }
        }
    }
    Ok(())
}

fn alternatives_are_disjoint(m: &ObjectModel, v: &VariantRecordData) -> Result<(), FomError> {
    let Some(DataType::Enumerated(e)) = m.datatype(&v.discriminant_type) else { return Ok(()) };
    let position = |n: &str| e.enumerators.iter().position(|x| x.name == n);
    let error = |kind| Err(FomError::new(v.location.clone(), kind));
    // Enumerator index -> the alternative that first selected it.
    let mut taken: BTreeMap<usize, &str> = BTreeMap::new();
    let mut other: Option<&str> = None;
    for alt in &v.alternatives {
        for sel in &alt.selectors {
            let (first, last) = match sel {
                EnumeratorSelector::Other => {
                    if let Some(first) = other.replace(&alt.name) {
                        return error(FomErrorKind::OverlappingAlternatives {
                            variant: v.name.clone(),
                            selector: "HLAother".into(),
                            alternatives: Box::new([first.into(), alt.name.clone()]),
                        });
                    }
                    continue;
                }
                EnumeratorSelector::Name(n) => (n, n),
                EnumeratorSelector::Range(a, b) => (a, b),
            };
            // Unknown names are the reference check's to report.
            let (Some(a), Some(b)) = (position(first), position(last)) else { continue };
            if a > b {
                return error(FomErrorKind::BackwardRange {
                    variant: v.name.clone(),
                    alternative: alt.name.clone(),
                    range: format!("[{first} .. {last}]"),
                });
            }
            for i in a..=b {
                if let Some(prev) = taken.insert(i, &alt.name) {
                    let selector = e.enumerators.get(i).map(|x| x.name.clone()).unwrap_or_default();
                    return error(FomErrorKind::OverlappingAlternatives {
                        variant: v.name.clone(),
                        selector,
                        alternatives: Box::new([prev.into(), alt.name.clone()]),
                    });
                }
            }
        }
    }
    Ok(())
}

/// The datatypes a value of `dt` holds inline, with no chance of being empty: record
/// fields, simple representations, elements of arrays that always hold at least one, and
/// variant alternatives. A variable array that may be empty is what ends a recursive type.
fn by_value_members(dt: &DataType) -> Vec<&str> {
    match dt {
        DataType::Simple(s) => vec![s.representation.as_str()],
        DataType::FixedRecord(r) if r.encoding == RecordEncoding::Fixed => {
            r.fields.iter().map(|f| f.datatype.as_str()).collect()
        }
        DataType::Array(a) if !matches!(a.encoding, ArrayEncoding::Custom(_)) => {
            let never_empty = !a.cardinality.is_empty()
                && a.cardinality.iter().all(|c| match c {
                    Cardinality::Fixed(n) => *n > 0,
                    Cardinality::Range(lo, _) => *lo > 0,
                    Cardinality::Dynamic => false,
                });
            if never_empty { vec![a.element_type.as_str()] } else { Vec::new() }
        }
        DataType::VariantRecord(v) if !matches!(v.encoding, VariantEncoding::Custom(_)) => {
            v.alternatives.iter().filter_map(|a| a.datatype.as_deref()).collect()
        }
        _ => Vec::new(),
    }
}

/// Depth-first search for a cycle of by-value containment; reports the first datatype
/// (in declaration order) on one, with the cycle spelled out.
fn no_datatype_contains_itself(m: &ObjectModel) -> Result<(), FomError> {
    let index: HashMap<&str, usize> = m.datatypes.iter().enumerate().map(|(i, d)| (d.name(), i)).collect();
    let edges: Vec<Vec<usize>> = m
        .datatypes
        .iter()
        .map(|d| by_value_members(d).into_iter().filter_map(|n| index.get(n).copied()).collect())
        .collect();
    // 0 unvisited, 1 on the current path, 2 done.
    let mut state = vec![0u8; edges.len()];
    for start in 0..edges.len() {
        if state.get(start) != Some(&0) {
            continue;
        }
        // An explicit stack: a hostile chain of datatypes must not overflow ours.
        let mut path: Vec<(usize, usize)> = vec![(start, 0)];
        if let Some(s) = state.get_mut(start) {
            *s = 1;
        }
        while let Some(&mut (node, ref mut next)) = path.last_mut() {
            let Some(&child) = edges.get(node).and_then(|e| e.get(*next)) else {
                if let Some(s) = state.get_mut(node) {
                    *s = 2;
                }
                path.pop();
                continue;
            };
            *next += 1;
            match state.get(child) {
                Some(0) => {
                    if let Some(s) = state.get_mut(child) {
                        *s = 1;
                    }
                    path.push((child, 0));
                }
                Some(1) => {
                    let from = path.iter().position(|&(n, _)| n == child).unwrap_or(0);
                    let names: Vec<&str> = path
                        .iter()
                        .skip(from)
                        .map(|&(n, _)| n)
                        .chain([child])
                        .filter_map(|n| m.datatypes.get(n).map(DataType::name))
                        .collect();
                    let Some(dt) = m.datatypes.get(child) else { break };
                    return Err(FomError::new(
                        dt.location().clone(),
                        FomErrorKind::ContainsItself { name: dt.name().into(), cycle: names.join(" -> ") },
                    ));
                }
                _ => {}
            }
        }
    }
    Ok(())
}
