// render/environment.wgsl — environment lookups: the lat-long sky, the prefiltered cube, the
// DFG table, SH irradiance. Rust port: shade/environment.rs. Part of the render module,
// assembled in order by shaders.rs.

fn sky_texel(x: i32, y: i32) -> vec3f {
    let w = i32(g.latlong_width);
    let h = i32(g.latlong_height);
    // Callers pass x in [−1, w] (a bilinear pair around φ ∈ [0, 2π]): one period of
    // wrap by selects, not integer division (scalarised on CPU drivers); the clamp only
    // guards against non-finite directions.
    var xx = select(x, x + w, x < 0);
    xx = clamp(select(xx, xx - w, xx >= w), 0, w - 1);
    let yy = clamp(y, 0, h - 1);
    return textureLoad(sky, vec2i(xx, yy), 0).xyz;
}

// atan of x ∈ [0, 1]: reduced to |a| ≤ tan(π/8) by atan x = π/4 + atan((x−1)/(x+1)),
// then the Taylor series to a^15 (truncation ≤ tan(π/8)^17/17 ≈ 2e-8 rad). GPU atan2 and
// acos are allowed errors of many ulp; this one is the same on the GPU and in shade.rs.
fn atan_unit(x: f32) -> f32 {
    // Written without branches (selects): the same values, one evaluation on drivers that
    // run both sides of a branch (llvmpipe).
    let reduce = x > 0.41421356;
    let a = select(x, (x - 1.0) / (x + 1.0), reduce);
    let off = select(0.0, PI * 0.25, reduce);
    let a2 = a * a;
    let p = ((((((((-1.0 / 15.0) * a2 + 1.0 / 13.0) * a2 - 1.0 / 11.0) * a2 + 1.0 / 9.0) * a2 - 1.0 / 7.0) * a2 + 1.0 / 5.0) * a2 - 1.0 / 3.0) * a2 + 1.0);
    return off + a * p;
}

// atan2 from atan_unit of min(|x|, |y|) / max(|x|, |y|), one evaluation (selects).
fn atan2_precise(y: f32, x: f32) -> f32 {
    let ax = abs(x);
    let ay = abs(y);
    let steep = ay > ax;
    let t = atan_unit(select(ay / ax, ax / ay, steep));
    var r = select(t, PI * 0.5 - t, steep);
    r = select(r, PI - r, x < 0.0);
    r = select(r, -r, y < 0.0);
    return select(r, 0.0, ax == 0.0 && ay == 0.0);
}

// The full-resolution lat-long map, bilinear between texel centres (periodic in u,
// clamped in v), rows at v = (j + 0.5)/H (centre) or j/(H − 1) (poles).
fn env_radiance(world_dir: vec3f) -> vec3f {
    let d = normalize_f(to_map(world_dir));
    let w = f32(g.latlong_width);
    let h = f32(g.latlong_height);
    let theta = atan2_precise(sqrt(d.x * d.x + d.z * d.z), d.y);
    var phi = atan2_precise(d.x, -d.z);
    if phi < 0.0 {
        phi = phi + 2.0 * PI;
    }
    let x = phi / (2.0 * PI) * w - 0.5;
    var y: f32;
    if g.latlong_rows == 0u {
        y = theta / PI * h - 0.5;
    } else {
        y = theta / PI * (h - 1.0);
    }
    let x0 = floor(x);
    let y0 = floor(y);
    let fx = x - x0;
    let fy = y - y0;
    let xi = i32(x0);
    let yi = i32(y0);
    let top = mix(sky_texel(xi, yi), sky_texel(xi + 1, yi), fx);
    let bot = mix(sky_texel(xi, yi + 1), sky_texel(xi + 1, yi + 1), fx);
    return mix(top, bot, fy);
}

// Texel (i, j) of `face` at `level` (faces of size n); a texel outside the face is taken
// from the face its centre's direction falls on (seamless filtering across edges).
fn cube_texel(face: i32, i: i32, j: i32, n: i32, level: i32, base: i32) -> vec3f {
    // The texel is chosen by selects and loaded once: drivers that run both sides of a
    // branch (llvmpipe) would otherwise load twice.
    let inside = i >= 0 && i < n && j >= 0 && j < n;
    let nf = f32(n);
    let a = 2.0 * (f32(i) + 0.5) / nf - 1.0;
    let b = 2.0 * (f32(j) + 0.5) / nf - 1.0;
    let q = face_st(face_point(u32(face), a, b));
    let ii = select(clamp(i32(floor(q.s * nf)), 0, n - 1), i, inside);
    let jj = select(clamp(i32(floor(q.t * nf)), 0, n - 1), j, inside);
    let ff = select(q.face, face, inside);
    // The level's place in the face's atlas (one texture level; uniforms::cube_atlas_rows).
    let ox = select(i32(g.cube_size), 0, level == 0);
    let oy = i32(g.spec_level_y[level / 4][level % 4]);
    return textureLoad(spec_cube, vec2i(ox + ii, oy + jj), base + ff, 0).xyz;
}

