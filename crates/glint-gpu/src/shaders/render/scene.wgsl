// render/scene.wgsl — the frame's uniform blocks and bindings, the pipeline-overridable
// constants, the object's material helpers, the camera. The real-time shading module is
// the files of render/ in the order of shaders.rs (RENDER_PARTS), after the generated
// constants and common.wgsl. It mirrors crates/glint-gpu/src/shade/ (same file names) line
// for line; the test `cpu_gpu_agreement` renders both and compares. Conventions
// (docs/conventions.md):
// world right-handed, +Y up; lat-long maps with d = (sin φ sin θ, cos θ, −cos φ sin θ);
// cube faces in the OpenGL/KTX orientation; SH real, orthonormal, no Condon–Shortley phase,
// index l² + l + m. Radiance is linear. The environment seen in world direction w is
// map(M w) with M = R⁻¹ (rows env_rot0..2).

struct Camera {
    origin: vec4f,
    forward: vec4f,
    right: vec4f,
    up: vec4f,
    // x: 0 orthographic / 1 perspective, y: half_width or tan(fov/2), z: width, w: height (px)
    params: vec4f,
    // x: near, y: far
    clip: vec4f,
}

struct Light {
    position: vec4f,
    intensity: vec4f,
    // spot direction (xyz), range (w; 0: unbounded)
    spot: vec4f,
    // cone falloff scale, offset (0, 1: no cone)
    cone: vec4f,
}

// A disc light at infinity and its shadow map's orthographic frame (glint_gpu::uniforms::DistantU).
struct DistantLight {
    // xyz: unit direction towards the light (world), w: cos σ
    direction: vec4f,
    // rgb: mean radiance over the disc, w: sin²σ
    radiance: vec4f,
    // xyz: shadow frame origin, w: half width (world units)
    shadow_origin: vec4f,
    // xyz: right, w: depth range
    shadow_right: vec4f,
    // xyz: up, w: shadow map layer (−1: none)
    shadow_up: vec4f,
    // x: tan σ, y: shadow texel size (world units), z: map edge (texels)
    shadow_params: vec4f,
}

struct Globals {
    cam: Camera,
    env_rot0: vec4f,
    env_rot1: vec4f,
    env_rot2: vec4f,
    ambient: vec4f,
    // the ground's radiance minus the map's below the horizon, for analytic spheres (rgb)
    sphere_ground: vec4f,
    // Field for field glint_gpu::uniforms::Globals (its doc comments give the units).
    sh_order: u32,
    specular_levels: u32,
    cube_size: u32,
    light_count: u32,
    dfg_size: u32,
    latlong_width: u32,
    latlong_height: u32,
    // 0 centre, 1 poles
    latlong_rows: u32,
    // FLAG_* bits
    flags: u32,
    msaa_samples: u32,
    glass_bounces: u32,
    // SH order of sh_rad and of the PRT transfers
    prt_order: u32,
    exposure: f32,
    // 0 none, 1 ACES, 2 Khronos PBR Neutral
    tonemap: f32,
    // 0: split sum; K > 0: filtered importance sampling with K samples
    specular_samples: u32,
    distant_count: u32,
    // first array layer of the cubes without the extracted lights (0: none)
    without_lights_layer: u32,
    // objects in the scene's ray structure (scene_words; 0: none bound)
    scene_objects: u32,
    // meshes among them
    scene_meshes: u32,
    // objects among them that are not glass
    scene_opaque: u32,
    lights: array<Light, MAX_LIGHTS>,
    distant: array<DistantLight, MAX_DISTANT_LIGHTS>,
    // K_lm · A_l/π · L_lm: Σ sh_irr · P̄_lm(n) = E(n)/π
    sh_irr: array<vec4f, MAX_SH_COEFFS>,
    // L_lm in the world frame (PRT: Σ T_i L_i with T baked in the same basis)
    sh_rad: array<vec4f, MAX_SH_COEFFS>,
    // sh_rad plus the extracted distant lights' discs: what the coloured bounce
    // transfer multiplies
    sh_bounce: array<vec4f, MAX_SH_COEFFS>,
    // row of each prefiltered level in the cube atlas (glint_gpu::uniforms::cube_atlas_rows)
    spec_level_y: array<vec4<u32>, 4>,
}

