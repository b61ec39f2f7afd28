//! Loading: SCXML text → element tree ([`xml`]) → validated [`Chart`] ([`build`], [`exec`]).

mod build;
mod check;
mod data;
mod exec;
mod invoke;
mod xml;

use std::path::Path;

use crate::error::LoadError;
use crate::model::Chart;

/// Loads and validates an SCXML file. `<data src>` paths resolve against the file's directory.
pub fn load_file(path: impl AsRef<Path>) -> Result<Chart, LoadError> {
    load_file_nested(path.as_ref(), 0)
}

/// A chart loaded for an `<invoke src>` `depth` levels below the first.
fn load_file_nested(path: impl AsRef<Path>, depth: usize) -> Result<Chart, LoadError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|source| LoadError::Io { file: path.display().to_string(), source })?;
    load_nested(&text, &path.display().to_string(), depth)
}

/// Loads and validates SCXML text. `origin` names the document in error messages; if it is a
/// path, `<data src>` resolves against its directory.
pub fn load_str(text: &str, origin: &str) -> Result<Chart, LoadError> {
    load_nested(text, origin, 0)
}

fn load_nested(text: &str, origin: &str, depth: usize) -> Result<Chart, LoadError> {
    let mut root = xml::parse(text).map_err(|(pos, problem)| LoadError::Invalid {
        file: origin.to_owned(),
        line: pos.line as usize,
        col: pos.col as usize,
        problem: Box::new(problem),
    })?;
    build::build(&mut root, origin, depth)
}
