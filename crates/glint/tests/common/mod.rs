//! Helpers shared by the binary's end-to-end tests.
#![allow(dead_code)]

use std::process::{Command, Output};

/// Runs the `glint` binary built for these tests (Mesa's device-select warning silenced).
pub fn glint(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glint"))
        .args(args)
        .env("NODEVICE_SELECT", "1")
        .output()
        .expect("run glint")
}

/// True under CI=true, where skipped prerequisites fail instead.
pub fn ci() -> bool {
    std::env::var("CI").as_deref() == Ok("true")
}
