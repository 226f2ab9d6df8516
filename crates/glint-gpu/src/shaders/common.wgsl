// glint WGSL shared by the render shaders (render/), post.wgsl and bake.wgsl (prepended to each at load
// time; WGSL has no includes).

const PI: f32 = 3.14159265358979;

// Clip-space corner of the full-screen triangle for vertex 0, 1, 2 at depth z.
fn fullscreen_corner(vi: u32, z: f32) -> vec4f {
    let x = f32(i32(vi & 1u) * 4 - 1);
    let y = f32(i32(vi >> 1u) * 4 - 1);
    return vec4f(x, y, z, 1.0);
}

struct FaceSt {
    face: i32,
    s: f32,
    t: f32,
}

// glint_core::envmap::cube::face_st_f32 (OpenGL major-axis rule).
fn face_st(d: vec3f) -> FaceSt {
    let a = abs(d);
    var face: i32;
    var sc: f32;
    var tc: f32;
    var ma: f32;
    if a.x >= a.y && a.x >= a.z {
        ma = a.x;
        if d.x > 0.0 { face = 0; sc = -d.z; tc = -d.y; } else { face = 1; sc = d.z; tc = -d.y; }
    } else if a.y >= a.z {
        ma = a.y;
        if d.y > 0.0 { face = 2; sc = d.x; tc = d.z; } else { face = 3; sc = d.x; tc = -d.z; }
    } else {
        ma = a.z;
        if d.z > 0.0 { face = 4; sc = d.x; tc = -d.y; } else { face = 5; sc = -d.x; tc = -d.y; }
    }
    let inv = 0.5 / ma;
    return FaceSt(face, sc * inv + 0.5, tc * inv + 0.5);
}

// Face-plane point of (a, b) ∈ [−1, 1]² (glint_core::envmap::cube::FACE_FRAMES).
fn face_point(face: u32, a: f32, b: f32) -> vec3f {
    switch face {
        case 0u: { return vec3f(1.0, -b, -a); }
        case 1u: { return vec3f(-1.0, -b, a); }
        case 2u: { return vec3f(a, 1.0, b); }
        case 3u: { return vec3f(a, -1.0, -b); }
        case 4u: { return vec3f(a, -b, 1.0); }
        default: { return vec3f(-a, -b, -1.0); }
    }
}

// The recurrence's steps (glint_core::sh::basis), shared by sh_unnormalised and bake.wgsl's
// sh_one. The azimuth: (cos mφ, sin mφ) sin^m θ, as (c, s), to m + 1.
fn sh_azimuth_next(cs: vec2f, d: vec3f) -> vec2f {
    return vec2f(cs.x * d.x - cs.y * d.y, cs.y * d.x + cs.x * d.y);
}

// Q_{m+1}^m(z) from Q_m^m = pmm.
fn sh_legendre_first(m: u32, z: f32, pmm: f32) -> f32 {
    return z * f32(2u * m + 1u) * pmm;
}

// Q_l^m(z) from Q_{l−1}^m = p and Q_{l−2}^m = p_prev (l ≥ m + 2).
fn sh_legendre_next(l: u32, m: u32, z: f32, p: f32, p_prev: f32) -> f32 {
    return (f32(2u * l - 1u) * z * p - f32(l + m - 1u) * p_prev) / f32(l - m);
}

// The SH basis without its normalisation, P̄_lm(d) at index l² + l + m for bands
// 0..=order (≤ 8): glint_core::sh::basis's recurrence — Q_l^m(z) in l for each m, and
// Re/Im (x + iy)^m for the azimuth. Y_lm = K_lm P̄_lm with K_lm (√2 for m ≠ 0) supplied
// by the caller; written into `out` (a pointer: large arrays returned by value per texel
// fail in llvmpipe's compute shaders).
fn sh_unnormalised(d: vec3f, order: u32, out: ptr<function, array<f32, 81>>) {
    var cm = 1.0;
    var sm = 0.0;
    var pmm = 1.0;
    for (var m = 0u; m <= order; m = m + 1u) {
        if m > 0u {
            pmm = pmm * f32(2u * m - 1u);
            let cs = sh_azimuth_next(vec2f(cm, sm), d);
            cm = cs.x;
            sm = cs.y;
        }
        var p_prev = 0.0;
        var p = pmm;
        for (var l = m; l <= order; l = l + 1u) {
            if l == m + 1u {
                p_prev = p;
                p = sh_legendre_first(m, d.z, pmm);
            } else if l > m + 1u {
                let next = sh_legendre_next(l, m, d.z, p, p_prev);
                p_prev = p;
                p = next;
            }
            let i = l * l + l;
            if m == 0u {
                (*out)[i] = p;
            } else {
                (*out)[i + m] = p * cm;
                (*out)[i - m] = p * sm;
            }
        }
    }
}
