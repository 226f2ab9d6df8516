//! Validation against references: every case of a cases.json rendered by the path tracer,
//! the PRT renderer and/or the real-time renderer, and compared with the case's reference
//! EXR over the object pixels, with each renderer's tolerances (docs/validation.md).

use crate::realtime::{prepare_scene_with, EnvironmentCache, RealtimeSettings};
use crate::{Error, Result};
use glint_core::brdf::Material;
use glint_core::sh::ShCoeffs;
use glint_scene::prt::{Mode, PrtParams, Transfer};
use glint_scene::{Scene, Shape};
use glint_trace::compare::{compare, mask_from_normals};
use glint_trace::exrio::{read_channels, write_rendered, Channels};
use glint_trace::integrator::{default_passes, render, Rendered, Settings};
use glint_trace::scene::TraceScene;
use serde::Serialize;
use std::path::PathBuf;
use web_time::Instant;

/// Tolerances of the path tracer: |bias| ≤ 1% + 3 SE(bias) and z std ≤ 1.5. SE(bias) is
/// the bias estimate's own standard error from both images' per-pixel standard errors
/// (glint_trace::compare, `bias_se`): far below 1% on most cases at 256 spp, but on a
/// near-mirror under small bright lamps a few pixels carry most of the variance and the
/// estimate moves by several percent between seeds (docs/validation.md).
pub const TRACE_MAX_BIAS: f64 = 0.01;
/// See [`TRACE_MAX_BIAS`]: how many standard errors of the bias estimate the tolerance
/// adds (a true bias within 1% fails with probability ≈ 0.1% per side).
pub const TRACE_BIAS_SE_FACTOR: f64 = 3.0;
/// See [`TRACE_MAX_BIAS`].
pub const TRACE_MAX_Z_STD: f64 = 1.5;

/// Whether a path-traced image's comparison with its reference is within the tolerances
/// of [`TRACE_MAX_BIAS`]; false where either image lacks standard errors.
pub fn trace_passes(st: &glint_trace::compare::Stats) -> bool {
    st.bias_se
        .is_some_and(|se| st.bias.abs() <= TRACE_MAX_BIAS + TRACE_BIAS_SE_FACTOR * se)
        && st.z_std.is_some_and(|z| z <= TRACE_MAX_Z_STD)
}

/// Whether a deterministic renderer's image (PRT, real-time) is within a tolerance of
/// `bias` on |bias| and `mean` on the mean relative error, each widened by what the
/// reference's own noise adds to it: 3 standard errors of the bias estimate
/// ([`TRACE_BIAS_SE_FACTOR`]) and the reference's noise floor (the mean relative error
/// an exact image shows against it; glint_trace::compare, `ref_noise_rel`). Both are
/// small for most references (the floor 0.3–2% on the shared cases) and large only where
/// the reference is noisy per pixel (royal_esplanade's lamps in a polished teapot: 6.6%).
pub fn deterministic_passes(st: &glint_trace::compare::Stats, bias: f64, mean: f64) -> bool {
    st.bias.abs() <= bias + TRACE_BIAS_SE_FACTOR * st.bias_se.unwrap_or(0.0)
        && st.mean_rel_err <= mean + st.ref_noise_rel.unwrap_or(0.0)
}

/// A deterministic renderer's tolerance on a case.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// Max |bias| and max mean relative error per pixel ([`deterministic_passes`]).
    PerPixel {
        /// Max |bias|.
        bias: f64,
        /// Max mean relative error.
        mean: f64,
    },
    /// Max |bias| and max block L1 of 4×4 means ([`blocks_pass`]): scenes with glTF
    /// textures, whose per-pixel error measures the filtering of detail finer than a
    /// pixel (mip levels against the pixel's box) more than the shading.
    Blocks {
        /// Max |bias|.
        bias: f64,
        /// Max block L1.
        block_l1: f64,
    },
}

impl Tolerance {
    /// Whether `st` is within it.
    pub fn passes(&self, st: &glint_trace::compare::Stats) -> bool {
        match *self {
            Tolerance::PerPixel { bias, mean } => deterministic_passes(st, bias, mean),
            Tolerance::Blocks { bias, block_l1 } => blocks_pass(st, bias, block_l1),
        }
    }
}

