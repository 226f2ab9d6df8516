//! `glint bake`: one IBL bundle from an environment map — SH (sh.json), an irradiance cube
//! (irradiance.ktx2), the prefiltered specular cube with its mip chain (specular.ktx2), the
//! DFG table (dfg.ktx2, dfg.exr), optional EXR previews, and bake.json with the parameters,
//! the roughness of every mip, the timings and the SH error report.

use crate::progress;
use crate::sh::{LayoutArg, RowsArg, BASIS, FRAME};
use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use glint_core::brdf::Distribution;
use glint_core::encode::ktx2::{encode_ktx2, Ktx2Texture, TexelFormat};
use glint_core::encode::{encode, write_atomic, ImageFormat};
use glint_core::envmap::{EnvMap, Layout};
use glint_core::ibl::dfg::{dfg_table, DfgTable};
use glint_core::ibl::irradiance::irradiance_cube_from_sh;
use glint_core::ibl::prefilter::{prefilter, PrefilterParams};
use glint_core::ibl::CubeMips;
use glint_core::reference;
use glint_core::sh::{self, ShCoeffs};
use glint_core::RgbImage;
use serde::Serialize;
use std::path::{Path, PathBuf};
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

#[derive(Serialize, Default, Clone)]
pub struct Timings {
    pub decode_ms: f64,
    pub sh_ms: f64,
    /// The SH error report (brute-force irradiance at 2000 normals) for bake.json.
    pub report_ms: f64,
    pub irradiance_ms: f64,
    /// Of `specular_ms`: resampling the map to the source cube and its mips.
    pub source_ms: f64,
    pub specular_ms: f64,
    pub dfg_ms: f64,
    pub write_ms: f64,
    pub total_ms: f64,
}

#[derive(Serialize)]
struct BakeJson<'a> {
    input: String,
    parameters: Parameters,
    specular_levels: usize,
    roughness_per_mip: &'a [f64],
    roughness_mapping: &'static str,
    dfg_layout: &'static str,
    timings: Timings,
    sh_report: reference::ErrorReport,
    invalid_texels: usize,
    files: Vec<&'static str>,
}

#[derive(Serialize)]
struct Parameters {
    size: usize,
    samples: u32,
    lut_size: usize,
    format: &'static str,
    model: &'static str,
    irradiance_size: usize,
    layout: &'static str,
}

/// Everything a bake computes, in memory.
pub struct Bundle {
    pub sh: ShCoeffs,
    pub sh_report: reference::ErrorReport,
    pub irradiance: Vec<RgbImage>,
    pub specular: CubeMips,
    pub roughness: Vec<f64>,
    pub dfg: DfgTable,
    pub timings: Timings,
}

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn model(m: ModelArg) -> Distribution {
    match m {
        ModelArg::Beckmann => Distribution::Beckmann,
        ModelArg::Ggx => Distribution::Ggx,
    }
}

fn check(args: &BakeArgs) -> Result<()> {
    if args.size == 0 || !args.size.is_power_of_two() || args.size > 4096 {
        bail!(
            "--size {} must be a power of two in 1..=4096 (zero-size cubes are invalid)",
            args.size
        );
    }
    if args.irradiance_size == 0 || args.irradiance_size > 1024 {
        bail!(
            "--irradiance-size {} must be in 1..=1024",
            args.irradiance_size
        );
    }
    if args.samples == 0 || args.samples > 1 << 20 {
        bail!("--samples {} must be in 1..=1048576", args.samples);
    }
    if args.lut_size < 2 || args.lut_size > 4096 {
        bail!("--lut-size {} must be in 2..=4096", args.lut_size);
    }
    Ok(())
}

