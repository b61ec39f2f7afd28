//! The datamodel's variables, stored by slot.
//!
//! The loader gives every variable name a chart mentions (declared or not) a slot number and
//! writes it into the parsed expressions, so reading `altitude` at run time is an index, not a
//! string comparison per map level. Names the chart never mentions (a host's `set_var` of its
//! own) live in a small map beside the slots.

use std::collections::{BTreeMap, HashMap};
use std::sync::Arc;

use crate::Value;
use crate::model::Sym;

/// A variable name in a parsed expression or location, with the slot the loader gave it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct VarRef {
    pub(crate) name: Sym,
    pub(crate) slot: u32,
}

/// The slot of a name not (yet) resolved by the loader: looked up by name.
pub(crate) const UNRESOLVED: u32 = u32::MAX;

impl VarRef {
    pub(crate) fn new(name: impl Into<Sym>) -> VarRef {
        VarRef { name: name.into(), slot: UNRESOLVED }
    }

    /// One of the read-only [`SYSTEM_VARS`]: a resolved name by its slot (they hold the
    /// first ones), an unresolved one by its text.
    pub(crate) fn is_system(&self) -> bool {
        match self.slot {
            UNRESOLVED => SYSTEM_VARS.contains(&&*self.name),
            slot => (slot as usize) < SYSTEM_VARS.len(),
        }
    }
}

/// The system variables, in the first slots of every chart.
pub(crate) const SYSTEM_VARS: [&str; 4] = ["_event", "_sessionid", "_name", "_ioprocessors"];

/// Names → slots of one chart, shared by all its instances.
pub(crate) type SlotMap = Arc<HashMap<Sym, u32>>;

/// The variables of one running instance. `None` in a slot: not declared (reading it is an
/// error, as reading an undeclared ECMAScript variable is).
#[derive(Debug, Default, Clone)]
pub(crate) struct Vars {
    slots: SlotMap,
    values: Vec<Option<Value>>,
    others: BTreeMap<String, Value>,
    /// `_event`'s slot, looked up once: every event rewrites it.
    event_slot: Option<usize>,
}

impl Vars {
    pub(crate) fn new(slots: SlotMap) -> Vars {
        let values = vec![None; slots.len()];
        let event_slot = slots.get("_event").map(|&s| s as usize);
        Vars { slots, values, others: BTreeMap::new(), event_slot }
    }

    fn event_value(&mut self) -> Option<&mut Option<Value>> {
        self.event_slot.and_then(|i| self.values.get_mut(i))
    }

    fn slot_of(&self, name: &str) -> Option<usize> {
        self.slots.get(name).map(|&s| s as usize)
    }

    fn index(&self, var: &VarRef) -> Option<usize> {
        match var.slot {
            UNRESOLVED => self.slot_of(&var.name),
            s => Some(s as usize),
        }
    }

    pub(crate) fn get(&self, var: &VarRef) -> Option<&Value> {
        match self.index(var) {
            Some(i) => self.values.get(i).and_then(Option::as_ref),
            None => self.others.get(&*var.name),
        }
    }

    pub(crate) fn get_mut(&mut self, var: &VarRef) -> Option<&mut Value> {
        match self.index(var) {
            Some(i) => self.values.get_mut(i).and_then(Option::as_mut),
            None => self.others.get_mut(&*var.name),
        }
    }

    pub(crate) fn get_by_name(&self, name: &str) -> Option<&Value> {
        match self.slot_of(name) {
            Some(i) => self.values.get(i).and_then(Option::as_ref),
            None => self.others.get(name),
        }
    }

    pub(crate) fn contains(&self, name: &str) -> bool {
        self.get_by_name(name).is_some()
    }

    /// Declares (or overwrites) a variable.
    pub(crate) fn insert(&mut self, name: &str, value: Value) {
        match self.slot_of(name).and_then(|i| self.values.get_mut(i)) {
            Some(slot) => *slot = Some(value),
            None => {
                self.others.insert(name.to_owned(), value);
            }
        }
    }

    /// Takes the `_event` object out (an empty one if it is not an object), to refill it in
    /// place and hand back with [`Vars::put_event`]: its keys are kept between events.
    pub(crate) fn take_event(&mut self) -> BTreeMap<String, Value> {
        let slot = match self.event_slot {
            Some(_) => self.event_value().and_then(Option::as_mut),
            None => self.others.get_mut("_event"),
        };
        match slot.map(std::mem::take) {
            Some(Value::Object(map)) => map,
            _ => BTreeMap::new(),
        }
    }

    pub(crate) fn put_event(&mut self, map: BTreeMap<String, Value>) {
        match self.event_value() {
            Some(slot) => *slot = Some(Value::Object(map)),
            None => self.insert("_event", Value::Object(map)),
        }
    }

    /// The values, for a snapshot: the slots in order and the names outside them.
    pub(crate) fn snapshot(&self) -> (Vec<Option<Value>>, BTreeMap<String, Value>) {
        (self.values.clone(), self.others.clone())
    }

    /// Puts back a snapshot's values; `Err` when it has another number of slots.
    pub(crate) fn restore(
        &mut self,
        values: Vec<Option<Value>>,
        others: BTreeMap<String, Value>,
    ) -> Result<(), String> {
        if values.len() != self.values.len() {
            return Err(format!("{} variable slots, this chart has {}", values.len(), self.values.len()));
        }
        self.values = values;
        self.others = others;
        Ok(())
    }
}
