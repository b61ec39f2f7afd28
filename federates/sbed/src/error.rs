//! Typed errors of the loader.

use thiserror::Error;

/// Why a chart could not be loaded. Every variant that comes from the document names the file,
/// line and column of the offending element.
#[derive(Debug, Error)]
pub enum LoadError {
    /// The file could not be read.
    #[error("{file}: cannot read: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    /// The document is malformed or inconsistent.
    #[error("{file}:{line}:{col}: {problem}")]
    Invalid { file: String, line: usize, col: usize, problem: Box<Problem> },
}

impl LoadError {
    /// The problem, when the error comes from the document.
    pub fn problem(&self) -> Option<&Problem> {
        match self {
            LoadError::Invalid { problem, .. } => Some(problem),
            LoadError::Io { .. } => None,
        }
    }

    /// `(line, column)` of the offending element, when the error comes from the document.
    pub fn position(&self) -> Option<(usize, usize)> {
        match self {
            LoadError::Invalid { line, col, .. } => Some((*line, *col)),
            LoadError::Io { .. } => None,
        }
    }
}

/// What is wrong with a document.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum Problem {
    /// The text is not well-formed XML.
    #[error("XML is not well-formed: {0}")]
    Xml(String),
    /// The root element is not `<scxml>`.
    #[error("the root element must be <scxml>, found <{0}>")]
    NotScxml(String),
    /// An SCXML feature this interpreter deliberately does not implement.
    #[error("<{element}> is not supported: {why}")]
    Unsupported { element: String, why: String },
    /// An element that SCXML does not allow in this place.
    #[error("<{child}> is not allowed inside <{parent}>")]
    UnexpectedChild { child: String, parent: String },
    /// An attribute SCXML does not define for this element (usually a typo, e.g. `traget`).
    #[error("<{element}> has no attribute `{attr}` (allowed: {allowed})")]
    UnknownAttr { element: String, attr: String, allowed: String },
    /// A required attribute is absent.
    #[error("<{element}> needs the attribute `{attr}`")]
    MissingAttr { element: String, attr: String },
    /// An attribute has a value that is not allowed.
    #[error("attribute `{attr}` of <{element}> has bad value `{value}`: {why}")]
    BadAttr { element: String, attr: String, value: String, why: String },
    /// Two states share an id.
    #[error("duplicate id `{id}` (first used at line {first_line})")]
    DuplicateId { id: String, first_line: usize },
    /// A transition, `initial` attribute or `In()` names a state that does not exist.
    #[error("`{attr}` names `{id}`, which is not a state of this chart")]
    UnknownState { attr: String, id: String },
    /// An expression does not parse.
    #[error("bad expression in `{attr}` (`{text}`), at character {offset}: {message}")]
    BadExpr { attr: String, text: String, offset: usize, message: String },
    /// A structural rule of SCXML is broken (initial not a descendant, history without default…).
    #[error("{0}")]
    Inconsistent(String),
}
