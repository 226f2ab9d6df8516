//! What a frame draws: [`FrameSettings`] (the terms, their modes and samples, the lights'
//! shadows, the occlusion and reflection rays, sample shading, supersampling, MSAA,
//! exposure and tone mapping; plain data with named presets, checked by
//! [`FrameSettings::check`]) and [`Frame`] (those settings with the camera, the
//! environment's rotation and the lights). glint's real-time preparation, `glint validate`
//! and the viewer's panel all fill the one type; uniforms.rs turns a frame into the
//! shaders' uniform blocks.

use glint_core::brdf::shading::PointLight;
use glint_core::brdf::Scattering;
use glint_core::lights::DistantLight;
use glint_scene::camera::Camera;

/// Largest [`FrameSettings::supersample`].
pub const MAX_SUPERSAMPLE: u32 = 4;

/// Largest number of FIS samples ([`Specular::Fis`]).
pub const MAX_SPECULAR_SAMPLES: u32 = 256;

/// Tone mapper of the 8-bit output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Tonemap {
    /// Clamp only.
    None,
    /// ACES filmic (Narkowicz 2015 fit).
    #[default]
    Aces,
    /// Khronos PBR Neutral.
    Neutral,
}

impl Tonemap {
    /// Its name (the viewer's panel, JSON summaries).
    pub fn name(self) -> &'static str {
        match self {
            Tonemap::None => "none",
            Tonemap::Aces => "aces",
            Tonemap::Neutral => "neutral",
        }
    }

    pub(crate) fn code(self) -> f32 {
        match self {
            Tonemap::None => 0.0,
            Tonemap::Aces => 1.0,
            Tonemap::Neutral => 2.0,
        }
    }
}

/// The specular term (docs/realtime.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Specular {
    /// Left out.
    Off,
    /// The split sum: one prefiltered lookup in the lobe's dominant direction times the
    /// DFG term.
    SplitSum,
    /// Filtered importance sampling of the BRDF with this many samples (1..=
    /// [`MAX_SPECULAR_SAMPLES`]), each read from the prefiltered level matching its
    /// solid angle.
    Fis(u32),
}

impl Specular {
    /// The split sum for 0 samples, else FIS with `samples`.
    pub fn from_samples(samples: u32) -> Specular {
        match samples {
            0 => Specular::SplitSum,
            k => Specular::Fis(k),
        }
    }

    /// The FIS sample count; 0 for the split sum and for no specular term.
    pub fn fis_samples(self) -> u32 {
        match self {
            Specular::Fis(k) => k,
            Specular::Off | Specular::SplitSum => 0,
        }
    }
}

/// What a frame draws, apart from the camera and the lights (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSettings {
    /// The diffuse term.
    pub diffuse: bool,
    /// Objects with a bound PRT transfer use it: the paper's per-vertex dot product
    /// (shadows included) for their diffuse term and their visibility for the specular
    /// occlusion; off, every object takes SH irradiance and no occlusion.
    pub prt: bool,
    /// The specular term.
    pub specular: Specular,
    /// The microfacet materials' scattering: `Multiple` scales the specular terms by the
    /// energy compensation 1 + F0(1/E_ss − 1) (glint_core::brdf::scattering), `Single`
    /// leaves them as the model writes them. glint's entry points set it from the scene
    /// (`Scene::scattering`: a case's, `--scattering`), so the real-time renderer and the
    /// path tracer draw one material.
    pub scattering: Scattering,
    /// The environment as background.
    pub skybox: bool,
    /// Shadow maps for the distant (extracted) lights.
    pub shadows: bool,
    /// Specular occlusion of meshes that carry a PRT transfer: the environment's specular
    /// term times the visible share of the lobe, the occluded share lit by one more bounce
    /// off the object: its self radiance where one is bound
    /// ([`crate::renderer::Renderer::set_self_radiance`]), else its albedo times the
    /// environment (docs/realtime.md, "Specular occlusion").
    pub specular_occlusion: bool,
    /// Specular antialiasing of meshes: each pixel's lobe widened by the spread of the
    /// mesh's normals over the pixel ([`crate::uniforms::FOOTPRINT_VARIANCE`]), so that a
    /// curved mirror shows the pixel's average reflection rather than a point sample.
    pub specular_aa: bool,
    /// With specular occlusion and FIS, polished meshes (m ≤
    /// [`crate::uniforms::SELF_RAY_MAX_M`]) trace a reflection ray per footprint tap
    /// against their own mesh; the share that hits sees the mesh's radiance at the hit
    /// (docs/realtime.md, "Ray-traced self reflections"). Off, and with the split sum: the
    /// SH occlusion and self radiance for every lobe.
    pub reflection_rays: bool,
    /// Light between objects: glossy and mirror surfaces (lobes up to
    /// [`crate::uniforms::SCENE_RAY_MAX_M`]) trace a reflection ray per footprint tap
    /// against the other objects, and the share that hits sees the hit object's real-time
    /// shading (docs/realtime.md, "Light between objects"). Off: every object sees only
    /// the environment in its reflections.
    pub scene_rays: bool,
    /// Meshes shaded once per MSAA sample (at 4× MSAA, four shading samples per pixel,
    /// each with a quarter of the pixel's footprint) instead of once per pixel
    /// (docs/realtime.md, "Per-sample shading"). Needs the adapter's
    /// `MULTISAMPLED_SHADING` ([`crate::Gpu::sample_shading_supported`]); without it, or
    /// at 1× MSAA, meshes are shaded per pixel.
    pub sample_shading: bool,
    /// Supersampling: the frame is rendered at `supersample` × the camera's width and
    /// height (the field of view unchanged) and each output pixel is the mean of its
    /// `supersample`² rendered pixels' linear radiance, before exposure and tone mapping
    /// (docs/realtime.md, "Supersampling"). 1 to [`MAX_SUPERSAMPLE`].
    pub supersample: u32,
    /// MSAA samples: 1 or 4.
    pub msaa: u32,
    /// Exposure in stops (scale 2^EV) of both outputs.
    pub exposure_ev: f32,
    /// Tone mapper of the 8-bit output.
    pub tonemap: Tonemap,
    /// Internal bounces followed in glass spheres.
    pub glass_bounces: u32,
}

