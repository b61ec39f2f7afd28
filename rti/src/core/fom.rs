//! The merged FOM flattened into handle-indexed tables the core can look up in O(1).

use cb3a_fom::{ObjectModel, Order};

use crate::error::RtiError;
use crate::types::{
    AttributeHandle, FomModule, InteractionClassHandle, ObjectClassHandle, ParameterHandle,
    TransportationType,
};

#[derive(Debug)]
pub(crate) struct ClassInfo {
    pub qualified_name: String,
    pub parent: Option<u32>,
    /// Every attribute available at this class (inherited first), ascending handles.
    pub attributes: Vec<AttributeHandle>,
}

#[derive(Debug)]
pub(crate) struct AttributeInfo {
    pub name: String,
    pub timestamp_order: bool,
    pub transport: TransportationType,
}

#[derive(Debug)]
pub(crate) struct InteractionInfo {
    pub qualified_name: String,
    pub parent: Option<u32>,
    pub parameters: Vec<ParameterHandle>,
    pub timestamp_order: bool,
    pub transport: TransportationType,
}

#[derive(Debug)]
pub(crate) struct ParameterInfo {
    pub name: String,
}

/// Handle tables of one federation.
#[derive(Debug)]
pub(crate) struct FomTables {
    pub classes: Vec<ClassInfo>,
    pub attributes: Vec<AttributeInfo>,
    pub interactions: Vec<InteractionInfo>,
    pub parameters: Vec<ParameterInfo>,
    /// `HLAprivilegeToDeleteObject` of the root class, when the FOM defines it (the MIM does).
    pub privilege: Option<AttributeHandle>,
    /// Whether some attribute or interaction class is declared `HLAbestEffort`-like.
    pub any_best_effort: bool,
}

/// The type a FOM transportation name stands for: a standard name, else the FOM's own
/// declaration of it (reliable or not); an unknown name is reliable.
fn transport_named(model: &ObjectModel, name: &str) -> TransportationType {
    TransportationType::from_fom_name(name).unwrap_or_else(|| {
        match model.transportations.iter().find(|t| t.name == name) {
            Some(t) if !t.reliable => TransportationType::BestEffort,
            _ => TransportationType::Reliable,
        }
    })
}

/// Parses and merges XML modules (with the standard MIM) via `cb3a_fom`.
pub(crate) fn load_modules(modules: &[FomModule]) -> Result<ObjectModel, RtiError> {
    let mut parsed = vec![cb3a_fom::standard_mim()];
    for m in modules {
        let model = cb3a_fom::parse_str(&m.content, &m.name)
            .map_err(|e| RtiError::ErrorReadingFDD { module: m.name.clone(), message: e.to_string() })?;
        parsed.push(model);
    }
    let module = modules.first().map(|m| m.name.clone()).unwrap_or_default();
    cb3a_fom::merge(&parsed).map_err(|e| RtiError::ErrorReadingFDD { module, message: e.to_string() })
}

/// `base` with `modules` (XML) merged in, as a join with additional modules does.
pub(crate) fn extend_model(base: &ObjectModel, modules: &[FomModule]) -> Result<ObjectModel, RtiError> {
    let mut parsed = vec![base.clone()];
    for m in modules {
        let model = cb3a_fom::parse_str(&m.content, &m.name)
            .map_err(|e| RtiError::ErrorReadingFDD { module: m.name.clone(), message: e.to_string() })?;
        parsed.push(model);
    }
    let module = modules.iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join(", ");
    cb3a_fom::merge(&parsed).map_err(|e| RtiError::InconsistentFDD { module, message: e.to_string() })
}

impl FomTables {
    pub fn build(model: &ObjectModel) -> FomTables {
        let empty = FomTables {
            classes: Vec::new(),
            attributes: Vec::new(),
            interactions: Vec::new(),
            parameters: Vec::new(),
            privilege: None,
            any_best_effort: false,
        };
        // Nothing to keep: cannot fail.
        FomTables::build_keeping(model, &empty).unwrap_or(empty)
    }

