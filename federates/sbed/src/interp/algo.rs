//! The SCXML 1.0 step algorithm (spec Appendix D, informal semantics), written over the chart's
//! index arena: state indices are document order, so ordered sets are `BTreeSet<usize>`.

use std::collections::{BTreeSet, HashMap};

use super::{Interpreter, MAX_MICROSTEPS, QueuedEvent, SCXML_PROCESSOR};
use crate::Value;
use crate::expr::{EvalContext, eval, eval_bool};
use crate::log::TransitionRecord;
use crate::model::{Chart, DataInit, Payload, StateKind};

/// The fields of `_event`, in key order (the order of its map).
const EVENT_FIELDS: [&str; 7] = ["data", "invokeid", "name", "origin", "origintype", "sendid", "type"];

/// Sets a field to a constant string (or undefined), allocating only when it changes.
fn set_str(slot: &mut Value, value: Option<&str>) {
    let same = match (&*slot, value) {
        (Value::String(old), Some(new)) => old == new,
        (Value::Undefined, None) => true,
        _ => false,
    };
    if !same {
        *slot = value.map_or(Value::Undefined, Value::from);
    }
}

/// Sets a field to an optional string, leaving an unchanged `undefined` alone.
fn set_opt(slot: &mut Value, value: Option<String>) {
    if !(value.is_none() && matches!(slot, Value::Undefined)) {
        *slot = value.map_or(Value::Undefined, Value::String);
    }
}

/// The states to enter in one microstep, as the algorithm's `computeEntrySet` fills them.
#[derive(Default)]
struct EntrySet {
    states: BTreeSet<usize>,
    default_entry: BTreeSet<usize>,
    /// Parent state → the history whose default transition content runs on entry.
    default_history: HashMap<usize, usize>,
}

impl Interpreter {
    pub(super) fn kind(&self, s: usize) -> StateKind {
        self.chart.kind(s).unwrap_or(StateKind::Atomic)
    }

    pub(super) fn is_atomic(&self, s: usize) -> bool {
        matches!(self.kind(s), StateKind::Atomic | StateKind::Final)
    }

    pub(super) fn children(&self, s: usize) -> Vec<usize> {
        self.chart.state(s).map(|n| n.children.clone()).unwrap_or_default()
    }

    pub(super) fn parent(&self, s: usize) -> Option<usize> {
        self.chart.state(s).and_then(|n| n.parent)
    }

    /// Ancestors of `s` from its parent upwards, stopping before `stop` (or after the root).
    pub(super) fn proper_ancestors(&self, s: usize, stop: Option<usize>) -> Vec<usize> {
        let mut out = Vec::new();
        let mut cur = self.parent(s);
        while let Some(p) = cur {
            if Some(p) == stop {
                break;
            }
            out.push(p);
            cur = self.parent(p);
        }
        out
    }

    pub(super) fn init_data(&mut self) {
        let chart = self.chart.clone();
        for (i, state) in chart.states.iter().enumerate() {
            if !chart.late_binding || i == 0 {
                self.init_state_data(&chart, i);
            } else {
                // Late binding still declares every variable up front, as undefined.
                for d in &state.data {
                    if !self.vars.contains(&d.id) {
                        self.vars.insert(&d.id, Value::Undefined);
                    }
                }
            }
        }
    }

    pub(super) fn init_state_data(&mut self, chart: &Chart, s: usize) {
        if self.data_done.get(s).copied().unwrap_or(true) {
            return;
        }
        if let Some(flag) = self.data_done.get_mut(s) {
            *flag = true;
        }
        let Some(state) = chart.state(s) else { return };
        for d in &state.data {
            if self.preset.contains(&*d.id) {
                continue;
            }
            let value = match &d.init {
                DataInit::Undefined => Ok(Value::Undefined),
                DataInit::Value(v) => Ok(v.clone()),
                DataInit::Expr(e) => self.eval(e),
            };
            match value {
                Ok(v) => {
                    self.vars.insert(&d.id, v);
                }
                Err(message) => {
                    self.vars.insert(&d.id, Value::Undefined);
                    let at = format!("{}:{}:{}", chart.origin, d.pos.line, d.pos.col);
                    self.raise_error(format!("{at}: <data id=\"{}\">: {message}", d.id));
                }
            }
        }
    }

