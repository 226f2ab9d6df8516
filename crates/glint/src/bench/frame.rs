//! `glint bench frame`: the real-time frame against a trivial full-screen pass and a
//! sky-only frame of the same size and sample count, timed in the same rounds.

use super::median;
use crate::realtime::RealtimeSettings;
use anyhow::Result;
use glint_scene::SceneRequest;
use serde::Serialize;
use web_time::Instant;

/// One scene, mode, size and MSAA count.
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct FrameCase {
    pub scene: String,
    pub mode: &'static str,
    pub width: usize,
    pub height: usize,
    pub msaa: u32,
    /// Whether the renderer culled hidden mesh triangles (glint-gpu renderer/culling.rs).
    pub occlusion_culling: bool,
    pub frame_ms: f64,
    pub fps: f64,
    /// The sky-only frame of the same size and samples, timed in the same rounds as this
    /// case (each round: trivial pass, sky-only frame, this frame).
    pub sky_ms: f64,
    /// The trivial full-screen pass of the same size and samples, same rounds.
    pub trivial_ms: f64,
    /// frame_ms / sky_ms.
    pub ratio_to_sky: f64,
    /// frame_ms / trivial_ms.
    pub ratio_to_trivial: f64,
    /// Scenes with glTF materials: the same geometry with one untextured material (the
    /// first material's factors, no textures), same rounds.
    pub untextured_ms: Option<f64>,
    /// frame_ms / untextured_ms.
    pub ratio_to_untextured: Option<f64>,
}

/// The sky-only baseline of one size and MSAA count.
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct SkyCase {
    pub width: usize,
    pub height: usize,
    pub msaa: u32,
    pub frame_ms: f64,
}

/// The trivial-pass baseline of one size and MSAA count (the same fields).
pub type TrivialCase = SkyCase;

/// The report (fields: docs/cli.md, `glint bench frame --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct FrameBench {
    pub adapter: String,
    pub backend: String,
    pub frames: usize,
    pub cases: Vec<FrameCase>,
    /// Baseline: the environment alone (skybox pass + output pass), same sizes; the
    /// median over the modes of each case's `sky_ms`.
    pub sky_only: Vec<SkyCase>,
    /// Baseline: one full-screen triangle of constant colour into an rgba16f target of
    /// the same size and samples (glint_gpu::baseline), submitted and waited for; the
    /// median over the modes of each case's `trivial_ms`.
    pub trivial: Vec<TrivialCase>,
    /// The glTF materials' textures, per renderer made (one per size and MSAA count):
    /// milliseconds making their mip levels on the CPU, and creating and writing the GPU
    /// textures (0 without glTF textures).
    pub texture_mips_ms: f64,
    /// See `texture_mips_ms`.
    pub texture_upload_ms: f64,
}

/// The timed modes: SH or PRT diffuse, the same without occlusion culling, FIS specular
/// (with 64 samples also without its reflection rays), without the rays between objects
/// (`-noscene`), extracted lights, their shadows.
pub const MODES: [&str; 10] = [
    "sh",
    "prt",
    "prt-noscene",
    "prt-nocull",
    "prt+fis16",
    "prt+fis64",
    "prt+fis64-norays",
    "prt+fis64-noscene",
    "prt+lights",
    "prt+lights+shadows",
];

/// Modes timed only when `--modes` names them (seconds per frame on software adapters):
/// the FIS 64 frame with meshes shaded per sample (`--sample-shading`), and the quality
/// mode, per sample and supersampled 2× (`--sample-shading --supersample 2`).
pub const OPT_IN_MODES: [&str; 2] = ["prt+fis64+per-sample", "prt+fis64+quality"];

