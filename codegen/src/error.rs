//! Errors of code generation.

use std::path::PathBuf;

/// Code could not be generated or written.
#[derive(Debug, thiserror::Error)]
pub enum CodegenError {
    /// `Config::generate` was called with neither a `fom_module` nor an `out_name`.
    #[error("no FOM module given: call Config::fom_module(path), or out_name(..) for the MIM alone")]
    NoModules,
    /// The output name would not be a plain file name in `OUT_DIR`.
    #[error("output name `{0}` is not a plain file name (no path separators)")]
    BadOutName(String),
    /// Neither `out_dir` nor the `OUT_DIR` environment variable (set by cargo for build.rs).
    #[error("OUT_DIR is not set: call Config::generate from build.rs, or set Config::out_dir")]
    NoOutDir,
    /// A FOM module could not be read, parsed or merged (the error names file, line, column).
    #[error("reading FOM modules: {0}")]
    Fom(#[from] Box<cb3a_fom::FomError>),
    /// The generated file could not be written.
    #[error("writing {}: {source}", path.display())]
    Write { path: PathBuf, source: std::io::Error },
}