    pub(super) fn eval(&self, e: &crate::expr::Expr) -> Result<Value, String> {
        let in_state = |id: &str| self.chart.ids.get(id).is_some_and(|s| self.config.contains(s));
        eval(e, &EvalContext { vars: &self.vars, functions: &self.functions, in_state: &in_state })
    }

    /// Whether transition `t`'s guard holds (true without one); the error names the guard.
    pub(super) fn guard_holds(&self, t: usize) -> Result<bool, String> {
        let Some(cond) = self.chart.transitions.get(t).and_then(|t| t.cond.as_ref()) else { return Ok(true) };
        let in_state = |id: &str| self.chart.ids.get(id).is_some_and(|s| self.config.contains(s));
        let cx = EvalContext { vars: &self.vars, functions: &self.functions, in_state: &in_state };
        eval_bool(&cond.expr, &cx).map_err(|message| format!("guard `{}`: {message}", cond.text))
    }

    pub(super) fn enter_initial(&mut self) {
        let Some(initial) = self.chart.state(0).and_then(|r| r.initial) else { return };
        self.current_event = None;
        self.microstep(&[initial]);
    }

    /// Takes eventless transitions and internal events until neither is left.
    pub(super) fn run_macrostep(&mut self) {
        let mut steps = 0;
        while self.running {
            steps += 1;
            if steps > MAX_MICROSTEPS {
                self.raise_error(format!(
                    "more than {MAX_MICROSTEPS} microsteps without settling: eventless cycle?"
                ));
                self.internal.clear();
                return;
            }
            let mut enabled = self.select_transitions(None);
            if !enabled.is_empty() {
                // The log names no event for eventless steps (`_event` keeps the last one).
                self.current_event = None;
            } else {
                let Some(event) = self.internal.pop_front() else { return };
                self.set_event(event);
                enabled = self.select_for_current_event();
            }
            if !enabled.is_empty() {
                self.microstep(&enabled);
            }
        }
    }

    pub(super) fn process_event(&mut self, event: QueuedEvent) {
        // `<finalize>` sees the event as `_event`; autoforwarded copies go out after it ran.
        let copy = (!self.invocations.is_empty()).then(|| event.clone());
        self.set_event(event);
        if let Some(copy) = copy {
            self.finalize_and_forward(&copy);
        }
        let enabled = self.select_for_current_event();
        if !enabled.is_empty() {
            self.microstep(&enabled);
        }
    }

    /// The transitions the event just made current enables. Its name is lent out of
    /// `current_event` meanwhile, so matching copies nothing.
    fn select_for_current_event(&mut self) -> Vec<usize> {
        let name = self.current_event.take().unwrap_or_default();
        let enabled = self.select_transitions(Some(&name));
        self.current_event = Some(name);
        enabled
    }

    /// Makes `event` the current `_event`. The `_event` object is updated in place (its keys
    /// and unchanged strings are kept) and the data moved in, not copied: this runs for every
    /// event. The data it replaces is kept for [`Interpreter::send_external_with`] to refill.
    fn set_event(&mut self, event: QueuedEvent) {
        let QueuedEvent { name, data, kind, sendid, origin, invokeid } = event;
        let origintype = origin.as_ref().map(|_| SCXML_PROCESSOR);
        let mut map = self.vars.take_event();
        if !map.keys().map(String::as_str).eq(EVENT_FIELDS) {
            // The first event (or a restored `_event` of another shape): the keys, once.
            map = EVENT_FIELDS.iter().map(|k| (k.to_string(), Value::Undefined)).collect();
        }
        // Written in place, in the map's (key) order: no lookups, no allocation when unchanged.
        let mut slots = map.values_mut();
        if let (Some(d), Some(i), Some(n), Some(o), Some(ot), Some(s), Some(t)) =
            (slots.next(), slots.next(), slots.next(), slots.next(), slots.next(), slots.next(), slots.next())
        {
            self.spare_data = std::mem::replace(d, data);
            set_opt(i, invokeid);
            set_str(n, Some(&name));
            set_opt(o, origin);
            set_str(ot, origintype);
            set_opt(s, sendid);
            set_str(t, Some(kind));
        }
        self.vars.put_event(map);
        self.current_event = Some(name);
    }

