// glint GPU baking: SH projection of a lat-long map (per-row moments; the rows are summed in
// f64 on the CPU) and the split-sum specular prefilter (the CPU's lobe samples, the CPU's
// clamp-to-edge trilinear taps). Mirrors glint_core::sh::project and
// glint_core::ibl::prefilter.


// ---- SH projection ------------------------------------------------------------------

struct ProjectParams {
    // x: width, y: height, z: order
    dims: vec4u,
}

@group(0) @binding(0) var<uniform> pp: ProjectParams;
@group(0) @binding(1) var map: texture_2d<f32>;
// per row: (cos θ, sin θ, texel solid angle, 0)
@group(0) @binding(2) var<storage, read> rows: array<vec4f>;
// K_lm with the √2 of m ≠ 0, per coefficient index
@group(0) @binding(3) var<storage, read> knorm: array<f32>;
// [row · (order+1)² + index] = Σ_i L_ij Y(d_ij) ω_j
@group(0) @binding(4) var<storage, read_write> moments: array<vec4f>;

// P̄_lm(d) of one basis function: common.wgsl's recurrence steps, for one (l, m) only.
fn sh_one(d: vec3f, l: u32, m_signed: i32) -> f32 {
    let m = u32(abs(m_signed));
    var cm = 1.0;
    var sm = 0.0;
    var pmm = 1.0;
    for (var k = 1u; k <= m; k = k + 1u) {
        pmm = pmm * f32(2u * k - 1u);
        let cs = sh_azimuth_next(vec2f(cm, sm), d);
        cm = cs.x;
        sm = cs.y;
    }
    var p_prev = 0.0;
    var p = pmm;
    for (var ll = m + 1u; ll <= l; ll = ll + 1u) {
        if ll == m + 1u {
            p_prev = p;
            p = sh_legendre_first(m, d.z, pmm);
        } else {
            let next = sh_legendre_next(ll, m, d.z, p, p_prev);
            p_prev = p;
            p = next;
        }
    }
    if m_signed > 0 {
        return p * cm;
    }
    if m_signed < 0 {
        return p * sm;
    }
    return p;
}

// One invocation per (row, coefficient): Σ over the row's texels of L·K·P̄·ω. No large
// per-invocation arrays (llvmpipe loses rows of a per-row, all-coefficient version at
// orders ≥ 5), and (order + 1)² times the parallelism.
@compute @workgroup_size(64, 1, 1)
fn project_rows(@builtin(global_invocation_id) id: vec3u) {
    let j = id.x;
    let i = id.y;
    let w = pp.dims.x;
    let order = pp.dims.z;
    let nc = (order + 1u) * (order + 1u);
    if j >= pp.dims.y || i >= nc {
        return;
    }
    let l = u32(floor(sqrt(f32(i)) + 1e-3));
    let m = i32(i) - i32(l * l + l);
    let ct = rows[j].x;
    let st = rows[j].y;
    let k = knorm[i];
    var acc = vec3f(0.0);
    for (var col = 0u; col < w; col = col + 1u) {
        let phi = 2.0 * PI * (f32(col) + 0.5) / f32(w);
        let d = vec3f(sin(phi) * st, ct, -cos(phi) * st);
        let lr = textureLoad(map, vec2i(i32(col), i32(j)), 0).xyz;
        acc = acc + lr * (k * sh_one(d, l, m));
    }
    moments[j * nc + i] = vec4f(acc * rows[j].z, 0.0);
}

// ---- specular prefilter -------------------------------------------------------------

struct PrefilterParams {
    // x: output face size, y: source size, z: source levels, w: samples
    dims: vec4u,
    // x: 1 / Σ weights
    scale: vec4f,
}

struct LobeSample {
    // xyz: local direction (n = +Z), w: weight
    l: vec4f,
    // x: source level, y: blend to the next
    lv: vec4f,
}

@group(0) @binding(0) var<uniform> fp: PrefilterParams;
@group(0) @binding(1) var src: texture_2d_array<f32>;
@group(0) @binding(2) var<storage, read> lobe: array<LobeSample>;
// [face · s² + y · s + x]
@group(0) @binding(3) var<storage, read_write> outp: array<vec4f>;

// Clamp-to-edge bilinear tap of one face (glint_core::ibl::prefilter's FastCube).
// Signed texel coordinates and level: naga's GLSL output for unsigned ones calls
// textureSize with a uint level, which GLSL does not have (wgpu 30, OpenGL backend).
fn tap(level: u32, face: u32, s: f32, t: f32) -> vec3f {
    let n = max(1u, fp.dims.y >> level);
    let nf = f32(n);
    let x = clamp(s * nf - 0.5, 0.0, nf - 1.0);
    let y = clamp(t * nf - 0.5, 0.0, nf - 1.0);
    let x0 = u32(x);
    let y0 = u32(y);
    let fx = x - f32(x0);
    let fy = y - f32(y0);
    let x1 = min(x0 + 1u, n - 1u);
    let y1 = min(y0 + 1u, n - 1u);
    let a = textureLoad(src, vec2i(i32(x0), i32(y0)), i32(face), i32(level)).xyz;
    let b = textureLoad(src, vec2i(i32(x1), i32(y0)), i32(face), i32(level)).xyz;
    let c = textureLoad(src, vec2i(i32(x0), i32(y1)), i32(face), i32(level)).xyz;
    let d = textureLoad(src, vec2i(i32(x1), i32(y1)), i32(face), i32(level)).xyz;
    return mix(mix(a, b, fx), mix(c, d, fx), fy);
}

@compute @workgroup_size(8, 8, 1)
fn prefilter_level(@builtin(global_invocation_id) id: vec3u) {
    let s = fp.dims.x;
    if id.x >= s || id.y >= s {
        return;
    }
    let face = id.z;
    let a = 2.0 * (f32(id.x) + 0.5) / f32(s) - 1.0;
    let b = 2.0 * (f32(id.y) + 0.5) / f32(s) - 1.0;
    let n = normalize(face_point(face, a, b));
    // glint_core::brdf::Frame::from_normal (Duff et al. 2017)
    var sign = 1.0;
    if n.z < 0.0 {
        sign = -1.0;
    }
    let ka = -1.0 / (sign + n.z);
    let kb = n.x * n.y * ka;
    let t = vec3f(1.0 + sign * n.x * n.x * ka, sign * kb, -sign * n.x);
    let bt = vec3f(kb, sign + n.y * n.y * ka, -n.y);
    var acc = vec3f(0.0);
    let last = fp.dims.z - 1u;
    for (var i = 0u; i < fp.dims.w; i = i + 1u) {
        let smp = lobe[i];
        let l = t * smp.l.x + bt * smp.l.y + n * smp.l.z;
        let q = face_st(l);
        let f = u32(q.face);
        let fs = q.s;
        let ft = q.t;
        let lv = u32(smp.lv.x);
        var v = tap(lv, f, fs, ft);
        if lv < last && smp.lv.y != 0.0 {
            v = mix(v, tap(lv + 1u, f, fs, ft), smp.lv.y);
        }
        acc = acc + smp.l.w * v;
    }
    outp[face * s * s + id.y * s + id.x] = vec4f(acc * fp.scale.x, 0.0);
}
