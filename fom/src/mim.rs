//! Placeholder: the built-in MIM lands with issue 2.
use crate::{Dialect, ObjectModel};

pub fn standard_mim() -> ObjectModel {
    ObjectModel::empty(Dialect::Ieee1516_2010)
}
