//! Compiling a datatype of an [`ObjectModel`] into a codec plan: names resolved, octet
//! boundaries and minimum sizes computed, variant selectors turned into value tables, once.
//!
//! The plan is a tree of [`Node`]s shared through `Arc` (a datatype used in many places is
//! compiled once). A recursive datatype (a record holding a variable array of itself) closes
//! its cycle with a [`Kind::Recursive`] node that refers back to the enclosing node weakly;
//! definitions containing themselves by value, or unresolvable ones, are rejected here.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock, Weak};

use super::value::PlanError;
use crate::{
    ArrayData, ArrayEncoding, BasicData, BasicKind, Cardinality, DataType, Endian, EnumeratedData,
    EnumeratorSelector, FixedRecordData, ObjectModel, RecordEncoding, VariantEncoding, VariantRecordData,
};

/// An integer representation on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct IntRep {
    /// 1, 2, 4 or 8 octets.
    pub size: u8,
    pub big: bool,
    pub signed: bool,
}

/// Element count of an array dimension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Count {
    /// HLAfixedArray: exactly this many, no count on the wire.
    Fixed(usize),
    /// HLAvariableArray: an HLAinteger32BE count in `min..=max`.
    Variable { min: usize, max: usize },
}

#[derive(Debug, Clone)]
pub(crate) enum Kind {
    Int(IntRep),
    Float {
        double: bool,
        big: bool,
    },
    /// An opaque basic of this many octets.
    OpaqueBasic(usize),
    Enum(IntRep),
    Bool(IntRep),
    /// 8-bit characters (ASCII; octets above 0x7F read as Latin-1).
    Ascii(Count),
    /// UTF-16 big-endian code units.
    Unicode(Count),
    Octets(Count),
    Array {
        count: Count,
        elem: Arc<Node>,
    },
    Record(Vec<(Arc<str>, Arc<Node>)>),
    Variant(Box<VariantPlan>),
    /// Custom encodings and datatype-less attributes: the raw rest of the value.
    Rest,
    /// Back to an enclosing datatype of a recursive type. Weak, so the plan is no `Arc`
    /// cycle; [`Planner::recursive_targets`] keeps the targets alive for the codecs.
    Recursive(Arc<OnceLock<Weak<Node>>>),
}

#[derive(Debug, Clone)]
pub(crate) struct Alt {
    pub name: Arc<str>,
    pub node: Option<Arc<Node>>,
}

#[derive(Debug, Clone)]
pub(crate) struct VariantPlan {
    pub disc: IntRep,
    pub extendable: bool,
    /// The largest boundary over all alternatives: the padding before any alternative.
    pub alt_boundary: usize,
    /// Discriminant value -> index into `alts`, sorted by value.
    pub table: Vec<(i64, usize)>,
    /// The `HLAother` alternative.
    pub other: Option<usize>,
    pub alts: Vec<Alt>,
}

impl VariantPlan {
    pub fn select(&self, discriminant: i64) -> Option<&Alt> {
        let idx = match self.table.binary_search_by_key(&discriminant, |&(v, _)| v) {
            Ok(pos) => self.table.get(pos).map(|&(_, i)| i),
            Err(_) => self.other,
        };
        idx.and_then(|i| self.alts.get(i))
    }
}

/// One compiled datatype.
#[derive(Debug)]
pub(crate) struct Node {
    pub name: Arc<str>,
    pub boundary: usize,
    /// A lower bound on the octets any value encodes to, padding not counted (bounds the
    /// element counts read from the wire).
    pub min_size: usize,
    pub kind: Kind,
}

/// Deepest chain of datatypes one datatype may be built from (record of array of record...).
/// Real FOMs stay within a dozen levels.
pub(crate) const MAX_DATATYPE_DEPTH: usize = 128;

/// Compiles datatypes of one model, sharing nodes between the datatypes it builds.
pub(crate) struct Planner<'m> {
    model: &'m ObjectModel,
    done: BTreeMap<String, Arc<Node>>,
    /// Names being compiled, outermost first: seeing one again means recursion.
    stack: Vec<String>,
    /// Stack lengths at which an array that may be empty was entered: a cycle through one
    /// is a recursive type with finite values; any other cycle contains itself by value.
    may_end: Vec<usize>,
    /// Back references waiting for the node of a datatype still being compiled.
    pending: BTreeMap<String, Arc<OnceLock<Weak<Node>>>>,
    /// Every datatype some [`Kind::Recursive`] refers to.
    targets: Vec<Arc<Node>>,
}

