//! `glint render`: the real-time renderer, headless. A built-in scene (`paper`,
//! `paper-teapot`, `paper-glass`), a scene file or a cases.json case, under an environment
//! map (default: the bundled assets/venice_sunset_1k.hdr), to PNG (exposure, tone mapping,
//! sRGB) or EXR (linear radiance × 2^EV, no tone mapping).

use anyhow::{anyhow, bail, Result};
use clap::Args;
use glint::realtime::{prepare, PrtSource, RealtimeSettings};
use glint_core::brdf::shading::PointLight;
use glint_core::envmap::LatLongRows;
use glint_gpu::{Gpu, Tonemap};
use glint_scene::source::parse_size;
use glint_scene::{SceneRequest, SceneSource};
use std::path::PathBuf;
use std::time::Instant;

/// Scene and environment options shared by `render`, `view` and `bench frame`.
#[derive(Args, Clone, Debug)]
pub struct SceneArgs {
    /// Built-in scene (paper, paper-teapot, paper-glass), a mesh (.obj, .gltf, .glb) or a
    /// scene JSON file.
    #[arg(long, default_value = "paper")]
    pub scene: String,
    /// A cases.json (with --case): render that case with its camera.
    #[arg(long)]
    pub cases: Option<PathBuf>,
    /// Case name in --cases.
    #[arg(long)]
    pub case: Option<String>,
    /// Environment map for built-in scenes (default: the bundled venice_sunset_1k.hdr).
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Lat-long row placement of --env: centre or poles.
    #[arg(long, default_value = "centre")]
    pub latlong_rows: String,
    /// Environment rotation about +Y in degrees (default: the scene's).
    #[arg(long)]
    pub env_rotation: Option<f64>,
    /// Image size WxH (default: 1280x720 for built-in scenes, the case's size otherwise).
    #[arg(long)]
    pub size: Option<String>,
    /// Add a shadow-catching ground plane under the objects (12×12 units, diffuse, of
    /// this albedo; default 0.5).
    #[arg(long, value_name = "ALBEDO", num_args = 0..=1, default_missing_value = "0.5")]
    pub ground: Option<f64>,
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
    /// Bake the environment on the GPU (compute passes) instead of the CPU.
    #[arg(long)]
    pub gpu_bake: bool,
    /// Point light "x,y,z,I" (radiant intensity I in W/sr, white); repeatable, up to 4.
    #[arg(long = "light")]
    pub lights: Vec<String>,
    /// Ambient radiance of the paper's ambient term.
    #[arg(long, default_value_t = 0.0)]
    pub ambient: f32,
    /// MSAA samples (1 or 4).
    #[arg(long, default_value_t = 4)]
    pub msaa: u32,
    /// Leave out the specular term.
    #[arg(long)]
    pub no_specular: bool,
    /// Specular term: split-sum (one prefiltered lookup in the dominant direction) or fis
    /// (filtered importance sampling of the BRDF over the prefiltered chain; slower, exact
    /// lobe shape at grazing angles).
    #[arg(long, default_value = "split-sum")]
    pub specular: String,
    /// BRDF samples per pixel of --specular fis (1..=256).
    #[arg(long, default_value_t = 16)]
    pub fis_samples: u32,
    /// Leave out the diffuse (SH or PRT) term.
    #[arg(long)]
    pub no_diffuse: bool,
    /// Black background instead of the environment.
    #[arg(long)]
    pub no_skybox: bool,
    /// The map's concentrated lights (sun, lamps) as analytic disc lights with shadows:
    /// `auto` (found by the documented threshold), a count 1..=8, or `off` (everything
    /// stays in the SH and the prefiltered cube) (docs/realtime.md, "Extracted lights").
    #[arg(long, value_name = "auto|K|off", default_value = "auto")]
    pub extract_lights: String,
    /// Light detection threshold of --extract-lights, × the map's mean luminance.
    #[arg(long, default_value_t = glint_core::lights::AUTO_THRESHOLD)]
    pub light_threshold: f64,
    /// No shadow maps for the extracted lights.
    #[arg(long)]
    pub no_shadows: bool,
    /// No specular occlusion of meshes (on by default: the specular lobe's share that
    /// the mesh's PRT visibility finds occluded takes the mesh's own baked radiance;
    /// docs/realtime.md, "Specular occlusion").
    #[arg(long)]
    pub no_specular_occlusion: bool,
    /// No specular antialiasing of meshes (each pixel's lobe widened by the spread of the
    /// mesh's normals over it; docs/realtime.md, "Specular antialiasing").
    #[arg(long)]
    pub no_specular_aa: bool,
    /// No reflection rays against the mesh itself in the specular occlusion of polished
    /// meshes (the SH occlusion and self radiance instead; docs/realtime.md, "Ray-traced
    /// self reflections").
    #[arg(long)]
    pub no_reflection_rays: bool,
    /// Meshes shaded once per MSAA sample, not once per pixel (4 shading samples per pixel
    /// at the default 4× MSAA, 4–7× the mesh pass on llvmpipe; docs/realtime.md,
    /// "Per-sample shading").
    #[arg(long)]
    pub sample_shading: bool,
    /// Frames rendered at K × the image size per axis and box-filtered down, before
    /// exposure and tone mapping (1..=4; K² times the frame's cost; docs/realtime.md,
    /// "Supersampling").
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub supersample: u32,
    /// Prefilter for both microfacet models whatever the materials use (the viewer, where
    /// the model can be switched at run time).
    #[arg(skip)]
    pub all_models: bool,
}