/// Whether a deterministic renderer's image is within `bias` on |bias| (widened by 3
/// standard errors of the bias estimate, as [`deterministic_passes`]) and `block_l1` on
/// the block L1 of 4×4 means (widened by the reference's noise floor over 16 pixels:
/// `ref_noise_rel` / 4).
pub fn blocks_pass(st: &glint_trace::compare::Stats, bias: f64, block_l1: f64) -> bool {
    st.bias.abs() <= bias + TRACE_BIAS_SE_FACTOR * st.bias_se.unwrap_or(0.0)
        && st.block_l1 <= block_l1 + st.ref_noise_rel.unwrap_or(0.0) / 4.0
}

/// Real-time tolerances of scenes with glTF textures ([`Tolerance::Blocks`]): |bias| ≤ 5%
/// as glossy scenes, block L1 ≤ 10% (the Flight Helmet: 6.9%, its per-pixel mean error
/// 21%; issue 30's goal for it is 8%).
pub const REALTIME_TEXTURED_BLOCK_L1: f64 = 0.10;

/// PRT renderer tolerances: the SH irradiance error that `glint sh --report` predicts for
/// the case's map at the PRT order (mean over 2000 normals), plus margins for the
/// reference's noise, the transfer's Monte Carlo error and silhouette pixels:
/// |bias| ≤ predicted + 1%, mean relative error ≤ predicted + 2%.
pub const PRT_BIAS_MARGIN: f64 = 0.01;
/// See [`PRT_BIAS_MARGIN`].
pub const PRT_MEAN_MARGIN: f64 = 0.02;

/// Real-time renderer tolerances. Diffuse scenes: as the PRT renderer (the SH error
/// predicted for the map at the renderer's order, plus margins). Glossy metal and plastic
/// (split-sum approximation: n = v = r lobe, no inter-reflection): |bias| ≤ 5%, mean
/// relative error ≤ 15%. Glass spheres (exact two-interface path, 4 internal bounces,
/// lat-long lookups): |bias| ≤ 2%, mean ≤ 5%.
pub const REALTIME_GLOSSY_BIAS: f64 = 0.05;
/// See [`REALTIME_GLOSSY_BIAS`].
pub const REALTIME_GLOSSY_MEAN: f64 = 0.15;
/// See [`REALTIME_GLOSSY_BIAS`].
pub const REALTIME_GLASS_BIAS: f64 = 0.02;
/// See [`REALTIME_GLOSSY_BIAS`].
pub const REALTIME_GLASS_MEAN: f64 = 0.05;
/// SH order of the real-time renderer's diffuse lighting and transfer in validation.
pub const REALTIME_SH_ORDER: usize = 4;
/// Importance samples per prefiltered texel of the real-time renderer in validation.
pub const REALTIME_SAMPLES: u32 = 512;

/// A renderer under validation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RendererKind {
    /// The reference path tracer.
    Trace,
    /// The PRT renderer (diffuse scenes only).
    Prt,
    /// The real-time GPU renderer.
    Realtime,
}

impl RendererKind {
    /// The name in reports.
    pub fn name(self) -> &'static str {
        match self {
            RendererKind::Trace => "trace",
            RendererKind::Prt => "prt",
            RendererKind::Realtime => "realtime",
        }
    }
}

/// What to validate.
#[derive(Clone, Debug)]
pub struct ValidateSettings {
    /// A cases.json with reference EXRs.
    pub cases: PathBuf,
    /// The renderers, in order.
    pub renderers: Vec<RendererKind>,
    /// Skip the real-time renderer (with a note in the report) when no GPU adapter
    /// exists, instead of failing.
    pub realtime_optional: bool,
    /// Samples per pixel of the path tracer.
    pub spp: u32,
    /// Only the cases whose name contains this.
    pub only: Option<String>,
    /// Seed of the path tracer and the PRT renderer.
    pub seed: u64,
    /// Keep the renders in this directory.
    pub keep: Option<PathBuf>,
    /// SH order of the PRT renderer's lighting and transfer (2..=5).
    pub prt_order: usize,
    /// Rays per vertex of the PRT bakes.
    pub prt_rays: u32,
    /// Rays per vertex of the real-time renderer's coloured bounce transfer (0: none).
    pub bounce_rays: u32,
    /// Light extraction for the real-time renderer (docs/realtime.md).
    pub extract_lights: Option<glint_core::lights::ExtractSettings>,
    /// What the real-time renderer's frames draw: by default
    /// [`glint_gpu::FrameSettings::validate`] — FIS with 64 samples, its most accurate
    /// specular mode at one shading sample per pixel (docs/validation.md, "Specular
    /// accuracy": every metal sphere within 5% there, two at 5.2% with 32). Its
    /// scattering is each case's (`scattering`).
    pub frame: glint_gpu::FrameSettings,
    /// The scattering replacing every case's (None: the case's own, `single` for the
    /// Mitsuba references; glint_scene::Scene::scattering).
    pub scattering: Option<glint_core::brdf::Scattering>,
}