impl<'m> Planner<'m> {
    pub fn new(model: &'m ObjectModel) -> Self {
        Planner {
            model,
            done: BTreeMap::new(),
            stack: Vec::new(),
            may_end: Vec::new(),
            pending: BTreeMap::new(),
            targets: Vec::new(),
        }
    }

    /// The targets of every back reference compiled so far: a codec holds them so a plan
    /// entered below its recursive datatype (the codec of `Children` in `Tree`) stays whole.
    pub fn recursive_targets(&self) -> Arc<[Arc<Node>]> {
        self.targets.iter().cloned().collect()
    }

    /// The plan of a datatype. `""` and `"NA"` (HLA 1.3 attributes, attributes without a
    /// datatype) give the opaque rest-of-value codec.
    pub fn node(&mut self, name: &str) -> Result<Arc<Node>, PlanError> {
        let used_by = self.stack.last().cloned().unwrap_or_else(|| name.to_string());
        self.resolve(name, &used_by)
    }

    fn resolve(&mut self, name: &str, used_by: &str) -> Result<Arc<Node>, PlanError> {
        if let Some(n) = self.done.get(name) {
            return Ok(n.clone());
        }
        if name.is_empty() || name == "NA" {
            return Ok(Arc::new(Node { name: name.into(), boundary: 1, min_size: 0, kind: Kind::Rest }));
        }
        if let Some(start) = self.stack.iter().position(|n| n == name) {
            if self.may_end.iter().any(|&depth| depth > start) {
                let boundary = self.boundary_of_recursive(name, &mut Vec::new());
                let target = self.pending.entry(name.to_string()).or_default().clone();
                return Ok(Arc::new(Node {
                    name: name.into(),
                    boundary,
                    min_size: 0,
                    kind: Kind::Recursive(target),
                }));
            }
            let mut cycle: Vec<&str> = self.stack.iter().skip(start).map(String::as_str).collect();
            cycle.push(name);
            return Err(PlanError::Recursive { name: name.to_string(), cycle: cycle.join(" -> ") });
        }
        if self.stack.len() >= MAX_DATATYPE_DEPTH {
            // Building, encoding and decoding recurse once per level: a hostile chain of
            // thousands of datatypes would overflow the stack instead of failing.
            return Err(PlanError::Invalid {
                name: name.to_string(),
                reason: format!(
                    "nested more than {MAX_DATATYPE_DEPTH} datatypes deep ({} -> ...)",
                    self.stack.first().map_or(name, String::as_str)
                ),
            });
        }
        let dt = match self.model.datatype(name) {
            Some(dt) => dt.clone(),
            None => builtin(name)
                .ok_or_else(|| PlanError::Unknown { name: name.to_string(), used_by: used_by.to_string() })?,
        };
        self.stack.push(name.to_string());
        let built = self.build(&dt);
        self.stack.pop();
        let node = Arc::new(built?);
        if let Some(back) = self.pending.remove(name) {
            let _ = back.set(Arc::downgrade(&node));
            self.targets.push(node.clone());
        }
        self.done.insert(name.to_string(), node.clone());
        Ok(node)
    }

    fn build(&mut self, dt: &DataType) -> Result<Node, PlanError> {
        let name: Arc<str> = dt.name().into();
        match dt {
            DataType::Basic(b) => basic(b),
            DataType::Simple(s) => {
                // A simple type is its representation under another name.
                let rep = self.resolve(&s.representation, &s.name)?;
                Ok(Node { name, boundary: rep.boundary, min_size: rep.min_size, kind: rep.kind.clone() })
            }
            DataType::Enumerated(e) => {
                let rep = self.int_rep(&e.representation, &e.name)?;
                let kind = if is_boolean(e) { Kind::Bool(rep) } else { Kind::Enum(rep) };
                let size = usize::from(rep.size);
                Ok(Node { name, boundary: size, min_size: size, kind })
            }
            DataType::Array(a) => self.array(a),
            DataType::FixedRecord(r) => self.record(r),
            DataType::VariantRecord(v) => self.variant(v),
        }
    }

