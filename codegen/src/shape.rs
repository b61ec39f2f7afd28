//! What each FOM datatype becomes in Rust: its shape, octet boundary and smallest encoded
//! size. Pure analysis of the model; emitting text happens elsewhere.

use std::collections::BTreeMap;

use cb3a_fom::{ArrayEncoding, BasicKind, Cardinality, DataType, Endian, ObjectModel, RecordEncoding};

/// Fixed arrays up to this many elements become `[T; N]` (std implements `Default` up to
/// 32); longer ones become a `Vec<T>` whose length the codec enforces.
pub const MAX_ARRAY_LEN: u64 = 32;

/// A basic integer or float representation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Num {
    /// `i32`, `u8`, `f64`, ...
    pub rust: &'static str,
    pub bytes: usize,
    pub big_endian: bool,
}

impl Num {
    pub fn is_float(&self) -> bool {
        self.rust.starts_with('f')
    }
}

/// The Rust form of one datatype.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Num(Num),
    /// A basic representation of no known interpretation: `[u8; n]`.
    RawBasic {
        bytes: usize,
    },
    /// simpleData: an alias of its representation (index into the model's datatypes).
    Alias(usize),
    /// HLAboolean and look-alikes: `bool` over an integer representation.
    Bool(Num),
    AsciiString,
    UnicodeString,
    /// A variable array of octets: `Vec<u8>`.
    Bytes,
    /// A fixed array of `n` octets: `[u8; n]` or a length-checked `Vec<u8>`.
    FixedBytes {
        n: u64,
    },
    /// enumeratedData over an integer representation.
    Enum(Num),
    /// HLAfixedRecord.
    Record,
    /// HLAfixedArray of `n` elements of datatype `elem`.
    FixedArray {
        elem: usize,
        n: u64,
    },
    /// HLAvariableArray of datatype `elem`.
    VarArray {
        elem: usize,
    },
    /// HLAvariantRecord or HLAextendableVariantRecord.
    Variant {
        extendable: bool,
    },
    /// RPR `RPRnullTerminatedArray` of octets: the bytes up to a zero octet.
    NullTerminated,
    /// RPR `RPRpaddingTo32Array` / `RPRpaddingTo64Array`: zero octets up to the next 4- or
    /// 8-octet boundary; carries no value.
    PaddingTo(usize),
    /// Anything the standard codec cannot lay out: raw bytes to the end of the value.
    Opaque {
        why: String,
    },
}

/// Shapes, boundaries and minimum sizes of every datatype of a model, by index.
#[derive(Debug)]
pub struct Shapes {
    pub shapes: Vec<Shape>,
    pub boundary: Vec<usize>,
    pub min_size: Vec<usize>,
    /// Records and variants that reach themselves through a `Vec` (a record holding a
    /// variable array of itself): their decoders count nesting levels, so hostile input cannot nest them
    /// deep enough to overflow the stack.
    pub recursive: Vec<bool>,
    by_name: BTreeMap<String, usize>,
}

impl Shapes {
    pub fn analyse(model: &ObjectModel) -> Shapes {
        let mut by_name = BTreeMap::new();
        for (i, dt) in model.datatypes.iter().enumerate() {
            by_name.entry(dt.name().to_string()).or_insert(i);
        }
        let mut s = Shapes {
            shapes: Vec::new(),
            boundary: Vec::new(),
            min_size: Vec::new(),
            recursive: Vec::new(),
            by_name,
        };
        s.shapes = (0..model.datatypes.len()).map(|i| s.classify(model, i)).collect();
        s.break_cycles(model);
        let n = s.shapes.len();
        let edges: Vec<Vec<usize>> = (0..n)
            .map(|i| {
                let mut e = s.value_edges(model, i);
                if let Some(Shape::VarArray { elem } | Shape::FixedArray { elem, .. }) = s.shapes.get(i) {
                    e.push(*elem);
                }
                e
            })
            .collect();
        // Records and variants are where a cycle's decoding recurses (an array cannot hold
        // itself without one): counting there counts each level once.
        s.recursive = (0..n)
            .map(|i| {
                matches!(s.shapes.get(i), Some(Shape::Record | Shape::Variant { .. }))
                    && s.reaches(&edges, i, i)
            })
            .collect();
        s.boundary = s.boundaries(model);
        let mut memo = vec![None; n];
        s.min_size = (0..n).map(|i| s.min_of(model, i, &mut memo, 0)).collect();
        s
    }

    /// The datatype of that name (first declaration wins).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    /// Follows simpleData aliases to the underlying datatype.
    pub fn resolve(&self, mut i: usize) -> usize {
        for _ in 0..self.shapes.len() {
            match self.shapes.get(i) {
                Some(Shape::Alias(t)) => i = *t,
                _ => break,
            }
        }
        i
    }