/// Runs every stage (no files written).
pub fn compute(args: &BakeArgs, env: &EnvMap, quiet: bool) -> Result<Bundle> {
    let dist = model(args.model);
    let pb = progress::spinner(quiet);
    pb.set_message("SH projection and error report");
    let gpu = if args.gpu {
        let g = glint_gpu::Gpu::new()?;
        let b = glint_gpu::bake::GpuBaker::new(&g);
        Some((g, b))
    } else {
        None
    };
    let t = Instant::now();
    let sh = match &gpu {
        Some((g, b)) => b.project_sh(g, env, 2)?,
        None => sh::project(env, 2),
    };
    let sh_ms = ms(t);
    let t = Instant::now();
    let sh_irradiance = sh.to_irradiance();
    let sh_report = reference::error_report(env, &sh_irradiance);
    let report_ms = ms(t);
    let t = Instant::now();
    pb.set_message("irradiance cube");
    let irradiance = irradiance_cube_from_sh(&sh_irradiance, args.irradiance_size);
    let irradiance_ms = ms(t);
    pb.set_message("specular prefilter");
    let t = Instant::now();
    // The source: a cube at least as fine as the map (power of two nearest its density).
    let density = ((env.texel_count() as f64 / 6.0).sqrt())
        .log2()
        .round()
        .exp2() as usize;
    let source = CubeMips::from_env(env, density.max(args.size).min(2048))?;
    let source_ms = ms(t);
    let params = PrefilterParams {
        size: args.size,
        samples: args.samples,
        distribution: dist,
    };
    let (specular, roughness) = match &gpu {
        Some((g, b)) => {
            let cube = b.prefilter(g, &source, params)?;
            let levels = cube.levels.len();
            let r = (0..levels)
                .map(|k| glint_core::ibl::prefilter::roughness_for_level(k, levels))
                .collect();
            (cube, r)
        }
        None => prefilter(&source, params)?,
    };
    let specular_ms = ms(t);
    pb.set_message("DFG table");
    let t = Instant::now();
    let dfg = dfg_table(args.lut_size, dist, 1024);
    let dfg_ms = ms(t);
    pb.finish_and_clear();
    Ok(Bundle {
        sh,
        sh_report,
        irradiance,
        specular,
        roughness,
        dfg,
        timings: Timings {
            sh_ms,
            report_ms,
            irradiance_ms,
            source_ms,
            specular_ms,
            dfg_ms,
            ..Default::default()
        },
    })
}

fn texel_format(f: FormatArg) -> TexelFormat {
    match f {
        FormatArg::Rgba16f => TexelFormat::Rgba16f,
        FormatArg::Rgb9e5 => TexelFormat::Rgb9e5,
        FormatArg::Rgba32f => TexelFormat::Rgba32f,
    }
}

fn dfg_image(dfg: &DfgTable) -> RgbImage {
    let n = dfg.size;
    RgbImage {
        width: n,
        height: n,
        pixels: dfg.data.iter().map(|v| v.map(|c| c as f32)).collect(),
    }
}

