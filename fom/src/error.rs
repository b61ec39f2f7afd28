//! Errors of FOM reading and merging. (Placeholder until the parser lands.)
use crate::Location;

/// A FOM could not be read or merged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{location}: {kind}")]
pub struct FomError {
    pub location: Location,
    pub kind: FomErrorKind,
}

/// What went wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FomErrorKind {
    #[error("{0}")]
    Other(String),
}
