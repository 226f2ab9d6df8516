// glint real-time shading (WGSL). Mirrors crates/glint-gpu/src/shade.rs line for line; the
// test `cpu_gpu_agreement` renders both and compares. Conventions (docs/conventions.md):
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
    lights: array<Light, MAX_LIGHTS>,
    distant: array<DistantLight, MAX_DISTANT_LIGHTS>,
    // K_lm · A_l/π · L_lm: Σ sh_irr · P̄_lm(n) = E(n)/π
    sh_irr: array<vec4f, MAX_SH_COEFFS>,
    // L_lm in the world frame (PRT: Σ T_i L_i with T baked in the same basis)
    sh_rad: array<vec4f, MAX_SH_COEFFS>,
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
}

@group(0) @binding(0) var<uniform> g: Globals;
@group(0) @binding(1) var spec_cube: texture_2d_array<f32>;
@group(0) @binding(2) var dfg_lut: texture_2d_array<f32>;
@group(0) @binding(3) var sky: texture_2d<f32>;
@group(1) @binding(0) var<uniform> obj: Object;
@group(1) @binding(1) var<storage, read> transfer: array<f32>;
// Shadow maps of the distant lights: depth in [0, 1] as hi (f16) + lo, one layer each.
@group(2) @binding(0) var shadow_maps: texture_2d_array<f32>;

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