/// Median milliseconds of each of `runs` over `frames` rounds, after three untimed ones;
/// each round calls every run once, in turn, so that a case and its baselines see the
/// same state of a shared machine (whose speed moves by tens of percent between minutes).
/// Each call submits and waits for the GPU.
fn time_interleaved(
    frames: usize,
    runs: &mut [&mut dyn FnMut() -> glint_core::Result<()>],
) -> Result<Vec<f64>> {
    for _ in 0..3 {
        for run in runs.iter_mut() {
            run()?;
        }
    }
    let mut ms = vec![Vec::with_capacity(frames); runs.len()];
    for _ in 0..frames {
        for (run, ms) in runs.iter_mut().zip(&mut ms) {
            let t = Instant::now();
            run()?;
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok(ms.into_iter().map(median).collect())
}

/// What `run` measures: the scene (`scene` names it in the report), how it is prepared,
/// `frames` timed rounds per case, and the sizes, MSAA counts and [`MODES`] to time.
pub struct FrameParams {
    /// The scene's name in the report.
    pub scene: String,
    /// The scene.
    pub request: SceneRequest,
    /// Its preparation (the modes change the frame settings per case).
    pub settings: RealtimeSettings,
    /// Timed rounds per case (after three untimed ones).
    pub frames: usize,
    /// Image sizes.
    pub sizes: Vec<(usize, usize)>,
    /// MSAA sample counts (1, 4).
    pub msaa: Vec<u32>,
    /// Modes, of [`MODES`] and [`OPT_IN_MODES`].
    pub modes: Vec<&'static str>,
}

impl FrameCase {
    /// The case of `scene` in `mode` at `(width, height, msaa)` from its times
    /// `[trivial_ms, sky_ms, frame_ms]`.
    fn new(
        scene: &str,
        mode: &'static str,
        (width, height, msaa): (usize, usize, u32),
        occlusion_culling: bool,
        [trivial_ms, sky_ms, ms]: [f64; 3],
        untextured_ms: Option<f64>,
    ) -> FrameCase {
        FrameCase {
            scene: scene.to_string(),
            mode,
            width,
            height,
            msaa,
            occlusion_culling,
            frame_ms: ms,
            fps: 1000.0 / ms,
            sky_ms,
            trivial_ms,
            ratio_to_sky: ms / sky_ms,
            ratio_to_trivial: ms / trivial_ms,
            untextured_ms,
            ratio_to_untextured: untextured_ms.map(|u| ms / u),
        }
    }
}

/// `frame` set up for `mode` (of [`MODES`] and [`OPT_IN_MODES`]) from the prepared frame
/// `prepared`; `lights` are the map's extracted lights.
fn apply_mode(
    frame: &mut glint_gpu::Frame,
    prepared: &glint_gpu::Frame,
    mode: &str,
    lights: &[glint_core::lights::DistantLight],
) {
    frame.settings.prt = mode != "sh";
    // Rays between objects (the default), off for the -noscene modes.
    frame.settings.scene_rays = prepared.settings.scene_rays && !mode.ends_with("-noscene");
    // The specular occlusion's reflection rays against the mesh with FIS (the
    // paper teapot's m = 0.08 traces them), off for prt+fis64-norays.
    frame.settings.reflection_rays =
        prepared.settings.reflection_rays && mode != "prt+fis64-norays";
    // Meshes shaded per MSAA sample, and supersampled 2× in the quality mode.
    frame.settings.sample_shading = mode.starts_with("prt+fis64+");
    frame.settings.supersample = if mode == "prt+fis64+quality" { 2 } else { 1 };
    // The specular term by filtered importance sampling, 16 samples
    // (--specular fis) and 64 (validate's).
    frame.settings.specular = glint_gpu::Specular::from_samples(match mode {
        "prt+fis16" => 16,
        m if m.starts_with("prt+fis64") => 64,
        _ => 0,
    });
    // Extracted disc lights, without and with their shadow passes and PCSS.
    frame.distant_lights = if mode.starts_with("prt+lights") {
        lights.to_vec()
    } else {
        vec![]
    };
    frame.settings.shadows = mode == "prt+lights+shadows";
}

/// Runs the benchmark; `progress` is told each case's time as it is measured.
pub fn run(params: &FrameParams, progress: &dyn Fn(&str)) -> Result<FrameBench> {
    use glint_gpu::renderer::Renderer;
    let FrameParams {
        scene,
        request,
        settings,
        frames,
        sizes,
        msaa: msaa_counts,
        modes,
    } = params;
    let (frames, scene) = (*frames, scene.clone());
    let gpu = glint_gpu::Gpu::new()?;
    let (adapter, backend) = gpu.describe();
    progress(&format!("preparing {scene} (environment and PRT bake)…"));
    let p = crate::realtime::prepare(request, settings, Some(&gpu))?;
    // The map's extracted lights for the light modes (prepared with the default
    // `--extract-lights auto`).
    let lights = p
        .extraction
        .as_ref()
        .map(|(l, _)| l.clone())
        .unwrap_or_default();
    let mut cases = vec![];
    let mut sky_only = vec![];
    let mut trivial = vec![];
    // The same geometry with one untextured material, for scenes with glTF materials.
    let untextured: Option<Vec<glint_scene::Object>> = p
        .scene
        .objects
        .iter()
        .find_map(|o| o.gltf.as_ref())
        .map(|first| {
            let material = first.factors();
            p.scene
                .objects
                .iter()
                .map(|o| glint_scene::Object {
                    gltf: None,
                    material: material.clone(),
                    ..o.clone()
                })
                .collect()
        });
    let (mut mips_ms, mut upload_ms) = (0.0, 0.0);
    for &(w, h) in sizes {
        for &msaa in msaa_counts {
            let pass = glint_gpu::baseline::TrivialPass::new(&gpu, w as u32, h as u32, msaa)?;
            let camera = glint_scene::source::resized(&p.scene.camera, w, h);
            let mut view = p.view.clone();
            view.camera = camera;
            view.settings.msaa = msaa;
            // The sky-only frame keeps the prepared view whatever the mode changes.
            let sky_view = view.clone();
            let mut sky = Renderer::new(&gpu, &[], &camera, p.environment.clone(), &[], msaa)?;
            let (mut trivial_all, mut sky_all) = (vec![], vec![]);
            let mut r = Renderer::new(
                &gpu,
                &p.scene.objects,
                &camera,
                p.environment.clone(),
                &p.transfers,
                msaa,
            )?;
            let times = r.texture_times();
            mips_ms += times.mips.as_secs_f64() * 1e3;
            upload_ms += times.upload.as_secs_f64() * 1e3;
            let mut plain = match &untextured {
                Some(objects) => Some(Renderer::new(
                    &gpu,
                    objects,
                    &camera,
                    p.environment.clone(),
                    &p.transfers,
                    msaa,
                )?),
                None => None,
            };
            // The adapter's default (on for CPU adapters at 4× MSAA); off for prt-nocull.
            let culling = r.occlusion_culling();
            for &mode in modes {
                r.set_occlusion_culling(culling && mode != "prt-nocull")?;
                if let Some(plain) = plain.as_mut() {
                    plain.set_occlusion_culling(culling && mode != "prt-nocull")?;
                }
                apply_mode(&mut view, &p.view, mode, &lights);
                crate::realtime::check_sample_shading(&view, &gpu)?;
                let times = match plain.as_mut() {
                    Some(plain) => time_interleaved(
                        frames,
                        &mut [
                            &mut || pass.render(&gpu),
                            &mut || sky.render(&gpu, &sky_view),
                            &mut || r.render(&gpu, &view),
                            &mut || plain.render(&gpu, &view),
                        ],
                    )?,
                    None => time_interleaved(
                        frames,
                        &mut [
                            &mut || pass.render(&gpu),
                            &mut || sky.render(&gpu, &sky_view),
                            &mut || r.render(&gpu, &view),
                        ],
                    )?,
                };
                let (trivial_ms, sky_ms, ms) = (times[0], times[1], times[2]);
                let untextured_ms = times.get(3).copied();
                trivial_all.push(trivial_ms);
                sky_all.push(sky_ms);
                let culled = r.occlusion_culling();
                cases.push(FrameCase::new(
                    &scene,
                    mode,
                    (w, h, msaa),
                    culled,
                    [trivial_ms, sky_ms, ms],
                    untextured_ms,
                ));
                let plain_note = untextured_ms
                    .map(|u| format!(", one untextured material {u:.2} ms: {:.2}×", ms / u))
                    .unwrap_or_default();
                progress(&format!(
                    "{scene} {mode} {w}x{h} {msaa}x: {ms:.2} ms ({:.1} FPS; sky only {sky_ms:.2} ms, trivial pass {trivial_ms:.2} ms{plain_note})",
                    1000.0 / ms
                ));
            }
            trivial.push(TrivialCase {
                width: w,
                height: h,
                msaa,
                frame_ms: median(trivial_all),
            });
            sky_only.push(SkyCase {
                width: w,
                height: h,
                msaa,
                frame_ms: median(sky_all),
            });
        }
    }
    Ok(FrameBench {
        adapter,
        backend,
        frames,
        cases,
        sky_only,
        trivial,
        texture_mips_ms: mips_ms,
        texture_upload_ms: upload_ms,
    })
}