impl FrameSettings {
    /// `glint render`'s and the viewer's defaults: the diffuse term with PRT where bound, the split-sum specular
    /// with the multiple-scattering compensation, skybox, shadows, specular occlusion,
    /// specular antialiasing and reflection rays (used once FIS is on), 4× MSAA, one
    /// shading sample per pixel, ACES.
    pub fn interactive() -> FrameSettings {
        FrameSettings {
            diffuse: true,
            prt: true,
            specular: Specular::SplitSum,
            scattering: Scattering::Multiple,
            skybox: true,
            shadows: true,
            specular_occlusion: true,
            specular_aa: true,
            reflection_rays: true,
            scene_rays: true,
            sample_shading: false,
            supersample: 1,
            msaa: 4,
            exposure_ev: 0.0,
            tonemap: Tonemap::Aces,
            glass_bounces: 4,
        }
    }

    /// `glint validate`'s real-time renderer: [`FrameSettings::interactive`] with FIS of
    /// 64 samples (the scattering is the scene's, like every preset's).
    pub fn validate() -> FrameSettings {
        FrameSettings {
            specular: Specular::Fis(64),
            ..FrameSettings::interactive()
        }
    }

    /// The most accurate mode, for stills: [`FrameSettings::validate`] shaded per MSAA
    /// sample and supersampled 2× (16 shading samples per pixel at 4× MSAA).
    pub fn quality() -> FrameSettings {
        FrameSettings {
            sample_shading: true,
            supersample: 2,
            ..FrameSettings::validate()
        }
    }

    /// Checks the ranges: MSAA 1 or 4, supersampling 1..=[`MAX_SUPERSAMPLE`], FIS samples
    /// 1..=[`MAX_SPECULAR_SAMPLES`], a finite exposure, glass bounces ≤ 64.
    pub fn check(&self) -> glint_core::Result<()> {
        let err = |field, message: String| Err(glint_core::Error::setting(field, message));
        if !matches!(self.msaa, 1 | 4) {
            return err("msaa", format!("{} samples; 1 or 4", self.msaa));
        }
        if !(1..=MAX_SUPERSAMPLE).contains(&self.supersample) {
            return err(
                "supersample",
                format!("{} is not in 1..={MAX_SUPERSAMPLE}", self.supersample),
            );
        }
        if let Specular::Fis(k) = self.specular {
            if !(1..=MAX_SPECULAR_SAMPLES).contains(&k) {
                return err(
                    "specular",
                    format!("{k} FIS samples are not in 1..={MAX_SPECULAR_SAMPLES}"),
                );
            }
        }
        if !self.exposure_ev.is_finite() {
            return err("exposure_ev", format!("{} is not finite", self.exposure_ev));
        }
        if self.glass_bounces > 64 {
            return err(
                "glass_bounces",
                format!("{} is over 64", self.glass_bounces),
            );
        }
        Ok(())
    }

    /// [`FrameSettings::supersample`] clamped to 1..=[`MAX_SUPERSAMPLE`].
    pub fn supersample_factor(&self) -> u32 {
        self.supersample.clamp(1, MAX_SUPERSAMPLE)
    }
}

/// One frame's inputs: the camera, the environment's rotation, the lights and the
/// [`FrameSettings`] (what the viewer's panel changes).
#[derive(Clone, Debug)]
pub struct Frame {
    /// The camera.
    pub camera: Camera,
    /// Environment rotation about +Y (world = R_y · map), degrees.
    pub env_rotation_deg: f64,
    /// Ambient radiance I_a of the paper's ambient term.
    pub ambient: [f32; 3],
    /// The ground under analytic spheres: the radiance (RGB, the map's units) it sends
    /// minus the map's mean radiance below the horizon, which the spheres' SH irradiance
    /// holds instead. Every analytic sphere's irradiance gains this over the lower
    /// hemisphere, ∫_{ω_y<0} max(0, n·ω) dω = π(1 − n_y)/2 (a uniform ground filling the
    /// lower hemisphere: a plane under the sphere). Zero without a ground.
    pub sphere_ground: [f32; 3],
    /// Point lights (at most [`crate::uniforms::MAX_LIGHTS`] are used).
    pub lights: Vec<PointLight>,
    /// Distant disc lights extracted from the map, in the map's frame (rotated with the
    /// environment; at most [`crate::uniforms::MAX_DISTANT_LIGHTS`]).
    pub distant_lights: Vec<DistantLight>,
    /// What the frame draws.
    pub settings: FrameSettings,
}

impl Frame {
    /// A frame of `camera` with `settings`, no rotation, no ambient term, no lights.
    pub fn new(camera: Camera, settings: FrameSettings) -> Frame {
        Frame {
            camera,
            env_rotation_deg: 0.0,
            ambient: [0.0; 3],
            sphere_ground: [0.0; 3],
            lights: vec![],
            distant_lights: vec![],
            settings,
        }
    }

    /// The camera the frame is rendered with: the frame's, its width and height times
    /// [`FrameSettings::supersample_factor`].
    pub fn rendered_camera(&self) -> Camera {
        let k = self.settings.supersample_factor() as usize;
        let mut c = self.camera;
        c.width *= k;
        c.height *= k;
        c
    }
}