// The diffuse albedo (xyz) and specular weight (w) of a material of `kind` (not glass).
fn material_weights(kind: u32) -> vec4f {
    if kind == MATERIAL_DIFFUSE {
        return vec4f(obj.kd.xyz, 0.0);
    }
    if kind == MATERIAL_COOK_TORRANCE {
        return vec4f(0.0, 0.0, 0.0, 1.0);
    }
    return vec4f(obj.kd.xyz, obj.ks);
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

// ---- environment lookups ------------------------------------------------------------

fn sky_texel(x: i32, y: i32) -> vec3f {
    let w = i32(g.latlong_width);
    let h = i32(g.latlong_height);
    // Callers pass x in [−1, w] (a bilinear pair around φ ∈ [0, 2π]): one period of
    // wrap by selects, not integer division (scalarised on CPU drivers); the clamp only
    // guards against non-finite directions.
    var xx = select(x, x + w, x < 0);
    xx = clamp(select(xx, xx - w, xx >= w), 0, w - 1);
    let yy = clamp(y, 0, h - 1);
    return textureLoad(sky, vec2i(xx, yy), 0).xyz;
}

// atan of x ∈ [0, 1]: reduced to |a| ≤ tan(π/8) by atan x = π/4 + atan((x−1)/(x+1)),
// then the Taylor series to a^15 (truncation ≤ tan(π/8)^17/17 ≈ 2e-8 rad). GPU atan2 and
// acos are allowed errors of many ulp; this one is the same on the GPU and in shade.rs.
fn atan_unit(x: f32) -> f32 {
    // Written without branches (selects): the same values, one evaluation on drivers that
    // run both sides of a branch (llvmpipe).
    let reduce = x > 0.41421356;
    let a = select(x, (x - 1.0) / (x + 1.0), reduce);
    let off = select(0.0, PI * 0.25, reduce);
    let a2 = a * a;
    let p = ((((((((-1.0 / 15.0) * a2 + 1.0 / 13.0) * a2 - 1.0 / 11.0) * a2 + 1.0 / 9.0) * a2 - 1.0 / 7.0) * a2 + 1.0 / 5.0) * a2 - 1.0 / 3.0) * a2 + 1.0);
    return off + a * p;
}

// atan2 from atan_unit of min(|x|, |y|) / max(|x|, |y|), one evaluation (selects).
fn atan2_precise(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let steep = ay > ax;
    let t = atan_unit(select(ay / ax, ax / ay, steep));
    var r = select(t, PI * 0.5 - t, steep);
    r = select(r, PI - r, x < 0.0);
    r = select(r, -r, y < 0.0);
    return select(r, 0.0, ax == 0.0 && ay == 0.0);
}

// The full-resolution lat-long map, bilinear between texel centres (periodic in u,
// clamped in v), rows at v = (j + 0.5)/H (centre) or j/(H − 1) (poles).
fn env_radiance(world_dir: vec3f) -> vec3f {
    let d = normalize_f(to_map(world_dir));
    let w = f32(g.latlong_width);
    let h = f32(g.latlong_height);
    let theta = atan2_precise(sqrt(d.x * d.x + d.z * d.z), d.y);
    var phi = atan2_precise(d.x, -d.z);
    if phi < 0.0 {
        phi = phi + 2.0 * PI;
    }
    let x = phi / (2.0 * PI) * w - 0.5;
    var y: f32;
    if g.latlong_rows == 0u {
        y = theta / PI * h - 0.5;
    } else {
        y = theta / PI * (h - 1.0);
    }
    let x0 = floor(x);
    let y0 = floor(y);
    let fx = x - x0;
    let fy = y - y0;
    let xi = i32(x0);
    let yi = i32(y0);
    let top = mix(sky_texel(xi, yi), sky_texel(xi + 1, yi), fx);
    let bot = mix(sky_texel(xi, yi + 1), sky_texel(xi + 1, yi + 1), fx);
    return mix(top, bot, fy);
}

// Texel (i, j) of `face` at `level` (faces of size n); a texel outside the face is taken
// from the face its centre's direction falls on (seamless filtering across edges).
fn cube_texel(face: i32, i: i32, j: i32, n: i32, level: i32, base: i32) -> vec3f {
    // The texel is chosen by selects and loaded once: drivers that run both sides of a
    // branch (llvmpipe) would otherwise load twice.
    let inside = i >= 0 && i < n && j >= 0 && j < n;
    let nf = f32(n);
    let a = 2.0 * (f32(i) + 0.5) / nf - 1.0;
    let b = 2.0 * (f32(j) + 0.5) / nf - 1.0;
    let q = face_st(face_point(u32(face), a, b));
    let ii = select(clamp(i32(floor(q.s * nf)), 0, n - 1), i, inside);
    let jj = select(clamp(i32(floor(q.t * nf)), 0, n - 1), j, inside);
    let ff = select(q.face, face, inside);
    // The level's place in the face's atlas (one texture level; uniforms::cube_atlas_rows).
    let ox = select(i32(g.cube_size), 0, level == 0);
    let oy = i32(g.spec_level_y[level / 4][level % 4]);
    return textureLoad(spec_cube, vec2i(ox + ii, oy + jj), base + ff, 0).xyz;
}

fn cube_bilinear(d: vec3f, level: i32, base: i32) -> vec3f {
    let n = max(1, i32(g.cube_size) >> u32(level));
    let q = face_st(d);
    let x = q.s * f32(n) - 0.5;
    let y = q.t * f32(n) - 0.5;
    let x0 = floor(x);
    let y0 = floor(y);
    let fx = x - x0;
    let fy = y - y0;
    let xi = i32(x0);
    let yi = i32(y0);
    let top = mix(cube_texel(q.face, xi, yi, n, level, base), cube_texel(q.face, xi + 1, yi, n, level, base), fx);
    let bot = mix(cube_texel(q.face, xi, yi + 1, n, level, base), cube_texel(q.face, xi + 1, yi + 1, n, level, base), fx);
    return mix(top, bot, fy);
}

// Prefiltered radiance for roughness r (level k holds r = k/(levels − 1)), trilinear.
// The level of roughness r on the texel-matched ladder (glint_core::ibl::RoughnessLadder,
// the exact inverse of the bake's): level 0 the mirror map, level k ≥ 1 of L holds
// r = 2^(k − (L−1)); below r₁ = 2^(2−L) the lookup blends the mirror map and level 1.
fn specular_lod(r: f32) -> f32 {
    let last = f32(g.specular_levels - 1u);
    if g.specular_levels <= 1u {
        return 0.0;
    }
    let r1 = exp2(1.0 - last);
    if r <= r1 {
        return max(r, 0.0) / r1;
    }
    return clamp(last + log2(r), 0.0, last);
}

// The lobe's dominant direction for the prefiltered lookup (Lagarde & de Rousiers 2014,
// "Moving Frostbite to PBR", listing 22): between n and the mirror direction r, towards n
// as the roughness a grows; the split sum's n = v = r lobe otherwise points rough
// reflections at grazing angles straight at what is behind the object.
fn dominant_direction(n: vec3f, r: vec3f, a: f32) -> vec3f {
    let s = clamp(1.0 - a, 0.0, 1.0);
    let f = s * (sqrt(s) + a);
    return normalize_f(n + f * (r - n));
}

fn prefiltered(world_dir: vec3f, r: f32, base: i32) -> vec3f {
    let d = to_map(world_dir);
    let lod = specular_lod(r);
    let l0 = floor(lod);
    let t = lod - l0;
    let a = cube_bilinear(d, i32(l0), base);
    if t == 0.0 {
        return a;
    }
    return mix(a, cube_bilinear(d, i32(l0) + 1, base), t);
}

// DFG table (A, B, E_ss) at (μ = n·v, r): texel (i, j) holds μ = i/(N−1), r = j/(N−1).
fn dfg(mu: f32, r: f32, model: u32) -> vec3f {
    let n = i32(g.dfg_size);
    let last = f32(n - 1);
    let x = clamp(mu, 0.0, 1.0) * last;
    let y = clamp(r, 0.0, 1.0) * last;
    let x0 = min(i32(floor(x)), n - 2);
    let y0 = min(i32(floor(y)), n - 2);
    let fx = x - f32(x0);
    let fy = y - f32(y0);
    let layer = i32(model);
    let top = mix(textureLoad(dfg_lut, vec2i(x0, y0), layer, 0).xyz, textureLoad(dfg_lut, vec2i(x0 + 1, y0), layer, 0).xyz, fx);
    let bot = mix(textureLoad(dfg_lut, vec2i(x0, y0 + 1), layer, 0).xyz, textureLoad(dfg_lut, vec2i(x0 + 1, y0 + 1), layer, 0).xyz, fx);
    return mix(top, bot, fy);
}

// Σ_lm c_lm P̄_lm(d): the SH sum with the normalisation folded into c.
fn sh_sum_irr(d: vec3f, order: u32) -> vec3f {
    if IRRADIANCE_ORDER_2 || order == 2u {
        // The same sum unrolled for the paper's 9 coefficients (P̄ of the recurrence).
        let c = g.sh_irr;
        return c[0].xyz + c[1].xyz * d.y + c[2].xyz * d.z + c[3].xyz * d.x
            + c[4].xyz * (6.0 * d.x * d.y) + c[5].xyz * (3.0 * d.z * d.y)
            + c[6].xyz * (1.5 * d.z * d.z - 0.5) + c[7].xyz * (3.0 * d.z * d.x)
            + c[8].xyz * (3.0 * (d.x * d.x - d.y * d.y));
    }
    var y: array<f32, 81>;
    sh_unnormalised(d, order, &y);
    var acc = vec3f(0.0);
    for (var i = 0u; i < (order + 1u) * (order + 1u); i = i + 1u) {
        acc = acc + g.sh_irr[i].xyz * y[i];
    }
    return acc;
}

// ---- BRDF terms (glint_core::brdf::microfacet) --------------------------------------

fn schlick(f0: vec3f, v_h: f32) -> vec3f {
    let fc = pow(1.0 - clamp(v_h, 0.0, 1.0), 5.0);
    return f0 + (vec3f(1.0) - f0) * fc;
}

// Beckmann D = exp(−tan²θ_h/m²)/(π m² cos⁴θ_h); GGX D = α²/(π (cos²θ_h(α²−1)+1)²).
fn distribution(model: u32, n_h: f32, m: f32) -> f32 {
    if n_h <= 0.0 {
        return 0.0;
    }
    let c2 = n_h * n_h;
    let m2 = m * m;
    if model == 0u {
        let tan2 = (1.0 - c2) / c2;
        return exp(-tan2 / m2) / (PI * m2 * c2 * c2);
    }
    let k = c2 * (m2 - 1.0) + 1.0;
    return m2 / (PI * k * k);
}

// G · 1/(4 (n·l)(n·v)): Cook–Torrance V-cavity (Beckmann) or height-correlated Smith (GGX).
fn visibility(model: u32, n_h: f32, n_v: f32, n_l: f32, v_h: f32, m: f32) -> f32 {
    if model == 0u {
        let gg = min(1.0, min(2.0 * n_h * n_v / v_h, 2.0 * n_h * n_l / v_h));
        return gg / (4.0 * n_l * n_v);
    }
    let a2 = m * m;
    let lv = n_l * sqrt(n_v * n_v * (1.0 - a2) + a2);
    let ll = n_v * sqrt(n_l * n_l * (1.0 - a2) + a2);
    return 0.5 / (lv + ll);
}

// Van der Corput radical inverse of i (base 2), the bits reversed by shifts and masks
// (the same on every backend).
fn radical_inverse(i: u32) -> f32 {
    var b = (i << 16u) | (i >> 16u);
    b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
    b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
    b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
    b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
    return f32(b) * 2.3283064365386963e-10;
}

// Radical inverse of i in `base` (3 and 5: the pixel offsets of FIS samples).
fn radical_inverse_base(i_in: u32, base: u32) -> f32 {
    var i = i_in;
    var f = 1.0;
    var r = 0.0;
    let inv = 1.0 / f32(base);
    while i > 0u {
        f = f * inv;
        r = r + f * f32(i % base);
        i = i / base;
    }
    return r;
}

// The normal at offset o (pixels, in [−½, ½]²) from the pixel centre, whose normal is n
// and whose screen-space normal derivatives are dndx, dndy (specular antialiasing by
// sampling the pixel's box footprint; docs/realtime.md).
fn footprint_normal(n: vec3f, dndx: vec3f, dndy: vec3f, o: vec2f) -> vec3f {
    return normalize_f(n + o.x * dndx + o.y * dndy);
}

// How many footprint taps the lights and the reflection rays take: FOOTPRINT_TAP_COUNT
// where the footprint is sampled, else one (at n).
fn tap_count(fp: Footprint) -> u32 {
    if fp.sampled {
        return FOOTPRINT_TAP_COUNT;
    }
    return 1u;
}

// The normal of footprint tap j (FOOTPRINT_TAPS) where the footprint is sampled, else n.
fn tap_normal(n: vec3f, fp: Footprint, j: u32) -> vec3f {
    if fp.sampled {
        return footprint_normal(n, fp.dndx, fp.dndy, FOOTPRINT_TAPS[j]);
    }
    return n;
}

// Filtered importance sampling of the specular BRDF over the prefiltered chain (Colbert &
// Křivánek 2007, GPU Gems 3 ch. 20): K half vectors h ~ D(h)(n·h) (Hammersley), l the
// reflection of v about h, each read from the prefiltered level whose lobe covers the
// sample's solid angle Ω_s = 1/(K pdf(l)), pdf(l) = D (n·h)/(4 v·h): a lobe of roughness
// a has solid angle ≈ 4π a², so a_s = √(Ω_s/4π). The estimator F D V (n·l)/pdf =
// 4 F V (v·h)(n·l)/(n·h) keeps the true lobe's shape at grazing angles (off-specular,
// stretched, masked), which the split sum's n = v = r lobe does not. With the footprint
// sampled (fp.sampled), sample i's lobe (roughness m) is around the pixel's normal at
// offset (radical inverses of i in bases 3 and 5) − ½, and its density for the level is
// that of the lobe widened by the footprint (m_wide).
fn fis_specular(n: vec3f, v: vec3f, m: f32, m_wide: f32, fp: Footprint, model: u32, f0: vec3f, base: i32) -> vec3f {
    let k = g.specular_samples;
    let kf = f32(k);
    let m2 = m * m;
    var acc = vec3f(0.0);
    for (var i = 0u; i < k; i = i + 1u) {
        // The sample's normal: with the footprint sampled, the pixel's normal at a point
        // of its box footprint (offsets: the radical inverses in bases 3 and 5).
        var ni = n;
        if fp.sampled {
            let o = vec2f(radical_inverse_base(i, 3u), radical_inverse_base(i, 5u)) - 0.5;
            ni = footprint_normal(n, fp.dndx, fp.dndy, o);
        }
        let n_v = clamp(dot(ni, v), 1e-4, 1.0);
        var up = vec3f(0.0, 0.0, 1.0);
        if abs(ni.z) > 0.999 {
            up = vec3f(1.0, 0.0, 0.0);
        }
        let t = normalize_f(cross(up, ni));
        let b = cross(ni, t);
        let u1 = (f32(i) + 0.5) / kf;
        let u2 = radical_inverse(i);
        var tan2 = 0.0;
        if model == 0u {
            tan2 = -m2 * log(1.0 - u1);
        } else {
            tan2 = m2 * u1 / (1.0 - u1);
        }
        let cos_t = 1.0 / sqrt(1.0 + tan2);
        let sin_t = sqrt(max(0.0, 1.0 - cos_t * cos_t));
        let phi = 2.0 * PI * u2;
        let h = t * (sin_t * cos(phi)) + b * (sin_t * sin(phi)) + ni * cos_t;
        let v_h = dot(v, h);
        let l = (2.0 * v_h) * h - v;
        let n_l = dot(ni, l);
        // Samples behind the surface or on the half vector's back side add nothing.
        if v_h > 0.0 && n_l > 0.0 {
            // The samples' density over directions: the lobe widened by the footprint.
            let c_w = clamp(dot(n, h), 1e-4, 1.0);
            let pdf = distribution(model, c_w, m_wide) * c_w / (4.0 * v_h);
            let a_s = clamp(sqrt(1.0 / (kf * pdf * 4.0 * PI)), 0.0, 1.0);
            let w = 4.0 * visibility(model, cos_t, n_v, n_l, v_h, m) * v_h * n_l / cos_t;
            acc = acc + prefiltered(l, a_s, base) * schlick(f0, v_h) * w;
        }
    }
    return acc / kf;
}

// Exact unpolarised Fresnel reflectance for relative index eta = n_t/n_i at cos θ_i.
fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let c = clamp(cos_i, 0.0, 1.0);
    let s2 = (1.0 - c * c) / (eta * eta);
    if s2 >= 1.0 {
        return 1.0;
    }
    let ct = sqrt(1.0 - s2);
    let rs = (c - eta * ct) / (c + eta * ct);
    let rp = (eta * c - ct) / (eta * c + ct);
    return 0.5 * (rs * rs + rp * rp);
}

