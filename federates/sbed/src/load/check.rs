//! Checks that need the whole document: attribute names, and target ids resolved to states.

use super::build::Builder;
use super::xml::Element;
use crate::error::{LoadError, Problem};

/// The attributes each SCXML element may carry. Attributes in another namespace (`conf:x`) are
/// left alone; anything else unknown is a typo that would otherwise silently change behaviour.
fn allowed_attributes(element: &str) -> Option<&'static [&'static str]> {
    Some(match element {
        "scxml" => &["initial", "name", "datamodel", "binding", "version"],
        "state" => &["id", "initial"],
        "parallel" | "final" => &["id"],
        "history" => &["id", "type"],
        "initial" | "onentry" | "onexit" | "datamodel" | "else" => &[],
        "transition" => &["event", "cond", "target", "type"],
        "data" => &["id", "expr", "src"],
        "raise" => &["event"],
        "send" => &[
            "event",
            "eventexpr",
            "target",
            "targetexpr",
            "type",
            "typeexpr",
            "id",
            "idlocation",
            "delay",
            "delayexpr",
            "namelist",
        ],
        "param" => &["name", "expr", "location"],
        "content" => &["expr"],
        "cancel" => &["sendid", "sendidexpr"],
        "log" => &["label", "expr"],
        "if" | "elseif" => &["cond"],
        "assign" => &["location", "expr"],
        "foreach" => &["array", "item", "index"],
        "invoke" => &["type", "typeexpr", "src", "srcexpr", "id", "idlocation", "namelist", "autoforward"],
        "finalize" | "donedata" => &[],
        _ => return None,
    })
}

impl Builder<'_> {
    pub(super) fn check_attributes(&self, el: &Element) -> Result<(), LoadError> {
        if let Some(allowed) = allowed_attributes(&el.name) {
            for (key, _) in &el.attrs {
                if !key.contains(':') && !allowed.contains(&key.as_ref()) {
                    return Err(self.err(
                        el.pos,
                        Problem::UnknownAttr {
                            element: el.name.to_string(),
                            attr: key.to_string(),
                            allowed: if allowed.is_empty() { "none".into() } else { allowed.join(", ") },
                        },
                    ));
                }
            }
        }
        el.children.iter().try_for_each(|c| self.check_attributes(c))
    }

    /// Turns every pending target list into state indices and checks default transitions.
    pub(super) fn resolve(&mut self) -> Result<(), LoadError> {
        let pending = std::mem::take(&mut self.pending);
        for (tx, ids, pos, attr) in pending {
            let mut targets = Vec::new();
            for id in &ids {
                let Some(&s) = self.ids.get(id.as_str()) else {
                    return Err(self.err(pos, Problem::UnknownState { attr: attr.into(), id: id.clone() }));
                };
                targets.push(s);
            }
            let Some(t) = self.transitions.get_mut(tx) else { continue };
            t.targets = targets.clone();
            let (is_default, source) = (t.is_default, t.source);
            if is_default && let Some(&bad) = targets.iter().find(|&&s| !self.descends(s, source)) {
                return Err(self.err(
                    pos,
                    Problem::Inconsistent(format!(
                        "default target `{}` is not a descendant of `{}`",
                        self.node(bad).id,
                        self.node(source).id
                    )),
                ));
            }
        }
        for (id, pos) in std::mem::take(&mut self.in_refs) {
            if !self.ids.contains_key(id.as_str()) {
                return Err(self.err(pos, Problem::UnknownState { attr: "In()".into(), id }));
            }
        }
        Ok(())
    }

    fn descends(&self, s: usize, ancestor: usize) -> bool {
        let mut cur = self.states.get(s).and_then(|n| n.parent);
        while let Some(p) = cur {
            if p == ancestor {
                return true;
            }
            cur = self.states.get(p).and_then(|n| n.parent);
        }
        false
    }
}
