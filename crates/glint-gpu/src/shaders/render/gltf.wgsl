// render/gltf.wgsl — glTF 2.0 metallic-roughness meshes: the material's textures read per
// fragment (group 3, renderer/material_maps.rs), the normal map in the tangent frame,
// MASK cut-outs and BLEND coverage, and the shading of the BRDF of glint-core's
// brdf/gltf.rs with the same terms as surface.wgsl's `shade`. Rust port: shade/gltf.rs.
// Part of the render module, assembled in order by shaders.rs.

@group(3) @binding(0) var base_color_tex: texture_2d<f32>;
@group(3) @binding(1) var metal_rough_tex: texture_2d<f32>;
@group(3) @binding(2) var normal_tex: texture_2d<f32>;
@group(3) @binding(3) var occlusion_tex: texture_2d<f32>;
@group(3) @binding(4) var emissive_tex: texture_2d<f32>;
@group(3) @binding(5) var base_color_smp: sampler;
@group(3) @binding(6) var metal_rough_smp: sampler;
@group(3) @binding(7) var normal_smp: sampler;
@group(3) @binding(8) var occlusion_smp: sampler;
@group(3) @binding(9) var emissive_smp: sampler;

struct GltfOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) world: vec3f,
    @location(1) normal: vec3f,
    @location(2) e_prt: vec3f,
    @location(3) spec_vis: f32,
    @location(4) self_lit: vec3f,
    @location(5) uv0: vec2f,
    @location(6) uv1: vec2f,
    @location(7) tangent: vec4f,
    @location(8) color: vec4f,
}

// A glTF mesh's vertex: position and normal (buffer 0), its attributes (buffer 1).
struct GltfVertex {
    @location(0) position: vec3f,
    @location(1) normal: vec3f,
    @location(2) uv0: vec2f,
    @location(3) uv1: vec2f,
    @location(4) tangent: vec4f,
    @location(5) color: vec4f,
    @builtin(vertex_index) vi: u32,
}

fn gltf_vertex(v: GltfVertex) -> GltfOut {
    let o = mesh_vertex(v.position, v.normal, v.vi);
    return GltfOut(o.pos, o.world, o.normal, o.e_prt, o.spec_vis, o.self_lit, v.uv0, v.uv1, v.tangent, v.color);
}

@vertex
fn vs_mesh_gltf(v: GltfVertex) -> GltfOut {
    return gltf_vertex(v);
}

// glTF meshes shaded per sample (Frame::sample_shading; as render/mesh.wgsl's
// MeshSampleOut): the normal, the transfer's outputs and the attributes (so the texels) at
// each sample, the position and a copy of the normal at the pixel's centre.
struct GltfSampleOut {
    @builtin(position) @invariant pos: vec4f,
    @location(0) world: vec3f,
    @location(1) @interpolate(perspective, sample) normal: vec3f,
    @location(2) @interpolate(perspective, sample) e_prt: vec3f,
    @location(3) @interpolate(perspective, sample) spec_vis: f32,
    @location(4) @interpolate(perspective, sample) self_lit: vec3f,
    @location(5) @interpolate(perspective, sample) uv0: vec2f,
    @location(6) @interpolate(perspective, sample) uv1: vec2f,
    @location(7) @interpolate(perspective, sample) tangent: vec4f,
    @location(8) @interpolate(perspective, sample) color: vec4f,
    @location(9) normal_centre: vec3f,
}

@vertex
fn vs_mesh_gltf_per_sample(v: GltfVertex) -> GltfSampleOut {
    let o = gltf_vertex(v);
    return GltfSampleOut(o.pos, o.world, o.normal, o.e_prt, o.spec_vis, o.self_lit, o.uv0, o.uv1, o.tangent, o.color, o.normal);
}

// The texture coordinates slot k reads (bit k of gltf_mode.y: TEXCOORD_1).
fn slot_uv(k: u32, uv0: vec2f, uv1: vec2f) -> vec2f {
    if ((obj.gltf_mode.y >> k) & 1u) != 0u {
        return uv1;
    }
    return uv0;
}

// P(X < s) for the offset X = A + B of a point of the pixel's footprint from its centre
// along one texel axis, A and B uniform of widths a and b texels (the axis's share of the
// pixel's two edges, |∂x/∂px| and |∂x/∂py|): the trapezoid's CDF. shade/gltf.rs
// `footprint_cdf`.
fn footprint_cdf(s: f32, a: f32, b: f32) -> f32 {
    let hi = max(a, b);
    let lo = min(a, b);
    let outer = 0.5 * (hi + lo);
    let inner = 0.5 * (hi - lo);
    if s >= outer {
        return 1.0;
    }
    if s <= -outer {
        return 0.0;
    }
    if abs(s) <= inner {
        return 0.5 + s / hi;
    }
    let r = outer - abs(s);
    let tail = r * r / (2.0 * hi * lo);
    return select(tail, 1.0 - tail, s > 0.0);
}