// ---- shading ------------------------------------------------------------------------

// Smooth glass sphere (centre c, radius r) hit at p from direction d: Fresnel reflection
// plus the exact refracted path through both interfaces; inside a sphere every internal
// hit has the same angle, so each internal bounce k adds (1−F)² F^k L(out_k).
fn glass_sphere(p: vec3f, d: vec3f, c: vec3f, radius: f32, ior: f32) -> vec3f {
    let n = (p - c) / radius;
    let cos_i = -dot(d, n);
    let f = fresnel_dielectric(cos_i, ior);
    var color = f * env_radiance(reflect_f(d, n));
    var t_dir = refract_f(d, n, 1.0 / ior);
    var q = p;
    var thr = 1.0 - f;
    for (var k = 0u; k < g.glass_bounces; k = k + 1u) {
        let t = -2.0 * dot(q - c, t_dir);
        q = q + t * t_dir;
        let n_in = (q - c) / radius;
        let cos_t = dot(t_dir, n_in);
        let f2 = fresnel_dielectric(cos_t, 1.0 / ior);
        let out = refract_f(t_dir, -n_in, ior);
        if f2 < 1.0 {
            color = color + thr * (1.0 - f2) * env_radiance(out);
        }
        thr = thr * f2;
        t_dir = reflect_f(t_dir, -n_in);
    }
    return color;
}

// ---- distant (extracted) lights ------------------------------------------------------

// ∫ max(0, n·ω) dω over a cap of sin²σ = s2 whose axis makes cosine ct with n
// (glint_core::lights::cap_clamped_cosine).
fn cap_clamped_cosine(ct_in: f32, s2_in: f32) -> f32 {
    let s2 = max(s2_in, 1e-12);
    let ct = clamp(ct_in, -1.0, 1.0);
    if ct * ct > s2 {
        return PI * s2 * max(ct, 0.0);
    }
    let st = sqrt(max(1.0 - ct * ct, 0.0));
    let x = sqrt(max(1.0 / s2 - 1.0, 0.0));
    let y = clamp(-x * ct / max(st, 1e-6), -1.0, 1.0);
    let sty = st * sqrt(max(1.0 - y * y, 0.0));
    return max((ct * acos(y) - x * sty) * s2 + atan(sty / max(x, 1e-6)), 0.0);
}

// The direction of the disc (axis c, cos σ, sin σ) closest to r: Karis 2013's
// representative point for a disc at infinity.
fn disc_representative(r: vec3f, c: vec3f, cos_s: f32, sin_s: f32) -> vec3f {
    let cr = dot(r, c);
    if cr >= cos_s {
        return r;
    }
    let t = r - cr * c;
    let tl = sqrt(dot(t, t));
    if tl < 1e-6 {
        return c;
    }
    return c * cos_s + (t / tl) * sin_s;
}

// Point k of n on the unit disc (Vogel's spiral).
fn vogel(k: u32, n: u32) -> vec2f {
    let r = sqrt((f32(k) + 0.5) / f32(n));
    let a = f32(k) * 2.3999632;
    return vec2f(r * cos(a), r * sin(a));
}

const SHADOW_BLOCKER_SAMPLES: u32 = 16u;
const SHADOW_FILTER_SAMPLES: u32 = 32u;
const SHADOW_MAX_RADIUS: f32 = 64.0;

fn shadow_depth(layer: i32, x: f32, y: f32, size: i32) -> f32 {
    let t = textureLoad(shadow_maps, vec2i(clamp(i32(floor(x)), 0, size - 1), clamp(i32(floor(y)), 0, size - 1)), layer, 0);
    return t.x + t.y;
}

// Fraction of distant light i's disc visible from p (normal n): PCSS — a blocker search
// over the region whose blockers could shade p, then percentage-closer filtering over
// the penumbra that the mean blocker depth and the disc's angular radius imply.
fn shadow_visibility(p: vec3f, n: vec3f, i: u32) -> f32 {
    let dl = g.distant[i];
    let layer = i32(dl.shadow_up.w);
    let texel = dl.shadow_params.y;
    let size = dl.shadow_params.z;
    let q = p + n * (1.5 * texel);
    let rel = q - dl.shadow_origin.xyz;
    let hw = dl.shadow_origin.w;
    let range = dl.shadow_right.w;
    let u = (dot(rel, dl.shadow_right.xyz) / hw * 0.5 + 0.5) * size;
    let v = (0.5 - dot(rel, dl.shadow_up.xyz) / hw * 0.5) * size;
    let z = dot(rel, -dl.direction.xyz) / range;
    if u < 0.0 || v < 0.0 || u >= size || v >= size || z >= 1.0 {
        return 1.0;
    }
    let bias = 2.0 * texel / range;
    let tan_s = dl.shadow_params.x;
    // Receiver-plane depth gradient per texel (the tangent plane at p in the light's
    // frame), so wide kernels on a curved receiver do not find the receiver itself.
    let n_f = min(dot(n, -dl.direction.xyz), -0.1);
    let gx = -dot(n, dl.shadow_right.xyz) * texel / (n_f * range);
    let gy = dot(n, dl.shadow_up.xyz) * texel / (n_f * range);
    let isize = i32(size);
    let search = clamp(z * range * tan_s / texel, 1.0, SHADOW_MAX_RADIUS);
    var blockers = 0.0;
    var depth_sum = 0.0;
    for (var k = 0u; k < SHADOW_BLOCKER_SAMPLES; k = k + 1u) {
        let o = vogel(k, SHADOW_BLOCKER_SAMPLES) * search;
        let dz = shadow_depth(layer, u + o.x, v + o.y, isize);
        if dz < z + gx * o.x + gy * o.y - bias {
            blockers = blockers + 1.0;
            depth_sum = depth_sum + dz;
        }
    }
    if blockers == 0.0 {
        return 1.0;
    }
    let zb = depth_sum / blockers;
    let radius = clamp((z - zb) * range * tan_s / texel, 1.0, SHADOW_MAX_RADIUS);
    var lit = 0.0;
    for (var k = 0u; k < SHADOW_FILTER_SAMPLES; k = k + 1u) {
        let o = vogel(k, SHADOW_FILTER_SAMPLES) * radius;
        if shadow_depth(layer, u + o.x, v + o.y, isize) >= z + gx * o.x + gy * o.y - bias {
            lit = lit + 1.0;
        }
    }
    return lit / f32(SHADOW_FILTER_SAMPLES);
}

