//! The real-time renderer's preparation: a scene and its environment become what
//! glint-gpu's `Renderer` draws — the baked environment (SH, prefiltered cubes per
//! microfacet model, DFG tables; on the CPU or as GPU compute passes), PRT transfer
//! vectors (baked with glint-trace's BVH or read from a .prt file), and the view settings.
//! Used by `glint render`, `glint view`, `glint bench frame` and `glint validate`.

use glint_core::brdf::microfacet::Distribution;
use glint_core::brdf::shading::PointLight;
use glint_core::brdf::Material;
use glint_core::envmap::EnvMap;
use glint_core::lights::{extract_lights, DistantLight, ExtractSettings, Extraction};
use glint_gpu::environment::{BakeSources, BakedEnvironment, EnvOptions};
use glint_gpu::frame::{Frame, FrameSettings, Specular};
use glint_gpu::renderer::Renderer;
use glint_gpu::uniforms::{MAX_LIGHTS, MAX_SH_ORDER};
use glint_gpu::Gpu;
use glint_scene::prt::{Mode, PrtParams, SelfRadiance, Transfer};
use glint_scene::{Scene, SceneRequest, Shape};
use std::path::PathBuf;
use web_time::Instant;

use crate::{Error, Result};

/// Where the diffuse transfer of meshes comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum PrtSource {
    /// None: SH irradiance (unshadowed).
    None,
    /// Shadowed transfer baked for every mesh with a diffuse part, `rays` per vertex, with
    /// every object of the scene as an occluder.
    Bake {
        /// Rays per vertex.
        rays: u32,
        /// Rays per vertex of the coloured bounce transfer (glint_scene::prt::Bounce: the
        /// light one bounce off the scene's surfaces brings each mesh with a diffuse part);
        /// 0: none.
        bounce_rays: u32,
        /// A folder caching the bakes (one .prt file per mesh, scene geometry and
        /// settings; [`prt_cache_dir`]); None bakes every time.
        cache: Option<PathBuf>,
    },
    /// A .prt file (from `glint prt`) for the first mesh.
    File(PathBuf),
}

/// Rays per vertex of the coloured bounce transfer by default (render, view, validate,
/// the web page): its noise on the red teapot's bounce is below 1% of the bounce.
pub const DEFAULT_BOUNCE_RAYS: u32 = 128;

/// How to prepare a scene for the real-time renderer: the bakes (environment, PRT), the
/// lights, and what its frames draw ([`FrameSettings`]).
#[derive(Clone, Debug)]
pub struct RealtimeSettings {
    /// SH order of the diffuse lighting, 0..=8.
    pub sh_order: usize,
    /// Face size of the prefiltered specular cube (a power of two, 4..=2048).
    pub cube_size: usize,
    /// Importance samples per prefiltered texel.
    pub samples: u32,
    /// Diffuse transfer of meshes.
    pub prt: PrtSource,
    /// Bake the environment on the GPU (needs a `Gpu`).
    pub gpu_bake: bool,
    /// The paper's point lights (at most [`MAX_LIGHTS`]).
    pub lights: Vec<PointLight>,
    /// Ambient radiance of the paper's ambient term.
    pub ambient: f32,
    /// Prefilter for both microfacet models whatever the materials use (the viewer, where
    /// the model can be switched at run time).
    pub all_models: bool,
    /// Extract the map's concentrated lights as analytic disc lights (the SH, PRT and
    /// specular prefilter then use the residual map; the sky and glass see the original).
    pub extract_lights: Option<ExtractSettings>,
    /// What the frames draw. With `specular_occlusion`, glossy meshes get a transfer too
    /// and the occluded share is lit by the mesh's own baked radiance where the transfer
    /// is baked (docs/realtime.md, "Specular occlusion").
    pub frame: FrameSettings,
}

impl RealtimeSettings {
    /// The bakes of `glint render` (SH order 2, 256² cube of 256 samples per texel), no
    /// PRT, no lights, no extraction, with `frame`.
    pub fn with_frame(frame: FrameSettings) -> RealtimeSettings {
        RealtimeSettings {
            sh_order: 2,
            cube_size: 256,
            samples: 256,
            prt: PrtSource::None,
            gpu_bake: false,
            lights: vec![],
            ambient: 0.0,
            all_models: false,
            extract_lights: None,
            frame,
        }
    }

    /// Checks the ranges (the frame's with [`FrameSettings::check`]); errors name the
    /// field.
    pub fn check(&self) -> Result<()> {
        let err = |field, message: String| Err(Error::setting(field, message));
        if self.sh_order > MAX_SH_ORDER {
            return err(
                "sh_order",
                format!("{} is not in 0..={MAX_SH_ORDER}", self.sh_order),
            );
        }
        if !self.cube_size.is_power_of_two() || !(4..=2048).contains(&self.cube_size) {
            return err(
                "cube_size",
                format!("{} is not a power of two in 4..=2048", self.cube_size),
            );
        }
        if self.samples == 0 {
            return err("samples", "must be at least 1".into());
        }
        if self.lights.len() > MAX_LIGHTS {
            return err(
                "lights",
                format!("{} point lights; at most {MAX_LIGHTS}", self.lights.len()),
            );
        }
        self.frame.check()
    }
}