// A nearest-magnified texture read as the footprint's mean (what the path tracer's box
// filter sees): the texel coordinate x (texel k spans [k, k + 1)) moved so that a linear
// filter weighs the two texels beside the nearest edge by the footprint's share of each;
// unchanged where the footprint spans a texel or more (minified, the sampler's own
// filter). shade/gltf.rs `magnified_coordinate`.
fn magnified_coordinate(x: f32, a: f32, b: f32) -> f32 {
    if a + b >= 1.0 {
        return x;
    }
    let e = round(x);
    return e - 0.5 + footprint_cdf(x - e, a, b);
}

// A fragment's texture coordinates (both sets), their screen derivatives, and the
// shading sample's footprint per axis in pixels.
struct SlotCoords {
    uv0: vec2f,
    uv1: vec2f,
    dx0: vec2f,
    dx1: vec2f,
    dy0: vec2f,
    dy1: vec2f,
    extent: f32,
}

// Where slot k samples its texture of level-0 size `size`: its coordinates (slot_uv), or
// where the slot's sampler magnifies nearest (bit 8 + k of gltf_mode.y; its GPU sampler
// magnifies linearly) `magnified_coordinate` per axis over the footprint.
fn slot_coord(k: u32, c: SlotCoords, size: vec2u) -> vec2f {
    let uv = slot_uv(k, c.uv0, c.uv1);
    if ((obj.gltf_mode.y >> (8u + k)) & 1u) == 0u {
        return uv;
    }
    let sz = vec2f(size);
    let x = uv * sz;
    let a = abs(slot_uv(k, c.dx0, c.dx1)) * sz * c.extent;
    let b = abs(slot_uv(k, c.dy0, c.dy1)) * sz * c.extent;
    return vec2f(magnified_coordinate(x.x, a.x, b.x), magnified_coordinate(x.y, a.y, b.y)) / sz;
}

// The material at a fragment (shade/gltf.rs GltfShading).
struct GltfShading {
    // diffuse colour (1 − metallic)·base
    kd: vec3f,
    // mix(0.04, base, metallic)
    f0: vec3f,
    // GGX α = roughness²
    m: f32,
    // ambient occlusion in [0, 1]
    occlusion: f32,
    emission: vec3f,
}

// brdf/gltf.rs `diffuse_share` at n·v, interpolated in its table.
fn gltf_diffuse_share(n_v: f32) -> f32 {
    let x = clamp(n_v, 0.0, 1.0) * f32(32);
    let i = min(u32(x), 31u);
    let t = x - f32(i);
    return GLTF_DIFFUSE_SHARE[i] + (GLTF_DIFFUSE_SHARE[i + 1u] - GLTF_DIFFUSE_SHARE[i]) * t;
}

// The glTF surface at p with shading normal n seen along d: `shade`'s terms with the
// fragment's material — the diffuse (SH irradiance or PRT) with the dielectric's share of
// it and the occlusion texture, the specular by the split sum or FIS with its
// multiple-scattering compensation and specular occlusion, the lights, the emission.
fn shade_gltf(p: vec3f, n: vec3f, d: vec3f, e_prt: vec3f, spec_vis: f32, mat: GltfShading, fp: Footprint) -> vec3f {
    let model = 1u;
    let v = -d;
    let n_v = clamp(dot(n, v), 1e-4, 1.0);
    let kd = mat.kd * gltf_diffuse_share(n_v);
    let lobe = lobe_widths(mat.m, fp);
    let m_part = lobe.z;
    let disc_t = disc_share(lobe.x);
    let f0 = mat.f0;
    var color = environment_diffuse(kd, n, e_prt) * mat.occlusion;
    var ms = vec3f(1.0);
    if (g.flags & FLAG_SPECULAR) != 0u {
        let es = environment_specular(Surface(p, n, d, v, kd, 1.0, f0, model, m_part, ms, fp, disc_t), lobe);
        var spec = es.spec;
        ms = es.ms;
        // A ray against the other objects, as surface.wgsl's `shade`.
        let traced = scene_ray(p, n, fp.ng, d, lobe.x);
        var share = traced.w;
        if object_has_prt() && (g.flags & FLAG_SPECULAR_OCCLUSION) != 0u {
            if traced.w > 0.0 {
                // The hit seen by the lobe's share the visibility finds occluded.
                share = scene_hit_share(lobe.x, spec_vis);
            } else {
                // The occluded share taken as lit by the environment and reflecting it
                // with the material's albedo (surface.wgsl's third case).
                let rho = min(f0 + kd, vec3f(1.0));
                spec = spec * (spec_vis + (1.0 - spec_vis) * rho);
            }
        }
        spec = spec * (1.0 - share) + share * traced.xyz * (f0 * es.ab.x + vec3f(es.ab.y));
        color = color + spec * ms * mat.occlusion;
    }
    color = color + mat.emission;
    return add_lights(color, Surface(p, n, d, v, kd, 1.0, f0, model, m_part, ms, fp, disc_t));
}

@fragment
fn fs_mesh_gltf(in: GltfOut) -> @location(0) vec4f {
    return gltf_fragment(in, in.normal, 1.0);
}

