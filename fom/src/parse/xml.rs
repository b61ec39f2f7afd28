//! The streaming OMT XML reader: one pass over quick-xml events with a stack of open
//! elements. Containers (the model root, class trees, datatype tables) are handled as they
//! stream; only leaf-level items (an attribute, a datatype, ...) are collected as small
//! [`Element`]s and converted when they close, so no DOM of the document is ever built.

use super::element::Element;
use super::{MAX_NESTING, Source, collapse_ws, items, omt_names};
use crate::merge::{same_attribute, same_datatype};
use crate::*;
use quick_xml::Reader;
use quick_xml::errors::{Error as XmlError, IllFormedError};
use quick_xml::events::{BytesStart, Event};
use std::collections::HashMap;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Ctx {
    Root,
    Objects,
    ObjectClass(usize),
    Interactions,
    InteractionClass(usize),
    DataTypes,
    Table,
    Dimensions,
    Transportations,
    Synchronizations,
    Notes,
    /// Building an [`Element`] for a leaf-level item.
    Collect,
    /// A subtree this reader does not need (tags, switches, updateRates...).
    Skip,
}

struct Frame {
    name: String,
    offset: usize,
    ctx: Ctx,
    el: Option<Element>,
}

struct Parser<'s, 'a> {
    src: &'s Source<'a>,
    model: ObjectModel,
    stack: Vec<Frame>,
    seen_root: bool,
    /// Root had neither a namespace nor a DTDversion: the dialect is decided by content.
    dialect_open: bool,
    attr_style_seen: bool,
    datatype_names: HashMap<String, usize>,
    /// Prefixes the root binds to an IEEE 1516 namespace; elements under other prefixes
    /// belong to someone else's schema and are not checked against the OMT's names.
    omt_prefixes: Vec<String>,
}

const DATATYPE_ELEMENTS: &[&str] =
    &["basicData", "simpleData", "enumeratedData", "arrayData", "fixedRecordData", "variantRecordData"];

pub(crate) fn parse(src: &Source) -> Result<ObjectModel, FomError> {
    // A byte-order mark (Windows editors write one) is not markup: start the reader after
    // it and add its length back to every offset, so locations count from the file's start.
    let base = if src.text.starts_with('\u{feff}') { '\u{feff}'.len_utf8() } else { 0 };
    let mut reader = Reader::from_str(src.text.get(base..).unwrap_or_default());
    reader.config_mut().check_end_names = true;
    let mut p = Parser {
        src,
        model: ObjectModel::empty(Dialect::Ieee1516_2010),
        stack: Vec::new(),
        seen_root: false,
        dialect_open: false,
        attr_style_seen: false,
        datatype_names: HashMap::new(),
        omt_prefixes: Vec::new(),
    };
    p.model.sources.push(src.file.clone());
    // A content error is held back while the rest is checked for well-formedness: a file
    // that is not XML at all should be reported as such, at the place it breaks.
    let mut held: Option<FomError> = None;
    loop {
        let pos = base + reader.buffer_position() as usize;
        let ev = match reader.read_event() {
            Ok(ev) => ev,
            Err(e) => return Err(xml_error(src, &reader, base, e)),
        };
        let end = base + reader.buffer_position() as usize;
        if matches!(ev, Event::Eof) {
            break;
        }
        if held.is_some() {
            continue;
        }
        match p.event(ev, pos, end) {
            Ok(()) => {}
            Err(e) if matches!(e.kind, FomErrorKind::NotWellFormed { .. }) => return Err(e),
            Err(e) => held = Some(e),
        }
    }
    if let Some(e) = held {
        return Err(e);
    }
    p.check_closed()?;
    if !p.seen_root {
        return Err(src.error(
            0,
            FomErrorKind::UnsupportedFormat { found: "an XML document without a root element".into() },
        ));
    }
    Ok(p.finish())
}