    fn classify(&self, model: &ObjectModel, i: usize) -> Shape {
        let Some(dt) = model.datatypes.get(i) else { return opaque("missing datatype") };
        match dt {
            DataType::Basic(b) => basic(b.kind, b.size_bits, b.endian),
            DataType::Simple(s) => match self.index(&s.representation) {
                Some(t) if t != i => Shape::Alias(t),
                _ => opaque(&format!("simpleData representation `{}` is not declared", s.representation)),
            },
            DataType::Enumerated(e) => {
                let Some(num) = self.index(&e.representation).and_then(|t| self.num_of(model, t)) else {
                    return opaque(&format!(
                        "enumeration representation `{}` is not an integer",
                        e.representation
                    ));
                };
                let is_bool = e.name == "HLAboolean"
                    || (e.enumerators.len() == 2
                        && e.enumerators.iter().any(|x| x.name == "HLAfalse" && x.values == [0])
                        && e.enumerators.iter().any(|x| x.name == "HLAtrue" && x.values == [1]));
                if num.is_float() {
                    opaque("enumeration over a floating-point representation")
                } else if is_bool {
                    Shape::Bool(num)
                } else {
                    Shape::Enum(num)
                }
            }
            DataType::Array(a) => {
                let Some(elem) = self.index(&a.element_type) else {
                    return opaque(&format!("array element type `{}` is not declared", a.element_type));
                };
                match (&a.encoding, a.cardinality.as_slice()) {
                    (ArrayEncoding::Custom(enc), _) => match enc.as_str() {
                        "RPRnullTerminatedArray" if self.is_octet(model, elem) => Shape::NullTerminated,
                        "RPRpaddingTo32Array" => Shape::PaddingTo(4),
                        "RPRpaddingTo64Array" => Shape::PaddingTo(8),
                        _ => opaque(&format!("custom array encoding `{enc}`")),
                    },
                    (_, [_, _, ..]) => opaque("multi-dimensional array"),
                    (ArrayEncoding::Fixed, [Cardinality::Fixed(n)]) if self.is_octet(model, elem) => {
                        Shape::FixedBytes { n: *n }
                    }
                    (ArrayEncoding::Fixed, [Cardinality::Fixed(n)]) => Shape::FixedArray { elem, n: *n },
                    (ArrayEncoding::Fixed, _) => opaque("HLAfixedArray without a fixed cardinality"),
                    (ArrayEncoding::Variable, _) => {
                        if a.name == "HLAASCIIstring" || self.chain_has(model, elem, "HLAASCIIchar") {
                            Shape::AsciiString
                        } else if a.name == "HLAunicodeString"
                            || self.chain_has(model, elem, "HLAunicodeChar")
                        {
                            Shape::UnicodeString
                        } else if self.is_octet(model, elem) {
                            Shape::Bytes
                        } else {
                            Shape::VarArray { elem }
                        }
                    }
                }
            }
            DataType::FixedRecord(r) => match &r.encoding {
                RecordEncoding::Fixed => Shape::Record,
                RecordEncoding::Custom(enc) => opaque(&format!("custom record encoding `{enc}`")),
            },
            DataType::VariantRecord(v) => {
                let disc_ok =
                    self.index(&v.discriminant_type).is_some_and(|t| match self.shapes_hint(model, t) {
                        Some(Shape::Enum(_) | Shape::Bool(_)) => true,
                        Some(Shape::Num(n)) => !n.is_float(),
                        _ => false,
                    });
                if !disc_ok {
                    return opaque(&format!(
                        "discriminant type `{}` is not an enumeration",
                        v.discriminant_type
                    ));
                }
                match &v.encoding {
                    cb3a_fom::VariantEncoding::Variant => Shape::Variant { extendable: false },
                    cb3a_fom::VariantEncoding::Extendable => Shape::Variant { extendable: true },
                    cb3a_fom::VariantEncoding::Custom(enc) => {
                        opaque(&format!("custom variant encoding `{enc}`"))
                    }
                }
            }
        }
    }

    /// The shape of a datatype before the full table exists (used while classifying).
    fn shapes_hint(&self, model: &ObjectModel, i: usize) -> Option<Shape> {
        let i = self.resolve_by_model(model, i)?;
        Some(self.classify(model, i))
    }

    fn resolve_by_model(&self, model: &ObjectModel, mut i: usize) -> Option<usize> {
        for _ in 0..=model.datatypes.len() {
            match model.datatypes.get(i)? {
                DataType::Simple(s) => i = self.index(&s.representation)?,
                _ => return Some(i),
            }
        }
        None
    }