struct Object {
    // Field for field glint_gpu::uniforms::ObjectU.
    // MATERIAL_* code
    material: u32,
    // 0 Beckmann, 1 GGX
    model: u32,
    // SHAPE_MESH or SHAPE_SPHERE
    shape: u32,
    // 1 if a PRT transfer is bound and PRT is on
    has_prt: u32,
    kd: vec4f,
    f0: vec4f,
    ks: f32,
    m: f32,
    ior: f32,
    // first array layer of this model's prefiltered cube
    layer_base: f32,
    // centre, radius (the bounding sphere for meshes)
    sphere: vec4f,
    // where the self radiance starts in `transfer` (floats); 0: none bound
    self_offset: u32,
    // the mesh's first triangle in the occlusion-culling numbering (renderer/culling.rs)
    triangle_base: u32,
    // where the mesh's packed BVH starts in `transfer` (floats; mesh_bvh.rs); 0: none
    rays_offset: u32,
    // where the mesh's coloured bounce transfer starts in `transfer` (floats); 0: none
    bounce_offset: u32,
    // glTF materials (render/gltf.wgsl): baseColorFactor
    gltf_base: vec4f,
    // metallic, roughness, normal scale, occlusion strength
    gltf_factors: vec4f,
    // emissive rgb, alpha cutoff
    gltf_emissive: vec4f,
    // alpha mode, TEXCOORD_1 slot bits, normal map bound, mesh has tangents
    gltf_mode: vec4u,
    // the object's index in the scene's ray structure
    scene_index: u32,
}

@group(0) @binding(0) var<uniform> g: Globals;
@group(0) @binding(1) var spec_cube: texture_2d_array<f32>;
@group(0) @binding(2) var dfg_lut: texture_2d_array<f32>;
@group(0) @binding(3) var sky: texture_2d<f32>;
// The LTC tables (glint_core::brdf::ltc), one layer per model.
@group(0) @binding(4) var ltc_lut: texture_2d_array<f32>;
@group(1) @binding(0) var<uniform> obj: Object;
@group(1) @binding(1) var<storage, read> transfer: array<f32>;
// Shadow maps of the distant lights: depth in [0, 1] as hi (f16) + lo, one layer each.
@group(2) @binding(0) var shadow_maps: texture_2d_array<f32>;
// Shadow maps of the point and spot lights: six layers (CUBE_FORWARD's faces) per light,
// depth along the face's axis ÷ the light's range, as hi (f16) + lo.
@group(2) @binding(1) var punctual_shadow_maps: texture_2d_array<f32>;
// The scene's ray structure (scene_bvh.rs): objects, their BVHs and transfers.
@group(2) @binding(2) var<storage, read> scene_words: array<f32>;

// Material kind this pipeline is specialised for (a MATERIAL_* code), or 255: read it
// from the object block. The renderer creates one pipeline
// per kind in use, so each fragment shader holds only its material's code.
override SHADE_KIND: u32 = 255u;

// Frame features the mesh and sphere pipelines are specialised for
// (renderer/pipelines.rs, FrameFeatures): false where the frame has none of them, so their
// code is compiled out (llvmpipe runs both sides of a branch on a uniform and every loop
// body at least once). The defaults leave every decision to the uniforms.
// Specular by run-time importance sampling (g.specular_samples > 0).
override FIS_SPECULAR: bool = true;
// Extracted distant lights (g.distant_count > 0).
override DISTANT_LIGHTS: bool = true;
// Point lights (g.light_count > 0).
override POINT_LIGHTS: bool = true;
// Irradiance SH of order 2 (the unrolled sum only).
override IRRADIANCE_ORDER_2: bool = false;
// 0: the object has no PRT transfer on, 1: it has, 2: read obj.has_prt.
override PRT_STATE: u32 = 2u;
// The object's microfacet model (0 Beckmann, 1 GGX), or 255: read obj.model.
override MODEL: u32 = 255u;
// 0: the object traces no reflection rays against its mesh, 1: it does, 2: read its block.
override SELF_RAYS: u32 = 2u;
// The order of the bound PRT transfers, or 255: read g.prt_order. A constant order lets
// the compiler unroll the transfer loops and keep the SH basis of transfer_specular in
// registers (llvmpipe: a local array indexed at run time is memory, per lane).
override PRT_ORDER: u32 = 255u;
// 0: the object traces no rays against the other objects, 1: it does, 2: read the
// globals (render/scene_rays.wgsl).
override SCENE_RAYS: u32 = 2u;
// Whether the other objects of the scene's ray structure include a mesh: false compiles
// the mesh traversal out of this object's rays (llvmpipe runs every loop body at least
// once).
override SCENE_MESHES: bool = true;
// Whether the other objects include one that is not glass: false compiles the opaque
// shading of a hit out of this object's rays.
override SCENE_OPAQUE: bool = true;

