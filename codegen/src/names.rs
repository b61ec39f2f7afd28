//! The symbol table: one Rust identifier for every FOM name that becomes an item, decided
//! up front and in declaration order so that output is deterministic and every clash is
//! reported once.

use std::collections::BTreeMap;

use cb3a_fom::{DataType, ObjectModel};

use crate::ident::{Scope, camel, screaming, snake, unraw};

/// Identifiers of one class (object or interaction).
#[derive(Debug, Default)]
pub struct ClassNames {
    pub ident: String,
    /// `<Class>Update` (object classes only).
    pub update: String,
    /// One per attribute/parameter, inherited first.
    pub fields: Vec<String>,
    /// The `pub const` holding each attribute/parameter's FOM name.
    pub consts: Vec<String>,
}

/// Every identifier the generator emits for a model.
#[derive(Debug, Default)]
pub struct Names {
    /// By datatype index.
    pub types: Vec<String>,
    /// Record fields, enumerators or alternatives of each datatype (empty for others).
    pub members: Vec<Vec<String>>,
    pub objects: Vec<ClassNames>,
    pub interactions: Vec<ClassNames>,
    /// Human-readable lines describing each clash that was resolved.
    pub warnings: Vec<String>,
}

/// Names generated code defines next to the FOM's in each scope.
pub const VARIANT_RESERVED: &[&str] = &["Unknown"];
const CONST_RESERVED: &[&str] = &["CLASS_NAME", "ATTRIBUTE_NAMES", "PARAMETER_NAMES", "FOM_NAME"];

impl Names {
    pub fn assign(model: &ObjectModel) -> Names {
        let mut n = Names::default();
        let mut types = Scope::default();
        for dt in &model.datatypes {
            let want = camel(dt.name());
            let got = types.claim(&want, "_", None);
            n.note("datatype", dt.name(), &want, &got);
            n.types.push(got);
        }
        for dt in &model.datatypes {
            let members = n.members_of(dt);
            n.members.push(members);
        }
        let objects = Names::classes(model.object_classes.iter().map(|c| c.qualified_name.as_str()));
        for (i, base) in objects.into_iter().enumerate() {
            let attrs: Vec<&str> = model.all_attributes(i).iter().map(|a| a.name.as_str()).collect();
            let names = n.class(&base, &attrs, model.object_classes.get(i).map_or("", |c| &c.qualified_name));
            n.objects.push(names);
        }
        let mut scope = Scope::default();
        for c in &mut n.objects {
            c.ident = scope.claim(&c.ident, "_", None);
        }
        for c in &mut n.objects {
            c.update = scope.claim(&format!("{}Update", c.ident), "_", None);
        }
        let inters = Names::classes(model.interaction_classes.iter().map(|c| c.qualified_name.as_str()));
        let mut scope = Scope::default();
        for (i, base) in inters.into_iter().enumerate() {
            let params: Vec<&str> = model.all_parameters(i).iter().map(|p| p.name.as_str()).collect();
            let qn = model.interaction_classes.get(i).map_or("", |c| &c.qualified_name);
            let mut names = n.class(&base, &params, qn);
            names.ident = scope.claim(&names.ident, "_", None);
            n.interactions.push(names);
        }
        n.class_warnings(model);
        n
    }

    fn note(&mut self, what: &str, fom: &str, wanted: &str, got: &str) {
        if wanted != got {
            self.warnings.push(format!("{what} `{fom}` is `{got}` (`{wanted}` was taken)"));
        }
    }

    fn members_of(&mut self, dt: &DataType) -> Vec<String> {
        match dt {
            DataType::FixedRecord(r) => {
                let mut scope = Scope::default();
                let mut out = Vec::new();
                for f in &r.fields {
                    let want = snake(&f.name);
                    let got = scope.claim(&want, "_", None);
                    self.note(&format!("field of `{}`", r.name), &f.name, &want, &got);
                    out.push(got);
                }
                out
            }
            DataType::Enumerated(e) => {
                let mut scope = Scope::with_reserved(VARIANT_RESERVED);
                let mut out = Vec::new();
                for x in &e.enumerators {
                    let want = camel(&x.name);
                    let value = x
                        .values
                        .first()
                        .map(|v| if *v < 0 { format!("N{}", v.unsigned_abs()) } else { v.to_string() });
                    let got = scope.claim(&want, "_", value.as_deref());
                    self.note(&format!("enumerator of `{}`", e.name), &x.name, &want, &got);
                    out.push(got);
                }
                out
            }
            DataType::VariantRecord(v) => {
                let mut scope = Scope::with_reserved(VARIANT_RESERVED);
                let mut out = Vec::new();
                for a in &v.alternatives {
                    let want = camel(&a.name);
                    let got = scope.claim(&want, "_", None);
                    self.note(&format!("alternative of `{}`", v.name), &a.name, &want, &got);
                    out.push(got);
                }
                out
            }
            _ => Vec::new(),
        }
    }