impl Parser<'_, '_> {
    fn event(&mut self, ev: Event, pos: usize, end: usize) -> Result<(), FomError> {
        let p = self;
        let src = p.src;
        match ev {
            Event::Start(e) => p.start(&e, pos, end)?,
            Event::Empty(e) => {
                p.start(&e, pos, end)?;
                p.end()?;
            }
            Event::End(_) => p.end()?,
            Event::Text(t) if p.collecting() => {
                let s = t.decode().map_err(|e| not_well_formed(src, pos, e.to_string()))?;
                p.push_text(&s);
            }
            Event::CData(t) if p.collecting() => {
                let s = t.decode().map_err(|e| not_well_formed(src, pos, e.to_string()))?;
                p.push_text(&s);
            }
            Event::GeneralRef(r) if p.collecting() => {
                {
                    let c = match r.resolve_char_ref() {
                        Ok(Some(c)) => Some(c),
                        Ok(None) => match r.decode().as_deref() {
                            Ok("lt") => Some('<'),
                            Ok("gt") => Some('>'),
                            Ok("amp") => Some('&'),
                            Ok("apos") => Some('\''),
                            Ok("quot") => Some('"'),
                            _ => None,
                        },
                        Err(e) => return Err(not_well_formed(src, pos, e.to_string())),
                    };
                    match c {
                        Some(c) => p.push_text(c.encode_utf8(&mut [0; 4])),
                        // An entity only a DTD could define: keep it visible rather than lose it.
                        None => p.push_text(src.text.get(pos..end).unwrap_or_default()),
                    }
                }
            }
            Event::Eof => {}
            _ => {}
        }
        Ok(())
    }

    fn check_closed(&self) -> Result<(), FomError> {
        match self.stack.last() {
            Some(open) => {
                let at = self.src.location(open.offset);
                Err(not_well_formed(
                    self.src,
                    self.src.text.len(),
                    format!(
                        "unexpected end of file: <{}> opened at line {} is never closed",
                        open.name, at.line
                    ),
                ))
            }
            None => Ok(()),
        }
    }
}

fn not_well_formed(src: &Source, offset: usize, detail: String) -> FomError {
    src.error(offset, FomErrorKind::NotWellFormed { detail })
}

fn xml_error(src: &Source, reader: &Reader<&[u8]>, base: usize, e: XmlError) -> FomError {
    let at = base + reader.error_position() as usize;
    let detail = match e {
        XmlError::IllFormed(IllFormedError::MismatchedEndTag { expected, found }) => {
            format!("expected </{expected}>, found </{found}>")
        }
        XmlError::IllFormed(IllFormedError::UnmatchedEndTag(name)) => {
            format!("</{name}> closes an element that was never opened")
        }
        other => other.to_string(),
    };
    not_well_formed(src, at, detail)
}

impl Parser<'_, '_> {
    fn collecting(&self) -> bool {
        self.stack.last().is_some_and(|f| f.ctx == Ctx::Collect)
    }

    fn push_text(&mut self, s: &str) {
        if let Some(Frame { el: Some(el), .. }) = self.stack.last_mut() {
            el.text.push_str(s);
        }
    }

    fn attrs(&self, e: &BytesStart, pos: usize, end: usize) -> Result<Vec<(String, String)>, FomError> {
        // A `<` inside a start tag means its `>` is missing (thesis Fig. 5.6): point at the
        // end of what came before, which is the line that lost its `>`.
        if let Some(raw) = self.src.text.get(pos + 1..end.saturating_sub(1))
            && let Some(lt) = raw.find('<')
        {
            let before = raw[..lt].trim_end();
            let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
            let next: String = raw[lt..].chars().take_while(|c| !c.is_whitespace() && *c != '>').collect();
            return Err(not_well_formed(
                self.src,
                pos + 1 + before.len().saturating_sub(1),
                format!("start tag <{name}> is not closed: expected `>` before `{next}`"),
            ));
        }
        let mut out = Vec::new();
        for a in e.attributes() {
            let a = a.map_err(|err| {
                let rel = match err {
                    quick_xml::events::attributes::AttrError::ExpectedEq(p)
                    | quick_xml::events::attributes::AttrError::ExpectedValue(p)
                    | quick_xml::events::attributes::AttrError::UnquotedValue(p)
                    | quick_xml::events::attributes::AttrError::ExpectedQuote(p, _)
                    | quick_xml::events::attributes::AttrError::Duplicated(p, _) => p,
                };
                not_well_formed(self.src, pos + 1 + rel, format!("bad attribute: {err}"))
            })?;
            let key = String::from_utf8_lossy(a.key.as_ref());
            let key = match key.split_once(':') {
                Some(("xmlns", _)) => key.to_string(),
                Some((_, local)) => local.to_string(),
                None => key.to_string(),
            };
            let value = a.unescape_value().map_err(|err| not_well_formed(self.src, pos, err.to_string()))?;
            out.push((key, value.into_owned()));
        }
        Ok(out)
    }