// Radiance from distant light i leaving p towards v: the Lambert part from the exact cap
// integral, the specular part from the representative point with the lobe widened by
// the disc and renormalised (Karis 2013), both times the shadow visibility. With the
// pixel's footprint sampled (`fp.sampled`), the specular part is the mean over
// FOOTPRINT_TAPS of the normals there, each lobe widened by its quarter of the
// footprint (m_part).
fn distant_light(i: u32, p: vec3f, n: vec3f, d: vec3f, v: vec3f, kd: vec3f, ks: f32, m_part: f32, fp: Footprint, f0: vec3f, model: u32, ms: vec3f) -> vec3f {
    let dl = g.distant[i];
    let c = dl.direction.xyz;
    let s2 = dl.radiance.w;
    var vis = 1.0;
    if (g.flags & FLAG_SHADOWS) != 0u && dl.shadow_up.w >= 0.0 {
        vis = shadow_visibility(p, n, i);
    }
    if vis <= 0.0 {
        return vec3f(0.0);
    }
    var col = kd / PI * dl.radiance.xyz * cap_clamped_cosine(dot(n, c), s2);
    if ks > 0.0 {
        let sin_s = sqrt(s2);
        let m_wide = min(m_part + 0.5 * sin_s, 1.0);
        let norm = (m_part / m_wide) * (m_part / m_wide);
        var spec = vec3f(0.0);
        let taps = tap_count(fp);
        for (var j = 0u; j < taps; j = j + 1u) {
            let nj = tap_normal(n, fp, j);
            let l = disc_representative(reflect_f(d, nj), c, dl.direction.w, sin_s);
            let n_l = dot(nj, l);
            if n_l > 0.0 {
                let n_v = clamp(dot(nj, v), 1e-4, 1.0);
                let h = normalize_f(l + v);
                let n_h = dot(nj, h);
                let v_h = max(dot(v, h), 1e-6);
                let brdf = distribution(model, n_h, m_part) * visibility(model, n_h, n_v, n_l, v_h, m_part) * norm;
                spec = spec + schlick(f0, v_h) * (brdf * n_l);
            }
        }
        col = col + ks * ms * spec * (PI * s2 / f32(taps)) * dl.radiance.xyz;
    }
    return vis * col;
}

// A pixel's spread of normals (specular antialiasing, docs/realtime.md): the normal's
// screen-space derivatives and the m² they add to the lobe; `sampled`: the specular terms
// sample the footprint's normals (meshes) instead of only widening the lobe.
struct Footprint {
    dndx: vec3f,
    dndy: vec3f,
    m2: f32,
    sampled: bool,
    // The triangle's geometric normal, facing the viewer (meshes; the shading normal for
    // spheres): where reflection rays start from.
    ng: vec3f,
}

// ---- specular occlusion (glint_core::brdf::occlusion; docs/realtime.md) -------------

// The visible share of the specular lobe around r at a mesh vertex with shadowed transfer
// T_i = ∫ V max(n·ω, 0) Y_i dω (order `order`, at `t0` in `transfer`): T and the
// unoccluded transfer A_l Y_i(n), each low-passed by the lobe (a Gaussian of variance
// 2m² per axis: band factor exp(−l(l+1)m²)), are read at r and divided.
// With the vertex's self radiance S_i = ∫ (1 − V) L_self max(n·ω, 0) Y_i dω at `s0`
// (s0 > 0), also the radiance the occluded share of the lobe receives from the object
// itself: (1 − visible share) × the mean of L_self over the lobe's occluded part (S and
// the occluded weight, both low-passed and read at r, divided), bounded by SELF_MEAN_BOUND
// × its mean over all of the vertex's occluded directions (S_00 over the occluded
// Y_00 weight), which alone stands where the lobe's occluded part is below SELF_LOBE_MIN
// of the lobe. Returns (visible share, that radiance).
fn transfer_specular(t0: u32, s0: u32, order: u32, n: vec3f, r: vec3f, m: f32) -> vec4f {
    if order == 2u {
        return transfer_specular_order2(t0, s0, n, r, m);
    }
    var y: array<f32, 81>;
    sh_unnormalised(r, order, &y);
    let x = dot(n, r);
    var occluded = 0.0;
    var open = 0.0;
    var self_lit = vec3f(0.0);
    var p_prev = 1.0;
    var p = x;
    for (var l = 0u; l <= order; l = l + 1u) {
        let lf = f32(l);
        let g_l = exp(-lf * (lf + 1.0) * m * m);
        var band = 0.0;
        var band_self = vec3f(0.0);
        for (var i = l * l; i < (l + 1u) * (l + 1u); i = i + 1u) {
            let yk = PRT_SH_K[i] * y[i];
            band = band + transfer[t0 + i] * yk;
            if s0 > 0u {
                let s = s0 + 3u * i;
                band_self = band_self + vec3f(transfer[s], transfer[s + 1u], transfer[s + 2u]) * yk;
            }
        }
        occluded = occluded + g_l * band;
        self_lit = self_lit + g_l * band_self;
        // Σ_m A_l Y_lm(n) Y_lm(r) = A_l (2l+1)/(4π) P_l(n·r).
        var p_l = 1.0;
        if l == 1u {
            p_l = x;
        } else if l > 1u {
            let next = ((2.0 * lf - 1.0) * x * p - (lf - 1.0) * p_prev) / lf;
            p_prev = p;
            p = next;
            p_l = p;
        }
        open = open + g_l * PRT_COSINE_LOBE[l] * (2.0 * lf + 1.0) / (4.0 * PI) * p_l;
    }
    if open <= 1e-4 {
        return vec4f(1.0, 0.0, 0.0, 0.0);
    }
    let vis = clamp(occluded / open, 0.0, 1.0);
    var mean_self = vec3f(0.0);
    if s0 > 0u {
        let occ0 = PRT_COSINE_LOBE[0] * PRT_SH_K[0] - transfer[t0];
        if occ0 > 1e-3 {
            mean_self = max(vec3f(transfer[s0], transfer[s0 + 1u], transfer[s0 + 2u]) / occ0, vec3f(0.0));
        }
        let occ_lobe = open - occluded;
        if occ_lobe > SELF_LOBE_MIN * open {
            mean_self = min(max(self_lit / occ_lobe, vec3f(0.0)), SELF_MEAN_BOUND * mean_self);
        }
    }
    return vec4f(vis, (1.0 - vis) * mean_self);
}