fn prt_order() -> u32 {
    if PRT_ORDER == 255u {
        return g.prt_order;
    }
    return PRT_ORDER;
}

fn object_model() -> u32 {
    if MODEL == 255u {
        return obj.model;
    }
    return MODEL;
}

// The object's material kind (MATERIAL_*): the pipeline's SHADE_KIND, or its block's.
fn object_kind() -> u32 {
    if SHADE_KIND != 255u {
        return SHADE_KIND;
    }
    return obj.material;
}

// The diffuse albedo (xyz) and specular weight (w) of the object's material of `kind`
// (not glass).
fn material_weights(kind: u32) -> vec4f {
    return material_weights_of(kind, obj.kd.xyz, obj.ks);
}

// The diffuse albedo (xyz) and specular weight (w) of a material of `kind` (not glass)
// whose block holds kd and ks.
fn material_weights_of(kind: u32, kd: vec3f, ks: f32) -> vec4f {
    if kind == MATERIAL_DIFFUSE {
        return vec4f(kd, 0.0);
    }
    if kind == MATERIAL_COOK_TORRANCE {
        return vec4f(0.0, 0.0, 0.0, 1.0);
    }
    return vec4f(kd, ks);
}

// The multiple-scattering compensation factor of the specular terms for F0 = f0 and the
// DFG lookup ab (its z: the single-scattering energy E_ss).
fn multiscatter(f0: vec3f, ab: vec3f) -> vec3f {
    return vec3f(1.0) + f0 * (1.0 / max(ab.z, 1e-4) - 1.0);
}

fn object_has_prt() -> bool {
    if PRT_STATE == 2u {
        return obj.has_prt == 1u;
    }
    return PRT_STATE == 1u;
}

// reflect, refract and normalize written out, in the same operation order as shade.rs
// (the built-ins may be evaluated differently, and glass magnifies any difference).
fn reflect_f(i: vec3f, n: vec3f) -> vec3f {
    return i - (2.0 * dot(n, i)) * n;
}

fn refract_f(i: vec3f, n: vec3f, eta: f32) -> vec3f {
    let d = dot(n, i);
    let k = 1.0 - eta * eta * (1.0 - d * d);
    if k < 0.0 {
        return vec3f(0.0);
    }
    return eta * i - (eta * d + sqrt(k)) * n;
}

fn normalize_f(v: vec3f) -> vec3f {
    return v / sqrt(dot(v, v));
}

struct Ray {
    o: vec3f,
    d: vec3f,
}

// glint_scene::camera::Camera::ray
fn camera_ray(x: f32, y: f32) -> Ray {
    let c = g.cam;
    let sx = x / c.params.z * 2.0 - 1.0;
    let sy = 1.0 - y / c.params.w * 2.0;
    let aspect = c.params.w / c.params.z;
    if c.params.x < 0.5 {
        let o = c.origin.xyz + c.right.xyz * (sx * c.params.y) + c.up.xyz * (sy * c.params.y * aspect);
        return Ray(o, c.forward.xyz);
    }
    let t = c.params.y;
    let d = c.forward.xyz + c.right.xyz * (sx * t) + c.up.xyz * (sy * t * aspect);
    return Ray(c.origin.xyz, normalize_f(d));
}

// Clip coordinates of world point p for the camera above (depth in [0, 1]).
fn project(p: vec3f) -> vec4f {
    let c = g.cam;
    let rel = p - c.origin.xyz;
    let xc = dot(rel, c.right.xyz);
    let yc = dot(rel, c.up.xyz);
    let zc = dot(rel, c.forward.xyz);
    let aspect = c.params.w / c.params.z;
    let n = c.clip.x;
    let f = c.clip.y;
    if c.params.x < 0.5 {
        let hw = c.params.y;
        return vec4f(xc / hw, yc / (hw * aspect), (zc - n) / (f - n), 1.0);
    }
    let t = c.params.y;
    return vec4f(xc / t, yc / (t * aspect), (zc - n) * f / (f - n), zc);
}

fn to_map(w: vec3f) -> vec3f {
    return vec3f(dot(g.env_rot0.xyz, w), dot(g.env_rot1.xyz, w), dot(g.env_rot2.xyz, w));
}
