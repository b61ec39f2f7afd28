//! Conformance fixtures come from outside the repository (`../shared`, through the variables
//! `scripts/test.sh` sets). The rules: a variable that is set but names nothing is always a
//! failure; an unset one is a failure under CI (`CI=true`) and a printed skip elsewhere; and
//! every suite says how many files or cases it ran.

use std::path::{Path, PathBuf};

/// The directory (or file) `$var` names, relative paths taken from `workspace_root`
/// (pass `concat!(env!("CARGO_MANIFEST_DIR"), "/..")` or wherever the crate sits).
/// `None` means "not configured, not under CI": the caller skips, the reason printed.
///
/// # Panics
/// When `$var` is set but names nothing, or is unset while `CI=true`: the test fails,
/// because a conformance suite that silently runs nothing proves nothing.
pub fn fixture(var: &str, workspace_root: impl AsRef<Path>, what: &str) -> Option<PathBuf> {
    match resolve(var, std::env::var_os(var).map(PathBuf::from), workspace_root.as_ref(), under_ci()) {
        Ok(found) => found,
        Err(why) => panic!("{what}: {why}"),
    }
}

/// Whether the tests run under CI, where a missing fixture or tool is a failure.
pub fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// The rule itself, without the environment (tested below).
fn resolve(var: &str, value: Option<PathBuf>, root: &Path, ci: bool) -> Result<Option<PathBuf>, String> {
    let Some(value) = value else {
        if ci {
            return Err(format!(
                "{var} is not set under CI: the suite it feeds would run nothing (scripts/test.sh sets it to ../shared/...)"
            ));
        }
        println!("{var} is not set: skipping (scripts/test.sh sets it to ../shared/...)");
        return Ok(None);
    };
    let path = if value.is_relative() { root.join(&value) } else { value.clone() };
    if !path.exists() {
        return Err(format!("{var}={} names nothing (looked for {})", value.display(), path.display()));
    }
    Ok(Some(path))
}

/// Prints how many conformance files or cases a suite ran, and fails when it ran none: an
/// empty fixture folder is as silent as a missing one.
///
/// # Panics
/// When `count` is 0.
pub fn ran(suite: &str, count: usize, unit: &str) {
    let line = format!("{suite}: ran {count} {unit}");
    println!("{line}");
    // cargo shows a passing test's output only on request: `scripts/test.sh` collects
    // these lines in the file it names and prints them after the run.
    if let Some(log) = std::env::var_os("CB3A_CONFORMANCE_LOG") {
        use std::io::Write;
        let file = std::fs::OpenOptions::new().create(true).append(true).open(log);
        let _ = file.and_then(|mut f| writeln!(f, "{line}"));
    }
    assert!(count > 0, "{suite}: ran no {unit}: the fixture is empty");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unset_skips_locally_fails_under_ci_and_set_to_nothing_always_fails() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert_eq!(resolve("X", None, root, false), Ok(None));
        assert!(resolve("X", None, root, true).unwrap_err().contains("not set under CI"));
        for ci in [false, true] {
            let err = resolve("X", Some("no/such/dir".into()), root, ci).unwrap_err();
            assert!(err.contains("X=no/such/dir names nothing"), "{err}");
        }
        assert_eq!(resolve("X", Some("src".into()), root, true), Ok(Some(root.join("src"))));
    }
}
