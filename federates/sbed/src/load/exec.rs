//! Executable content (`<onentry>`, `<onexit>`, transition bodies) → [`Exec`] items.

use super::build::{Builder, bad_attr};
use super::xml::Element;
use crate::Value;
use crate::error::{LoadError, Problem};
use crate::expr::{Expr, Location};
use crate::model::{Attr, Block, Delay, Exec, ExecKind, Foreach, Payload, SendSpec};
use crate::time::parse_delay;

impl Builder<'_> {
    /// Reads the element's children as a block of executable content.
    pub(super) fn block(&mut self, parent: &Element) -> Result<Block, LoadError> {
        // Exact capacity: a big chart has hundreds of thousands of small blocks.
        let mut out = Vec::with_capacity(parent.children.len());
        for child in &parent.children {
            out.push(self.exec(child, &parent.name)?);
        }
        Ok(out)
    }

    fn exec(&mut self, el: &Element, parent: &str) -> Result<Exec, LoadError> {
        let kind = match el.name.as_ref() {
            "raise" => ExecKind::Raise({
                let event = self.required(el, "event")?;
                self.sym(event)
            }),
            "send" => ExecKind::Send(Box::new(self.send(el)?)),
            "cancel" => match self.either(el, "sendid", "sendidexpr")? {
                Some(a) => ExecKind::Cancel(a),
                None => return Err(self.err(el.pos, missing(el, "sendid"))),
            },
            "log" => ExecKind::Log {
                label: el.attr("label").map(|l| self.sym(l)),
                expr: el.attr("expr").map(|t| self.expr(el, "expr", t)).transpose()?,
            },
            "assign" => {
                let loc_text = self.required(el, "location")?;
                let location = self.location(el, "location", loc_text)?;
                let expr = match (el.attr("expr"), el.text.trim()) {
                    (Some(text), "") => self.expr(el, "expr", text)?,
                    (None, text) if !text.is_empty() => self.content_expr(el, text)?,
                    (Some(_), _) => {
                        return Err(self.err(
                            el.pos,
                            Problem::Inconsistent("<assign> has both `expr` and child content".into()),
                        ));
                    }
                    (None, _) => return Err(self.err(el.pos, missing(el, "expr"))),
                };
                ExecKind::Assign { location, expr }
            }
            "if" => self.if_chain(el)?,
            "script" => {
                return Err(self.err(
                    el.pos,
                    Problem::Unsupported {
                        element: "script".into(),
                        why: "the sbed datamodel has no scripting; use <assign> and expressions".into(),
                    },
                ));
            }
            "foreach" => {
                let array = self.required(el, "array")?;
                let array = self.expr(el, "array", array)?;
                let item = self.variable(el, "item")?;
                let index = match el.attr("index") {
                    Some(_) => Some(self.variable(el, "index")?),
                    None => None,
                };
                ExecKind::Foreach(Box::new(Foreach { array, item, index, body: self.block(el)? }))
            }
            other => {
                return Err(
                    self.err(el.pos, Problem::UnexpectedChild { child: other.into(), parent: parent.into() })
                );
            }
        };
        Ok(Exec { pos: el.pos, kind })
    }

    fn if_chain(&mut self, el: &Element) -> Result<ExecKind, LoadError> {
        let first = self.required(el, "cond")?;
        let mut branches = vec![(Some(self.expr(el, "cond", first)?), Vec::new())];
        let mut seen_else = false;
        for child in &el.children {
            match child.name.as_ref() {
                "elseif" | "else" if seen_else => {
                    return Err(self.err(
                        child.pos,
                        Problem::Inconsistent(format!("<{}> after <else> in the same <if>", child.name)),
                    ));
                }
                "elseif" => {
                    let cond = self.required(child, "cond")?;
                    branches.push((Some(self.expr(child, "cond", cond)?), Vec::new()));
                }
                "else" => {
                    seen_else = true;
                    branches.push((None, Vec::new()));
                }
                _ => {
                    let item = self.exec(child, "if")?;
                    if let Some((_, block)) = branches.last_mut() {
                        block.push(item);
                    }
                }
            }
        }
        Ok(ExecKind::If(branches))
    }

    fn send(&mut self, el: &Element) -> Result<SendSpec, LoadError> {
        let event = self.either(el, "event", "eventexpr")?;
        let target = self.either(el, "target", "targetexpr")?;
        let kind = self.either(el, "type", "typeexpr")?;
        if el.attr("id").is_some() && el.attr("idlocation").is_some() {
            return Err(self.err(el.pos, exclusive("send", "id", "idlocation")));
        }
        let idlocation =
            el.attr("idlocation").map(|t| self.location(el, "idlocation", t)).transpose()?.map(Box::new);
        let delay = match self.either(el, "delay", "delayexpr")? {
            None => None,
            Some(Attr::Expr(e)) => Some(Delay::Expr(e)),
            Some(Attr::Static(text)) => Some(Delay::Static(parse_delay(&text).map_err(|why| {
                self.err(
                    el.pos,
                    Problem::BadAttr {
                        element: "send".into(),
                        attr: "delay".into(),
                        value: text.to_string(),
                        why,
                    },
                )
            })?)),
        }
        .map(Box::new);
        let payload = self.payload(el)?;
        if event.is_none() && payload.content.is_none() {
            return Err(self.err(el.pos, missing(el, "event")));
        }
        let kind = kind.map(Box::new);
        Ok(SendSpec {
            event,
            target,
            kind,
            id: el.attr("id").map(|i| self.sym(i)),
            idlocation,
            delay,
            payload,
        })
    }

    /// `<foreach item>` / `index`: a plain variable name (declared on first use if need be).
    fn variable(&mut self, el: &Element, attr: &str) -> Result<Location, LoadError> {
        let text = self.required(el, attr)?;
        let loc = self.location(el, attr, text)?;
        if !loc.fields.is_empty() {
            return Err(self.err(el.pos, bad_attr(&el.name, attr, text, "must be a variable name")));
        }
        Ok(loc)
    }

    /// The `namelist`, `<param>`s and `<content>` of a `<send>`, `<invoke>` or `<donedata>`.
    /// Other children are left to the caller (an `<invoke>`'s `<finalize>`).
    pub(super) fn payload(&mut self, el: &Element) -> Result<Payload, LoadError> {
        let mut namelist = Vec::new();
        for name in el.attr("namelist").unwrap_or("").split_whitespace() {
            namelist.push(self.location(el, "namelist", name)?);
        }
        let mut params = Vec::new();
        let mut content = None;
        for child in &el.children {
            match child.name.as_ref() {
                "param" => {
                    let name = self.required(child, "name")?;
                    let name = self.sym(name);
                    let expr = match (child.attr("expr"), child.attr("location")) {
                        (Some(t), None) => self.expr(child, "expr", t)?,
                        (None, Some(t)) => self.expr(child, "location", t)?,
                        (Some(_), Some(_)) => {
                            return Err(self.err(child.pos, exclusive("param", "expr", "location")));
                        }
                        (None, None) => return Err(self.err(child.pos, missing(child, "expr"))),
                    };
                    params.push((name, expr));
                }
                "content" if el.name == "invoke" => {}
                "content" => {
                    if content.is_some() {
                        return Err(self.err(
                            child.pos,
                            Problem::Inconsistent(format!("<{}> has more than one <content>", el.name)),
                        ));
                    }
                    content = Some(match child.attr("expr") {
                        Some(t) => self.expr(child, "expr", t)?,
                        None => content_literal(&child.text),
                    });
                }
                "finalize" if el.name == "invoke" => {}
                other => {
                    return Err(self.err(
                        child.pos,
                        Problem::UnexpectedChild { child: other.into(), parent: el.name.to_string() },
                    ));
                }
            }
        }
        if content.is_some() && !(params.is_empty() && namelist.is_empty()) {
            return Err(self.err(
                el.pos,
                Problem::Inconsistent(format!(
                    "<{}> may have <content> or namelist/<param>, not both",
                    el.name
                )),
            ));
        }
        params.shrink_to_fit();
        namelist.shrink_to_fit();
        Ok(Payload { params, namelist, content })
    }

    /// `name="literal"` or `nameexpr="expression"`, never both.
    fn either(&mut self, el: &Element, name: &str, expr_name: &str) -> Result<Option<Attr>, LoadError> {
        match (el.attr(name), el.attr(expr_name)) {
            (Some(_), Some(_)) => Err(self.err(el.pos, exclusive(&el.name, name, expr_name))),
            (Some(v), None) => Ok(Some(Attr::Static(self.sym(v)))),
            (None, Some(t)) => Ok(Some(Attr::Expr(self.expr(el, expr_name, t)?))),
            (None, None) => Ok(None),
        }
    }
}

/// Inline `<content>` is data, never an expression: JSON if it parses as JSON, otherwise the
/// space-normalised text (SCXML B.2, the ECMAScript datamodel's rule for content).
pub(super) fn content_literal(text: &str) -> Expr {
    match serde_json::from_str::<serde_json::Value>(text) {
        Ok(json) => Expr::Literal(Value::from_json(&json)),
        Err(_) => Expr::Literal(Value::String(text.split_whitespace().collect::<Vec<_>>().join(" "))),
    }
}

fn missing(el: &Element, attr: &str) -> Problem {
    Problem::MissingAttr { element: el.name.to_string(), attr: attr.into() }
}

fn exclusive(element: &str, a: &str, b: &str) -> Problem {
    Problem::Inconsistent(format!("<{element}> may have `{a}` or `{b}`, not both"))
}