    fn microstep(&mut self, enabled: &[usize]) {
        let before: Vec<String> = self.leaf_ids();
        if enabled.iter().all(|&t| self.target_slice(t).is_empty()) {
            // Targetless (the common case of a refresh such as positionUpdate): nothing exits
            // or enters, so no exit or entry sets are built.
            let chart = self.chart.clone();
            for &t in enabled {
                if let Some(tx) = chart.transitions.get(t) {
                    self.run_block(&tx.content);
                }
            }
            let none = BTreeSet::new();
            let mut before = Some(before);
            for (i, &t) in enabled.iter().enumerate() {
                // The last record takes the list; earlier ones (parallel regions) copy it.
                let from = if i + 1 == enabled.len() { before.take() } else { before.clone() };
                self.record(&chart, t, from.unwrap_or_default(), &none, &none);
            }
            return;
        }
        let exits: Vec<BTreeSet<usize>> = enabled.iter().map(|&t| self.exit_set(&[t])).collect();
        self.exit_states(enabled);
        let chart = self.chart.clone();
        for &t in enabled {
            if let Some(tx) = chart.transitions.get(t) {
                self.run_block(&tx.content);
            }
        }
        let entries: Vec<BTreeSet<usize>> = enabled.iter().map(|&t| self.entry_set(&[t]).states).collect();
        for ((&t, exited), entered) in enabled.iter().zip(exits).zip(entries) {
            self.record(&chart, t, before.clone(), &exited, &entered);
        }
        self.enter_states(enabled);
    }

    fn leaf_ids(&self) -> Vec<String> {
        self.config
            .iter()
            .filter(|&&s| self.is_atomic(s))
            .filter_map(|&s| self.chart.state(s).map(|n| String::from(&*n.id)))
            .collect()
    }

    fn record(
        &mut self,
        chart: &Chart,
        t: usize,
        from: Vec<String>,
        exited: &BTreeSet<usize>,
        entered: &BTreeSet<usize>,
    ) {
        let Some(tx) = chart.transitions.get(t) else { return };
        let name = |s: &usize| chart.state(*s).map(|n| String::from(&*n.id)).unwrap_or_default();
        self.log.push(TransitionRecord {
            time: self.now,
            event: if tx.is_default && tx.source == 0 { None } else { self.current_event.clone() },
            source: name(&tx.source),
            from,
            targets: tx.targets.iter().map(name).collect(),
            guard: tx.cond.as_ref().map(|c| String::from(&*c.text)),
            guard_value: tx.cond.as_ref().map(|_| true),
            exited: exited.iter().rev().map(name).collect(),
            entered: entered.iter().map(name).collect(),
        });
    }

    fn exit_states(&mut self, enabled: &[usize]) {
        let to_exit = self.exit_set(enabled);
        // Record history for every exited state before any onexit runs.
        for &s in &to_exit {
            for h in self.children(s) {
                let StateKind::History { deep } = self.kind(h) else { continue };
                let stored: Vec<usize> = if deep {
                    self.config
                        .iter()
                        .copied()
                        .filter(|&x| self.is_atomic(x) && self.chart.is_descendant(x, s))
                        .collect()
                } else {
                    self.config.iter().copied().filter(|&x| self.parent(x) == Some(s)).collect()
                };
                self.history.insert(h, stored);
            }
        }
        let chart = self.chart.clone();
        for &s in to_exit.iter().rev() {
            if let Some(node) = chart.state(s) {
                for block in &node.onexit {
                    self.run_block(block);
                }
            }
            self.config.remove(&s);
            if !self.invocations.is_empty() || !self.to_invoke.is_empty() {
                self.cancel_invocations(s);
            }
        }
    }

    fn entry_set(&self, enabled: &[usize]) -> EntrySet {
        let mut set = EntrySet::default();
        for &t in enabled {
            for s in self.targets(t) {
                self.add_descendants(s, &mut set);
            }
            let domain = self.domain(t);
            for s in self.effective_targets(t) {
                self.add_ancestors(s, domain, &mut set);
            }
        }
        set
    }