impl Default for RealtimeSettings {
    /// [`RealtimeSettings::with_frame`] of [`FrameSettings::interactive`].
    fn default() -> Self {
        RealtimeSettings::with_frame(FrameSettings::interactive())
    }
}

/// Per-sample shading asked for at 4× MSAA where the adapter cannot do it: an error (at
/// 1× MSAA a pixel is its one sample, and the request changes nothing).
pub fn check_sample_shading(frame: &Frame, gpu: &Gpu) -> Result<()> {
    let f = &frame.settings;
    if f.sample_shading && f.msaa > 1 && !gpu.sample_shading_supported() {
        let (name, backend) = gpu.describe();
        return Err(Error::Invalid(format!(
            "sample shading: {name} ({backend}) cannot shade per sample (wgpu's MULTISAMPLED_SHADING)"
        )));
    }
    Ok(())
}

/// Everything needed to draw frames of a scene.
pub struct Prepared {
    /// The scene.
    pub scene: Scene,
    /// Run-time settings (camera, rotation, terms, lights).
    pub view: Frame,
    /// The baked environment.
    pub environment: BakedEnvironment,
    /// Per object: its PRT transfer, if any.
    pub transfers: Vec<Option<Transfer>>,
    /// Wall-clock milliseconds of the environment bake.
    pub bake_ms: f64,
    /// Wall-clock milliseconds of the PRT bake or read.
    pub prt_ms: f64,
    /// The lights extracted from the map (map frame; also in `view.distant_lights`) and
    /// the share of the map's power they carry.
    pub extraction: Option<(Vec<DistantLight>, f64)>,
    /// Rays per vertex of the meshes' self radiance, baked for the view when a renderer
    /// is made ([`self_radiances`]); None: not baked (the occluded share of the specular
    /// lobe then takes the one-bounce albedo fill, docs/realtime.md).
    pub self_radiance_rays: Option<u32>,
}

impl Prepared {
    /// A renderer for this scene (it owns a copy of the baked environment), with the
    /// meshes' self radiance baked for the current view where `self_radiance_rays` asks.
    pub fn renderer(&self, gpu: &Gpu) -> Result<Renderer> {
        check_sample_shading(&self.view, gpu)?;
        let mut r = Renderer::new(
            gpu,
            &self.scene.objects,
            &self.scene.camera,
            self.environment.clone(),
            &self.transfers,
            self.view.settings.msaa,
        )?;
        if let Some(s) = self.self_radiance()? {
            r.set_self_radiance(&s)?;
        }
        Ok(r)
    }

    /// The meshes' self radiance for the current view ([`self_radiances`]), where
    /// `self_radiance_rays` asks for it and the view has specular occlusion on.
    pub fn self_radiance(&self) -> Result<Option<Vec<Option<SelfRadiance>>>> {
        match self.self_radiance_rays {
            Some(rays) if self.view.settings.specular_occlusion => Ok(Some(self_radiances(
                &self.scene,
                &self.transfers,
                &self.environment,
                &self.view,
                rays,
            )?)),
            _ => Ok(None),
        }
    }

    /// Renders one frame and reads back its linear radiance (row-major, top row first);
    /// the baked environment moves into the renderer instead of being copied.
    pub fn render_linear(self, gpu: &Gpu) -> Result<Vec<[f32; 3]>> {
        check_sample_shading(&self.view, gpu)?;
        let self_radiance = self.self_radiance()?;
        let Prepared {
            scene,
            view,
            environment,
            transfers,
            ..
        } = self;
        let mut r = Renderer::new(
            gpu,
            &scene.objects,
            &scene.camera,
            environment,
            &transfers,
            view.settings.msaa,
        )?;
        if let Some(s) = self_radiance {
            r.set_self_radiance(&s)?;
        }
        r.render_linear(gpu, &view)
    }
}

/// Loads the scene a request names and prepares it.
pub fn prepare(
    request: &SceneRequest,
    settings: &RealtimeSettings,
    gpu: Option<&Gpu>,
) -> Result<Prepared> {
    settings.check()?;
    prepare_checked(glint_scene::load(request)?, settings, gpu)
}

/// The microfacet models the scene's materials use (both with `all_models`).
pub(crate) fn models(scene: &Scene, all_models: bool) -> Vec<Distribution> {
    let mut models: Vec<Distribution> = scene
        .objects
        .iter()
        .filter_map(|o| match o.material {
            Material::CookTorrance { model, .. } | Material::Paper { model, .. } => Some(model),
            Material::Gltf { .. } => Some(Distribution::Ggx),
            _ => None,
        })
        .collect();
    if all_models {
        models.extend([Distribution::Beckmann, Distribution::Ggx]);
    }
    models
}

