// render/brdf.wgsl — BRDF terms (glint_core::brdf::microfacet), the pixel's footprint of
// normals, filtered importance sampling of the specular lobe. Rust port: shade/brdf.rs. Part
// of the render module, assembled in order by shaders.rs.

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

// A shading point as the light and specular terms read it: position p, unit normal n
// facing the viewer, the view ray's direction d and v = −d, the material's diffuse albedo
// kd, specular weight ks, F0 and microfacet model, the lights' lobe roughness m_part, the
// multiple-scattering factor ms of the specular terms, and the pixel's footprint.
struct Surface {
    p: vec3f,
    n: vec3f,
    d: vec3f,
    v: vec3f,
    kd: vec3f,
    ks: f32,
    f0: vec3f,
    model: u32,
    m_part: f32,
    ms: vec3f,
    fp: Footprint,
    // the share of the disc-like lights' reflections their discs take (disc_share)
    disc_t: f32,
}

// The lights' microfacet lobe: for light direction l at normal n seen from v (n·l = n_l
// > 0), v·h and D·V of roughness m (the specular is F(v·h) D V n·l).
fn microfacet_dv(model: u32, n: vec3f, l: vec3f, v: vec3f, n_l: f32, m: f32) -> vec2f {
    let n_v = clamp(dot(n, v), 1e-4, 1.0);
    let h = normalize_f(l + v);
    let n_h = dot(n, h);
    let v_h = max(dot(v, h), 1e-6);
    return vec2f(v_h, distribution(model, n_h, m) * visibility(model, n_h, n_v, n_l, v_h, m));
}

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

// The footprint of a pixel whose unit normal changes by dndx, dndy per pixel (geometric
// normal ng): the m² it adds to the lobe (FOOTPRINT_VARIANCE, at most FOOTPRINT_MAX, the
// differences scaled to match), sampled by the specular terms; none without
// FLAG_SPECULAR_AA. Rust port: shade::Footprint::from_differences.
fn footprint_of(dndx: vec3f, dndy: vec3f, ng: vec3f) -> Footprint {
    if (g.flags & FLAG_SPECULAR_AA) == 0u {
        return Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, ng);
    }
    let spread = (dot(dndx, dndx) + dot(dndy, dndy)) * FOOTPRINT_VARIANCE;
    let m2 = min(spread, FOOTPRINT_MAX);
    var scale = 1.0;
    if spread > FOOTPRINT_MAX {
        scale = sqrt(FOOTPRINT_MAX / spread);
    }
    return Footprint(dndx * scale, dndy * scale, m2, true, ng);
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
fn fis_specular(s: Surface, m: f32, m_wide: f32, base: i32) -> vec3f {
    let k = g.specular_samples;
    let kf = f32(k);
    let m2 = m * m;
    var acc = vec3f(0.0);
    for (var i = 0u; i < k; i = i + 1u) {
        // The sample's normal: with the footprint sampled, the pixel's normal at a point
        // of its box footprint (offsets: the radical inverses in bases 3 and 5).
        var ni = s.n;
        if s.fp.sampled {
            let o = vec2f(radical_inverse_base(i, 3u), radical_inverse_base(i, 5u)) - 0.5;
            ni = footprint_normal(s.n, s.fp.dndx, s.fp.dndy, o);
        }
        let n_v = clamp(dot(ni, s.v), 1e-4, 1.0);
        var up = vec3f(0.0, 0.0, 1.0);
        if abs(ni.z) > 0.999 {
            up = vec3f(1.0, 0.0, 0.0);
        }
        let t = normalize_f(cross(up, ni));
        let b = cross(ni, t);
        let u1 = (f32(i) + 0.5) / kf;
        let u2 = radical_inverse(i);
        var tan2 = 0.0;
        if s.model == 0u {
            tan2 = -m2 * log(1.0 - u1);
        } else {
            tan2 = m2 * u1 / (1.0 - u1);
        }
        let cos_t = 1.0 / sqrt(1.0 + tan2);
        let sin_t = sqrt(max(0.0, 1.0 - cos_t * cos_t));
        let phi = 2.0 * PI * u2;
        let h = t * (sin_t * cos(phi)) + b * (sin_t * sin(phi)) + ni * cos_t;
        let v_h = dot(s.v, h);
        let l = (2.0 * v_h) * h - s.v;
        let n_l = dot(ni, l);
        // Samples behind the surface or on the half vector's back side add nothing.
        if v_h > 0.0 && n_l > 0.0 {
            // The samples' density over directions: the lobe widened by the footprint.
            let c_w = clamp(dot(s.n, h), 1e-4, 1.0);
            let pdf = distribution(s.model, c_w, m_wide) * c_w / (4.0 * v_h);
            let a_s = clamp(sqrt(1.0 / (kf * pdf * 4.0 * PI)), 0.0, 1.0);
            let w = 4.0 * visibility(s.model, cos_t, n_v, n_l, v_h, m) * v_h * n_l / cos_t;
            var pre = prefiltered(l, a_s, base);
            if s.disc_t > 0.0 {
                // The disc-like lights' share goes to their discs (disc_share).
                pre = mix(pre, prefiltered(l, a_s, i32(g.without_lights_layer) + base), s.disc_t);
            }
            acc = acc + pre * schlick(s.f0, v_h) * w;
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
