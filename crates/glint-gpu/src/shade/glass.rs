//! render/glass.wgsl in Rust — smooth glass spheres: Fresnel reflection and the exact path
//! through both interfaces, each lookup filtered over the pixel's footprint.

use super::*;

/// `footprint_solid_angle`.
fn footprint_solid_angle(e0: Vec3, ex: Vec3, ey: Vec3, valid: bool) -> f32 {
    if !valid || ex.dot(ex) == 0.0 || ey.dot(ey) == 0.0 {
        return 0.0;
    }
    let a = ex - e0;
    let b = ey - e0;
    let c = Vec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    );
    c.dot(c).sqrt()
}

/// `sphere_entry`.
fn sphere_entry(r: Ray, c: Vec3, radius: f32) -> f32 {
    let oc = r.o - c;
    let b = oc.dot(r.d);
    let disc = b * b - (oc.dot(oc) - radius * radius);
    if disc < 0.0 {
        return -1.0;
    }
    let t = -b - disc.sqrt();
    if t > 0.0 {
        t
    } else {
        -1.0
    }
}

impl Shader<'_> {
    /// `pixel_of`.
    fn pixel_of(&self, p: Vec3) -> (f32, f32) {
        let c = &self.g.cam;
        let rel = p - v3(c.origin);
        let aspect = c.params[3] / c.params[2];
        let (sx, sy) = if c.params[0] < 0.5 {
            (
                rel.dot(v3(c.right)) / c.params[1],
                rel.dot(v3(c.up)) / (c.params[1] * aspect),
            )
        } else {
            let zc = rel.dot(v3(c.forward));
            (
                rel.dot(v3(c.right)) / (zc * c.params[1]),
                rel.dot(v3(c.up)) / (zc * c.params[1] * aspect),
            )
        };
        (
            (sx + 1.0) * 0.5 * c.params[2],
            (1.0 - sy) * 0.5 * c.params[3],
        )
    }

    /// `glass_lookup`.
    fn glass_lookup(&self, e: Vec3, omega: f32, base: i32) -> Vec3 {
        let g = self.g;
        let texel = 1.5707964 / g.cube_size as f32;
        let w = (omega / (texel * texel) - 1.0).clamp(0.0, 1.0);
        if w == 0.0 {
            return self.env_radiance(e);
        }
        let mut col = self.prefiltered(e, (omega / 8.0).sqrt(), base);
        for i in 0..g.distant_count as usize {
            let dl = &g.distant[i];
            if dl.shadow_params[3] == 0.0 {
                let s2 = dl.radiance[3];
                let v = 0.25 * (omega + s2);
                let th2 = (2.0 * (1.0 - e.dot(v3(dl.direction)))).max(0.0);
                col += (0.5 * s2 / v) * (-th2 / (2.0 * v)).exp() * v3(dl.radiance);
            }
        }
        if w < 1.0 {
            return mix(self.env_radiance(e), col, w);
        }
        col
    }

    /// render/glass.wgsl's `glass_lookup_scene`: the other object the ray from `o` along
    /// `e` hits where `trace` and the frame traces rays between objects for `obj`, else
    /// the environment over the footprint.
    fn glass_lookup_scene(
        &self,
        obj: &ObjectU,
        o: Vec3,
        e: Vec3,
        omega: f32,
        base: i32,
        trace: bool,
    ) -> Vec3 {
        if let Some(scene) = self.scene.filter(|_| trace && self.scene_rays_on(obj)) {
            if let Some(h) = scene.trace(o, e, 0.0, obj.scene_index) {
                return self.scene_hit_radiance(scene, h, o, e, (omega / 8.0).sqrt());
            }
        }
        self.glass_lookup(e, omega, base)
    }

    /// render/glass.wgsl's `glass_through`: a glass sphere seen by a ray between objects,
    /// with point lookups of the environment.
    pub(super) fn glass_through(&self, p: Vec3, d: Vec3, c: Vec3, radius: f32, ior: f32) -> Vec3 {
        let n = (p - c) / radius;
        let f = fresnel_dielectric(-d.dot(n), ior);
        let mut color = f * self.env_radiance(reflect(d, n));
        let mut t_dir = refract(d, n, 1.0 / ior);
        let mut q = p;
        let mut thr = 1.0 - f;
        for _ in 0..self.g.glass_bounces {
            q += (-2.0 * (q - c).dot(t_dir)) * t_dir;
            let n_in = (q - c) / radius;
            let f2 = fresnel_dielectric(t_dir.dot(n_in), 1.0 / ior);
            if f2 < 1.0 {
                color += thr * (1.0 - f2) * self.env_radiance(refract(t_dir, -n_in, ior));
            }
            thr *= f2;
            t_dir = reflect(t_dir, -n_in);
        }
        color
    }

    /// `glass_sphere` of object `obj` (its sphere, IOR and prefiltered cube).
    pub(super) fn glass_sphere(&self, obj: &ObjectU, p: Vec3, d: Vec3) -> Vec3 {
        let (c, radius, ior, base) = (
            v3(obj.sphere),
            obj.sphere[3],
            obj.ior,
            obj.layer_base as i32,
        );
        // The next pixel right (left where that one misses the ball) and down (up).
        let (px, py) = self.pixel_of(p);
        let mut rx = self.camera_ray(px + 1.0, py);
        let mut hx = sphere_entry(rx, c, radius);
        if hx <= 0.0 {
            rx = self.camera_ray(px - 1.0, py);
            hx = sphere_entry(rx, c, radius);
        }
        let mut ry = self.camera_ray(px, py + 1.0);
        let mut hy = sphere_entry(ry, c, radius);
        if hy <= 0.0 {
            ry = self.camera_ray(px, py - 1.0);
            hy = sphere_entry(ry, c, radius);
        }
        let valid = hx > 0.0 && hy > 0.0;
        let mut qx = rx.o + hx.max(0.0) * rx.d;
        let mut qy = ry.o + hy.max(0.0) * ry.d;
        let n = (p - c) / radius;
        let nx = (qx - c) / radius;
        let ny = (qy - c) / radius;
        let cos_i = -d.dot(n);
        let f = fresnel_dielectric(cos_i, ior);
        let e0 = reflect(d, n);
        let omega = footprint_solid_angle(e0, reflect(rx.d, nx), reflect(ry.d, ny), valid);
        let mut color = f * self.glass_lookup_scene(obj, p, e0, omega, base, true);
        let mut t_dir = refract(d, n, 1.0 / ior);
        let mut tx = refract(rx.d, nx, 1.0 / ior);
        let mut ty = refract(ry.d, ny, 1.0 / ior);
        let mut q = p;
        let mut thr = 1.0 - f;
        for k in 0..self.g.glass_bounces {
            let t = -2.0 * (q - c).dot(t_dir);
            q += t * t_dir;
            qx += (-2.0 * (qx - c).dot(tx)) * tx;
            qy += (-2.0 * (qy - c).dot(ty)) * ty;
            let n_in = (q - c) / radius;
            let nx_in = (qx - c) / radius;
            let ny_in = (qy - c) / radius;
            let cos_t = t_dir.dot(n_in);
            let f2 = fresnel_dielectric(cos_t, 1.0 / ior);
            let out = refract(t_dir, -n_in, ior);
            if f2 < 1.0 {
                // Exits that carry under 1% of the pixel's light read the map unfiltered.
                let weight = thr * (1.0 - f2);
                let omega = footprint_solid_angle(
                    out,
                    refract(tx, -nx_in, ior),
                    refract(ty, -ny_in, ior),
                    valid && weight >= 0.01,
                );
                color += weight * self.glass_lookup_scene(obj, q, out, omega, base, k == 0);
            }
            thr *= f2;
            t_dir = reflect(t_dir, -n_in);
            tx = reflect(tx, -nx_in);
            ty = reflect(ty, -ny_in);
        }
        color
    }
}
