// render/shadow.wgsl — the shadow passes (the globals' camera is the light's orthographic
// frame). No Rust port (the agreement test renders no shadow maps). Part of the render module,
// assembled by shaders.rs.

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
