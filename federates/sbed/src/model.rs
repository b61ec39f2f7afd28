//! The chart model a loaded SCXML document becomes: an arena of states in document order.
//!
//! State index order IS document order (the loader numbers states in a pre-order walk), so the
//! algorithm's "sort by document order" is a plain sort of indices.

use std::collections::HashMap;

use crate::Value;
use crate::datamodel::SlotMap;
use crate::expr::{Expr, Location};
use crate::time::Time;

/// An interned name or label of a chart: the loader shares one allocation among every use of
/// the same text (a big chart repeats `x`, `report`, `#autopilot` thousands of times).
pub(crate) type Sym = std::sync::Arc<str>;

/// A position in the source document (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Pos {
    // u32: a chart past four billion lines is refused long before; every item carries one.
    pub(crate) line: u32,
    pub(crate) col: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum StateKind {
    /// The `<scxml>` element itself: never part of the configuration.
    Root,
    Atomic,
    Compound,
    Parallel,
    Final,
    History {
        deep: bool,
    },
}

#[derive(Debug)]
pub(crate) struct StateNode {
    pub(crate) id: Sym,
    pub(crate) kind: StateKind,
    pub(crate) parent: Option<usize>,
    /// Child states (including history pseudo-states) in document order.
    pub(crate) children: Vec<usize>,
    /// The initial transition of a compound state, or the default transition of a history state.
    pub(crate) initial: Option<usize>,
    pub(crate) transitions: Vec<usize>,
    pub(crate) onentry: Vec<Block>,
    pub(crate) onexit: Vec<Block>,
    pub(crate) data: Vec<DataDecl>,
    /// `<donedata>` of a `<final>`: the data of its `done.state` (or `done.invoke`) event.
    pub(crate) donedata: Option<Box<Payload>>,
    /// `<invoke>`s started when the state is entered (and still active at the macrostep's end).
    pub(crate) invokes: Vec<Invoke>,
    pub(crate) pos: Pos,
}

/// The data of a `<send>` or `<donedata>`: `<content>` or `<param>`s (and a namelist).
#[derive(Debug, Default)]
pub(crate) struct Payload {
    pub(crate) params: Vec<(Sym, Expr)>,
    pub(crate) namelist: Vec<Location>,
    pub(crate) content: Option<Expr>,
}

/// Where an invoked chart comes from.
#[derive(Debug)]
pub(crate) enum InvokeSource {
    /// `src="file"` or inline `<content><scxml>…</scxml></content>`, loaded with the parent.
    Chart(std::sync::Arc<Chart>),
    /// `srcexpr`: a file path evaluated when the invocation starts.
    SrcExpr(Expr),
    /// `<content expr>`: SCXML text evaluated when the invocation starts.
    ContentExpr(Expr),
}

/// An `<invoke>` of an SCXML child chart.
#[derive(Debug)]
pub(crate) struct Invoke {
    pub(crate) source: InvokeSource,
    pub(crate) id: Option<Sym>,
    pub(crate) idlocation: Option<Location>,
    pub(crate) autoforward: bool,
    pub(crate) payload: Payload,
    pub(crate) finalize: Block,
    pub(crate) pos: Pos,
}

/// Source text kept next to a parsed expression, for logs and diagrams.
#[derive(Debug, Clone)]
pub(crate) struct Guard {
    pub(crate) text: Box<str>,
    pub(crate) expr: Expr,
}

#[derive(Debug)]
pub(crate) struct Transition {
    pub(crate) source: usize,
    /// Normalised descriptors (`error.*` → `error`); empty for eventless transitions.
    pub(crate) events: Vec<Sym>,
    pub(crate) event_text: Option<Sym>,
    /// Boxed: most transitions have none, and a big chart has many transitions.
    pub(crate) cond: Option<Box<Guard>>,
    pub(crate) targets: Vec<usize>,
    pub(crate) internal: bool,
    pub(crate) content: Block,
    /// Synthesised from an `initial` attribute or a `<initial>` / `<history>` child.
    pub(crate) is_default: bool,
}

pub(crate) type Block = Vec<Exec>;

/// An attribute given either literally (`event="x"`) or as an expression (`eventexpr="v"`).
#[derive(Debug, Clone)]
pub(crate) enum Attr {
    Static(Sym),
    Expr(Expr),
}

#[derive(Debug, Clone)]
pub(crate) enum Delay {
    Static(Time),
    Expr(Expr),
}