    /// Tables of `model` in which every class, attribute, interaction and parameter of
    /// `old` keeps its handle (a merge at join only appends): new attributes and
    /// parameters get the next free handles. Fails if a class moved.
    pub fn build_keeping(model: &ObjectModel, old: &FomTables) -> Result<FomTables, String> {
        let old_attr = |class: &str, name: &str| {
            let c = old.classes.iter().find(|c| c.qualified_name == class)?;
            c.attributes
                .iter()
                .copied()
                .find(|a| old.attributes.get(a.0 as usize).is_some_and(|i| i.name == name))
        };
        let old_param = |class: &str, name: &str| {
            let c = old.interactions.iter().find(|c| c.qualified_name == class)?;
            c.parameters
                .iter()
                .copied()
                .find(|p| old.parameters.get(p.0 as usize).is_some_and(|i| i.name == name))
        };
        let mut attributes: Vec<Option<AttributeInfo>> = Vec::new();
        let mut next_attr = old.attributes.len() as u32;
        let mut classes: Vec<ClassInfo> = Vec::with_capacity(model.object_classes.len());
        for (i, c) in model.object_classes.iter().enumerate() {
            if let Some(was) = old.classes.get(i).filter(|o| o.qualified_name != c.qualified_name) {
                return Err(format!(
                    "object class {} would take the handle of {}",
                    c.qualified_name, was.qualified_name
                ));
            }
            // Parents precede children in the model, so the parent's list is complete here.
            let parent = c.parent.filter(|&p| p < classes.len());
            let mut attrs =
                parent.and_then(|p| classes.get(p)).map(|p| p.attributes.clone()).unwrap_or_default();
            for a in &c.attributes {
                let info = AttributeInfo {
                    name: a.name.clone(),
                    timestamp_order: a.order == Order::TimeStamp,
                    transport: transport_named(model, &a.transportation),
                };
                let handle = old_attr(&c.qualified_name, &a.name).unwrap_or_else(|| {
                    next_attr += 1;
                    AttributeHandle(next_attr - 1)
                });
                let slot = handle.0 as usize;
                if attributes.len() <= slot {
                    attributes.resize_with(slot + 1, || None);
                }
                if let Some(s) = attributes.get_mut(slot) {
                    *s = Some(info);
                }
                attrs.push(handle);
            }
            attrs.sort_unstable();
            classes.push(ClassInfo {
                qualified_name: c.qualified_name.clone(),
                parent: parent.map(|p| p as u32),
                attributes: attrs,
            });
        }
        let mut parameters: Vec<Option<ParameterInfo>> = Vec::new();
        let mut next_param = old.parameters.len() as u32;
        let mut interactions: Vec<InteractionInfo> = Vec::with_capacity(model.interaction_classes.len());
        for (i, c) in model.interaction_classes.iter().enumerate() {
            if let Some(was) = old.interactions.get(i).filter(|o| o.qualified_name != c.qualified_name) {
                return Err(format!(
                    "interaction class {} would take the handle of {}",
                    c.qualified_name, was.qualified_name
                ));
            }
            let parent = c.parent.filter(|&p| p < interactions.len());
            let mut params =
                parent.and_then(|p| interactions.get(p)).map(|p| p.parameters.clone()).unwrap_or_default();
            for p in &c.parameters {
                let handle = old_param(&c.qualified_name, &p.name).unwrap_or_else(|| {
                    next_param += 1;
                    ParameterHandle(next_param - 1)
                });
                let slot = handle.0 as usize;
                if parameters.len() <= slot {
                    parameters.resize_with(slot + 1, || None);
                }
                if let Some(s) = parameters.get_mut(slot) {
                    *s = Some(ParameterInfo { name: p.name.clone() });
                }
                params.push(handle);
            }
            params.sort_unstable();
            interactions.push(InteractionInfo {
                qualified_name: c.qualified_name.clone(),
                parent: parent.map(|p| p as u32),
                parameters: params,
                timestamp_order: c.order == Order::TimeStamp,
                transport: transport_named(model, &c.transportation),
            });
        }
        // Every handle slot is filled: old ones by the same names, new ones densely.
        let attributes: Vec<AttributeInfo> = attributes
            .into_iter()
            .map(|a| {
                a.unwrap_or(AttributeInfo {
                    name: String::new(),
                    timestamp_order: false,
                    transport: TransportationType::Reliable,
                })
            })
            .collect();
        let parameters: Vec<ParameterInfo> =
            parameters.into_iter().map(|p| p.unwrap_or(ParameterInfo { name: String::new() })).collect();
        let privilege =
            classes.iter().filter(|c| c.parent.is_none()).flat_map(|c| c.attributes.iter().copied()).find(
                |a| attributes.get(a.0 as usize).is_some_and(|i| i.name == "HLAprivilegeToDeleteObject"),
            );
        let any_best_effort = attributes.iter().any(|a| a.transport == TransportationType::BestEffort)
            || interactions.iter().any(|i| i.transport == TransportationType::BestEffort);
        Ok(FomTables { classes, attributes, interactions, parameters, privilege, any_best_effort })
    }

