//! Executable content: raise, send, cancel, log, if, assign. An error stops the block and raises
//! `error.execution`, as the spec requires; later blocks still run.

use super::{Dest, Interpreter, Output, PendingSend, QueuedEvent, SCXML_PROCESSOR};
use crate::Value;
use crate::expr::{Expr, Location};
use crate::model::{Attr, Block, Delay, ExecKind, Foreach, Payload, SendSpec};
use crate::time::{Time, parse_delay};

impl Interpreter {
    pub(super) fn run_block(&mut self, block: &Block) {
        if let Err(message) = self.exec_block(block) {
            let sendid = self.error_sendid.take();
            self.raise_platform_error("error.execution", message, sendid);
        }
    }

    fn exec_block(&mut self, block: &Block) -> Result<(), String> {
        let origin = self.chart.clone();
        for item in block {
            let at = |m: String| format!("{}:{}:{}: {m}", origin.origin, item.pos.line, item.pos.col);
            let result = match &item.kind {
                ExecKind::Raise(name) => {
                    self.internal.push_back(QueuedEvent::new(name.to_string(), Value::Undefined, "internal"));
                    Ok(())
                }
                ExecKind::Send(spec) => self.exec_send(spec),
                ExecKind::Cancel(id) => self.attr_string(id).map(|id| {
                    self.timers.retain(|_, p| p.sendid != id);
                }),
                ExecKind::Log { label, expr } => {
                    let message = match expr {
                        Some(e) => self.eval(e).map(|v| v.to_string()),
                        None => Ok(String::new()),
                    };
                    message.map(|message| {
                        self.outputs.push(Output::Log { label: label.as_deref().map(str::to_owned), message })
                    })
                }
                ExecKind::If(branches) => {
                    let mut chosen = None;
                    for (cond, body) in branches {
                        let holds = match cond {
                            Some(c) => self.eval(c).map_err(&at)?.truthy(),
                            None => true,
                        };
                        if holds {
                            chosen = Some(body);
                            break;
                        }
                    }
                    match chosen {
                        Some(body) => self.exec_block(body),
                        None => Ok(()),
                    }
                }
                ExecKind::Foreach(each) => self.foreach(each),
                ExecKind::Assign { location, expr } => {
                    let value = self.eval(expr);
                    value
                        .and_then(|v| self.assign(location, v))
                        .map_err(|e| format!("<assign location=\"{location}\">: {e}"))
                }
            };
            result.map_err(&at)?;
        }
        Ok(())
    }

    /// `<foreach>`: iterates over a copy of the array, so the body may change the original;
    /// `item` and `index` are declared if they are not yet. An error ends the whole loop.
    fn foreach(&mut self, each: &Foreach) -> Result<(), String> {
        let items = match self.eval(&each.array)? {
            Value::Array(items) => items,
            other => return Err(format!("<foreach array>: a {} is not an array", other.type_name())),
        };
        for (i, item) in items.into_iter().enumerate() {
            self.declare(&each.item, item)?;
            if let Some(index) = &each.index {
                self.declare(index, Value::from(i as f64))?;
            }
            self.exec_block(&each.body)?;
        }
        Ok(())
    }

    fn declare(&mut self, var: &Location, value: Value) -> Result<(), String> {
        if var.var.is_system() {
            return Err(format!("`{}` is a read-only system variable", var.var.name));
        }
        self.vars.insert(&var.var.name, value);
        Ok(())
    }

    fn attr_string(&self, attr: &Attr) -> Result<String, String> {
        match attr {
            Attr::Static(s) => Ok(s.to_string()),
            Attr::Expr(e) => self.eval(e).map(|v| v.to_string()),
        }
    }

    /// Writes `value` at `location`; the variable must be declared (spec: assigning to an
    /// undeclared location is an error) and system variables are read-only.
    pub(super) fn assign(&mut self, location: &Location, value: Value) -> Result<(), String> {
        if location.var.is_system() {
            return Err(format!("`{}` is a read-only system variable", location.var.name));
        }
        let Some(mut slot) = self.vars.get_mut(&location.var) else {
            return Err(format!("`{}` is not declared in the datamodel", location.var.name));
        };
        for field in &location.fields {
            if matches!(slot, Value::Undefined | Value::Null) {
                *slot = Value::Object(Default::default());
            }
            let Value::Object(map) = slot else {
                return Err(format!("cannot set field `{field}` of a {}", slot.type_name()));
            };
            slot = map.entry(field.to_string()).or_insert(Value::Undefined);
        }
        *slot = value;
        Ok(())
    }

