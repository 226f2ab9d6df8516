// render/glass.wgsl — smooth glass spheres: Fresnel reflection and the exact path through both
// interfaces. Rust port: shade/glass.rs. Part of the render module, assembled in order by
// shaders.rs.

// The pixel (x, y) whose camera ray passes through p: camera_ray's inverse.
fn pixel_of(p: vec3f) -> vec2f {
    let c = g.cam;
    let rel = p - c.origin.xyz;
    let aspect = c.params.w / c.params.z;
    var sx: f32;
    var sy: f32;
    if c.params.x < 0.5 {
        sx = dot(rel, c.right.xyz) / c.params.y;
        sy = dot(rel, c.up.xyz) / (c.params.y * aspect);
    } else {
        let zc = dot(rel, c.forward.xyz);
        sx = dot(rel, c.right.xyz) / (zc * c.params.y);
        sy = dot(rel, c.up.xyz) / (zc * c.params.y * aspect);
    }
    return vec2f((sx + 1.0) * 0.5 * c.params.z, (1.0 - sy) * 0.5 * c.params.w);
}

// Where ray r enters the sphere (c, radius): the nearer positive hit, −1 without one.
fn sphere_entry(r: Ray, c: vec3f, radius: f32) -> f32 {
    let oc = r.o - c;
    let b = dot(oc, r.d);
    let disc = b * b - (dot(oc, oc) - radius * radius);
    if disc < 0.0 {
        return -1.0;
    }
    let t = -b - sqrt(disc);
    return select(-1.0, t, t > 0.0);
}

