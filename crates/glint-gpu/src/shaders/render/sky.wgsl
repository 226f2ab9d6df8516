// render/sky.wgsl — the skybox pass. Rust port: Shader::env_radiance (shade/environment.rs).
// Part of the render module, assembled by shaders.rs.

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
