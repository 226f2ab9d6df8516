// render/surface.wgsl — the surface shading: ambient, diffuse (SH or PRT), split-sum or FIS
// specular, point and distant lights. Rust port: shade/surface.rs. Part of the render module,
// assembled in order by shaders.rs.

// Radiance leaving point p (normal n, unit, facing the viewer) towards -d. `e_prt` is the
// PRT diffuse Σ T_i L_i, `spec_vis` the visible share of the specular lobe and `self_lit`
// the lobe's mean radiance from the object itself (transfer_specular) when obj.has_prt =
// 1; `fp` the pixel's footprint of normals (specular antialiasing; a sphere's is sampled by
// its lights only).
fn shade(p: vec3f, n_in: vec3f, d: vec3f, e_prt: vec3f, spec_vis: f32, self_lit: vec3f, fp: Footprint) -> vec3f {
    let kind = object_kind();
    let model = object_model();
    if kind == MATERIAL_DIELECTRIC {
        if obj.shape == SHAPE_SPHERE {
            return glass_sphere(p, d, obj.sphere.xyz, obj.sphere.w, obj.ior, i32(obj.layer_base));
        }
        // Mesh glass (approximation, docs/realtime.md): refraction at the surface, exit
        // through the object's bounding sphere.
        let n = n_in;
        let cos_i = clamp(-dot(d, n), 0.0, 1.0);
        let f = fresnel_dielectric(cos_i, obj.ior);
        var color = f * env_radiance(reflect_f(d, n));
        let t_dir = refract_f(d, n, 1.0 / obj.ior);
        let c = obj.sphere.xyz;
        let oc = p - c;
        let b = dot(oc, t_dir);
        let cc = dot(oc, oc) - obj.sphere.w * obj.sphere.w;
        let t = -b + sqrt(max(b * b - cc, 0.0));
        let q = p + t * t_dir;
        let n_out = normalize_f(q - c);
        let f2 = fresnel_dielectric(dot(t_dir, n_out), 1.0 / obj.ior);
        if f2 < 1.0 {
            color = color + (1.0 - f) * (1.0 - f2) * env_radiance(refract_f(t_dir, -n_out, obj.ior));
        }
        return color;
    }
    let n = n_in;
    let v = -d;
    let weights = material_weights(kind);
    let kd = weights.xyz;
    let ks = weights.w;
    // A sphere's footprint is sampled by its lights only (sphere_footprint): its
    // environment lookups stay at the pixel's centre.
    var fp_env = fp;
    if obj.shape == SHAPE_SPHERE {
        fp_env = Footprint(vec3f(0.0), vec3f(0.0), 0.0, false, fp.ng);
    }
    let lobe = lobe_widths(obj.m, fp_env);
    let m_part = lobe.z;
    let m_lights = lobe_widths(obj.m, fp).z;
    let disc_t = disc_share(lobe.x);
    let f0 = obj.f0.xyz;
    var color = environment_diffuse(kd, n, e_prt);
    // Multiple-scattering compensation factor of the specular terms.
    var ms = vec3f(1.0);
    if ks > 0.0 && (g.flags & FLAG_SPECULAR) != 0u {
        let es = environment_specular(Surface(p, n, d, v, kd, ks, f0, model, m_part, ms, fp_env, disc_t), lobe);
        let ab = es.ab;
        var spec = es.spec;
        ms = es.ms;
        // A ray against the other objects: where it hits, the lobe sees the hit's
        // radiance instead of the environment and its occlusion (docs/realtime.md, "Light
        // between objects").
        let traced = scene_ray(p, n, fp.ng, d, lobe.x);
        var share = traced.w;
        if object_has_prt() && (g.flags & FLAG_SPECULAR_OCCLUSION) != 0u {
            let self_rays_here = self_rays_on() && spec_vis < SELF_RAY_GATE;
            if traced.w > 0.0 && !self_rays_here {
                // The hit seen by the lobe's share the visibility finds occluded.
                share = scene_hit_share(lobe.x, spec_vis);
            } else if self_rays_here {
                // Reflection rays against the mesh itself, one per footprint tap, where
                // the SH visibility finds the lobe partly occluded: the share that hits
                // sees the hit's radiance.
                let traced = self_rays(p, n, d, fp, m_part);
                let tf = f32(tap_count(fp));
                spec = spec * (1.0 - traced.w / tf) + (traced.xyz / tf) * (f0 * ab.x + vec3f(ab.y));
            } else if obj.self_offset > 0u {
                // The occluded share sees the object itself: its baked radiance.
                spec = spec * spec_vis + self_lit * (f0 * ab.x + vec3f(ab.y));
            } else {
                // Without it, the object is taken as lit by the environment and
                // reflecting it with its own albedo (one more bounce).
                let rho = min(ks * f0 + kd, vec3f(1.0));
                spec = spec * (spec_vis + (1.0 - spec_vis) * rho);
            }
        }
        spec = spec * (1.0 - share) + share * traced.xyz * (f0 * ab.x + vec3f(ab.y));
        color = color + ks * (spec * ms);
    }
    return add_lights(color, Surface(p, n, d, v, kd, ks, f0, model, m_lights, ms, fp, disc_t));
}