// The solid angle (sr) of the pixel's footprint in direction e0, from the directions ex
// and ey of the rays through the next pixels right and down (the parallelogram they span;
// 0, a point lookup, where a neighbour left the path).
fn footprint_solid_angle(e0: vec3f, ex: vec3f, ey: vec3f, valid: bool) -> f32 {
    if !valid || dot(ex, ex) == 0.0 || dot(ey, ey) == 0.0 {
        return 0.0;
    }
    let a = ex - e0;
    let b = ey - e0;
    let c = vec3f(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
    return sqrt(dot(c, c));
}

// The environment seen along e averaged over a footprint of omega sr, for one shading
// sample per pixel: up to a texel of the prefiltered cube's mirror level, the
// full-resolution map (lights included); from two texels, the map blurred by a kernel of
// per-axis variance omega/4 (half a pixel's spacing as its standard deviation, the
// narrowest Gaussian whose samples at pixel spacing sum to its energy: a Riemann sum of
// relative error 2e^(−π²/2) ≈ 1.4%): the prefiltered cube at the Beckmann m of that
// variance (2m² = omega/4: m = √(omega/8)), plus each compact extracted light (not in
// that cube) as the energy-exact Gaussian of variance (omega + sin²σ)/4; linearly
// blended in between.
fn glass_lookup(e: vec3f, omega: f32, base: i32) -> vec3f {
    let texel = 1.5707964 / f32(g.cube_size);
    let w = clamp(omega / (texel * texel) - 1.0, 0.0, 1.0);
    if w == 0.0 {
        return env_radiance(e);
    }
    var col = prefiltered(e, sqrt(omega / 8.0), base);
    if DISTANT_LIGHTS {
        for (var i = 0u; i < g.distant_count; i = i + 1u) {
            let dl = g.distant[i];
            if dl.shadow_params.w == 0.0 {
                let s2 = dl.radiance.w;
                let v = 0.25 * (omega + s2);
                let th2 = max(2.0 * (1.0 - dot(e, dl.direction.xyz)), 0.0);
                col = col + (0.5 * s2 / v) * exp(-th2 / (2.0 * v)) * dl.radiance.xyz;
            }
        }
    }
    if w < 1.0 {
        return mix(env_radiance(e), col, w);
    }
    return col;
}

// What a ray leaving the glass at o along e brings back over a footprint of omega sr:
// where `trace` and the frame traces rays between objects, the other object it hits,
// shaded (scene_hit_radiance, its lobe widened by the footprint's m = √(omega/8)); else,
// and where it hits none, the environment (glass_lookup).
fn glass_lookup_scene(o: vec3f, e: vec3f, omega: f32, base: i32, trace: bool) -> vec3f {
    if trace && scene_rays_on() {
        let h = trace_scene(o, e, obj.scene_index);
        if h.t > 0.0 {
            return scene_hit_radiance(h, o, e, sqrt(omega / 8.0));
        }
    }
    return glass_lookup(e, omega, base);
}

// A glass sphere seen by a ray between objects (centre c, radius r, hit at p from d):
// glass_sphere's paths with point lookups of the environment (no footprint, no rays
// beyond: one level of glass in glass).
fn glass_through(p: vec3f, d: vec3f, c: vec3f, radius: f32, ior: f32) -> vec3f {
    let n = (p - c) / radius;
    let f = fresnel_dielectric(-dot(d, n), ior);
    var color = f * env_radiance(reflect_f(d, n));
    var t_dir = refract_f(d, n, 1.0 / ior);
    var q = p;
    var thr = 1.0 - f;
    for (var k = 0u; k < g.glass_bounces; k = k + 1u) {
        q = q + (-2.0 * dot(q - c, t_dir)) * t_dir;
        let n_in = (q - c) / radius;
        let f2 = fresnel_dielectric(dot(t_dir, n_in), 1.0 / ior);
        if f2 < 1.0 {
            color = color + thr * (1.0 - f2) * env_radiance(refract_f(t_dir, -n_in, ior));
        }
        thr = thr * f2;
        t_dir = reflect_f(t_dir, -n_in);
    }
    return color;
}

// Smooth glass sphere (centre c, radius r) hit at p from direction d: Fresnel reflection
// plus the exact refracted path through both interfaces; inside a sphere every internal
// hit has the same angle, so each internal bounce k adds (1−F)² F^k L(out_k). Each
// lookup is filtered over the pixel's footprint (`glass_lookup`): the rays through the
// next pixels right and down follow the same path (ray differentials by finite
// differences), so a sun's image through the ball keeps its energy however small it is.
// With rays between objects, the reflected ray and the first exit (most of the light
// through: (1 − F)²) show the other objects they hit (glass_lookup_scene); the later
// exits keep the environment.
fn glass_sphere(p: vec3f, d: vec3f, c: vec3f, radius: f32, ior: f32, base: i32) -> vec3f {
    // The next pixel right (left where that one misses the ball) and down (up).
    let pix = pixel_of(p);
    var rx = camera_ray(pix.x + 1.0, pix.y);
    var hx = sphere_entry(rx, c, radius);
    if hx <= 0.0 {
        rx = camera_ray(pix.x - 1.0, pix.y);
        hx = sphere_entry(rx, c, radius);
    }
    var ry = camera_ray(pix.x, pix.y + 1.0);
    var hy = sphere_entry(ry, c, radius);
    if hy <= 0.0 {
        ry = camera_ray(pix.x, pix.y - 1.0);
        hy = sphere_entry(ry, c, radius);
    }
    let valid = hx > 0.0 && hy > 0.0;
    var qx = rx.o + max(hx, 0.0) * rx.d;
    var qy = ry.o + max(hy, 0.0) * ry.d;
    let n = (p - c) / radius;
    let nx = (qx - c) / radius;
    let ny = (qy - c) / radius;
    let cos_i = -dot(d, n);
    let f = fresnel_dielectric(cos_i, ior);
    let e0 = reflect_f(d, n);
    var color = f * glass_lookup_scene(p, e0, footprint_solid_angle(e0, reflect_f(rx.d, nx), reflect_f(ry.d, ny), valid), base, true);
    var t_dir = refract_f(d, n, 1.0 / ior);
    var tx = refract_f(rx.d, nx, 1.0 / ior);
    var ty = refract_f(ry.d, ny, 1.0 / ior);
    var q = p;
    var thr = 1.0 - f;
    for (var k = 0u; k < g.glass_bounces; k = k + 1u) {
        let t = -2.0 * dot(q - c, t_dir);
        q = q + t * t_dir;
        qx = qx + (-2.0 * dot(qx - c, tx)) * tx;
        qy = qy + (-2.0 * dot(qy - c, ty)) * ty;
        let n_in = (q - c) / radius;
        let nx_in = (qx - c) / radius;
        let ny_in = (qy - c) / radius;
        let cos_t = dot(t_dir, n_in);
        let f2 = fresnel_dielectric(cos_t, 1.0 / ior);
        let out = refract_f(t_dir, -n_in, ior);
        if f2 < 1.0 {
            // Exits that carry under 1% of the pixel's light read the map unfiltered.
            let weight = thr * (1.0 - f2);
            let omega = footprint_solid_angle(out, refract_f(tx, -nx_in, ior), refract_f(ty, -ny_in, ior), valid && weight >= 0.01);
            color = color + weight * glass_lookup_scene(q, out, omega, base, k == 0u);
        }
        thr = thr * f2;
        t_dir = reflect_f(t_dir, -n_in);
        tx = reflect_f(tx, -nx_in);
        ty = reflect_f(ty, -ny_in);
    }
    return color;
}