pub fn run(args: BakeArgs) -> Result<()> {
    check(&args)?;
    let t_total = Instant::now();
    let t = Instant::now();
    let loaded = crate::sh::load_input(
        &args.input,
        args.layout,
        args.latlong_rows,
        &indicatif::ProgressBar::hidden(),
    )?;
    let decode_ms = ms(t);
    std::fs::create_dir_all(&args.output).with_context(|| {
        format!(
            "{}: cannot create the output directory",
            args.output.display()
        )
    })?;
    let mut b = compute(&args, &loaded.env, args.quiet)?;
    b.timings.decode_ms = decode_ms;
    let t = Instant::now();
    let out = |name: &str| args.output.join(name);
    let fmt = texel_format(args.format);
    let meta = |extra: Vec<(String, String)>| {
        let mut m = vec![
            (
                "KTXwriter".to_string(),
                format!("glint {}", env!("CARGO_PKG_VERSION")),
            ),
            ("KTXorientation".to_string(), "rd".to_string()),
        ];
        m.extend(extra);
        m
    };
    let model_name = model(args.model).name();
    let rough_json = serde_json::to_string(&b.roughness)?;
    let files: Vec<(&'static str, Vec<u8>)> = vec![
        (
            "specular.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: fmt,
                levels: &b.specular.levels,
                metadata: meta(vec![
                    ("glint.roughness".into(), rough_json.clone()),
                    ("glint.model".into(), model_name.into()),
                    (
                        "glint.roughness_mapping".into(),
                        "level k of L: r = k/(L-1); Beckmann m or GGX alpha = r".into(),
                    ),
                ]),
            })?,
        ),
        (
            "irradiance.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: fmt,
                levels: std::slice::from_ref(&b.irradiance),
                metadata: meta(vec![(
                    "glint.content".into(),
                    "irradiance E(n) from order-2 SH, negative clamped to 0".into(),
                )]),
            })?,
        ),
        (
            "dfg.ktx2",
            encode_ktx2(&Ktx2Texture {
                format: TexelFormat::Rgba32f,
                levels: &[vec![dfg_image(&b.dfg)]],
                metadata: meta(vec![
                    ("glint.model".into(), model_name.into()),
                    ("glint.dfg_layout".into(), DFG_LAYOUT.into()),
                ]),
            })?,
        ),
        ("dfg.exr", encode(&dfg_image(&b.dfg), ImageFormat::Exr)?),
    ];
    let mut names: Vec<&'static str> = files.iter().map(|f| f.0).collect();
    for (name, bytes) in &files {
        write_atomic(&out(name), bytes)?;
    }
    let sh_json = crate::sh::ShJson {
        input: args.input.display().to_string(),
        layout: loaded.env.layout().name(),
        width: loaded.width,
        height: loaded.height,
        order: 2,
        basis: BASIS,
        frame: FRAME,
        kind: "radiance",
        window: "none",
        coefficients: b.sh.coeffs.clone(),
        invalid_texels: loaded.invalid_texels,
        report: Some(b.sh_report.clone()),
    };
    write_atomic(
        &out("sh.json"),
        (serde_json::to_string_pretty(&sh_json)? + "\n").as_bytes(),
    )?;
    names.push("sh.json");
    if args.previews {
        for (k, level) in b.specular.levels.iter().enumerate() {
            let cube = EnvMap::cube(level.clone(), Layout::CrossHorizontal)?;
            let img = &cube.to_files()[0].1;
            write_atomic(
                &out(&format!("preview_specular_{k}.exr")),
                &encode(img, ImageFormat::Exr)?,
            )?;
        }
        let cube = EnvMap::cube(b.irradiance.clone(), Layout::CrossHorizontal)?;
        write_atomic(
            &out("preview_irradiance.exr"),
            &encode(&cube.to_files()[0].1, ImageFormat::Exr)?,
        )?;
        names.push("preview_*.exr");
    }
    b.timings.write_ms = ms(t);
    b.timings.total_ms = ms(t_total);
    names.push("bake.json");
    let json = BakeJson {
        input: args.input.display().to_string(),
        parameters: Parameters {
            size: args.size,
            samples: args.samples,
            lut_size: args.lut_size,
            format: fmt.name(),
            model: model_name,
            irradiance_size: args.irradiance_size,
            layout: loaded.env.layout().name(),
        },
        specular_levels: b.specular.levels.len(),
        roughness_per_mip: &b.roughness,
        roughness_mapping: "level k of L levels: r = k/(L-1) (Beckmann m or GGX alpha); level 0 is the unfiltered mirror map",
        dfg_layout: DFG_LAYOUT,
        timings: b.timings.clone(),
        sh_report: b.sh_report.clone(),
        invalid_texels: loaded.invalid_texels,
        files: names,
    };
    write_atomic(
        &out("bake.json"),
        (serde_json::to_string_pretty(&json)? + "\n").as_bytes(),
    )?;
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

/// How the DFG texture is laid out (also in the files' metadata).
pub const DFG_LAYOUT: &str =
    "R = A (F0 scale), G = B (F0 bias), B = E_ss (single-scatter albedo, F = 1); \
texel (i, j): N.V = i/(N-1), roughness = j/(N-1), row 0 at the top";

/// For `glint bench bake`.
pub fn bench_args(input: &Path) -> BakeArgs {
    BakeArgs {
        input: input.to_path_buf(),
        output: PathBuf::new(),
        size: 256,
        samples: 1024,
        lut_size: 128,
        format: FormatArg::Rgba16f,
        model: ModelArg::Beckmann,
        irradiance_size: 32,
        previews: false,
        layout: None,
        latlong_rows: RowsArg::Centre,
        gpu: false,
        quiet: true,
    }
}
