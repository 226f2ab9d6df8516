//! `glint bake`: IBL bundles from environment maps, for glint or another engine
//! (`--target`): glint's bundle holds SH (sh.json), an irradiance cube (irradiance.ktx2),
//! the prefiltered specular cube with its mip chain (specular.ktx2), the DFG table
//! (dfg.ktx2, dfg.exr), optional EXR previews, and bake.json with the parameters, the
//! roughness of every mip, the timings and the SH error report; docs/engines.md lists what
//! the engine targets write. Several maps (or a folder) bake into OUT/<stem>/ each.

use crate::cli::progress;
use crate::cli::sh::{LayoutArg, RowsArg};
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use glint::bake::{bake_batch, bake_map, expand_inputs, BakeSettings, MapReport};
use glint_core::brdf::Distribution;
use glint_core::encode::ktx2::TexelFormat;
use glint_core::ibl::bundle::{BakeBackend, BundleSettings, WriteSettings};
use glint_core::ibl::target::Target;
use glint_core::lights::ExtractSettings;
use glint_gpu::bake::GpuBakeBackend;
use glint_gpu::Gpu;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum FormatArg {
    Rgba16f,
    Rgb9e5,
    Rgba32f,
    /// Unsigned 11/11/10-bit floats (4 bytes; what Filament's cmgen writes).
    R11g11b10f,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum TargetArg {
    /// glint's own bundle (its renderer and metadata).
    Glint,
    /// Bevy 0.20 EnvironmentMapLight: specular.ktx2 and diffuse.ktx2.
    Bevy,
    /// Khronos glTF Sample Viewer: ggx.ktx2, lambertian.ktx2, ggx_lut.ktx2.
    Khronos,
    /// Filament: ibl.ktx (with its SH), skybox.ktx, sh.txt (cmgen's files, KTX 1.1).
    Filament,
    /// three.js: lightprobe.json (LightProbe in three.js's frame).
    Three,
}

impl From<TargetArg> for Target {
    fn from(t: TargetArg) -> Target {
        match t {
            TargetArg::Glint => Target::Glint,
            TargetArg::Bevy => Target::Bevy,
            TargetArg::Khronos => Target::Khronos,
            TargetArg::Filament => Target::Filament,
            TargetArg::Three => Target::Three,
        }
    }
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
    /// Environment maps (any layout glint reads) or folders of them; with more than one
    /// map each bundle goes to OUTPUT/<file stem>/.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Output folder (created if missing; replaced atomically).
    #[arg(short, long)]
    pub output: PathBuf,
    /// The engine the bundle is for (docs/engines.md).
    #[arg(long, value_enum, default_value = "glint")]
    pub target: TargetArg,
    /// Face size of the specular cube's level 0 (a power of two).
    #[arg(long, default_value_t = 256)]
    pub size: usize,
    /// Importance samples per specular texel: the most a level takes (every level with
    /// --sample-error 0).
    #[arg(long, default_value_t = 1024)]
    pub samples: u32,
    /// Each specular level takes the fewest samples (32, 64, …, --samples) whose
    /// estimated mean relative error is within this; 0: --samples at every level
    /// (docs/cli.md).
    #[arg(long, default_value_t = glint_core::ibl::bundle::DEFAULT_SAMPLE_ERROR)]
    pub sample_error: f64,
    /// DFG table size (N×N).
    #[arg(long, default_value_t = 128)]
    pub lut_size: usize,
    /// Texel format of the cube maps (default: r11g11b10f for filament, rgba16f for the
    /// others).
    #[arg(long, value_enum)]
    pub format: Option<FormatArg>,
    /// Microfacet model of the specular lobe and the DFG table (default: beckmann for
    /// glint, ggx for the engines, which read GGX only).
    #[arg(long, value_enum)]
    pub model: Option<ModelArg>,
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
    /// Extract concentrated lights (`auto` or a count 1..=8) before baking: the bundle
    /// holds the residual map, lights.json the lights (direction, solid angle, shape,
    /// radiance; docs/cli.md).
    #[arg(long, value_name = "auto|K")]
    pub extract_lights: Option<String>,
    /// Light detection threshold, × the map's mean luminance.
    #[arg(long, default_value_t = glint_core::lights::AUTO_THRESHOLD)]
    pub light_threshold: f64,
    /// Print a JSON summary (one entry per map) on stdout.
    #[arg(long)]
    pub json: bool,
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
        FormatArg::R11g11b10f => TexelFormat::R11g11b10f,
    }
}

/// The settings `args` describe (checked).
fn settings(args: &BakeArgs) -> Result<BakeSettings> {
    let target = Target::from(args.target);
    let bundle = BundleSettings {
        size: args.size,
        samples: args.samples,
        sample_error: args.sample_error,
        lut_size: args.lut_size,
        model: args.model.map(model).unwrap_or(target.default_model()),
        irradiance_size: args.irradiance_size,
        target,
    };
    bundle.check()?;
    let write = WriteSettings {
        format: args
            .format
            .map(texel_format)
            .unwrap_or(target.default_format()),
        previews: args.previews,
    };
    target.check_format(write.format)?;
    Ok(BakeSettings {
        bundle,
        write,
        layout: args.layout.map(Into::into),
        rows: args.latlong_rows.into(),
        extract: match &args.extract_lights {
            Some(s) => Some(ExtractSettings {
                count: crate::cli::args::parse_light_count(s)?,
                threshold: args.light_threshold,
            }),
            None => None,
        },
    })
}

/// Runs `glint bake`.
pub fn run(args: BakeArgs) -> Result<()> {
    let settings = settings(&args)?;
    let maps = expand_inputs(&args.inputs)?;
    let batch = maps.len() > 1 || args.inputs.iter().any(|p| p.is_dir());
    let gpu = if args.gpu { Some(Gpu::new()?) } else { None };
    let backend = gpu.as_ref().map(GpuBakeBackend::new).transpose()?;
    let backend = backend.as_ref().map(|b| b as &dyn BakeBackend);
    let reports = if batch {
        let pb = progress::bar(maps.len() as u64, "maps", args.quiet);
        let r = bake_batch(&maps, &args.output, &settings, backend, &|i, _, map| {
            pb.set_position(i as u64);
            pb.set_message(map.display().to_string());
        });
        pb.finish_and_clear();
        r
    } else {
        let pb = progress::spinner(args.quiet);
        let r = bake_map(&maps[0], &args.output, &settings, backend, &|stage| {
            pb.set_message(stage.to_string())
        })?;
        pb.finish_and_clear();
        vec![r]
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&reports)?);
    }
    if !args.quiet {
        print_summary(&reports, batch);
    }
    let failed = reports.iter().filter(|r| r.error.is_some()).count();
    if failed > 0 {
        bail!("{failed} of {} maps failed", reports.len());
    }
    Ok(())
}

fn print_summary(reports: &[MapReport], batch: bool) {
    if !batch {
        let r = &reports[0];
        eprintln!(
            "baked {} in {:.0} ms → {}",
            r.input.display(),
            r.total_ms,
            r.output.display()
        );
        return;
    }
    let width = reports
        .iter()
        .map(|r| r.input.display().to_string().chars().count())
        .max()
        .unwrap_or(3);
    eprintln!("{:<width$} {:>8}  result", "map", "ms");
    for r in reports {
        let result = match &r.error {
            None => format!("→ {}", r.output.display()),
            Some(e) => format!("FAILED: {e}"),
        };
        eprintln!(
            "{:<width$} {:>8.0}  {result}",
            r.input.display().to_string(),
            r.total_ms
        );
    }
}
