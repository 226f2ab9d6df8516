//! render/self_rays.wgsl in Rust — the radiance reflection rays bring back from the object's own mesh (mesh_bvh.rs; docs/realtime.md).

use super::*;

impl Shader<'_> {
    /// render/self_rays.wgsl's `self_rays`: reflection rays against the mesh itself, one
    /// per footprint tap from `p` (offset along the geometric normal), in the dominant
    /// direction of lobe `m_part` about each tap's normal; the number that hit and the sum
    /// of the radiance they bring back.
    pub(super) fn self_rays(
        &self,
        obj: &ObjectU,
        rays: &ObjectRays,
        at: ViewHit,
        fp: &Footprint,
        m_part: f32,
    ) -> (f32, Vec3) {
        let ViewHit { p, n, d } = at;
        let mut hits = 0.0f32;
        let mut lit = Vec3::ZERO;
        let o = p + fp.ng * (SELF_RAY_OFFSET * obj.sphere[3]);
        for j in 0..fp.taps() {
            let nj = fp.tap_normal(n, j);
            let r = dominant_direction(nj, reflect(d, nj), m_part);
            if r.dot(fp.ng) > 0.0 {
                if let Some(h) = rays.bvh.trace(o, r, 0.0) {
                    hits += 1.0;
                    lit += self.self_hit_radiance(obj, rays, h, r, m_part);
                }
            }
        }
        (hits, lit)
    }

    /// render/self_rays.wgsl's `self_hit_radiance`: the radiance the object's mesh sends from
    /// `hit` (of [`Bvh::trace`]) back along −d, seen through a ray lobe of roughness
    /// `m_ray` (the hit's lobe widened by it, docs/realtime.md "Ray-traced self
    /// reflections").
    pub fn self_hit_radiance(
        &self,
        obj: &ObjectU,
        rays: &ObjectRays,
        hit: (f32, f32, f32, u32),
        d: Vec3,
        m_ray: f32,
    ) -> Vec3 {
        let g = self.g;
        let (t_hit, b1, b2, tri) = hit;
        let [i0, i1, i2] = rays.bvh.triangle(tri);
        let (p0, n0) = rays.bvh.vertex(i0);
        let (p1, n1) = rays.bvh.vertex(i1);
        let (p2, n2) = rays.bvh.vertex(i2);
        let b0 = 1.0 - b1 - b2;
        let p = b0 * p0 + b1 * p1 + b2 * p2;
        let mut n = normalize(b0 * n0 + b1 * n1 + b2 * n2);
        let mut kappa = (edge_curvature(p0, p1, n0, n1)
            + edge_curvature(p1, p2, n1, n2)
            + edge_curvature(p2, p0, n2, n0))
            / 3.0;
        if n.dot(d) > 0.0 {
            n = -n;
            kappa = -kappa;
        }
        let spread = m_ray * (1.0 + 2.0 * kappa * t_hit).abs();
        let m = (obj.m * obj.m + spread * spread).sqrt();
        let nc = ((g.prt_order + 1) * (g.prt_order + 1)) as usize;
        let t = rays.transfer;
        let mut e = Vec3::ZERO;
        for i in 0..nc {
            let ti = b0 * t[i0 as usize * nc + i]
                + b1 * t[i1 as usize * nc + i]
                + b2 * t[i2 as usize * nc + i];
            e += ti * v3(g.sh_rad[i]);
        }
        if let Some(b) = rays.bounce.filter(|_| obj.bounce_offset > 0) {
            let at = |v: u32| &b[v as usize * nc * 3..(v as usize + 1) * nc * 3];
            e += b0 * super::mesh::bounce_irradiance(g, at(i0), nc)
                + b1 * super::mesh::bounce_irradiance(g, at(i1), nc)
                + b2 * super::mesh::bounce_irradiance(g, at(i2), nc);
        }
        let v = -d;
        let n_v = n.dot(v).clamp(1e-4, 1.0);
        let (kd, ks) = material_weights(obj, obj.material);
        let model = obj.model;
        let f0 = v3(obj.f0);
        let mut color = kd * v3(g.ambient);
        let mut ms = Vec3::ONE;
        if g.flags & FLAG_DIFFUSE != 0 {
            color += kd / PI * e.max(Vec3::ZERO);
        }
        if ks > 0.0 && g.flags & FLAG_SPECULAR != 0 {
            let ab = self.dfg(n_v, obj.m, model);
            if g.flags & FLAG_MULTISCATTER != 0 {
                ms = multiscatter(f0, ab);
            }
            let r = dominant_direction(n, reflect(d, n), m);
            color += ks
                * (self.prefiltered(r, m, obj.layer_base as i32)
                    * (f0 * ab.x + Vec3::splat(ab.y))
                    * ms);
        }
        let fp = Footprint {
            ng: n,
            ..Footprint::NONE
        };
        self.add_lights(
            color,
            &Surface {
                p,
                n,
                d,
                v: -d,
                kd,
                ks,
                f0,
                model,
                m_part: m,
                ms,
                fp,
                disc_t: 0.0,
            },
        )
    }
}

/// What render/self_rays.wgsl's reflection rays read from an object's storage buffer: the
/// per-vertex transfer (coefficients of the renderer's PRT order) and the packed BVH.
pub struct ObjectRays<'a> {
    /// The transfer, vertex-major.
    pub transfer: &'a [f32],
    /// The coloured bounce transfer (glint_scene::prt::Bounce's data), where bound.
    pub bounce: Option<&'a [f32]>,
    /// The mesh's packed BVH.
    pub bvh: &'a Bvh,
}

/// render/self_rays.wgsl's `edge_curvature`: the signed curvature along the edge a → b with vertex
/// normals na, nb, dot(Δn, Δp)/|Δp|² (1/R on a sphere of radius R seen from outside).
pub(super) fn edge_curvature(a: Vec3, b: Vec3, na: Vec3, nb: Vec3) -> f32 {
    let e = b - a;
    let l2 = e.dot(e);
    if l2 <= 0.0 {
        return 0.0;
    }
    (nb - na).dot(e) / l2
}
