//! Turning one collected [`Element`] into a model item. Every field is looked up in both
//! styles (XML attribute or child element), so 1516-2000, 2010, 2025 and mixed files share
//! this code.

use super::element::Element;
use super::{Source, collapse_ws, values};
use crate::*;

/// Where a field's error points: its own child element when it has one, else the parent.
fn field_offset(el: &Element, key: &str) -> usize {
    el.child(key).map_or(el.offset, |c| c.offset)
}

/// A required, non-empty field.
pub(crate) fn required<'e>(src: &Source, el: &'e Element, key: &str) -> Result<&'e str, FomError> {
    match el.value(key) {
        None => {
            Err(src.error(el.offset, FomErrorKind::Missing { element: el.name.clone(), field: key.into() }))
        }
        Some("") => Err(src.error(
            field_offset(el, key),
            FomErrorKind::Empty { element: el.name.clone(), field: key.into() },
        )),
        Some(v) => Ok(v),
    }
}

fn optional(el: &Element, key: &str) -> String {
    el.value(key).unwrap_or_default().to_string()
}

fn with_loc<T>(src: &Source, el: &Element, key: &str, r: Result<T, FomErrorKind>) -> Result<T, FomError> {
    r.map_err(|k| src.error(field_offset(el, key), k))
}

/// `dimensions="A B"` (2000) or `<dimensions><dimension>A</dimension></dimensions>` (2010).
fn dimensions(el: &Element) -> Vec<String> {
    if let Some(d) = el.child("dimensions") {
        return d.children("dimension").flat_map(|c| values::name_list(&c.text)).collect();
    }
    el.value("dimensions").map(values::name_list).unwrap_or_default()
}

fn order(src: &Source, el: &Element) -> Result<Order, FomError> {
    match el.value("order") {
        None | Some("") | Some("NA") => Ok(Order::Receive),
        Some(v) => with_loc(src, el, "order", values::order(v)),
    }
}

fn sharing(src: &Source, el: &Element) -> Result<Sharing, FomError> {
    with_loc(src, el, "sharing", values::sharing(el.value("sharing").unwrap_or_default()))
}

fn transportation(el: &Element) -> String {
    match el.value("transportation") {
        None | Some("") | Some("NA") => "HLAreliable".into(),
        Some(v) => v.into(),
    }
}

pub(crate) fn attribute(src: &Source, el: &Element) -> Result<Attribute, FomError> {
    Ok(Attribute {
        name: required(src, el, "name")?.into(),
        datatype: optional(el, "dataType"),
        update_type: with_loc(
            src,
            el,
            "updateType",
            values::update_type(el.value("updateType").unwrap_or_default()),
        )?,
        update_condition: el.prose("updateCondition"),
        ownership: optional(el, "ownership"),
        sharing: sharing(src, el)?,
        transportation: transportation(el),
        order: order(src, el)?,
        dimensions: dimensions(el),
        semantics: el.prose("semantics"),
        location: src.location(el.offset),
    })
}

pub(crate) fn parameter(src: &Source, el: &Element) -> Result<Parameter, FomError> {
    Ok(Parameter {
        name: required(src, el, "name")?.into(),
        datatype: optional(el, "dataType"),
        semantics: el.prose("semantics"),
        location: src.location(el.offset),
    })
}

/// Class-level properties that arrive as leaf children of `<objectClass>`/`<interactionClass>`.
pub(crate) fn class_property(src: &Source, el: &Element) -> Result<Option<(ClassProp, String)>, FomError> {
    let prop = match el.name.as_str() {
        "name" => ClassProp::Name,
        "sharing" => ClassProp::Sharing(sharing_of(src, el)?),
        "semantics" => ClassProp::Semantics,
        "transportation" => ClassProp::Transportation,
        "order" => ClassProp::Order(with_loc(src, el, "order", values::order(el.text.trim()))?),
        "dimensions" => ClassProp::Dimensions(dimensions_of(el)),
        _ => return Ok(None),
    };
    Ok(Some((prop, el.text.trim().to_string())))
}

fn sharing_of(src: &Source, el: &Element) -> Result<Sharing, FomError> {
    values::sharing(el.text.trim()).map_err(|k| src.error(el.offset, k))
}