// transfer_specular at order 2 written out: the same operations in the same order, with
// no local array (llvmpipe keeps an array indexed in a loop in memory, lane by lane).
fn transfer_specular_order2(t0: u32, s0: u32, n: vec3f, r: vec3f, m: f32) -> vec4f {
    // sh_unnormalised(r, 2), step by step.
    let y0 = 1.0;
    let y2 = r.z * 1.0 * 1.0;
    let y6 = (3.0 * r.z * y2 - 1.0 * 1.0) / 2.0;
    let c1 = 1.0 * r.x - 0.0 * r.y;
    let s1 = 0.0 * r.x + 1.0 * r.y;
    let y3 = 1.0 * c1;
    let y1 = 1.0 * s1;
    let p21 = r.z * 3.0 * 1.0;
    let y7 = p21 * c1;
    let y5 = p21 * s1;
    let c2 = c1 * r.x - s1 * r.y;
    let s2 = s1 * r.x + c1 * r.y;
    let y8 = 3.0 * c2;
    let y4 = 3.0 * s2;
    let yk = array<f32, 9>(
        PRT_SH_K[0] * y0, PRT_SH_K[1] * y1, PRT_SH_K[2] * y2, PRT_SH_K[3] * y3, PRT_SH_K[4] * y4,
        PRT_SH_K[5] * y5, PRT_SH_K[6] * y6, PRT_SH_K[7] * y7, PRT_SH_K[8] * y8);
    let x = dot(n, r);
    let t = array<f32, 9>(
        transfer[t0], transfer[t0 + 1u], transfer[t0 + 2u], transfer[t0 + 3u], transfer[t0 + 4u],
        transfer[t0 + 5u], transfer[t0 + 6u], transfer[t0 + 7u], transfer[t0 + 8u]);
    let band0 = 0.0 + t[0] * yk[0];
    let band1 = ((0.0 + t[1] * yk[1]) + t[2] * yk[2]) + t[3] * yk[3];
    let band2 = ((((0.0 + t[4] * yk[4]) + t[5] * yk[5]) + t[6] * yk[6]) + t[7] * yk[7]) + t[8] * yk[8];
    let g0 = exp(-0.0 * (0.0 + 1.0) * m * m);
    let g1 = exp(-1.0 * (1.0 + 1.0) * m * m);
    let g2 = exp(-2.0 * (2.0 + 1.0) * m * m);
    let occluded = ((0.0 + g0 * band0) + g1 * band1) + g2 * band2;
    let p2 = ((2.0 * 2.0 - 1.0) * x * x - (2.0 - 1.0) * 1.0) / 2.0;
    let open = ((0.0 + g0 * PRT_COSINE_LOBE[0] * (2.0 * 0.0 + 1.0) / (4.0 * PI) * 1.0)
        + g1 * PRT_COSINE_LOBE[1] * (2.0 * 1.0 + 1.0) / (4.0 * PI) * x)
        + g2 * PRT_COSINE_LOBE[2] * (2.0 * 2.0 + 1.0) / (4.0 * PI) * p2;
    if open <= 1e-4 {
        return vec4f(1.0, 0.0, 0.0, 0.0);
    }
    let vis = clamp(occluded / open, 0.0, 1.0);
    var mean_self = vec3f(0.0);
    if s0 > 0u {
        let self0 = vec3f(0.0) + transfer_vec3(s0) * yk[0];
        let self1 = ((vec3f(0.0) + transfer_vec3(s0 + 3u) * yk[1]) + transfer_vec3(s0 + 6u) * yk[2]) + transfer_vec3(s0 + 9u) * yk[3];
        let self2 = ((((vec3f(0.0) + transfer_vec3(s0 + 12u) * yk[4]) + transfer_vec3(s0 + 15u) * yk[5]) + transfer_vec3(s0 + 18u) * yk[6]) + transfer_vec3(s0 + 21u) * yk[7]) + transfer_vec3(s0 + 24u) * yk[8];
        let self_lit = ((vec3f(0.0) + g0 * self0) + g1 * self1) + g2 * self2;
        let occ0 = PRT_COSINE_LOBE[0] * PRT_SH_K[0] - transfer[t0];
        if occ0 > 1e-3 {
            mean_self = max(transfer_vec3(s0) / occ0, vec3f(0.0));
        }
        let occ_lobe = open - occluded;
        if occ_lobe > SELF_LOBE_MIN * open {
            mean_self = min(max(self_lit / occ_lobe, vec3f(0.0)), SELF_MEAN_BOUND * mean_self);
        }
    }
    return vec4f(vis, (1.0 - vis) * mean_self);
}

// ---- reflection rays against the object's own mesh (mesh_bvh.rs; docs/realtime.md) ----

// Whether this object's specular occlusion traces rays against its mesh: the view asks
// for them, the specular term is FIS (the quality mode), a packed BVH is bound and the
// lobe is narrow enough for a few rays (SELF_RAY_MAX_M).
fn self_rays_on() -> bool {
    if SELF_RAYS == 2u {
        return (g.flags & FLAG_REFLECTION_RAYS) != 0u && g.specular_samples > 0u && obj.rays_offset > 0u && obj.m <= SELF_RAY_MAX_M;
    }
    return SELF_RAYS == 1u;
}

fn transfer_word(i: u32) -> u32 {
    return bitcast<u32>(transfer[i]);
}

fn transfer_vec3(i: u32) -> vec3f {
    return vec3f(transfer[i], transfer[i + 1u], transfer[i + 2u]);
}

// 1/x, with |x| < 1e-20 taken as ±1e20 (mesh_bvh::safe_inv).
fn safe_inv(x: f32) -> f32 {
    if abs(x) < 1e-20 {
        return select(1e20, -1e20, x < 0.0);
    }
    return 1.0 / x;
}

// A hit of a ray against the mesh: distance t (< 0: none), the barycentrics of the
// triangle's vertices 1 and 2, the triangle (BVH order).
struct MeshHit {
    t: f32,
    b1: f32,
    b2: f32,
    tri: u32,
}

// The nearest hit of o + t d, t > 0, against the object's mesh (mesh_bvh::Bvh::trace).
fn trace_mesh(o: vec3f, d: vec3f) -> MeshHit {
    let base = obj.rays_offset;
    let tri_start = base + transfer_word(base + 1u);
    let vert_start = base + transfer_word(base + 2u);
    let inv = vec3f(safe_inv(d.x), safe_inv(d.y), safe_inv(d.z));
    var stack: array<u32, SELF_RAY_STACK>;
    stack[0] = 0u;
    var sp = 1u;
    var best_t = 3.4e38;
    var best = MeshHit(-1.0, 0.0, 0.0, 0u);
    while sp > 0u {
        sp = sp - 1u;
        let k = base + 4u + 8u * stack[sp];
        let t0 = (transfer_vec3(k) - o) * inv;
        let t1 = (transfer_vec3(k + 4u) - o) * inv;
        let lo = min(t0, t1);
        let hi = max(t0, t1);
        let near = max(max(max(lo.x, lo.y), lo.z), 0.0);
        let far = min(min(min(hi.x, hi.y), hi.z), best_t);
        if near > far {
            continue;
        }
        let a = transfer_word(k + 3u);
        let count = transfer_word(k + 7u);
        if count == 0u {
            stack[sp] = a + 1u;
            stack[sp + 1u] = a;
            sp = sp + 2u;
            continue;
        }
        for (var tri = a; tri < a + count; tri = tri + 1u) {
            let ti = tri_start + 3u * tri;
            let p0 = transfer_vec3(vert_start + 6u * transfer_word(ti));
            let p1 = transfer_vec3(vert_start + 6u * transfer_word(ti + 1u));
            let p2 = transfer_vec3(vert_start + 6u * transfer_word(ti + 2u));
            // Möller–Trumbore (mesh_bvh::hit_triangle).
            let e1 = p1 - p0;
            let e2 = p2 - p0;
            let pv = cross(d, e2);
            let det = dot(e1, pv);
            if abs(det) < 1e-12 {
                continue;
            }
            let inv_det = 1.0 / det;
            let tv = o - p0;
            let b1 = dot(tv, pv) * inv_det;
            if b1 < 0.0 || b1 > 1.0 {
                continue;
            }
            let qv = cross(tv, e1);
            let b2 = dot(d, qv) * inv_det;
            if b2 < 0.0 || b1 + b2 > 1.0 {
                continue;
            }
            let t = dot(e2, qv) * inv_det;
            if t > 0.0 && t < best_t {
                best_t = t;
                best = MeshHit(t, b1, b2, tri);
            }
        }
    }
    return best;
}

// Signed curvature along the edge a → b with vertex normals na, nb: dot(Δn, Δp)/|Δp|²
// (1/R on a sphere of radius R seen from outside; 0 on a degenerate edge).
fn edge_curvature(a: vec3f, b: vec3f, na: vec3f, nb: vec3f) -> f32 {
    let e = b - a;
    let l2 = dot(e, e);
    if l2 <= 0.0 {
        return 0.0;
    }
    return dot(nb - na, e) / l2;
}

