// render/glass.wgsl — smooth glass spheres: Fresnel reflection and the exact path through both
// interfaces. Rust port: shade/glass.rs. Part of the render module, assembled in order by
// shaders.rs.

// Smooth glass sphere (centre c, radius r) hit at p from direction d: Fresnel reflection
// plus the exact refracted path through both interfaces; inside a sphere every internal
// hit has the same angle, so each internal bounce k adds (1−F)² F^k L(out_k).
fn glass_sphere(p: vec3f, d: vec3f, c: vec3f, radius: f32, ior: f32) -> vec3f {
    let n = (p - c) / radius;
    let cos_i = -dot(d, n);
    let f = fresnel_dielectric(cos_i, ior);
    var color = f * env_radiance(reflect_f(d, n));
    var t_dir = refract_f(d, n, 1.0 / ior);
    var q = p;
    var thr = 1.0 - f;
    for (var k = 0u; k < g.glass_bounces; k = k + 1u) {
        let t = -2.0 * dot(q - c, t_dir);
        q = q + t * t_dir;
        let n_in = (q - c) / radius;
        let cos_t = dot(t_dir, n_in);
        let f2 = fresnel_dielectric(cos_t, 1.0 / ior);
        let out = refract_f(t_dir, -n_in, ior);
        if f2 < 1.0 {
            color = color + thr * (1.0 - f2) * env_radiance(out);
        }
        thr = thr * f2;
        t_dir = reflect_f(t_dir, -n_in);
    }
    return color;
}