    /// The integer representation of an enumeration (directly or through simple types).
    fn int_rep(&mut self, rep_name: &str, owner: &str) -> Result<IntRep, PlanError> {
        let rep = self.resolve(rep_name, owner)?;
        match rep.kind {
            Kind::Int(r) => Ok(r),
            // HLAoctet is opaque but is the most common enumeration representation (RPR).
            Kind::OpaqueBasic(1) => Ok(IntRep { size: 1, big: true, signed: false }),
            _ => Err(PlanError::Invalid {
                name: owner.to_string(),
                reason: format!("representation `{rep_name}` is not an integer type"),
            }),
        }
    }

    fn array(&mut self, a: &ArrayData) -> Result<Node, PlanError> {
        let invalid = |reason: String| PlanError::Invalid { name: a.name.clone(), reason };
        let variable = match &a.encoding {
            ArrayEncoding::Fixed => false,
            ArrayEncoding::Variable => true,
            ArrayEncoding::Custom(_) => {
                let boundary = self.boundary_of(&[a.element_type.as_str()], &a.name);
                return Ok(custom(&a.name, boundary));
            }
        };
        let dims: &[Cardinality] =
            if a.cardinality.is_empty() { &[Cardinality::Dynamic] } else { &a.cardinality };
        let elem = if dims.iter().any(|c| may_be_empty(*c, variable)) {
            self.may_end.push(self.stack.len());
            let elem = self.resolve(&a.element_type, &a.name);
            self.may_end.pop();
            elem?
        } else {
            self.resolve(&a.element_type, &a.name)?
        };
        let mut counts = Vec::with_capacity(dims.len());
        for (i, c) in dims.iter().enumerate() {
            let to_usize =
                |n: u64| usize::try_from(n).map_err(|_| invalid(format!("cardinality {n} too large")));
            let count = match (*c, variable) {
                (Cardinality::Fixed(n), false) => Count::Fixed(to_usize(n)?),
                (Cardinality::Fixed(n), true) => {
                    let n = to_usize(n)?;
                    Count::Variable { min: n, max: n }
                }
                (Cardinality::Dynamic, true) => Count::Variable { min: 0, max: usize::MAX },
                (Cardinality::Range(lo, hi), true) if lo <= hi => {
                    Count::Variable { min: to_usize(lo)?, max: to_usize(hi).unwrap_or(usize::MAX) }
                }
                (Cardinality::Range(lo, hi), true) => {
                    return Err(invalid(format!("empty cardinality [{lo}..{hi}]")));
                }
                (other, false) => {
                    return Err(invalid(format!(
                        "HLAfixedArray needs a fixed cardinality, dimension {} is {other:?}",
                        i + 1
                    )));
                }
            };
            counts.push(count);
        }
        let name: Arc<str> = a.name.as_str().into();
        // Innermost dimension first, so the outermost ends up at the root.
        let mut node: Option<Node> = None;
        for (depth, count) in counts.iter().enumerate().rev() {
            let inner = match node.take() {
                Some(n) => Arc::new(n),
                None => elem.clone(),
            };
            let one_dim = depth == 0 && counts.len() == 1;
            node = Some(array_node(name.clone(), *count, inner, one_dim));
        }
        let node = node.ok_or_else(|| invalid("no dimensions".into()))?;
        if counts.len() == 1 && variable {
            if let Some(kind) = self.string_kind(a, &elem, counts.first().copied()) {
                return Ok(Node { name, boundary: 4, min_size: 4, kind });
            }
        }
        Ok(node)
    }