// The radiance the mesh sends from hit h back along −d, seen through a ray lobe of
// roughness m_ray: the real-time shading at the hit with its interpolated normal (facing
// the ray) and PRT diffuse, the split sum and the lights, without occlusion (one bounce,
// as the self radiance's bake).
fn self_hit_radiance(h: MeshHit, d: vec3f, m_ray: f32) -> vec3f {
    let base = obj.rays_offset;
    let ti = base + transfer_word(base + 1u) + 3u * h.tri;
    let vert_start = base + transfer_word(base + 2u);
    let i0 = transfer_word(ti);
    let i1 = transfer_word(ti + 1u);
    let i2 = transfer_word(ti + 2u);
    let b0 = 1.0 - h.b1 - h.b2;
    let q0 = transfer_vec3(vert_start + 6u * i0);
    let q1 = transfer_vec3(vert_start + 6u * i1);
    let q2 = transfer_vec3(vert_start + 6u * i2);
    let n0 = transfer_vec3(vert_start + 6u * i0 + 3u);
    let n1 = transfer_vec3(vert_start + 6u * i1 + 3u);
    let n2 = transfer_vec3(vert_start + 6u * i2 + 3u);
    let p = b0 * q0 + h.b1 * q1 + h.b2 * q2;
    var n = normalize_f(b0 * n0 + h.b1 * n1 + h.b2 * n2);
    // The hit is seen through the ray's lobe (roughness m_ray): a spread δ of ray
    // directions reaching a surface of curvature κ at distance t leaves it spread by
    // δ·|1 + 2κt| (a convex mirror adds 2κ per unit of footprint), so the hit's lobe is
    // widened by m_ray·|1 + 2κt|. κ: the triangle's mean signed curvature along its edges
    // (> 0 convex, as seen from the side the ray arrives on).
    var kappa = (edge_curvature(q0, q1, n0, n1) + edge_curvature(q1, q2, n1, n2) + edge_curvature(q2, q0, n2, n0)) / 3.0;
    if dot(n, d) > 0.0 {
        n = -n;
        kappa = -kappa;
    }
    let spread = m_ray * abs(1.0 + 2.0 * kappa * h.t);
    let m = sqrt(obj.m * obj.m + spread * spread);
    let order = prt_order();
    let nc = (order + 1u) * (order + 1u);
    var e = vec3f(0.0);
    for (var i = 0u; i < nc; i = i + 1u) {
        let t = b0 * transfer[i0 * nc + i] + h.b1 * transfer[i1 * nc + i] + h.b2 * transfer[i2 * nc + i];
        e = e + t * g.sh_rad[i].xyz;
    }
    let v = -d;
    let n_v = clamp(dot(n, v), 1e-4, 1.0);
    let weights = material_weights(object_kind());
    let kd = weights.xyz;
    let ks = weights.w;
    let model = object_model();
    let f0 = obj.f0.xyz;
    var color = kd * g.ambient.xyz;
    var ms = vec3f(1.0);
    if (g.flags & FLAG_DIFFUSE) != 0u {
        color = color + kd / PI * max(e, vec3f(0.0));
    }
    if ks > 0.0 && (g.flags & FLAG_SPECULAR) != 0u {
        let ab = dfg(n_v, obj.m, model);
        if (g.flags & FLAG_MULTISCATTER) != 0u {
            ms = multiscatter(f0, ab);
        }
        let r = dominant_direction(n, reflect_f(d, n), m);
        color = color + ks * (prefiltered(r, m, i32(obj.layer_base)) * (f0 * ab.x + vec3f(ab.y)) * ms);
    }
    let fp = Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, n);
    return add_lights(color, p, n, d, v, kd, ks, m, fp, f0, model, ms);
}

// Radiance leaving point p (normal n, unit, facing the viewer) towards -d. `e_prt` is the
// PRT diffuse Σ T_i L_i, `spec_vis` the visible share of the specular lobe and `self_lit`
// the lobe's mean radiance from the object itself (transfer_specular) when obj.has_prt =
// 1; `fp` the pixel's footprint of normals (specular antialiasing of meshes; none for
// spheres).
fn shade(p: vec3f, n_in: vec3f, d: vec3f, e_prt: vec3f, spec_vis: f32, self_lit: vec3f, fp: Footprint) -> vec3f {
    let kind = object_kind();
    let model = object_model();
    if kind == MATERIAL_DIELECTRIC {
        if obj.shape == SHAPE_SPHERE {
            return glass_sphere(p, d, obj.sphere.xyz, obj.sphere.w, obj.ior);
        }
        // Mesh glass (approximation, docs/realtime.md): refraction at the surface, exit
        // through the object's bounding sphere.
        let n = n_in;
        let cos_i = clamp(-dot(d, n), 0.0, 1.0);
        let f = fresnel_dielectric(cos_i, obj.ior);
        var color = f * env_radiance(reflect_f(d, n));
        let t_dir = refract_f(d, n, 1.0 / obj.ior);
        let c = obj.sphere.xyz;
        let oc = p - c;
        let b = dot(oc, t_dir);
        let cc = dot(oc, oc) - obj.sphere.w * obj.sphere.w;
        let t = -b + sqrt(max(b * b - cc, 0.0));
        let q = p + t * t_dir;
        let n_out = normalize_f(q - c);
        let f2 = fresnel_dielectric(dot(t_dir, n_out), 1.0 / obj.ior);
        if f2 < 1.0 {
            color = color + (1.0 - f) * (1.0 - f2) * env_radiance(refract_f(t_dir, -n_out, obj.ior));
        }
        return color;
    }
    let n = n_in;
    let v = -d;
    let n_v = clamp(dot(n, v), 1e-4, 1.0);
    let weights = material_weights(kind);
    let kd = weights.xyz;
    let ks = weights.w;
    // The lobe widened by the whole footprint (split sum, DFG, the lights without
    // sampling); with the footprint sampled, FIS samples the unwidened lobe at the
    // footprint's normals and each light's specular its quarters of it.
    let m = sqrt(obj.m * obj.m + fp.m2);
    var m_fis = m;
    var m_part = m;
    if fp.sampled {
        m_fis = obj.m;
        m_part = sqrt(obj.m * obj.m + fp.m2 / f32(FOOTPRINT_TAP_COUNT));
    }
    let f0 = obj.f0.xyz;
    var color = kd * g.ambient.xyz;
    // Multiple-scattering compensation factor of the specular terms.
    var ms = vec3f(1.0);
    if (g.flags & FLAG_DIFFUSE) != 0u {
        if object_has_prt() {
            color = color + kd / PI * max(e_prt, vec3f(0.0));
        } else {
            color = color + kd * max(sh_sum_irr(n, g.sh_order), vec3f(0.0));
        }
    }
    if ks > 0.0 && (g.flags & FLAG_SPECULAR) != 0u {
        let ab = dfg(n_v, m, model);
        var spec = vec3f(0.0);
        if !FIS_SPECULAR || g.specular_samples == 0u {
            // The split sum: one lookup with the lobe widened by the whole footprint.
            let r = dominant_direction(n, reflect_f(d, n), m);
            let pre = prefiltered(r, m, i32(obj.layer_base));
            spec = pre * (f0 * ab.x + vec3f(ab.y));
        } else {
            spec = fis_specular(n, v, m_fis, m, fp, model, f0, i32(obj.layer_base));
        }
        if (g.flags & FLAG_MULTISCATTER) != 0u {
            ms = multiscatter(f0, ab);
        }
        if object_has_prt() && (g.flags & FLAG_SPECULAR_OCCLUSION) != 0u {
            if self_rays_on() && spec_vis < SELF_RAY_GATE {
                // Reflection rays against the mesh itself, one per footprint tap, where
                // the SH visibility finds the lobe partly occluded: the share that hits
                // sees the hit's radiance.
                let taps = tap_count(fp);
                var hits = 0.0;
                var lit = vec3f(0.0);
                let o = p + fp.ng * (SELF_RAY_OFFSET * obj.sphere.w);
                for (var j = 0u; j < taps; j = j + 1u) {
                    let nj = tap_normal(n, fp, j);
                    let r = dominant_direction(nj, reflect_f(d, nj), m_part);
                    // A direction behind the triangle's plane keeps the environment (as
                    // the SH occlusion does).
                    if dot(r, fp.ng) > 0.0 {
                        let h = trace_mesh(o, r);
                        if h.t > 0.0 {
                            hits = hits + 1.0;
                            lit = lit + self_hit_radiance(h, r, m_part);
                        }
                    }
                }
                let tf = f32(taps);
                spec = spec * (1.0 - hits / tf) + (lit / tf) * (f0 * ab.x + vec3f(ab.y));
            } else if obj.self_offset > 0u {
                // The occluded share sees the object itself: its baked radiance.
                spec = spec * spec_vis + self_lit * (f0 * ab.x + vec3f(ab.y));
            } else {
                // Without it, the object is taken as lit by the environment and
                // reflecting it with its own albedo (one more bounce).
                let rho = min(ks * f0 + kd, vec3f(1.0));
                spec = spec * (spec_vis + (1.0 - spec_vis) * rho);
            }
        }
        color = color + ks * (spec * ms);
    }
    return add_lights(color, p, n, d, v, kd, ks, m_part, fp, f0, model, ms);
}

// `color` plus the lights' radiance leaving p (normal n) towards v = −d: each extracted
// (distant) light's Lambert and specular parts as the diffuse and specular flags allow,
// then the point lights (`point_lights`).
fn add_lights(color_in: vec3f, p: vec3f, n: vec3f, d: vec3f, v: vec3f, kd: vec3f, ks: f32, m_part: f32, fp: Footprint, f0: vec3f, model: u32, ms: vec3f) -> vec3f {
    var color = color_in;
    var kd_l = vec3f(0.0);
    if (g.flags & FLAG_DIFFUSE) != 0u {
        kd_l = kd;
    }
    var ks_l = 0.0;
    if (g.flags & FLAG_SPECULAR) != 0u {
        ks_l = ks;
    }
    if DISTANT_LIGHTS {
        for (var i = 0u; i < g.distant_count; i = i + 1u) {
            color = color + distant_light(i, p, n, d, v, kd_l, ks_l, m_part, fp, f0, model, ms);
        }
    }
    if !POINT_LIGHTS {
        return color;
    }
    return color + point_lights(p, n, v, kd, ks, m_part, fp, f0, model);
}

