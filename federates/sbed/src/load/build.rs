//! Element tree → validated [`Chart`]: states, transitions, datamodel, and the consistency
//! checks that must fail at load rather than in flight.

use std::collections::{HashMap, HashSet};

use super::xml::Element;
use crate::Value;
use crate::datamodel::SYSTEM_VARS;
use crate::error::{LoadError, Problem};
use crate::expr::{Expr, Location, in_literals, parse_expr, parse_location, syms_mut, vars_mut};
use crate::model::{Chart, Guard, Pos, StateKind, StateNode, Sym, Transition};

pub(super) struct Builder<'a> {
    pub(super) origin: &'a str,
    pub(super) states: Vec<StateNode>,
    pub(super) transitions: Vec<Transition>,
    pub(super) ids: HashMap<Sym, usize>,
    /// Target ids of each transition, resolved once every state is known.
    pub(super) pending: Vec<(usize, Vec<String>, Pos, &'static str)>,
    /// Literal `In('id')` arguments, checked once every state is known.
    pub(super) in_refs: Vec<(String, Pos)>,
    /// The slot of every variable name seen so far.
    pub(super) slots: HashMap<Sym, u32>,
    /// Every other name and label seen so far, each stored once (see [`Sym`]).
    pub(super) syms: HashSet<Sym>,
    /// How many `<invoke>`s deep this chart sits below the first one loaded.
    pub(super) depth: usize,
}

/// Builds the chart of `root`, taking its children as it goes: each state's subtree is freed once
/// built, so a big chart's element tree and model are not both whole in memory at once.
pub(super) fn build(root: &mut Element, origin: &str, depth: usize) -> Result<Chart, LoadError> {
    let counts = arena_sizes(root);
    let mut b = Builder {
        origin,
        // Sized up front: growing by doubling, then shrinking, would hold both buffers at once.
        states: Vec::with_capacity(counts.0),
        transitions: Vec::with_capacity(counts.1),
        ids: HashMap::new(),
        pending: Vec::new(),
        in_refs: Vec::new(),
        slots: SYSTEM_VARS.iter().zip(0..).map(|(n, i)| (Sym::from(*n), i)).collect(),
        syms: HashSet::new(),
        depth,
    };
    if root.name != "scxml" {
        return Err(b.err(root.pos, Problem::NotScxml(root.name.to_string())));
    }
    match root.attr("datamodel") {
        None | Some("ecmascript" | "sbed" | "null") => {}
        Some(other) => {
            return Err(b.err(
                root.pos,
                Problem::Unsupported {
                    element: "scxml".into(),
                    why: format!("datamodel `{other}`; use `ecmascript` (the sbed subset) or omit it"),
                },
            ));
        }
    }
    let late_binding = match root.attr("binding") {
        None | Some("early") => false,
        Some("late") => true,
        Some(other) => {
            return Err(b.err(root.pos, bad_attr("scxml", "binding", other, "use `early` or `late`")));
        }
    };
    b.check_attributes(root)?;
    let name = root.attr("name").map(str::to_owned);
    b.state(root, None)?;
    b.resolve()?;
    // The arenas grew by doubling; a big chart keeps them for its whole life.
    for s in &mut b.states {
        s.children.shrink_to_fit();
        s.transitions.shrink_to_fit();
        s.onentry.shrink_to_fit();
        s.onexit.shrink_to_fit();
        s.data.shrink_to_fit();
    }
    // Sized for one synthesised initial transition per state; most states have none.
    b.transitions.shrink_to_fit();
    Ok(Chart {
        origin: origin.to_owned(),
        name,
        states: b.states,
        transitions: b.transitions,
        late_binding,
        ids: b.ids,
        slots: std::sync::Arc::new(b.slots),
    })
}

