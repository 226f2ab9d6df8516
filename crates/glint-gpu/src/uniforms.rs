//! The uniform blocks of shaders/render/ (std140-compatible, every member 16 bytes)
//! and how a scene, an environment and the view settings fill them. The CPU port
//! ([`crate::shade`]) reads the same structs, so both see identical inputs.

use crate::environment::{model_index, BakedEnvironment};
use crate::frame::{Frame, Specular, MAX_SPECULAR_SAMPLES};
use bytemuck::{Pod, Zeroable};
use glint_core::brdf::{gltf, Distribution, Material, Scattering};
use glint_core::lights::DistantLight;
use glint_core::sh::rotate::{rotate, rotation_y};
use glint_core::sh::{basis, cosine_lobe, ShCoeffs};
use glint_scene::camera::{Camera, Projection};
use glint_scene::scene::{Object, Shape};

/// Largest radiance written to the HDR target (the f16 maximum is 65504); generated into
/// the WGSL prelude.
pub const HDR_MAX: f32 = 65000.0;

/// Highest SH order the shader's arrays hold.
pub const MAX_SH_ORDER: usize = 8;
/// Point lights the shader takes.
pub const MAX_LIGHTS: usize = 4;
/// Distant (extracted) disc lights the shader takes: glint-core's extraction limit.
pub const MAX_DISTANT_LIGHTS: usize = glint_core::lights::MAX_LIGHTS;
/// Distant lights with a shadow map (the strongest; the others are unshadowed).
pub const MAX_SHADOWED_LIGHTS: usize = 4;
/// Edge of each shadow map, texels.
pub const SHADOW_MAP_SIZE: u32 = 2048;
/// Edge of each face of a point or spot light's cube of shadow maps, texels (90° across:
/// a texel is 2·d/size wide at distance d along the face's axis).
pub const PUNCTUAL_SHADOW_SIZE: u32 = 512;
/// The faces of a point or spot light's cube of shadow maps: (forward, up), world frame;
/// each face's right is forward × up, as a camera's (`Camera::look_at`), so the shadow
/// passes keep the triangles' winding. Face k looks along ±X, ±Y, ±Z (k = 0 … 5).
pub const CUBE_SHADOW_FACES: [([f32; 3], [f32; 3]); 6] = [
    ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
    ([0.0, 1.0, 0.0], [0.0, 0.0, -1.0]),
    ([0.0, -1.0, 0.0], [0.0, 0.0, 1.0]),
    ([0.0, 0.0, 1.0], [0.0, 1.0, 0.0]),
    ([0.0, 0.0, -1.0], [0.0, 1.0, 0.0]),
];

/// Face `face` of [`CUBE_SHADOW_FACES`] as its camera's (forward, right, up).
pub fn cube_face_frame(face: usize) -> [glam::Vec3; 3] {
    let (forward, up) = CUBE_SHADOW_FACES[face];
    let (f, u) = (glam::Vec3::from(forward), glam::Vec3::from(up));
    [f, f.cross(u), u]
}

/// The radius the shadow maps cover about the scene's bounding sphere `bounds`: its own,
/// at least 1e-3, with 2% to spare, world units.
fn shadow_radius(bounds: [f32; 4]) -> f64 {
    (bounds[3] as f64).max(1e-3) * 1.02
}
const NC: usize = (MAX_SH_ORDER + 1) * (MAX_SH_ORDER + 1);

/// `Camera` of the shader.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct CameraU {
    /// Camera position (xyz), world units.
    pub origin: [f32; 4],
    /// Frame direction (xyz, unit).
    pub forward: [f32; 4],
    /// Right vector (xyz, unit).
    pub right: [f32; 4],
    /// Up vector (xyz, unit).
    pub up: [f32; 4],
    /// x: 0 orthographic / 1 perspective, y: half width or tan(fov/2), z: width, w: height (px).
    pub params: [f32; 4],
    /// x: near, y: far clipping distance.
    pub clip: [f32; 4],
}

/// `Light` of the shader.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct LightU {
    /// Position (xyz), world units.
    pub position: [f32; 4],
    /// Radiant intensity (rgb), W/sr.
    pub intensity: [f32; 4],
    /// The spot's unit direction (xyz) and the range (w; 0: unbounded).
    pub spot: [f32; 4],
    /// The cone falloff's scale and offset (PointLight::cone_scale_offset; 0, 1 for a
    /// point light), z: the first layer of its cube of shadow maps (six layers of the
    /// punctual shadow maps; −1: unshadowed), w: their depth range (world units: the
    /// farthest the scene's bounds reach from the light).
    pub cone: [f32; 4],
}

/// `DistantLight` of the shader: a disc light at infinity (glint-core's
/// [`DistantLight`], world frame) and its shadow map's
/// orthographic frame.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct DistantU {
    /// xyz: unit direction towards the light, world frame; w: cos σ (σ the angular radius).
    pub direction: [f32; 4],
    /// rgb: mean radiance over the disc; w: sin²σ.
    pub radiance: [f32; 4],
    /// Shadow map: xyz its frame's origin (on the light's side of the scene), w its half
    /// width, world units.
    pub shadow_origin: [f32; 4],
    /// xyz: the frame's right vector; w: its depth range, world units.
    pub shadow_right: [f32; 4],
    /// xyz: the frame's up vector; w: the shadow map's array layer, −1 without one.
    pub shadow_up: [f32; 4],
    /// x: tan σ; y: a shadow texel's size, world units; z: the map's edge, texels; w: 1
    /// where the light's specular stays in the prefiltered map
    /// (`DistantLight::specular_in_map`: the disc adds only its diffuse light), else 0.
    pub shadow_params: [f32; 4],
}

