//! Errors of FOM reading and merging: every one says where (file, line, column) and what.
use crate::Location;

/// A FOM could not be read or merged. Displays as `file:line:col: message`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{location}: {kind}")]
pub struct FomError {
    pub location: Location,
    pub kind: FomErrorKind,
}

impl FomError {
    pub(crate) fn new(location: Location, kind: FomErrorKind) -> Self {
        FomError { location, kind }
    }
}

/// What went wrong. Tests and tools may match on these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FomErrorKind {
    /// The file could not be read.
    #[error("cannot read file: {detail}")]
    Io { detail: String },

    /// The text is not well-formed XML; `detail` says what was expected and what was found.
    #[error("XML is not well-formed: {detail}")]
    NotWellFormed { detail: String },

    /// The text is not a FOM format this reader understands (OMT `.omt`, an XSD, ...).
    #[error("unsupported format: {found}")]
    UnsupportedFormat { found: String },

    /// Elements (XML) or lists (`.fed`) nest deeper than the reader accepts. Real FOMs nest a
    /// dozen levels; the limit keeps a hostile file from exhausting the stack or memory.
    #[error("nested more than {limit} levels deep")]
    TooDeep { limit: usize },

    /// An HLA 1.3 `.fed` file breaks the FED grammar (unbalanced parentheses, stray text).
    #[error("HLA 1.3 FED syntax error: {detail}")]
    FedSyntax { detail: String },

    /// A required child element or XML attribute is absent.
    #[error("<{element}> has no {field} (expected a <{field}> child or a {field}=\"...\" attribute)")]
    Missing { element: String, field: String },

    /// A required value is present but empty.
    #[error("<{element}> has an empty {field}")]
    Empty { element: String, field: String },

    /// A number that does not parse (or is out of range) where one is required.
    #[error("{field} of <{element}> must be {expected}, found `{value}`")]
    BadNumber { element: String, field: String, value: String, expected: &'static str },

    /// An array cardinality that is none of `Dynamic`, `N`, `[lo..hi]`, `(lo..hi)`.
    #[error("bad cardinality `{value}`: expected `Dynamic`, a count, or `[lo..hi]` per dimension")]
    BadCardinality { value: String },

    /// An `endian` that is neither Big nor Little.
    #[error("bad endian `{value}`: expected `Big` or `Little`")]
    BadEndian { value: String },

    /// An enumerated property (order, sharing, updateType, FED transport) with an unknown value.
    #[error("bad {field} `{value}`: expected one of {expected}")]
    BadValue { field: String, value: String, expected: &'static str },

    /// Something declared twice in one module with different definitions.
    #[error("duplicate {what} `{name}` (first declared at {first})")]
    Duplicate { what: &'static str, name: String, first: Location },

    /// A datatype name that no module of the federation defines.
    #[error("unresolved datatype `{name}` referenced by {used_by}")]
    UnresolvedDatatype { name: String, used_by: String },

    /// A referenced datatype exists but is of the wrong kind (e.g. a simple type's representation
    /// that is not a basic representation).
    #[error("datatype `{name}` referenced by {used_by} is a {found}, expected a {expected}")]
    WrongDatatypeKind { name: String, used_by: String, found: &'static str, expected: &'static str },

    /// A variant alternative names an enumerator its discriminant type does not have.
    #[error("enumerator `{name}` is not in `{enumeration}` (used by {used_by})")]
    UnresolvedEnumerator { name: String, enumeration: String, used_by: String },

    /// A reference to a routing space, dimension or transportation nobody declares.
    #[error("undefined {what} `{name}`")]
    Undefined { what: &'static str, name: String },

    /// An enumerator's value does not fit the enumeration's representation. `enumerator` is
    /// qualified by its enumeration: `Small.B`.
    #[error("enumerator `{enumerator}` is {value}, which does not fit its representation {representation}")]
    EnumeratorOutOfRange { enumerator: String, value: String, representation: String },

    /// Two alternatives of a variant record select the same enumerator (or both `HLAother`):
    /// a value with that discriminant could not say which one it carries.
    #[error("alternatives `{}` and `{}` of variant record {variant} both select `{selector}`", alternatives[0], alternatives[1])]
    OverlappingAlternatives { variant: String, selector: String, alternatives: Box<[String; 2]> },

    /// A `[First .. Last]` selector whose First is declared after its Last; `range` as
    /// written: `[C .. A]`.
    #[error(
        "alternative `{alternative}` of variant record {variant} selects `{range}`, which runs backwards (its first enumerator is declared after its last)"
    )]
    BackwardRange { variant: String, alternative: String, range: String },

    /// A datatype that holds itself by value (record field, non-empty array element,
    /// variant alternative): no finite value has it. Holding it through a variable array
    /// that may be empty is how a recursive type is written.
    #[error(
        "datatype `{name}` contains itself by value ({cycle}): no finite value has this type; hold it through an HLAvariableArray that may be empty"
    )]
    ContainsItself { name: String, cycle: String },

    /// An element of the OMT namespace that no OMT edition defines. With a suggestion it
    /// is a misspelling (an error: `<datatype>` would otherwise leave the type empty);
    /// without one it is only a warning, in [`ObjectModel::warnings`](crate::ObjectModel).
    #[error("unknown OMT element <{name}>{}", match suggestion {
        Some(s) => format!(": did you mean <{s}>?"),
        None => " (not in any OMT edition this reader knows; ignored)".to_string(),
    })]
    UnknownElement { name: String, suggestion: Option<&'static str> },

    /// Two modules define the same thing differently. `first` and the error's location name both files.
    #[error("conflicting definitions of {what} `{name}`: first defined at {first}")]
    ConflictingDefinition { what: &'static str, name: String, first: Location },
}
