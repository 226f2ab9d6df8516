//! glint-gpu: the real-time renderer (wgpu 30, WGSL), headless and windowed, and GPU
//! baking (SH projection and specular prefilter as compute passes).
//!
//! Data flow: a [`glint_scene::Scene`] (built-in, scene file or cases.json case)
//! and an [`environment::BakedEnvironment`] (lat-long map, SH, prefiltered cubes, DFG tables,
//! baked on the CPU by glint-core or on the GPU by [`bake`]) become uniforms
//! ([`uniforms`], from a [`Frame`]: camera, lights and [`FrameSettings`]) and GPU
//! resources ([`renderer`]). [`shade`] is the same shading in Rust,
//! kept in step with shaders/render/ by the `cpu_gpu_agreement` test.
//! Conventions: docs/conventions.md; the model and its approximations: docs/realtime.md.
//!
//! # Quickstart
//! ```
//! use glint_gpu::environment::{BakedEnvironment, EnvOptions};
//! use glint_gpu::renderer::Renderer;
//! use glint_gpu::{Frame, FrameSettings};
//! use glint_scene::{SceneRequest, SceneSource};
//!
//! // Any wgpu adapter (Mesa's software Vulkan included).
//! let gpu = match glint_gpu::Gpu::new() {
//!     Ok(gpu) => gpu,
//! #   Err(_) if std::env::var("CI").as_deref() != Ok("true") => return Ok(()),
//!     Err(e) => return Err(e),
//! };
//! let mut request = SceneRequest::new(SceneSource::Builtin("paper-glass".into()));
//! request.size = Some((64, 36));
//! let scene = glint_scene::load(&request)?;
//! let opts = EnvOptions { cube_size: 16, samples: 16, ..EnvOptions::default() };
//! let env = BakedEnvironment::bake(&scene.environment.map, &[], opts)?;
//! let mut renderer = Renderer::new(&gpu, &scene.objects, &scene.camera, env, &[], 1)?;
//! let frame = Frame::new(scene.camera, FrameSettings::interactive());
//! let srgb = renderer.render_srgb8(&gpu, &frame)?;
//! assert_eq!(srgb.len(), 64 * 36 * 3);
//! # Ok::<(), glint_gpu::Error>(())
//! ```

#![warn(missing_docs)]

pub mod bake;
pub mod baseline;
pub mod context;
pub mod environment;
pub mod frame;
pub mod mesh_bvh;
mod pass;
pub mod renderer;
pub mod scene_bvh;
pub mod shade;
pub mod shaders;
pub mod uniforms;

pub use context::Gpu;
pub use frame::{Frame, FrameSettings, Specular, Tonemap};
pub use glint_core::{Error, Result};