fn cube_bilinear(d: vec3f, level: i32, base: i32) -> vec3f {
    let n = max(1, i32(g.cube_size) >> u32(level));
    let q = face_st(d);
    let x = q.s * f32(n) - 0.5;
    let y = q.t * f32(n) - 0.5;
    let x0 = floor(x);
    let y0 = floor(y);
    let fx = x - x0;
    let fy = y - y0;
    let xi = i32(x0);
    let yi = i32(y0);
    let top = mix(cube_texel(q.face, xi, yi, n, level, base), cube_texel(q.face, xi + 1, yi, n, level, base), fx);
    let bot = mix(cube_texel(q.face, xi, yi + 1, n, level, base), cube_texel(q.face, xi + 1, yi + 1, n, level, base), fx);
    return mix(top, bot, fy);
}

// Prefiltered radiance for roughness r (level k holds r = k/(levels − 1)), trilinear.
// The level of roughness r on the texel-matched ladder (glint_core::ibl::RoughnessLadder,
// the exact inverse of the bake's): level 0 the mirror map, level k ≥ 1 of L holds
// r = 2^(k − (L−1)); below r₁ = 2^(2−L) the lookup blends the mirror map and level 1.
fn specular_lod(r: f32) -> f32 {
    let last = f32(g.specular_levels - 1u);
    if g.specular_levels <= 1u {
        return 0.0;
    }
    let r1 = exp2(1.0 - last);
    if r <= r1 {
        return max(r, 0.0) / r1;
    }
    return clamp(last + log2(r), 0.0, last);
}

// The lobe's dominant direction for the prefiltered lookup (Lagarde & de Rousiers 2014,
// "Moving Frostbite to PBR", listing 22): between n and the mirror direction r, towards n
// as the roughness a grows; the split sum's n = v = r lobe otherwise points rough
// reflections at grazing angles straight at what is behind the object.
fn dominant_direction(n: vec3f, r: vec3f, a: f32) -> vec3f {
    let s = clamp(1.0 - a, 0.0, 1.0);
    let f = s * (sqrt(s) + a);
    return normalize_f(n + f * (r - n));
}

fn prefiltered(world_dir: vec3f, r: f32, base: i32) -> vec3f {
    let d = to_map(world_dir);
    let lod = specular_lod(r);
    let l0 = floor(lod);
    let t = lod - l0;
    let a = cube_bilinear(d, i32(l0), base);
    if t == 0.0 {
        return a;
    }
    return mix(a, cube_bilinear(d, i32(l0) + 1, base), t);
}

// DFG table (A, B, E_ss) at (μ = n·v, r): texel (i, j) holds μ = i/(N−1), r = j/(N−1).
fn dfg(mu: f32, r: f32, model: u32) -> vec3f {
    let n = i32(g.dfg_size);
    let last = f32(n - 1);
    let x = clamp(mu, 0.0, 1.0) * last;
    let y = clamp(r, 0.0, 1.0) * last;
    let x0 = min(i32(floor(x)), n - 2);
    let y0 = min(i32(floor(y)), n - 2);
    let fx = x - f32(x0);
    let fy = y - f32(y0);
    let layer = i32(model);
    let top = mix(textureLoad(dfg_lut, vec2i(x0, y0), layer, 0).xyz, textureLoad(dfg_lut, vec2i(x0 + 1, y0), layer, 0).xyz, fx);
    let bot = mix(textureLoad(dfg_lut, vec2i(x0, y0 + 1), layer, 0).xyz, textureLoad(dfg_lut, vec2i(x0 + 1, y0 + 1), layer, 0).xyz, fx);
    return mix(top, bot, fy);
}

// Σ_lm c_lm P̄_lm(d): the SH sum with the normalisation folded into c.
fn sh_sum_irr(d: vec3f, order: u32) -> vec3f {
    if IRRADIANCE_ORDER_2 || order == 2u {
        // The same sum unrolled for the paper's 9 coefficients (P̄ of the recurrence).
        let c = g.sh_irr;
        return c[0].xyz + c[1].xyz * d.y + c[2].xyz * d.z + c[3].xyz * d.x
            + c[4].xyz * (6.0 * d.x * d.y) + c[5].xyz * (3.0 * d.z * d.y)
            + c[6].xyz * (1.5 * d.z * d.z - 0.5) + c[7].xyz * (3.0 * d.z * d.x)
            + c[8].xyz * (3.0 * (d.x * d.x - d.y * d.y));
    }
    var y: array<f32, 81>;
    sh_unnormalised(d, order, &y);
    var acc = vec3f(0.0);
    for (var i = 0u; i < (order + 1u) * (order + 1u); i = i + 1u) {
        acc = acc + g.sh_irr[i].xyz * y[i];
    }
    return acc;
}
