//! `glint render`: the real-time renderer, headless. A built-in scene (`paper`,
//! `paper-teapot`, `paper-glass`), a scene file or a cases.json case, under an environment
//! map (default: the bundled assets/venice_sunset_1k.hdr), to PNG (exposure, tone mapping,
//! sRGB) or EXR (linear radiance × 2^EV, no tone mapping).

use crate::cli::args::{parse_extract_lights, FrameArgs, Preset, SceneSourceArgs};
use anyhow::{anyhow, bail, Result};
use clap::Args;
use glint::realtime::{prepare, PrtSource, RealtimeSettings};
use glint_core::brdf::shading::PointLight;
use glint_gpu::Gpu;
use glint_scene::SceneRequest;
use std::path::PathBuf;
use std::time::Instant;

/// Scene and environment options shared by `render`, `view` and `bench frame`.
#[derive(Args, Clone, Debug)]
pub struct SceneArgs {
    /// The scene, its environment and image size.
    #[command(flatten)]
    pub source: SceneSourceArgs,
    /// SH order of the diffuse lighting (0..=8).
    #[arg(long, default_value_t = 2)]
    pub sh_order: usize,
    /// Edge of the prefiltered specular cube.
    #[arg(long, default_value_t = 256)]
    pub cube_size: usize,
    /// Importance samples per prefiltered texel.
    #[arg(long, default_value_t = 256)]
    pub samples: u32,
    /// SH irradiance for meshes instead of the shadowed PRT transfer. By default every mesh
    /// with a diffuse part gets the shadowed PRT transfer (the paper's per-vertex dot
    /// product, shadows included; every object occludes), baked once per scene geometry
    /// and settings and cached (GLINT_CACHE_DIR, else ~/.cache/glint).
    #[arg(long)]
    pub no_prt: bool,
    /// PRT transfer file (from `glint prt`) for the first mesh instead of baking.
    #[arg(long)]
    pub prt_file: Option<PathBuf>,
    /// Rays per vertex of the PRT bake.
    #[arg(long, default_value_t = 256)]
    pub prt_rays: u32,
    /// Rays per vertex of the coloured bounce transfer (the light one bounce off the
    /// scene's surfaces brings each mesh; docs/realtime.md); 0: none.
    #[arg(long, default_value_t = glint::realtime::DEFAULT_BOUNCE_RAYS)]
    pub bounce_rays: u32,
    /// Bake the environment on the GPU (compute passes) instead of the CPU.
    #[arg(long)]
    pub gpu_bake: bool,
    /// Point light "x,y,z,I" (radiant intensity I in W/sr, white); repeatable, up to 4.
    #[arg(long = "light")]
    pub lights: Vec<String>,
    /// Ambient radiance of the paper's ambient term.
    #[arg(long, default_value_t = 0.0)]
    pub ambient: f32,
    /// The map's concentrated lights (sun, lamps) as analytic disc lights with shadows:
    /// `auto` (found by the documented threshold), a count 1..=8, or `off` (everything
    /// stays in the SH and the prefiltered cube) (docs/realtime.md, "Extracted lights").
    #[arg(long, value_name = "auto|K|off", default_value = "auto")]
    pub extract_lights: String,
    /// Light detection threshold of --extract-lights, × the map's mean luminance.
    #[arg(long, default_value_t = glint_core::lights::AUTO_THRESHOLD)]
    pub light_threshold: f64,
    /// What the frames draw.
    #[command(flatten)]
    pub frame: FrameArgs,
    /// Prefilter for both microfacet models whatever the materials use (the viewer, where
    /// the model can be switched at run time).
    #[arg(skip)]
    pub all_models: bool,
}

/// SceneArgs alone, to parse a command line's defaults.
#[derive(clap::Parser)]
struct SceneOnly {
    #[command(flatten)]
    scene: SceneArgs,
}

impl SceneArgs {
    /// The defaults of `glint render` for `scene` (the flags' own defaults, parsed).
    pub fn new(scene: String) -> SceneArgs {
        use clap::Parser;
        let mut a = SceneOnly::parse_from(["glint"]).scene;
        a.source.scene = scene;
        a
    }
}