// The point lights' radiance leaving p (normal n) towards v: Lambert with kd, the
// specular part with roughness m_part averaged over the footprint's taps (fp.sampled).
fn point_lights(p: vec3f, n: vec3f, v: vec3f, kd: vec3f, ks: f32, m_part: f32, fp: Footprint, f0: vec3f, model: u32) -> vec3f {
    var color = vec3f(0.0);
    for (var i = 0u; i < g.light_count; i = i + 1u) {
        let lp = g.lights[i].position.xyz - p;
        let r2 = dot(lp, lp);
        if r2 <= 0.0 {
            continue;
        }
        let l = lp / sqrt(r2);
        let n_l = dot(n, l);
        if n_l <= 0.0 {
            continue;
        }
        var f = kd / PI;
        if ks > 0.0 {
            let taps = tap_count(fp);
            var spec = vec3f(0.0);
            for (var j = 0u; j < taps; j = j + 1u) {
                let nj = tap_normal(n, fp, j);
                let nj_l = dot(nj, l);
                if nj_l > 0.0 {
                    let nj_v = clamp(dot(nj, v), 1e-4, 1.0);
                    let h = normalize_f(l + v);
                    let n_h = dot(nj, h);
                    let v_h = max(dot(v, h), 1e-6);
                    spec = spec + schlick(f0, v_h) * (distribution(model, n_h, m_part) * visibility(model, n_h, nj_v, nj_l, v_h, m_part) * (nj_l / n_l));
                }
            }
            f = f + ks * spec / f32(taps);
        }
        color = color + f * n_l * g.lights[i].intensity.xyz / r2;
    }
    return color;
}

// ---- skybox -------------------------------------------------------------------------

struct SkyOut {
    @builtin(position) pos: vec4f,
}

@vertex
fn vs_sky(@builtin(vertex_index) vi: u32) -> SkyOut {
    return SkyOut(fullscreen_corner(vi, 1.0));
}

@fragment
fn fs_sky(in: SkyOut) -> @location(0) vec4f {
    if (g.flags & FLAG_SKYBOX) == 0u {
        return vec4f(0.0, 0.0, 0.0, 1.0);
    }
    let ray = camera_ray(in.pos.x, in.pos.y);
    return vec4f(min(env_radiance(ray.d), vec3f(HDR_MAX)), 1.0);
}

// ---- meshes -------------------------------------------------------------------------

// `@invariant`: the depth pre-pass (vs_mesh_depth) and the mesh pass compute the same
// clip position, bit for bit, so LessEqual accepts exactly the samples the pre-pass kept.
struct MeshOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) e_prt: vec3f,
    @location(3) spec_vis: f32,
    @location(4) self_lit: vec3f,
}

@vertex
fn vs_mesh(@location(0) position: vec3f, @location(1) normal: vec3f, @builtin(vertex_index) vi: u32) -> MeshOut {
    return mesh_vertex(position, normal, vi);
}

// The mesh pass shaded per sample (View::sample_shading at 4× MSAA; docs/realtime.md,
// "Per-sample shading"): the normal and the transfer's outputs interpolated at each
// sample, the position and a copy of the normal at the pixel's centre. The position
// stays the centre's: the view direction hardly changes within a pixel, and positions
// interpolated at the samples start reflection rays off the surface (llvmpipe: the
// polished teapot's highlights came out 10% dark), while the footprint's derivatives
// need the centre's values (a pixel's step whatever the sample pattern).
struct MeshSampleOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) world: vec3f,
    @location(1) @interpolate(perspective, sample) normal: vec3f,
    @location(2) @interpolate(perspective, sample) e_prt: vec3f,
    @location(3) @interpolate(perspective, sample) spec_vis: f32,
    @location(4) @interpolate(perspective, sample) self_lit: vec3f,
    @location(5) normal_centre: vec3f,
}

@vertex
fn vs_mesh_per_sample(@location(0) position: vec3f, @location(1) normal: vec3f, @builtin(vertex_index) vi: u32) -> MeshSampleOut {
    let o = mesh_vertex(position, normal, vi);
    return MeshSampleOut(o.pos, o.world, o.normal, o.e_prt, o.spec_vis, o.self_lit, o.normal);
}

fn mesh_vertex(position: vec3f, normal: vec3f, vi: u32) -> MeshOut {
    var e = vec3f(0.0);
    var spec_vis = 1.0;
    var self_lit = vec3f(0.0);
    if object_has_prt() {
        let order = prt_order();
        let nc = (order + 1u) * (order + 1u);
        for (var i = 0u; i < nc; i = i + 1u) {
            e = e + transfer[vi * nc + i] * g.sh_rad[i].xyz;
        }
        if (g.flags & FLAG_SPECULAR_OCCLUSION) != 0u && obj.ks > 0.0 {
            // Per vertex, for the side the transfer was baked for (a vertex seen from
            // behind keeps 1).
            let d = view_dir_to(position);
            let nn = normalize_f(normal);
            if dot(nn, d) < 0.0 {
                let r = dominant_direction(nn, reflect_f(d, nn), obj.m);
                var s0 = 0u;
                if obj.self_offset > 0u {
                    s0 = obj.self_offset + vi * nc * 3u;
                }
                let st = transfer_specular(vi * nc, s0, order, nn, r, obj.m);
                spec_vis = st.x;
                self_lit = st.yzw;
            }
        }
    }
    return MeshOut(project(position), position, normal, e, spec_vis, self_lit);
}

struct DepthOut {
    @builtin(position) @invariant pos: vec4f,
}

// The meshes' depth pre-pass: the position alone.
@vertex
fn vs_mesh_depth(@location(0) position: vec3f) -> DepthOut {
    return DepthOut(project(position));
}

@fragment
fn fs_depth_only() -> @location(0) vec4f {
    return vec4f(0.0);
}

struct VisibilityOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) @interpolate(flat) triangle: u32,
}

// The depth pre-pass with occlusion culling (renderer/culling.rs): the mesh drawn
// unindexed, three vertices per triangle, each sample keeping the number of the nearest
// triangle that covers it.
@vertex
fn vs_mesh_visibility(@location(0) position: vec3f, @builtin(vertex_index) vi: u32) -> VisibilityOut {
    return VisibilityOut(project(position), obj.triangle_base + vi / 3u);
}

// triangle + 1 in the target's four bytes (renderer/culling.rs TRIANGLE_ID_FORMAT).
@fragment
fn fs_mesh_visibility(in: VisibilityOut) -> @location(0) vec4f {
    return unpack4x8unorm(in.triangle + 1u);
}

fn view_dir_to(p: vec3f) -> vec3f {
    if g.cam.params.x < 0.5 {
        return g.cam.forward.xyz;
    }
    return normalize_f(p - g.cam.origin.xyz);
}

@fragment
fn fs_mesh(in: MeshOut) -> @location(0) vec4f {
    return mesh_fragment(in.world, in.normal, in.e_prt, in.spec_vis, in.self_lit, in.normal, 1.0);
}

// Per sample: each of the pixel's g.msaa_samples samples covers that share of it, so the
// footprint's extent per axis is 1/√samples of the pixel's.
@fragment
fn fs_mesh_per_sample(in: MeshSampleOut) -> @location(0) vec4f {
    let extent = inverseSqrt(f32(max(g.msaa_samples, 1u)));
    return mesh_fragment(in.world, in.normal, in.e_prt, in.spec_vis, in.self_lit, in.normal_centre, extent);
}

