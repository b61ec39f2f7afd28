//! Shared by the integration tests: where the FOM corpus is, if anywhere.
#![allow(dead_code)]

pub mod datatypes;

use std::path::{Path, PathBuf};

/// `$FOM_CORPUS` (relative paths are taken from the workspace root, where CI runs), or
/// `None` after printing why the calling test does nothing. Under CI an unset variable fails
/// the test, and a set one naming nothing always does (see `cb3a_test_support::fixtures`).
pub fn corpus() -> Option<PathBuf> {
    cb3a_test_support::fixtures::fixture("FOM_CORPUS", workspace_root(), "the FOM corpus")
}

/// `$CB3A_SHARED` under the same rules.
pub fn shared() -> Option<PathBuf> {
    cb3a_test_support::fixtures::fixture("CB3A_SHARED", workspace_root(), "the shared reference folder")
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every `.xml` and `.fed` file under `dir`, sorted.
pub fn fom_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else { continue };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else if p.extension().is_some_and(|x| x == "xml" || x == "fed") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}
