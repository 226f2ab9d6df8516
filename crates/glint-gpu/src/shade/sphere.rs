//! render/sphere.wgsl in Rust — analytic spheres: the ray cast, their shading and the CPU render of sphere scenes.

use super::*;

impl Shader<'_> {
    /// `shade` for spheres (no PRT; mesh glass is not ported).
    pub fn shade(&self, obj: &ObjectU, p: Vec3, n: Vec3, d: Vec3) -> Vec3 {
        self.shade_surface(
            obj,
            ViewHit { p, n, d },
            MeshVertex::NONE,
            &Footprint::NONE,
            None,
        )
    }

    /// render/sphere.wgsl's `sphere_normal_at`: the unit normal where the camera ray through
    /// pixel position `xy` meets `obj`, or `n` where it misses.
    fn sphere_normal_at(&self, obj: &ObjectU, xy: [f32; 2], n: Vec3) -> Vec3 {
        let r = self.camera_ray(xy[0], xy[1]);
        let t = hit_sphere(obj, r);
        if t <= 0.0 {
            return n;
        }
        normalize(r.o + t * r.d - v3(obj.sphere))
    }

    /// render/sphere.wgsl's `sphere_footprint`: the pixel's footprint of normals (central
    /// differences half a pixel either side), sampled by the sphere's lights.
    pub fn sphere_footprint(&self, obj: &ObjectU, xy: [f32; 2], n: Vec3) -> Footprint {
        if self.g.flags & FLAG_SPECULAR_AA == 0 {
            return Footprint {
                ng: n,
                ..Footprint::NONE
            };
        }
        let at = |dx: f32, dy: f32| self.sphere_normal_at(obj, [xy[0] + dx, xy[1] + dy], n);
        let dndx = at(0.5, 0.0) - at(-0.5, 0.0);
        let dndy = at(0.0, 0.5) - at(0.0, -0.5);
        Footprint::from_differences(self.g.flags, dndx, dndy, n)
    }

    /// The nearest sphere hit by the ray through pixel `i` (row-major): (distance, index).
    pub(super) fn nearest_sphere(
        &self,
        objects: &[ObjectU],
        i: usize,
    ) -> (Ray, Option<(f32, usize)>) {
        let w = self.g.cam.params[2] as usize;
        let (x, y) = ((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
        let ray = self.camera_ray(x, y);
        let mut best: Option<(f32, usize)> = None;
        for (k, o) in objects.iter().enumerate() {
            let t = hit_sphere(o, ray);
            if t > 0.0 && best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, k));
            }
        }
        (ray, best)
    }

    /// Per pixel centre, the index of the sphere seen there (None: the sky).
    pub fn sphere_ids(&self, objects: &[ObjectU]) -> Vec<Option<usize>> {
        let (w, h) = (self.g.cam.params[2] as usize, self.g.cam.params[3] as usize);
        (0..w * h)
            .map(|i| self.nearest_sphere(objects, i).1.map(|(_, k)| k))
            .collect()
    }

    /// render/sphere.wgsl's `sphere_grid_transfer`: the PRT diffuse of a sphere's grid
    /// transfer `t` (and coloured bounce `b`, read where `obj.bounce_offset` > 0) at unit
    /// normal `n`.
    pub fn sphere_grid_transfer(
        &self,
        obj: &ObjectU,
        t: &[f32],
        b: Option<&[f32]>,
        n: Vec3,
    ) -> Vec3 {
        self.grid_irradiance(t, b.filter(|_| obj.bounce_offset > 0), n)
    }

    /// The grid transfer `t` (and bounce `b`) blended at unit normal `n`: render/sphere.wgsl's
    /// `sphere_grid_corners` and the sums over them.
    pub(super) fn grid_irradiance(&self, t: &[f32], b: Option<&[f32]>, n: Vec3) -> Vec3 {
        use glint_scene::prt::{SPHERE_GRID_COLUMNS as COLS, SPHERE_GRID_ROWS as ROWS};
        let theta = n.y.clamp(-1.0, 1.0).acos();
        let mut phi = n.x.atan2(-n.z);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let fy = theta / PI * (ROWS - 1) as f32;
        let fx = phi / (2.0 * PI) * COLS as f32;
        let j0 = (fy.floor() as usize).min(ROWS - 2);
        let i0 = (fx.floor() as usize) % COLS;
        let ty = (fy - j0 as f32).clamp(0.0, 1.0);
        let tx = (fx - fx.floor()).clamp(0.0, 1.0);
        let i1 = (i0 + 1) % COLS;
        let k = [
            j0 * COLS + i0,
            j0 * COLS + i1,
            (j0 + 1) * COLS + i0,
            (j0 + 1) * COLS + i1,
        ];
        let w = [
            (1.0 - ty) * (1.0 - tx),
            (1.0 - ty) * tx,
            ty * (1.0 - tx),
            ty * tx,
        ];
        let g = self.g;
        let nc = ((g.prt_order + 1) * (g.prt_order + 1)) as usize;
        let mut e = Vec3::ZERO;
        for c in 0..4 {
            let mut ec = Vec3::ZERO;
            for i in 0..nc {
                ec += t[k[c] * nc + i] * v3(g.sh_rad[i]);
            }
            if let Some(b) = b {
                ec += super::mesh::bounce_irradiance(g, &b[k[c] * nc * 3..(k[c] + 1) * nc * 3], nc);
            }
            e += w[c] * ec;
        }
        e
    }

    /// Renders spheres over the skybox, one ray per pixel centre. Returns row-major RGB.
    pub fn render_spheres(&self, objects: &[ObjectU]) -> Vec<[f32; 3]> {
        self.render_spheres_with(objects, &[])
    }

    /// [`Shader::render_spheres`] with each sphere's grid transfer and coloured bounce
    /// where it has them (`transfers[k]`, read where its block's `has_prt` is 1).
    pub fn render_spheres_with(
        &self,
        objects: &[ObjectU],
        transfers: &[Option<SphereTransfer<'_>>],
    ) -> Vec<[f32; 3]> {
        let (w, h) = (self.g.cam.params[2] as usize, self.g.cam.params[3] as usize);
        (0..w * h)
            .into_par_iter()
            .map(|i| {
                let (ray, best) = self.nearest_sphere(objects, i);
                let c = match best {
                    Some((t, k)) => {
                        let o = &objects[k];
                        let p = ray.o + t * ray.d;
                        let n = normalize(p - v3(o.sphere));
                        let w = self.g.cam.params[2] as usize;
                        let xy = [(i % w) as f32 + 0.5, (i / w) as f32 + 0.5];
                        let fp = self.sphere_footprint(o, xy, n);
                        let mut vertex = MeshVertex::NONE;
                        if let Some(Some((tr, b))) = transfers.get(k).filter(|_| o.has_prt == 1) {
                            vertex.e_prt = self.sphere_grid_transfer(o, tr, *b, n);
                        }
                        self.shade_surface(o, ViewHit { p, n, d: ray.d }, vertex, &fp, None)
                    }
                    None if self.g.flags & FLAG_SKYBOX != 0 => self.env_radiance(ray.d),
                    None => Vec3::ZERO,
                };
                c.min(Vec3::splat(crate::uniforms::HDR_MAX)).to_array()
            })
            .collect()
    }
}

/// A sphere's grid transfer and coloured bounce (glint_scene::prt: the transfer's and the
/// bounce's coefficients), as [`Shader::render_spheres_with`] reads them.
pub type SphereTransfer<'a> = (&'a [f32], Option<&'a [f32]>);

/// `hit_sphere`.
pub fn hit_sphere(obj: &ObjectU, ray: Ray) -> f32 {
    let oc = ray.o - v3(obj.sphere);
    let b = oc.dot(ray.d);
    let r2 = obj.sphere[3] * obj.sphere[3];
    let f = oc - b * ray.d;
    let disc = r2 - f.dot(f);
    if disc < 0.0 {
        return -1.0;
    }
    let c = oc.dot(oc) - r2;
    let sb = if b < 0.0 { -1.0 } else { 1.0 };
    let q = -b - sb * disc.sqrt();
    let (mut t0, mut t1) = (c / q, q);
    if t0 > t1 {
        std::mem::swap(&mut t0, &mut t1);
    }
    if t0 > 0.0 {
        return t0;
    }
    if t1 > 0.0 {
        return t1;
    }
    -1.0
}
