// render/ltc.wgsl — linearly transformed cosines (Heitz et al. 2016): the specular lobe over
// a light's polygon of directions. Rust port: shade/ltc.rs; the tables, their layout and the
// f64 model are glint_core::brdf::ltc (its module docs). Part of the render module,
// assembled in order by shaders.rs.

// The normalised M⁻¹ at (μ = n·v, r) of `model`: texel (i, j) holds μ = 1 − (i/(N−1))²,
// r = j/(N−1); bilinear in (√(1 − μ), r). Texels (a, b, c, d): M⁻¹ = [[a, 0, b], [0, 1, 0],
// [c, 0, d]] in rows (mat3x3f columns (a, 0, c), (0, 1, 0), (b, 0, d)).
fn ltc_inverse(mu: f32, r: f32, model: u32) -> mat3x3f {
    let n = i32(LTC_SIZE);
    let last = f32(n - 1);
    let x = clamp(sqrt(max(1.0 - clamp(mu, 0.0, 1.0), 0.0)) * last, 0.0, last);
    let y = clamp(r * last, 0.0, last);
    let x0 = min(i32(floor(x)), n - 2);
    let y0 = min(i32(floor(y)), n - 2);
    let fx = x - f32(x0);
    let fy = y - f32(y0);
    let layer = i32(model);
    let top = mix(textureLoad(ltc_lut, vec2i(x0, y0), layer, 0), textureLoad(ltc_lut, vec2i(x0 + 1, y0), layer, 0), fx);
    let bot = mix(textureLoad(ltc_lut, vec2i(x0, y0 + 1), layer, 0), textureLoad(ltc_lut, vec2i(x0 + 1, y0 + 1), layer, 0), fx);
    let e = mix(top, bot, fy);
    return mat3x3f(vec3f(e.x, 0.0, e.z), vec3f(0.0, 1.0, 0.0), vec3f(e.y, 0.0, e.w));
}

// The fitted lobe's share above the horizon, (1 + n'_z)/2 with n' ∝ M's last row
// (glint_core::brdf::ltc::hemisphere_fraction).
fn ltc_hemisphere_fraction(inv: mat3x3f) -> f32 {
    let a = inv[0].x;
    let b = inv[2].x;
    let c = inv[0].z;
    let d = inv[2].z;
    let det = a * d - b * c;
    let nz = a * sign(det);
    return 0.5 * (1.0 + nz / sqrt(c * c + a * a));
}

// z of the edge integral θ (a × b)/|a × b| for unit a, b (atan2: exact for short edges).
fn ltc_edge(a: vec3f, b: vec3f) -> f32 {
    let c = cross(a, b);
    let s = length(c);
    if s < 1e-20 {
        return 0.0;
    }
    return atan2(s, dot(a, b)) * c.z / s;
}

// ∫ of the clamped cosine ÷ π over the polygon p[0..count) (already transformed by M⁻¹),
// clipped to z > 0 (glint_core::brdf::ltc::polygon_integral).
fn ltc_clipped_integral(p: array<vec3f, 8>, count: u32) -> f32 {
    var q: array<vec3f, 9>;
    var m = 0u;
    for (var k = 0u; k < count; k = k + 1u) {
        let a = p[k];
        let b = p[(k + 1u) % count];
        if a.z > 0.0 {
            q[m] = a;
            m = m + 1u;
        }
        if (a.z > 0.0) != (b.z > 0.0) {
            let t = a.z / (a.z - b.z);
            q[m] = a + t * (b - a);
            m = m + 1u;
        }
    }
    if m < 3u {
        return 0.0;
    }
    var sum = 0.0;
    for (var k = 0u; k < m; k = k + 1u) {
        sum = sum + ltc_edge(normalize_f(q[k]), normalize_f(q[(k + 1u) % m]));
    }
    return abs(sum / (2.0 * PI));
}

// The shading frame for LTC lookups as rows (t, b, n), t along v's tangential part.
fn ltc_frame(n: vec3f, v: vec3f) -> mat3x3f {
    var t = v - n * dot(n, v);
    let tl = dot(t, t);
    if tl > 1e-12 {
        t = t / sqrt(tl);
    } else {
        t = frame_of(n)[0];
    }
    let b = cross(n, t);
    return transpose(mat3x3f(t, b, n));
}

