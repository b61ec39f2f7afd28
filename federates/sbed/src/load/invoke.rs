//! `<invoke>` of SCXML child charts and `<donedata>`: read at load, child charts included, so
//! a broken child fails the parent's load with the child's own file and line.

use std::path::PathBuf;
use std::sync::Arc;

use super::build::{Builder, bad_attr};
use super::xml::Element;
use crate::error::{LoadError, Problem};
use crate::model::{Invoke, InvokeSource, Payload};

/// The invoke types this interpreter runs: SCXML charts only.
const SCXML_TYPES: [&str; 3] = ["http://www.w3.org/TR/scxml/", "http://www.w3.org/TR/scxml", "scxml"];

/// Bound on charts invoking charts by `src` at load (a chart that invokes itself would never
/// finish loading).
pub(super) const MAX_INVOKE_NESTING: usize = 16;

impl Builder<'_> {
    pub(super) fn invoke(&mut self, el: &mut Element) -> Result<Invoke, LoadError> {
        match (el.attr("type"), el.attr("typeexpr")) {
            (Some(_), Some(_)) => return Err(self.err(el.pos, exclusive("type", "typeexpr"))),
            (Some(t), None) if !SCXML_TYPES.contains(&t) => {
                return Err(self.err(
                    el.pos,
                    Problem::Unsupported {
                        element: "invoke".into(),
                        why: format!(
                            "type `{t}`; only SCXML charts (http://www.w3.org/TR/scxml/) can be invoked"
                        ),
                    },
                ));
            }
            (None, Some(_)) => {
                return Err(self.err(
                    el.pos,
                    Problem::Unsupported {
                        element: "invoke".into(),
                        why: "`typeexpr`: only SCXML charts can be invoked; write type or omit it".into(),
                    },
                ));
            }
            _ => {}
        }
        if el.attr("id").is_some() && el.attr("idlocation").is_some() {
            return Err(self.err(el.pos, exclusive("id", "idlocation")));
        }
        let idlocation = el.attr("idlocation").map(|t| self.location(el, "idlocation", t)).transpose()?;
        let autoforward = match el.attr("autoforward") {
            None | Some("false") => false,
            Some("true") => true,
            Some(other) => {
                return Err(
                    self.err(el.pos, bad_attr("invoke", "autoforward", other, "use `true` or `false`"))
                );
            }
        };
        if el.children.iter().filter(|c| c.name == "content").count() > 1 {
            return Err(
                self.err(el.pos, Problem::Inconsistent("<invoke> has more than one <content>".into()))
            );
        }
        let src = el.attr("src").map(str::to_owned);
        let srcexpr = el.attr("srcexpr").map(str::to_owned);
        let (invoke_pos, origin, depth) = (el.pos, self.origin, self.depth);
        let content = el.children.iter_mut().find(|c| c.name == "content");
        let source = match (src.as_deref(), srcexpr.as_deref(), content) {
            (Some(src), None, None) => InvokeSource::Chart(Arc::new(self.child_file(invoke_pos, src)?)),
            (None, Some(t), None) => {
                let at = Element { pos: invoke_pos, ..Element::default() };
                InvokeSource::SrcExpr(self.expr(&at, "srcexpr", t)?)
            }
            (None, None, Some(content)) => {
                match (content.attr("expr").map(str::to_owned), content.children.as_mut_slice()) {
                    (Some(t), []) => InvokeSource::ContentExpr(self.expr(content, "expr", &t)?),
                    (None, [chart]) if chart.name == "scxml" => {
                        InvokeSource::Chart(Arc::new(super::build::build(chart, origin, depth + 1)?))
                    }
                    _ => {
                        return Err(self.err(
                            content.pos,
                            Problem::Inconsistent(
                                "an <invoke>'s <content> holds one <scxml> element or has an `expr`".into(),
                            ),
                        ));
                    }
                }
            }
            _ => {
                return Err(self.err(
                    el.pos,
                    Problem::Inconsistent(
                        "<invoke> needs exactly one of `src`, `srcexpr` or <content>".into(),
                    ),
                ));
            }
        };
        let payload = self.payload(el)?;
        let mut finalize = Vec::new();
        for f in el.children.iter().filter(|c| c.name == "finalize") {
            if !finalize.is_empty() {
                return Err(
                    self.err(f.pos, Problem::Inconsistent("<invoke> has more than one <finalize>".into()))
                );
            }
            finalize = self.block(f)?;
        }
        Ok(Invoke {
            source,
            id: el.attr("id").map(|i| self.sym(i)),
            idlocation,
            autoforward,
            payload,
            finalize,
            pos: el.pos,
        })
    }

    /// `<invoke src="child.scxml">`, relative to this document's directory.
    fn child_file(&self, pos: crate::model::Pos, src: &str) -> Result<crate::Chart, LoadError> {
        if self.depth >= MAX_INVOKE_NESTING {
            return Err(self.err(
                pos,
                bad_attr(
                    "invoke",
                    "src",
                    src,
                    &format!("charts invoke charts more than {MAX_INVOKE_NESTING} deep"),
                ),
            ));
        }
        let rel = src.strip_prefix("file:").unwrap_or(src);
        let base = std::path::Path::new(self.origin).parent().map(PathBuf::from).unwrap_or_default();
        super::load_file_nested(base.join(rel), self.depth + 1)
    }

    /// `<donedata>`: `<content>` or `<param>`s, evaluated when the final state is entered.
    pub(super) fn donedata(&mut self, el: &Element) -> Result<Payload, LoadError> {
        if el.attr("namelist").is_some() {
            return Err(
                self.err(el.pos, bad_attr("donedata", "namelist", "", "<donedata> takes no namelist"))
            );
        }
        self.payload(el)
    }
}

fn exclusive(a: &str, b: &str) -> Problem {
    Problem::Inconsistent(format!("<invoke> may have `{a}` or `{b}`, not both"))
}