    fn start(&mut self, e: &BytesStart, pos: usize, end: usize) -> Result<(), FomError> {
        if self.stack.len() >= MAX_NESTING {
            return Err(self.src.error(pos, FomErrorKind::TooDeep { limit: MAX_NESTING }));
        }
        let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
        let parent = self.stack.last().map(|f| f.ctx);
        if parent.is_some() {
            self.check_name(e, &name, pos)?;
        }
        let ctx = match parent {
            None => {
                let attrs = self.attrs(e, pos, end)?;
                self.root(&name, attrs, pos)?;
                Ctx::Root
            }
            Some(Ctx::Root) => match name.as_str() {
                "modelIdentification" | "time" => Ctx::Collect,
                "objects" => Ctx::Objects,
                "interactions" => Ctx::Interactions,
                "dataTypes" => Ctx::DataTypes,
                "dimensions" => Ctx::Dimensions,
                "transportations" => Ctx::Transportations,
                "synchronizations" => Ctx::Synchronizations,
                "notes" => Ctx::Notes,
                _ => Ctx::Skip,
            },
            Some(Ctx::Objects | Ctx::ObjectClass(_)) if name == "objectClass" => {
                let attrs = self.attrs(e, pos, end)?;
                let parent = match parent {
                    Some(Ctx::ObjectClass(i)) => Some(i),
                    _ => None,
                };
                Ctx::ObjectClass(self.new_object_class(attrs, pos, parent)?)
            }
            Some(Ctx::ObjectClass(_)) => match name.as_str() {
                "attribute" | "name" | "sharing" | "semantics" => Ctx::Collect,
                _ => Ctx::Skip,
            },
            Some(Ctx::Interactions | Ctx::InteractionClass(_)) if name == "interactionClass" => {
                let attrs = self.attrs(e, pos, end)?;
                let parent = match parent {
                    Some(Ctx::InteractionClass(i)) => Some(i),
                    _ => None,
                };
                Ctx::InteractionClass(self.new_interaction_class(attrs, pos, parent)?)
            }
            Some(Ctx::InteractionClass(_)) => match name.as_str() {
                "parameter" | "name" | "sharing" | "semantics" | "transportation" | "order"
                | "dimensions" => Ctx::Collect,
                _ => Ctx::Skip,
            },
            Some(Ctx::DataTypes) if DATATYPE_ELEMENTS.contains(&name.as_str()) => Ctx::Collect,
            Some(Ctx::DataTypes) => Ctx::Table,
            Some(Ctx::Table | Ctx::Collect) => Ctx::Collect,
            Some(Ctx::Dimensions) if name == "dimension" => Ctx::Collect,
            Some(Ctx::Transportations) if name == "transportation" => Ctx::Collect,
            Some(Ctx::Synchronizations) if name == "synchronizationPoint" || name == "synchronization" => {
                Ctx::Collect
            }
            Some(Ctx::Notes) if name == "note" => Ctx::Collect,
            Some(_) => Ctx::Skip,
        };
        let el = if ctx == Ctx::Collect {
            Some(Element {
                name: name.clone(),
                offset: pos,
                attrs: self.attrs(e, pos, end)?,
                ..Element::default()
            })
        } else {
            None
        };
        self.stack.push(Frame { name, offset: pos, ctx, el });
        Ok(())
    }

    /// A misspelt OMT element is an error naming the known one; an unknown one a warning.
    fn check_name(&mut self, e: &BytesStart, name: &str, pos: usize) -> Result<(), FomError> {
        if let Some(prefix) = e.name().prefix() {
            let prefix = String::from_utf8_lossy(prefix.as_ref());
            if !self.omt_prefixes.iter().any(|p| *p == prefix) {
                return Ok(());
            }
        }
        if omt_names::is_known(name) {
            return Ok(());
        }
        let suggestion = omt_names::nearest(name);
        let err = self.src.error(pos, FomErrorKind::UnknownElement { name: name.into(), suggestion });
        match suggestion {
            Some(_) => Err(err),
            None => {
                self.model.warnings.push(err);
                Ok(())
            }
        }
    }

