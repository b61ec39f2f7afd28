//! Loading: SCXML text → element tree ([`xml`]) → validated [`Chart`] ([`build`], [`exec`]).

mod build;
mod check;
mod data;
mod exec;
mod xml;

use std::path::Path;

use crate::error::LoadError;
use crate::model::Chart;

/// Loads and validates an SCXML file. `<data src>` paths resolve against the file's directory.
pub fn load_file(path: impl AsRef<Path>) -> Result<Chart, LoadError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|source| LoadError::Io { file: path.display().to_string(), source })?;
    load_str(&text, &path.display().to_string())
}

/// Loads and validates SCXML text. `origin` names the document in error messages; if it is a
/// path, `<data src>` resolves against its directory.
pub fn load_str(text: &str, origin: &str) -> Result<Chart, LoadError> {
    let root = xml::parse(text).map_err(|(pos, problem)| LoadError::Invalid {
        file: origin.to_owned(),
        line: pos.line,
        col: pos.col,
        problem: Box::new(problem),
    })?;
    build::build(&root, origin)
}