/// `Globals` of the shader (field for field; the WGSL struct has the same names).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct Globals {
    /// The camera.
    pub cam: CameraU,
    /// Rows of M = R⁻¹, the world → map rotation (xyz used).
    pub env_rot: [[f32; 4]; 3],
    /// Ambient radiance I_a of the paper's ambient term (rgb).
    pub ambient: [f32; 4],
    /// rgb: `Frame::sphere_ground`, the ground's radiance minus the map's below the
    /// horizon, added over the lower hemisphere of analytic spheres' irradiance.
    pub sphere_ground: [f32; 4],
    /// SH order of `sh_irr`.
    pub sh_order: u32,
    /// Mip levels of the prefiltered specular cube.
    pub specular_levels: u32,
    /// Edge of the prefiltered cube's level 0, texels.
    pub cube_size: u32,
    /// Point lights in `lights`.
    pub light_count: u32,
    /// Edge of the DFG tables, texels.
    pub dfg_size: u32,
    /// Lat-long sky width, texels.
    pub latlong_width: u32,
    /// Lat-long sky height, texels.
    pub latlong_height: u32,
    /// Lat-long row placement: 0 centre, 1 poles (docs/conventions.md).
    pub latlong_rows: u32,
    /// `FLAG_*` bits.
    pub flags: u32,
    /// MSAA samples of the HDR pass (1 or 4).
    pub msaa_samples: u32,
    /// Internal bounces followed in glass spheres.
    pub glass_bounces: u32,
    /// SH order of `sh_rad` and of the bound PRT transfers.
    pub prt_order: u32,
    /// Exposure scale 2^EV.
    pub exposure: f32,
    /// Tone mapper code ([`crate::Tonemap`]: 0 none, 1 ACES, 2 Khronos PBR Neutral).
    pub tonemap: f32,
    /// Specular mode: 0 the split sum, K > 0 filtered importance sampling of the BRDF
    /// with K samples over the prefiltered chain ([`crate::frame::Specular::Fis`]).
    pub specular_samples: u32,
    /// Distant lights in `distant`.
    pub distant_count: u32,
    /// Array layer of the prefiltered cube where `BakedEnvironment::specular_without_lights`
    /// starts (0: none).
    pub without_lights_layer: u32,
    /// Objects in the scene's ray structure (render/scene_rays.wgsl; 0 when none is
    /// bound).
    pub scene_objects: u32,
    /// Meshes among them.
    pub scene_meshes: u32,
    /// Objects among them that are not glass.
    pub scene_opaque: u32,
    /// Point lights (the first `light_count` are used).
    pub lights: [LightU; MAX_LIGHTS],
    /// Distant disc lights (the first `distant_count` are used).
    pub distant: [DistantU; MAX_DISTANT_LIGHTS],
    /// K_lm · A_l/π · L_lm: Σ sh_irr · P̄_lm(n) = E(n)/π.
    pub sh_irr: [[f32; 4]; NC],
    /// L_lm in the world frame (PRT: Σ T_i L_i with T baked in the same basis).
    pub sh_rad: [[f32; 4]; NC],
    /// The whole lighting's L_lm in the world frame: `sh_rad` plus the extracted distant
    /// lights' discs ([`glint_core::lights::DistantLight::sh`]), which the coloured bounce
    /// transfer (glint_scene::prt::Bounce) multiplies: the light the scene sends on comes
    /// from the map and its lights alike.
    pub sh_bounce: [[f32; 4]; NC],
    /// Row of each prefiltered level's origin in the cube atlas ([`cube_atlas_rows`];
    /// level k at [k / 4][k % 4]).
    pub spec_level_y: [[u32; 4]; 4],
}

/// Most prefiltered levels the cube atlas holds (a 16384² level 0 has 15).
pub const MAX_SPECULAR_LEVELS: usize = 16;

/// The prefiltered cube's atlas (one texture level per face, what the renderer binds):
/// level 0 of edge n at (0, 0), each level k ≥ 1 of edge max(1, n >> k) at column n and
/// row Σ_{1 ≤ j < k} max(1, n >> j), so the atlas is (n + max(1, n >> 1)) × n texels.
/// One level, not a mip chain, because wgpu's OpenGL backend on llvmpipe reads a
/// `textureLoad` whose mip level differs between neighbouring pixels as zero for some of
/// them (glint-gpu `renderer::uploads` tests), which FIS and specular antialiasing do.
/// Returns each level's row.
pub fn cube_atlas_rows(n: usize, levels: usize) -> Vec<u32> {
    let mut rows = vec![0u32; levels];
    let mut y = 0u32;
    for (k, row) in rows.iter_mut().enumerate().skip(1) {
        *row = y;
        y += (n >> k).max(1) as u32;
    }
    rows
}

/// Width of the cube atlas of level-0 edge `n` ([`cube_atlas_rows`]).
pub fn cube_atlas_width(n: usize) -> usize {
    n + (n >> 1).max(1)
}

