//! `<invoke>` of SCXML child charts: each child is a whole [`Interpreter`] owned by its parent,
//! run on the parent's logical time. A child starts at the end of the macrostep that entered
//! its state and is cancelled when the state exits; its `#_parent` sends come back as external
//! events carrying `_event.invokeid`, its host sends and logs go out with the parent's, and
//! reaching a top-level final sends `done.invoke.<id>` (with its `<donedata>`) to the parent.

use std::sync::Arc;

use super::{Interpreter, Output, QueuedEvent};
use crate::Value;
use crate::model::{Chart, Invoke, InvokeSource};
use crate::time::Time;

/// One invocation of a state in the configuration.
pub(super) struct Invocation {
    pub(super) invokeid: String,
    /// The state whose `<invoke>` this is, and which of its invokes.
    pub(super) state: usize,
    pub(super) index: usize,
    pub(super) autoforward: bool,
    /// The running child; `None` once it has finished (its `<finalize>` still applies to the
    /// events it sent until the state exits).
    pub(super) child: Option<Box<Interpreter>>,
}

impl Interpreter {
    /// Starts the invocations of the states entered in this macrostep, in entry order.
    pub(super) fn start_invocations(&mut self) {
        let states = std::mem::take(&mut self.to_invoke);
        let chart = self.chart.clone();
        for s in states {
            let Some(node) = chart.state(s) else { continue };
            for (index, spec) in node.invokes.iter().enumerate() {
                self.start_invocation(&chart, s, index, spec);
            }
        }
    }

    fn start_invocation(&mut self, chart: &Chart, state: usize, index: usize, spec: &Invoke) {
        let at = format!("{}:{}:{}", chart.origin, spec.pos.line, spec.pos.col);
        self.invoke_seq += 1;
        let invokeid = match &spec.id {
            Some(id) => id.to_string(),
            None => {
                let state_id = chart.state(state).map_or("", |n| &*n.id);
                format!("{state_id}.{}", self.invoke_seq)
            }
        };
        if let Some(loc) = &spec.idlocation
            && let Err(e) = self.assign(loc, Value::String(invokeid.clone()))
        {
            self.raise_error(format!("{at}: <invoke idlocation>: {e}"));
            return;
        }
        let started = self.child_chart(&spec.source).and_then(|child| {
            let params = self.payload(&spec.payload)?;
            Ok((child, params))
        });
        let (child_chart, params) = match started {
            Ok(x) => x,
            Err(e) => {
                self.raise_error(format!("{at}: <invoke>: {e}"));
                return;
            }
        };
        let mut child = Interpreter::new(child_chart);
        child.session_id = format!("{}.{}", self.session_id, self.invoke_seq);
        child.parent_session = Some(self.session_id.clone());
        child.functions = self.functions.clone();
        child.host_targets = self.host_targets.clone();
        child.init_system_vars();
        if let Value::Object(map) = params {
            for (name, value) in map {
                child.set_var(name, value);
            }
        }
        self.invocations.push(Invocation {
            invokeid,
            state,
            index,
            autoforward: spec.autoforward,
            child: Some(Box::new(child)),
        });
        let i = self.invocations.len() - 1;
        let now = self.now;
        self.call_child(i, |c| c.start(now));
    }

    fn child_chart(&self, source: &InvokeSource) -> Result<Arc<Chart>, String> {
        match source {
            InvokeSource::Chart(c) => Ok(c.clone()),
            InvokeSource::SrcExpr(e) => {
                let src = self.eval(e)?.to_string();
                let rel = src.strip_prefix("file:").unwrap_or(&src);
                let base = std::path::Path::new(&self.chart.origin).parent().map(|p| p.join(rel));
                crate::load_file(base.unwrap_or_else(|| rel.into())).map(Arc::new).map_err(|e| e.to_string())
            }
            InvokeSource::ContentExpr(e) => {
                let text = self.eval(e)?.to_string();
                crate::load_str(&text, &format!("{}#content", self.chart.origin))
                    .map(Arc::new)
                    .map_err(|e| e.to_string())
            }
        }
    }

    /// Runs `f` on child `i`, then hands its outputs to the host, its `#_parent` sends to this
    /// chart's external queue and, if it finished, queues `done.invoke.<id>`.
    pub(super) fn call_child(&mut self, i: usize, f: impl FnOnce(&mut Interpreter) -> Vec<Output>) {
        let Some(inv) = self.invocations.get_mut(i) else { return };
        let Some(child) = inv.child.as_mut() else { return };
        let mut out = f(child);
        self.outputs.append(&mut out);
        let Some(inv) = self.invocations.get_mut(i) else { return };
        let Some(child) = inv.child.as_mut() else { return };
        let origin = format!("#_scxml_{}", child.session_id);
        let sent = std::mem::take(&mut child.to_parent);
        self.log.append(&mut child.log);
        let finished = child.started && !child.running;
        let done = finished.then(|| std::mem::take(&mut child.done_data));
        if finished {
            inv.child = None;
        }
        let invokeid = inv.invokeid.clone();
        for event in sent {
            self.external.push_back(QueuedEvent {
                invokeid: Some(invokeid.clone()),
                origin: Some(origin.clone()),
                ..event
            });
        }
        if let Some(data) = done {
            let name = format!("done.invoke.{invokeid}");
            self.external.push_back(QueuedEvent {
                invokeid: Some(invokeid),
                ..QueuedEvent::new(name, data, "external")
            });
        }
    }

    /// Delivers `event` to the running child with this invoke id (or session id); false if
    /// there is none.
    pub(super) fn send_to_child(
        &mut self,
        event: QueuedEvent,
        invokeid: Option<&str>,
        session: Option<&str>,
    ) -> bool {
        let found = self.invocations.iter().position(|inv| {
            inv.child.as_ref().is_some_and(|c| {
                invokeid == Some(inv.invokeid.as_str()) || session == Some(c.session_id.as_str())
            })
        });
        let Some(i) = found else { return false };
        let now = self.now;
        let origin = Some(format!("#_scxml_{}", self.session_id));
        self.call_child(i, |c| c.receive(QueuedEvent { origin, kind: "external", ..event }, now));
        true
    }

    /// Before an external event is processed: the `<finalize>` of the invocation it came
    /// from, then a copy to every child that autoforwards.
    pub(super) fn finalize_and_forward(&mut self, event: &QueuedEvent) {
        if let Some(id) = &event.invokeid
            && let Some(inv) = self.invocations.iter().find(|inv| &inv.invokeid == id)
        {
            let chart = self.chart.clone();
            let spec = chart.state(inv.state).and_then(|n| n.invokes.get(inv.index));
            if let Some(spec) = spec {
                self.run_block(&spec.finalize);
            }
        }
        let forward: Vec<usize> = (0..self.invocations.len())
            .filter(|&i| self.invocations.get(i).is_some_and(|inv| inv.autoforward && inv.child.is_some()))
            .collect();
        let now = self.now;
        for i in forward {
            let copy = event.clone();
            self.call_child(i, |c| c.receive(copy, now));
        }
    }

    /// Cancels the invocations of a state being exited.
    pub(super) fn cancel_invocations(&mut self, state: usize) {
        self.to_invoke.remove(&state);
        self.invocations.retain(|inv| inv.state != state);
    }

    /// The earliest delayed send due in a running child, and which child.
    pub(super) fn next_child_timer(&self) -> Option<(Time, usize)> {
        self.invocations
            .iter()
            .enumerate()
            .filter_map(|(i, inv)| inv.child.as_ref().and_then(|c| c.next_timer()).map(|t| (t, i)))
            .min()
    }
}