// The lobe of roughness `m` widened by the footprint: (x) by the whole footprint, for the
// split sum, the DFG and the lights without sampling; (y) what FIS samples — the unwidened
// lobe at the footprint's normals where the footprint is sampled; (z) each light tap's
// share, a quarter of the footprint's spread where it is sampled.
fn lobe_widths(m: f32, fp: Footprint) -> vec3f {
    let wide = sqrt(m * m + fp.m2);
    if fp.sampled {
        return vec3f(wide, m, sqrt(m * m + fp.m2 / f32(FOOTPRINT_TAP_COUNT)));
    }
    return vec3f(wide, wide, wide);
}

// The ambient term and, where the diffuse flag is on, the diffuse light of albedo kd at
// normal n: the PRT transfer's e_prt where the object has one, else the SH irradiance.
fn environment_diffuse(kd: vec3f, n: vec3f, e_prt: vec3f) -> vec3f {
    var color = kd * g.ambient.xyz;
    if (g.flags & FLAG_DIFFUSE) != 0u {
        if object_has_prt() {
            color = color + kd / PI * max(e_prt, vec3f(0.0));
        } else {
            var e = sh_sum_irr(n, g.sh_order);
            if obj.shape == SHAPE_SPHERE {
                // The ground in place of the map's lower half (Frame::sphere_ground).
                e = e + g.sphere_ground.xyz * (0.5 * (1.0 - n.y));
            }
            color = color + kd * max(e, vec3f(0.0));
        }
    }
    return color;
}

// The environment's specular at surface s (its ms unused): the split sum with the lobe
// widened by the whole footprint, or FIS; with its DFG terms and the multiple-scattering
// compensation factor (1 where the flag is off).
struct EnvironmentSpecular {
    spec: vec3f,
    ab: vec3f,
    ms: vec3f,
}

fn environment_specular(s: Surface, lobe: vec3f) -> EnvironmentSpecular {
    let m = lobe.x;
    let n_v = clamp(dot(s.n, s.v), 1e-4, 1.0);
    let ab = dfg(n_v, m, s.model);
    var spec = vec3f(0.0);
    if !FIS_SPECULAR || g.specular_samples == 0u {
        // The split sum: one lookup with the lobe widened by the whole footprint.
        let r = dominant_direction(s.n, reflect_f(s.d, s.n), m);
        // The lookup's width: a lobe seen at θ_v is narrower across the plane of
        // incidence by cos θ_v (its in-plane width m), so the isotropic prefilter is read
        // at the geometric mean, m √(n·v) — the lobe's solid angle; rough lobes (m → 1),
        // cut by the horizon, keep m (docs/realtime.md, "Split sum at grazing angles").
        let m_look = m * mix(sqrt(n_v), 1.0, smoothstep(0.5, 1.0, m));
        var pre = prefiltered(r, m_look, i32(obj.layer_base));
        if s.disc_t > 0.0 {
            // The disc-like lights' share goes to their discs (distant_light): that much
            // of the map without them.
            let without = prefiltered(r, m_look, i32(g.without_lights_layer) + i32(obj.layer_base));
            pre = mix(pre, without, s.disc_t);
        }
        spec = pre * (s.f0 * ab.x + vec3f(ab.y));
    } else {
        spec = fis_specular(s, lobe.y, m, i32(obj.layer_base));
    }
    var ms = vec3f(1.0);
    if (g.flags & FLAG_MULTISCATTER) != 0u {
        ms = multiscatter(s.f0, ab);
    }
    return EnvironmentSpecular(spec, ab, ms);
}