/// `Object` of the shader, padded to the 256-byte dynamic-offset alignment.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
pub struct ObjectU {
    /// A [`material_kind`] code.
    pub material: u32,
    /// Microfacet model: index of [`model_index`] (0 Beckmann, 1 GGX).
    pub model: u32,
    /// [`SHAPE_MESH`] or [`SHAPE_SPHERE`].
    pub shape: u32,
    /// 1 when a PRT transfer is bound and PRT is on.
    pub has_prt: u32,
    /// Diffuse albedo (rgb).
    pub kd: [f32; 4],
    /// Fresnel reflectance at normal incidence (rgb).
    pub f0: [f32; 4],
    /// Specular weight k_s.
    pub ks: f32,
    /// Microfacet roughness m (Beckmann m or GGX α).
    pub m: f32,
    /// Index of refraction (dielectrics).
    pub ior: f32,
    /// First array layer of this model's prefiltered cube.
    pub layer_base: f32,
    /// Bounding sphere: centre xyz, radius w (the sphere itself for spheres).
    pub sphere: [f32; 4],
    /// Where the object's self radiance starts in its transfer buffer (floats), 0 when
    /// none is bound (glint_scene::prt::SelfRadiance; docs/realtime.md).
    pub self_offset: u32,
    /// The mesh's first triangle in the renderer's occlusion-culling numbering
    /// (renderer/culling.rs); 0 for spheres.
    pub triangle_base: u32,
    /// Where the mesh's packed BVH ([`crate::mesh_bvh`]) starts in its transfer buffer
    /// (floats), 0 when none is bound: the specular occlusion then traces reflection rays
    /// against the mesh (docs/realtime.md, "Ray-traced self reflections").
    pub rays_offset: u32,
    /// Where the mesh's coloured bounce transfer (glint_scene::prt::Bounce) starts in its
    /// transfer buffer (floats), 0 when none is bound.
    pub bounce_offset: u32,
    /// glTF materials (render/gltf.wgsl): `baseColorFactor`, linear RGBA.
    pub gltf_base: [f32; 4],
    /// glTF: metallic factor, roughness factor, normal scale, occlusion strength.
    pub gltf_factors: [f32; 4],
    /// glTF: emissive factor (rgb), alpha cutoff (MASK; else 0).
    pub gltf_emissive: [f32; 4],
    /// glTF: alpha mode (0 OPAQUE, 1 MASK, 2 BLEND), the slots reading TEXCOORD_1 (bit
    /// k for slot k: base colour, metallic-roughness, normal, occlusion, emissive) and
    /// those whose sampler magnifies nearest (bit 8 + k), whether a metallic-roughness
    /// texture is bound (bit [`GLTF_ROUGHNESS_TEXTURE_BIT`]),
    /// whether a normal map is bound, whether the mesh has tangents.
    pub gltf_mode: [u32; 4],
    /// The object's index in the scene's ray structure (its own rays skip it).
    pub scene_index: u32,
    /// Padding.
    pub pad_object: [u32; 3],
    /// Padding to 256 bytes.
    pub pad: [[f32; 4]; 5],
}

/// Material kind codes of [`ObjectU::material`] and of the shader's `SHADE_KIND`, defined
/// once: the WGSL constants `MATERIAL_*` are generated from them ([`wgsl_constants`]).
pub mod material_kind {
    /// Lambertian.
    pub const DIFFUSE: u32 = 0;
    /// Cook–Torrance metal.
    pub const COOK_TORRANCE: u32 = 1;
    /// The paper's ambient + Lambert + Cook–Torrance mix.
    pub const PAPER: u32 = 2;
    /// Smooth dielectric (glass).
    pub const DIELECTRIC: u32 = 3;
}

/// The [`material_kind`] code of a material.
pub fn material_kind_of(m: &Material) -> u32 {
    match m {
        Material::Diffuse { .. } => material_kind::DIFFUSE,
        Material::CookTorrance { .. } => material_kind::COOK_TORRANCE,
        Material::Paper { .. } => material_kind::PAPER,
        Material::Dielectric { .. } => material_kind::DIELECTRIC,
        // The paper's mix with the glTF terms (object_block).
        Material::Gltf { .. } => material_kind::PAPER,
    }
}

/// [`ObjectU::shape`] of a triangle mesh.
pub const SHAPE_MESH: u32 = 0;
/// [`ObjectU::shape`] of an analytic sphere.
pub const SHAPE_SPHERE: u32 = 1;

/// Flag bit of [`Globals::flags`]: the diffuse (SH or PRT) term.
pub const FLAG_DIFFUSE: u32 = 1;
/// Flag bit: the specular term.
pub const FLAG_SPECULAR: u32 = 2;
/// Flag bit: the environment as background.
pub const FLAG_SKYBOX: u32 = 4;
/// Flag bit: the multiple-scattering compensation.
pub const FLAG_MULTISCATTER: u32 = 8;
/// Flag bit: distant lights are shadowed by their shadow maps.
pub const FLAG_SHADOWS: u32 = 16;
/// Flag bit: specular occlusion of meshes from their PRT visibility (docs/realtime.md).
pub const FLAG_SPECULAR_OCCLUSION: u32 = 32;
/// Flag bit: specular antialiasing of meshes by their pixel footprint (docs/realtime.md).
pub const FLAG_SPECULAR_AA: u32 = 64;
/// Flag bit: the specular occlusion of polished meshes traces reflection rays against the
/// mesh (docs/realtime.md, "Ray-traced self reflections").
pub const FLAG_REFLECTION_RAYS: u32 = 128;
/// Flag bit: meshes are shaded once per MSAA sample, not per pixel (the renderer clears it
/// at 1× MSAA and where the adapter cannot shade per sample; docs/realtime.md,
/// "Per-sample shading").
pub const FLAG_SAMPLE_SHADING: u32 = 256;
/// Flag bit: glossy and mirror surfaces trace reflection rays against the other objects
/// (render/scene_rays.wgsl; docs/realtime.md, "Light between objects").
pub const FLAG_SCENE_RAYS: u32 = 512;

/// Bit of `ObjectU::gltf_mode[1]`: a glTF material's metallic-roughness texture is bound
/// (its roughness is known per texel only, so the block's `m` bounds nothing).
pub const GLTF_ROUGHNESS_TEXTURE_BIT: u32 = 16;

/// Rays between objects: the roughest lobe (m, with the footprint's widening) whose
/// specular traces a ray per footprint tap against the other objects; rougher lobes keep
/// the environment (their view of the other objects is a blur their diffuse-like bounce
/// carries, glint_scene::prt::Bounce).
pub const SCENE_RAY_MAX_M: f32 = 0.35;

