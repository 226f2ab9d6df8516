//! The `glint` commands: one module per subcommand; each parses its arguments, calls one
//! library entry point and prints.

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