    fn root(&mut self, name: &str, attrs: Vec<(String, String)>, pos: usize) -> Result<(), FomError> {
        if self.seen_root {
            return Err(not_well_formed(self.src, pos, format!("a second root element <{name}>")));
        }
        self.seen_root = true;
        if name != "objectModel" {
            let found = match name {
                "schema" => "an XML Schema (XSD), not a FOM".to_string(),
                _ => format!("XML whose root element is <{name}>, not an OMT <objectModel>"),
            };
            return Err(self.src.error(pos, FomErrorKind::UnsupportedFormat { found }));
        }
        self.omt_prefixes = attrs
            .iter()
            .filter(|(_, v)| v.contains("IEEE1516") || v.contains("standards.ieee.org"))
            .filter_map(|(k, _)| k.strip_prefix("xmlns:").map(str::to_string))
            .collect();
        let get = |k: &str| attrs.iter().find(|(key, _)| key == k).map(|(_, v)| v.as_str());
        let ns = get("xmlns").unwrap_or_default();
        self.model.dialect = if ns.contains("2025") {
            Dialect::Ieee1516_2025
        } else if let Some(dtd) = get("DTDversion") {
            if dtd.contains("2010") { Dialect::Ieee1516_2010 } else { Dialect::Ieee1516_2000 }
        } else {
            self.dialect_open = ns.is_empty();
            Dialect::Ieee1516_2010
        };
        if get("name").is_some() {
            let el = Element { name: name.into(), offset: pos, attrs, ..Element::default() };
            self.model.identification = items::identification_2000(&el);
        }
        Ok(())
    }

    fn new_object_class(
        &mut self,
        attrs: Vec<(String, String)>,
        pos: usize,
        parent: Option<usize>,
    ) -> Result<usize, FomError> {
        let el = Element { name: "objectClass".into(), offset: pos, attrs, ..Element::default() };
        self.attr_style_seen |= el.has_attr("name");
        let mut c = ObjectClass {
            name: String::new(),
            qualified_name: String::new(),
            parent,
            sharing: Sharing::Neither,
            semantics: String::new(),
            attributes: Vec::new(),
            location: self.src.location(pos),
        };
        items::apply_class_attrs_object(self.src, &el, &mut c)?;
        self.model.object_classes.push(c);
        Ok(self.model.object_classes.len() - 1)
    }

    fn new_interaction_class(
        &mut self,
        attrs: Vec<(String, String)>,
        pos: usize,
        parent: Option<usize>,
    ) -> Result<usize, FomError> {
        let el = Element { name: "interactionClass".into(), offset: pos, attrs, ..Element::default() };
        self.attr_style_seen |= el.has_attr("name");
        let mut c = InteractionClass {
            name: String::new(),
            qualified_name: String::new(),
            parent,
            sharing: Sharing::Neither,
            transportation: "HLAreliable".into(),
            order: Order::Receive,
            dimensions: Vec::new(),
            semantics: String::new(),
            parameters: Vec::new(),
            location: self.src.location(pos),
        };
        items::apply_class_attrs_interaction(self.src, &el, &mut c)?;
        self.model.interaction_classes.push(c);
        Ok(self.model.interaction_classes.len() - 1)
    }

    fn end(&mut self) -> Result<(), FomError> {
        let Some(frame) = self.stack.pop() else { return Ok(()) };
        match frame.ctx {
            Ctx::Collect => {
                let Some(el) = frame.el else { return Ok(()) };
                match self.stack.last_mut() {
                    Some(Frame { ctx: Ctx::Collect, el: Some(parent), .. }) => parent.children.push(el),
                    Some(parent) => {
                        let ctx = parent.ctx;
                        self.dispatch(ctx, el)?;
                    }
                    None => {}
                }
            }
            Ctx::ObjectClass(i) if self.model.object_classes.get(i).is_some_and(|c| c.name.is_empty()) => {
                return Err(self.src.error(
                    frame.offset,
                    FomErrorKind::Missing { element: "objectClass".into(), field: "name".into() },
                ));
            }
            Ctx::InteractionClass(i)
                if self.model.interaction_classes.get(i).is_some_and(|c| c.name.is_empty()) =>
            {
                return Err(self.src.error(
                    frame.offset,
                    FomErrorKind::Missing { element: "interactionClass".into(), field: "name".into() },
                ));
            }
            _ => {}
        }
        Ok(())
    }

