//! Reading one FOM file into an [`ObjectModel`] holding exactly what it declares.
//!
//! The format is sniffed from content, never from the file name or the namespace alone:
//! XML goes to the OMT reader (all three 1516 dialects, per element in either attribute or
//! element style), Lisp-like text to the HLA 1.3 FED reader, and OMT 1.3 DIF `.omt` text is
//! rejected with a message saying what it is.

mod element;
mod fed;
mod items;
mod omt_names;
mod values;
mod xml;

use crate::{FomError, FomErrorKind, Location, ObjectModel};
use std::cell::Cell;
use std::path::Path;
use std::sync::Arc;

/// Deepest element (XML) or list (`.fed`) nesting accepted. The deepest real FOMs nest
/// about a dozen levels; without a bound, a file of a few hundred kilobytes of open tags
/// overflows the stack when its collected tree is dropped, and a deep class chain costs
/// memory quadratic in its depth through the qualified names.
const MAX_NESTING: usize = 256;

/// Parses one FOM module from text; `file` names it in locations and errors.
pub fn parse_str(text: &str, file: &str) -> Result<ObjectModel, FomError> {
    let src = Source::new(text, file);
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let offset = text.len() - body.len();
    let trimmed = body.trim_start();
    let start = offset + (body.len() - trimmed.len());
    if trimmed.starts_with('<') {
        xml::parse(&src)
    } else if trimmed.starts_with("(DIF") || trimmed.starts_with("(ObjectModel") {
        Err(src.error(
            start,
            FomErrorKind::UnsupportedFormat {
                found: "an OMT 1.3 data interchange (.omt) file; convert it to a 1516 XML FOM or use \
                        the HLA 1.3 .fed file"
                    .into(),
            },
        ))
    } else if trimmed.starts_with('(') || trimmed.starts_with(';') {
        fed::parse(&src)
    } else if trimmed.is_empty() {
        Err(src.error(start, FomErrorKind::UnsupportedFormat { found: "an empty file".into() }))
    } else {
        let head: String = trimmed.chars().take(24).collect();
        Err(src.error(
            start,
            FomErrorKind::UnsupportedFormat {
                found: format!("neither XML nor an HLA 1.3 FED file (starts with `{head}`)"),
            },
        ))
    }
}

/// Reads and parses one FOM module file.
pub fn parse_file(path: impl AsRef<Path>) -> Result<ObjectModel, FomError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| {
        FomError::new(
            Location { file: name.as_str().into(), line: 0, column: 0 },
            FomErrorKind::Io { detail: e.to_string() },
        )
    })?;
    match String::from_utf8(bytes) {
        Ok(text) => parse_str(&text, &name),
        Err(e) => {
            // Only UTF-8 FOMs exist in practice; say where the first bad byte is.
            let good = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let src = Source::new(&text, &name);
            Err(src.error(good, FomErrorKind::Io { detail: "file is not valid UTF-8".into() }))
        }
    }
}

/// The text being parsed, with a table of line starts so byte offsets become line:column
/// only when a location is actually recorded.
pub(crate) struct Source<'a> {
    pub text: &'a str,
    pub file: Arc<str>,
    line_starts: Vec<usize>,
    /// Last (offset, line, column) computed: locations arrive almost in document order, so
    /// columns are counted on from there instead of from the line start (a FOM written on
    /// one huge line would otherwise cost quadratic time).
    last: Cell<(usize, u32, u32)>,
}

impl<'a> Source<'a> {
    pub fn new(text: &'a str, file: &str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.bytes().enumerate().filter(|&(_, b)| b == b'\n').map(|(i, _)| i + 1));
        Source { text, file: file.into(), line_starts, last: Cell::new((0, 1, 1)) }
    }

    /// 1-based line and column (in characters) of a byte offset.
    pub fn location(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= offset).max(1);
        let start = self.line_starts.get(line - 1).copied().unwrap_or(0);
        let (last_off, last_line, last_col) = self.last.get();
        let (from, base) =
            if last_line as usize == line && last_off <= offset { (last_off, last_col) } else { (start, 1) };
        let column = base as usize + self.text.get(from..offset).map_or(offset - from, |s| s.chars().count());
        let (line, column) = (line as u32, column as u32);
        self.last.set((offset, line, column));
        Location { file: self.file.clone(), line, column }
    }

    pub fn error(&self, offset: usize, kind: FomErrorKind) -> FomError {
        FomError::new(self.location(offset), kind)
    }
}

/// Collapses every run of whitespace (pretty-print indentation included) into one space.
pub(crate) fn collapse_ws(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for word in s.split_whitespace() {
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(word);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_count_characters_in_any_order() {
        let text = "ab\néé<x>\n<y/>";
        let src = Source::new(text, "f");
        let at = |needle: &str| {
            let l = src.location(text.find(needle).unwrap_or(0));
            (l.line, l.column)
        };
        assert_eq!(at("<y"), (3, 1));
        assert_eq!(at("<x"), (2, 3), "columns count characters, not bytes");
        assert_eq!(at("b"), (1, 2));
        assert_eq!(at(">\n"), (2, 5));
        assert_eq!((src.location(text.len()).line, src.location(0).column), (3, 1));
    }
}
