//! Folding FOM modules (and the standard MIM) into one federation object model.
//!
//! Classes unify by qualified name: a module may re-declare ancestors as scaffolding and may
//! add attributes or parameters to a class another module defined (NETN v4 extends RPR's
//! `BaseEntity` this way). Anything defined twice must mean the same on the wire; semantics
//! text and locations do not count. After merging, every datatype reference is resolved.

mod definitions;
mod validate;

use crate::*;
use std::collections::HashMap;
use std::path::Path;

/// Merges modules in order; the first definition of anything keeps its location.
pub fn merge(modules: &[ObjectModel]) -> Result<ObjectModel, FomError> {
    let mut out = ObjectModel::empty(modules.first().map_or(Dialect::Ieee1516_2010, |m| m.dialect));
    let mut objects: HashMap<String, usize> = HashMap::new();
    let mut interactions: HashMap<String, usize> = HashMap::new();
    let mut types: HashMap<String, usize> = HashMap::new();
    let is_mim = |m: &ObjectModel| m.sources.first().is_some_and(|s| &**s == crate::mim::MIM_FILE);
    // The federation is named by its first own module, and described by its last one's dialect.
    out.identification = modules
        .iter()
        .find(|m| !is_mim(m) && !m.identification.name.is_empty())
        .or(modules.first())
        .map(|m| m.identification.clone())
        .unwrap_or_default();
    if let Some(m) = modules.iter().rev().find(|m| !is_mim(m)) {
        out.dialect = m.dialect;
    }
    for m in modules {
        out.sources.extend(m.sources.iter().cloned());
        out.warnings.extend(m.warnings.iter().cloned());
        // A 1516-2000 FOM embeds the 2000 edition of the MIM, which differs from the built-in
        // 2010 MIM in details (dimensions, some types): there the built-in one stands.
        let mim_wins = m.dialect == Dialect::Ieee1516_2000;
        merge_objects(&mut out, &mut objects, m, mim_wins)?;
        merge_interactions(&mut out, &mut interactions, m, mim_wins)?;
        for dt in &m.datatypes {
            match types.get(dt.name()).and_then(|&i| out.datatypes.get(i)) {
                Some(first)
                    if same_datatype(first, dt) || (mim_wins && is_mim_location(first.location())) => {}
                Some(first) => return Err(conflict("datatype", dt.name(), first.location(), dt.location())),
                None => {
                    types.insert(dt.name().to_string(), out.datatypes.len());
                    out.datatypes.push(dt.clone());
                }
            }
        }
        for d in &m.dimensions {
            match out.dimensions.iter().find(|e| e.name == d.name) {
                Some(e) if e.datatype == d.datatype && e.upper_bound == d.upper_bound => {}
                Some(e) if mim_wins && is_mim_location(&e.location) => {}
                Some(e) => return Err(conflict("dimension", &d.name, &e.location, &d.location)),
                None => out.dimensions.push(d.clone()),
            }
        }
        for t in &m.transportations {
            if !out.transportations.iter().any(|e| e.name == t.name) {
                out.transportations.push(t.clone());
            }
        }
        if out.time.is_none() {
            out.time = m.time.clone();
        }
        for s in &m.synchronization_points {
            if !out.synchronization_points.iter().any(|e| e.label == s.label) {
                out.synchronization_points.push(s.clone());
            }
        }
        for n in &m.notes {
            if !out.notes.iter().any(|e| e.label == n.label) {
                out.notes.push(n.clone());
            }
        }
    }
    out.reindex();
    validate::references(&out)?;
    definitions::definitions(&out)?;
    Ok(out)
}

/// The standard MIM, then each file in order, merged and validated.
pub fn load_modules<P: AsRef<Path>>(paths: &[P]) -> Result<ObjectModel, FomError> {
    let mut mods = vec![crate::standard_mim()];
    for p in paths {
        mods.push(crate::parse_file(p)?);
    }
    merge(&mods)
}

fn conflict(what: &'static str, name: &str, first: &Location, second: &Location) -> FomError {
    FomError::new(
        second.clone(),
        FomErrorKind::ConflictingDefinition { what, name: name.into(), first: first.clone() },
    )
}

fn is_mim_location(at: &Location) -> bool {
    &*at.file == crate::mim::MIM_FILE
}

