//! glint-trace: geometry (meshes, spheres), a BVH, scene input (cases.json and scene
//! files), the reference path tracer, and image comparison.
//!
//! Frames and conventions: docs/conventions.md; the scene schema: docs/scene-format.md.

pub mod bvh;
pub mod compare;
pub mod envlight;
pub mod exrio;
pub mod integrator;
pub mod prt;
pub mod prt_render;
pub mod rng;
pub mod scene;

pub use glint_core::{Error, Result};
