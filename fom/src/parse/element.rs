//! A small owned XML element: what the streaming reader collects for one leaf-level OMT item
//! (an attribute, a datatype, a dimension...). Class trees are never collected this way.

use super::collapse_ws;

#[derive(Debug, Default)]
pub(crate) struct Element {
    /// Local name (namespace prefix dropped).
    pub name: String,
    /// Byte offset of the `<` that opened it.
    pub offset: usize,
    pub attrs: Vec<(String, String)>,
    pub text: String,
    pub children: Vec<Element>,
}

impl Element {
    /// The value of `key`, from an XML attribute (1516-2000 style) or else the first child
    /// element of that name (1516-2010/2025 style), trimmed. Files mix both, so both count.
    pub fn value(&self, key: &str) -> Option<&str> {
        if let Some((_, v)) = self.attrs.iter().find(|(k, _)| k == key) {
            return Some(v.trim());
        }
        self.child(key).map(|c| c.text.trim())
    }

    /// Like [`Element::value`], but whitespace runs collapsed (semantics, descriptions).
    pub fn prose(&self, key: &str) -> String {
        self.value(key).map(collapse_ws).unwrap_or_default()
    }

    /// Every value of a repeatable `key`: child elements in order, then the attribute.
    pub fn values<'a>(&'a self, key: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.children(key)
            .map(|c| c.text.trim())
            .chain(self.attrs.iter().filter(move |(k, _)| k == key).map(|(_, v)| v.trim()))
    }

    pub fn child(&self, key: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == key)
    }

    pub fn children<'a>(&'a self, key: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == key)
    }

    pub fn has_attr(&self, key: &str) -> bool {
        self.attrs.iter().any(|(k, _)| k == key)
    }
}