    fn class(&mut self, base: &str, members: &[&str], qualified: &str) -> ClassNames {
        let mut fields = Scope::default();
        let mut consts = Scope::with_reserved(CONST_RESERVED);
        let mut out = ClassNames { ident: base.to_string(), ..ClassNames::default() };
        for m in members {
            let want = snake(m);
            let got = fields.claim(&want, "_", None);
            self.note(&format!("member of `{qualified}`"), m, &want, &got);
            let want_const = screaming(unraw(&got));
            out.consts.push(consts.claim(&want_const, "_", None));
            out.fields.push(got);
        }
        out
    }

    /// Base identifiers for a class tree: the leaf name where it is unique, otherwise as
    /// many trailing path segments as it takes (`HLAfederate.HLAadjust` ->
    /// `HlaFederateHlaAdjust`), so that MIM's many `HLAadjust`s stay apart.
    fn classes<'a>(qualified: impl Iterator<Item = &'a str>) -> Vec<String> {
        let paths: Vec<Vec<&str>> = qualified.map(|q| q.split('.').collect()).collect();
        let mut depth = vec![1usize; paths.len()];
        let candidate = |p: &Vec<&str>, d: usize| -> String {
            let start = p.len().saturating_sub(d);
            p.get(start..).unwrap_or_default().iter().map(|s| camel(s)).collect::<String>()
        };
        for _ in 0..=paths.iter().map(Vec::len).max().unwrap_or(0) {
            let names: Vec<String> = paths.iter().zip(&depth).map(|(p, &d)| candidate(p, d)).collect();
            let mut count: BTreeMap<&str, usize> = BTreeMap::new();
            for name in &names {
                *count.entry(name.as_str()).or_default() += 1;
            }
            let mut progressed = false;
            for (i, name) in names.iter().enumerate() {
                let len = paths.get(i).map_or(0, Vec::len);
                if count.get(name.as_str()).is_some_and(|&c| c > 1) {
                    if let Some(d) = depth.get_mut(i).filter(|d| **d < len) {
                        *d += 1;
                        progressed = true;
                    }
                }
            }
            if !progressed {
                break;
            }
        }
        paths.iter().zip(&depth).map(|(p, &d)| safe_type(candidate(p, d))).collect()
    }

    /// Warnings for classes whose identifier is not their plain leaf name.
    fn class_warnings(&mut self, model: &ObjectModel) {
        let mut lines = Vec::new();
        for (c, names) in model.object_classes.iter().zip(&self.objects) {
            if camel(&c.name) != names.ident {
                lines.push(format!("object class `{}` is `objects::{}`", c.qualified_name, names.ident));
            }
        }
        for (c, names) in model.interaction_classes.iter().zip(&self.interactions) {
            if camel(&c.name) != names.ident {
                lines.push(format!(
                    "interaction class `{}` is `interactions::{}`",
                    c.qualified_name, names.ident
                ));
            }
        }
        self.warnings.extend(lines);
    }
}

/// Joined camel segments are already safe except for the one keyword `Self`.
fn safe_type(s: String) -> String {
    if s == "Self" { "Self_".to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicate_leaf_classes_take_as_many_parent_segments_as_needed() {
        let mim = [
            "HLAinteractionRoot",
            "HLAinteractionRoot.HLAmanager.HLAfederate.HLAadjust",
            "HLAinteractionRoot.HLAmanager.HLAfederate.HLAadjust.HLAsetSwitches",
            "HLAinteractionRoot.HLAmanager.HLAfederation.HLAadjust",
            "HLAinteractionRoot.HLAmanager.HLAfederation.HLAadjust.HLAsetSwitches",
            "HLAinteractionRoot.Move",
        ];
        assert_eq!(
            Names::classes(mim.into_iter()),
            [
                "HlaInteractionRoot",
                "HlaFederateHlaAdjust",
                "HlaFederateHlaAdjustHlaSetSwitches",
                "HlaFederationHlaAdjust",
                "HlaFederationHlaAdjustHlaSetSwitches",
                "Move",
            ]
        );
    }

    #[test]
    fn identical_paths_still_get_distinct_identifiers() {
        let mut model = ObjectModel::empty(cb3a_fom::Dialect::Ieee1516_2010);
        for q in ["A", "A"] {
            model.object_classes.push(cb3a_fom::ObjectClass {
                name: q.into(),
                qualified_name: q.into(),
                parent: None,
                sharing: cb3a_fom::Sharing::Neither,
                semantics: String::new(),
                attributes: Vec::new(),
                location: cb3a_fom::Location::default(),
            });
        }
        let names = Names::assign(&model);
        let idents: Vec<&str> = names.objects.iter().map(|c| c.ident.as_str()).collect();
        assert_eq!(idents, ["A", "A_2"]);
        let updates: Vec<&str> = names.objects.iter().map(|c| c.update.as_str()).collect();
        assert_eq!(updates, ["AUpdate", "A_2Update"]);
    }
}
