//! Placeholder: the parser lands with issue 2.
use crate::{FomError, FomErrorKind, Location, ObjectModel};
use std::path::Path;

pub fn parse_str(_text: &str, file: &str) -> Result<ObjectModel, FomError> {
    Err(FomError {
        location: Location { file: file.into(), line: 1, column: 1 },
        kind: FomErrorKind::Other("parser not built yet".into()),
    })
}

pub fn parse_file(path: impl AsRef<Path>) -> Result<ObjectModel, FomError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| FomError {
        location: Location { file: path.display().to_string().into(), line: 0, column: 0 },
        kind: FomErrorKind::Other(e.to_string()),
    })?;
    parse_str(&text, &path.display().to_string())
}
