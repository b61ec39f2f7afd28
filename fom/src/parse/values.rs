//! Parsers for the small value languages inside OMT fields: cardinalities, variant
//! selectors, enumerator values, order/sharing/updateType, and basic-kind classification.
//! Each returns the error kind only; the caller knows the location.

use crate::{BasicKind, Cardinality, Endian, EnumeratorSelector, FomErrorKind, Order, Sharing, UpdateType};

/// `Dynamic`, `N`, `[lo..hi]` or Portico's `(lo..hi)`, comma-separated per dimension,
/// whitespace allowed around every part.
pub(crate) fn cardinality(text: &str) -> Result<Vec<Cardinality>, FomErrorKind> {
    let bad = || FomErrorKind::BadCardinality { value: text.trim().to_string() };
    if text.trim().is_empty() {
        return Err(bad());
    }
    text.split(',')
        .map(|part| {
            let p = part.trim();
            if p.eq_ignore_ascii_case("dynamic") {
                return Ok(Cardinality::Dynamic);
            }
            let inner = p
                .strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .or_else(|| p.strip_prefix('(').and_then(|r| r.strip_suffix(')')));
            match inner {
                Some(range) => {
                    let (lo, hi) = range.split_once("..").ok_or_else(bad)?;
                    let lo: u64 = lo.trim().parse().map_err(|_| bad())?;
                    let hi: u64 = hi.trim().parse().map_err(|_| bad())?;
                    if lo > hi {
                        return Err(bad());
                    }
                    Ok(Cardinality::Range(lo, hi))
                }
                None => p.parse::<u64>().map(Cardinality::Fixed).map_err(|_| bad()),
            }
        })
        .collect()
}

