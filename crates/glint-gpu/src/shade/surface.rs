//! render/surface.wgsl in Rust — the surface shading: ambient, diffuse (SH or PRT), split-sum or FIS specular, point and distant lights.

use super::*;

impl Shader<'_> {
    /// render/surface.wgsl's `shade` for spheres and meshes (mesh glass is not ported): `vertex`
    /// holds the interpolated PRT terms of a mesh with a transfer (`has_prt`), unused
    /// otherwise; `fp` the pixel's footprint of normals ([`Footprint::NONE`] for spheres);
    /// `rays` the object's data for its reflection rays (meshes with a bound BVH).
    #[allow(clippy::too_many_arguments)]
    pub fn shade_surface(
        &self,
        obj: &ObjectU,
        p: Vec3,
        n: Vec3,
        d: Vec3,
        vertex: MeshVertex,
        fp: &Footprint,
        rays: Option<&ObjectRays>,
    ) -> Vec3 {
        let MeshVertex {
            e_prt,
            spec_vis,
            self_lit,
        } = vertex;
        let kind = obj.material;
        let model = obj.model;
        if kind == material_kind::DIELECTRIC {
            return self.glass_sphere(p, d, v3(obj.sphere), obj.sphere[3], obj.ior);
        }
        let v = -d;
        let n_v = n.dot(v).clamp(1e-4, 1.0);
        let (kd, ks) = material_weights(obj, kind);
        let m = (obj.m * obj.m + fp.m2).sqrt();
        let (m_fis, m_part) = if fp.sampled {
            (
                obj.m,
                (obj.m * obj.m + fp.m2 / FOOTPRINT_TAPS.len() as f32).sqrt(),
            )
        } else {
            (m, m)
        };
        let f0 = v3(obj.f0);
        let g = self.g;
        let mut color = kd * v3(g.ambient);
        let mut ms = Vec3::ONE;
        if g.flags & FLAG_DIFFUSE != 0 {
            if obj.has_prt == 1 {
                color += kd / PI * e_prt.max(Vec3::ZERO);
            } else {
                color += kd * self.sh_sum_irr(n, g.sh_order).max(Vec3::ZERO);
            }
        }
        if ks > 0.0 && g.flags & FLAG_SPECULAR != 0 {
            let ab = self.dfg(n_v, m, model);
            let spec = if g.specular_samples == 0 {
                let r = dominant_direction(n, reflect(d, n), m);
                let pre = self.prefiltered(r, m, obj.layer_base as i32);
                pre * (f0 * ab.x + Vec3::splat(ab.y))
            } else {
                self.fis_specular(n, v, m_fis, m, fp, model, f0, obj.layer_base as i32)
            };
            if g.flags & FLAG_MULTISCATTER != 0 {
                ms = multiscatter(f0, ab);
            }
            let spec = if obj.has_prt == 1 && g.flags & FLAG_SPECULAR_OCCLUSION != 0 {
                let rays_on = obj.rays_offset > 0
                    && reflection_rays_traced(
                        g.flags & FLAG_REFLECTION_RAYS != 0,
                        g.specular_samples,
                        obj.m,
                    );
                if let Some(rays) = rays.filter(|_| rays_on && spec_vis < SELF_RAY_GATE) {
                    // Reflection rays against the mesh itself, one per footprint tap.
                    let taps = fp.taps();
                    let mut hits = 0.0f32;
                    let mut lit = Vec3::ZERO;
                    let o = p + fp.ng * (SELF_RAY_OFFSET * obj.sphere[3]);
                    for j in 0..taps {
                        let nj = fp.tap_normal(n, j);
                        let r = dominant_direction(nj, reflect(d, nj), m_part);
                        if r.dot(fp.ng) > 0.0 {
                            if let Some(h) = rays.bvh.trace(o, r, 0.0) {
                                hits += 1.0;
                                lit += self.self_hit_radiance(obj, rays, h, r, m_part);
                            }
                        }
                    }
                    let tf = taps as f32;
                    spec * (1.0 - hits / tf) + (lit / tf) * (f0 * ab.x + Vec3::splat(ab.y))
                } else if obj.self_offset > 0 {
                    // The occluded share sees the object itself: its baked radiance.
                    spec * spec_vis + self_lit * (f0 * ab.x + Vec3::splat(ab.y))
                } else {
                    // Without it, the object lit by the environment and reflecting it
                    // with its own albedo.
                    let rho = (ks * f0 + kd).min(Vec3::ONE);
                    spec * (spec_vis + (1.0 - spec_vis) * rho)
                }
            } else {
                spec
            };
            color += ks * (spec * ms);
        }
        self.add_lights(color, p, n, d, kd, ks, m_part, fp, f0, model, ms)
    }

    /// render/surface.wgsl's `add_lights`: `color` plus each distant light (its Lambert and
    /// specular parts as the diffuse and specular flags allow), then the point lights.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn add_lights(
        &self,
        color: Vec3,
        p: Vec3,
        n: Vec3,
        d: Vec3,
        kd: Vec3,
        ks: f32,
        m_part: f32,
        fp: &Footprint,
        f0: Vec3,
        model: u32,
        ms: Vec3,
    ) -> Vec3 {
        let g = self.g;
        let v = -d;
        let kd_l = if g.flags & FLAG_DIFFUSE != 0 {
            kd
        } else {
            Vec3::ZERO
        };
        let ks_l = if g.flags & FLAG_SPECULAR != 0 {
            ks
        } else {
            0.0
        };
        let mut color = color;
        for i in 0..g.distant_count as usize {
            color += self.distant_light(i, n, d, v, kd_l, ks_l, m_part, fp, f0, model, ms);
        }
        color + self.point_lights(p, n, v, kd, ks, m_part, fp, f0, model)
    }

    /// render/surface.wgsl's `point_lights`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn point_lights(
        &self,
        p: Vec3,
        n: Vec3,
        v: Vec3,
        kd: Vec3,
        ks: f32,
        m_part: f32,
        fp: &Footprint,
        f0: Vec3,
        model: u32,
    ) -> Vec3 {
        let g = self.g;
        let mut color = Vec3::ZERO;
        for i in 0..g.light_count as usize {
            let lp = v3(g.lights[i].position) - p;
            let r2 = lp.dot(lp);
            if r2 <= 0.0 {
                continue;
            }
            let l = lp / r2.sqrt();
            let n_l = n.dot(l);
            if n_l <= 0.0 {
                continue;
            }
            let mut f = kd / PI;
            if ks > 0.0 {
                let taps = fp.taps();
                let mut spec = Vec3::ZERO;
                for j in 0..taps {
                    let nj = fp.tap_normal(n, j);
                    let nj_l = nj.dot(l);
                    if nj_l > 0.0 {
                        let nj_v = nj.dot(v).clamp(1e-4, 1.0);
                        let h = normalize(l + v);
                        let n_h = nj.dot(h);
                        let v_h = v.dot(h).max(1e-6);
                        spec += schlick(f0, v_h)
                            * (distribution(model, n_h, m_part)
                                * visibility(model, n_h, nj_v, nj_l, v_h, m_part)
                                * (nj_l / n_l));
                    }
                }
                f += ks * spec / taps as f32;
            }
            color += f * n_l * v3(g.lights[i].intensity) / r2;
        }
        color
    }
}
