//! The object model: what a FOM module declares, and what a federation's merged FOM holds.
//!
//! One type serves both: a parsed module is an [`ObjectModel`] holding exactly what its
//! file declares (scaffolding re-declarations included); [`crate::merge`] folds several
//! modules plus the standard MIM into one [`ObjectModel`] in which every class is unique
//! by qualified name. Nothing here does I/O; codegen and the RTI read only this model.

use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;

/// Where something was declared: file, 1-based line and column. Line 0 means "the file
/// as a whole" (it could not be read), shown as the file name alone.
#[derive(Debug, Clone, PartialEq, Eq, Hash, Default)]
pub struct Location {
    pub file: Arc<str>,
    pub line: u32,
    pub column: u32,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            // `file:0:0` would send an editor to a position that does not exist.
            return write!(f, "{}", self.file);
        }
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// Which OMT schema a file follows. Sniffed from content, never from the namespace alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Dialect {
    /// IEEE 1516-2000: names and properties in XML attributes (`DTDversion="1516.2"`).
    Ieee1516_2000,
    /// IEEE 1516-2010 (HLA Evolved): names in child elements.
    Ieee1516_2010,
    /// IEEE 1516-2025 (HLA 4): element style, 2025 namespace.
    Ieee1516_2025,
    /// HLA 1.3 `.fed` (Lisp-like FED file).
    Hla13Fed,
}

/// Module identification (the `<modelIdentification>` block).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelIdentification {
    pub name: String,
    pub model_type: String,
    pub version: String,
    pub date: String,
    pub sponsor: String,
    pub description: String,
}

/// `order` of an attribute or interaction class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Order {
    #[default]
    Receive,
    TimeStamp,
}

/// `sharing` of a class, attribute or interaction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Sharing {
    Publish,
    Subscribe,
    PublishSubscribe,
    #[default]
    Neither,
}

/// `updateType` of an attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum UpdateType {
    Static,
    Periodic,
    Conditional,
    #[default]
    NA,
}

/// An object class attribute as declared.
#[derive(Debug, Clone, PartialEq)]
pub struct Attribute {
    pub name: String,
    /// Name of the datatype (`NA` or empty when the FOM gives none, e.g. HLA 1.3).
    pub datatype: String,
    pub update_type: UpdateType,
    pub update_condition: String,
    pub ownership: String,
    pub sharing: Sharing,
    /// Transportation type name (`HLAreliable`, `HLAbestEffort`, or a FOM-defined one).
    pub transportation: String,
    pub order: Order,
    pub dimensions: Vec<String>,
    pub semantics: String,
    pub location: Location,
}

/// An object class. `parent` indexes [`ObjectModel::object_classes`]; the root has none.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectClass {
    /// Leaf name, e.g. `Aircraft`.
    pub name: String,
    /// Dotted path from the root, e.g. `HLAobjectRoot.BaseEntity.PhysicalEntity.Platform.Aircraft`.
    pub qualified_name: String,
    pub parent: Option<usize>,
    pub sharing: Sharing,
    pub semantics: String,
    /// Attributes declared on this class only (inherited ones live on the ancestors).
    pub attributes: Vec<Attribute>,
    pub location: Location,
}

/// An interaction parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub datatype: String,
    pub semantics: String,
    pub location: Location,
}

/// An interaction class. `parent` indexes [`ObjectModel::interaction_classes`].
#[derive(Debug, Clone, PartialEq)]
pub struct InteractionClass {
    pub name: String,
    pub qualified_name: String,
    pub parent: Option<usize>,
    pub sharing: Sharing,
    pub transportation: String,
    pub order: Order,
    pub dimensions: Vec<String>,
    pub semantics: String,
    /// Parameters declared on this class only.
    pub parameters: Vec<Parameter>,
    pub location: Location,
}

/// Byte order of a basic representation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Endian {
    Big,
    Little,
}

/// How the bits of a basic representation are to be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BasicKind {
    SignedInteger,
    UnsignedInteger,
    Float,
    /// Size and order known, interpretation not: carried as raw octets.
    Opaque,
}

/// `<basicData>`: a fixed-size representation.
#[derive(Debug, Clone, PartialEq)]
pub struct BasicData {
    pub name: String,
    pub size_bits: u32,
    pub interpretation: String,
    pub endian: Endian,
    pub encoding: String,
    /// Classified from name, interpretation and encoding text.
    pub kind: BasicKind,
    pub location: Location,
}

/// `<simpleData>`: a named use of a basic representation.
#[derive(Debug, Clone, PartialEq)]
pub struct SimpleData {
    pub name: String,
    pub representation: String,
    pub units: String,
    pub resolution: String,
    pub accuracy: String,
    pub semantics: String,
    pub location: Location,
}

/// One enumerator; a few FOMs give several values to one name.
#[derive(Debug, Clone, PartialEq)]
pub struct Enumerator {
    pub name: String,
    pub values: Vec<i64>,
}

/// `<enumeratedData>`.
#[derive(Debug, Clone, PartialEq)]
pub struct EnumeratedData {
    pub name: String,
    pub representation: String,
    pub enumerators: Vec<Enumerator>,
    pub semantics: String,
    pub location: Location,
}