fn dimensions_of(el: &Element) -> Vec<String> {
    el.children("dimension").flat_map(|c| values::name_list(&c.text)).collect()
}

pub(crate) enum ClassProp {
    Name,
    Sharing(Sharing),
    Semantics,
    Transportation,
    Order(Order),
    Dimensions(Vec<String>),
}

/// Reads the properties a 1516-2000 class carries as XML attributes on its start tag.
pub(crate) fn apply_class_attrs_object(
    src: &Source,
    el: &Element,
    c: &mut ObjectClass,
) -> Result<(), FomError> {
    if let Some(n) = el.attrs.iter().find(|(k, _)| k == "name") {
        c.name = n.1.trim().into();
    }
    if el.has_attr("sharing") {
        c.sharing = sharing(src, el)?;
    }
    c.semantics =
        el.attrs.iter().find(|(k, _)| k == "semantics").map(|(_, v)| collapse_ws(v)).unwrap_or_default();
    Ok(())
}

pub(crate) fn apply_class_attrs_interaction(
    src: &Source,
    el: &Element,
    c: &mut InteractionClass,
) -> Result<(), FomError> {
    if let Some(n) = el.attrs.iter().find(|(k, _)| k == "name") {
        c.name = n.1.trim().into();
    }
    if el.has_attr("sharing") {
        c.sharing = sharing(src, el)?;
    }
    if el.has_attr("transportation") {
        c.transportation = transportation(el);
    }
    if el.has_attr("order") {
        c.order = order(src, el)?;
    }
    if el.has_attr("dimensions") {
        c.dimensions = dimensions(el);
    }
    c.semantics =
        el.attrs.iter().find(|(k, _)| k == "semantics").map(|(_, v)| collapse_ws(v)).unwrap_or_default();
    Ok(())
}