impl ValidateSettings {
    /// The defaults of `glint validate` for `cases`: the path tracer at 256 spp; the
    /// real-time renderer with the maps' lights extracted automatically.
    pub fn new(cases: PathBuf) -> ValidateSettings {
        ValidateSettings {
            cases,
            renderers: vec![RendererKind::Trace],
            realtime_optional: false,
            spp: 256,
            only: None,
            seed: 1,
            keep: None,
            prt_order: 5,
            prt_rays: 512,
            bounce_rays: crate::realtime::DEFAULT_BOUNCE_RAYS,
            extract_lights: Some(glint_core::lights::ExtractSettings::default()),
            frame: glint_gpu::FrameSettings::validate(),
            scattering: None,
        }
    }
}

/// One case rendered by one renderer, compared with its reference.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    /// Case name.
    pub name: String,
    /// Renderer name ([`RendererKind::name`]).
    pub renderer: &'static str,
    /// Relative bias of the mean over object pixels.
    pub bias: f64,
    /// Mean per-pixel relative error.
    pub mean_rel_err: f64,
    /// 95th percentile of the per-pixel relative error.
    pub p95_rel_err: f64,
    /// Standard deviation of the z-scores (path tracer only).
    pub z_std: Option<f64>,
    /// Standard error of `bias` from the images' standard errors (for deterministic
    /// renderers the reference's alone).
    pub bias_se: Option<f64>,
    /// The reference's noise floor: the mean relative error an exact image shows against
    /// it (glint_trace::compare).
    pub ref_noise_rel: Option<f64>,
    /// Normalized L1 of 4×4 block means of luminance (glint_trace::compare).
    pub block_l1: f64,
    /// The Khronos Render Fidelity metric, dB (glint_trace::fidelity).
    pub fidelity_db: f64,
    /// Within the renderer's tolerances.
    pub pass: bool,
    /// Wall-clock seconds of the render.
    pub seconds: f64,
}

/// The results of a validation run.
#[derive(Clone, Debug, Default)]
pub struct Report {
    /// One row per (case, renderer) rendered.
    pub rows: Vec<CaseResult>,
    /// What was left out, and why.
    pub skipped: Vec<String>,
    /// Problems in the cases that did not stop them (unknown fields, ignored).
    pub warnings: Vec<String>,
}

impl Report {
    /// Rows outside their tolerance.
    pub fn failed(&self) -> usize {
        self.rows.iter().filter(|r| !r.pass).count()
    }
}

/// Progress of a validation run (all methods default to doing nothing).
pub trait Observer: Sync {
    /// A render of `rows` image rows starts.
    fn started(&self, _case: &str, _renderer: &str, _rows: u64) {}
    /// One image row of the path tracer finished (called from worker threads).
    fn row_done(&self) {}
    /// A case's comparison is done.
    fn finished(&self, _row: &CaseResult) {}
}

/// An observer that reports nothing.
pub struct Silent;
impl Observer for Silent {}

/// The order-`order` SH radiance of the case's map (its own frame, unrotated) and the mean
/// relative SH irradiance error `glint sh --report` predicts for it.
fn predicted_sh_error(scene: &Scene, order: usize) -> (ShCoeffs, f64) {
    let env = &scene.environment.map;
    let sh = glint_core::sh::project(env, order);
    let predicted = glint_core::reference::error_report(env, &sh.to_irradiance()).mean_rel_error;
    (sh, predicted)
}

