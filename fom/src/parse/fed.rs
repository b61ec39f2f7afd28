//! HLA 1.3 `.fed` files: Lisp-like lists, `;;` comments, keywords in any case. There are no
//! datatypes (every datatype is ""); routing spaces become dimensions; `reliable` /
//! `best_effort` become HLAreliable / HLAbestEffort.

use super::{MAX_NESTING, Source};
use crate::*;

enum Item {
    Atom(String, usize),
    List(List),
}

struct List {
    head: String,
    offset: usize,
    items: Vec<Item>,
}

fn syntax(src: &Source, offset: usize, detail: String) -> FomError {
    src.error(offset, FomErrorKind::FedSyntax { detail })
}

/// Reads the text into lists; every list must begin with a keyword.
fn read(src: &Source) -> Result<Vec<List>, FomError> {
    let text = src.text;
    let bytes = text.as_bytes();
    let mut stack: Vec<List> = Vec::new();
    let mut top = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        match c {
            b';' => {
                if bytes.get(i + 1) != Some(&b';') {
                    return Err(syntax(src, i, "a comment must start with `;;`".into()));
                }
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'(' => {
                let open = i;
                i += 1;
                while i < bytes.len() && bytes[i].is_ascii_whitespace() {
                    i += 1;
                }
                let (head, next) = atom(text, i);
                if head.is_empty() {
                    return Err(syntax(src, open, "expected a keyword after `(`".into()));
                }
                if stack.len() >= MAX_NESTING {
                    return Err(src.error(open, FomErrorKind::TooDeep { limit: MAX_NESTING }));
                }
                stack.push(List { head, offset: open, items: Vec::new() });
                i = next;
                continue;
            }
            b')' => {
                let Some(done) = stack.pop() else {
                    return Err(syntax(src, i, "unbalanced parentheses: `)` closes nothing".into()));
                };
                match stack.last_mut() {
                    Some(parent) => parent.items.push(Item::List(done)),
                    None => top.push(done),
                }
            }
            c if c.is_ascii_whitespace() => {}
            _ => {
                let start = i;
                let (word, next) = atom(text, i);
                match stack.last_mut() {
                    Some(parent) if !word.is_empty() => parent.items.push(Item::Atom(word, start)),
                    _ => {
                        return Err(syntax(src, start, format!("unexpected text `{word}` outside any list")));
                    }
                }
                i = next.max(i + 1);
                continue;
            }
        }
        i += 1;
    }
    if let Some(open) = stack.last() {
        let at = src.location(open.offset);
        return Err(syntax(
            src,
            text.len(),
            format!("unbalanced parentheses: `({}` opened at line {} is never closed", open.head, at.line),
        ));
    }
    Ok(top)
}

/// One atom starting at `i`: a bare word or a `"quoted string"` (quotes dropped).
fn atom(text: &str, i: usize) -> (String, usize) {
    let rest = text.get(i..).unwrap_or_default();
    if let Some(q) = rest.strip_prefix('"') {
        let len = q.find('"').unwrap_or(q.len());
        return (q[..len].to_string(), i + 1 + len + 1);
    }
    let len =
        rest.find(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ';').unwrap_or(rest.len());
    (rest[..len].to_string(), i + len)
}

fn is(head: &str, kw: &str) -> bool {
    head.eq_ignore_ascii_case(kw)
}

/// An atom and its byte offset.
type Word<'l> = (&'l str, usize);

struct Fed<'s, 'a> {
    src: &'s Source<'a>,
    model: ObjectModel,
    /// Routing space name -> its dimension names.
    spaces: Vec<(String, Vec<String>)>,
}

