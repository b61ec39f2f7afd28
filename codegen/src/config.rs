//! The `build.rs` driver: read modules, generate, write into `OUT_DIR` only on change,
//! and talk to cargo (`rerun-if-changed`, `warning`). The only part of the crate that
//! does I/O.

use std::path::{Path, PathBuf};

use crate::{CodegenError, Generated, Options, generate};

/// Builder used from `build.rs`; see the crate docs.
#[derive(Debug, Clone, Default)]
pub struct Config {
    modules: Vec<PathBuf>,
    out_name: Option<String>,
    out_dir: Option<PathBuf>,
    options: Options,
    cargo_messages: bool,
    quiet_mim: bool,
}

impl Config {
    /// A builder that prints cargo directives (as `build.rs` needs).
    pub fn new() -> Self {
        Config { cargo_messages: true, ..Config::default() }
    }

    /// Adds a FOM module; modules merge in the order given, after the standard MIM.
    pub fn fom_module(mut self, path: impl AsRef<Path>) -> Self {
        self.modules.push(path.as_ref().to_path_buf());
        self
    }

    /// Adds several FOM modules.
    pub fn fom_modules<P: AsRef<Path>>(mut self, paths: impl IntoIterator<Item = P>) -> Self {
        self.modules.extend(paths.into_iter().map(|p| p.as_ref().to_path_buf()));
        self
    }

    /// The output is `<OUT_DIR>/<name>.rs`, pulled in by `cb3a_fom::include_fom!("<name>")`.
    /// Default: the first module's file stem.
    pub fn out_name(mut self, name: impl Into<String>) -> Self {
        self.out_name = Some(name.into());
        self
    }

    /// Writes somewhere other than `$OUT_DIR` (tests, tools).
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Generation options (docs on or off).
    pub fn options(mut self, options: Options) -> Self {
        self.options = options;
        self
    }

    /// Leaves out the warnings for clashes inside the standard MIM itself (its duplicate
    /// leaf names such as `HLAadjust`, resolved the same way for every federation), so a
    /// user crate's build shows only the clashes its own modules cause. Off by default.
    pub fn quiet_mim(mut self, on: bool) -> Self {
        self.quiet_mim = on;
        self
    }

    /// Whether to print `cargo:` directives on stdout (on by default; off for tools).
    pub fn cargo_messages(mut self, on: bool) -> Self {
        self.cargo_messages = on;
        self
    }

    /// Reads the modules, generates the code and writes it if it changed. Returns the
    /// path of the generated file. With no module but an `out_name`, the output is the
    /// standard MIM alone.
    pub fn generate(&self) -> Result<PathBuf, CodegenError> {
        for m in &self.modules {
            self.say(&format!("cargo:rerun-if-changed={}", m.display()));
        }
        let name = match (&self.out_name, self.modules.first()) {
            (Some(n), _) => n.clone(),
            (None, Some(first)) => {
                first.file_stem().and_then(|s| s.to_str()).map(str::to_string).unwrap_or_default()
            }
            (None, None) => return Err(CodegenError::NoModules),
        };
        if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
            return Err(CodegenError::BadOutName(name));
        }
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR").map(PathBuf::from).ok_or(CodegenError::NoOutDir)?,
        };
        let model = cb3a_fom::load_modules(&self.modules).map_err(Box::new)?;
        let generated = generate(&model, &self.options)?;
        for w in self.reported(&model, &generated)? {
            self.say(&format!("cargo:warning=cb3a-codegen ({name}): {w}"));
        }
        let path = dir.join(format!("{name}.rs"));
        write_if_changed(&path, &generated.source)?;
        Ok(path)
    }

    /// Everything the build should show: what the FOM reader only warned about (elements it
    /// does not know, with file:line:col), then the identifier clashes.
    fn reported(
        &self,
        model: &cb3a_fom::ObjectModel,
        generated: &Generated,
    ) -> Result<Vec<String>, CodegenError> {
        let mut out: Vec<String> = model.warnings.iter().map(ToString::to_string).collect();
        out.extend(self.warnings(generated)?);
        Ok(out)
    }

    /// The clash warnings to report, without the MIM's own when `quiet_mim` is set.
    fn warnings(&self, generated: &Generated) -> Result<Vec<String>, CodegenError> {
        let mim = match self.quiet_mim {
            true => generate(&cb3a_fom::standard_mim(), &self.options)?.warnings,
            false => Vec::new(),
        };
        Ok(generated.warnings.iter().filter(|w| !mim.contains(w)).cloned().collect())
    }

    fn say(&self, line: &str) {
        if self.cargo_messages {
            // One directive per line: a newline inside would end it early.
            println!("{}", line.replace(['\n', '\r'], " "));
        }
    }
}

