//! glint-gpu: the real-time renderer (wgpu 30, WGSL), headless and windowed, and GPU
//! baking (SH projection and specular prefilter as compute passes).
//!
//! Data flow: a [`glint_trace::scene::Scene`] (built-in, scene file or cases.json case)
//! and an [`environment::Environment`] (lat-long map, SH, prefiltered cubes, DFG tables,
//! baked on the CPU by glint-core or on the GPU by [`bake`]) become uniforms
//! ([`uniforms`]) and GPU resources ([`renderer`]). [`shade`] is the same shading in Rust,
//! kept in step with shaders/render.wgsl by the `cpu_gpu_agreement` test.
//! Conventions: docs/conventions.md; the model and its approximations: docs/realtime.md.

pub mod bake;
pub mod context;
pub mod environment;
pub mod renderer;
pub mod shade;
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