/// Variance of a one-pixel box filter per unit of screen-space change: a pixel of a mesh
/// whose unit normal changes by ∂n/∂x, ∂n/∂y per pixel spreads its normals' slopes with
/// total variance (|∂n/∂x|² + |∂n/∂y|²)/12, which adds to the lobe's m² (the Beckmann
/// slope variance per axis is m²/2; docs/realtime.md, "Specular antialiasing").
pub const FOOTPRINT_VARIANCE: f32 = 1.0 / 12.0;
/// Largest m² the footprint adds (Kaplanyan et al. 2016's κ), so that creases and
/// silhouettes do not turn mirrors matte.
pub const FOOTPRINT_MAX: f32 = 0.18;
/// The sub-pixel offsets (pixels from the centre) at which each light's specular and the
/// reflection rays sample a mesh pixel's footprint of normals: the rotated 2×2 grid. Each
/// tap stands for a quarter of the pixel, whose spread (the footprint's m² / 4) widens its
/// lobe (docs/realtime.md, "Specular antialiasing").
pub const FOOTPRINT_TAPS: [[f32; 2]; 4] = [
    [-0.125, -0.375],
    [0.375, -0.125],
    [0.125, 0.375],
    [-0.375, 0.125],
];

/// Self radiance (docs/realtime.md): the smallest occluded share of the specular lobe whose
/// mean self radiance is read from the low-passed SH ratio; below it the vertex's mean
/// over all its occluded directions stands in.
pub const SELF_LOBE_MIN: f32 = 0.05;

/// Self radiance: the lobe's mean self radiance is at most this many times the vertex's
/// mean over all its occluded directions (an order-2 ratio over a small occluded part is
/// unreliable; measured on the polished teapots: 1 gives 22.3%, 2 20.4%, 4 21.7%, no bound
/// 22.8% block L1 under royal_esplanade, venice_sunset 3.39%, 2.82%, 2.82%, 2.82%).
pub const SELF_MEAN_BOUND: f32 = 2.0;

/// Ray-traced self reflections: the roughest lobe (m) whose occlusion is traced with a ray
/// per footprint tap; rougher lobes keep the SH occlusion and self radiance.
pub const SELF_RAY_MAX_M: f32 = 0.15;
/// Whether a frame traces reflection rays against the mesh of an object of roughness `m`
/// (render/self_rays.wgsl `self_rays_on`, less the object's bound BVH; it also needs the object's
/// PRT transfer on and specular occlusion): the view asks for them (`requested`,
/// [`FLAG_REFLECTION_RAYS`]), the specular term is FIS (`specular_samples` > 0) and
/// m ≤ [`SELF_RAY_MAX_M`].
pub fn reflection_rays_traced(requested: bool, specular_samples: u32, m: f32) -> bool {
    requested && specular_samples > 0 && m <= SELF_RAY_MAX_M
}

/// Ray-traced self reflections: rays are traced only where the SH visible share of the lobe
/// (the vertex's, interpolated) is below this; above it the lobe is taken as open
/// (measured on the polished and red teapots: 0.5, 0.8, 0.9, 0.95, 0.99 and no gate give
/// the same block L1 within 0.3 points, and no gate costs the most).
pub const SELF_RAY_GATE: f32 = 0.9;
/// Ray-traced self reflections: rays start this far (× the object's bounding radius) off
/// the triangle, along its geometric normal.
pub const SELF_RAY_OFFSET: f32 = 1e-4;

