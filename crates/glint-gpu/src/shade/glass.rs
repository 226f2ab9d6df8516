//! render/glass.wgsl in Rust — smooth glass spheres: Fresnel reflection and the exact path through both interfaces.

use super::*;

impl Shader<'_> {
    pub(super) fn glass_sphere(&self, p: Vec3, d: Vec3, c: Vec3, radius: f32, ior: f32) -> Vec3 {
        let n = (p - c) / radius;
        let cos_i = -d.dot(n);
        let f = fresnel_dielectric(cos_i, ior);
        let mut color = f * self.env_radiance(reflect(d, n));
        let mut t_dir = refract(d, n, 1.0 / ior);
        let mut q = p;
        let mut thr = 1.0 - f;
        for _ in 0..self.g.glass_bounces {
            let t = -2.0 * (q - c).dot(t_dir);
            q += t * t_dir;
            let n_in = (q - c) / radius;
            let cos_t = t_dir.dot(n_in);
            let f2 = fresnel_dielectric(cos_t, 1.0 / ior);
            let out = refract(t_dir, -n_in, ior);
            if f2 < 1.0 {
                color += thr * (1.0 - f2) * self.env_radiance(out);
            }
            thr *= f2;
            t_dir = reflect(t_dir, -n_in);
        }
        color
    }
}