    fn exec_send(&mut self, spec: &SendSpec) -> Result<(), String> {
        let name = match &spec.event {
            Some(a) => self.attr_string(a)?,
            None => String::new(),
        };
        let target = spec.target.as_ref().map(|a| self.attr_string(a)).transpose()?;
        if let Some(kind) = spec.kind.as_deref().map(|a| self.attr_string(a)).transpose()?
            && kind != SCXML_PROCESSOR
            && kind != "scxml"
        {
            return Err(format!("<send type=\"{kind}\">: unsupported event processor"));
        }
        let delay = match spec.delay.as_deref() {
            None => Time::ZERO,
            Some(Delay::Static(t)) => *t,
            Some(Delay::Expr(e)) => parse_delay(&self.eval(e)?.to_string())?,
        };
        let data = self.send_data(spec)?;
        self.send_seq += 1;
        let sendid = spec.id.as_deref().map_or_else(|| format!("send.{}", self.send_seq), str::to_owned);
        if let Some(loc) = &spec.idlocation {
            self.assign(loc, Value::String(sendid.clone()))?;
        }
        let dest = match target.as_deref() {
            None => Dest::External,
            Some("#_internal") => Dest::Internal,
            Some("#_parent") => Dest::Parent,
            Some(t) if t.starts_with("#_scxml_") => Dest::Session(t["#_scxml_".len()..].to_owned()),
            Some(t) if self.host_targets.contains(t) => Dest::Host(t.to_owned()),
            Some(t) if t.starts_with("#_") && t.len() > 2 => Dest::Invoked(t[2..].to_owned()),
            Some(t) => {
                // §6.2.4: a target the processor cannot deliver to is an error in the block.
                self.error_sendid = Some(sendid);
                return Err(format!(
                    "<send target=\"{t}\">: no such target (the host declares: {})",
                    self.declared_targets()
                ));
            }
        };
        let kind = if matches!(dest, Dest::Internal) { "internal" } else { "external" };
        // `_event.sendid` carries only an id the author gave; generated ids stay internal.
        // `_event.origin`: where a reply to an event from a session goes.
        let origin = (!matches!(dest, Dest::Internal)).then(|| format!("#_scxml_{}", self.session_id));
        let event = QueuedEvent {
            sendid: spec.id.as_deref().map(str::to_owned),
            origin,
            ..QueuedEvent::new(name, data, kind)
        };
        if delay == Time::ZERO {
            self.deliver(event, dest, &sendid);
        } else {
            self.timer_seq += 1;
            self.timers.insert(
                (self.now.saturating_add(delay), self.timer_seq),
                PendingSend { sendid, event, dest },
            );
        }
        Ok(())
    }

    fn declared_targets(&self) -> String {
        if self.host_targets.is_empty() {
            return "none".into();
        }
        self.host_targets.iter().cloned().collect::<Vec<_>>().join(", ")
    }

    fn send_data(&self, spec: &SendSpec) -> Result<Value, String> {
        self.payload(&spec.payload)
    }

    /// The value of a `<send>`, `<invoke>` or `<donedata>` payload: the `<content>`, or an
    /// object of the namelist and `<param>`s (undefined when there are none).
    pub(super) fn payload(&self, payload: &Payload) -> Result<Value, String> {
        if let Some(content) = &payload.content {
            return self.eval(content);
        }
        let mut map = std::collections::BTreeMap::new();
        for loc in &payload.namelist {
            let expr = loc
                .fields
                .iter()
                .fold(Expr::Var(loc.var.clone()), |e, f| Expr::Field(Box::new(e), f.clone()));
            map.insert(loc.to_string(), self.eval(&expr)?);
        }
        for (name, expr) in &payload.params {
            map.insert(name.to_string(), self.eval(expr)?);
        }
        Ok(if map.is_empty() { Value::Undefined } else { Value::Object(map) })
    }
}