    fn dispatch(&mut self, ctx: Ctx, el: Element) -> Result<(), FomError> {
        let src = self.src;
        match ctx {
            Ctx::Root => match el.name.as_str() {
                "modelIdentification" => self.model.identification = items::identification(&el),
                "time" => self.model.time = Some(items::time(&el)),
                _ => {}
            },
            Ctx::ObjectClass(i) => {
                if el.name == "attribute" {
                    let a = items::attribute(src, &el)?;
                    let Some(class) = self.model.object_classes.get_mut(i) else { return Ok(()) };
                    match class.attributes.iter().find(|b| b.name == a.name) {
                        Some(b) if same_attribute(b, &a) => {}
                        Some(b) => {
                            return Err(FomError::new(
                                a.location,
                                FomErrorKind::Duplicate {
                                    what: "attribute",
                                    name: a.name,
                                    first: b.location.clone(),
                                },
                            ));
                        }
                        None => class.attributes.push(a),
                    }
                } else if let Some((prop, text)) = items::class_property(src, &el)? {
                    let Some(class) = self.model.object_classes.get_mut(i) else { return Ok(()) };
                    match prop {
                        items::ClassProp::Name => class.name = text,
                        items::ClassProp::Sharing(s) => class.sharing = s,
                        items::ClassProp::Semantics => class.semantics = collapse_ws(&text),
                        _ => {}
                    }
                }
            }
            Ctx::InteractionClass(i) => {
                if el.name == "parameter" {
                    let p = items::parameter(src, &el)?;
                    let Some(class) = self.model.interaction_classes.get_mut(i) else { return Ok(()) };
                    match class.parameters.iter().find(|q| q.name == p.name) {
                        Some(q) if q.datatype == p.datatype => {}
                        Some(q) => {
                            return Err(FomError::new(
                                p.location,
                                FomErrorKind::Duplicate {
                                    what: "parameter",
                                    name: p.name,
                                    first: q.location.clone(),
                                },
                            ));
                        }
                        None => class.parameters.push(p),
                    }
                } else if let Some((prop, text)) = items::class_property(src, &el)? {
                    let Some(class) = self.model.interaction_classes.get_mut(i) else { return Ok(()) };
                    match prop {
                        items::ClassProp::Name => class.name = text,
                        items::ClassProp::Sharing(s) => class.sharing = s,
                        items::ClassProp::Semantics => class.semantics = collapse_ws(&text),
                        items::ClassProp::Transportation => {
                            if !text.is_empty() && text != "NA" {
                                class.transportation = text
                            }
                        }
                        items::ClassProp::Order(o) => class.order = o,
                        items::ClassProp::Dimensions(d) => class.dimensions = d,
                    }
                }
            }
            Ctx::DataTypes | Ctx::Table => {
                if let Some(dt) = items::datatype(src, &el)? {
                    self.add_datatype(dt)?;
                }
            }
            Ctx::Dimensions => {
                let d = items::dimension(src, &el)?;
                self.model.dimensions.push(d);
            }
            Ctx::Transportations => {
                let t = items::transportation_type(src, &el)?;
                self.model.transportations.push(t);
            }
            Ctx::Synchronizations => {
                let s = items::sync_point(src, &el)?;
                self.model.synchronization_points.push(s);
            }
            Ctx::Notes => self.model.notes.push(items::note(&el)),
            _ => {}
        }
        Ok(())
    }

    /// A name declared twice in one file is fine when both say the same (OpenRTI's fdd.xml
    /// repeats two MIM types); different definitions are an error naming the first.
    fn add_datatype(&mut self, dt: DataType) -> Result<(), FomError> {
        if let Some(&i) = self.datatype_names.get(dt.name())
            && let Some(first) = self.model.datatypes.get(i)
        {
            if same_datatype(first, &dt) {
                return Ok(());
            }
            return Err(FomError::new(
                dt.location().clone(),
                FomErrorKind::Duplicate {
                    what: "datatype",
                    name: dt.name().into(),
                    first: first.location().clone(),
                },
            ));
        }
        self.datatype_names.insert(dt.name().to_string(), self.model.datatypes.len());
        self.model.datatypes.push(dt);
        Ok(())
    }

    fn finish(mut self) -> ObjectModel {
        if self.dialect_open && self.attr_style_seen {
            self.model.dialect = Dialect::Ieee1516_2000;
        }
        for i in 0..self.model.object_classes.len() {
            let parent = self.model.object_classes[i]
                .parent
                .map(|p| self.model.object_classes[p].qualified_name.clone());
            let c = &mut self.model.object_classes[i];
            c.qualified_name = match parent {
                Some(p) => format!("{p}.{}", c.name),
                None => c.name.clone(),
            };
        }
        for i in 0..self.model.interaction_classes.len() {
            let parent = self.model.interaction_classes[i]
                .parent
                .map(|p| self.model.interaction_classes[p].qualified_name.clone());
            let c = &mut self.model.interaction_classes[i];
            c.qualified_name = match parent {
                Some(p) => format!("{p}.{}", c.name),
                None => c.name.clone(),
            };
        }
        self.model.reindex();
        self.model
    }
}