    /// `HLAASCIIstring`/`HLAunicodeString` by name, or structurally: a variable array of a
    /// character type (simple type whose name says `char`) of 8 or 16 (big-endian) bits.
    fn string_kind(&mut self, a: &ArrayData, elem: &Node, count: Option<Count>) -> Option<Kind> {
        let count = count?;
        let charish = is_char_type(&a.element_type);
        match elem.kind {
            Kind::OpaqueBasic(1) | Kind::Int(IntRep { size: 1, .. })
                if a.name == "HLAASCIIstring" || charish =>
            {
                Some(Kind::Ascii(count))
            }
            Kind::OpaqueBasic(2) | Kind::Int(IntRep { size: 2, big: true, .. })
                if a.name == "HLAunicodeString" || charish =>
            {
                // An opaque pair has no byte order in the plan; the MIM's HLAunicodeChar is BE.
                let big = self.basic_of(&a.element_type).is_none_or(|b| b.endian == Endian::Big);
                big.then_some(Kind::Unicode(count))
            }
            _ => None,
        }
    }

    /// The basic representation a simple/basic chain ends in.
    fn basic_of(&self, name: &str) -> Option<BasicData> {
        let mut name = name.to_string();
        // Chains are short; the bound only guards against a simple type naming itself.
        for _ in 0..16 {
            match self.model.datatype(&name).cloned().or_else(|| builtin(&name))? {
                DataType::Basic(b) => return Some(b),
                DataType::Simple(s) => name = s.representation,
                _ => return None,
            }
        }
        None
    }

    /// The largest boundary of the datatypes a custom-encoded type is made of, as far as they
    /// resolve: a custom encoding is carried raw and never fails to compile, and only its
    /// alignment inside a standard container depends on its members.
    fn boundary_of(&mut self, members: &[&str], owner: &str) -> usize {
        members.iter().filter_map(|m| self.resolve(m, owner).ok()).map(|n| n.boundary).fold(1, usize::max)
    }

    /// The octet boundary of a recursive datatype, needed before its node exists: the
    /// largest boundary of its members, a member back on the cycle counting 1 (the boundary
    /// is a maximum over members, so the cycle adds nothing the other members do not).
    /// Mirrors the boundaries `build` gives each kind.
    fn boundary_of_recursive(&self, name: &str, visiting: &mut Vec<String>) -> usize {
        if let Some(n) = self.done.get(name) {
            return n.boundary;
        }
        if visiting.iter().any(|v| v == name) || visiting.len() >= MAX_DATATYPE_DEPTH {
            return 1;
        }
        let Some(dt) = self.model.datatype(name).cloned().or_else(|| builtin(name)) else { return 1 };
        visiting.push(name.to_string());
        let mut of = |n: &str| self.boundary_of_recursive(n, visiting);
        let b = match &dt {
            DataType::Basic(b) => {
                let size = (b.size_bits / 8) as usize;
                if size.is_power_of_two() { size.min(8) } else { 1 }
            }
            DataType::Simple(s) => of(&s.representation),
            DataType::Enumerated(e) => of(&e.representation),
            DataType::Array(a) => match a.encoding {
                ArrayEncoding::Variable => of(&a.element_type).max(4),
                _ => of(&a.element_type),
            },
            DataType::FixedRecord(r) => r.fields.iter().map(|f| of(&f.datatype)).fold(1, usize::max),
            DataType::VariantRecord(v) => {
                let own = of(&v.discriminant_type);
                let own = if v.encoding == VariantEncoding::Extendable { own.max(4) } else { own };
                v.alternatives.iter().filter_map(|a| a.datatype.as_deref()).map(of).fold(own, usize::max)
            }
        };
        visiting.pop();
        b
    }

    fn record(&mut self, r: &FixedRecordData) -> Result<Node, PlanError> {
        if let RecordEncoding::Custom(_) = r.encoding {
            let members: Vec<&str> = r.fields.iter().map(|f| f.datatype.as_str()).collect();
            let boundary = self.boundary_of(&members, &r.name);
            return Ok(custom(&r.name, boundary));
        }
        let mut fields = Vec::with_capacity(r.fields.len());
        let (mut boundary, mut min_size) = (1, 0usize);
        for f in &r.fields {
            let node = self.resolve(&f.datatype, &r.name)?;
            boundary = boundary.max(node.boundary);
            min_size = min_size.saturating_add(node.min_size);
            fields.push((Arc::<str>::from(f.name.as_str()), node));
        }
        Ok(Node { name: r.name.as_str().into(), boundary, min_size, kind: Kind::Record(fields) })
    }