/// With light extraction: the mean relative irradiance error of the residual's SH at
/// `order` plus the lights' exact irradiance, against the original map's brute force.
fn predicted_lit_error(
    scene: &Scene,
    order: usize,
    extraction: &glint_core::lights::Extraction,
) -> f64 {
    use glint_core::reference;
    let env = &scene.environment.map;
    let sh = glint_core::sh::project(&extraction.residual, order).to_irradiance();
    let normals = glint_core::sphere::fibonacci_sphere(reference::REPORT_NORMALS);
    let brute = reference::irradiance_luminance_brute_force(&reference::texels(env), &normals);
    let errors =
        reference::relative_errors_luminance_lit(&sh, &extraction.lights, &normals, &brute);
    reference::summarise(&errors, normals.len()).mean_rel_error
}

/// PRT transfers for the diffuse meshes of a case, in the mode its max_depth asks for
/// (shadowed for direct light only, interreflected otherwise).
fn case_transfers(ts: &TraceScene, order: usize, rays: u32) -> Result<Vec<Option<Transfer>>> {
    diffuse_transfers(ts, order, rays, ts.scene.max_depth > 2)
}

/// [`case_transfers`] shadowed whatever the case's depth (the coloured bounce adds the
/// interreflection), analytic spheres' on their grids too (as the real-time renderer
/// bakes them by default).
fn case_transfers_shadowed(
    ts: &TraceScene,
    order: usize,
    rays: u32,
) -> Result<Vec<Option<Transfer>>> {
    let mut t = diffuse_transfers(ts, order, rays, false)?;
    let params = PrtParams {
        order,
        rays,
        bounces: 0,
        mode: Mode::Shadowed,
        albedo: 0.0,
    };
    let others = |o: glam::DVec3, d: glam::DVec3| ts.occluded(o, d);
    for (i, o) in ts.scene.objects.iter().enumerate() {
        if let (Shape::Sphere(s), Material::Diffuse { .. }) = (&o.shape, &o.material) {
            let grid = glint_scene::prt::sphere_grid_mesh(s.center, s.radius);
            let bvh = glint_trace::bvh::Bvh::build(&grid);
            t[i] = Some(glint_trace::prt::bake_in_scene(
                &grid,
                &bvh,
                params,
                &others,
                &|_| {},
            )?);
        }
    }
    Ok(t)
}

/// The transfer of each diffuse mesh of `ts`, shadowed by every object, and with
/// `interreflected` its own interreflection at its mean albedo.
fn diffuse_transfers(
    ts: &TraceScene,
    order: usize,
    rays: u32,
    interreflected: bool,
) -> Result<Vec<Option<Transfer>>> {
    let scene = ts.scene;
    let mut transfers = vec![];
    for (i, o) in scene.objects.iter().enumerate() {
        transfers.push(match (&o.shape, &o.material) {
            (Shape::Mesh { mesh }, Material::Diffuse { albedo }) => {
                let mode = if interreflected {
                    Mode::Interreflected
                } else {
                    Mode::Shadowed
                };
                let params = PrtParams {
                    order,
                    rays,
                    bounces: scene.max_depth.saturating_sub(2).min(4),
                    mode,
                    albedo: (albedo[0] + albedo[1] + albedo[2]) / 3.0,
                };
                let bvh = ts.bvh(i).expect("meshes have a BVH");
                let others = |o: glam::DVec3, d: glam::DVec3| ts.occluded(o, d);
                Some(glint_trace::prt::bake_in_scene(
                    mesh,
                    bvh,
                    params,
                    &others,
                    &|_| {},
                )?)
            }
            _ => None,
        });
    }
    Ok(transfers)
}

/// Renders a case with the PRT renderer, or None when it has non-diffuse objects; also
/// returns the predicted SH error (mean relative irradiance error at the PRT order).
fn render_prt_case(
    ts: &TraceScene,
    order: usize,
    rays: u32,
    seed: u64,
) -> Result<Option<(Rendered, f64)>> {
    if !(2..=5).contains(&order) {
        return Err(Error::setting(
            "prt_order",
            format!("{order} is out of range 2..=5"),
        ));
    }
    if !ts.scene.all_diffuse() {
        return Ok(None);
    }
    let (unrotated, predicted) = predicted_sh_error(ts.scene, order);
    let light = glint_core::sh::rotate::rotate(
        &unrotated,
        glint_core::sh::rotate::rotation_y(ts.scene.environment.rotation_deg),
    );
    let transfers = case_transfers(ts, order, rays)?;
    Ok(
        glint_trace::prt_render::render_prt(ts, &transfers, &light, 16, seed)
            .map(|r| (r, predicted)),
    )
}