/// One dimension of an array's cardinality.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Cardinality {
    /// A fixed element count (MIM's `HLAtoken` has 0).
    Fixed(u64),
    /// `Dynamic`: any count.
    Dynamic,
    /// `[lo..hi]` (or Portico's `(lo..hi)`): a bounded count.
    Range(u64, u64),
}

/// How an array is laid out on the wire.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ArrayEncoding {
    /// `HLAfixedArray`: elements back to back, no count.
    Fixed,
    /// `HLAvariableArray`: HLAinteger32BE count, then elements.
    Variable,
    /// Anything else (e.g. RPR's `RPRlengthlessArray`): opaque to the standard codec.
    Custom(String),
}

/// `<arrayData>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ArrayData {
    pub name: String,
    pub element_type: String,
    /// One entry per dimension (multi-dimensional arrays have several).
    pub cardinality: Vec<Cardinality>,
    pub encoding: ArrayEncoding,
    pub semantics: String,
    pub location: Location,
}

/// A field of a fixed record.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    pub name: String,
    pub datatype: String,
    pub semantics: String,
}

/// How a record is laid out on the wire.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum RecordEncoding {
    /// `HLAfixedRecord`.
    Fixed,
    /// Anything else: opaque to the standard codec.
    Custom(String),
}

/// `<fixedRecordData>`.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedRecordData {
    pub name: String,
    pub encoding: RecordEncoding,
    pub fields: Vec<Field>,
    pub semantics: String,
    pub location: Location,
}

/// Which discriminant values select an alternative.
#[derive(Debug, Clone, PartialEq)]
pub enum EnumeratorSelector {
    /// One enumerator by name.
    Name(String),
    /// `[First .. Last]`: every enumerator from First to Last in declaration order.
    Range(String, String),
    /// `HLAother`: every value no other alternative names.
    Other,
}

/// One alternative of a variant record.
#[derive(Debug, Clone, PartialEq)]
pub struct Alternative {
    pub selectors: Vec<EnumeratorSelector>,
    pub name: String,
    /// `None` for `NA`: the alternative carries no value.
    pub datatype: Option<String>,
    pub semantics: String,
}

/// How a variant record is laid out on the wire.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum VariantEncoding {
    /// `HLAvariantRecord`.
    Variant,
    /// `HLAextendableVariantRecord` (HLA 4): the alternative is preceded by its byte length.
    Extendable,
    /// Anything else: opaque to the standard codec.
    Custom(String),
}

/// `<variantRecordData>`.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantRecordData {
    pub name: String,
    pub discriminant: String,
    /// The enumerated datatype of the discriminant.
    pub discriminant_type: String,
    pub alternatives: Vec<Alternative>,
    pub encoding: VariantEncoding,
    pub semantics: String,
    pub location: Location,
}

/// Any datatype of the OMT datatype tables.
#[derive(Debug, Clone, PartialEq)]
pub enum DataType {
    Basic(BasicData),
    Simple(SimpleData),
    Enumerated(EnumeratedData),
    Array(ArrayData),
    FixedRecord(FixedRecordData),
    VariantRecord(VariantRecordData),
}

impl DataType {
    pub fn name(&self) -> &str {
        match self {
            DataType::Basic(d) => &d.name,
            DataType::Simple(d) => &d.name,
            DataType::Enumerated(d) => &d.name,
            DataType::Array(d) => &d.name,
            DataType::FixedRecord(d) => &d.name,
            DataType::VariantRecord(d) => &d.name,
        }
    }

    pub fn location(&self) -> &Location {
        match self {
            DataType::Basic(d) => &d.location,
            DataType::Simple(d) => &d.location,
            DataType::Enumerated(d) => &d.location,
            DataType::Array(d) => &d.location,
            DataType::FixedRecord(d) => &d.location,
            DataType::VariantRecord(d) => &d.location,
        }
    }

    /// The OMT table this datatype belongs to, as named in the XML (`basicData`, ...).
    pub fn table(&self) -> &'static str {
        match self {
            DataType::Basic(_) => "basicData",
            DataType::Simple(_) => "simpleData",
            DataType::Enumerated(_) => "enumeratedData",
            DataType::Array(_) => "arrayData",
            DataType::FixedRecord(_) => "fixedRecordData",
            DataType::VariantRecord(_) => "variantRecordData",
        }
    }
}

/// A `<dimension>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Dimension {
    pub name: String,
    pub datatype: String,
    pub upper_bound: Option<u64>,
    pub normalization: String,
    pub value: String,
    pub location: Location,
}

/// A `<transportation>` type.
#[derive(Debug, Clone, PartialEq)]
pub struct Transportation {
    pub name: String,
    /// `true` for reliable delivery (HLAreliable-like).
    pub reliable: bool,
    pub semantics: String,
}

/// `<time>`: the datatypes of timestamps and lookahead.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TimeRepresentation {
    pub timestamp_datatype: String,
    pub lookahead_datatype: String,
}