/// Upper bounds on the states and transitions a document makes: every state element (and the
/// root), and every `<transition>` plus one synthesised initial transition per state. Nested
/// charts of `<invoke>` are counted too (a small overestimate).
fn arena_sizes(root: &Element) -> (usize, usize) {
    let mut stack = vec![root];
    let (mut states, mut transitions) = (0, 0);
    while let Some(el) = stack.pop() {
        match el.name.as_ref() {
            "scxml" | "state" | "parallel" | "final" | "history" => {
                states += 1;
                transitions += 1;
            }
            "transition" => transitions += 1,
            _ => {}
        }
        stack.extend(el.children.iter());
    }
    (states, transitions)
}

pub(super) fn bad_attr(element: &str, attr: &str, value: &str, why: &str) -> Problem {
    Problem::BadAttr { element: element.into(), attr: attr.into(), value: value.into(), why: why.into() }
}

impl Builder<'_> {
    pub(super) fn err(&self, pos: Pos, problem: Problem) -> LoadError {
        LoadError::Invalid {
            file: self.origin.to_owned(),
            line: pos.line as usize,
            col: pos.col as usize,
            problem: Box::new(problem),
        }
    }

    pub(super) fn required<'e>(&self, el: &'e Element, attr: &str) -> Result<&'e str, LoadError> {
        el.attr(attr).ok_or_else(|| {
            self.err(el.pos, Problem::MissingAttr { element: el.name.to_string(), attr: attr.into() })
        })
    }

    pub(super) fn expr(&mut self, el: &Element, attr: &str, text: &str) -> Result<Expr, LoadError> {
        let expr = parse_expr(text).map_err(|e| {
            self.err(
                el.pos,
                Problem::BadExpr {
                    attr: attr.into(),
                    text: text.into(),
                    offset: e.offset,
                    message: e.message,
                },
            )
        })?;
        let mut expr = expr;
        vars_mut(&mut expr, &mut |v| (v.name, v.slot) = self.slot(&v.name));
        syms_mut(&mut expr, &mut |s| *s = self.sym(s));
        let mut found = Vec::new();
        in_literals(&expr, &mut |id| found.push(id.to_owned()));
        self.in_refs.extend(found.into_iter().map(|id| (id, el.pos)));
        Ok(expr)
    }

    /// The slot of a variable name, given out on first sight, with the name's one copy.
    pub(super) fn slot(&mut self, name: &str) -> (Sym, u32) {
        if let Some((n, &s)) = self.slots.get_key_value(name) {
            return (n.clone(), s);
        }
        let name = Sym::from(name);
        let s = u32::try_from(self.slots.len()).unwrap_or(crate::datamodel::UNRESOLVED);
        if s != crate::datamodel::UNRESOLVED {
            self.slots.insert(name.clone(), s);
        }
        (name, s)
    }

    /// The chart's one copy of `text`.
    pub(super) fn sym(&mut self, text: &str) -> Sym {
        if let Some(s) = self.syms.get(text) {
            return s.clone();
        }
        let s = Sym::from(text);
        self.syms.insert(s.clone());
        s
    }

    pub(super) fn location(&mut self, el: &Element, attr: &str, text: &str) -> Result<Location, LoadError> {
        let mut loc = parse_location(text).map_err(|e| {
            self.err(
                el.pos,
                Problem::BadExpr {
                    attr: attr.into(),
                    text: text.into(),
                    offset: e.offset,
                    message: e.message,
                },
            )
        })?;
        (loc.var.name, loc.var.slot) = self.slot(&loc.var.name);
        for f in loc.fields.iter_mut() {
            *f = self.sym(f);
        }
        Ok(loc)
    }

    /// Inline content (`<data>` body, `<assign>` body, `<content>`): JSON if it parses as JSON,
    /// otherwise an expression.
    pub(super) fn content_expr(&mut self, el: &Element, text: &str) -> Result<Expr, LoadError> {
        match serde_json::from_str::<serde_json::Value>(text) {
            Ok(json) => Ok(Expr::Literal(Value::from_json(&json))),
            Err(_) => self.expr(el, "content", text),
        }
    }

    fn register_id(&mut self, id: &Sym, index: usize, pos: Pos) -> Result<(), LoadError> {
        if let Some(&first) = self.ids.get(id) {
            let first_line = self.states.get(first).map_or(0, |s| s.pos.line as usize);
            return Err(self.err(pos, Problem::DuplicateId { id: id.to_string(), first_line }));
        }
        self.ids.insert(id.clone(), index);
        Ok(())
    }

    /// Builds the state for `el` (and, recursively, its children); returns its index.
    fn state(&mut self, el: &mut Element, parent: Option<usize>) -> Result<usize, LoadError> {
        let index = self.states.len();
        let kind = match el.name.as_ref() {
            "scxml" => StateKind::Root,
            "state" => StateKind::Atomic,
            "parallel" => StateKind::Parallel,
            "final" => StateKind::Final,
            "history" => match el.attr("type") {
                None | Some("shallow") => StateKind::History { deep: false },
                Some("deep") => StateKind::History { deep: true },
                Some(other) => {
                    return Err(
                        self.err(el.pos, bad_attr("history", "type", other, "use `shallow` or `deep`"))
                    );
                }
            },
            other => {
                return Err(self
                    .err(el.pos, Problem::UnexpectedChild { child: other.into(), parent: "scxml".into() }));
            }
        };
        let id = match (kind, el.attr("id")) {
            (StateKind::Root, _) => el.attr("name").unwrap_or("scxml").to_owned(),
            (_, Some(id)) if !id.trim().is_empty() => id.to_owned(),
            (StateKind::History { .. }, _) => {
                return Err(
                    self.err(el.pos, Problem::MissingAttr { element: "history".into(), attr: "id".into() })
                );
            }
            _ => format!("_{}_{}", el.name, index),
        };
        let id = Sym::from(id);
        if kind != StateKind::Root {
            self.register_id(&id, index, el.pos)?;
        }
        self.states.push(StateNode {
            id,
            kind,
            parent,
            children: Vec::new(),
            initial: None,
            transitions: Vec::new(),
            onentry: Vec::new(),
            onexit: Vec::new(),
            data: Vec::new(),
            donedata: None,
            invokes: Vec::new(),
            pos: el.pos,
        });
        let mut initial_element: Option<Element> = None;
        let mut history_default: Option<Element> = None;
        for mut child in std::mem::take(&mut el.children) {
            // Taken out so `child` can be moved below while its name is matched on; a borrowed
            // name clones without allocating.
            let taken = std::mem::take(&mut child.name);
            let name: &str = &taken;
            let allowed = match kind {
                StateKind::History { .. } => name == "transition",
                StateKind::Final => matches!(name, "onentry" | "onexit" | "donedata"),
                StateKind::Root => matches!(name, "state" | "parallel" | "final" | "datamodel"),
                StateKind::Parallel => {
                    matches!(
                        name,
                        "state"
                            | "parallel"
                            | "history"
                            | "transition"
                            | "onentry"
                            | "onexit"
                            | "datamodel"
                            | "invoke"
                    )
                }
                _ => true,
            };
            let unsupported = name == "script";
            if unsupported {
                return Err(self.err(
                    child.pos,
                    Problem::Unsupported {
                        element: name.into(),
                        why: "not implemented by the sbed interpreter".into(),
                    },
                ));
            }
            if !allowed {
                return Err(self.err(
                    child.pos,
                    Problem::UnexpectedChild { child: name.into(), parent: el.name.to_string() },
                ));
            }
            match name {
                "state" | "parallel" | "final" | "history" => {
                    child.name = taken.clone();
                    let c = self.state(&mut child, Some(index))?;
                    self.node_mut(index).children.push(c);
                }
                "initial" => {
                    if initial_element.is_some() || el.attr("initial").is_some() {
                        return Err(self.err(
                            child.pos,
                            Problem::Inconsistent(
                                "a state may have one `initial` attribute or one <initial> child, not both"
                                    .into(),
                            ),
                        ));
                    }
                    initial_element = Some(child);
                }
                "transition" if matches!(kind, StateKind::History { .. }) => {
                    if history_default.is_some() {
                        return Err(self.err(
                            child.pos,
                            Problem::Inconsistent("a <history> has exactly one default <transition>".into()),
                        ));
                    }
                    history_default = Some(child);
                }
                "transition" => {
                    let t = self.transition(&child, index, false)?;
                    self.node_mut(index).transitions.push(t);
                }
                "onentry" => {
                    let block = self.block(&child)?;
                    self.node_mut(index).onentry.push(block);
                }
                "onexit" => {
                    let block = self.block(&child)?;
                    self.node_mut(index).onexit.push(block);
                }
                "datamodel" => {
                    let data = self.datamodel(&child)?;
                    self.node_mut(index).data.extend(data);
                }
                "invoke" => {
                    child.name = taken.clone();
                    let invoke = self.invoke(&mut child)?;
                    self.node_mut(index).invokes.push(invoke);
                }
                "donedata" => {
                    if self.node(index).donedata.is_some() {
                        return Err(self.err(
                            child.pos,
                            Problem::Inconsistent("a <final> has at most one <donedata>".into()),
                        ));
                    }
                    child.name = taken.clone();
                    let data = self.donedata(&child)?;
                    self.node_mut(index).donedata = Some(Box::new(data));
                }
                other => {
                    return Err(self.err(
                        child.pos,
                        Problem::UnexpectedChild { child: other.into(), parent: el.name.to_string() },
                    ));
                }
            }
        }
        let has_child_states = self
            .node(index)
            .children
            .iter()
            .any(|&c| !matches!(self.states.get(c).map(|s| s.kind), Some(StateKind::History { .. })));
        if kind == StateKind::Atomic && has_child_states {
            self.node_mut(index).kind = StateKind::Compound;
        }
        let kind = self.node(index).kind;
        match kind {
            StateKind::History { .. } => {
                let Some(t) = history_default else {
                    return Err(self.err(
                        el.pos,
                        Problem::Inconsistent(format!(
                            "<history id=\"{}\"> has no default <transition>",
                            self.node(index).id
                        )),
                    ));
                };
                let tx = self.default_transition(&t, parent.unwrap_or(0))?;
                self.node_mut(index).initial = Some(tx);
            }
            StateKind::Compound | StateKind::Root => {
                if let Some(init) = initial_element {
                    let [t] = init.children.as_slice() else {
                        return Err(self.err(
                            init.pos,
                            Problem::Inconsistent("<initial> must contain exactly one <transition>".into()),
                        ));
                    };
                    if t.name != "transition" {
                        return Err(self.err(
                            t.pos,
                            Problem::UnexpectedChild { child: t.name.to_string(), parent: "initial".into() },
                        ));
                    }
                    let tx = self.default_transition(t, index)?;
                    self.node_mut(index).initial = Some(tx);
                } else if let Some(ids) = el.attr("initial") {
                    let tx = self.synthetic_transition(
                        index,
                        ids.split_whitespace().map(str::to_owned).collect(),
                        el.pos,
                        "initial",
                    );
                    self.node_mut(index).initial = Some(tx);
                } else {
                    let first = self.node(index).children.iter().copied().find(|&c| {
                        !matches!(self.states.get(c).map(|s| s.kind), Some(StateKind::History { .. }))
                    });
                    let Some(first) = first else {
                        return Err(self.err(
                            el.pos,
                            Problem::Inconsistent("<scxml> must contain at least one state".into()),
                        ));
                    };
                    let first_id = self.node(first).id.clone();
                    let tx = self.synthetic_transition(index, vec![first_id.to_string()], el.pos, "initial");
                    self.node_mut(index).initial = Some(tx);
                }
            }
            StateKind::Atomic | StateKind::Parallel | StateKind::Final => {
                if let Some(ids) = el.attr("initial") {
                    let why = if kind == StateKind::Parallel {
                        "a <parallel> enters all its children; it takes no initial state"
                    } else {
                        "this state has no child states to start in"
                    };
                    return Err(self.err(el.pos, bad_attr(&el.name, "initial", ids, why)));
                }
                if let Some(init) = initial_element {
                    return Err(self.err(
                        init.pos,
                        Problem::Inconsistent("<initial> inside a state without child states".into()),
                    ));
                }
            }
        }
        Ok(index)
    }

    pub(super) fn node(&self, i: usize) -> &StateNode {
        // Indices handed out by `state()` always exist; index 0 is never absent once pushed.
        &self.states[i.min(self.states.len().saturating_sub(1))]
    }
    fn node_mut(&mut self, i: usize) -> &mut StateNode {
        let last = self.states.len().saturating_sub(1);
        &mut self.states[i.min(last)]
    }

    fn synthetic_transition(
        &mut self,
        source: usize,
        targets: Vec<String>,
        pos: Pos,
        attr: &'static str,
    ) -> usize {
        let index = self.transitions.len();
        self.transitions.push(Transition {
            source,
            events: Vec::new(),
            event_text: None,
            cond: None,
            targets: Vec::new(),
            internal: true,
            content: Vec::new(),
            is_default: true,
        });
        self.pending.push((index, targets, pos, attr));
        index
    }

    /// The transition inside `<initial>` or `<history>`: a target, content, no event or guard.
    fn default_transition(&mut self, el: &Element, source: usize) -> Result<usize, LoadError> {
        if el.attr("event").is_some() || el.attr("cond").is_some() {
            return Err(self.err(
                el.pos,
                Problem::Inconsistent("a default transition may not have `event` or `cond`".into()),
            ));
        }
        let Some(targets) = el.attr("target").filter(|t| !t.trim().is_empty()) else {
            return Err(self
                .err(el.pos, Problem::MissingAttr { element: "transition".into(), attr: "target".into() }));
        };
        let targets = targets.split_whitespace().map(str::to_owned).collect();
        let index = self.synthetic_transition(source, targets, el.pos, "target");
        let content = self.block(el)?;
        if let Some(t) = self.transitions.get_mut(index) {
            t.content = content;
        }
        Ok(index)
    }

    fn transition(&mut self, el: &Element, source: usize, is_default: bool) -> Result<usize, LoadError> {
        let event_text = el.attr("event").map(|e| self.sym(e));
        let mut events = Vec::new();
        for d in event_text.as_deref().unwrap_or("").split_whitespace() {
            let d = d.strip_suffix(".*").unwrap_or(d);
            let d = d.strip_suffix('.').unwrap_or(d);
            if d.is_empty() || d.split('.').any(str::is_empty) {
                return Err(self.err(el.pos, bad_attr("transition", "event", d, "not an event descriptor")));
            }
            // Interned like the attribute: a one-descriptor event shares its text.
            events.push(self.sym(d));
        }
        if event_text.is_some() && events.is_empty() {
            return Err(self.err(
                el.pos,
                bad_attr(
                    "transition",
                    "event",
                    "",
                    "an empty event list; omit `event` for an eventless transition",
                ),
            ));
        }
        let cond = match el.attr("cond") {
            Some(text) => Some(Box::new(Guard { text: text.into(), expr: self.expr(el, "cond", text)? })),
            None => None,
        };
        let internal = match el.attr("type") {
            None | Some("external") => false,
            Some("internal") => true,
            Some(other) => {
                return Err(
                    self.err(el.pos, bad_attr("transition", "type", other, "use `internal` or `external`"))
                );
            }
        };
        let content = self.block(el)?;
        events.shrink_to_fit();
        let index = self.transitions.len();
        self.transitions.push(Transition {
            source,
            events,
            event_text,
            cond,
            targets: Vec::new(),
            internal,
            content,
            is_default,
        });
        let targets: Vec<String> =
            el.attr("target").unwrap_or("").split_whitespace().map(str::to_owned).collect();
        self.pending.push((index, targets, el.pos, "target"));
        Ok(index)
    }
}