#[derive(Debug)]
pub(crate) struct SendSpec {
    pub(crate) event: Option<Attr>,
    pub(crate) target: Option<Attr>,
    // The rarer attributes are boxed: a big chart has many sends, most without them.
    pub(crate) kind: Option<Box<Attr>>,
    pub(crate) id: Option<Sym>,
    pub(crate) idlocation: Option<Box<Location>>,
    pub(crate) delay: Option<Box<Delay>>,
    pub(crate) payload: Payload,
}

#[derive(Debug)]
pub(crate) enum ExecKind {
    Raise(Sym),
    Send(Box<SendSpec>),
    Cancel(Attr),
    Log {
        label: Option<Sym>,
        expr: Option<Expr>,
    },
    /// `<if>`/`<elseif>`/`<else>`: the first branch whose condition holds (None = else) runs.
    If(Vec<(Option<Expr>, Block)>),
    Assign {
        location: Location,
        expr: Expr,
    },
    /// `<foreach array item index>`: the body once per item of a copy of the array.
    Foreach(Box<Foreach>),
}

#[derive(Debug)]
pub(crate) struct Foreach {
    pub(crate) array: Expr,
    pub(crate) item: Location,
    pub(crate) index: Option<Location>,
    pub(crate) body: Block,
}

#[derive(Debug)]
pub(crate) struct Exec {
    pub(crate) pos: Pos,
    pub(crate) kind: ExecKind,
}

#[derive(Debug)]
pub(crate) enum DataInit {
    Undefined,
    Value(Value),
    Expr(Expr),
}

#[derive(Debug)]
pub(crate) struct DataDecl {
    pub(crate) id: Sym,
    pub(crate) init: DataInit,
    pub(crate) pos: Pos,
}

/// A loaded, validated statechart. Build one with [`crate::load_file`] or [`crate::load_str`].
#[derive(Debug)]
pub struct Chart {
    pub(crate) origin: String,
    pub(crate) name: Option<String>,
    pub(crate) states: Vec<StateNode>,
    pub(crate) transitions: Vec<Transition>,
    pub(crate) late_binding: bool,
    pub(crate) ids: HashMap<Sym, usize>,
    /// The slot of every variable name the chart mentions (system variables first).
    pub(crate) slots: SlotMap,
}

impl Chart {
    /// The `name` attribute of `<scxml>`, if any.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// Where the chart came from (the file path or the origin given to `load_str`).
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Ids of all states (not the `<scxml>` root) in document order.
    pub fn state_ids(&self) -> Vec<&str> {
        self.states.iter().skip(1).map(|s| &*s.id).collect()
    }

    /// Every literal `<send target>` of the chart (not `targetexpr`s), sorted, without
    /// duplicates: a host checks it declares each one it delivers to
    /// ([`crate::Interpreter::declare_target`]).
    pub fn send_targets(&self) -> Vec<&str> {
        fn walk<'c>(block: &'c [Exec], out: &mut std::collections::BTreeSet<&'c str>) {
            for item in block {
                match &item.kind {
                    ExecKind::Send(spec) => {
                        if let Some(Attr::Static(t)) = &spec.target {
                            out.insert(t);
                        }
                    }
                    ExecKind::If(branches) => branches.iter().for_each(|(_, b)| walk(b, out)),
                    ExecKind::Foreach(each) => walk(&each.body, out),
                    _ => {}
                }
            }
        }
        let mut out = std::collections::BTreeSet::new();
        for state in &self.states {
            state.onentry.iter().chain(&state.onexit).for_each(|b| walk(b, &mut out));
            state.invokes.iter().for_each(|i| walk(&i.finalize, &mut out));
        }
        self.transitions.iter().for_each(|t| walk(&t.content, &mut out));
        out.into_iter().collect()
    }

    /// True if the chart has a state (or history pseudo-state) with this id.
    pub fn has_state(&self, id: &str) -> bool {
        self.ids.contains_key(id)
    }

    pub(crate) fn state(&self, i: usize) -> Option<&StateNode> {
        self.states.get(i)
    }

    pub(crate) fn is_descendant(&self, s: usize, ancestor: usize) -> bool {
        let mut cur = self.states.get(s).and_then(|n| n.parent);
        while let Some(p) = cur {
            if p == ancestor {
                return true;
            }
            cur = self.states.get(p).and_then(|n| n.parent);
        }
        false
    }

    pub(crate) fn kind(&self, s: usize) -> Option<StateKind> {
        self.states.get(s).map(|n| n.kind)
    }
}
