//! `cb3a-fom`: read HLA FOM modules into one plain model, and encode values the HLA way.
//!
//! ```no_run
//! let fom = cb3a_fom::load_modules(&["federations/uavsim/UAVSim.xml"]).expect("valid FOM");
//! let gps = fom.object_class("GPSENSOR").expect("declared");
//! for attr in fom.all_attributes(gps) {
//!     println!("{}: {}", attr.name, attr.datatype);
//! }
//! ```
//!
//! Layers, each readable on its own: [`parse_str`] / [`parse_file`] turn one file (any OMT
//! dialect) into an [`ObjectModel`] holding exactly what it declares; [`merge`] folds
//! modules and the standard MIM into the federation's model; [`codec`] encodes and decodes
//! values per IEEE 1516.2 for any datatype of a model.

mod error;
mod merge;
mod mim;
mod model;
mod parse;

pub mod codec;

pub use error::{FomError, FomErrorKind};
pub use merge::{load_modules, merge};
pub use mim::standard_mim;
pub use model::*;
pub use parse::{parse_file, parse_str};