/// Any datatype element (`basicData`, `simpleData`, ...); `None` for elements that are not one.
pub(crate) fn datatype(src: &Source, el: &Element) -> Result<Option<DataType>, FomError> {
    let location = src.location(el.offset);
    let dt = match el.name.as_str() {
        "basicData" => {
            let name = required(src, el, "name")?.to_string();
            let size = required(src, el, "size")?;
            let size_bits = size.parse::<u32>().map_err(|_| {
                src.error(
                    field_offset(el, "size"),
                    FomErrorKind::BadNumber {
                        element: el.name.clone(),
                        field: "size".into(),
                        value: size.into(),
                        expected: "a positive number of bits",
                    },
                )
            })?;
            let interpretation = el.prose("interpretation");
            let encoding = el.prose("encoding");
            let endian = match el.value("endian") {
                Some(e) if !e.is_empty() => with_loc(src, el, "endian", values::endian(e))?,
                // Byte order is meaningless for single octets; only they may omit it.
                _ if size_bits <= 8 => Endian::Big,
                _ => {
                    return Err(src.error(
                        el.offset,
                        FomErrorKind::Missing { element: el.name.clone(), field: "endian".into() },
                    ));
                }
            };
            let kind = values::basic_kind(&name, &interpretation, &encoding);
            DataType::Basic(BasicData { name, size_bits, interpretation, endian, encoding, kind, location })
        }
        "simpleData" => DataType::Simple(SimpleData {
            name: required(src, el, "name")?.into(),
            representation: required(src, el, "representation")?.into(),
            units: optional(el, "units"),
            resolution: optional(el, "resolution"),
            accuracy: optional(el, "accuracy"),
            semantics: el.prose("semantics"),
            location,
        }),
        "enumeratedData" => {
            let name = required(src, el, "name")?.to_string();
            let representation = required(src, el, "representation")?.to_string();
            let mut enumerators: Vec<Enumerator> = Vec::new();
            let mut seen: Vec<(&str, usize)> = Vec::new();
            for e in el.children("enumerator") {
                let vals: Vec<&str> = e.values("value").chain(e.values("values")).collect();
                if vals.is_empty() {
                    return Err(src.error(
                        e.offset,
                        FomErrorKind::Missing { element: "enumerator".into(), field: "value".into() },
                    ));
                }
                let values = values::enum_values(&vals, "enumerator")
                    .map_err(|k| src.error(e.child("value").map_or(e.offset, |c| c.offset), k))?;
                let enumerator = required(src, e, "name")?;
                // The same enumerator written twice is a slip; the same name with other
                // values is what RPR drafts do (RPR-FOM 2D18's `Entity_Type_Kind`), and
                // generated code tells those apart, so only the first is refused.
                let twin =
                    seen.iter().zip(&enumerators).find(|((n, _), x)| *n == enumerator && x.values == values);
                if let Some(((_, first), _)) = twin {
                    return Err(src.error(
                        e.offset,
                        FomErrorKind::Duplicate {
                            what: "enumerator",
                            name: enumerator.into(),
                            first: src.location(*first),
                        },
                    ));
                }
                seen.push((enumerator, e.offset));
                enumerators.push(Enumerator { name: enumerator.into(), values });
            }
            if enumerators.is_empty() {
                return Err(src.error(
                    el.offset,
                    FomErrorKind::Missing { element: el.name.clone(), field: "enumerator".into() },
                ));
            }
            DataType::Enumerated(EnumeratedData {
                name,
                representation,
                enumerators,
                semantics: el.prose("semantics"),
                location,
            })
        }
        "arrayData" => {
            let name = required(src, el, "name")?.to_string();
            let element_type = required(src, el, "dataType")?.to_string();
            // ISAE writes one <cardinality> per dimension: join them.
            let cards: Vec<&str> = el.values("cardinality").collect();
            if cards.is_empty() {
                return Err(src.error(
                    el.offset,
                    FomErrorKind::Missing { element: el.name.clone(), field: "cardinality".into() },
                ));
            }
            let mut cardinality = Vec::new();
            for c in cards {
                if c.is_empty() {
                    return Err(src.error(
                        field_offset(el, "cardinality"),
                        FomErrorKind::Empty { element: el.name.clone(), field: "cardinality".into() },
                    ));
                }
                cardinality.extend(with_loc(src, el, "cardinality", values::cardinality(c))?);
            }
            let encoding = match el.value("encoding") {
                Some("HLAfixedArray") => ArrayEncoding::Fixed,
                Some("HLAvariableArray") => ArrayEncoding::Variable,
                Some(other) if !other.is_empty() => ArrayEncoding::Custom(other.into()),
                // No encoding given: the count decides, as the 2000 DTD default does.
                _ if cardinality
                    .iter()
                    .any(|c| *c != Cardinality::Dynamic && !matches!(c, Cardinality::Range(..))) =>
                {
                    ArrayEncoding::Fixed
                }
                _ => ArrayEncoding::Variable,
            };
            DataType::Array(ArrayData {
                name,
                element_type,
                cardinality,
                encoding,
                semantics: el.prose("semantics"),
                location,
            })
        }
        "fixedRecordData" => {
            let name = required(src, el, "name")?.to_string();
            let mut fields = Vec::new();
            for f in el.children("field") {
                fields.push(Field {
                    name: required(src, f, "name")?.into(),
                    datatype: required(src, f, "dataType")?.into(),
                    semantics: f.prose("semantics"),
                });
            }
            let encoding = match el.value("encoding") {
                None | Some("") | Some("HLAfixedRecord") => RecordEncoding::Fixed,
                Some(other) => RecordEncoding::Custom(other.into()),
            };
            DataType::FixedRecord(FixedRecordData {
                name,
                encoding,
                fields,
                semantics: el.prose("semantics"),
                location,
            })
        }
        "variantRecordData" => {
            let name = required(src, el, "name")?.to_string();
            let discriminant = required(src, el, "discriminant")?.to_string();
            let discriminant_type = required(src, el, "dataType")?.to_string();
            let mut alternatives = Vec::new();
            for a in el.children("alternative") {
                let sel = required(src, a, "enumerator")?;
                let selectors = with_loc(src, a, "enumerator", values::selectors(sel))?;
                let name = required(src, a, "name")?.to_string();
                // No dataType means no value only when the alternative says so by its name
                // (Restaurant's `HLAother` alternative is named NA); otherwise it is missing.
                let dt = if name == "NA" && a.value("dataType").is_none() {
                    "NA"
                } else {
                    required(src, a, "dataType")?
                };
                alternatives.push(Alternative {
                    selectors,
                    name,
                    datatype: (dt != "NA").then(|| dt.to_string()),
                    semantics: a.prose("semantics"),
                });
            }
            let encoding = match el.value("encoding") {
                None | Some("") | Some("HLAvariantRecord") => VariantEncoding::Variant,
                Some("HLAextendableVariantRecord") => VariantEncoding::Extendable,
                Some(other) => VariantEncoding::Custom(other.into()),
            };
            DataType::VariantRecord(VariantRecordData {
                name,
                discriminant,
                discriminant_type,
                alternatives,
                encoding,
                semantics: el.prose("semantics"),
                location,
            })
        }
        _ => return Ok(None),
    };
    Ok(Some(dt))
}

