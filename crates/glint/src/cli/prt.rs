//! `glint prt`: per-vertex SH transfer vectors of a diffuse mesh (docs/prt-format.md).

use crate::cli::progress;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use glint_scene::prt::{encode, Mode, PrtParams};
use glint_trace::bvh::Bvh;
use glint_trace::prt::bake;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ModeArg {
    Unshadowed,
    Shadowed,
    Interreflected,
}

/// Arguments of `glint prt`.
#[derive(Args)]
pub struct PrtArgs {
    /// Mesh: .obj, .gltf or .glb, or `teapot` for the Newell teapot.
    pub mesh: String,
    /// SH order, 2..=5 (9 to 36 coefficients).
    #[arg(long, default_value_t = 2)]
    pub order: usize,
    /// Rays per vertex (shadowed and interreflected).
    #[arg(long, default_value_t = 1024)]
    pub rays: u32,
    /// Interreflection bounces.
    #[arg(long, default_value_t = 2)]
    pub bounces: u32,
    #[arg(long, value_enum, default_value = "shadowed")]
    pub mode: ModeArg,
    /// Diffuse albedo used for interreflection.
    #[arg(long, default_value_t = 0.8)]
    pub albedo: f64,
    /// Tessellation of `teapot` (quads per patch side; default: the paper preset with ≥ 42739 vertices).
    #[arg(long)]
    pub teapot_tess: Option<usize>,
    /// Output .prt file.
    #[arg(short, long)]
    pub output: PathBuf,
    #[arg(short, long)]
    pub quiet: bool,
}

pub fn run(a: PrtArgs) -> Result<()> {
    if !(2..=5).contains(&a.order) {
        bail!("--order {} is out of range 2..=5", a.order);
    }
    if !(0.0..=1.0).contains(&a.albedo) {
        bail!("--albedo {} is out of range [0, 1]", a.albedo);
    }
    let mesh = if a.mesh == "teapot" {
        let n = a
            .teapot_tess
            .unwrap_or(glint_scene::teapot::PAPER_TESSELLATION);
        if n == 0 || n > 256 {
            bail!("--teapot-tess {n} is out of range 1..=256");
        }
        glint_scene::teapot::teapot(n)
    } else {
        glint_scene::mesh::load_mesh(std::path::Path::new(&a.mesh))?
    };
    let t = Instant::now();
    let bvh = Bvh::build(&mesh);
    let mode = match a.mode {
        ModeArg::Unshadowed => Mode::Unshadowed,
        ModeArg::Shadowed => Mode::Shadowed,
        ModeArg::Interreflected => Mode::Interreflected,
    };
    let params = PrtParams {
        order: a.order,
        rays: a.rays,
        bounces: a.bounces,
        mode,
        albedo: a.albedo,
    };
    let bar = progress::bar(mesh.positions.len() as u64, "PRT transfer", a.quiet);
    let tr = bake(&mesh, &bvh, params, &|_| bar.inc(1))?;
    bar.finish_and_clear();
    glint_core::encode::write_atomic(&a.output, &encode(&tr, &params))?;
    if !a.quiet {
        eprintln!(
            "{}: {} vertices, {} triangles, {} order {} ({} rays) in {:.2} s → {}",
            a.mesh,
            mesh.positions.len(),
            mesh.indices.len(),
            mode.name(),
            a.order,
            a.rays,
            t.elapsed().as_secs_f64(),
            a.output.display()
        );
    }
    Ok(())
}