/// Prepares a case for the real-time GPU renderer as validation renders it; returns the
/// prepared scene and its tolerance. Cases sharing a map share its bake (`cache`).
pub(crate) fn prepare_realtime_case(
    gpu: &glint_gpu::Gpu,
    ts: &TraceScene,
    s: &ValidateSettings,
    cache: &mut EnvironmentCache,
) -> Result<(crate::realtime::Prepared, Tolerance)> {
    let scene = ts.scene;
    let settings = RealtimeSettings {
        sh_order: REALTIME_SH_ORDER,
        samples: REALTIME_SAMPLES,
        extract_lights: s.extract_lights,
        frame: s.frame.clone(),
        // Meshes with a diffuse part carry a shadowed transfer, glossy ones too with
        // specular occlusion (all-diffuse scenes get theirs below, in the case's own PRT
        // mode).
        prt: if scene.all_diffuse() {
            crate::realtime::PrtSource::None
        } else {
            crate::realtime::PrtSource::Bake {
                rays: s.prt_rays,
                bounce_rays: s.bounce_rays,
                cache: None,
            }
        },
        ..RealtimeSettings::default()
    };
    let models = crate::realtime::models(scene, settings.all_models);
    let env = cache.get(&scene.environment.map, &models, &settings, Some(gpu))?;
    let glass = scene.objects.iter().any(|o| o.material.is_delta());
    let textured = scene
        .objects
        .iter()
        .any(|o| o.gltf.as_ref().is_some_and(|g| g.has_textures()));
    let (bias, mean, transfers) = if scene.all_diffuse() {
        let predicted = match &env.extraction {
            Some(x) => predicted_lit_error(scene, REALTIME_SH_ORDER, x),
            None => predicted_sh_error(scene, REALTIME_SH_ORDER).1,
        };
        let transfers = if ts.scene.max_depth > 2 && s.bounce_rays > 0 {
            // Interreflection as the real-time renderer bakes it by default: the shadowed
            // transfer with the coloured bounce off every surface.
            let mut t = case_transfers_shadowed(ts, REALTIME_SH_ORDER, s.prt_rays)?;
            let targets = crate::realtime::bounce_targets(ts.scene, &t);
            crate::realtime::add_bounces(ts, &targets, &mut t, REALTIME_SH_ORDER, s.bounce_rays)?;
            t
        } else {
            case_transfers(ts, REALTIME_SH_ORDER, s.prt_rays)?
        };
        (
            predicted + PRT_BIAS_MARGIN,
            predicted + PRT_MEAN_MARGIN,
            Some(transfers),
        )
    } else if glass {
        (REALTIME_GLASS_BIAS, REALTIME_GLASS_MEAN, None)
    } else if textured {
        (REALTIME_GLOSSY_BIAS, REALTIME_TEXTURED_BLOCK_L1, None)
    } else {
        (REALTIME_GLOSSY_BIAS, REALTIME_GLOSSY_MEAN, None)
    };
    let mut p = prepare_scene_with(scene.clone(), &settings, env)?;
    if let Some(t) = transfers {
        p.transfers = t;
    }
    let tolerance = if textured && !scene.all_diffuse() {
        Tolerance::Blocks {
            bias,
            block_l1: mean,
        }
    } else {
        Tolerance::PerPixel { bias, mean }
    };
    Ok((p, tolerance))
}

/// A real-time image as a [`Rendered`] (no standard errors, no normals).
pub(crate) fn rendered_from_rgb(w: usize, h: usize, rgb: Vec<[f32; 3]>) -> Rendered {
    Rendered {
        width: w,
        height: h,
        rgb,
        se: vec![[0.0; 3]; w * h],
        normal: vec![[0.0; 3]; w * h],
        samples: (w * h) as u64,
    }
}