/// WGSL declarations of the constants above (and of the array bounds), prepended to
/// shaders/render/ so that Rust and WGSL share one definition.
pub fn wgsl_constants() -> String {
    let mut s = String::from("// Generated by glint_gpu::uniforms::wgsl_constants.\n");
    for (name, v) in [
        ("MATERIAL_DIFFUSE", material_kind::DIFFUSE),
        ("MATERIAL_COOK_TORRANCE", material_kind::COOK_TORRANCE),
        ("MATERIAL_PAPER", material_kind::PAPER),
        ("MATERIAL_DIELECTRIC", material_kind::DIELECTRIC),
        ("SHAPE_MESH", SHAPE_MESH),
        ("SHAPE_SPHERE", SHAPE_SPHERE),
        ("FLAG_DIFFUSE", FLAG_DIFFUSE),
        ("FLAG_SPECULAR", FLAG_SPECULAR),
        ("FLAG_SKYBOX", FLAG_SKYBOX),
        ("FLAG_MULTISCATTER", FLAG_MULTISCATTER),
        ("FLAG_SHADOWS", FLAG_SHADOWS),
        ("FLAG_SPECULAR_OCCLUSION", FLAG_SPECULAR_OCCLUSION),
        ("FLAG_SPECULAR_AA", FLAG_SPECULAR_AA),
        ("FLAG_REFLECTION_RAYS", FLAG_REFLECTION_RAYS),
        ("FLAG_SAMPLE_SHADING", FLAG_SAMPLE_SHADING),
        ("FLAG_SCENE_RAYS", FLAG_SCENE_RAYS),
    ] {
        s += &format!("const {name}: u32 = {v}u;\n");
    }
    s += &format!("const MAX_LIGHTS: u32 = {MAX_LIGHTS}u;\nconst MAX_SH_COEFFS: u32 = {NC}u;\n");
    s += &format!("const MAX_DISTANT_LIGHTS: u32 = {MAX_DISTANT_LIGHTS}u;\n");
    s += &format!("const HDR_MAX: f32 = {:?};\n", HDR_MAX);
    s += &format!("const FOOTPRINT_VARIANCE: f32 = {FOOTPRINT_VARIANCE:?};\n");
    s += &format!(
        "const DISC_SHARE_LOW: f32 = {DISC_SHARE_LOW:?};\nconst DISC_SHARE_HIGH: f32 = {DISC_SHARE_HIGH:?};\nconst DISC_SHARE_FIS_LOW: f32 = {DISC_SHARE_FIS_LOW:?};\nconst DISC_SHARE_FIS_HIGH: f32 = {DISC_SHARE_FIS_HIGH:?};\n"
    );
    s += &format!(
        "const LTC_SIZE: u32 = {}u;\nconst LTC_OCTAGON_SCALE: f32 = {:?};\nconst LTC_DISC_RULE_CENTRE: f32 = {:?};\n",
        glint_core::brdf::ltc::TABLE_SIZE,
        glint_core::brdf::ltc::OCTAGON_SCALE as f32,
        glint_core::brdf::ltc::DISC_RULE_CENTRE as f32
    );
    s += &format!("const FOOTPRINT_MAX: f32 = {FOOTPRINT_MAX:?};\n");
    let taps: Vec<String> = FOOTPRINT_TAPS
        .iter()
        .map(|[x, y]| format!("vec2f({x:?}, {y:?})"))
        .collect();
    s += &format!(
        "const FOOTPRINT_TAP_COUNT: u32 = {}u;\nconst FOOTPRINT_TAPS = array<vec2f, {}>({});\n",
        taps.len(),
        taps.len(),
        taps.join(", ")
    );
    let share: Vec<String> = gltf::diffuse_share_table()
        .iter()
        .map(|v| format!("{v:?}"))
        .collect();
    s += &format!(
        "const GLTF_DIFFUSE_SHARE = array<f32, {}>({});\n",
        share.len(),
        share.join(", ")
    );
    s += &format!("const SELF_LOBE_MIN: f32 = {SELF_LOBE_MIN:?};\n");
    s += &format!("const SELF_MEAN_BOUND: f32 = {SELF_MEAN_BOUND:?};\n");
    s += &format!("const SELF_RAY_MAX_M: f32 = {SELF_RAY_MAX_M:?};\n");
    s += &format!("const SELF_RAY_OFFSET: f32 = {SELF_RAY_OFFSET:?};\n");
    s += &format!("const SELF_RAY_GATE: f32 = {SELF_RAY_GATE:?};\n");
    s += &format!(
        "const SELF_RAY_STACK: u32 = {}u;\n",
        crate::mesh_bvh::STACK_SIZE
    );
    s += &format!("const SCENE_RAY_MAX_M: f32 = {SCENE_RAY_MAX_M:?};\n");
    s += &format!(
        "const PUNCTUAL_SHADOW_SIZE: f32 = {:?};\n",
        PUNCTUAL_SHADOW_SIZE as f32
    );
    for (name, axis) in [("CUBE_FORWARD", 0), ("CUBE_RIGHT", 1), ("CUBE_UP", 2)] {
        let faces: Vec<String> = (0..6)
            .map(|k| {
                let v = cube_face_frame(k)[axis];
                format!("vec3f({:?}, {:?}, {:?})", v.x, v.y, v.z)
            })
            .collect();
        s += &format!("const {name} = array<vec3f, 6>({});\n", faces.join(", "));
    }
    s += &format!(
        "const SPHERE_GRID_ROWS: u32 = {}u;\nconst SPHERE_GRID_COLUMNS: u32 = {}u;\n",
        glint_scene::prt::SPHERE_GRID_ROWS,
        glint_scene::prt::SPHERE_GRID_COLUMNS
    );
    s += &format!(
        "const SCENE_RAY_STACK: u32 = {}u;\n",
        crate::scene_bvh::TOP_STACK_SIZE
    );
    s += &format!(
        "const SCENE_RECORD_WORDS: u32 = {}u;\n",
        crate::scene_bvh::RECORD_WORDS
    );
    // K_lm of the PRT orders (≤ 5): Y_i = K_i P̄_i (glint_core::sh::basis).
    let k = glint_core::sh::basis::normalisation(5);
    let list: Vec<String> = k.iter().map(|v| format!("{:?}", *v as f32)).collect();
    s += &format!(
        "const PRT_SH_K: array<f32, {}> = array<f32, {}>({});\n",
        k.len(),
        k.len(),
        list.join(", ")
    );
    // A_l of the clamped cosine for the PRT orders (glint_core::sh::irradiance).
    let a: Vec<String> = (0..=5)
        .map(|l| format!("{:?}", glint_core::sh::irradiance::cosine_lobe(l) as f32))
        .collect();
    s += &format!(
        "const PRT_COSINE_LOBE: array<f32, 6> = array<f32, 6>({});\n",
        a.join(", ")
    );
    s
}

fn v4(v: glam::DVec3, w: f32) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w]
}

/// The camera block; `far` bounds the scene's depth range.
pub fn camera_block(c: &Camera, far: f32) -> CameraU {
    let (kind, p) = match c.kind {
        Projection::Orthographic { half_width } => (0.0, half_width as f32),
        Projection::Perspective { fov_deg } => (1.0, (fov_deg.to_radians() * 0.5).tan() as f32),
    };
    CameraU {
        origin: v4(c.origin, 1.0),
        forward: v4(c.forward, 0.0),
        right: v4(c.right, 0.0),
        up: v4(c.up, 0.0),
        params: [kind, p, c.width as f32, c.height as f32],
        clip: [1e-3, far.max(1.0), 0.0, 0.0],
    }
}

/// SH radiance of the environment in the world frame for rotation `deg` about +Y.
pub fn world_sh(env: &BakedEnvironment, deg: f64) -> ShCoeffs {
    rotate(&env.sh, rotation_y(deg))
}