/// A `<synchronizationPoint>` declared by the FOM.
#[derive(Debug, Clone, PartialEq)]
pub struct SynchronizationPoint {
    pub label: String,
    pub datatype: String,
    pub semantics: String,
}

/// A `<note>`: free text that other elements refer to by name.
#[derive(Debug, Clone, PartialEq)]
pub struct Note {
    pub label: String,
    pub semantics: String,
}

/// A FOM module as declared in one file, or a merged federation object model.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectModel {
    /// Files this model came from, in merge order.
    pub sources: Vec<Arc<str>>,
    pub dialect: Dialect,
    pub identification: ModelIdentification,
    /// Object classes in document order; parents precede children.
    pub object_classes: Vec<ObjectClass>,
    /// Interaction classes in document order; parents precede children.
    pub interaction_classes: Vec<InteractionClass>,
    /// Datatypes in document order.
    pub datatypes: Vec<DataType>,
    pub dimensions: Vec<Dimension>,
    pub transportations: Vec<Transportation>,
    pub time: Option<TimeRepresentation>,
    pub synchronization_points: Vec<SynchronizationPoint>,
    pub notes: Vec<Note>,
    /// What the reader accepted but a user should hear about (elements of the OMT namespace
    /// this reader does not know, which a newer schema may define), each with its place.
    /// `cb3a fom check` prints them; `cb3a_codegen::Config` passes them on as cargo warnings.
    pub warnings: Vec<crate::FomError>,
    /// Name -> index into `datatypes`; rebuilt by [`ObjectModel::reindex`].
    datatype_index: BTreeMap<String, usize>,
}

impl ObjectModel {
    /// An empty model of the given dialect, with no sources.
    pub fn empty(dialect: Dialect) -> Self {
        ObjectModel {
            sources: Vec::new(),
            dialect,
            identification: ModelIdentification::default(),
            object_classes: Vec::new(),
            interaction_classes: Vec::new(),
            datatypes: Vec::new(),
            dimensions: Vec::new(),
            transportations: Vec::new(),
            time: None,
            synchronization_points: Vec::new(),
            notes: Vec::new(),
            warnings: Vec::new(),
            datatype_index: BTreeMap::new(),
        }
    }

    /// Rebuilds the datatype name index; call after editing `datatypes` directly.
    /// When a name occurs twice the first declaration wins (as lookups in OpenRTI do).
    pub fn reindex(&mut self) {
        self.datatype_index.clear();
        for (i, dt) in self.datatypes.iter().enumerate() {
            self.datatype_index.entry(dt.name().to_string()).or_insert(i);
        }
    }

    /// The datatype of that name, if the model has it.
    pub fn datatype(&self, name: &str) -> Option<&DataType> {
        match self.datatype_index.get(name) {
            Some(&i) => self.datatypes.get(i),
            // Unindexed model (built by hand): fall back to a scan.
            None if self.datatype_index.len() != self.datatypes.len() => {
                self.datatypes.iter().find(|d| d.name() == name)
            }
            None => None,
        }
    }

    /// The object class with this qualified name; `HLAobjectRoot.` may be omitted.
    pub fn object_class(&self, name: &str) -> Option<usize> {
        find_class(self.object_classes.iter().map(|c| c.qualified_name.as_str()), name, "HLAobjectRoot")
    }

    /// The interaction class with this qualified name; `HLAinteractionRoot.` may be omitted.
    pub fn interaction_class(&self, name: &str) -> Option<usize> {
        find_class(
            self.interaction_classes.iter().map(|c| c.qualified_name.as_str()),
            name,
            "HLAinteractionRoot",
        )
    }

    /// All attributes of an object class, inherited first (root's first), then its own.
    pub fn all_attributes(&self, class: usize) -> Vec<&Attribute> {
        let mut chain = Vec::new();
        let mut cur = Some(class);
        while let Some(i) = cur {
            let Some(c) = self.object_classes.get(i) else { break };
            chain.push(c);
            cur = c.parent;
            if chain.len() > self.object_classes.len() {
                break; // a cycle cannot come from the parser; guard hand-built models anyway
            }
        }
        chain.iter().rev().flat_map(|c| c.attributes.iter()).collect()
    }

    /// All parameters of an interaction class, inherited first, then its own.
    pub fn all_parameters(&self, class: usize) -> Vec<&Parameter> {
        let mut chain = Vec::new();
        let mut cur = Some(class);
        while let Some(i) = cur {
            let Some(c) = self.interaction_classes.get(i) else { break };
            chain.push(c);
            cur = c.parent;
            if chain.len() > self.interaction_classes.len() {
                break;
            }
        }
        chain.iter().rev().flat_map(|c| c.parameters.iter()).collect()
    }
}

fn find_class<'a>(mut names: impl Iterator<Item = &'a str>, wanted: &str, root: &str) -> Option<usize> {
    let with_root;
    let wanted = if wanted == root || wanted.starts_with(&format!("{root}.")) {
        wanted
    } else {
        with_root = format!("{root}.{wanted}");
        with_root.as_str()
    };
    names.position(|n| n == wanted)
}