    fn variant(&mut self, v: &VariantRecordData) -> Result<Node, PlanError> {
        if let VariantEncoding::Custom(_) = v.encoding {
            let mut members: Vec<&str> = vec![v.discriminant_type.as_str()];
            members.extend(v.alternatives.iter().filter_map(|a| a.datatype.as_deref()));
            let boundary = self.boundary_of(&members, &v.name);
            return Ok(custom(&v.name, boundary));
        }
        let invalid = |reason: String| PlanError::Invalid { name: v.name.clone(), reason };
        let disc_dt = match self
            .model
            .datatype(&v.discriminant_type)
            .cloned()
            .or_else(|| builtin(&v.discriminant_type))
        {
            Some(DataType::Enumerated(e)) => e,
            Some(_) => {
                return Err(invalid(format!(
                    "discriminant type `{}` is not an enumeration",
                    v.discriminant_type
                )));
            }
            None => {
                return Err(PlanError::Unknown {
                    name: v.discriminant_type.clone(),
                    used_by: v.name.clone(),
                });
            }
        };
        let disc = self.int_rep(&disc_dt.representation, &disc_dt.name)?;
        let mut alts = Vec::with_capacity(v.alternatives.len());
        let mut alt_boundary = 1;
        let mut table = Vec::new();
        let mut other = None;
        for (i, alt) in v.alternatives.iter().enumerate() {
            let node = match &alt.datatype {
                Some(dt) if !dt.is_empty() && dt != "NA" => Some(self.resolve(dt, &v.name)?),
                _ => None,
            };
            if let Some(n) = &node {
                alt_boundary = alt_boundary.max(n.boundary);
            }
            for sel in &alt.selectors {
                match sel {
                    EnumeratorSelector::Other => other = Some(i),
                    EnumeratorSelector::Name(n) => {
                        let values = enumerator_values(&disc_dt, n, n).map_err(invalid)?;
                        table.extend(values.into_iter().map(|val| (val, i)));
                    }
                    EnumeratorSelector::Range(a, b) => {
                        let values = enumerator_values(&disc_dt, a, b).map_err(invalid)?;
                        table.extend(values.into_iter().map(|val| (val, i)));
                    }
                }
            }
            alts.push(Alt { name: alt.name.as_str().into(), node });
        }
        table.sort_unstable();
        if let Some(w) = table.windows(2).find(|w| matches!(w, [a, b] if a.0 == b.0 && a.1 != b.1)) {
            let value = w.first().map_or(0, |p| p.0);
            return Err(invalid(format!("discriminant value {value} selects two alternatives")));
        }
        table.dedup();
        let extendable = v.encoding == VariantEncoding::Extendable;
        let disc_size = usize::from(disc.size);
        let mut boundary = disc_size.max(alt_boundary);
        let mut min_size = disc_size;
        if extendable {
            boundary = boundary.max(4);
            min_size = disc_size + 4;
        }
        let plan = VariantPlan { disc, extendable, alt_boundary, table, other, alts };
        Ok(Node { name: v.name.as_str().into(), boundary, min_size, kind: Kind::Variant(Box::new(plan)) })
    }
}

fn basic(b: &BasicData) -> Result<Node, PlanError> {
    let invalid = |reason: String| PlanError::Invalid { name: b.name.clone(), reason };
    if b.size_bits == 0 || b.size_bits % 8 != 0 {
        return Err(invalid(format!("size {} bits is not a whole number of octets", b.size_bits)));
    }
    let size = usize::try_from(b.size_bits / 8).map_err(|_| invalid("size too large".into()))?;
    let big = b.endian == Endian::Big;
    let kind = match (b.kind, size) {
        (BasicKind::SignedInteger | BasicKind::UnsignedInteger, 1 | 2 | 4 | 8) => {
            Kind::Int(IntRep { size: size as u8, big, signed: b.kind == BasicKind::SignedInteger })
        }
        (BasicKind::Float, 4 | 8) => Kind::Float { double: size == 8, big },
        // Odd sizes of any kind are carried as raw octets rather than refused.
        _ => Kind::OpaqueBasic(size),
    };
    // Sizes that are not 1, 2, 4 or 8 have no natural alignment in 1516.2.
    let boundary = if size.is_power_of_two() { size.min(8) } else { 1 };
    Ok(Node { name: b.name.as_str().into(), boundary, min_size: size, kind })
}

