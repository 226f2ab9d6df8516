// render/distant_lights.wgsl — distant (extracted) lights: disc irradiance and specular, PCSS
// soft shadows from the shadow maps. Rust port: shade/distant_lights.rs. Part of the render
// module, assembled in order by shaders.rs.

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

// Point k of n on the unit disc (Vogel's spiral).
fn vogel(k: u32, n: u32) -> vec2f {
    let r = sqrt((f32(k) + 0.5) / f32(n));
    let a = f32(k) * 2.3999632;
    return vec2f(r * cos(a), r * sin(a));
}

const SHADOW_BLOCKER_SAMPLES: u32 = 16u;
const SHADOW_FILTER_SAMPLES: u32 = 32u;
const SHADOW_MAX_RADIUS: f32 = 64.0;

// The depth layer `layer` of the shadow-map array `maps` (of size² texels) holds at texel
// (x, y), clamped to the map (pack_depth's hi + lo). The point lights' maps too.
fn shadow_depth(maps: texture_2d_array<f32>, layer: i32, x: f32, y: f32, size: i32) -> f32 {
    let t = textureLoad(maps, vec2i(clamp(i32(floor(x)), 0, size - 1), clamp(i32(floor(y)), 0, size - 1)), layer, 0);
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
        let dz = shadow_depth(shadow_maps, layer, u + o.x, v + o.y, isize);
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
        if shadow_depth(shadow_maps, layer, u + o.x, v + o.y, isize) >= z + gx * o.x + gy * o.y - bias {
            lit = lit + 1.0;
        }
    }
    return lit / f32(SHADOW_FILTER_SAMPLES);
}

// Radiance from distant light i leaving p towards v: the Lambert part from the exact cap
// integral, the specular part the lobe's integral over the disc by linearly transformed
// cosines with the 9-point ratio correction (render/ltc.wgsl; the Fresnel split from the DFG
// table; none where the light's specular stays in the prefiltered map,
// shadow_params.w = 1), both times the shadow visibility. With the
// pixel's footprint sampled (`fp.sampled`), the specular part is the mean over
// FOOTPRINT_TAPS of the normals there, each lobe widened by its quarter of the
// footprint (m_part).
fn distant_light(i: u32, s: Surface) -> vec3f {
    let dl = g.distant[i];
    let c = dl.direction.xyz;
    let s2 = dl.radiance.w;
    var vis = 1.0;
    if (g.flags & FLAG_SHADOWS) != 0u && dl.shadow_up.w >= 0.0 {
        vis = shadow_visibility(s.p, s.n, i);
    }
    if vis <= 0.0 {
        return vec3f(0.0);
    }
    var col = s.kd / PI * dl.radiance.xyz * cap_clamped_cosine(dot(s.n, c), s2);
    // A broad source's specular is in the prefiltered map (shadow_params.w = 1); a
    // disc-like one's (w = 2) the disc takes its share disc_t of.
    var spec_weight = 1.0;
    if dl.shadow_params.w == 2.0 {
        spec_weight = s.disc_t;
    } else if dl.shadow_params.w != 0.0 {
        spec_weight = 0.0;
    }
    if s.ks > 0.0 && spec_weight > 0.0 {
        let sin_s = sqrt(s2);
        var spec = vec3f(0.0);
        let taps = tap_count(s.fp);
        for (var j = 0u; j < taps; j = j + 1u) {
            let nj = tap_normal(s.n, s.fp, j);
            let n_v = clamp(dot(nj, s.v), 1e-4, 1.0);
            let ab = dfg(n_v, s.m_part, s.model);
            let inv = ltc_inverse(n_v, s.m_part, s.model);
            let i = ltc_disc(inv, s.model, nj, s.v, s.m_part, c, dl.direction.w, sin_s, ab.x + ab.y);
            spec = spec + (s.f0 * ab.x + vec3f(ab.y)) * i;
        }
        col = col + s.ks * s.ms * spec * (spec_weight / f32(taps)) * dl.radiance.xyz;
    }
    return vis * col;
}

// The share of the split sum's reflections of the disc-like lights (shadow_params.w = 2:
// their specular in the map, a uniform disc standing for them) that their discs take at
// roughness m: 0 where the lobe is narrower than DISC_SHARE_LOW × a disc's angular radius
// (the map holds the source's true image), 1 from DISC_SHARE_HIGH × (the lobe blurs it
// into a disc), smoothstep between; the smallest over those lights; with FIS, whose
// samples follow the map's image more closely, from DISC_SHARE_FIS_LOW to _HIGH. 0 without
// the cubes without the lights.
fn disc_share(m: f32) -> f32 {
    if g.without_lights_layer == 0u {
        return 0.0;
    }
    let fis = FIS_SPECULAR && g.specular_samples > 0u;
    let lo = select(DISC_SHARE_LOW, DISC_SHARE_FIS_LOW, fis);
    let hi = select(DISC_SHARE_HIGH, DISC_SHARE_FIS_HIGH, fis);
    var t = 1.0;
    var found = false;
    for (var i = 0u; i < g.distant_count; i = i + 1u) {
        let dl = g.distant[i];
        if dl.shadow_params.w == 2.0 {
            let sigma = asin(sqrt(clamp(dl.radiance.w, 0.0, 1.0)));
            t = min(t, smoothstep(lo, hi, m / max(sigma, 1e-6)));
            found = true;
        }
    }
    return select(0.0, t, found);
}
