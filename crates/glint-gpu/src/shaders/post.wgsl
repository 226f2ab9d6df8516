// glint output pass: exposure, tone mapping, sRGB (by the target format).

struct PostIn {
    @builtin(position) pos: vec4f,
}

@vertex
fn vs_post(@builtin(vertex_index) vi: u32) -> PostIn {
    return PostIn(fullscreen_corner(vi, 0.0));
}


// params.x: exposure scale, y: tone mapper, zw: the viewport's top-left corner (pixels);
// scale.x: the supersampling factor k (hdr is k × the output's size); scale.yz: rendered
// over shown pixels per axis (1, or below 1 where a smaller image is shown enlarged).
struct Post {
    params: vec4f,
    scale: vec4f,
}
@group(0) @binding(0) var<uniform> post: Post;
@group(0) @binding(1) var hdr: texture_2d<f32>;

fn aces(x: vec3f) -> vec3f {
    let a = 2.51;
    let b = 0.03;
    let c = 2.43;
    let d = 0.59;
    let e = 0.14;
    return clamp((x * (a * x + b)) / (x * (c * x + d) + e), vec3f(0.0), vec3f(1.0));
}

// Khronos PBR Neutral tone mapper (Khronos 3D Commerce, 2024).
fn pbr_neutral(color_in: vec3f) -> vec3f {
    let start = 0.8 - 0.04;
    let desat = 0.15;
    var color = color_in;
    let x = min(color.r, min(color.g, color.b));
    var offset = 0.04;
    if x < 0.08 {
        offset = x - 6.25 * x * x;
    }
    color = color - offset;
    let peak = max(color.r, max(color.g, color.b));
    if peak < start {
        return color;
    }
    let dd = 1.0 - start;
    let new_peak = 1.0 - dd * dd / (peak + dd - start);
    color = color * (new_peak / peak);
    let gg = 1.0 - 1.0 / (desat * (peak - new_peak) + 1.0);
    return mix(color, vec3f(new_peak), gg);
}

// The tone mapper this pipeline is made for (post.params.y's code), or 255: read it. A
// pipeline per mapper holds one mapper's code (llvmpipe runs both sides of a branch on a
// uniform).
override TONEMAP: u32 = 255u;

fn tonemapper() -> f32 {
    if TONEMAP == 255u {
        return post.params.y;
    }
    return f32(TONEMAP);
}

@fragment
fn fs_post(in: PostIn) -> @location(0) vec4f {
    // The mean of the output pixel's k × k rendered pixels (linear radiance, before
    // exposure and tone mapping; renderer::box_downsample does the same for readback).
    let k = i32(post.scale.x);
    let corner = vec2i(floor((in.pos.xy - post.params.zw) * post.scale.yz)) * k;
    var sum = vec3f(0.0);
    for (var j = 0; j < k; j = j + 1) {
        for (var i = 0; i < k; i = i + 1) {
            sum = sum + textureLoad(hdr, corner + vec2i(i, j), 0).xyz;
        }
    }
    let c = max(sum / f32(k * k) * post.params.x, vec3f(0.0));
    var o = c;
    let mapper = tonemapper();
    if mapper == 1.0 {
        o = aces(c);
    } else if mapper == 2.0 {
        o = pbr_neutral(c);
    }
    return vec4f(clamp(o, vec3f(0.0), vec3f(1.0)), 1.0);
}