fn custom(name: &str, boundary: usize) -> Node {
    Node { name: name.into(), boundary, min_size: 0, kind: Kind::Rest }
}

/// Whether an array dimension admits zero elements, which is what lets a value of a
/// recursive datatype end.
fn may_be_empty(c: Cardinality, variable: bool) -> bool {
    match c {
        Cardinality::Fixed(n) => n == 0,
        Cardinality::Dynamic => variable,
        Cardinality::Range(lo, _) => variable && lo == 0,
    }
}

/// Octet arrays become [`Kind::Octets`]; everything else a generic array.
fn array_node(name: Arc<str>, count: Count, elem: Arc<Node>, octets_allowed: bool) -> Node {
    let n = match count {
        Count::Fixed(n) => n,
        Count::Variable { min, .. } => min,
    };
    let header = if matches!(count, Count::Variable { .. }) { 4 } else { 0 };
    let boundary = if header > 0 { elem.boundary.max(4) } else { elem.boundary };
    let min_size = n.saturating_mul(elem.min_size).saturating_add(header);
    let kind = if octets_allowed && matches!(elem.kind, Kind::OpaqueBasic(1)) {
        Kind::Octets(count)
    } else {
        Kind::Array { count, elem }
    };
    Node { name, boundary, min_size, kind }
}

/// Character element types are named so (`HLAASCIIchar`, `HLAunicodeChar`, `RPRchar`...).
fn is_char_type(element_type: &str) -> bool {
    element_type.to_ascii_lowercase().contains("char")
}

fn is_boolean(e: &EnumeratedData) -> bool {
    e.name == "HLAboolean"
        || (e.enumerators.len() == 2
            && e.enumerators.iter().any(|x| x.name == "HLAfalse" && x.values == [0])
            && e.enumerators.iter().any(|x| x.name == "HLAtrue" && x.values == [1]))
}

/// Values of the enumerators from `first` to `last` in declaration order.
fn enumerator_values(e: &EnumeratedData, first: &str, last: &str) -> Result<Vec<i64>, String> {
    let pos = |n: &str| {
        e.enumerators
            .iter()
            .position(|x| x.name == n)
            .ok_or_else(|| format!("selector names `{n}`, which `{}` does not enumerate", e.name))
    };
    let (a, b) = (pos(first)?, pos(last)?);
    if a > b {
        return Err(format!("selector range [{first} .. {last}] runs backwards in `{}`", e.name));
    }
    Ok(e.enumerators.iter().skip(a).take(b - a + 1).flat_map(|x| x.values.iter().copied()).collect())
}

/// The MIM's basic representations, used when a model (a lone module) does not declare them.
fn builtin(name: &str) -> Option<DataType> {
    let (bits, endian, kind) = match name {
        "HLAoctet" => (8, Endian::Big, BasicKind::Opaque),
        "HLAoctetPairBE" => (16, Endian::Big, BasicKind::Opaque),
        "HLAoctetPairLE" => (16, Endian::Little, BasicKind::Opaque),
        "HLAinteger16BE" => (16, Endian::Big, BasicKind::SignedInteger),
        "HLAinteger16LE" => (16, Endian::Little, BasicKind::SignedInteger),
        "HLAinteger32BE" => (32, Endian::Big, BasicKind::SignedInteger),
        "HLAinteger32LE" => (32, Endian::Little, BasicKind::SignedInteger),
        "HLAinteger64BE" => (64, Endian::Big, BasicKind::SignedInteger),
        "HLAinteger64LE" => (64, Endian::Little, BasicKind::SignedInteger),
        "HLAfloat32BE" => (32, Endian::Big, BasicKind::Float),
        "HLAfloat32LE" => (32, Endian::Little, BasicKind::Float),
        "HLAfloat64BE" => (64, Endian::Big, BasicKind::Float),
        "HLAfloat64LE" => (64, Endian::Little, BasicKind::Float),
        _ => return None,
    };
    Some(DataType::Basic(BasicData {
        name: name.to_string(),
        size_bits: bits,
        interpretation: String::new(),
        endian,
        encoding: String::new(),
        kind,
        location: crate::Location::default(),
    }))
}