/// Renders a case with the real-time GPU renderer; returns the image and its tolerances
/// (max |bias|, max mean relative error). Cases sharing a map share its bake (`cache`).
fn render_realtime_case(
    gpu: &glint_gpu::Gpu,
    ts: &TraceScene,
    s: &ValidateSettings,
    cache: &mut EnvironmentCache,
) -> Result<(Rendered, Tolerance)> {
    let (p, tolerance) = prepare_realtime_case(gpu, ts, s, cache)?;
    let (w, h) = (p.scene.camera.width, p.scene.camera.height);
    let rgb = p.render_linear(gpu)?;
    Ok((rendered_from_rgb(w, h, rgb), tolerance))
}

/// The reference image of case `name` of `cases` at `path`, and its object mask (from its
/// normal channels).
pub(crate) fn read_reference(
    cases: &std::path::Path,
    name: &str,
    path: Option<&std::path::Path>,
) -> Result<(Channels, Vec<bool>)> {
    let Some(refp) = path else {
        return Err(Error::Invalid(format!(
            "{}: case {name} names no reference",
            cases.display()
        )));
    };
    if !refp.is_file() {
        return Err(Error::Invalid(format!(
            "{}: case {name}: reference file {} is missing",
            cases.display(),
            refp.display()
        )));
    }
    let reference = read_channels(refp)?;
    let mask = mask_from_normals(&reference)
        .ok_or_else(|| Error::decode(refp, "reference has no N channels"))?;
    Ok((reference, mask))
}

impl CaseResult {
    /// The row of case `name` rendered by `renderer` with statistics `st`: judged by the
    /// path tracer's rule, or by the deterministic renderers' `tolerance` (max |bias|, max
    /// mean relative error).
    fn judged(
        name: &str,
        renderer: RendererKind,
        st: &glint_trace::compare::Stats,
        tolerance: Option<Tolerance>,
        took: std::time::Duration,
    ) -> CaseResult {
        let pass = match tolerance {
            None => trace_passes(st),
            Some(t) => t.passes(st),
        };
        CaseResult {
            name: name.to_string(),
            renderer: renderer.name(),
            bias: st.bias,
            mean_rel_err: st.mean_rel_err,
            p95_rel_err: st.p95_rel_err,
            block_l1: st.block_l1,
            fidelity_db: st.fidelity_db,
            z_std: if renderer == RendererKind::Trace {
                st.z_std
            } else {
                None
            },
            bias_se: st.bias_se,
            ref_noise_rel: st.ref_noise_rel,
            pass,
            seconds: took.as_secs_f64(),
        }
    }
}

