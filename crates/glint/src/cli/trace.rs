//! `glint trace`: the reference path tracer on a built-in scene, a mesh, a scene file or a
//! case of a cases.json, to EXR (with standard error and normals) or PNG.

use crate::cli::args::SceneSourceArgs;
use crate::cli::progress;
use anyhow::{bail, Result};
use clap::Args;
use glint_scene::Scene;
use glint_trace::exrio::write_rendered;
use glint_trace::integrator::{default_passes, render, Settings};
use glint_trace::scene::TraceScene;
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `glint trace`.
#[derive(Args)]
pub struct TraceArgs {
    /// The scene, its environment and image size.
    #[command(flatten)]
    pub source: SceneSourceArgs,
    /// Samples per pixel (default: the scene's spp).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Maximum path length (default: the scene's max_depth).
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Independent passes for the standard error (default spp/64, at least 2).
    #[arg(long)]
    pub passes: Option<u32>,
    /// Output: .exr (channels R,G,B, SE.R,SE.G,SE.B, N.X,N.Y,N.Z), or .png (tone-mapped
    /// with ACES filmic and sRGB, for viewing).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Exposure multiplier for .png output.
    #[arg(long, default_value_t = 1.0)]
    pub exposure: f32,
    #[arg(short, long)]
    pub quiet: bool,
}

fn load(a: &TraceArgs) -> Result<Scene> {
    let scene = glint_scene::load(&a.source.request()?)?;
    crate::cli::print_warnings(&scene.warnings);
    Ok(scene)
}

fn settings(
    scene: &Scene,
    spp: Option<u32>,
    max_depth: Option<u32>,
    seed: u64,
    passes: Option<u32>,
) -> Result<Settings> {
    let spp = spp.unwrap_or(scene.spp);
    if spp == 0 {
        bail!("--spp must be at least 1");
    }
    Ok(Settings {
        spp,
        max_depth: max_depth.unwrap_or(scene.max_depth).max(1),
        seed,
        passes: passes.unwrap_or(default_passes(spp)),
    })
}

pub fn run(a: TraceArgs) -> Result<()> {
    let scene = load(&a)?;
    let s = settings(&scene, a.spp, a.max_depth, a.seed, a.passes)?;
    let t = Instant::now();
    let row_samples = scene.camera.width as u64 * s.spp as u64;
    let bar = progress::samples_bar(
        row_samples * scene.camera.height as u64,
        &format!("tracing {}", scene.name),
        a.quiet,
    );
    let traced = TraceScene::new(&scene)?;
    let img = render(&traced, s, &|_| bar.inc(row_samples));
    bar.finish_and_clear();
    let secs = t.elapsed().as_secs_f64();
    if a.output
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.eq_ignore_ascii_case("png"))
        .unwrap_or(false)
    {
        let mut png = Vec::new();
        glint_core::encode::encode_png_rgb8(
            &mut png,
            img.width as u32,
            img.height as u32,
            &glint_core::encode::tonemap_srgb8(&img.rgb, a.exposure),
        )?;
        glint_core::encode::write_atomic(&a.output, &png)?;
    } else {
        write_rendered(&a.output, &img)?;
    }
    if !a.quiet {
        eprintln!(
            "{}: {}x{} at {} spp in {:.2} s ({:.2} M samples/s) → {}",
            scene.name,
            img.width,
            img.height,
            s.spp,
            secs,
            img.samples as f64 / secs / 1e6,
            a.output.display()
        );
    }
    Ok(())
}