pub(crate) fn parse(src: &Source) -> Result<ObjectModel, FomError> {
    let top = read(src)?;
    let mut lists = top.into_iter();
    let fed = match lists.next() {
        Some(l) if is(&l.head, "FED") => l,
        Some(l) => return Err(syntax(src, l.offset, format!("expected `(FED`, found `({}`", l.head))),
        None => return Err(syntax(src, 0, "no `(FED ...)` list in the file".into())),
    };
    if let Some(extra) = lists.next() {
        return Err(syntax(
            src,
            extra.offset,
            format!("unexpected `({}` after the `(FED ...)` list", extra.head),
        ));
    }
    let mut f = Fed { src, model: ObjectModel::empty(Dialect::Hla13Fed), spaces: Vec::new() };
    f.model.sources.push(src.file.clone());
    // Spaces first: attributes refer to them wherever the list appears.
    for item in &fed.items {
        if let Item::List(l) = item
            && is(&l.head, "spaces")
        {
            f.spaces(l)?;
        }
    }
    for item in &fed.items {
        match item {
            Item::Atom(word, at) => {
                return Err(syntax(src, *at, format!("unexpected text `{word}` in `(FED`")));
            }
            Item::List(l) if is(&l.head, "Federation") => {
                f.model.identification.name = first_atom(l).unwrap_or_default();
                f.model.identification.model_type = "FOM".into();
            }
            Item::List(l) if is(&l.head, "FEDversion") => {
                f.model.identification.version = first_atom(l).unwrap_or_default();
            }
            Item::List(l) if is(&l.head, "objects") => {
                for c in lists_of(l, src, "class")? {
                    f.object_class(c, None)?;
                }
            }
            Item::List(l) if is(&l.head, "interactions") => {
                for c in lists_of(l, src, "class")? {
                    f.interaction_class(c, None)?;
                }
            }
            // spaces (done above), Federate and vendor extensions carry nothing the model holds.
            Item::List(_) => {}
        }
    }
    f.model.reindex();
    Ok(f.model)
}

fn first_atom(l: &List) -> Option<String> {
    l.items.iter().find_map(|i| match i {
        Item::Atom(a, _) => Some(a.clone()),
        Item::List(_) => None,
    })
}

/// The sub-lists of `l`, each required to have the keyword `kw`.
fn lists_of<'l>(l: &'l List, src: &Source, kw: &str) -> Result<Vec<&'l List>, FomError> {
    l.items
        .iter()
        .map(|i| match i {
            Item::List(c) if is(&c.head, kw) => Ok(c),
            Item::List(c) => {
                Err(syntax(src, c.offset, format!("expected `({kw}` in `({}`, found `({}`", l.head, c.head)))
            }
            Item::Atom(a, at) => Err(syntax(src, *at, format!("unexpected text `{a}` in `({}`", l.head))),
        })
        .collect()
}

impl Fed<'_, '_> {
    fn spaces(&mut self, l: &List) -> Result<(), FomError> {
        for s in lists_of(l, self.src, "space")? {
            let name = first_atom(s).unwrap_or_default();
            let mut dims = Vec::new();
            for item in &s.items {
                if let Item::List(d) = item
                    && is(&d.head, "dimension")
                {
                    let dname = first_atom(d).unwrap_or_default();
                    self.model.dimensions.push(Dimension {
                        name: dname.clone(),
                        datatype: String::new(),
                        upper_bound: None,
                        normalization: String::new(),
                        value: String::new(),
                        location: self.src.location(d.offset),
                    });
                    dims.push(dname);
                }
            }
            self.spaces.push((name, dims));
        }
        Ok(())
    }