/// Fills the globals. `sh_world` is [`world_sh`] (rotated once per frame on the CPU, cost
/// independent of the map size); `prt_order` the order of the bound transfers; `bounds`
/// the scene's bounding sphere (centre, radius), which the shadow maps cover.
pub fn globals(
    view: &Frame,
    env: &BakedEnvironment,
    sh_world: &ShCoeffs,
    prt_order: usize,
    far: f32,
    bounds: [f32; 4],
) -> Globals {
    let mut g = Globals::zeroed();
    g.cam = camera_block(&view.rendered_camera(), far);
    let r = rotation_y(view.env_rotation_deg);
    // M = R⁻¹ = Rᵀ: row i of M is column i of R.
    for i in 0..3 {
        g.env_rot[i] = [r[0][i] as f32, r[1][i] as f32, r[2][i] as f32, 0.0];
    }
    g.ambient = [view.ambient[0], view.ambient[1], view.ambient[2], 0.0];
    g.sphere_ground = [
        view.sphere_ground[0],
        view.sphere_ground[1],
        view.sphere_ground[2],
        0.0,
    ];
    let order = sh_world.order.min(MAX_SH_ORDER);
    let nl = view.lights.len().min(MAX_LIGHTS);
    g.sh_order = order as u32;
    g.specular_levels = env.levels() as u32;
    g.cube_size = env.cube_size() as u32;
    for (k, y) in cube_atlas_rows(env.cube_size(), env.levels())
        .into_iter()
        .enumerate()
        .take(MAX_SPECULAR_LEVELS)
    {
        g.spec_level_y[k / 4][k % 4] = y;
    }
    g.light_count = nl as u32;
    g.dfg_size = env.dfg[0].size as u32;
    g.without_lights_layer = if env.specular_without_lights.is_some() {
        6 * env.specular.len() as u32
    } else {
        0
    };
    g.latlong_width = env.latlong.width as u32;
    g.latlong_height = env.latlong.height as u32;
    g.latlong_rows = match env.rows {
        glint_core::envmap::LatLongRows::Centre => 0,
        glint_core::envmap::LatLongRows::Poles => 1,
    };
    let mut flags = 0;
    let f = &view.settings;
    for (on, bit) in [
        (f.diffuse, FLAG_DIFFUSE),
        (f.specular != Specular::Off, FLAG_SPECULAR),
        (f.skybox, FLAG_SKYBOX),
        (f.scattering == Scattering::Multiple, FLAG_MULTISCATTER),
        (f.shadows, FLAG_SHADOWS),
        (f.specular_occlusion, FLAG_SPECULAR_OCCLUSION),
        (f.specular_aa, FLAG_SPECULAR_AA),
        (f.reflection_rays, FLAG_REFLECTION_RAYS),
        (f.scene_rays, FLAG_SCENE_RAYS),
        (f.sample_shading, FLAG_SAMPLE_SHADING),
    ] {
        if on {
            flags |= bit;
        }
    }
    g.flags = flags;
    g.msaa_samples = f.msaa;
    g.glass_bounces = f.glass_bounces;
    g.prt_order = prt_order as u32;
    g.specular_samples = f.specular.fis_samples().min(MAX_SPECULAR_SAMPLES);
    g.exposure = 2f32.powf(f.exposure_ev);
    g.tonemap = f.tonemap.code();
    for (i, l) in view.lights.iter().take(nl).enumerate() {
        let (scale, offset) = l.cone_scale_offset();
        let dir = l.spot.map_or(glam::DVec3::ZERO, |s| s.direction);
        g.lights[i] = LightU {
            position: v4(l.position, 1.0),
            intensity: [
                l.intensity[0] as f32,
                l.intensity[1] as f32,
                l.intensity[2] as f32,
                0.0,
            ],
            spot: v4(dir, l.range.unwrap_or(0.0) as f32),
            cone: [
                scale as f32,
                offset as f32,
                if f.shadows { (6 * i) as f32 } else { -1.0 },
                punctual_shadow_range(l.position, bounds),
            ],
        };
    }
    let nd = view.distant_lights.len().min(MAX_DISTANT_LIGHTS);
    g.distant_count = nd as u32;
    for (i, l) in view.distant_lights.iter().take(nd).enumerate() {
        g.distant[i] = distant_block(&l.rotated_y(view.env_rotation_deg), i, bounds);
    }
    let k = basis::normalisation(order);
    for l in 0..=order {
        let a = cosine_lobe(l) / std::f64::consts::PI;
        for i in l * l..(l + 1) * (l + 1) {
            let c = sh_world.coeffs[i];
            g.sh_irr[i] = [
                (k[i] * a * c[0]) as f32,
                (k[i] * a * c[1]) as f32,
                (k[i] * a * c[2]) as f32,
                0.0,
            ];
        }
    }
    let nc = basis::num_coeffs(prt_order.min(sh_world.order));
    let mut whole: Vec<[f64; 3]> = sh_world.coeffs[..nc].to_vec();
    for l in view.distant_lights.iter().take(nd) {
        let world = l.rotated_y(view.env_rotation_deg);
        for (w, c) in whole
            .iter_mut()
            .zip(world.sh(prt_order.min(sh_world.order)))
        {
            for k in 0..3 {
                w[k] += c[k];
            }
        }
    }
    for i in 0..nc {
        let c = sh_world.coeffs[i];
        g.sh_rad[i] = [c[0] as f32, c[1] as f32, c[2] as f32, 0.0];
        let b = whole[i];
        g.sh_bounce[i] = [b[0] as f32, b[1] as f32, b[2] as f32, 0.0];
    }
    g
}