fn merge_objects(
    out: &mut ObjectModel,
    index: &mut HashMap<String, usize>,
    m: &ObjectModel,
    mim_wins: bool,
) -> Result<(), FomError> {
    for c in &m.object_classes {
        let target = match index.get(&c.qualified_name) {
            Some(&i) => i,
            None => {
                let parent = c
                    .parent
                    .and_then(|p| m.object_classes.get(p))
                    .and_then(|p| index.get(&p.qualified_name).copied());
                let mut new = c.clone();
                new.parent = parent;
                new.attributes.clear();
                out.object_classes.push(new);
                index.insert(c.qualified_name.clone(), out.object_classes.len() - 1);
                out.object_classes.len() - 1
            }
        };
        let Some(class) = out.object_classes.get_mut(target) else { continue };
        if class.semantics.is_empty() {
            class.semantics.clone_from(&c.semantics);
        }
        for a in &c.attributes {
            match class.attributes.iter().find(|b| b.name == a.name) {
                Some(b) if same_attribute(b, a) || (mim_wins && is_mim_location(&b.location)) => {}
                Some(b) => {
                    return Err(conflict(
                        "attribute",
                        &format!("{}.{}", c.qualified_name, a.name),
                        &b.location,
                        &a.location,
                    ));
                }
                None => class.attributes.push(a.clone()),
            }
        }
    }
    Ok(())
}

fn merge_interactions(
    out: &mut ObjectModel,
    index: &mut HashMap<String, usize>,
    m: &ObjectModel,
    mim_wins: bool,
) -> Result<(), FomError> {
    for c in &m.interaction_classes {
        let target = match index.get(&c.qualified_name) {
            Some(&i) => i,
            None => {
                let parent = c
                    .parent
                    .and_then(|p| m.interaction_classes.get(p))
                    .and_then(|p| index.get(&p.qualified_name).copied());
                let mut new = c.clone();
                new.parent = parent;
                new.parameters.clear();
                out.interaction_classes.push(new);
                index.insert(c.qualified_name.clone(), out.interaction_classes.len() - 1);
                out.interaction_classes.len() - 1
            }
        };
        let Some(class) = out.interaction_classes.get_mut(target) else { continue };
        if class.semantics.is_empty() {
            class.semantics.clone_from(&c.semantics);
        }
        for p in &c.parameters {
            match class.parameters.iter().find(|q| q.name == p.name) {
                Some(q) if q.datatype == p.datatype || (mim_wins && is_mim_location(&q.location)) => {}
                Some(q) => {
                    return Err(conflict(
                        "parameter",
                        &format!("{}.{}", c.qualified_name, p.name),
                        &q.location,
                        &p.location,
                    ));
                }
                None => class.parameters.push(p.clone()),
            }
        }
    }
    Ok(())
}

/// Same wire meaning: datatype and delivery; semantics text and location are ignored.
/// A re-declaration without a datatype (1516-2000 scaffolding such as
/// `<attribute name="HLAprivilegeToDeleteObject"/>`) names the attribute, it does not redefine it.
pub(crate) fn same_attribute(a: &Attribute, b: &Attribute) -> bool {
    let bare = |x: &Attribute| x.datatype.is_empty() || x.datatype == "NA";
    if bare(a) || bare(b) {
        return true;
    }
    a.datatype == b.datatype
        && a.update_type == b.update_type
        && a.transportation == b.transportation
        && a.order == b.order
        && a.dimensions == b.dimensions
}

/// Same wire meaning: ignores semantics, prose (interpretation, encoding text, units) and
/// locations, which real copies of one module differ in.
pub(crate) fn same_datatype(a: &DataType, b: &DataType) -> bool {
    match (a, b) {
        (DataType::Basic(x), DataType::Basic(y)) => {
            x.size_bits == y.size_bits && x.endian == y.endian && x.kind == y.kind
        }
        (DataType::Simple(x), DataType::Simple(y)) => x.representation == y.representation,
        (DataType::Enumerated(x), DataType::Enumerated(y)) => {
            x.representation == y.representation && x.enumerators == y.enumerators
        }
        (DataType::Array(x), DataType::Array(y)) => {
            x.element_type == y.element_type && x.cardinality == y.cardinality && x.encoding == y.encoding
        }
        (DataType::FixedRecord(x), DataType::FixedRecord(y)) => {
            x.encoding == y.encoding
                && x.fields.len() == y.fields.len()
                && x.fields.iter().zip(&y.fields).all(|(f, g)| f.name == g.name && f.datatype == g.datatype)
        }
        (DataType::VariantRecord(x), DataType::VariantRecord(y)) => {
            x.discriminant == y.discriminant
                && x.discriminant_type == y.discriminant_type
                && x.encoding == y.encoding
                && x.alternatives.len() == y.alternatives.len()
                && x.alternatives
                    .iter()
                    .zip(&y.alternatives)
                    .all(|(p, q)| p.selectors == q.selectors && p.name == q.name && p.datatype == q.datatype)
        }
        _ => false,
    }
}
