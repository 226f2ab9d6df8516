//! Helpers shared by the binary's end-to-end tests.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the `glint` binary built for these tests (Mesa's device-select warning silenced),
/// with a PRT cache of its own, empty (a user's cache from another build of glint must not
/// answer for this one's bakes).
pub fn glint(args: &[&str]) -> Output {
    let cache = tempfile::tempdir().expect("a temporary cache folder");
    Command::new(env!("CARGO_BIN_EXE_glint"))
        .args(args)
        .env("NODEVICE_SELECT", "1")
        .env("GLINT_CACHE_DIR", cache.path())
        .output()
        .expect("run glint")
}

/// The arguments of a tiny real-time render (8×8, a 4² cube, 1 sample) to `out`.
pub fn tiny_render_args(out: &str) -> Vec<&str> {
    vec![
        "render",
        "--size",
        "8x8",
        "--cube-size",
        "4",
        "--samples",
        "1",
        "-q",
        "-o",
        out,
    ]
}

/// Whether the real-time renderer finds an adapter here (a tiny render into `dir`).
pub fn renders(dir: &std::path::Path) -> bool {
    let probe = dir.join("probe.png");
    glint(&tiny_render_args(probe.to_str().unwrap()))
        .status
        .success()
}

/// True under CI=true, where skipped prerequisites fail instead.
pub fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}