    // The errors are built only when failing (as `Federation::fed`): these run per message.
    pub fn class(&self, class: ObjectClassHandle) -> Result<&ClassInfo, RtiError> {
        match self.classes.get(class.0 as usize) {
            Some(c) => Ok(c),
            None => Err(RtiError::ObjectClassNotDefined { class }),
        }
    }

    pub fn interaction(&self, class: InteractionClassHandle) -> Result<&InteractionInfo, RtiError> {
        match self.interactions.get(class.0 as usize) {
            Some(i) => Ok(i),
            None => Err(RtiError::InteractionClassNotDefined { class }),
        }
    }

    /// Checks every attribute is available at `class`.
    pub fn check_attributes(
        &self,
        class: ObjectClassHandle,
        attrs: &[AttributeHandle],
    ) -> Result<(), RtiError> {
        let info = self.class(class)?;
        for &a in attrs {
            if info.attributes.binary_search(&a).is_err() {
                return Err(RtiError::AttributeNotDefined { class, attribute: a });
            }
        }
        Ok(())
    }

    pub fn is_subclass_or_same(&self, class: u32, ancestor: u32) -> bool {
        let mut cur = Some(class);
        let mut steps = 0;
        while let Some(c) = cur {
            if c == ancestor {
                return true;
            }
            cur = self.classes.get(c as usize).and_then(|i| i.parent);
            steps += 1;
            if steps > self.classes.len() {
                return false;
            }
        }
        false
    }

    pub fn object_class_handle(&self, name: &str) -> Result<ObjectClassHandle, RtiError> {
        find(self.classes.iter().map(|c| c.qualified_name.as_str()), name, "HLAobjectRoot")
            .map(|i| ObjectClassHandle(i as u32))
            .ok_or_else(|| RtiError::NameNotFound { kind: "object class", name: name.to_string() })
    }

    pub fn interaction_class_handle(&self, name: &str) -> Result<InteractionClassHandle, RtiError> {
        find(self.interactions.iter().map(|c| c.qualified_name.as_str()), name, "HLAinteractionRoot")
            .map(|i| InteractionClassHandle(i as u32))
            .ok_or_else(|| RtiError::NameNotFound { kind: "interaction class", name: name.to_string() })
    }

    pub fn attribute_handle(
        &self,
        class: ObjectClassHandle,
        name: &str,
    ) -> Result<AttributeHandle, RtiError> {
        self.class(class)?
            .attributes
            .iter()
            .copied()
            .find(|a| self.attributes.get(a.0 as usize).is_some_and(|i| i.name == name))
            .ok_or_else(|| RtiError::NameNotFound { kind: "attribute", name: name.to_string() })
    }

    pub fn parameter_handle(
        &self,
        class: InteractionClassHandle,
        name: &str,
    ) -> Result<ParameterHandle, RtiError> {
        self.interaction(class)?
            .parameters
            .iter()
            .copied()
            .find(|p| self.parameters.get(p.0 as usize).is_some_and(|i| i.name == name))
            .ok_or_else(|| RtiError::NameNotFound { kind: "parameter", name: name.to_string() })
    }
}

/// Finds a qualified name, accepting it with or without the root prefix. A bare leaf
/// name is accepted too when it is unambiguous, as most RTIs do.
fn find<'a>(names: impl Iterator<Item = &'a str> + Clone, wanted: &str, root: &str) -> Option<usize> {
    let prefixed = format!("{root}.{wanted}");
    if let Some(i) = names.clone().position(|n| n == wanted || n == prefixed) {
        return Some(i);
    }
    let suffix = format!(".{wanted}");
    let mut hits = names.enumerate().filter(|(_, n)| n.ends_with(&suffix));
    match (hits.next(), hits.next()) {
        (Some((i, _)), None) => Some(i),
        _ => None,
    }
}