pub(crate) fn dimension(src: &Source, el: &Element) -> Result<Dimension, FomError> {
    let upper_bound = match el.value("upperBound") {
        None | Some("") | Some("NA") => None,
        Some(v) => Some(v.parse::<u64>().map_err(|_| {
            src.error(
                field_offset(el, "upperBound"),
                FomErrorKind::BadNumber {
                    element: el.name.clone(),
                    field: "upperBound".into(),
                    value: v.into(),
                    expected: "a non-negative integer",
                },
            )
        })?),
    };
    Ok(Dimension {
        name: required(src, el, "name")?.into(),
        datatype: optional(el, "dataType"),
        upper_bound,
        normalization: el.prose("normalization"),
        value: optional(el, "value"),
        location: src.location(el.offset),
    })
}

pub(crate) fn transportation_type(src: &Source, el: &Element) -> Result<Transportation, FomError> {
    let name = required(src, el, "name")?.to_string();
    let reliable = match el.value("reliable") {
        Some(v) if !v.is_empty() => matches!(v.to_ascii_lowercase().as_str(), "yes" | "true"),
        _ => {
            let n = name.to_ascii_lowercase();
            !(n.contains("besteffort") || n.contains("best_effort"))
        }
    };
    let semantics = match el.value("semantics") {
        Some(_) => el.prose("semantics"),
        None => el.prose("description"),
    };
    Ok(Transportation { name, reliable, semantics })
}

pub(crate) fn sync_point(src: &Source, el: &Element) -> Result<SynchronizationPoint, FomError> {
    Ok(SynchronizationPoint {
        label: required(src, el, "label")?.into(),
        datatype: optional(el, "dataType"),
        semantics: el.prose("semantics"),
    })
}

pub(crate) fn note(el: &Element) -> Note {
    let label = el.value("label").or_else(|| el.value("name")).unwrap_or_default().to_string();
    Note { label, semantics: el.prose("semantics") }
}

pub(crate) fn time(el: &Element) -> TimeRepresentation {
    let dt = |key: &str| el.child(key).and_then(|c| c.value("dataType")).unwrap_or_default().to_string();
    TimeRepresentation { timestamp_datatype: dt("timeStamp"), lookahead_datatype: dt("lookahead") }
}

/// `<modelIdentification>` (2010/2025); the sponsor is the first `<poc>` of type Sponsor.
pub(crate) fn identification(el: &Element) -> ModelIdentification {
    let sponsor = el
        .children("poc")
        .find(|p| p.value("pocType").is_some_and(|t| t.eq_ignore_ascii_case("sponsor")))
        .map(|p| p.prose("pocOrg").to_string())
        .filter(|s| !s.is_empty())
        .or_else(|| el.children("poc").find_map(|p| p.value("pocName").map(collapse_ws)))
        .unwrap_or_default();
    ModelIdentification {
        name: el.prose("name"),
        model_type: optional(el, "type"),
        version: optional(el, "version"),
        date: optional(el, "modificationDate"),
        sponsor,
        description: el.prose("description"),
    }
}

/// 1516-2000: identification lives in attributes of `<objectModel>`.
pub(crate) fn identification_2000(el: &Element) -> ModelIdentification {
    ModelIdentification {
        name: el.prose("name"),
        model_type: optional(el, "type"),
        version: optional(el, "version"),
        date: optional(el, "date"),
        sponsor: el.prose("sponsor"),
        description: el.prose("purpose"),
    }
}
