//! Test support: locating ../shared and synthetic maps.

use std::path::PathBuf;

/// The shared data folder: `$GLINT_SHARED`, else `../shared` beside the repository.
pub fn shared_dir() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("GLINT_SHARED") {
        let p = PathBuf::from(p);
        return p.is_dir().then_some(p);
    }
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let p = repo.join("../shared");
    p.is_dir().then(|| p.canonicalize().unwrap_or(p))
}

/// A file under ../shared; None (with a message on stderr) when absent outside CI.
/// Under CI=true a missing file panics: CI must have the shared data.
pub fn shared_file(rel: &str) -> Option<PathBuf> {
    let found = shared_dir().map(|d| d.join(rel)).filter(|p| p.exists());
    if found.is_none() {
        if std::env::var("CI").map(|v| v == "true").unwrap_or(false) {
            panic!("CI=true but shared file {rel} is missing (expected at ../shared/{rel})");
        }
        eprintln!("skipping: shared file {rel} not found (set GLINT_SHARED or place ../shared)");
    }
    found
}

/// The repository's root folder.
pub fn repo_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The validation tier's switch: true (the caller returns at once, after a message on
/// stderr) unless `GLINT_SLOW_TESTS=1`. Plain `cargo test` runs the fast tier (unit tests,
/// small renders, the golden test, bad input); the validation tier (the Mitsuba reference
/// sets, the engines' own loaders, the benches, the second GPU backend) runs with the
/// switch, and scripts/test.sh (so CI) always sets it.
pub fn skip_slow_tests() -> bool {
    let run = std::env::var("GLINT_SLOW_TESTS").is_ok_and(|v| v == "1");
    if !run {
        eprintln!("skipping a validation-tier test (set GLINT_SLOW_TESTS=1 to run it)");
    }
    !run
}