fn parse_light(s: &str) -> Result<PointLight> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| anyhow!("--light must be x,y,z,I (numbers), not '{s}'"))?;
    if v.len() != 4 || v.iter().any(|x| !x.is_finite()) || v[3] < 0.0 {
        bail!("--light must be x,y,z,I with I ≥ 0, not '{s}'");
    }
    Ok(PointLight::new(
        glam::DVec3::new(v[0], v[1], v[2]),
        [v[3]; 3],
    ))
}

impl SceneArgs {
    /// The scene request and the real-time settings these arguments describe.
    pub fn settings(&self) -> Result<(SceneRequest, RealtimeSettings)> {
        let request = self.source.request()?;
        let prt = match (&self.prt_file, self.no_prt) {
            (Some(f), _) => PrtSource::File(f.clone()),
            (None, false) => PrtSource::Bake {
                rays: self.prt_rays,
                bounce_rays: self.bounce_rays,
                cache: glint::realtime::prt_cache_dir(),
            },
            (None, true) => PrtSource::None,
        };
        let settings = RealtimeSettings {
            sh_order: self.sh_order,
            cube_size: self.cube_size,
            samples: self.samples,
            prt,
            gpu_bake: self.gpu_bake,
            lights: self
                .lights
                .iter()
                .map(|s| parse_light(s))
                .collect::<Result<_>>()?,
            ambient: self.ambient,
            all_models: self.all_models,
            extract_lights: parse_extract_lights(&self.extract_lights)?.map(|count| {
                glint_core::lights::ExtractSettings {
                    count,
                    threshold: self.light_threshold,
                }
            }),
            frame: self.frame.settings(Preset::Interactive),
        };
        settings.check()?;
        Ok((request, settings))
    }
}

/// Arguments of `glint render`.
#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Output: .png (tone-mapped sRGB) or .exr (linear).
    #[arg(short, long, default_value = "glint.png")]
    pub output: PathBuf,
    /// Print a JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
    #[arg(long, short)]
    pub quiet: bool,
}

pub fn run(a: RenderArgs) -> Result<()> {
    let ext = a
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
        .unwrap_or_default();
    if ext != "png" && ext != "exr" {
        bail!("{}: output must be .png or .exr", a.output.display());
    }
    let (request, settings) = a.scene.settings()?;
    let gpu = Gpu::new()?;
    let p = prepare(&request, &settings, Some(&gpu))?;
    crate::cli::print_warnings(&p.scene.warnings);
    let (w, h) = (p.scene.camera.width, p.scene.camera.height);
    let (bake_ms, prt_ms) = (p.bake_ms, p.prt_ms);
    let mut r = p.renderer(&gpu)?;
    // The first frame compiles the pipelines; time the second.
    r.render(&gpu, &p.view)?;
    // Timed: one frame rendered, completed and read back (encoding excluded).
    let t = Instant::now();
    let (bytes, frame_ms) = if ext == "png" {
        let rgb = r.render_srgb8(&gpu, &p.view)?;
        let frame_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut png = vec![];
        glint_core::encode::encode_png_rgb8(&mut png, w as u32, h as u32, &rgb)?;
        (png, frame_ms)
    } else {
        let scale = 2f32.powf(p.view.settings.exposure_ev);
        let linear = r.render_linear(&gpu, &p.view)?;
        let frame_ms = t.elapsed().as_secs_f64() * 1e3;
        let img = glint_core::RgbImage {
            width: w,
            height: h,
            pixels: linear.into_iter().map(|c| c.map(|v| v * scale)).collect(),
        };
        (
            glint_core::encode::encode(&img, glint_core::encode::ImageFormat::Exr)?,
            frame_ms,
        )
    };
    glint_core::encode::write_atomic(&a.output, &bytes)?;
    let (adapter, backend) = gpu.describe();
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::json!({
                "scene": p.scene.name,
                "output": a.output,
                "width": w, "height": h,
                "adapter": adapter, "backend": backend,
                "bake_ms": bake_ms, "prt_ms": prt_ms, "frame_ms": frame_ms,
                "extracted_lights": p.extraction.as_ref().map(|(l, _)| {
                    l.iter().map(|l| glint_core::lights::LightEntry::from(&l.rotated_y(p.view.env_rotation_deg))).collect::<Vec<_>>()
                }),
            }))?
        );
    } else if !a.quiet {
        eprintln!(
            "{}: {w}x{h} on {adapter} ({backend}); bake {bake_ms:.0} ms, frame + readback {frame_ms:.1} ms → {}",
            p.scene.name,
            a.output.display()
        );
    }
    Ok(())
}
