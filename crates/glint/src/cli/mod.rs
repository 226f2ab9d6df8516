//! The `glint` commands: one module per subcommand; each parses its arguments, calls one
//! library entry point and prints.

pub mod args;
pub mod bake;
pub mod bench;
pub mod compare;
pub mod convert;
pub mod progress;
pub mod prt;
pub mod render;
pub mod sh;
pub mod trace;
pub mod validate;
#[cfg(feature = "viewer")]
pub mod view;

/// Prints each of a scene's or report's warnings (unknown fields, …) on stderr.
pub fn print_warnings(warnings: &[String]) {
    for w in warnings {
        eprintln!("warning: {w}");
    }
}