    fn num_of(&self, model: &ObjectModel, i: usize) -> Option<Num> {
        match model.datatypes.get(self.resolve_by_model(model, i)?)? {
            DataType::Basic(b) => match basic(b.kind, b.size_bits, b.endian) {
                Shape::Num(n) => Some(n),
                _ => None,
            },
            _ => None,
        }
    }

    fn is_octet(&self, model: &ObjectModel, i: usize) -> bool {
        self.num_of(model, i).is_some_and(|n| n.rust == "u8")
    }

    /// Whether `i` or any simpleData it aliases is named `name`.
    fn chain_has(&self, model: &ObjectModel, mut i: usize, name: &str) -> bool {
        for _ in 0..=model.datatypes.len() {
            let Some(dt) = model.datatypes.get(i) else { return false };
            if dt.name() == name {
                return true;
            }
            match dt {
                DataType::Simple(s) => match self.index(&s.representation) {
                    Some(t) => i = t,
                    None => return false,
                },
                _ => return false,
            }
        }
        false
    }

    /// Datatypes that a value of `i` holds by value (not behind a `Vec`).
    fn value_edges(&self, model: &ObjectModel, i: usize) -> Vec<usize> {
        match (self.shapes.get(i), model.datatypes.get(i)) {
            (Some(Shape::Alias(t)), _) => vec![*t],
            (Some(Shape::FixedArray { elem, n }), _) if *n <= MAX_ARRAY_LEN => vec![*elem],
            (Some(Shape::Record), Some(DataType::FixedRecord(r))) => {
                r.fields.iter().filter_map(|f| self.index(&f.datatype)).collect()
            }
            (Some(Shape::Variant { .. }), Some(DataType::VariantRecord(v))) => v
                .alternatives
                .iter()
                .filter_map(|a| a.datatype.as_deref().and_then(|d| self.index(d)))
                .collect(),
            _ => Vec::new(),
        }
    }

    /// A type that contains itself by value would be infinitely large: make every member
    /// of such a cycle opaque (the FOM is then still usable, those values as raw bytes).
    fn break_cycles(&mut self, model: &ObjectModel) {
        let n = self.shapes.len();
        let edges: Vec<Vec<usize>> = (0..n).map(|i| self.value_edges(model, i)).collect();
        for start in 0..n {
            if self.reaches(&edges, start, start) {
                if let Some(s) = self.shapes.get_mut(start) {
                    *s = opaque("contains itself by value");
                }
            }
        }
    }

    fn reaches(&self, edges: &[Vec<usize>], from: usize, target: usize) -> bool {
        let mut seen = vec![false; edges.len()];
        let mut stack: Vec<usize> = edges.get(from).cloned().unwrap_or_default();
        while let Some(i) = stack.pop() {
            if i == target {
                return true;
            }
            if let Some(s) = seen.get_mut(i).filter(|s| !**s) {
                *s = true;
                stack.extend(edges.get(i).into_iter().flatten().copied());
            }
        }
        false
    }

    /// Octet boundaries by fixpoint: every boundary starts at 1 and only grows (to at most
    /// 8), so this terminates, and it handles types that contain themselves through arrays
    /// (a record holding a `Vec` of itself), where plain recursion would not end.
    fn boundaries(&self, model: &ObjectModel) -> Vec<usize> {
        let mut b = vec![1usize; self.shapes.len()];
        loop {
            let mut changed = false;
            for i in 0..b.len() {
                let get = |t: usize| b.get(t).copied().unwrap_or(1);
                let new = match (self.shapes.get(i), model.datatypes.get(i)) {
                    (Some(Shape::Num(n) | Shape::Bool(n) | Shape::Enum(n)), _) => n.bytes,
                    (Some(Shape::RawBasic { bytes }), _) => basic_boundary(*bytes),
                    (Some(Shape::Alias(t)), _) => get(*t),
                    (Some(Shape::AsciiString | Shape::UnicodeString | Shape::Bytes), _) => 4,
                    (Some(Shape::FixedBytes { .. }), _) => 1,
                    (Some(Shape::FixedArray { elem, .. }), _) => get(*elem),
                    (Some(Shape::VarArray { elem }), _) => get(*elem).max(4),
                    (Some(Shape::Record), Some(DataType::FixedRecord(r))) => {
                        r.fields.iter().filter_map(|f| self.index(&f.datatype)).map(get).max().unwrap_or(1)
                    }
                    (Some(Shape::Variant { extendable }), Some(DataType::VariantRecord(v))) => {
                        let disc = self.index(&v.discriminant_type).map_or(1, get);
                        let alts = v.alternatives.iter().filter_map(|a| a.datatype.as_deref());
                        // The extendable form carries an HLAinteger32BE length.
                        let own = if *extendable { disc.max(4) } else { disc };
                        alts.filter_map(|d| self.index(d)).map(get).fold(own, usize::max)
                    }
                    // Custom encodings: the wire still aligns the value as its members
                    // demand, so keep the padding out of the opaque bytes.
                    (Some(Shape::Opaque { .. }), Some(DataType::Array(a))) => {
                        self.index(&a.element_type).map_or(1, get)
                    }
                    (Some(Shape::Opaque { .. }), Some(DataType::FixedRecord(r))) => {
                        r.fields.iter().filter_map(|f| self.index(&f.datatype)).map(get).max().unwrap_or(1)
                    }
                    _ => 1,
                };
                if let Some(slot) = b.get_mut(i).filter(|slot| **slot < new) {
                    *slot = new;
                    changed = true;
                }
            }
            if !changed {
                return b;
            }
        }
    }

