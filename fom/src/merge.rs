//! Placeholder: merging lands with issue 2.
use crate::{FomError, ObjectModel};
use std::path::Path;

pub fn merge(modules: &[ObjectModel]) -> Result<ObjectModel, FomError> {
    Ok(modules.first().cloned().unwrap_or_else(crate::standard_mim))
}

pub fn load_modules<P: AsRef<Path>>(paths: &[P]) -> Result<ObjectModel, FomError> {
    let mut mods = vec![crate::standard_mim()];
    for p in paths {
        mods.push(crate::parse_file(p)?);
    }
    merge(&mods)
}
