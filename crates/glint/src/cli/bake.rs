//! `glint bake`: one IBL bundle from an environment map — SH (sh.json), an irradiance cube
//! (irradiance.ktx2), the prefiltered specular cube with its mip chain (specular.ktx2), the
//! DFG table (dfg.ktx2, dfg.exr), optional EXR previews, and bake.json with the parameters,
//! the roughness of every mip, the timings and the SH error report.

use crate::cli::progress;
use crate::cli::sh::{LayoutArg, RowsArg};
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use glint_core::brdf::Distribution;
use glint_core::encode::ktx2::TexelFormat;
use glint_core::ibl::bundle::{
    bake_bundle, write_bundle, BakeBackend, BundleSettings, SourceInfo, WriteSettings,
};
use glint_gpu::bake::GpuBakeBackend;
use glint_gpu::Gpu;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum FormatArg {
    Rgba16f,
    Rgb9e5,
    Rgba32f,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ModelArg {
    /// Beckmann D + Cook–Torrance G (the paper).
    Beckmann,
    /// GGX D + height-correlated Smith G.
    Ggx,
}

/// Arguments of `glint bake`.
#[derive(Args, Clone)]
pub struct BakeArgs {
    /// Environment map (any layout glint reads).
    pub input: PathBuf,
    /// Output directory (created if missing).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Face size of the specular cube's level 0 (a power of two).
    #[arg(long, default_value_t = 256)]
    pub size: usize,
    /// Importance samples per specular texel.
    #[arg(long, default_value_t = 1024)]
    pub samples: u32,
    /// DFG table size (N×N).
    #[arg(long, default_value_t = 128)]
    pub lut_size: usize,
    /// Texel format of the cube maps.
    #[arg(long, value_enum, default_value = "rgba16f")]
    pub format: FormatArg,
    /// Microfacet model of the specular lobe and the DFG table.
    #[arg(long, value_enum, default_value = "beckmann")]
    pub model: ModelArg,
    /// Face size of the irradiance cube.
    #[arg(long, default_value_t = 32)]
    pub irradiance_size: usize,
    /// Also write EXR previews (every specular level as a horizontal cross, irradiance).
    #[arg(long)]
    pub previews: bool,
    /// Layout of the input (default: detected).
    #[arg(long, value_enum)]
    pub layout: Option<LayoutArg>,
    /// Lat-long row placement.
    #[arg(long, value_enum, default_value = "centre")]
    pub latlong_rows: RowsArg,
    /// Run the SH projection and the specular prefilter as GPU compute passes (wgpu; any
    /// adapter, Mesa's software Vulkan included).
    #[arg(long)]
    pub gpu: bool,
    /// No progress display.
    #[arg(short, long)]
    pub quiet: bool,
}

fn model(m: ModelArg) -> Distribution {
    match m {
        ModelArg::Beckmann => Distribution::Beckmann,
        ModelArg::Ggx => Distribution::Ggx,
    }
}

fn texel_format(f: FormatArg) -> TexelFormat {
    match f {
        FormatArg::Rgba16f => TexelFormat::Rgba16f,
        FormatArg::Rgb9e5 => TexelFormat::Rgb9e5,
        FormatArg::Rgba32f => TexelFormat::Rgba32f,
    }
}

/// Runs `glint bake`.
pub fn run(args: BakeArgs) -> Result<()> {
    let settings = BundleSettings {
        size: args.size,
        samples: args.samples,
        lut_size: args.lut_size,
        model: model(args.model),
        irradiance_size: args.irradiance_size,
    };
    settings.check()?;
    let started = Instant::now();
    let t = Instant::now();
    let loaded = crate::cli::sh::load_input(
        &args.input,
        args.layout,
        args.latlong_rows,
        &indicatif::ProgressBar::hidden(),
    )?;
    let decode_ms = t.elapsed().as_secs_f64() * 1e3;
    std::fs::create_dir_all(&args.output).with_context(|| {
        format!(
            "{}: cannot create the output directory",
            args.output.display()
        )
    })?;
    let pb = progress::spinner(args.quiet);
    let gpu = if args.gpu { Some(Gpu::new()?) } else { None };
    let backend = gpu.as_ref().map(GpuBakeBackend::new).transpose()?;
    let mut b = bake_bundle(
        &loaded.env,
        settings,
        backend.as_ref().map(|b| b as &dyn BakeBackend),
        &|stage| pb.set_message(stage.to_string()),
    )?;
    pb.finish_and_clear();
    b.timings.decode_ms = decode_ms;
    let source = SourceInfo {
        input: args.input.display().to_string(),
        layout: loaded.env.layout(),
        width: loaded.width,
        height: loaded.height,
        invalid_texels: loaded.invalid_texels,
    };
    let out = WriteSettings {
        format: texel_format(args.format),
        previews: args.previews,
    };
    write_bundle(&args.output, &mut b, &source, out, started)?;
    if !args.quiet {
        eprintln!(
            "baked {} in {:.0} ms (SH {:.0}, irradiance {:.0}, specular {:.0}, DFG {:.0}) → {}",
            args.input.display(),
            b.timings.total_ms,
            b.timings.sh_ms,
            b.timings.irradiance_ms,
            b.timings.specular_ms,
            b.timings.dfg_ms,
            args.output.display()
        );
    }
    Ok(())
}
