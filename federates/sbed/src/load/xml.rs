//! A minimal element tree over quick-xml, keeping the source position of every element.

use std::borrow::Cow;

use quick_xml::NsReader;
use quick_xml::events::{BytesStart, Event};
use quick_xml::name::{Namespace, ResolveResult};

use crate::error::Problem;
use crate::model::Pos;

/// One element, borrowing attribute names and values from the document where no entity had to
/// be replaced: a big chart's tree must stay a small multiple of its text.
#[derive(Debug, Default)]
pub(crate) struct Element<'a> {
    /// Local name for elements in the SCXML namespace, whatever prefix they were written with
    /// (`<ns0:scxml>` is `scxml`); any other prefixed name is kept as written (`conf:pass`).
    pub(crate) name: Cow<'a, str>,
    pub(crate) attrs: Vec<(Cow<'a, str>, Cow<'a, str>)>,
    pub(crate) children: Vec<Element<'a>>,
    /// Concatenated character data directly inside this element.
    pub(crate) text: String,
    pub(crate) pos: Pos,
}

impl Element<'_> {
    pub(crate) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == name).map(|(_, v)| v.as_ref())
    }
}

/// Converts byte offsets to 1-based line/column.
pub(crate) struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> LineIndex {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }
    pub(crate) fn pos(&self, text: &str, offset: usize) -> Pos {
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts.get(line.saturating_sub(1)).copied().unwrap_or(0);
        let col = text.get(start..offset.min(text.len())).map_or(1, |s| s.chars().count() + 1);
        // Saturating: positions past u32 only ever feed error messages.
        let narrow = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        Pos { line: narrow(line.max(1)), col: narrow(col) }
    }
}

/// The SCXML namespace: a prefix bound to it names SCXML elements.
const SCXML_NS: &[u8] = b"http://www.w3.org/2005/07/scxml";

fn start_element<'a>(
    text: &'a str,
    reader: &NsReader<&[u8]>,
    e: &BytesStart<'a>,
    pos: Pos,
) -> Result<Element<'a>, (Pos, Problem)> {
    let name = match reader.resolve_element(e.name()) {
        (ResolveResult::Bound(Namespace(ns)), local) if ns == SCXML_NS => borrowed(text, local.into_inner()),
        _ => borrowed(text, e.name().into_inner()),
    };
    let mut attrs = Vec::new();
    for attr in e.attributes() {
        let attr = attr.map_err(|err| (pos, Problem::Xml(format!("bad attribute in <{name}>: {err}"))))?;
        let key = borrowed(text, attr.key.as_ref());
        if key == "xmlns" || key.starts_with("xmlns:") {
            continue;
        }
        let value = attr
            .unescape_value()
            .map_err(|err| (pos, Problem::Xml(format!("bad value of `{key}` in <{name}>: {err}"))))?;
        let value = match value {
            Cow::Borrowed(v) => borrowed(text, v.as_bytes()),
            Cow::Owned(v) => Cow::Owned(v),
        };
        attrs.push((key, value));
    }
    attrs.shrink_to_fit();
    Ok(Element { name, attrs, children: Vec::new(), text: String::new(), pos })
}

/// `bytes`, a slice of the document `text` the reader handed out, as a `&str` of the document's
/// lifetime (the reader's slices only live as long as its event); a copy if it is not one.
fn borrowed<'a>(text: &'a str, bytes: &[u8]) -> Cow<'a, str> {
    let start = (bytes.as_ptr() as usize).wrapping_sub(text.as_ptr() as usize);
    match text.get(start..start.wrapping_add(bytes.len())) {
        Some(s) if s.as_bytes().as_ptr() == bytes.as_ptr() => Cow::Borrowed(s),
        _ => Cow::Owned(String::from_utf8_lossy(bytes).into_owned()),
    }
}

fn named_entity(name: &str) -> Option<char> {
    Some(match name {
        "lt" => '<',
        "gt" => '>',
        "amp" => '&',
        "quot" => '"',
        "apos" => '\'',
        _ => return None,
    })
}