impl SceneArgs {
    /// The defaults of `glint render` for `scene`.
    pub fn new(scene: String) -> SceneArgs {
        SceneArgs {
            scene,
            cases: None,
            case: None,
            env: None,
            latlong_rows: "centre".into(),
            env_rotation: None,
            size: None,
            ground: None,
            sh_order: 2,
            cube_size: 256,
            samples: 256,
            no_prt: false,
            prt_file: None,
            prt_rays: 256,
            gpu_bake: false,
            lights: vec![],
            ambient: 0.0,
            msaa: 4,
            no_specular: false,
            specular: "split-sum".into(),
            fis_samples: 16,
            no_diffuse: false,
            no_skybox: false,
            extract_lights: "auto".into(),
            light_threshold: glint_core::lights::AUTO_THRESHOLD,
            no_shadows: false,
            no_specular_occlusion: false,
            no_specular_aa: false,
            no_reflection_rays: false,
            sample_shading: false,
            supersample: 1,
            all_models: false,
        }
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
    Ok(PointLight {
        position: glam::DVec3::new(v[0], v[1], v[2]),
        intensity: [v[3]; 3],
    })
}

impl SceneArgs {
    /// The scene request and the real-time settings these arguments describe.
    pub fn settings(&self) -> Result<(SceneRequest, RealtimeSettings)> {
        let source = SceneSource::from_args(
            Some(&self.scene),
            self.cases.as_deref(),
            self.case.as_deref(),
        )?;
        let rows = LatLongRows::parse(&self.latlong_rows)
            .ok_or_else(|| anyhow!("--latlong-rows must be centre or poles"))?;
        let request = SceneRequest {
            source,
            environment: self.env.clone(),
            rows,
            rotation_deg: self.env_rotation,
            size: self.size.as_deref().map(parse_size).transpose()?,
            ground: self.ground,
        };
        let prt = match (&self.prt_file, self.no_prt) {
            (Some(f), _) => PrtSource::File(f.clone()),
            (None, false) => PrtSource::Bake {
                rays: self.prt_rays,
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
            msaa: self.msaa,
            specular: !self.no_specular,
            specular_mode: glint::realtime::SpecularMode::parse(&self.specular, self.fis_samples)?,
            diffuse: !self.no_diffuse,
            skybox: !self.no_skybox,
            all_models: self.all_models,
            extract_lights: glint_core::lights::LightCount::parse_option(&self.extract_lights)?
                .map(|count| glint_core::lights::ExtractSettings {
                    count,
                    threshold: self.light_threshold,
                }),
            shadows: !self.no_shadows,
            specular_occlusion: !self.no_specular_occlusion,
            specular_aa: !self.no_specular_aa,
            reflection_rays: !self.no_reflection_rays,
            sample_shading: self.sample_shading,
            supersample: self.supersample,
        };
        Ok((request, settings))
    }
}

/// Arguments of `glint render`.
#[derive(Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Exposure in stops (scale 2^EV).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// Tone mapper of PNG output: aces, neutral (Khronos PBR Neutral) or none.
    #[arg(long, default_value = "aces")]
    pub tonemap: String,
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
    let tonemap = Tonemap::parse(&a.tonemap).ok_or_else(|| {
        anyhow!(
            "--tonemap must be aces, neutral or none, not '{}'",
            a.tonemap
        )
    })?;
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
    let mut p = prepare(&request, &settings, Some(&gpu))?;
    crate::cli::print_warnings(&p.scene.warnings);
    p.view.exposure_ev = a.exposure;
    p.view.tonemap = tonemap;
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
        let scale = 2f32.powf(a.exposure);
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

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Wrap {
        #[command(flatten)]
        a: SceneArgs,
    }

    #[test]
    fn scene_args_new_matches_the_command_line_defaults() {
        let w = Wrap::try_parse_from(["glint"]).unwrap();
        assert_eq!(
            format!("{:?}", w.a),
            format!("{:?}", SceneArgs::new("paper".into()))
        );
    }
}