    fn add_descendants(&self, s: usize, set: &mut EntrySet) {
        match self.kind(s) {
            StateKind::History { .. } => {
                let parent = self.parent(s);
                let stored = match self.history.get(&s) {
                    Some(stored) => stored.clone(),
                    None => {
                        let default = self.chart.state(s).and_then(|n| n.initial);
                        if let (Some(p), Some(_)) = (parent, default) {
                            set.default_history.insert(p, s);
                        }
                        default.map(|d| self.targets(d)).unwrap_or_default()
                    }
                };
                for &x in &stored {
                    self.add_descendants(x, set);
                }
                for &x in &stored {
                    self.add_ancestors(x, parent, set);
                }
            }
            StateKind::Compound | StateKind::Root => {
                set.states.insert(s);
                set.default_entry.insert(s);
                let initial =
                    self.chart.state(s).and_then(|n| n.initial).map(|t| self.targets(t)).unwrap_or_default();
                for &x in &initial {
                    self.add_descendants(x, set);
                }
                for &x in &initial {
                    self.add_ancestors(x, Some(s), set);
                }
            }
            StateKind::Parallel => {
                set.states.insert(s);
                self.fill_parallel(s, set);
            }
            StateKind::Atomic | StateKind::Final => {
                set.states.insert(s);
            }
        }
    }

    fn fill_parallel(&self, s: usize, set: &mut EntrySet) {
        for child in self.children(s) {
            if matches!(self.kind(child), StateKind::History { .. }) {
                continue;
            }
            let covered = set.states.iter().any(|&x| x == child || self.chart.is_descendant(x, child));
            if !covered {
                self.add_descendants(child, set);
            }
        }
    }

    fn add_ancestors(&self, s: usize, stop: Option<usize>, set: &mut EntrySet) {
        for anc in self.proper_ancestors(s, stop) {
            if anc == 0 {
                continue;
            }
            set.states.insert(anc);
            if self.kind(anc) == StateKind::Parallel {
                self.fill_parallel(anc, set);
            }
        }
    }

    fn enter_states(&mut self, enabled: &[usize]) {
        let set = self.entry_set(enabled);
        let chart = self.chart.clone();
        for &s in &set.states {
            let Some(node) = chart.state(s) else { continue };
            self.config.insert(s);
            if !node.invokes.is_empty() {
                self.to_invoke.insert(s);
            }
            if chart.late_binding {
                self.init_state_data(&chart, s);
            }
            for block in &node.onentry {
                self.run_block(block);
            }
            if set.default_entry.contains(&s)
                && let Some(t) = node.initial.and_then(|t| chart.transitions.get(t))
            {
                self.run_block(&t.content);
            }
            if let Some(t) = set
                .default_history
                .get(&s)
                .and_then(|&h| chart.state(h))
                .and_then(|h| h.initial)
                .and_then(|t| chart.transitions.get(t))
            {
                self.run_block(&t.content);
            }
            if node.kind != StateKind::Final {
                continue;
            }
            let Some(parent) = node.parent else { continue };
            let data = self.donedata(node.donedata.as_deref());
            if parent == 0 {
                self.done_data = data;
                self.running = false;
                continue;
            }
            let parent_id = chart.state(parent).map(|p| p.id.clone()).unwrap_or_else(|| "".into());
            self.push_done(parent_id, data);
            if let Some(grand) = self.parent(parent)
                && self.kind(grand) == StateKind::Parallel
                && self
                    .children(grand)
                    .iter()
                    .filter(|&&c| !matches!(self.kind(c), StateKind::History { .. }))
                    .all(|&c| self.in_final(c))
            {
                let grand_id = chart.state(grand).map(|g| g.id.clone()).unwrap_or_else(|| "".into());
                self.push_done(grand_id, Value::Undefined);
            }
        }
    }

    fn push_done(&mut self, id: crate::model::Sym, data: Value) {
        self.internal.push_back(QueuedEvent::new(format!("done.state.{id}"), data, "platform"));
    }

    /// A final state's `<donedata>`; an error raises `error.execution` and leaves the done
    /// event without data.
    fn donedata(&mut self, payload: Option<&Payload>) -> Value {
        let Some(payload) = payload else { return Value::Undefined };
        match self.payload(payload) {
            Ok(v) => v,
            Err(message) => {
                self.raise_error(format!("<donedata>: {message}"));
                Value::Undefined
            }
        }
    }

    fn in_final(&self, s: usize) -> bool {
        match self.kind(s) {
            StateKind::Compound => {
                self.children(s).iter().any(|&c| self.kind(c) == StateKind::Final && self.config.contains(&c))
            }
            StateKind::Parallel => self
                .children(s)
                .iter()
                .filter(|&&c| !matches!(self.kind(c), StateKind::History { .. }))
                .all(|&c| self.in_final(c)),
            _ => false,
        }
    }
}