/// A variant alternative's `enumerator` text: `HLAother`, names, and `[First .. Last]`
/// ranges, comma-separated (commas inside brackets do not split).
pub(crate) fn selectors(text: &str) -> Result<Vec<EnumeratorSelector>, FomErrorKind> {
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut start = 0;
    let mut parts = Vec::new();
    for (i, c) in text.char_indices() {
        match c {
            '[' => depth += 1,
            ']' => depth = depth.saturating_sub(1),
            ',' if depth == 0 => {
                parts.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&text[start..]);
    for part in parts {
        let p = part.trim();
        if p.is_empty() {
            return Err(FomErrorKind::BadValue {
                field: "enumerator".into(),
                value: text.trim().into(),
                expected: "enumerator names, `[First .. Last]` ranges or HLAother, comma-separated",
            });
        }
        if p == "HLAother" {
            out.push(EnumeratorSelector::Other);
        } else if let Some(range) = p.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            match range.split_once("..") {
                Some((a, b)) if !a.trim().is_empty() && !b.trim().is_empty() => {
                    out.push(EnumeratorSelector::Range(a.trim().into(), b.trim().into()))
                }
                _ => {
                    return Err(FomErrorKind::BadValue {
                        field: "enumerator range".into(),
                        value: p.into(),
                        expected: "`[First .. Last]`",
                    });
                }
            }
        } else {
            out.push(EnumeratorSelector::Name(p.into()));
        }
    }
    Ok(out)
}

/// Enumerator values: one or several integers (comma/whitespace separated).
pub(crate) fn enum_values(texts: &[&str], element: &str) -> Result<Vec<i64>, FomErrorKind> {
    let mut out = Vec::new();
    for t in texts {
        let mut any = false;
        for v in t.split(|c: char| c == ',' || c.is_whitespace()).filter(|v| !v.is_empty()) {
            any = true;
            // OpenRTI's ASCII-char enumerations give the character itself (`values="H"`).
            let mut chars = v.chars();
            if let (Some(c), None) = (chars.next(), chars.next())
                && !c.is_ascii_digit()
                && c != '-'
            {
                out.push(i64::from(u32::from(c)));
                continue;
            }
            // Unsigned 64-bit representations reach 2^64 - 1: such values keep their bits
            // in the i64 (the representation, checked after merging, says how to read them).
            let n =
                v.parse::<i128>().ok().filter(|n| (i128::from(i64::MIN)..=i128::from(u64::MAX)).contains(n));
            let n = n.ok_or_else(|| FomErrorKind::BadNumber {
                element: element.into(),
                field: "value".into(),
                value: v.into(),
                expected: "an integer from -2^63 to 2^64 - 1",
            })?;
            out.push(i64::try_from(n).unwrap_or(n as u64 as i64));
        }
        if !any {
            return Err(FomErrorKind::Empty { element: element.into(), field: "value".into() });
        }
    }
    Ok(out)
}

pub(crate) fn order(text: &str) -> Result<Order, FomErrorKind> {
    match text.trim().to_ascii_lowercase().as_str() {
        "receive" => Ok(Order::Receive),
        "timestamp" => Ok(Order::TimeStamp),
        _ => Err(FomErrorKind::BadValue {
            field: "order".into(),
            value: text.trim().into(),
            expected: "Receive or TimeStamp",
        }),
    }
}

pub(crate) fn sharing(text: &str) -> Result<Sharing, FomErrorKind> {
    match text.trim().to_ascii_lowercase().as_str() {
        "publish" => Ok(Sharing::Publish),
        "subscribe" => Ok(Sharing::Subscribe),
        "publishsubscribe" => Ok(Sharing::PublishSubscribe),
        "neither" | "na" | "" => Ok(Sharing::Neither),
        _ => Err(FomErrorKind::BadValue {
            field: "sharing".into(),
            value: text.trim().into(),
            expected: "Publish, Subscribe, PublishSubscribe or Neither",
        }),
    }
}

pub(crate) fn update_type(text: &str) -> Result<UpdateType, FomErrorKind> {
    match text.trim().to_ascii_lowercase().as_str() {
        "static" => Ok(UpdateType::Static),
        "periodic" => Ok(UpdateType::Periodic),
        "conditional" => Ok(UpdateType::Conditional),
        "na" | "" => Ok(UpdateType::NA),
        _ => Err(FomErrorKind::BadValue {
            field: "updateType".into(),
            value: text.trim().into(),
            expected: "Static, Periodic, Conditional or NA",
        }),
    }
}

/// `Big`/`big`/`BigEndian`, `Little`/`LittleEndian`.
pub(crate) fn endian(text: &str) -> Result<Endian, FomErrorKind> {
    let t = text.trim().to_ascii_lowercase();
    if t.starts_with("big") {
        Ok(Endian::Big)
    } else if t.starts_with("little") {
        Ok(Endian::Little)
    } else {
        Err(FomErrorKind::BadEndian { value: text.trim().into() })
    }
}

/// Names whose kind the descriptive text gets wrong or leaves open.
const KIND_OVERRIDES: &[(&str, BasicKind)] = &[
    ("HLAoctet", BasicKind::Opaque),
    ("HLAoctetPairBE", BasicKind::Opaque),
    ("HLAoctetPairLE", BasicKind::Opaque),
    ("HLAbyte", BasicKind::Opaque),
];

/// Classifies a basic representation from its name, interpretation and encoding text.
pub(crate) fn basic_kind(name: &str, interpretation: &str, encoding: &str) -> BasicKind {
    if let Some((_, k)) = KIND_OVERRIDES.iter().find(|(n, _)| *n == name) {
        return *k;
    }
    let text = format!("{name} {interpretation} {encoding}").to_ascii_lowercase();
    // "unsigned" contains "signed": test it first.
    if text.contains("unsigned") {
        BasicKind::UnsignedInteger
    } else if ["float", "ieee", "single-precision", "double-precision", "floating"]
        .iter()
        .any(|k| text.contains(k))
    {
        BasicKind::Float
    } else if ["integer", "signed", "two's complement", "twos complement"].iter().any(|k| text.contains(k)) {
        BasicKind::SignedInteger
    } else {
        BasicKind::Opaque
    }
}

/// A dimensions list: whitespace/comma separated names, `NA` meaning none.
pub(crate) fn name_list(text: &str) -> Vec<String> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|s| !s.is_empty() && *s != "NA")
        .map(str::to_string)
        .collect()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn cardinality_forms() {
        assert_eq!(cardinality(" Dynamic ").unwrap(), vec![Cardinality::Dynamic]);
        assert_eq!(cardinality("0").unwrap(), vec![Cardinality::Fixed(0)]);
        assert_eq!(cardinality("[1..2147483647]").unwrap(), vec![Cardinality::Range(1, 2147483647)]);
        assert_eq!(
            cardinality("4,(1..4),Dynamic").unwrap(),
            vec![Cardinality::Fixed(4), Cardinality::Range(1, 4), Cardinality::Dynamic]
        );
        assert_eq!(cardinality("[ 0 .. 64 ]").unwrap(), vec![Cardinality::Range(0, 64)]);
        for bad in ["-6", "six", "", "[5..2]", "[1..]", "4,,2"] {
            assert!(matches!(cardinality(bad), Err(FomErrorKind::BadCardinality { .. })), "{bad}");
        }
    }

    #[test]
    fn selector_lists_and_ranges() {
        assert_eq!(
            selectors("[Apprentice .. Senior], Master").unwrap(),
            vec![
                EnumeratorSelector::Range("Apprentice".into(), "Senior".into()),
                EnumeratorSelector::Name("Master".into())
            ]
        );
        assert_eq!(selectors("HLAother").unwrap(), vec![EnumeratorSelector::Other]);
        assert!(selectors("A,,B").is_err());
        assert!(selectors("[A ..]").is_err());
    }

    #[test]
    fn basic_kinds_from_text() {
        assert_eq!(basic_kind("RPRunsignedInteger16BE", "", ""), BasicKind::UnsignedInteger);
        assert_eq!(
            basic_kind("UnsignedShort", "Integer in the range [0, 2^16 - 1]", "16-bit unsigned integer."),
            BasicKind::UnsignedInteger
        );
        assert_eq!(
            basic_kind("HLAfloat32BE", "", "32-bit IEEE normalized single-precision format"),
            BasicKind::Float
        );
        assert_eq!(
            basic_kind("HLAinteger16BE", "", "16-bit two's complement signed integer."),
            BasicKind::SignedInteger
        );
        assert_eq!(basic_kind("HLAoctet", "8-bit value", "Assumed to be portable"), BasicKind::Opaque);
        assert_eq!(basic_kind("HLAoctetPairLE", "16-bit value", "little endian integer"), BasicKind::Opaque);
    }

    #[test]
    fn endian_spellings() {
        assert_eq!(endian("big").unwrap(), Endian::Big);
        assert_eq!(endian(" BigEndian ").unwrap(), Endian::Big);
        assert_eq!(endian("Little").unwrap(), Endian::Little);
        assert!(matches!(endian("middle"), Err(FomErrorKind::BadEndian { .. })));
    }
}
