//! render/scene_rays.wgsl in Rust — reflection rays between objects: a hit on another object
//! shaded with that object's real-time shading (the traversal: [`crate::scene_bvh`];
//! docs/realtime.md, "Light between objects").

use super::self_rays::edge_curvature;
use super::*;
use crate::scene_bvh::{SceneBvh, SceneHit};
use crate::uniforms::SHAPE_SPHERE;

impl Shader<'_> {
    /// render/scene_rays.wgsl's `scene_rays_on` as the pipeline specialises it
    /// (renderer/pipelines.rs, `FrameFeatures::scene_rays`): a structure bound with more
    /// than one object, the flag on, and `obj` a tracing object.
    pub(super) fn scene_rays_on(&self, obj: &ObjectU) -> bool {
        self.scene.is_some()
            && self.g.flags & FLAG_SCENE_RAYS != 0
            && self.g.scene_objects > 1
            && crate::renderer::traces_scene_rays(obj)
    }

    /// render/scene_rays.wgsl's `scene_ray`: where the frame traces rays between objects
    /// and `m` is at most SCENE_RAY_MAX_M, the reflection ray against the scene's objects
    /// but `obj` itself (`ObjectU::scene_index`) from `p` (offset along `ng`) in
    /// the dominant direction of lobe `m` about `n`: the radiance it brings back and
    /// whether it hit (1 or 0).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn scene_ray(
        &self,
        obj: &ObjectU,
        p: Vec3,
        n: Vec3,
        ng: Vec3,
        d: Vec3,
        m: f32,
    ) -> (Vec3, f32) {
        // Only where the frame traces them and the lobe is glossy enough.
        let Some(scene) = self
            .scene
            .filter(|_| self.scene_rays_on(obj) && m <= crate::uniforms::SCENE_RAY_MAX_M)
        else {
            return (Vec3::ZERO, 0.0);
        };
        let r = dominant_direction(n, reflect(d, n), m);
        if r.dot(ng) <= 0.0 {
            return (Vec3::ZERO, 0.0);
        }
        let o = p + ng * (SELF_RAY_OFFSET * obj.sphere[3]);
        match scene.trace(o, r, 0.0, obj.scene_index) {
            Some(h) => (self.scene_hit_radiance(scene, h, o, r, m), 1.0),
            None => (Vec3::ZERO, 0.0),
        }
    }

    /// render/scene_rays.wgsl's `scene_hit_share`: the share of a lobe of roughness `m`
    /// that sees its scene ray's hit, for an object whose PRT visibility finds the share
    /// `spec_vis` of the lobe unoccluded — g + (1 − g)(1 − spec_vis), with g = exp(−(L+1)(L+2)
    /// m²) the lobe's first band beyond the transfer's order L.
    pub(super) fn scene_hit_share(&self, m: f32, spec_vis: f32) -> f32 {
        let l = self.g.prt_order as f32 + 1.0;
        let g = (-l * (l + 1.0) * m * m).exp();
        g + (1.0 - g) * (1.0 - spec_vis)
    }

    /// render/scene_rays.wgsl's `scene_hit_radiance`: the radiance the object of hit `h`
    /// (of [`SceneBvh::trace`] from `o` along `d`) sends back along −d, seen through a ray
    /// lobe of roughness `m_ray`.
    pub fn scene_hit_radiance(
        &self,
        scene: &SceneBvh,
        h: SceneHit,
        o: Vec3,
        d: Vec3,
        m_ray: f32,
    ) -> Vec3 {
        let g = self.g;
        let mut r = scene.record(h.object);
        let mut p = o + h.t * d;
        let centre = Vec3::new(r.sphere[0], r.sphere[1], r.sphere[2]);
        let nc = ((g.prt_order + 1) * (g.prt_order + 1)) as usize;
        let mut e = Vec3::ZERO;
        let (mut n, mut kappa);
        if r.shape == SHAPE_SPHERE {
            n = normalize(p - centre);
            kappa = 1.0 / r.sphere[3];
            if r.material == material_kind::DIELECTRIC {
                return self.glass_through(p, d, centre, r.sphere[3], r.ior);
            }
            if r.transfer > 0 {
                // Its grid transfer at the hit's normal.
                let grid = glint_scene::prt::SPHERE_GRID_POINTS;
                let w = &scene.words;
                let t = &w[r.transfer as usize..r.transfer as usize + grid * nc];
                let b = (r.bounce > 0)
                    .then(|| &w[r.bounce as usize..r.bounce as usize + grid * nc * 3]);
                e = self.grid_irradiance(t, b, n);
            }
        } else {
            if r.material == material_kind::DIELECTRIC {
                return self.env_radiance(d);
            }
            let [i0, i1, i2] = scene.triangle(r.blas, h.tri);
            let (q0, n0) = scene.vertex(r.blas, i0);
            let (q1, n1) = scene.vertex(r.blas, i1);
            let (q2, n2) = scene.vertex(r.blas, i2);
            let b0 = 1.0 - h.b1 - h.b2;
            p = b0 * q0 + h.b1 * q1 + h.b2 * q2;
            n = normalize(b0 * n0 + h.b1 * n1 + h.b2 * n2);
            kappa = (edge_curvature(q0, q1, n0, n1)
                + edge_curvature(q1, q2, n1, n2)
                + edge_curvature(q2, q0, n2, n0))
                / 3.0;
            if r.vertex_material > 0 {
                // A textured glTF material: its values at the hit from its vertices'.
                let w = &scene.words;
                let vm = |v: u32, k: usize| w[r.vertex_material as usize + 5 * v as usize + k];
                let at = |k: usize| b0 * vm(i0, k) + h.b1 * vm(i1, k) + h.b2 * vm(i2, k);
                let base = Vec3::new(at(0), at(1), at(2));
                let (metal, rough) = (at(3), at(4));
                r.kd = base * (1.0 - metal);
                r.ks = 1.0;
                r.f0 = Vec3::splat(0.04) + (base - Vec3::splat(0.04)) * metal;
                r.m = rough * rough;
            }
            if r.transfer > 0 {
                let w = &scene.words;
                let t = |v: u32, i: usize| w[r.transfer as usize + v as usize * nc + i];
                for i in 0..nc {
                    let ti = b0 * t(i0, i) + h.b1 * t(i1, i) + h.b2 * t(i2, i);
                    e += ti * v3(g.sh_rad[i]);
                }
                if r.bounce > 0 {
                    let at = |v: u32| {
                        let s = r.bounce as usize + v as usize * nc * 3;
                        &w[s..s + nc * 3]
                    };
                    e += b0 * super::mesh::bounce_irradiance(g, at(i0), nc)
                        + h.b1 * super::mesh::bounce_irradiance(g, at(i1), nc)
                        + h.b2 * super::mesh::bounce_irradiance(g, at(i2), nc);
                }
            }
        }
        if n.dot(d) > 0.0 {
            n = -n;
            kappa = -kappa;
        }
        let (kd, ks) = material_weights_of(r.material, r.kd, r.ks);
        let spread = m_ray * (1.0 + 2.0 * kappa * h.t).abs();
        let m = (r.m * r.m + spread * spread).sqrt();
        let v = -d;
        let n_v = n.dot(v).clamp(1e-4, 1.0);
        let mut color = kd * v3(g.ambient);
        if g.flags & FLAG_DIFFUSE != 0 {
            if r.transfer > 0 {
                color += kd / PI * e.max(Vec3::ZERO);
            } else {
                let mut irr = self.sh_sum_irr(n, g.sh_order);
                if r.shape == SHAPE_SPHERE {
                    irr += v3(g.sphere_ground) * (0.5 * (1.0 - n.y));
                }
                color += kd * irr.max(Vec3::ZERO);
            }
        }
        let mut ms = Vec3::ONE;
        if ks > 0.0 && g.flags & FLAG_SPECULAR != 0 {
            let ab = self.dfg(n_v, r.m, r.model);
            if g.flags & FLAG_MULTISCATTER != 0 {
                ms = multiscatter(r.f0, ab);
            }
            let rr = dominant_direction(n, reflect(d, n), m);
            color += ks
                * (self.prefiltered(rr, m, r.layer_base as i32)
                    * (r.f0 * ab.x + Vec3::splat(ab.y))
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
                v,
                kd,
                ks,
                f0: r.f0,
                model: r.model,
                m_part: m,
                ms,
                fp,
                disc_t: 0.0,
            },
        )
    }
}