// A mesh fragment at `world` (the pixel centre's) with the interpolated vertex outputs;
// the footprint's derivatives are taken of `normal_d` (the pixel centre's normal),
// `extent` is the shading sample's footprint per axis in pixels (1: the pixel).
fn mesh_fragment(world: vec3f, normal: vec3f, e_prt: vec3f, spec_vis_in: f32, self_lit_in: vec3f, normal_d: vec3f, extent: f32) -> vec4f {
    let d = view_dir_to(world);
    var n = normalize_f(normal);
    // Specular antialiasing: the pixel's spread of normals, from the 2×2 quad's
    // differences (taken in uniform control flow): the m² it adds to the lobe
    // (FOOTPRINT_VARIANCE, at most FOOTPRINT_MAX, the derivatives scaled to match), and
    // the specular terms sample it.
    let nd = normalize_f(normal_d);
    let dndx = dpdxFine(nd) * extent;
    let dndy = dpdyFine(nd) * extent;
    var ng = normalize_f(cross(dpdxFine(world), dpdyFine(world)));
    if dot(ng, d) > 0.0 {
        ng = -ng;
    }
    var fp = Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, ng);
    if (g.flags & FLAG_SPECULAR_AA) != 0u {
        let spread = (dot(dndx, dndx) + dot(dndy, dndy)) * FOOTPRINT_VARIANCE;
        let m2 = min(spread, FOOTPRINT_MAX);
        var scale = 1.0;
        if spread > FOOTPRINT_MAX {
            scale = sqrt(FOOTPRINT_MAX / spread);
        }
        fp = Footprint(dndx * scale, dndy * scale, m2, true, ng);
    }
    var spec_vis = spec_vis_in;
    var self_lit = self_lit_in;
    // Two-sided: the shading normal faces the viewer. The transfer was baked for the
    // vertex normal's side; seen from the other side it says nothing.
    if dot(n, d) > 0.0 {
        n = -n;
        fp.dndx = -fp.dndx;
        fp.dndy = -fp.dndy;
        spec_vis = 1.0;
        self_lit = vec3f(0.0);
    }
    return vec4f(min(shade(world, n, d, e_prt, spec_vis, self_lit, fp), vec3f(HDR_MAX)), 1.0);
}

// ---- shadow passes (the globals' camera is the light's orthographic frame) -----------

// Depth in [0, 1] as an f16 part and the remainder (an Rgba16Float target renders on
// every backend; the two parts keep ~22 bits).
fn pack_depth(z: f32) -> vec4f {
    let hi = quantizeToF16(z);
    return vec4f(hi, z - hi, 0.0, 1.0);
}

// The shadow passes' mesh vertex: the position alone, projected as mesh_vertex does (the
// light's depth is all they write; the transfer and the specular occlusion are not run).
@vertex
fn vs_shadow_mesh(@location(0) position: vec3f, @location(1) normal: vec3f) -> MeshOut {
    return MeshOut(project(position), position, normal, vec3f(0.0), 1.0, vec3f(0.0));
}

@fragment
fn fs_shadow_mesh(in: MeshOut) -> @location(0) vec4f {
    return pack_depth(in.pos.z);
}

struct ShadowFrag {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
}

@fragment
fn fs_shadow_sphere(in: SphereOut) -> ShadowFrag {
    let ray = camera_ray(in.pos.x, in.pos.y);
    let t = hit_sphere(ray);
    if t <= 0.0 {
        discard;
    }
    let clip = project(ray.o + t * ray.d);
    let z = clip.z / clip.w;
    return ShadowFrag(pack_depth(z), z);
}

// ---- analytic spheres (ray-cast impostors on their bounding box) ---------------------

struct SphereOut {
    @builtin(position) pos: vec4f,
}

@vertex
fn vs_sphere(@builtin(vertex_index) vi: u32) -> SphereOut {
    // 36 vertices of a cube around the sphere (12 triangles).
    var corners = array<vec3f, 8>(
        vec3f(-1.0, -1.0, -1.0), vec3f(1.0, -1.0, -1.0), vec3f(-1.0, 1.0, -1.0), vec3f(1.0, 1.0, -1.0),
        vec3f(-1.0, -1.0, 1.0), vec3f(1.0, -1.0, 1.0), vec3f(-1.0, 1.0, 1.0), vec3f(1.0, 1.0, 1.0));
    var idx = array<u32, 36>(
        0u, 2u, 1u, 1u, 2u, 3u, 4u, 5u, 6u, 5u, 7u, 6u,
        0u, 1u, 4u, 1u, 5u, 4u, 2u, 6u, 3u, 3u, 6u, 7u,
        0u, 4u, 2u, 2u, 4u, 6u, 1u, 3u, 5u, 3u, 7u, 5u);
    let p = obj.sphere.xyz + corners[idx[vi]] * (obj.sphere.w * 1.05);
    return SphereOut(project(p));
}

// Nearest hit distance of the ray (unit direction) with the sphere, or −1. The
// discriminant is r² − |oc − b d|² (no cancellation of b² against |oc|², Haines et al.,
// Ray Tracing Gems ch. 7), and the far root from the product of the roots.
fn hit_sphere(ray: Ray) -> f32 {
    let oc = ray.o - obj.sphere.xyz;
    let b = dot(oc, ray.d);
    let r2 = obj.sphere.w * obj.sphere.w;
    let f = oc - b * ray.d;
    let disc = r2 - dot(f, f);
    if disc < 0.0 {
        return -1.0;
    }
    let c = dot(oc, oc) - r2;
    var sb = 1.0;
    if b < 0.0 {
        sb = -1.0;
    }
    let q = -b - sb * sqrt(disc);
    var t0 = c / q;
    var t1 = q;
    if t0 > t1 {
        let tmp = t0;
        t0 = t1;
        t1 = tmp;
    }
    if t0 > 0.0 {
        return t0;
    }
    if t1 > 0.0 {
        return t1;
    }
    return -1.0;
}

// What a sphere impostor writes: colour, depth, and the MSAA samples its ray hits.
struct SphereSample {
    color: vec4f,
    depth: f32,
    mask: u32,
}

// Standard 4× sample positions (Vulkan / D3D), relative to the pixel's top-left corner.
const SAMPLE_POS = array<vec2f, 4>(vec2f(0.375, 0.125), vec2f(0.875, 0.375), vec2f(0.125, 0.625), vec2f(0.625, 0.875));

fn sphere_sample(pos: vec4f) -> SphereSample {
    let corner = floor(pos.xy);
    var ray = camera_ray(pos.x, pos.y);
    var t = hit_sphere(ray);
    var mask = 0xffffffffu;
    if g.msaa_samples > 1u {
        mask = 0u;
        var first = -1;
        for (var s = 0; s < 4; s = s + 1) {
            let sp = corner + SAMPLE_POS[s];
            if hit_sphere(camera_ray(sp.x, sp.y)) > 0.0 {
                mask = mask | (1u << u32(s));
                if first < 0 {
                    first = s;
                }
            }
        }
        if t <= 0.0 && first >= 0 {
            let sp = corner + SAMPLE_POS[first];
            ray = camera_ray(sp.x, sp.y);
            t = hit_sphere(ray);
        }
    }
    if t <= 0.0 || mask == 0u {
        discard;
    }
    let p = ray.o + t * ray.d;
    let n = normalize_f(p - obj.sphere.xyz);
    let clip = project(p);
    // No specular antialiasing for spheres: measured on the 36 metal spheres it makes the
    // near-mirror ones under small lamps worse (docs/realtime.md).
    return SphereSample(vec4f(min(shade(p, n, ray.d, vec3f(0.0), 1.0, vec3f(0.0), Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, n)), vec3f(HDR_MAX)), 1.0), clip.z / clip.w, mask);
}

struct SphereFrag {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
    @builtin(sample_mask) mask: u32,
}

// The sphere impostor with exact per-sample coverage (the sample-mask output).
@fragment
fn fs_sphere(in: SphereOut) -> SphereFrag {
    let s = sphere_sample(in.pos);
    return SphereFrag(s.color, s.depth, s.mask);
}

struct SphereCoverageFrag {
    @location(0) color: vec4f,
    @builtin(frag_depth) depth: f32,
}

// The sphere impostor for backends without a usable sample-mask output (wgpu's OpenGL
// backend): alpha = covered samples / 4 with alpha-to-coverage, so the resolved pixel
// weights the sphere by the same coverage (which samples is the driver's choice).
@fragment
fn fs_sphere_coverage(in: SphereOut) -> SphereCoverageFrag {
    let s = sphere_sample(in.pos);
    var alpha = 1.0;
    if g.msaa_samples > 1u {
        alpha = f32(countOneBits(s.mask & 15u)) / 4.0;
    }
    return SphereCoverageFrag(vec4f(s.color.rgb, alpha), s.depth);
}