/// The block of distant light `l` (world frame), the `index`-th: the strongest
/// [`MAX_SHADOWED_LIGHTS`] get a shadow map covering `bounds`.
pub fn distant_block(l: &DistantLight, index: usize, bounds: [f32; 4]) -> DistantU {
    let c = glam::DVec3::from(l.direction).normalize();
    let sigma = l
        .angular_radius
        .clamp(0.0, glint_core::lights::MAX_ANGULAR_RADIUS);
    let centre = glam::DVec3::new(bounds[0] as f64, bounds[1] as f64, bounds[2] as f64);
    let radius = shadow_radius(bounds);
    let forward = -c;
    let helper = if forward.y.abs() < 0.99 {
        glam::DVec3::Y
    } else {
        glam::DVec3::X
    };
    let right = forward.cross(helper).normalize();
    let up = right.cross(forward);
    let origin = centre + c * radius;
    let layer = if index < MAX_SHADOWED_LIGHTS {
        index as f32
    } else {
        -1.0
    };
    DistantU {
        direction: v4(c, sigma.cos() as f32),
        radiance: [
            l.radiance[0] as f32,
            l.radiance[1] as f32,
            l.radiance[2] as f32,
            sigma.sin().powi(2) as f32,
        ],
        shadow_origin: v4(origin, radius as f32),
        shadow_right: v4(right, (2.0 * radius) as f32),
        shadow_up: v4(up, layer),
        shadow_params: [
            sigma.tan() as f32,
            (2.0 * radius / SHADOW_MAP_SIZE as f64) as f32,
            SHADOW_MAP_SIZE as f32,
            if disc_shares_specular(l) {
                2.0
            } else if l.specular_in_map {
                1.0
            } else {
                0.0
            },
        ],
    }
}

/// `disc_share`: below this lobe roughness ÷ the disc's angular radius, a disc-like light's
/// reflections are the map's alone; measured on the studio's ring light (3.6°) and
/// umbrella (12.7°) with the split sum (tests/references/lights): at m 0.02 (0.09 × the
/// umbrella's radius) the map's image is better (8.8% against 16.4% block L1 as discs),
/// at m 0.12 (0.54 ×) and 0.3 (1.35 ×) the discs (10.2% and 5.8% against 22.8% and 29.3%).
pub const DISC_SHARE_LOW: f32 = 0.1;
/// `disc_share`: from this lobe roughness ÷ the disc's angular radius, a disc-like light's
/// reflections are its disc's ([`DISC_SHARE_LOW`]).
pub const DISC_SHARE_HIGH: f32 = 0.5;

/// [`DISC_SHARE_LOW`] with FIS, whose samples follow the map's image of a source more
/// closely than the split sum's one lookup: measured on the studio's umbrella, at m 0.12
/// (0.54 × its radius) the map is better (5.4% against 8.8% as discs), at m 0.3 (1.35 ×)
/// the discs (3.7% against 11.6%).
pub const DISC_SHARE_FIS_LOW: f32 = 0.6;
/// [`DISC_SHARE_HIGH`] with FIS ([`DISC_SHARE_FIS_LOW`]).
pub const DISC_SHARE_FIS_HIGH: f32 = 1.2;

/// A light whose specular is in the map but that a uniform disc stands for
/// (`shape_error` < 1: one disc, not a split region): the split sum hands its reflections
/// to the disc as the lobe widens (shadow_params.w = 2; render/surface.wgsl's `disc_share`).
pub fn disc_shares_specular(l: &DistantLight) -> bool {
    l.specular_in_map && l.shape_error < 1.0
}

/// The depth range of a point or spot light's shadow maps at `position`: the farthest
/// point of the scene's bounding sphere `bounds` from it, world units.
pub fn punctual_shadow_range(position: glam::DVec3, bounds: [f32; 4]) -> f32 {
    let c = glam::DVec3::new(bounds[0] as f64, bounds[1] as f64, bounds[2] as f64);
    ((position - c).length() + shadow_radius(bounds)) as f32
}

/// The globals of the shadow pass of face `face` (CUBE_SHADOW_FACES) of point light
/// `index`: `main` with its camera replaced by a 90° perspective frame at the light
/// (near plane at 1e-4 of the depth range), whose passes write the depth along the face's
/// axis ÷ the range (render/shadow.wgsl).
pub fn punctual_shadow_globals(main: &Globals, index: usize, face: usize) -> Globals {
    let l = &main.lights[index];
    let [f, right, u] = cube_face_frame(face);
    let range = l.cone[3];
    let size = PUNCTUAL_SHADOW_SIZE as f32;
    let mut g = *main;
    g.cam = CameraU {
        origin: [l.position[0], l.position[1], l.position[2], 1.0],
        forward: [f.x, f.y, f.z, 0.0],
        right: [right.x, right.y, right.z, 0.0],
        up: [u.x, u.y, u.z, 0.0],
        params: [1.0, 1.0, size, size],
        clip: [1e-4 * range, range, 0.0, 0.0],
    };
    g.msaa_samples = 1;
    g
}

/// The globals of the shadow pass of distant light `index`: `main` with its camera
/// replaced by the light's orthographic frame (vs_mesh and vs_sphere then project into
/// the shadow map).
pub fn shadow_globals(main: &Globals, index: usize) -> Globals {
    let d = &main.distant[index];
    let mut g = *main;
    g.cam = CameraU {
        origin: d.shadow_origin,
        forward: [-d.direction[0], -d.direction[1], -d.direction[2], 0.0],
        right: [d.shadow_right[0], d.shadow_right[1], d.shadow_right[2], 0.0],
        up: [d.shadow_up[0], d.shadow_up[1], d.shadow_up[2], 0.0],
        params: [
            0.0,
            d.shadow_origin[3],
            d.shadow_params[2],
            d.shadow_params[2],
        ],
        clip: [0.0, d.shadow_right[3], 0.0, 0.0],
    };
    g.cam.origin[3] = 1.0;
    g.msaa_samples = 1;
    g
}

