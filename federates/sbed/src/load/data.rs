//! `<datamodel>` / `<data>`: initial values from `expr`, `src` or inline content.

use std::path::PathBuf;

use super::build::Builder;
use super::build::bad_attr;
use super::xml::Element;
use crate::error::{LoadError, Problem};
use crate::expr::Expr;
use crate::model::{DataDecl, DataInit};

impl Builder<'_> {
    pub(super) fn datamodel(&mut self, el: &Element) -> Result<Vec<DataDecl>, LoadError> {
        let mut out = Vec::new();
        for d in &el.children {
            if d.name != "data" {
                return Err(self.err(
                    d.pos,
                    Problem::UnexpectedChild { child: d.name.to_string(), parent: "datamodel".into() },
                ));
            }
            let id = self.required(d, "id")?;
            let id = self.sym(id);
            let body = d.text.trim();
            let init = match (d.attr("expr"), d.attr("src"), body.is_empty()) {
                (Some(text), None, true) => DataInit::Expr(self.expr(d, "expr", text)?),
                (None, Some(src), true) => DataInit::Expr(self.data_src(d, src)?),
                (None, None, false) => DataInit::Expr(self.content_expr(d, body)?),
                (None, None, true) => DataInit::Undefined,
                _ => {
                    return Err(self.err(
                        d.pos,
                        Problem::Inconsistent("<data> takes at most one of `expr`, `src` or content".into()),
                    ));
                }
            };
            if let DataInit::Expr(Expr::Literal(v)) = init {
                out.push(DataDecl { id, init: DataInit::Value(v), pos: d.pos });
            } else {
                out.push(DataDecl { id, init, pos: d.pos });
            }
        }
        Ok(out)
    }

    /// `<data src="file:x.txt">`: read at load, relative to the document's directory.
    fn data_src(&mut self, el: &Element, src: &str) -> Result<Expr, LoadError> {
        let rel = src.strip_prefix("file:").unwrap_or(src);
        let base = std::path::Path::new(self.origin).parent().map(PathBuf::from).unwrap_or_default();
        let path = base.join(rel);
        let text = std::fs::read_to_string(&path).map_err(|e| {
            self.err(el.pos, bad_attr("data", "src", src, &format!("cannot read {}: {e}", path.display())))
        })?;
        self.content_expr(el, text.trim())
    }
}