    fn name<'l>(&self, l: &'l List) -> Result<(String, Vec<Word<'l>>), FomError> {
        let atoms: Vec<Word> = l
            .items
            .iter()
            .filter_map(|i| match i {
                Item::Atom(a, at) => Some((a.as_str(), *at)),
                Item::List(_) => None,
            })
            .collect();
        match atoms.split_first() {
            Some((n, rest)) => Ok((n.0.to_string(), rest.to_vec())),
            None => Err(self
                .src
                .error(l.offset, FomErrorKind::Missing { element: l.head.clone(), field: "name".into() })),
        }
    }

    fn transport(&self, word: &str, at: usize) -> Result<String, FomError> {
        match word.to_ascii_lowercase().as_str() {
            "reliable" => Ok("HLAreliable".into()),
            "best_effort" | "besteffort" => Ok("HLAbestEffort".into()),
            _ => Err(self.src.error(
                at,
                FomErrorKind::BadValue {
                    field: "transport".into(),
                    value: word.into(),
                    expected: "reliable or best_effort",
                },
            )),
        }
    }

    fn order(&self, word: &str, at: usize) -> Result<Order, FomError> {
        match word.to_ascii_lowercase().as_str() {
            "timestamp" => Ok(Order::TimeStamp),
            "receive" => Ok(Order::Receive),
            _ => Err(self.src.error(
                at,
                FomErrorKind::BadValue {
                    field: "order".into(),
                    value: word.into(),
                    expected: "timestamp or receive",
                },
            )),
        }
    }

    /// `transport order [space]` after a name: the optional space must be declared.
    fn delivery(&self, l: &List, props: &[Word]) -> Result<(String, Order, Vec<String>), FomError> {
        let (transport, order) = match props {
            [] => ("HLAreliable".to_string(), Order::Receive),
            [(t, ta), (o, oa), ..] => (self.transport(t, *ta)?, self.order(o, *oa)?),
            [(_, at)] => {
                return Err(self
                    .src
                    .error(*at, FomErrorKind::Missing { element: l.head.clone(), field: "order".into() }));
            }
        };
        let dims = match props.get(2) {
            Some((space, at)) => match self.spaces.iter().find(|(n, _)| n == space) {
                Some((_, dims)) => dims.clone(),
                None => {
                    return Err(self.src.error(
                        *at,
                        FomErrorKind::Undefined { what: "routing space", name: space.to_string() },
                    ));
                }
            },
            None => Vec::new(),
        };
        if let Some((extra, at)) = props.get(3) {
            return Err(syntax(self.src, *at, format!("unexpected `{extra}` in `({}`", l.head)));
        }
        Ok((transport, order, dims))
    }

    fn object_class(&mut self, l: &List, parent: Option<usize>) -> Result<(), FomError> {
        let (name, _) = self.name(l)?;
        let qualified_name = match parent.and_then(|p| self.model.object_classes.get(p)) {
            Some(p) => format!("{}.{name}", p.qualified_name),
            None => name.clone(),
        };
        let mut attributes = Vec::new();
        for item in &l.items {
            if let Item::List(a) = item
                && is(&a.head, "attribute")
            {
                let (aname, props) = self.name(a)?;
                let (transportation, order, dimensions) = self.delivery(a, &props)?;
                attributes.push(Attribute {
                    name: aname,
                    datatype: String::new(),
                    update_type: UpdateType::NA,
                    update_condition: String::new(),
                    ownership: String::new(),
                    sharing: Sharing::PublishSubscribe,
                    transportation,
                    order,
                    dimensions,
                    semantics: String::new(),
                    location: self.src.location(a.offset),
                });
            }
        }
        self.model.object_classes.push(ObjectClass {
            name,
            qualified_name,
            parent,
            sharing: Sharing::PublishSubscribe,
            semantics: String::new(),
            attributes,
            location: self.src.location(l.offset),
        });
        let me = self.model.object_classes.len() - 1;
        for item in &l.items {
            if let Item::List(c) = item
                && is(&c.head, "class")
            {
                self.object_class(c, Some(me))?;
            }
        }
        Ok(())
    }

    fn interaction_class(&mut self, l: &List, parent: Option<usize>) -> Result<(), FomError> {
        let (name, props) = self.name(l)?;
        let (transportation, order, dimensions) = self.delivery(l, &props)?;
        let qualified_name = match parent.and_then(|p| self.model.interaction_classes.get(p)) {
            Some(p) => format!("{}.{name}", p.qualified_name),
            None => name.clone(),
        };
        let parameters = l
            .items
            .iter()
            .filter_map(|i| match i {
                Item::List(p) if is(&p.head, "parameter") => Some(p),
                _ => None,
            })
            .map(|p| {
                let (pname, _) = self.name(p)?;
                Ok(Parameter {
                    name: pname,
                    datatype: String::new(),
                    semantics: String::new(),
                    location: self.src.location(p.offset),
                })
            })
            .collect::<Result<Vec<_>, FomError>>()?;
        self.model.interaction_classes.push(InteractionClass {
            name,
            qualified_name,
            parent,
            sharing: Sharing::PublishSubscribe,
            transportation,
            order,
            dimensions,
            semantics: String::new(),
            parameters,
            location: self.src.location(l.offset),
        });
        let me = self.model.interaction_classes.len() - 1;
        for item in &l.items {
            if let Item::List(c) = item
                && is(&c.head, "class")
            {
                self.interaction_class(c, Some(me))?;
            }
        }
        Ok(())
    }
}
