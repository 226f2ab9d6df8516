//! glint-gpu: the real-time renderer (wgpu 30, WGSL), headless and windowed, and GPU
//! baking (SH projection and specular prefilter as compute passes).
//!
//! Data flow: a [`glint_scene::Scene`] (built-in, scene file or cases.json case)
//! and an [`environment::BakedEnvironment`] (lat-long map, SH, prefiltered cubes, DFG tables,
//! baked on the CPU by glint-core or on the GPU by [`bake`]) become uniforms
//! ([`uniforms`]) and GPU resources ([`renderer`]). [`shade`] is the same shading in Rust,
//! kept in step with shaders/render/ by the `cpu_gpu_agreement` test.
//! Conventions: docs/conventions.md; the model and its approximations: docs/realtime.md.
//!
//! # Quickstart
//! ```
//! use glint_gpu::environment::{BakedEnvironment, EnvOptions};
//! use glint_gpu::renderer::Renderer;
//! use glint_gpu::uniforms::View;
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
//! let srgb = renderer.render_srgb8(&gpu, &View::new(scene.camera))?;
//! assert_eq!(srgb.len(), 64 * 36 * 3);
//! # Ok::<(), glint_gpu::Error>(())
//! ```

#![warn(missing_docs)]

pub mod bake;
pub mod baseline;
pub mod context;
pub mod environment;
pub mod mesh_bvh;
mod pass;
pub mod renderer;
pub mod shade;
pub mod shaders;
pub mod uniforms;

pub use context::Gpu;
pub use glint_core::{Error, Result};

/// Tone mapper of the 8-bit output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp only.
    None,
    /// ACES filmic (Narkowicz 2015 fit).
    #[default]
    Aces,
    /// Khronos PBR Neutral.
    Neutral,
}

impl Tonemap {
    /// Parses `none`, `aces` or `neutral` (also `pbr-neutral`).
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "none" => Some(Tonemap::None),
            "aces" => Some(Tonemap::Aces),
            "neutral" | "pbr-neutral" | "khronos" => Some(Tonemap::Neutral),
            _ => None,
        }
    }

    /// The name `parse` accepts.
    pub fn name(self) -> &'static str {
        match self {
            Tonemap::None => "none",
            Tonemap::Aces => "aces",
            Tonemap::Neutral => "neutral",
        }
    }

    pub(crate) fn code(self) -> f32 {
        match self {
            Tonemap::None => 0.0,
            Tonemap::Aces => 1.0,
            Tonemap::Neutral => 2.0,
        }
    }
}
