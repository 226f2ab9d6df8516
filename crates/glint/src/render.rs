//! `glint render`: the real-time renderer, headless. A built-in scene (`paper`,
//! `paper-teapot`, `paper-glass`), a scene file or a cases.json case, under an environment
//! map (default: the bundled assets/venice_sunset_1k.hdr), to PNG (exposure, tone mapping,
//! sRGB) or EXR (linear radiance × 2^EV, no tone mapping).

use anyhow::{anyhow, bail, Context, Result};
use clap::Args;
use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::shading::PointLight;
use glint_core::brdf::Material;
use glint_core::envmap::{EnvMap, LatLongRows, LoadOptions};
use glint_gpu::environment::{EnvOptions, Environment};
use glint_gpu::renderer::Renderer;
use glint_gpu::uniforms::View;
use glint_gpu::{Gpu, Tonemap};
use glint_trace::builtin::{builtin_scene, is_builtin, is_mesh_file, mesh_scene};
use glint_trace::camera::Camera;
use glint_trace::prt::{bake, Mode, PrtParams, Transfer};
use glint_trace::scene::{load_case, load_scene_file, Scene, Shape};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The bundled map: ./assets/venice_sunset_1k.hdr, else the repository's copy.
pub fn default_env_path() -> PathBuf {
    let local = PathBuf::from("assets/venice_sunset_1k.hdr");
    if local.is_file() {
        return local;
    }
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/venice_sunset_1k.hdr"
    ))
}

/// True for a built-in scene name or a mesh file (the scenes built without a JSON).
pub fn is_named_scene(name: &str) -> bool {
    is_builtin(name) || is_mesh_file(Path::new(name))
}

/// A built-in scene or a mesh file under `env` (default: the bundled map) at `size`
/// (default 1280×720).
pub fn named_scene(
    name: &str,
    env: Option<&Path>,
    rows: LatLongRows,
    rotation_deg: f64,
    size: Option<(usize, usize)>,
) -> Result<Scene> {
    let path = env.map(Path::to_path_buf).unwrap_or_else(default_env_path);
    if !path.is_file() {
        bail!(
            "{}: environment map not found (give one with --env)",
            path.display()
        );
    }
    let map = EnvMap::load(&path, LoadOptions { layout: None, rows })?.env;
    let (w, h) = size.unwrap_or((1280, 720));
    Ok(if is_builtin(name) {
        builtin_scene(name, map, path, rotation_deg, w, h)?
    } else {
        mesh_scene(Path::new(name), map, path, rotation_deg, w, h)?
    })
}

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
    /// SH order of the diffuse lighting (0..=8).
    #[arg(long, default_value_t = 2)]
    pub sh_order: usize,
    /// Edge of the prefiltered specular cube.
    #[arg(long, default_value_t = 256)]
    pub cube_size: usize,
    /// Importance samples per prefiltered texel.
    #[arg(long, default_value_t = 256)]
    pub samples: u32,
    /// PRT: bake shadowed transfer for every mesh with a diffuse part (the paper's
    /// per-vertex dot product, shadows included).
    #[arg(long)]
    pub prt: bool,
    /// PRT transfer file (from `glint prt`) for the first mesh instead of baking.
    #[arg(long)]
    pub prt_file: Option<PathBuf>,
    /// Rays per vertex of the PRT bake.
    #[arg(long, default_value_t = 256)]
    pub prt_rays: u32,
    /// Teapot tessellation is fixed by the built-in scenes (the paper's preset).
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
    /// Leave out the diffuse (SH or PRT) term.
    #[arg(long)]
    pub no_diffuse: bool,
    /// Black background instead of the environment.
    #[arg(long)]
    pub no_skybox: bool,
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
            sh_order: 2,
            cube_size: 256,
            samples: 256,
            prt: false,
            prt_file: None,
            prt_rays: 256,
            gpu_bake: false,
            lights: vec![],
            ambient: 0.0,
            msaa: 4,
            no_specular: false,
            no_diffuse: false,
            no_skybox: false,
            all_models: false,
        }
    }
}

/// Parses "WxH".
pub fn parse_size(s: &str) -> Result<(usize, usize)> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| anyhow!("--size must be WxH, e.g. 1280x720, not '{s}'"))?;
    let (w, h): (usize, usize) = (
        w.trim()
            .parse()
            .map_err(|_| anyhow!("--size: bad width '{w}'"))?,
        h.trim()
            .parse()
            .map_err(|_| anyhow!("--size: bad height '{h}'"))?,
    );
    if w == 0 || h == 0 || w > 8192 || h > 8192 {
        bail!("--size {s}: width and height must be in 1..=8192");
    }
    Ok((w, h))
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

/// Everything needed to draw frames.
pub struct Prepared {
    pub scene: Scene,
    pub view: View,
    pub environment: Environment,
    pub transfers: Vec<Option<Transfer>>,
    pub bake_ms: f64,
    pub prt_ms: f64,
}

/// A copy of `camera` at another size.
pub fn resized(camera: &Camera, w: usize, h: usize) -> Camera {
    Camera {
        width: w,
        height: h,
        ..*camera
    }
}