// Per sample: the footprint from the pixel centre's normal, its extent per axis 1/√samples
// of the pixel's (as fs_mesh_per_sample).
@fragment
fn fs_mesh_gltf_per_sample(s: GltfSampleOut) -> @location(0) vec4f {
    let extent = inverseSqrt(f32(max(g.msaa_samples, 1u)));
    let in = GltfOut(s.pos, s.world, s.normal, s.e_prt, s.spec_vis, s.self_lit, s.uv0, s.uv1, s.tangent, s.color);
    return gltf_fragment(in, s.normal_centre, extent);
}

// A glTF fragment with the interpolated outputs `in`; the footprint's derivatives are
// taken of `normal_d` (the pixel centre's normal), `extent` the shading sample's footprint
// per axis in pixels (1: the pixel).
fn gltf_fragment(in: GltfOut, normal_d: vec3f, extent: f32) -> vec4f {
    // Every texture read first, in uniform control flow (implicit derivatives, so mip
    // levels and anisotropy as the hardware picks them; llvmpipe ignores the gradients of
    // textureSampleGrad: measured, every level 0), at `slot_coord` (which needs the
    // coordinates' derivatives for its footprint; where it moves them the texture is
    // magnified, level 0 either way).
    let uv = SlotCoords(in.uv0, in.uv1, dpdx(in.uv0), dpdx(in.uv1), dpdy(in.uv0), dpdy(in.uv1), extent);
    let c0 = slot_coord(0u, uv, textureDimensions(base_color_tex));
    let c1 = slot_coord(1u, uv, textureDimensions(metal_rough_tex));
    let c2 = slot_coord(2u, uv, textureDimensions(normal_tex));
    let c3 = slot_coord(3u, uv, textureDimensions(occlusion_tex));
    let c4 = slot_coord(4u, uv, textureDimensions(emissive_tex));
    let bc = textureSample(base_color_tex, base_color_smp, c0);
    let mr = textureSample(metal_rough_tex, metal_rough_smp, c1);
    let nt = textureSample(normal_tex, normal_smp, c2);
    let ao = textureSample(occlusion_tex, occlusion_smp, c3);
    let em = textureSample(emissive_tex, emissive_smp, c4);
    let d = view_dir_to(in.world);
    let fp_in = mesh_footprint(in.world, normalize_f(normal_d), extent, d);
    let base = obj.gltf_base * in.color * bc;
    let metallic = clamp(obj.gltf_factors.x * mr.z, 0.0, 1.0);
    let roughness = clamp(obj.gltf_factors.y * mr.y, 0.0, 1.0);
    // The occlusion texture where the object has no PRT transfer: a transfer's
    // visibility already holds the geometry's occlusion, which the texture bakes again
    // (both together darkened the Flight Helmet by 11% against the path tracer, which,
    // like Mitsuba, lets the geometry occlude; docs/realtime.md).
    var occlusion = clamp(1.0 + obj.gltf_factors.w * (ao.x - 1.0), 0.0, 1.0);
    if object_has_prt() {
        occlusion = 1.0;
    }
    let base_rgb = clamp(base.xyz, vec3f(0.0), vec3f(1.0));
    let mat = GltfShading(
        base_rgb * (1.0 - metallic),
        vec3f(0.04) + (base_rgb - vec3f(0.04)) * metallic,
        roughness * roughness,
        occlusion,
        obj.gltf_emissive.xyz * em.xyz,
    );
    var n = normalize_f(in.normal);
    if obj.gltf_mode.z == 1u && obj.gltf_mode.w == 1u {
        // The normal map in the frame (T orthogonalised against N, B = w·(N × T), N).
        var t = in.tangent.xyz - n * dot(n, in.tangent.xyz);
        let tl = dot(t, t);
        if tl > 0.0 {
            t = t / sqrt(tl);
            var w = 1.0;
            if in.tangent.w < 0.0 {
                w = -1.0;
            }
            let b = w * cross(n, t);
            let ts = vec3f((nt.xy * 2.0 - vec2f(1.0)) * obj.gltf_factors.z, nt.z * 2.0 - 1.0);
            n = normalize_f(t * ts.x + b * ts.y + n * ts.z);
        }
    }
    var fp = fp_in;
    // In its range where the pixel's centre lies outside the triangle (mesh_fragment).
    var spec_vis = clamp(in.spec_vis, 0.0, 1.0);
    // Two-sided: the normal (mapped) reversed where the interpolated one faces away.
    if dot(normalize_f(in.normal), d) > 0.0 {
        n = -n;
        fp.dndx = -fp.dndx;
        fp.dndy = -fp.dndy;
        spec_vis = 1.0;
    }
    var alpha = 1.0;
    if obj.gltf_mode.x == 1u && base.w < obj.gltf_emissive.w {
        discard;
    }
    if obj.gltf_mode.x == 2u {
        alpha = clamp(base.w, 0.0, 1.0);
    }
    return vec4f(min(shade_gltf(in.world, n, d, in.e_prt, spec_vis, mat, fp), vec3f(HDR_MAX)), alpha);
}
