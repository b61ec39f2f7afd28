//! Reference checks on a merged model: every datatype a member, field, element or
//! representation names must exist and be of the right kind.

use crate::*;

fn resolve<'m>(
    m: &'m ObjectModel,
    name: &str,
    used_by: impl FnOnce() -> String,
    at: &Location,
) -> Result<Option<&'m DataType>, FomError> {
    // "NA" and "" mean "no datatype" (HLA 1.3 files, value-less members).
    if name.is_empty() || name == "NA" {
        return Ok(None);
    }
    match m.datatype(name) {
        Some(dt) => Ok(Some(dt)),
        None => Err(FomError::new(
            at.clone(),
            FomErrorKind::UnresolvedDatatype { name: name.into(), used_by: used_by() },
        )),
    }
}

fn kind_name(dt: &DataType) -> &'static str {
    match dt {
        DataType::Basic(_) => "basic representation",
        DataType::Simple(_) => "simple datatype",
        DataType::Enumerated(_) => "enumerated datatype",
        DataType::Array(_) => "array datatype",
        DataType::FixedRecord(_) => "fixed record datatype",
        DataType::VariantRecord(_) => "variant record datatype",
    }
}

fn require_basic(m: &ObjectModel, name: &str, used_by: String, at: &Location) -> Result<(), FomError> {
    let used = used_by.clone();
    match resolve(m, name, move || used, at)? {
        None | Some(DataType::Basic(_)) => Ok(()),
        Some(other) => Err(FomError::new(
            at.clone(),
            FomErrorKind::WrongDatatypeKind {
                name: name.into(),
                used_by,
                found: kind_name(other),
                expected: "basic representation",
            },
        )),
    }
}

/// Transportation and dimension names must be declared by some module (the MIM declares
/// HLAreliable and HLAbestEffort). HLA 1.3 files have neither table, so they are exempt.
fn delivery(
    m: &ObjectModel,
    transportation: &str,
    dimensions: &[String],
    at: &Location,
) -> Result<(), FomError> {
    if at.file.ends_with(".fed") {
        return Ok(());
    }
    if !m.transportations.iter().any(|t| t.name == transportation) {
        return Err(FomError::new(
            at.clone(),
            FomErrorKind::Undefined { what: "transportation", name: transportation.into() },
        ));
    }
    if let Some(d) = dimensions.iter().find(|d| !m.dimensions.iter().any(|x| &x.name == *d)) {
        return Err(FomError::new(
            at.clone(),
            FomErrorKind::Undefined { what: "dimension", name: d.clone() },
        ));
    }
    Ok(())
}

pub(super) fn references(m: &ObjectModel) -> Result<(), FomError> {
    for c in &m.object_classes {
        for a in &c.attributes {
            resolve(m, &a.datatype, || format!("attribute {}.{}", c.qualified_name, a.name), &a.location)?;
            delivery(m, &a.transportation, &a.dimensions, &a.location)?;
        }
    }
    for c in &m.interaction_classes {
        delivery(m, &c.transportation, &c.dimensions, &c.location)?;
        for p in &c.parameters {
            resolve(m, &p.datatype, || format!("parameter {}.{}", c.qualified_name, p.name), &p.location)?;
        }
    }
    for dt in &m.datatypes {
        match dt {
            DataType::Basic(_) => {}
            DataType::Simple(s) => require_basic(
                m,
                &s.representation,
                format!("representation of simple datatype {}", s.name),
                &s.location,
            )?,
            DataType::Enumerated(e) => require_basic(
                m,
                &e.representation,
                format!("representation of enumerated datatype {}", e.name),
                &e.location,
            )?,
            DataType::Array(a) => {
                resolve(
                    m,
                    &a.element_type,
                    || format!("element type of array datatype {}", a.name),
                    &a.location,
                )?;
            }
            DataType::FixedRecord(r) => {
                for f in &r.fields {
                    resolve(
                        m,
                        &f.datatype,
                        || format!("field {} of fixed record {}", f.name, r.name),
                        &r.location,
                    )?;
                }
            }
            DataType::VariantRecord(v) => variant(m, v)?,
        }
    }
    for d in &m.dimensions {
        resolve(m, &d.datatype, || format!("dimension {}", d.name), &d.location)?;
    }
    Ok(())
}

fn variant(m: &ObjectModel, v: &VariantRecordData) -> Result<(), FomError> {
    let disc = resolve(
        m,
        &v.discriminant_type,
        || format!("discriminant of variant record {}", v.name),
        &v.location,
    )?;
    let enumeration = match disc {
        Some(DataType::Enumerated(e)) => Some(e),
        Some(other) => {
            return Err(FomError::new(
                v.location.clone(),
                FomErrorKind::WrongDatatypeKind {
                    name: v.discriminant_type.clone(),
                    used_by: format!("discriminant of variant record {}", v.name),
                    found: kind_name(other),
                    expected: "enumerated datatype",
                },
            ));
        }
        None => None,
    };
    for alt in &v.alternatives {
        if let Some(dt) = &alt.datatype {
            resolve(m, dt, || format!("alternative {} of variant record {}", alt.name, v.name), &v.location)?;
        }
        let Some(e) = enumeration else { continue };
        for sel in &alt.selectors {
            let names: Vec<&str> = match sel {
                EnumeratorSelector::Name(n) => vec![n],
                EnumeratorSelector::Range(a, b) => vec![a, b],
                EnumeratorSelector::Other => vec![],
            };
            for n in names {
                if !e.enumerators.iter().any(|x| x.name == n) {
                    return Err(FomError::new(
                        v.location.clone(),
                        FomErrorKind::UnresolvedEnumerator {
                            name: n.into(),
                            enumeration: e.name.clone(),
                            used_by: format!("alternative {} of variant record {}", alt.name, v.name),
                        },
                    ));
                }
            }
        }
    }
    Ok(())
}