/// Renders every selected case with every selected renderer and compares it with its
/// reference.
pub fn run(s: &ValidateSettings, observer: &dyn Observer) -> Result<Report> {
    if s.spp == 0 {
        return Err(Error::setting("spp", "must be at least 1"));
    }
    let names = glint_scene::file::case_names(&s.cases)?;
    let mut report = Report::default();
    let mut renderers = s.renderers.clone();
    let gpu = if renderers.contains(&RendererKind::Realtime) {
        match glint_gpu::Gpu::new() {
            Ok(g) => Some(g),
            Err(e) if s.realtime_optional => {
                renderers.retain(|r| *r != RendererKind::Realtime);
                report.skipped.push(format!("realtime renderer ({e})"));
                None
            }
            Err(e) => return Err(e),
        }
    } else {
        None
    };
    let selected = names.iter().filter(|n| {
        s.only
            .as_ref()
            .map(|o| n.contains(o.as_str()))
            .unwrap_or(true)
    });
    let mut env_cache = EnvironmentCache::default();
    for name in selected {
        let scene = glint_scene::load(&glint_scene::SceneRequest {
            scattering: s.scattering,
            ..glint_scene::SceneRequest::new(glint_scene::SceneSource::Case {
                cases: s.cases.clone(),
                name: name.clone(),
            })
        })?;
        report.warnings.extend(scene.warnings.iter().cloned());
        let (reference, mask) = read_reference(&s.cases, name, scene.reference.as_deref())?;
        let ts = TraceScene::new(&scene)?;
        for &renderer in &renderers {
            let t = Instant::now();
            observer.started(name, renderer.name(), scene.camera.height as u64);
            let (img, tolerance) = match renderer {
                RendererKind::Trace => {
                    let spp = s.spp;
                    let settings = Settings {
                        spp,
                        max_depth: scene.max_depth.max(1),
                        seed: s.seed,
                        passes: default_passes(spp),
                    };
                    (Some(render(&ts, settings, &|_| observer.row_done())), None)
                }
                RendererKind::Realtime => {
                    let g = gpu.as_ref().expect("GPU opened above");
                    let (r, tolerance) = render_realtime_case(g, &ts, s, &mut env_cache)?;
                    (Some(r), Some(tolerance))
                }
                RendererKind::Prt => match render_prt_case(&ts, s.prt_order, s.prt_rays, s.seed)? {
                    Some((r, p)) => (
                        Some(r),
                        Some(Tolerance::PerPixel {
                            bias: p + PRT_BIAS_MARGIN,
                            mean: p + PRT_MEAN_MARGIN,
                        }),
                    ),
                    None => (None, None),
                },
            };
            let Some(img) = img else {
                report
                    .skipped
                    .push(format!("{name} ({}: not a diffuse scene)", renderer.name()));
                continue;
            };
            if let Some(dir) = &s.keep {
                let _ = std::fs::create_dir_all(dir);
                write_rendered(&dir.join(format!("{name}_{}.exr", renderer.name())), &img)?;
            }
            let st = compare(&Channels::from_rendered(&img), &reference, Some(&mask))?;
            let row = CaseResult::judged(name, renderer, &st, tolerance, t.elapsed());
            report.rows.push(row);
            observer.finished(report.rows.last().expect("pushed"));
        }
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glint_trace::compare::Stats;

    fn stats(bias: f64, bias_se: Option<f64>, z_std: Option<f64>) -> Stats {
        Stats {
            pixels: 40000,
            bias,
            mean_rel_err: 0.05,
            p95_rel_err: 0.1,
            rmse: 0.01,
            psnr: 40.0,
            z_mean: Some(0.0),
            z_std,
            bias_se,
            ref_noise_rel: Some(0.01),
            block_l1: 0.01,
            fidelity_db: -30.0,
        }
    }

    #[test]
    fn the_trace_bias_tolerance_grows_with_the_bias_estimates_noise_only() {
        // A quiet case (SE 0.05%): 1% + 0.15%.
        assert!(trace_passes(&stats(0.0114, Some(0.0005), Some(1.0))));
        assert!(!trace_passes(&stats(0.0116, Some(0.0005), Some(1.0))));
        assert!(!trace_passes(&stats(-0.0116, Some(0.0005), Some(1.0))));
        // A near-mirror under small lamps (SE 1.9%): 1% + 5.7%.
        assert!(trace_passes(&stats(0.036, Some(0.019), Some(1.05))));
        assert!(!trace_passes(&stats(-0.068, Some(0.019), Some(1.05))));
        // The z-score test and the standard errors are still required.
        assert!(!trace_passes(&stats(0.0, Some(0.0005), Some(1.6))));
        assert!(!trace_passes(&stats(0.0, None, Some(1.0))));
        assert!(!trace_passes(&stats(0.0, Some(0.0005), None)));
    }

    #[test]
    fn deterministic_tolerances_grow_with_the_references_noise_only() {
        // Glossy real-time tolerance 5% / 15%; the reference: bias SE 0.5%, floor 1%
        // (mean_rel_err 5% in `stats`).
        let st = |bias, mean, se, floor| Stats {
            mean_rel_err: mean,
            ref_noise_rel: floor,
            ..stats(bias, se, None)
        };
        assert!(deterministic_passes(
            &st(0.064, 0.159, Some(0.005), Some(0.01)),
            0.05,
            0.15
        ));
        assert!(!deterministic_passes(
            &st(0.066, 0.10, Some(0.005), Some(0.01)),
            0.05,
            0.15
        ));
        assert!(!deterministic_passes(
            &st(0.0, 0.161, Some(0.005), Some(0.01)),
            0.05,
            0.15
        ));
        // A reference without standard errors: the plain tolerances.
        assert!(deterministic_passes(
            &st(0.05, 0.15, None, None),
            0.05,
            0.15
        ));
        assert!(!deterministic_passes(
            &st(0.051, 0.10, None, None),
            0.05,
            0.15
        ));
        assert!(!deterministic_passes(
            &st(0.0, 0.151, None, None),
            0.05,
            0.15
        ));
    }
}