/// True for materials with a Lambertian part.
fn has_diffuse(m: &Material) -> bool {
    match m {
        Material::Diffuse { .. } => true,
        Material::Paper { kd, .. } => kd.iter().any(|&k| k > 0.0),
        Material::Gltf {
            base_color,
            metallic,
            ..
        } => *metallic < 1.0 && base_color.iter().any(|&k| k > 0.0),
        _ => false,
    }
}

/// The folder PRT bakes are cached in: `$GLINT_CACHE_DIR/prt`, else
/// `$XDG_CACHE_HOME/glint/prt`, else `$HOME/.cache/glint/prt`; None without any of them.
pub fn prt_cache_dir() -> Option<PathBuf> {
    let base = std::env::var_os("GLINT_CACHE_DIR")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("XDG_CACHE_HOME").map(|d| PathBuf::from(d).join("glint")))
        .or_else(|| std::env::var_os("HOME").map(|d| PathBuf::from(d).join(".cache/glint")))?;
    Some(base.join("prt"))
}

/// FNV-1a (64 bit) of `bytes`, continuing from `seed`.
fn fnv1a(seed: u64, bytes: &[u8]) -> u64 {
    let mut h = seed;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// A hash of every object's geometry (what a shadowed transfer depends on besides its
/// settings): positions, normals and triangles of meshes, centres and radii of spheres.
fn geometry_key(scene: &Scene) -> u64 {
    let mut h = 0xcbf29ce484222325u64;
    for o in &scene.objects {
        match &o.shape {
            Shape::Sphere(s) => {
                for v in [s.center[0], s.center[1], s.center[2], s.radius] {
                    h = fnv1a(h, &v.to_le_bytes());
                }
            }
            Shape::Mesh { mesh } => {
                for p in mesh.positions.iter().chain(&mesh.normals) {
                    for c in p {
                        h = fnv1a(h, &c.to_le_bytes());
                    }
                }
                for t in &mesh.indices {
                    for c in t {
                        h = fnv1a(h, &c.to_le_bytes());
                    }
                }
            }
        }
        h = coverage_key(h, o);
    }
    h
}

/// `h` updated with what decides how much light object `o` passes, which the shadowed
/// transfers see through (glint_trace::prt::bake_through): a glTF material's sidedness,
/// its alpha mode, its alpha factor, the base colour texture's alpha texels and the
/// texture coordinates and vertex alphas they are read with; nothing for other objects.
fn coverage_key(mut h: u64, o: &glint_scene::object::Object) -> u64 {
    let (Some(g), Shape::Mesh { mesh }) = (&o.gltf, &o.shape) else {
        return h;
    };
    // Single-sided materials' back faces pass the transfer's rays too.
    h = fnv1a(
        h,
        if g.double_sided {
            b"two-sided"
        } else {
            b"one-sided"
        },
    );
    if g.alpha_mode == glint_scene::material::AlphaMode::Opaque {
        return h;
    }
    h = fnv1a(
        h,
        format!("{:?} {}", g.alpha_mode, g.base_color_factor[3]).as_bytes(),
    );
    if let Some(t) = &g.base_color_texture {
        let alpha: Vec<u8> = t.texture.rgba8.iter().skip(3).step_by(4).copied().collect();
        h = fnv1a(h, &alpha);
        h = fnv1a(
            h,
            format!("{} {:?}", t.tex_coord, t.texture.sampler).as_bytes(),
        );
        for uv in mesh.uv0.iter().chain(&mesh.uv1) {
            for c in uv {
                h = fnv1a(h, &c.to_le_bytes());
            }
        }
    }
    for c in &mesh.colors {
        h = fnv1a(h, &c[3].to_le_bytes());
    }
    h
}

/// Per object: its transfer from `source` (shadowed, order clamped to 1..=5 of the
/// lighting's).
fn transfers(
    scene: &Scene,
    source: &PrtSource,
    sh_order: usize,
    specular_occlusion: bool,
) -> Result<Vec<Option<Transfer>>> {
    let mut transfers: Vec<Option<Transfer>> = vec![None; scene.objects.len()];
    match source {
        PrtSource::None => {}
        PrtSource::File(f) => {
            let bytes = std::fs::read(f).map_err(|e| Error::io(f, e))?;
            let tr = glint_scene::prt::decode(f, &bytes)?;
            let i = scene.first_mesh().ok_or_else(|| {
                Error::Invalid(format!(
                    "{}: the scene has no mesh for the transfer",
                    f.display()
                ))
            })?;
            transfers[i] = Some(tr);
        }
        PrtSource::Bake {
            rays,
            bounce_rays,
            cache,
        } => {
            let params = PrtParams {
                order: sh_order.clamp(2, 5),
                rays: (*rays).max(1),
                bounces: 0,
                mode: Mode::Shadowed,
                albedo: 0.0,
            };
            let wanted: Vec<usize> = (0..scene.objects.len())
                .filter(|&i| {
                    let o = &scene.objects[i];
                    // Diffuse parts read the transfer; specular parts of meshes, with
                    // specular occlusion on, its visibility. Glass reads neither. Analytic
                    // spheres carry theirs on a grid of normals (sphere_grid_mesh).
                    match o.shape {
                        Shape::Mesh { .. } => {
                            has_diffuse(&o.material)
                                || (specular_occlusion && !o.material.is_delta())
                        }
                        Shape::Sphere(_) => has_diffuse(&o.material),
                    }
                })
                .collect();
            let geometry = geometry_key(scene);
            // The cache's file for object i: its shadowed transfer (`bounce` None), or
            // that with the bounce of these materials.
            let cached = |i: usize, bounce: Option<u64>| {
                let what = match bounce {
                    None => format!(
                        "{PRT_CACHE_RULES} {i} {} {} shadowed",
                        params.order, params.rays
                    ),
                    Some(m) => format!(
                        "{PRT_CACHE_RULES} {i} {} {} shadowed, bounce {bounce_rays}×{BOUNCES} {m:016x}",
                        params.order, params.rays
                    ),
                };
                cache
                    .as_ref()
                    .map(|d| d.join(format!("{:016x}.prt", fnv1a(geometry, what.as_bytes()))))
            };
            let read = |f: Option<PathBuf>| {
                f.and_then(|f| std::fs::read(&f).ok().map(|b| (f, b)))
                    .and_then(|(f, b)| glint_scene::prt::decode(&f, &b).ok())
                    .filter(|t| t.order == params.order)
            };
            let write = |f: Option<PathBuf>, t: &Transfer| {
                if let Some(f) = f {
                    // A cache that cannot be written is no error: the bake is in hand.
                    let _ = std::fs::create_dir_all(f.parent().unwrap_or(&f))
                        .map_err(|e| e.to_string())
                        .and_then(|_| {
                            glint_core::encode::write_atomic(
                                &f,
                                &glint_scene::prt::encode(t, &params),
                            )
                            .map_err(|e| e.to_string())
                        });
                }
            };
            // The bounce depends on the materials too: cached where they hash cheaply.
            let bounce_key = (*bounce_rays > 0).then(|| materials_key(scene)).flatten();
            if let Some(m) = bounce_key {
                let all: Vec<Option<Transfer>> =
                    wanted.iter().map(|&i| read(cached(i, Some(m)))).collect();
                if all
                    .iter()
                    .all(|t| t.as_ref().is_some_and(|t| t.bounce.is_some()))
                {
                    for (&i, t) in wanted.iter().zip(all) {
                        transfers[i] = t;
                    }
                    return Ok(transfers);
                }
            }
            let mut missing = vec![];
            for &i in &wanted {
                match read(cached(i, None)) {
                    Some(t) => transfers[i] = Some(t),
                    None => missing.push(i),
                }
            }
            // The scene's BVHs, made once for the transfers and the bounce.
            let mut trace: Option<glint_trace::scene::TraceScene> = None;
            if !missing.is_empty() {
                // Every object shadows every mesh (a ground under a teapot).
                let ts = trace.insert(glint_trace::scene::TraceScene::new(scene)?);
                let others = |o: glam::DVec3, d: glam::DVec3| ts.occluded(o, d);
                let through = |o: glam::DVec3, d: glam::DVec3| ts.transmittance(o, d);
                for i in missing {
                    let t = match &scene.objects[i].shape {
                        Shape::Mesh { mesh } => {
                            let bvh = ts.bvh(i).expect("meshes have a BVH");
                            if ts.has_partial_coverage() {
                                // MASK cut-outs and BLEND coverage pass their share of
                                // the light, as in the path tracer's shadow rays.
                                glint_trace::prt::bake_through(
                                    mesh,
                                    bvh,
                                    params,
                                    &through,
                                    &|_| {},
                                )?
                            } else {
                                glint_trace::prt::bake_in_scene(
                                    mesh,
                                    bvh,
                                    params,
                                    &others,
                                    &|_| {},
                                )?
                            }
                        }
                        Shape::Sphere(s) => {
                            let grid = glint_scene::prt::sphere_grid_mesh(s.center, s.radius);
                            let bvh = glint_trace::bvh::Bvh::build(&grid);
                            glint_trace::prt::bake_in_scene(&grid, &bvh, params, &others, &|_| {})?
                        }
                    };
                    write(cached(i, None), &t);
                    transfers[i] = Some(t);
                }
            }
            let targets = bounce_targets(scene, &transfers);
            if *bounce_rays > 0 && !targets.is_empty() {
                let ts = match trace {
                    Some(ref ts) => ts,
                    None => trace.insert(glint_trace::scene::TraceScene::new(scene)?),
                };
                add_bounces(ts, &targets, &mut transfers, params.order, *bounce_rays)?;
                if let Some(m) = bounce_key {
                    for &i in &wanted {
                        if let Some(t) = &transfers[i] {
                            write(cached(i, Some(m)), t);
                        }
                    }
                }
            }
        }
    }
    Ok(transfers)
}

/// The bakes' rules, part of every cached file's key: changed whenever a bake's answer
/// for the same scene changes (a cache written by another version of glint is then not
/// read). 2: rays pass MASK/BLEND coverage and single-sided glTF back faces.
const PRT_CACHE_RULES: &str = "rules 2";

/// A hash of every object's material (what tints the bounce), or None where a glTF
/// material has textures (their texels would have to be hashed; such scenes bake their
/// bounce every time).
fn materials_key(scene: &Scene) -> Option<u64> {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for o in &scene.objects {
        h = fnv1a(h, format!("{:?}", o.material).as_bytes());
        if let Some(g) = &o.gltf {
            if g.has_textures() {
                return None;
            }
            h = fnv1a(
                h,
                format!(
                    "{:?} {} {} {:?} {}",
                    g.base_color_factor,
                    g.metallic_factor,
                    g.roughness_factor,
                    g.alpha_mode,
                    g.double_sided
                )
                .as_bytes(),
            );
        }
    }
    Some(h)
}

/// Bounces of the coloured bounce transfer: the second brings the glossy red teapot's
/// bias from −0.51% to −0.35% (one bounce: −1.9% → −0.51%; docs/realtime.md).
const BOUNCES: usize = 2;

/// The objects whose transfer feeds a diffuse part: those the coloured bounce is baked for.
pub(crate) fn bounce_targets(scene: &Scene, transfers: &[Option<Transfer>]) -> Vec<usize> {
    (0..scene.objects.len())
        .filter(|&i| {
            let o = &scene.objects[i];
            // A glTF material's textures may give it a diffuse part its factors lack.
            transfers[i].is_some() && (has_diffuse(&o.material) || o.gltf.is_some())
        })
        .collect()
}

/// Bakes the coloured bounce transfer (glint_trace::prt::bake_bounce, `rays` per vertex,
/// [`BOUNCES`] bounces) of the objects `targets` of `ts`'s scene ([`bounce_targets`]),
/// from the scene's transfers.
pub(crate) fn add_bounces(
    ts: &glint_trace::scene::TraceScene<'_>,
    targets: &[usize],
    transfers: &mut [Option<Transfer>],
    order: usize,
    rays: u32,
) -> Result<()> {
    // Each pass bakes one bounce more from the previous pass's (bake_bounce).
    for _ in 0..BOUNCES {
        let mut bounces = vec![];
        for &i in targets {
            bounces.push(glint_trace::prt::bake_bounce(
                ts, transfers, i, order, rays,
            )?);
        }
        for (&i, b) in targets.iter().zip(bounces) {
            if let Some(t) = transfers[i].as_mut() {
                t.bounce = Some(b);
            }
        }
    }
    Ok(())
}

/// The environment half of a prepared scene: the lights extracted from the map (if
/// extraction is on) and the bake of what remains. It depends only on the map, the
/// microfacet models in use and the settings, so scenes sharing those share it
/// ([`EnvironmentCache`]).
#[derive(Clone)]
pub struct PreparedEnvironment {
    /// The baked environment (the residual's SH and cubes; the sky keeps the lights).
    pub environment: BakedEnvironment,
    /// The extraction (lights in the map frame and the residual map), if on.
    pub extraction: Option<Extraction>,
    /// Wall-clock milliseconds of the extraction and bake.
    pub bake_ms: f64,
}

/// Extracts the map's lights (if `settings` ask for it) and bakes the environment (CPU, or
/// GPU with `gpu_bake`) for `models`.
pub fn prepare_environment(
    map: &EnvMap,
    models: &[Distribution],
    settings: &RealtimeSettings,
    gpu: Option<&Gpu>,
) -> Result<PreparedEnvironment> {
    settings.check()?;
    bake_environment(map, models, settings, gpu)
}

/// [`prepare_environment`] with `settings` checked.
fn bake_environment(
    map: &EnvMap,
    models: &[Distribution],
    settings: &RealtimeSettings,
    gpu: Option<&Gpu>,
) -> Result<PreparedEnvironment> {
    let opts = env_options(settings);
    let t = Instant::now();
    let extraction = match &settings.extract_lights {
        Some(x) => Some(extract_lights(map, x)?),
        None => None,
    };
    // The specular prefilter reads the map with the broad sources left in
    // (DistantLight::specular_in_map), the SH the map without any light; where some of
    // them are disc-like, the map without any light is prefiltered too (the split sum
    // blends towards it and their discs as the lobe widens).
    let baked = match &extraction {
        None => BakeSources::from(map),
        Some(e) if e.lights.iter().any(|l| l.specular_in_map) => BakeSources {
            diffuse: &e.residual,
            specular: &e.specular_residual,
            specular_without_lights: e
                .lights
                .iter()
                .any(glint_gpu::uniforms::disc_shares_specular)
                .then_some(&e.residual),
        },
        Some(e) => BakeSources::from(&e.residual),
    };
    let mut environment = match (settings.gpu_bake, gpu) {
        (true, Some(g)) => glint_gpu::bake::bake_environment(g, baked, models, opts)?,
        (true, None) => return Err(Error::setting("gpu_bake", "needs a GPU")),
        _ => BakedEnvironment::bake(baked, models, opts)?,
    };
    if extraction.is_some() {
        // What is seen directly and through glass keeps the lights.
        let sky = glint_gpu::environment::lat_long(map, opts.max_sky_width)?;
        environment.latlong = sky.images()[0].clone();
        environment.rows = sky.rows();
    }
    Ok(PreparedEnvironment {
        environment,
        extraction,
        bake_ms: t.elapsed().as_secs_f64() * 1e3,
    })
}

fn env_options(settings: &RealtimeSettings) -> EnvOptions {
    EnvOptions {
        cube_size: settings.cube_size,
        samples: settings.samples,
        sh_order: settings.sh_order,
        ..EnvOptions::default()
    }
}

/// Prepared environments of recent maps, keyed by the map's contents, the models and the
/// settings that shape the bake; `glint validate` shares one across its cases, most of
/// which reuse a map. Holds at most [`EnvironmentCache::CAPACITY`] entries (the oldest
/// goes first).
#[derive(Default)]
pub struct EnvironmentCache {
    entries: Vec<(u64, PreparedEnvironment)>,
}

impl EnvironmentCache {
    /// Most entries kept (a 256² cube chain per model is about 8 MB).
    pub const CAPACITY: usize = 4;

    /// The prepared environment for `map`, `models` and `settings`: from the cache, or
    /// made by [`prepare_environment`] and remembered.
    pub fn get(
        &mut self,
        map: &EnvMap,
        models: &[Distribution],
        settings: &RealtimeSettings,
        gpu: Option<&Gpu>,
    ) -> Result<PreparedEnvironment> {
        let t = Instant::now();
        let key = environment_key(map, models, settings);
        if let Some((_, e)) = self.entries.iter().find(|(k, _)| *k == key) {
            return Ok(PreparedEnvironment {
                bake_ms: t.elapsed().as_secs_f64() * 1e3,
                ..e.clone()
            });
        }
        let e = prepare_environment(map, models, settings, gpu)?;
        if self.entries.len() == Self::CAPACITY {
            self.entries.remove(0);
        }
        self.entries.push((key, e.clone()));
        Ok(e)
    }
}

fn environment_key(map: &EnvMap, models: &[Distribution], s: &RealtimeSettings) -> u64 {
    let mut k = fnv1a(
        0xcbf2_9ce4_8422_2325,
        format!("{:?}{:?}", map.layout(), map.rows()).as_bytes(),
    );
    for image in map.images() {
        k = fnv1a(k, &(image.width as u64).to_le_bytes());
        k = fnv1a(k, &(image.height as u64).to_le_bytes());
        // Word-wise FNV-1a over the texels' bits (a byte-wise pass costs 4× as much).
        for &c in image.as_flat() {
            k = (k ^ c.to_bits() as u64).wrapping_mul(0x100000001b3);
        }
    }
    let settings = format!(
        "{models:?}|{}|{}|{}|{}|{:?}",
        s.cube_size, s.samples, s.sh_order, s.gpu_bake, s.extract_lights
    );
    fnv1a(k, settings.as_bytes())
}

/// Prepares a loaded scene: bakes the environment (CPU, or GPU with `gpu_bake`) and the
/// transfers, and fills the view from the settings.
pub fn prepare_scene(
    scene: Scene,
    settings: &RealtimeSettings,
    gpu: Option<&Gpu>,
) -> Result<Prepared> {
    settings.check()?;
    prepare_checked(scene, settings, gpu)
}

/// [`prepare_scene`] with `settings` checked (once, by the public entry point).
fn prepare_checked(
    scene: Scene,
    settings: &RealtimeSettings,
    gpu: Option<&Gpu>,
) -> Result<Prepared> {
    let models = models(&scene, settings.all_models);
    let env = bake_environment(&scene.environment.map, &models, settings, gpu)?;
    assemble(scene, settings, env)
}

/// [`prepare_scene`] with the environment already prepared (by [`prepare_environment`]
/// or from an [`EnvironmentCache`]) for this scene's map, models and `settings`.
pub fn prepare_scene_with(
    scene: Scene,
    settings: &RealtimeSettings,
    env: PreparedEnvironment,
) -> Result<Prepared> {
    settings.check()?;
    assemble(scene, settings, env)
}

/// [`prepare_scene_with`] with `settings` checked: the transfers baked or read and the
/// frame filled.
fn assemble(
    scene: Scene,
    settings: &RealtimeSettings,
    env: PreparedEnvironment,
) -> Result<Prepared> {
    let PreparedEnvironment {
        environment,
        extraction,
        bake_ms,
    } = env;
    let t = Instant::now();
    let transfers = transfers(
        &scene,
        &settings.prt,
        settings.sh_order,
        settings.frame.specular_occlusion,
    )?;
    let prt_ms = t.elapsed().as_secs_f64() * 1e3;
    let mut view = Frame::new(scene.camera, settings.frame.clone());
    // One material for every renderer: the scene's scattering (a case's, --scattering).
    view.settings.scattering = scene.scattering;
    view.env_rotation_deg = scene.environment.rotation_deg;
    view.ambient = [settings.ambient; 3];
    view.lights = settings.lights.clone();
    view.sphere_ground = sphere_ground(
        &scene,
        &environment.sh,
        extraction
            .as_ref()
            .map_or(&scene.environment.map, |e| &e.residual),
        extraction.as_ref().map_or(&[][..], |e| &e.lights[..]),
    );
    let extraction = extraction.map(|e| {
        let fraction = e.extracted_fraction();
        (e.lights, fraction)
    });
    if let Some((lights, _)) = &extraction {
        view.distant_lights = lights.clone();
    }
    add_scene_lights(&mut view, &scene);
    let self_radiance_rays = match &settings.prt {
        PrtSource::Bake { rays, .. } if settings.frame.specular_occlusion => Some((*rays).max(1)),
        _ => None,
    };
    Ok(Prepared {
        scene,
        view,
        environment,
        transfers,
        bake_ms,
        prt_ms,
        extraction,
        self_radiance_rays,
    })
}

/// `Frame::sphere_ground` for `scene`: where it has analytic spheres over a ground
/// (`Scene::ground_plane`), the ground's radiance minus the mean radiance of `residual`
/// (the map the SH hold) below the horizon. The ground's radiance is its albedo × E/π
/// with E its unshadowed irradiance at +Y from the SH `sh` and the extracted `lights`;
/// none where the scene's paths end after direct light (max_depth ≤ 2: the ground then
/// sends nothing). Map frame and world frame share +Y, so no rotation enters.
fn sphere_ground(
    scene: &Scene,
    sh: &glint_core::sh::ShCoeffs,
    residual: &EnvMap,
    lights: &[DistantLight],
) -> [f32; 3] {
    let has_spheres = scene
        .objects
        .iter()
        .any(|o| matches!(o.shape, Shape::Sphere(_)));
    let Some((_, albedo)) = scene.ground_plane().filter(|_| has_spheres) else {
        return [0.0; 3];
    };
    // The map's mean radiance over the lower hemisphere, by exact texel solid angles.
    use glint_core::envmap::latlong::row_band;
    use std::f64::consts::{FRAC_PI_2, PI};
    let img = &residual.images()[0];
    let (w, h) = (img.width, img.height);
    let (mut sum, mut omega) = ([0.0f64; 3], 0.0f64);
    for j in 0..h {
        let (t0, t1) = row_band(residual.rows(), h, j);
        if t1 <= FRAC_PI_2 {
            continue;
        }
        let o = 2.0 * PI / w as f64 * (t0.max(FRAC_PI_2).cos() - t1.cos());
        for t in img.row(j) {
            for c in 0..3 {
                sum[c] += t[c] as f64 * o;
            }
        }
        omega += o * w as f64;
    }
    let below = sum.map(|s| if omega > 0.0 { s / omega } else { 0.0 });
    let ground = if scene.max_depth > 2 {
        let mut e = sh.to_irradiance().eval([0.0, 1.0, 0.0]);
        for l in lights {
            let le = l.irradiance_at([0.0, 1.0, 0.0]);
            for c in 0..3 {
                e[c] += le[c];
            }
        }
        [0, 1, 2].map(|c| albedo[c] * e[c].max(0.0) / PI)
    } else {
        [0.0; 3]
    };
    [0, 1, 2].map(|c| (ground[c] - below[c]) as f32)
}

/// The scene's punctual lights (a glTF asset's) added to the frame: point and spot lights
/// to its point lights (after the settings' own, at most MAX_LIGHTS in all), directional
/// ones as distant disc lights of the sun's size (glint_scene::light), turned into the
/// map's frame as the frame's distant lights are.
fn add_scene_lights(view: &mut Frame, scene: &Scene) {
    for l in &scene.lights {
        if let Some(p) = l.point_light() {
            if view.lights.len() < glint_gpu::uniforms::MAX_LIGHTS {
                view.lights.push(p);
            }
        } else if let Some(d) = l.distant_light() {
            view.distant_lights
                .push(d.rotated_y(-scene.environment.rotation_deg));
        }
    }
}

/// Per object: the self radiance of each glossy mesh with a transfer (None for the rest,
/// and for the polished meshes whose occlusion traces reflection rays instead),
/// `rays` per vertex (glint_trace::prt::bake_self_radiance): the radiance each first hit
/// sends back is the real-time shading at that hit for `view` (glint_gpu::shade, the
/// port of the shader), with the split-sum lookup and without occlusion there (one
/// bounce), its diffuse part from the hit's interpolated PRT transfer.
pub fn self_radiances(
    scene: &Scene,
    transfers: &[Option<Transfer>],
    environment: &BakedEnvironment,
    view: &Frame,
    rays: u32,
) -> Result<Vec<Option<SelfRadiance>>> {
    use glam::Vec3;
    use glint_gpu::shade::{MeshVertex, Shader, Textures};
    use glint_gpu::uniforms::{globals, object_block, scene_bounds, world_sh};
    let mut out: Vec<Option<SelfRadiance>> = vec![None; scene.objects.len()];
    let mut second = view.clone();
    second.settings.specular = Specular::from_samples(0);
    second.settings.specular_occlusion = false;
    let mut textures = None;
    for (i, o) in scene.objects.iter().enumerate() {
        let (Shape::Mesh { mesh }, Some(Some(t))) = (&o.shape, transfers.get(i)) else {
            continue;
        };
        let mut obj = object_block(o, environment, true);
        // The hits' diffuse includes the bounce where the renderer binds one (any
        // non-zero offset: the port reads the slices given).
        obj.bounce_offset = t.bounce.is_some() as u32;
        let nc = (t.order + 1) * (t.order + 1);
        let bounce_of = |v: usize| {
            t.bounce
                .as_ref()
                .map(|b| &b.data[v * nc * 3..(v + 1) * nc * 3])
        };
        // Glass reads no transfer; a surface without a specular part no lobe; a polished
        // one whose occlusion traces reflection rays against its mesh no self radiance.
        if o.material.is_delta()
            || obj.ks <= 0.0
            || glint_gpu::uniforms::reflection_rays_traced(
                view.settings.reflection_rays,
                view.settings.specular.fis_samples(),
                obj.m,
            )
        {
            continue;
        }
        let tex = textures.get_or_insert_with(|| Textures::new(environment));
        let sh = world_sh(environment, second.env_rotation_deg);
        let g = globals(
            &second,
            environment,
            &sh,
            t.order,
            1.0,
            scene_bounds(&scene.objects),
        );
        let shader = Shader {
            g: &g,
            tex,
            scene: None,
        };
        let vertex: Vec<MeshVertex> = (0..mesh.positions.len())
            .map(|v| {
                shader.mesh_vertex(
                    &obj,
                    Vec3::from(mesh.positions[v]),
                    Vec3::from(mesh.normals[v]),
                    t.vertex(v),
                    bounce_of(v),
                    None,
                )
            })
            .collect();
        let outgoing = |tri: u32, b1: f32, b2: f32, dir: glam::Vec3A| {
            let corners = mesh.indices[tri as usize].map(|k| k as usize);
            let w = [1.0 - b1 - b2, b1, b2];
            let at = |f: &dyn Fn(usize) -> Vec3| {
                f(corners[0]) * w[0] + f(corners[1]) * w[1] + f(corners[2]) * w[2]
            };
            let p = at(&|k| Vec3::from(mesh.positions[k]));
            let mut n = at(&|k| Vec3::from(mesh.normals[k])).normalize_or_zero();
            if n == Vec3::ZERO {
                // Normals that cancel: no direction to shade with.
                return [0.0; 3];
            }
            let d = Vec3::from(dir);
            // Two-sided, as fs_mesh: the normal faces where the ray came from.
            if n.dot(d) > 0.0 {
                n = -n;
            }
            let v = MeshVertex::blend(corners.map(|k| vertex[k]), w);
            let c = shader
                .shade_surface(
                    &obj,
                    glint_gpu::shade::ViewHit { p, n, d },
                    v,
                    &glint_gpu::shade::Footprint::NONE,
                    None,
                )
                .min(Vec3::splat(glint_gpu::renderer::HDR_MAX));
            if c.is_finite() {
                c.to_array()
            } else {
                [0.0; 3]
            }
        };
        out[i] = Some(glint_trace::prt::bake_self_radiance(
            mesh,
            &glint_trace::bvh::Bvh::build(mesh),
            t.order,
            rays,
            &outgoing,
        )?);
    }
    Ok(out)
}
