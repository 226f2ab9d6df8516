// render/shadow.wgsl — the shadow passes (the globals' camera is a distant light's
// orthographic frame, or a 90° perspective face of a point light's cube). No Rust port (the
// agreement test renders no shadow maps). Part of the render module, assembled by shaders.rs.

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

// What a shadow pass stores for a fragment at `world` whose depth is frag_z: that depth
// (an orthographic frame's, linear already), or for a perspective face the depth along its
// axis ÷ the range (linear, as punctual_shadow reads it).
fn shadow_texel(frag_z: f32, world: vec3f) -> vec4f {
    if g.cam.params.x < 0.5 {
        return pack_depth(frag_z);
    }
    return pack_depth(dot(world - g.cam.origin.xyz, g.cam.forward.xyz) / g.cam.clip.y);
}

@fragment
fn fs_shadow_mesh(in: MeshOut) -> @location(0) vec4f {
    return shadow_texel(in.pos.z, in.world);
}

// glTF MASK and BLEND meshes: their base colour's coverage (gltf.wgsl's texture and
// factors). MASK keeps the fragments at or above the cutoff, as its mesh pass does; BLEND
// keeps each with probability α (a hash of its shadow-map texel against α), so the
// filtered shadow lookups pass about 1 − α, as the path tracer's shadow rays do.
struct ShadowGltfOut {
    @builtin(position) pos: vec4f,
    @location(0) uv0: vec2f,
    @location(1) uv1: vec2f,
    @location(2) color: vec4f,
    @location(3) world: vec3f,
}

@vertex
fn vs_shadow_gltf(v: GltfVertex) -> ShadowGltfOut {
    return ShadowGltfOut(project(v.position), v.uv0, v.uv1, v.color, v.position);
}

// A hash of a texel in [0, 1) (integer mixing; the same texel, the same value).
fn texel_hash(p: vec2f) -> f32 {
    var h = (u32(p.x) * 73856093u) ^ (u32(p.y) * 19349663u);
    h = (h ^ (h >> 16u)) * 0x45d9f3bu;
    h = (h ^ (h >> 16u)) * 0x45d9f3bu;
    h = h ^ (h >> 16u);
    return f32(h >> 8u) / 16777216.0;
}

@fragment
fn fs_shadow_gltf(in: ShadowGltfOut) -> @location(0) vec4f {
    let bc = textureSample(base_color_tex, base_color_smp, slot_uv(0u, in.uv0, in.uv1));
    let a = obj.gltf_base.w * in.color.w * bc.w;
    if obj.gltf_mode.x == 1u && a < obj.gltf_emissive.w {
        discard;
    }
    if obj.gltf_mode.x == 2u && a <= texel_hash(in.pos.xy) {
        discard;
    }
    return shadow_texel(in.pos.z, in.world);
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
    let world = ray.o + t * ray.d;
    let clip = project(world);
    let z = clip.z / clip.w;
    return ShadowFrag(shadow_texel(z, world), z);
}
