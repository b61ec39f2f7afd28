//! Shared by the integration tests: where the FOM corpus is, if anywhere.
#![allow(dead_code)]

pub mod datatypes;

use std::path::{Path, PathBuf};

/// `$FOM_CORPUS` (relative paths are taken from the workspace root, where CI runs), or
/// `None` after printing why the calling test does nothing.
pub fn corpus() -> Option<PathBuf> {
    let Some(dir) = std::env::var_os("FOM_CORPUS") else {
        println!("FOM_CORPUS is not set: skipping this corpus test");
        return None;
    };
    let dir = PathBuf::from(dir);
    let dir =
        if dir.is_relative() { Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(dir) } else { dir };
    if !dir.is_dir() {
        println!("FOM_CORPUS={} is not a directory: skipping this corpus test", dir.display());
        return None;
    }
    Some(dir)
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