/// Leaves the file (and its mtime) alone when the content is the same, so an unchanged
/// FOM does not make cargo rebuild the user's crate.
fn write_if_changed(path: &Path, content: &str) -> Result<(), CodegenError> {
    if std::fs::read(path).is_ok_and(|old| old == content.as_bytes()) {
        return Ok(());
    }
    std::fs::write(path, content).map_err(|source| CodegenError::Write { path: path.to_path_buf(), source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unchanged_content_is_not_rewritten() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.rs");
        write_if_changed(&path, "a").unwrap();
        let before = std::fs::metadata(&path).unwrap().modified().unwrap();
        std::thread::sleep(std::time::Duration::from_millis(20));
        write_if_changed(&path, "a").unwrap();
        assert_eq!(std::fs::metadata(&path).unwrap().modified().unwrap(), before);
        write_if_changed(&path, "b").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "b");
    }

    #[test]
    fn quiet_mim_drops_only_the_standard_mim_clashes() {
        let mim = generate(&cb3a_fom::standard_mim(), &Options::default()).unwrap();
        assert!(mim.warnings.iter().any(|w| w.contains("HLAadjust")), "{:?}", mim.warnings);
        let mut with_own = mim.clone();
        with_own.warnings.push("enumerator of `X` `a-b` is `AB_2` (`AB` was taken)".into());
        let loud = Config::new().warnings(&with_own).unwrap();
        assert_eq!(loud.len(), mim.warnings.len() + 1);
        let quiet = Config::new().quiet_mim(true).warnings(&with_own).unwrap();
        assert_eq!(quiet, ["enumerator of `X` `a-b` is `AB_2` (`AB` was taken)"]);
    }

    const VEHICLE: &str = "<objectModel xmlns=\"http://standards.ieee.org/IEEE1516-2010\">\n<dataTypes><fixedRecordDataTypes>\n<fixedRecordData><name>Vehicle</name>FIELDS</fixedRecordData>\n</fixedRecordDataTypes></dataTypes>\n</objectModel>\n";

    fn fom_file(dir: &Path, fields: &str) -> PathBuf {
        let path = dir.join("v.xml");
        std::fs::write(&path, VEHICLE.replace("FIELDS", fields)).unwrap();
        path
    }

    #[test]
    fn unknown_fom_elements_reach_the_build_as_warnings() {
        let dir = tempfile::tempdir().unwrap();
        let fields = "<field><name>a</name><dataType>HLAoctet</dataType><vendorNote>x</vendorNote></field>";
        let path = fom_file(dir.path(), fields);
        let model = cb3a_fom::load_modules(&[&path]).unwrap();
        let generated = generate(&model, &Options::default()).unwrap();
        let reported = Config::new().quiet_mim(true).reported(&model, &generated).unwrap();
        assert_eq!(reported.len(), 1, "{reported:?}");
        assert!(reported[0].contains("v.xml:3:") && reported[0].contains("<vendorNote>"), "{reported:?}");
    }

    #[test]
    fn a_record_containing_itself_by_value_stops_the_build_as_check_does() {
        let dir = tempfile::tempdir().unwrap();
        let path = fom_file(dir.path(), "<field><name>next</name><dataType>Vehicle</dataType></field>");
        let config = Config::new().cargo_messages(false).fom_module(&path).out_dir(dir.path());
        match config.generate() {
            Err(CodegenError::Fom(e)) => {
                assert!(matches!(e.kind, cb3a_fom::FomErrorKind::ContainsItself { .. }), "{e}");
                assert_eq!(e.location.line, 3, "{e}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn missing_modules_and_bad_names_are_typed_errors() {
        assert!(matches!(Config::new().cargo_messages(false).generate(), Err(CodegenError::NoModules)));
        let c = Config::new().cargo_messages(false).fom_module("x.xml").out_name("a/b").out_dir(".");
        assert!(matches!(c.generate(), Err(CodegenError::BadOutName(_))));
    }
}