// `color` plus the lights' radiance leaving p (normal n) towards v = −d: each extracted
// (distant) light's Lambert and specular parts as the diffuse and specular flags allow,
// then the point lights (`point_lights`).
fn add_lights(color_in: vec3f, s: Surface) -> vec3f {
    var color = color_in;
    // The distant lights' parts as the diffuse and specular flags allow.
    var lit = s;
    if (g.flags & FLAG_DIFFUSE) == 0u {
        lit.kd = vec3f(0.0);
    }
    if (g.flags & FLAG_SPECULAR) == 0u {
        lit.ks = 0.0;
    }
    if DISTANT_LIGHTS {
        for (var i = 0u; i < g.distant_count; i = i + 1u) {
            color = color + distant_light(i, lit);
        }
    }
    if !POINT_LIGHTS {
        return color;
    }
    return color + point_lights(s);
}

// KHR_lights_punctual's attenuation of light i towards a point in direction −l from it at
// squared distance r2, besides 1/r²: the spot's smooth cone, the range's window (1 for the
// paper's point lights: scale 0, offset 1, range 0).
fn light_attenuation(i: u32, l: vec3f, r2: f32) -> f32 {
    let li = g.lights[i];
    let a = clamp(dot(li.spot.xyz, -l) * li.cone.x + li.cone.y, 0.0, 1.0);
    var window = 1.0;
    if li.spot.w > 0.0 {
        let q = r2 / (li.spot.w * li.spot.w);
        window = clamp(1.0 - q * q, 0.0, 1.0);
    }
    return a * a * window;
}

// The point lights' radiance leaving p (normal n) towards v: Lambert with kd, the
// specular part with roughness m_part averaged over the footprint's taps (fp.sampled).
fn point_lights(s: Surface) -> vec3f {
    var color = vec3f(0.0);
    for (var i = 0u; i < g.light_count; i = i + 1u) {
        let lp = g.lights[i].position.xyz - s.p;
        let r2 = dot(lp, lp);
        if r2 <= 0.0 {
            continue;
        }
        let l = lp / sqrt(r2);
        let n_l = dot(s.n, l);
        if n_l <= 0.0 {
            continue;
        }
        var f = s.kd / PI;
        if s.ks > 0.0 {
            let taps = tap_count(s.fp);
            var spec = vec3f(0.0);
            for (var j = 0u; j < taps; j = j + 1u) {
                let nj = tap_normal(s.n, s.fp, j);
                let nj_l = dot(nj, l);
                if nj_l > 0.0 {
                    let dv = microfacet_dv(s.model, nj, l, s.v, nj_l, s.m_part);
                    spec = spec + schlick(s.f0, dv.x) * (dv.y * (nj_l / n_l));
                }
            }
            f = f + s.ks * spec / f32(taps);
        }
        var vis = 1.0;
        if (g.flags & FLAG_SHADOWS) != 0u && g.lights[i].cone.z >= 0.0 {
            vis = punctual_shadow(s.p, s.n, i);
        }
        color = color + f * n_l * g.lights[i].intensity.xyz * (vis * light_attenuation(i, l, r2)) / r2;
    }
    return color;
}

// Fraction of point light i visible from p (normal n): its cube of shadow maps (the face
// of rel's major axis), 3×3 percentage-closer filtering, the lookup offset along n by 1.5
// texels and a bias of 2 texels (a texel is 2·d/size wide at depth d).
fn punctual_shadow(p: vec3f, n: vec3f, i: u32) -> f32 {
    let li = g.lights[i];
    let range = li.cone.w;
    let texel = 2.0 * length(p - li.position.xyz) / PUNCTUAL_SHADOW_SIZE;
    let rel = p + n * (1.5 * texel) - li.position.xyz;
    let a = abs(rel);
    var face = 4u;
    if a.x >= a.y && a.x >= a.z {
        face = select(1u, 0u, rel.x > 0.0);
    } else if a.y >= a.z {
        face = select(3u, 2u, rel.y > 0.0);
    } else {
        face = select(5u, 4u, rel.z > 0.0);
    }
    let zc = dot(rel, CUBE_FORWARD[face]);
    if zc <= 0.0 || zc >= range {
        return 1.0;
    }
    let u = (dot(rel, CUBE_RIGHT[face]) / zc * 0.5 + 0.5) * PUNCTUAL_SHADOW_SIZE;
    let v = (0.5 - dot(rel, CUBE_UP[face]) / zc * 0.5) * PUNCTUAL_SHADOW_SIZE;
    let z = zc / range - 2.0 * texel / range;
    let layer = i32(li.cone.z) + i32(face);
    var lit = 0.0;
    for (var k = 0; k < 9; k = k + 1) {
        let o = vec2f(f32(k % 3 - 1), f32(k / 3 - 1));
        if shadow_depth(punctual_shadow_maps, layer, u + o.x, v + o.y, i32(PUNCTUAL_SHADOW_SIZE)) >= z {
            lit = lit + 1.0;
        }
    }
    return lit / 9.0;
}