    /// Boundary of the alternatives of variant `i` (after analysis).
    pub fn variant_alternatives_boundary(&self, model: &ObjectModel, i: usize) -> usize {
        let Some(DataType::VariantRecord(v)) = model.datatypes.get(i) else { return 1 };
        v.alternatives
            .iter()
            .filter_map(|a| a.datatype.as_deref().and_then(|d| self.index(d)))
            .filter_map(|t| self.boundary.get(t).copied())
            .max()
            .unwrap_or(1)
    }

    fn min_of(&self, model: &ObjectModel, i: usize, memo: &mut [Option<usize>], depth: usize) -> usize {
        if let Some(Some(m)) = memo.get(i) {
            return *m;
        }
        // Provisional 0 while in progress: a lower bound stays a lower bound.
        if depth > self.shapes.len() || memo.get(i).is_none() {
            return 0;
        }
        if let Some(slot) = memo.get_mut(i) {
            *slot = Some(0);
        }
        let m = match (self.shapes.get(i), model.datatypes.get(i)) {
            (Some(Shape::Num(n) | Shape::Bool(n) | Shape::Enum(n)), _) => n.bytes,
            (Some(Shape::RawBasic { bytes }), _) => *bytes,
            (Some(Shape::NullTerminated), _) => 1,
            (Some(Shape::Alias(t)), _) => self.min_of(model, *t, memo, depth + 1),
            (Some(Shape::AsciiString | Shape::UnicodeString | Shape::Bytes | Shape::VarArray { .. }), _) => 4,
            (Some(Shape::FixedBytes { n }), _) => usize::try_from(*n).unwrap_or(usize::MAX),
            (Some(Shape::FixedArray { elem, n }), _) => {
                let e = self.min_of(model, *elem, memo, depth + 1);
                e.saturating_mul(usize::try_from(*n).unwrap_or(usize::MAX))
            }
            (Some(Shape::Record), Some(DataType::FixedRecord(r))) => r
                .fields
                .iter()
                .filter_map(|f| self.index(&f.datatype))
                .map(|t| self.min_of(model, t, memo, depth + 1))
                .fold(0usize, usize::saturating_add),
            (Some(Shape::Variant { .. }), Some(DataType::VariantRecord(v))) => {
                self.index(&v.discriminant_type).map_or(0, |t| self.min_of(model, t, memo, depth + 1))
            }
            _ => 0,
        };
        if let Some(slot) = memo.get_mut(i) {
            *slot = Some(m);
        }
        m
    }
}

fn opaque(why: &str) -> Shape {
    Shape::Opaque { why: why.to_string() }
}

fn basic_boundary(bytes: usize) -> usize {
    if matches!(bytes, 1 | 2 | 4 | 8) { bytes } else { 1 }
}

/// Maps a basic representation to a Rust number from its size and interpretation.
fn basic(kind: BasicKind, size_bits: u32, endian: Endian) -> Shape {
    let big_endian = endian == Endian::Big;
    let rust = match (kind, size_bits) {
        (BasicKind::SignedInteger, 8) => "i8",
        (BasicKind::SignedInteger, 16) => "i16",
        (BasicKind::SignedInteger, 32) => "i32",
        (BasicKind::SignedInteger, 64) => "i64",
        (BasicKind::UnsignedInteger | BasicKind::Opaque, 8) => "u8",
        (BasicKind::UnsignedInteger, 16) => "u16",
        (BasicKind::UnsignedInteger, 32) => "u32",
        (BasicKind::UnsignedInteger, 64) => "u64",
        (BasicKind::Float, 32) => "f32",
        (BasicKind::Float, 64) => "f64",
        _ => return Shape::RawBasic { bytes: (size_bits as usize).div_ceil(8) },
    };
    Shape::Num(Num { rust, bytes: (size_bits / 8) as usize, big_endian })
}