// The octagon of a disc's area around axis c (glint_core::brdf::ltc::disc_octagon), vertex k.
fn ltc_disc_vertex(c: vec3f, t: vec3f, b: vec3f, rad: f32, k: u32) -> vec3f {
    let a = f32(k) * 0.7853981634;
    return normalize_f(c + rad * (cos(a) * t + sin(a) * b));
}

// The lobe f(l)(n·l) with F = 1 at normal n seen from v, roughness m.
fn ltc_lobe(model: u32, n: vec3f, v: vec3f, m: f32, l: vec3f) -> f32 {
    let n_l = dot(n, l);
    if n_l <= 0.0 {
        return 0.0;
    }
    return microfacet_dv(model, n, l, v, n_l, m).y * n_l;
}

// The fitted lobe's density D_M(l)/fraction for l already transformed by M⁻¹·frame.
fn ltc_density(lp: vec3f, det: f32, frac: f32) -> f32 {
    let len = length(lp);
    return max(lp.z / len, 0.0) / PI * det / (len * len * len) / frac;
}

// ∫_disc f(l)(n·l) dl / E_ss (F = 1) for the disc (axis c, cos σ, sin σ) at normal n seen
// from v (glint_core::brdf::ltc::lobe_over_disc): the LTC integral over the disc's
// octagon, corrected by the 9-point rule's ratio of the exact to the fitted lobe in
// proportion to how little of the lobe the disc covers. `inv` the lobe's M⁻¹, `e_ss` its
// albedo.
fn ltc_disc(inv: mat3x3f, model: u32, n: vec3f, v: vec3f, m: f32, c: vec3f, cos_s: f32, sin_s: f32, e_ss: f32) -> f32 {
    let fr = frame_of(c);
    let rad = sin_s / max(cos_s, 1e-6) * LTC_OCTAGON_SCALE;
    var p: array<vec3f, 8>;
    let im = inv * ltc_frame(n, v);
    for (var k = 0u; k < 8u; k = k + 1u) {
        p[k] = im * ltc_disc_vertex(c, fr[0], fr[1], rad, k);
    }
    let frac = ltc_hemisphere_fraction(inv);
    let i = ltc_clipped_integral(p, 8u) / frac;
    let det = abs(determinant(inv));
    let rho = sqrt(2.0 / 3.0) * atan2(sin_s, cos_s);
    let sr = sin(rho);
    let cr = cos(rho);
    var sf = LTC_DISC_RULE_CENTRE * ltc_lobe(model, n, v, m, c);
    var sd = LTC_DISC_RULE_CENTRE * ltc_density(im * c, det, frac);
    let ring = (1.0 - LTC_DISC_RULE_CENTRE) / 8.0;
    for (var k = 0u; k < 8u; k = k + 1u) {
        let a = f32(k) * 0.7853981634;
        let l = fr[0] * (sr * cos(a)) + fr[1] * (sr * sin(a)) + c * cr;
        sf = sf + ring * ltc_lobe(model, n, v, m, l);
        sd = sd + ring * ltc_density(im * l, det, frac);
    }
    let w = min(i, 1.0);
    var ratio = 1.0;
    if sd * e_ss > 0.0 {
        ratio = sf / (e_ss * sd);
    }
    // Trusted as far as the rule integrates the fitted lobe like the exact integral.
    let q = sd * 2.0 * PI * (1.0 - cos_s) / max(i, 1e-30);
    let trust = clamp(1.0 - abs(log(max(q, 1e-30))), 0.0, 1.0);
    return i * (1.0 + (1.0 - w) * trust * (ratio - 1.0));
}

// A tangent pair (t, b) for unit c (Duff et al. 2017), as columns 0 and 1.
fn frame_of(c: vec3f) -> mat3x3f {
    let sgn = select(-1.0, 1.0, c.z >= 0.0);
    let a = -1.0 / (sgn + c.z);
    let bb = c.x * c.y * a;
    let t = vec3f(1.0 + sgn * c.x * c.x * a, sgn * bb, -sgn * c.x);
    let b = vec3f(bb, sgn + c.y * c.y * a, -c.y);
    return mat3x3f(t, b, c);
}