/// Loads the scene, bakes the environment (CPU or `gpu`) and the PRT transfers.
pub fn prepare(a: &SceneArgs, gpu: Option<&Gpu>) -> Result<Prepared> {
    if a.sh_order > glint_gpu::uniforms::MAX_SH_ORDER {
        bail!("--sh-order {} is out of range 0..=8", a.sh_order);
    }
    if !a.cube_size.is_power_of_two() || !(4..=2048).contains(&a.cube_size) {
        bail!(
            "--cube-size {} must be a power of two in 4..=2048",
            a.cube_size
        );
    }
    if a.samples == 0 {
        bail!("--samples must be at least 1");
    }
    let size = a.size.as_deref().map(parse_size).transpose()?;
    let mut scene = match (&a.cases, &a.case) {
        (Some(c), Some(n)) => load_case(c, n)?,
        (Some(_), None) | (None, Some(_)) => bail!("--cases and --case go together"),
        (None, None) if is_named_scene(&a.scene) => {
            let rows = LatLongRows::parse(&a.latlong_rows)
                .ok_or_else(|| anyhow!("--latlong-rows must be centre or poles"))?;
            named_scene(
                &a.scene,
                a.env.as_deref(),
                rows,
                a.env_rotation.unwrap_or(0.0),
                size,
            )?
        }
        (None, None) => {
            let p = Path::new(&a.scene);
            if !p.is_file() {
                bail!(
                    "unknown scene '{}' (built-in scenes: paper, paper-teapot, paper-glass; or a mesh or scene JSON file)",
                    a.scene
                );
            }
            load_scene_file(p)?
        }
    };
    if let Some((w, h)) = size {
        scene.camera = resized(&scene.camera, w, h);
    }
    let rotation = a.env_rotation.unwrap_or(scene.env_rotation_deg);
    let mut models: Vec<Distribution> = scene
        .objects
        .iter()
        .filter_map(|o| match o.material {
            Material::CookTorrance { model, .. } | Material::Paper { model, .. } => Some(model),
            _ => None,
        })
        .collect();
    if a.all_models {
        models.extend([Distribution::Beckmann, Distribution::Ggx]);
    }
    let opts = EnvOptions {
        cube_size: a.cube_size,
        samples: a.samples,
        sh_order: a.sh_order,
        ..EnvOptions::default()
    };
    let t = Instant::now();
    let environment = match (a.gpu_bake, gpu) {
        (true, Some(g)) => glint_gpu::bake::bake_environment(g, scene.env.map(), &models, opts)?,
        (true, None) => bail!("--gpu-bake needs a GPU"),
        _ => Environment::bake(scene.env.map(), &models, opts)?,
    };
    let bake_ms = t.elapsed().as_secs_f64() * 1e3;
    let t = Instant::now();
    let mut transfers: Vec<Option<Transfer>> = vec![None; scene.objects.len()];
    if let Some(f) = &a.prt_file {
        let bytes = std::fs::read(f).with_context(|| format!("{}", f.display()))?;
        let tr = glint_trace::prt::decode(f, &bytes)?;
        let i = scene
            .objects
            .iter()
            .position(|o| matches!(o.shape, Shape::Mesh { .. }))
            .ok_or_else(|| anyhow!("{}: the scene has no mesh for the transfer", f.display()))?;
        transfers[i] = Some(tr);
    } else if a.prt {
        let order = a.sh_order.clamp(1, 5);
        for (i, o) in scene.objects.iter().enumerate() {
            let diffuse = match o.material {
                Material::Diffuse { .. } => true,
                Material::Paper { kd, .. } => kd.iter().any(|&k| k > 0.0),
                _ => false,
            };
            if let (Shape::Mesh { mesh, bvh }, true) = (&o.shape, diffuse) {
                let params = PrtParams {
                    order,
                    rays: a.prt_rays.max(1),
                    bounces: 0,
                    mode: Mode::Shadowed,
                    albedo: 0.0,
                };
                transfers[i] = Some(bake(mesh, bvh, params, &|_| {})?);
            }
        }
    }
    let prt_ms = t.elapsed().as_secs_f64() * 1e3;
    let mut view = View::new(scene.camera);
    view.env_rotation_deg = rotation;
    view.ambient = [a.ambient; 3];
    view.msaa = a.msaa;
    view.specular = !a.no_specular;
    view.diffuse = !a.no_diffuse;
    view.skybox = !a.no_skybox;
    view.lights = a
        .lights
        .iter()
        .map(|s| parse_light(s))
        .collect::<Result<_>>()?;
    if view.lights.len() > glint_gpu::uniforms::MAX_LIGHTS {
        bail!("at most {} point lights", glint_gpu::uniforms::MAX_LIGHTS);
    }
    Ok(Prepared {
        scene,
        view,
        environment,
        transfers,
        bake_ms,
        prt_ms,
    })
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

/// Renders the linear image of a prepared scene (for `validate --renderer realtime`).
pub fn render_linear(gpu: &Gpu, p: Prepared) -> Result<Vec<[f32; 3]>> {
    let mut r = Renderer::new(
        gpu,
        &p.scene.objects,
        &p.scene.camera,
        p.environment,
        &p.transfers,
        p.view.msaa,
    )?;
    Ok(r.render_linear(gpu, &p.view)?)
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
    let gpu = Gpu::new()?;
    let mut p = prepare(&a.scene, Some(&gpu))?;
    p.view.exposure_ev = a.exposure;
    p.view.tonemap = tonemap;
    let (w, h) = (p.scene.camera.width, p.scene.camera.height);
    let (bake_ms, prt_ms) = (p.bake_ms, p.prt_ms);
    let mut r = Renderer::new(
        &gpu,
        &p.scene.objects,
        &p.scene.camera,
        p.environment,
        &p.transfers,
        p.view.msaa,
    )?;
    // The first frame compiles the pipelines; time the second.
    r.render(&gpu, &p.view);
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
