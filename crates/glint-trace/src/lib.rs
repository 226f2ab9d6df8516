//! glint-trace: the reference path tracer and what it needs — a BVH, the scene with its
//! acceleration structures and sampled environment ([`scene::TraceScene`]), the PRT bake
//! and renderer, multi-channel EXR and image comparison. The scene description itself is
//! glint-scene's.
//!
//! Frames and conventions: docs/conventions.md; the scene schema: docs/scene-format.md.
//!
//! # Quickstart
//! ```
//! use glint_scene::{SceneRequest, SceneSource};
//! use glint_trace::integrator::{render, Settings};
//! use glint_trace::scene::TraceScene;
//!
//! // The paper's teapot under the bundled map, 32×18 pixels, 2 samples per pixel.
//! let mut request = SceneRequest::new(SceneSource::Builtin("paper-teapot".into()));
//! request.size = Some((32, 18));
//! let scene = glint_scene::load(&request)?;
//! let traced = TraceScene::new(&scene)?;
//! let image = render(&traced, Settings { spp: 2, max_depth: 4, seed: 1, passes: 2 }, &|_| {});
//! assert_eq!((image.width, image.height), (32, 18));
//! // Write it with the references' channels: exrio::write_rendered(path, &image).
//! # Ok::<(), glint_trace::Error>(())
//! ```

#![warn(missing_docs)]

pub mod bvh;
pub mod compare;
pub mod envlight;
pub mod exrio;
pub mod fidelity;
pub mod integrator;
pub mod prt;
pub mod prt_render;
pub mod rng;
pub mod scene;

pub use glint_core::{Error, Result};
pub use integrator::{render, Rendered, Settings};
pub use scene::TraceScene;
