//! `glint trace`, `glint compare`, `glint validate`: the reference path tracer and image
//! comparison against references such as ../shared/references.

use crate::progress;
use anyhow::{bail, Result};
use clap::{Args, ValueEnum};
use glint_trace::compare::{compare, mask_from_normals, Stats};
use glint_trace::exrio::{read_channels, write_rendered};
use glint_trace::integrator::{default_passes, render, Settings};
use glint_trace::scene::{case_names, load_case, load_scene_file, Scene};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `glint trace`.
#[derive(Args)]
pub struct TraceArgs {
    /// A scene JSON (same shape as one case of a cases.json), a built-in scene name
    /// (paper, paper-teapot, paper-glass) or a mesh (.obj, .gltf, .glb); the last two under
    /// --env (default the bundled map).
    pub scene: Option<PathBuf>,
    /// Environment map of a built-in scene.
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Image size WxH of a built-in scene (default 1280x720).
    #[arg(long)]
    pub size: Option<String>,
    /// A cases.json ...
    #[arg(long, requires = "case")]
    pub cases: Option<PathBuf>,
    /// ... and the name of one of its cases.
    #[arg(long, requires = "cases")]
    pub case: Option<String>,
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
    let (scene, cases, case) = (&a.scene, &a.cases, &a.case);
    if let Some(name) = scene.as_ref().and_then(|s| s.to_str()) {
        // A built-in name (unless a file of that name exists) or a mesh file.
        let mesh = glint_trace::builtin::is_mesh_file(Path::new(name));
        if mesh || (glint_trace::builtin::is_builtin(name) && !Path::new(name).exists()) {
            let size = a
                .size
                .as_deref()
                .map(crate::render::parse_size)
                .transpose()?;
            return crate::render::named_scene(
                name,
                a.env.as_deref(),
                glint_core::envmap::LatLongRows::Centre,
                0.0,
                size,
            );
        }
    }
    Ok(match (scene, cases, case) {
        (_, Some(c), Some(n)) => load_case(c, n)?,
        (Some(s), None, None) => load_scene_file(s)?,
        _ => bail!("give a scene file, or --cases FILE --case NAME"),
    })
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

pub fn run_trace(a: TraceArgs) -> Result<()> {
    let scene = load(&a)?;
    let s = settings(&scene, a.spp, a.max_depth, a.seed, a.passes)?;
    let t = Instant::now();
    let row_samples = scene.camera.width as u64 * s.spp as u64;
    let bar = progress::samples_bar(
        row_samples * scene.camera.height as u64,
        &format!("tracing {}", scene.name),
        a.quiet,
    );
    let img = render(&scene, s, &|_| bar.inc(row_samples));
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

/// Arguments of `glint compare`.
#[derive(Args)]
pub struct CompareArgs {
    /// The image to check.
    pub a: PathBuf,
    /// The reference.
    pub b: PathBuf,
    /// Compare only object pixels (|N| > 0.5 in the reference's N channels).
    #[arg(long)]
    pub mask_from_normals: bool,
    /// Write a PNG heat map of the relative error (0 black … ≥ 10% white).
    #[arg(long)]
    pub heatmap: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

pub fn run_compare(a: CompareArgs) -> Result<()> {
    let ia = read_channels(&a.a)?;
    let ib = read_channels(&a.b)?;
    let mask = if a.mask_from_normals {
        Some(mask_from_normals(&ib).ok_or_else(|| {
            anyhow::anyhow!("{}: no N.X, N.Y, N.Z channels for the mask", a.b.display())
        })?)
    } else {
        None
    };
    let st = compare(&ia, &ib, mask.as_deref())?;
    if let Some(h) = &a.heatmap {
        let err = glint_trace::compare::relative_error_map(&ia, &ib, mask.as_deref());
        let mut png = Vec::new();
        let pixels: Vec<u8> = err
            .iter()
            .flat_map(|e| {
                let t = (e / 0.1).clamp(0.0, 1.0);
                // black → red → yellow → white
                let r = (t * 3.0).min(1.0);
                let g = (t * 3.0 - 1.0).clamp(0.0, 1.0);
                let b = (t * 3.0 - 2.0).clamp(0.0, 1.0);
                [(r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8]
            })
            .collect();
        image_png(&mut png, ia.width as u32, ia.height as u32, &pixels)?;
        glint_core::encode::write_atomic(h, &png)?;
    }
    if a.json {
        println!("{}", serde_json::to_string_pretty(&st)?);
    } else {
        print_stats(&st);
    }
    Ok(())
}

fn image_png(out: &mut Vec<u8>, w: u32, h: u32, rgb: &[u8]) -> Result<()> {
    glint_core::encode::encode_png_rgb8(out, w, h, rgb)?;
    Ok(())
}

fn print_stats(s: &Stats) {
    println!(
        "pixels {}  bias {:+.3}%  mean rel err {:.3}%  p95 {:.3}%  RMSE {:.4e}  PSNR {:.2} dB  z mean {}  z std {}",
        s.pixels,
        100.0 * s.bias,
        100.0 * s.mean_rel_err,
        100.0 * s.p95_rel_err,
        s.rmse,
        s.psnr,
        s.z_mean.map(|v| format!("{v:+.3}")).unwrap_or("-".into()),
        s.z_std.map(|v| format!("{v:.3}")).unwrap_or("-".into())
    );
}

#[derive(Clone, Copy, Debug, ValueEnum, PartialEq)]
pub enum RendererArg {
    Trace,
    Prt,
    Realtime,
    All,
}

/// Arguments of `glint validate`.
#[derive(Args)]
pub struct ValidateArgs {
    /// A cases.json with reference EXRs.
    #[arg(long)]
    pub cases: PathBuf,
    /// Which renderer(s).
    #[arg(long, value_enum, default_value = "trace")]
    pub renderer: RendererArg,
    /// Samples per pixel (default 256, far below the references: the z-scores account for
    /// both images' noise; below ~256 spp the heavy-tailed noise of small bright lamps on
    /// glossy metal makes the estimated SE unreliable, see docs/validation.md).
    #[arg(long, default_value_t = 256)]
    pub spp: u32,
    /// Only the cases whose name contains this.
    #[arg(long)]
    pub only: Option<String>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long)]
    pub json: bool,
    /// Keep the renders in this directory.
    #[arg(long)]
    pub keep: Option<PathBuf>,
    /// SH order of the PRT renderer's lighting and transfer (2..=5).
    #[arg(long, default_value_t = 5)]
    pub prt_order: usize,
    /// Rays per vertex of the PRT renderer's bakes.
    #[arg(long, default_value_t = 512)]
    pub prt_rays: u32,
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Serialize)]
struct CaseRow {
    name: String,
    renderer: &'static str,
    bias: f64,
    mean_rel_err: f64,
    p95_rel_err: f64,
    z_std: Option<f64>,
    pass: bool,
    seconds: f64,
}

/// PRT renderer tolerances (docs/validation.md): the SH irradiance error that
/// `glint sh --report` predicts for the case's map at the PRT order (mean over 2000
/// normals), plus margins for the reference's noise, the transfer's Monte Carlo error and
/// silhouette pixels: |bias| ≤ predicted + 1%, mean relative error ≤ predicted + 2%.
pub const PRT_BIAS_MARGIN: f64 = 0.01;
pub const PRT_MEAN_MARGIN: f64 = 0.02;

/// The order-`order` SH radiance of the case's map (its own frame, unrotated) and the mean
/// relative SH irradiance error `glint sh --report` predicts for it.
fn predicted_sh_error(scene: &Scene, order: usize) -> Result<(glint_core::sh::ShCoeffs, f64)> {
    // The map the scene already holds (lat-long as loaded; other layouts resampled).
    let env = scene.env.map();
    let sh = glint_core::sh::project(env, order);
    let predicted = glint_core::reference::error_report(env, &sh.to_irradiance()).mean_rel_error;
    Ok((sh, predicted))
}

/// Renders a case with the PRT renderer, or None when it has non-diffuse objects; also
/// returns the predicted SH error (mean relative irradiance error at the PRT order).
fn render_prt_case(
    scene: &Scene,
    order: usize,
    rays: u32,
    seed: u64,
) -> Result<Option<(glint_trace::integrator::Rendered, f64)>> {
    use glint_core::brdf::Material;
    if !(2..=5).contains(&order) {
        bail!("--prt-order {order} is out of range 2..=5");
    }
    if scene
        .objects
        .iter()
        .any(|o| !matches!(o.material, Material::Diffuse { .. }))
    {
        return Ok(None);
    }
    let (unrotated, predicted) = predicted_sh_error(scene, order)?;
    let light = glint_core::sh::rotate::rotate(
        &unrotated,
        glint_core::sh::rotate::rotation_y(scene.env_rotation_deg),
    );
    let transfers = case_transfers(scene, order, rays)?;
    Ok(
        glint_trace::prt_render::render_prt(scene, &transfers, &light, 16, seed)
            .map(|r| (r, predicted)),
    )
}

/// PRT transfers for the diffuse meshes of a case, in the mode its max_depth asks for
/// (shadowed for direct light only, interreflected otherwise).
fn case_transfers(
    scene: &Scene,
    order: usize,
    rays: u32,
) -> Result<Vec<Option<glint_trace::prt::Transfer>>> {
    use glint_core::brdf::Material;
    use glint_trace::prt::{bake, Mode, PrtParams};
    use glint_trace::scene::Shape;
    let mut transfers = vec![];
    for o in &scene.objects {
        transfers.push(match (&o.shape, &o.material) {
            (Shape::Mesh { mesh, bvh }, Material::Diffuse { albedo }) => {
                let mode = if scene.max_depth <= 2 {
                    Mode::Shadowed
                } else {
                    Mode::Interreflected
                };
                let params = PrtParams {
                    order,
                    rays,
                    bounces: scene.max_depth.saturating_sub(2).min(4),
                    mode,
                    albedo: (albedo[0] + albedo[1] + albedo[2]) / 3.0,
                };
                Some(bake(mesh, bvh, params, &|_| {})?)
            }
            _ => None,
        });
    }
    Ok(transfers)
}

/// Realtime renderer tolerances (docs/validation.md). Diffuse scenes: as the PRT renderer
/// (the SH error predicted for the map at the renderer's order, plus margins). Glossy
/// metal and plastic (split-sum approximation: n = v = r lobe, no inter-reflection):
/// |bias| ≤ 5%, mean relative error ≤ 15%. Glass spheres (exact two-interface path, 4
/// internal bounces, lat-long lookups): |bias| ≤ 2%, mean ≤ 5%.
pub const REALTIME_GLOSSY_BIAS: f64 = 0.05;
pub const REALTIME_GLOSSY_MEAN: f64 = 0.15;
pub const REALTIME_GLASS_BIAS: f64 = 0.02;
pub const REALTIME_GLASS_MEAN: f64 = 0.05;

/// SH order of the realtime renderer's diffuse lighting and transfer in `validate`.
pub const REALTIME_SH_ORDER: usize = 4;

/// Renders a case with the real-time GPU renderer; returns the image and its tolerances
/// (max |bias|, max mean relative error).
fn render_realtime_case(
    gpu: &glint_gpu::Gpu,
    cases: &std::path::Path,
    name: &str,
    scene: &Scene,
    rays: u32,
) -> Result<(glint_trace::integrator::Rendered, f64, f64)> {
    use glint_core::brdf::Material;
    let mut args = crate::render::SceneArgs::new(String::new());
    args.cases = Some(cases.to_path_buf());
    args.case = Some(name.to_string());
    args.sh_order = REALTIME_SH_ORDER;
    args.samples = 512;
    args.prt_rays = rays;
    let mut p = crate::render::prepare(&args, Some(gpu))?;
    let all_diffuse = scene
        .objects
        .iter()
        .all(|o| matches!(o.material, Material::Diffuse { .. }));
    let glass = scene.objects.iter().any(|o| o.material.is_delta());
    let (bias, mean) = if all_diffuse {
        let (_, predicted) = predicted_sh_error(scene, REALTIME_SH_ORDER)?;
        p.transfers = case_transfers(&p.scene, REALTIME_SH_ORDER, rays)?;
        (predicted + PRT_BIAS_MARGIN, predicted + PRT_MEAN_MARGIN)
    } else if glass {
        (REALTIME_GLASS_BIAS, REALTIME_GLASS_MEAN)
    } else {
        (REALTIME_GLOSSY_BIAS, REALTIME_GLOSSY_MEAN)
    };
    let (w, h) = (p.scene.camera.width, p.scene.camera.height);
    let rgb = crate::render::render_linear(gpu, p)?;
    Ok((
        glint_trace::integrator::Rendered {
            width: w,
            height: h,
            rgb,
            se: vec![[0.0; 3]; w * h],
            normal: vec![[0.0; 3]; w * h],
            samples: (w * h) as u64,
        },
        bias,
        mean,
    ))
}

/// Tolerances of the path tracer (docs/validation.md): |bias| ≤ 1% and z std ≤ 1.5.
pub const TRACE_MAX_BIAS: f64 = 0.01;
pub const TRACE_MAX_Z_STD: f64 = 1.5;

pub fn run_validate(a: ValidateArgs) -> Result<()> {
    let names = case_names(&a.cases)?;
    let mut rows = vec![];
    let renderers: Vec<&'static str> = match a.renderer {
        RendererArg::Trace => vec!["trace"],
        RendererArg::Prt => vec!["prt"],
        RendererArg::Realtime => vec!["realtime"],
        RendererArg::All => vec!["trace", "prt", "realtime"],
    };
    let mut renderers = renderers;
    let mut skipped = vec![];
    // `all` runs the real-time renderer where there is an adapter and says so where there
    // is none; `--renderer realtime` without one is an error.
    let gpu = match (renderers.contains(&"realtime"), a.renderer) {
        (false, _) => None,
        (true, RendererArg::All) => match glint_gpu::Gpu::new() {
            Ok(g) => Some(g),
            Err(e) => {
                renderers.retain(|r| *r != "realtime");
                skipped.push(format!("realtime renderer ({e})"));
                None
            }
        },
        (true, _) => Some(glint_gpu::Gpu::new()?),
    };
    for name in names.iter().filter(|n| {
        a.only
            .as_ref()
            .map(|o| n.contains(o.as_str()))
            .unwrap_or(true)
    }) {
        let scene = load_case(&a.cases, name)?;
        let Some(refp) = scene.reference.clone() else {
            bail!("{}: case {name} names no reference", a.cases.display())
        };
        if !refp.is_file() {
            bail!(
                "{}: case {name}: reference file {} is missing",
                a.cases.display(),
                refp.display()
            );
        }
        let reference = read_channels(&refp)?;
        let mask = mask_from_normals(&reference)
            .ok_or_else(|| anyhow::anyhow!("{}: reference has no N channels", refp.display()))?;
        for &renderer in &renderers {
            let t = Instant::now();
            let bar = progress::bar(
                scene.camera.height as u64,
                &format!("validate {name} ({renderer})"),
                a.quiet,
            );
            let mut tol = (0.0, 0.0);
            let (img, predicted) = if renderer == "trace" {
                let s = settings(&scene, Some(a.spp), None, a.seed, None)?;
                (Some(render(&scene, s, &|_| bar.inc(1))), 0.0)
            } else if renderer == "realtime" {
                let g = gpu.as_ref().expect("GPU opened above");
                let (r, b, m) = render_realtime_case(g, &a.cases, name, &scene, a.prt_rays)?;
                tol = (b, m);
                (Some(r), 0.0)
            } else {
                match render_prt_case(&scene, a.prt_order, a.prt_rays, a.seed)? {
                    Some((r, p)) => (Some(r), p),
                    None => (None, 0.0),
                }
            };
            bar.finish_and_clear();
            let Some(img) = img else {
                skipped.push(format!("{name} ({renderer}: not a diffuse scene)"));
                continue;
            };
            let tmp = tempdir_path(&a.keep, &format!("{name}_{renderer}"));
            write_rendered(&tmp, &img)?;
            let ours = read_channels(&tmp)?;
            if a.keep.is_none() {
                let _ = std::fs::remove_file(&tmp);
            }
            let st = compare(&ours, &reference, Some(&mask))?;
            let pass = if renderer == "trace" {
                st.bias.abs() <= TRACE_MAX_BIAS
                    && st.z_std.map(|z| z <= TRACE_MAX_Z_STD).unwrap_or(false)
            } else if renderer == "realtime" {
                st.bias.abs() <= tol.0 && st.mean_rel_err <= tol.1
            } else {
                st.bias.abs() <= predicted + PRT_BIAS_MARGIN
                    && st.mean_rel_err <= predicted + PRT_MEAN_MARGIN
            };
            rows.push(CaseRow {
                name: name.clone(),
                renderer,
                bias: st.bias,
                mean_rel_err: st.mean_rel_err,
                p95_rel_err: st.p95_rel_err,
                z_std: if renderer == "trace" { st.z_std } else { None },
                pass,
                seconds: t.elapsed().as_secs_f64(),
            });
            if !a.json && !a.quiet {
                eprintln!("{}", rows.last().map(format_row).unwrap_or_default());
            }
        }
    }
    if !skipped.is_empty() && !a.quiet {
        eprintln!("skipped: {}", skipped.join(", "));
    }
    let failed = rows.iter().filter(|r| !r.pass).count();
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({ "cases": rows }))?
        );
    } else {
        println!(
            "{:<52} {:<8} {:>9} {:>9} {:>9} {:>7} {:>8}  result",
            "case", "renderer", "bias", "mean rel", "p95 rel", "z std", "seconds"
        );
        for r in &rows {
            println!("{}", format_row(r));
        }
    }
    if failed > 0 {
        bail!("{failed} of {} cases exceed their tolerance", rows.len());
    }
    Ok(())
}

/// One table row of `glint validate`.
fn format_row(r: &CaseRow) -> String {
    format!(
        "{:<52} {:<8} {:>+8.3}% {:>8.3}% {:>8.3}% {:>7.3} {:>8.1}  {}",
        r.name,
        r.renderer,
        100.0 * r.bias,
        100.0 * r.mean_rel_err,
        100.0 * r.p95_rel_err,
        r.z_std.unwrap_or(f64::NAN),
        r.seconds,
        if r.pass { "pass" } else { "FAIL" }
    )
}

fn tempdir_path(keep: &Option<PathBuf>, name: &str) -> PathBuf {
    match keep {
        Some(d) => {
            let _ = std::fs::create_dir_all(d);
            d.join(format!("{name}.exr"))
        }
        None => {
            std::env::temp_dir().join(format!("glint-validate-{}-{name}.exr", std::process::id()))
        }
    }
}
