//! glint: physically based image-based lighting from HDR environment maps — the
//! applications as a library, and the front door to the crates.
//!
//! The crates follow the data flow (docs/ARCHITECTURE.md): [`core`] (maps, SH, BRDFs, the
//! IBL bundle bake, writers) → [`scene`] (the scene description) → [`trace`] (BVH, path
//! tracer, PRT bake) and [`gpu`] (the wgpu renderer, GPU baking). This crate holds what
//! spans them: baking maps for a target engine ([`bake`]), the real-time preparation ([`realtime`]: scene → baked environment, PRT,
//! view) and validation against references ([`validate`]). The `glint` binary parses
//! arguments, calls one of these or a crate's entry point, and prints.
//!
//! # Quickstart
//! ```
//! use glint::scene::{SceneRequest, SceneSource};
//!
//! // The paper's glass balls under the bundled map, path-traced at 4 spp.
//! let mut request = SceneRequest::new(SceneSource::Builtin("paper-glass".into()));
//! request.size = Some((32, 18));
//! let scene = glint::scene::load(&request)?;
//! let traced = glint::trace::TraceScene::new(&scene)?;
//! let settings = glint::trace::integrator::Settings { spp: 4, max_depth: 8, seed: 1, passes: 2 };
//! let image = glint::trace::integrator::render(&traced, settings, &|_| {});
//! assert_eq!(image.rgb.len(), 32 * 18);
//! # Ok::<(), glint::Error>(())
//! ```
#![warn(missing_docs)]

pub mod bake;
pub mod bench;
pub mod interactive;
pub mod orbit;
pub mod paper;
pub mod realtime;
pub mod sh;
pub mod validate;

pub use glint_core as core;
pub use glint_core::{Error, Result};
pub use glint_gpu as gpu;
pub use glint_scene as scene;
pub use glint_trace as trace;