/// Nesting bound: the tree is built and dropped recursively, so depth must stay modest.
const MAX_NESTING: usize = 256;

/// Parses the whole document into its root element.
pub(crate) fn parse(text: &str) -> Result<Element<'_>, (Pos, Problem)> {
    let lines = LineIndex::new(text);
    let mut reader = NsReader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let before = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|err| {
            (lines.pos(text, reader.error_position() as usize), Problem::Xml(err.to_string()))
        })?;
        // For tags `before` may sit on whitespace preceding the `<`; point at the `<` itself.
        let is_tag = matches!(event, Event::Start(_) | Event::Empty(_) | Event::End(_));
        let tag_at = if is_tag {
            text.get(before..).and_then(|rest| rest.find('<')).map_or(before, |d| before + d)
        } else {
            before
        };
        let pos = lines.pos(text, tag_at);
        match event {
            Event::Start(e) => {
                if stack.len() >= MAX_NESTING {
                    return Err((pos, Problem::Xml(format!("elements nested more than {MAX_NESTING} deep"))));
                }
                stack.push(start_element(text, &reader, &e, pos)?);
            }
            Event::Empty(e) => {
                let el = start_element(text, &reader, &e, pos)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => return Err((pos, Problem::Xml("more than one root element".into()))),
                }
            }
            Event::End(_) => {
                let Some(mut el) = stack.pop() else {
                    return Err((pos, Problem::Xml("unexpected end tag".into())));
                };
                el.children.shrink_to_fit();
                match stack.last_mut() {
                    Some(parent) => parent.children.push(el),
                    None if root.is_none() => root = Some(el),
                    None => return Err((pos, Problem::Xml("more than one root element".into()))),
                }
            }
            Event::Text(t) => {
                let raw = t.decode().map_err(|err| (pos, Problem::Xml(err.to_string())))?;
                match stack.last_mut() {
                    // Whitespace before any text (indentation between child elements) is not
                    // kept: every consumer of text trims it, and most elements have none.
                    Some(el) if el.text.is_empty() && raw.trim().is_empty() => {}
                    Some(el) => el.text.push_str(&raw),
                    None if raw.trim().is_empty() => {}
                    None => return Err((pos, Problem::Xml("text outside the root element".into()))),
                }
            }
            Event::CData(t) => {
                let raw = t.decode().map_err(|err| (pos, Problem::Xml(err.to_string())))?;
                if let Some(el) = stack.last_mut() {
                    el.text.push_str(&raw);
                }
            }
            Event::GeneralRef(r) => {
                let ch = if r.is_char_ref() {
                    r.resolve_char_ref().map_err(|err| (pos, Problem::Xml(err.to_string())))?
                } else {
                    let name = r.decode().map_err(|err| (pos, Problem::Xml(err.to_string())))?;
                    named_entity(&name)
                };
                let Some(ch) = ch else {
                    return Err((pos, Problem::Xml("unknown entity reference".into())));
                };
                if let Some(el) = stack.last_mut() {
                    el.text.push(ch);
                }
            }
            Event::Eof => break,
            Event::Comment(_) | Event::Decl(_) | Event::PI(_) | Event::DocType(_) => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err((open.pos, Problem::Xml(format!("<{}> is never closed", open.name))));
    }
    root.ok_or((Pos { line: 1, col: 1 }, Problem::Xml("the document has no root element".into())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_and_errors() {
        let doc = "<a>\n  <b x='1'/>\n  <c>t&amp;u</c>\n</a>";
        let root = parse(doc).unwrap();
        assert_eq!(root.children[0].pos, Pos { line: 2, col: 3 });
        assert_eq!(root.children[1].text, "t&u");
        let (pos, problem) = parse("<a>\n<b>\n</a>").unwrap_err();
        assert!(matches!(problem, Problem::Xml(_)));
        assert_eq!(pos.line, 3);
        assert!(parse("<a>").is_err());
        let deep = format!("{}{}", "<s>".repeat(5000), "</s>".repeat(5000));
        assert!(matches!(parse(&deep), Err((_, Problem::Xml(m))) if m.contains("nested")));
    }
}