/// Bounding sphere (centre, radius) of several objects (the union of theirs).
pub fn scene_bounds(objects: &[Object]) -> [f32; 4] {
    let spheres: Vec<[f32; 4]> = objects.iter().map(bounding_sphere).collect();
    if spheres.is_empty() {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for s in &spheres {
        for c in 0..3 {
            lo[c] = lo[c].min(s[c] - s[3]);
            hi[c] = hi[c].max(s[c] + s[3]);
        }
    }
    let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
    let r = spheres
        .iter()
        .map(|s| {
            ((s[0] - c[0]).powi(2) + (s[1] - c[1]).powi(2) + (s[2] - c[2]).powi(2)).sqrt() + s[3]
        })
        .fold(0.0f32, f32::max);
    [c[0], c[1], c[2], r]
}

/// Bounding sphere (centre, radius) of an object.
pub fn bounding_sphere(o: &Object) -> [f32; 4] {
    match &o.shape {
        Shape::Sphere(s) => [
            s.center[0] as f32,
            s.center[1] as f32,
            s.center[2] as f32,
            s.radius as f32,
        ],
        Shape::Mesh { mesh, .. } => {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for p in &mesh.positions {
                for c in 0..3 {
                    lo[c] = lo[c].min(p[c]);
                    hi[c] = hi[c].max(p[c]);
                }
            }
            let c = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
            let r = mesh
                .positions
                .iter()
                .map(|p| {
                    ((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt()
                })
                .fold(0.0f32, f32::max);
            [c[0], c[1], c[2], r]
        }
    }
}

fn rgb4(c: [f64; 3]) -> [f32; 4] {
    [c[0] as f32, c[1] as f32, c[2] as f32, 0.0]
}

/// The object block of `o`; `has_prt` when a transfer is bound for it.
pub fn object_block(o: &Object, env: &BakedEnvironment, has_prt: bool) -> ObjectU {
    let mut u = ObjectU::zeroed();
    let (model, kd, f0, ks, m, ior) = match o.material {
        Material::Diffuse { albedo } => (None, albedo, [0.0; 3], 0.0, 1.0, 1.5),
        Material::CookTorrance { m, f0, model } => (Some(model), [0.0; 3], f0, 1.0, m, 1.5),
        Material::Paper {
            kd,
            ks,
            m,
            f0,
            model,
        } => (Some(model), kd, f0, ks, m, 1.5),
        Material::Dielectric { ior } => (None, [0.0; 3], [0.0; 3], 0.0, 0.0, ior),
        // kd/π + F·D·V with the glTF diffuse colour, F0 and α (GGX). The diffuse's
        // (1 − F_dielectric) factor is the shader's (docs/realtime.md).
        Material::Gltf {
            base_color,
            metallic,
            roughness,
        } => (
            Some(Distribution::Ggx),
            gltf::diffuse_color(base_color, metallic),
            gltf::f0(base_color, metallic),
            1.0,
            gltf::alpha(roughness),
            1.5,
        ),
    };
    let model = model.unwrap_or_default();
    u.material = material_kind_of(&o.material);
    u.model = model_index(model) as u32;
    u.shape = match o.shape {
        Shape::Sphere(_) => SHAPE_SPHERE,
        Shape::Mesh { .. } => SHAPE_MESH,
    };
    u.has_prt = has_prt as u32;
    u.kd = rgb4(kd);
    u.f0 = rgb4(f0);
    u.ks = ks as f32;
    u.m = m as f32;
    u.ior = ior as f32;
    u.layer_base = env.layer_base(model) as f32;
    u.sphere = bounding_sphere(o);
    gltf_fields(&mut u, o);
    u
}

/// The glTF fields of `u` ([`ObjectU::gltf_base`] …): the object's glTF material, else
/// the factors of a `gltf` material, else the defaults.
fn gltf_fields(u: &mut ObjectU, o: &Object) {
    use glint_scene::material::AlphaMode;
    let m = match (&o.gltf, &o.material) {
        (Some(g), _) => (**g).clone(),
        (
            None,
            Material::Gltf {
                base_color,
                metallic,
                roughness,
            },
        ) => {
            let mut g = glint_scene::material::GltfMaterial::default_material();
            g.base_color_factor = [
                base_color[0] as f32,
                base_color[1] as f32,
                base_color[2] as f32,
                1.0,
            ];
            g.metallic_factor = *metallic as f32;
            g.roughness_factor = *roughness as f32;
            g
        }
        _ => glint_scene::material::GltfMaterial::default_material(),
    };
    u.gltf_base = m.base_color_factor;
    u.gltf_factors = [
        m.metallic_factor,
        m.roughness_factor,
        m.normal_scale,
        m.occlusion_strength,
    ];
    let (mode, cutoff) = match m.alpha_mode {
        AlphaMode::Opaque => (0, 0.0),
        AlphaMode::Mask { cutoff } => (1, cutoff),
        AlphaMode::Blend => (2, 0.0),
    };
    u.gltf_emissive = [
        m.emissive_factor[0],
        m.emissive_factor[1],
        m.emissive_factor[2],
        cutoff,
    ];
    let sets = [
        &m.base_color_texture,
        &m.metallic_roughness_texture,
        &m.normal_texture,
        &m.occlusion_texture,
        &m.emissive_texture,
    ]
    .iter()
    .enumerate()
    .fold(0u32, |bits, (k, s)| {
        let uv1 = s.as_ref().is_some_and(|s| s.tex_coord == 1) as u32;
        let nearest = s.as_ref().is_some_and(|s| s.texture.sampler.mag_nearest) as u32;
        bits | uv1 << k | nearest << (8 + k)
    }) | (m.metallic_roughness_texture.is_some() as u32) << GLTF_ROUGHNESS_TEXTURE_BIT;
    let has_tangents = match &o.shape {
        Shape::Mesh { mesh } => !mesh.tangents.is_empty(),
        Shape::Sphere(_) => false,
    };
    u.gltf_mode = [
        mode,
        sets,
        m.normal_texture.is_some() as u32,
        has_tangents as u32,
    ];
}

/// Depth range covering every object seen from `camera`.
pub fn far_plane(objects: &[Object], camera: &Camera) -> f32 {
    let o = camera.origin.as_vec3();
    objects
        .iter()
        .map(|ob| {
            let s = bounding_sphere(ob);
            (glam::Vec3::new(s[0], s[1], s[2]) - o).length() + 2.0 * s[3]
        })
        .fold(10.0f32, f32::max)
        * 1.5
}
