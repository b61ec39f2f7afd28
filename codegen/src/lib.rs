//! `cb3a-codegen`: typed Rust for the messages of an HLA FOM, generated from `build.rs`.
//!
//! Edit the FOM, rebuild, and every object class, interaction class and datatype is a Rust
//! type that encodes to the standard HLA wire format (IEEE 1516.2, OpenRTI/Pitch bytes).
//!
//! # Use
//!
//! `build.rs` of the user crate (with `cb3a-codegen` as a build-dependency):
//!
//! ```no_run
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     cb3a_codegen::Config::new()
//!         .fom_module("../federations/uavsim/UAVSim.xml")
//!         .out_name("uavsim")
//!         .generate()?;
//!     Ok(())
//! }
//! ```
//!
//! and in the crate (depending on `cb3a-fom`):
//!
//! ```ignore
//! mod uavsim {
//!     cb3a_fom::include_fom!("uavsim");
//! }
//! use cb3a_fom::typed::{HlaAttributeUpdate, HlaObjectClass};
//! use cb3a_fom::codec::HlaCodec;
//!
//! let mut gps = uavsim::objects::Gpsensor::default();
//! gps.latitude = 52.0;
//! let mut wire = Vec::new();
//! gps.to_update().encode_attributes(&mut wire); // (attribute index, bytes) pairs
//! let names = <uavsim::objects::Gpsensor as HlaObjectClass>::ATTRIBUTE_NAMES; // FOM spelling
//! ```
//!
//! `Config` merges the modules after the standard MIM (`cb3a_fom::load_modules`), writes
//! `$OUT_DIR/<out_name>.rs` only when its content changed, prints `cargo:rerun-if-changed`
//! for every module and one `cargo:warning` per identifier clash it resolved
//! (`.quiet_mim(true)` leaves out the standard MIM's own, which every federation shares).
//! [`generate_source`] does the same from a model in memory (the CLI's `cb3a fom gen`).
//!
//! # What is generated
//!
//! Three modules; generated code reaches the runtime only through `::cb3a_fom::__codegen`.
//!
//! * `types`: one item per datatype. Basic data: `i8`..`u64`, `f32`, `f64` from size and
//!   interpretation (byte order from the FOM: an `HLAinteger32LE` field encodes
//!   little-endian); simple data: `pub type X = <representation>;`; `HLAboolean`: `bool`;
//!   `HLAASCIIstring`/`HLAunicodeString` and look-alikes: `String`; arrays of octets: `Vec<u8>`
//!   (fixed: `[u8; N]`); enumerations: an open `enum` with one variant per enumerator plus
//!   `Unknown(raw)`, `to_raw`/`from_raw`/`fom_name`, `Default` = first enumerator; fixed
//!   records: structs; fixed arrays: `[T; N]` up to 32 elements, else a `Vec<T>` whose length
//!   the codec enforces (pads with defaults, or errors on decode); variable arrays: `Vec<T>`;
//!   variant records: an `enum` with one variant per alternative (carrying the discriminant
//!   too when several values select it, or for `HLAother`) plus `Unknown(disc, bytes)` when
//!   there is no `HLAother`. Custom encodings (RPR lengthless arrays, ...) become
//!   `pub struct X(pub Vec<u8>)`: the value's bytes after alignment, up to the end of the
//!   value — the hook for a hand-written codec. Records, enums, variants and opaque types
//!   implement `HlaCodec`; `types::codec::{encode_X, decode_X}` exist for every datatype,
//!   aliases included. Padding is computed at run time from the current position.
//! * `objects`: per class a struct with every attribute, inherited first, as a plain value,
//!   and `<Class>Update` with each as `Option<T>`; they implement `HlaObjectClass` and
//!   `HlaAttributeUpdate` (`cb3a_fom::typed`), attributes identified by index into
//!   `ATTRIBUTE_NAMES`.
//! * `interactions`: per class a struct with every parameter, implementing
//!   `HlaInteractionClass`.
//!
//! FOM names stay verbatim in constants (`CLASS_NAME`, `ATTRIBUTE_NAMES`, one
//! `pub const NAME: &str` per attribute or parameter, `FOM_NAME`); never derive a wire name
//! from a Rust name. FOM semantics become docs inside a `text` fence, so they never turn into
//! doctests, links or HTML.
//!
//! # Identifiers
//!
//! Names are split into words knowing the acronyms FOMs glue to lowercase words
//! (`HLAobjectRoot` -> `HlaObjectRoot` / `hla_object_root`, `RTIobjectId` -> `rti_object_id`),
//! then made keyword-safe (`type` -> `r#type`, `self` -> `self_`, `Self` -> `Self_`) and
//! digit-safe (`40km` -> `_40km`). Clashes are resolved in declaration order: classes with
//! the same leaf name take parent segments (`HLAfederate.HLAadjust` ->
//! `HlaFederateHlaAdjust`); enumerators take their value (`EntityTypeKind_10006`); other
//! names a counter (`_2`). Each resolution is reported.

#![cfg_attr(test, allow(clippy::unwrap_used))]

mod config;
mod emit;
mod error;
mod ident;
pub mod ipc;
mod names;
mod shape;

pub use config::Config;
pub use error::CodegenError;

use cb3a_fom::ObjectModel;

/// Generation options.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    /// Copy FOM `<semantics>` into the docs (on by default). FOM names are always there.
    pub docs: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { docs: true }
    }
}

/// Generated source and what the generator had to decide on its own.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Generated {
    pub source: String,
    /// One line per identifier clash resolved (printed as `cargo:warning` by [`Config`]).
    pub warnings: Vec<String>,
    /// Datatypes that became opaque bytes, and why (custom encodings and the like).
    pub notes: Vec<String>,
}

/// Generates the Rust source for a (merged) model, with the warnings and notes.
pub fn generate(model: &ObjectModel, opts: &Options) -> Result<Generated, CodegenError> {
    let shapes = shape::Shapes::analyse(model);
    let names = names::Names::assign(model);
    let ctx = emit::Ctx { model, shapes: &shapes, names: &names, docs: opts.docs };
    let source = emit::file(&ctx);
    let notes = model
        .datatypes
        .iter()
        .zip(&shapes.shapes)
        .filter_map(|(dt, s)| match s {
            shape::Shape::Opaque { why } => Some(format!("datatype `{}` is opaque bytes: {why}", dt.name())),
            _ => None,
        })
        .collect();
    Ok(Generated { source, warnings: names.warnings.clone(), notes })
}

/// Generates the Rust source for a (merged) model.
pub fn generate_source(model: &ObjectModel, opts: &Options) -> Result<String, CodegenError> {
    generate(model, opts).map(|g| g.source)
}
