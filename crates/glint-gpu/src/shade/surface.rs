//! render/surface.wgsl in Rust — the surface shading: ambient, diffuse (SH or PRT), split-sum or FIS specular, point and distant lights.

use super::*;

/// Where the view ray meets a surface: point `p`, unit normal `n` facing the viewer, and
/// the ray's direction `d` (render/surface.wgsl's `shade` takes them as its first three
/// arguments).
#[derive(Clone, Copy, Debug)]
pub struct ViewHit {
    /// The point, world space.
    pub p: Vec3,
    /// Unit shading normal, facing the viewer.
    pub n: Vec3,
    /// Direction of the view ray arriving at `p`.
    pub d: Vec3,
}

impl Shader<'_> {
    /// render/surface.wgsl's `shade` for spheres and meshes (mesh glass is not ported): `vertex`
    /// holds the interpolated PRT terms of a mesh with a transfer (`has_prt`), unused
    /// otherwise; `fp` the pixel's footprint of normals ([`Footprint::NONE`] for spheres);
    /// `rays` the object's data for its reflection rays (meshes with a bound BVH).
    pub fn shade_surface(
        &self,
        obj: &ObjectU,
        at: ViewHit,
        vertex: MeshVertex,
        fp: &Footprint,
        rays: Option<&ObjectRays>,
    ) -> Vec3 {
        let ViewHit { p, n, d } = at;
        let MeshVertex {
            e_prt,
            spec_vis,
            self_lit,
        } = vertex;
        let kind = obj.material;
        let model = obj.model;
        if kind == material_kind::DIELECTRIC {
            return self.glass_sphere(obj, p, d);
        }
        let v = -d;
        let (kd, ks) = material_weights(obj, kind);
        // A sphere's footprint is sampled by its lights only (sphere_footprint).
        let fp_env = if obj.shape == crate::uniforms::SHAPE_SPHERE {
            Footprint {
                ng: fp.ng,
                ..Footprint::NONE
            }
        } else {
            *fp
        };
        let lobe = lobe_widths(obj.m, &fp_env);
        let m_part = lobe[2];
        let m_lights = lobe_widths(obj.m, fp)[2];
        let f0 = v3(obj.f0);
        let g = self.g;
        let mut color = self.environment_diffuse(obj, kd, n, e_prt);
        let mut ms = Vec3::ONE;
        let mut surface = Surface {
            p,
            n,
            d,
            v,
            kd,
            ks,
            f0,
            model,
            m_part,
            ms,
            fp: fp_env,
            disc_t: self.disc_share(lobe[0]),
        };
        if ks > 0.0 && g.flags & FLAG_SPECULAR != 0 {
            let (spec, ab, m_s) = self.environment_specular(obj, &surface, lobe);
            ms = m_s;
            // A ray against the other objects (render/surface.wgsl).
            let (lit, hit) = self.scene_ray(obj, p, n, fp.ng, d, lobe[0]);
            let mut share = hit;
            let spec = if obj.has_prt == 1 && g.flags & FLAG_SPECULAR_OCCLUSION != 0 {
                let rays_on = obj.rays_offset > 0
                    && reflection_rays_traced(
                        g.flags & FLAG_REFLECTION_RAYS != 0,
                        g.specular_samples,
                        obj.m,
                    );
                let self_rays_here = rays.filter(|_| rays_on && spec_vis < SELF_RAY_GATE);
                if hit > 0.0 && self_rays_here.is_none() {
                    // The hit seen by the lobe's share the visibility finds occluded.
                    share = self.scene_hit_share(lobe[0], spec_vis);
                    spec
                } else if let Some(rays) = self_rays_here {
                    let (hits, lit) = self.self_rays(obj, rays, at, fp, m_part);
                    let tf = fp.taps() as f32;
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
            let spec = spec * (1.0 - share) + share * lit * (f0 * ab.x + Vec3::splat(ab.y));
            color += ks * (spec * ms);
        }
        surface.ms = ms;
        surface.fp = *fp;
        surface.m_part = m_lights;
        self.add_lights(color, &surface)
    }

    /// render/surface.wgsl's `environment_diffuse`: the ambient term and, where the diffuse
    /// flag is on, the PRT transfer's or the SH irradiance's diffuse light of albedo `kd`.
    pub(super) fn environment_diffuse(
        &self,
        obj: &ObjectU,
        kd: Vec3,
        n: Vec3,
        e_prt: Vec3,
    ) -> Vec3 {
        let g = self.g;
        let mut color = kd * v3(g.ambient);
        if g.flags & FLAG_DIFFUSE != 0 {
            if obj.has_prt == 1 {
                color += kd / PI * e_prt.max(Vec3::ZERO);
            } else {
                let mut e = self.sh_sum_irr(n, g.sh_order);
                if obj.shape == crate::uniforms::SHAPE_SPHERE {
                    // The ground in place of the map's lower half (Frame::sphere_ground).
                    e += v3(g.sphere_ground) * (0.5 * (1.0 - n.y));
                }
                color += kd * e.max(Vec3::ZERO);
            }
        }
        color
    }

    /// render/surface.wgsl's `environment_specular`: the split sum or FIS at `s` with the
    /// lobe widths `lobe` ([`lobe_widths`]), its DFG terms and the multiple-scattering
    /// compensation factor: (spec, ab, ms).
    pub(super) fn environment_specular(
        &self,
        obj: &ObjectU,
        s: &Surface,
        lobe: [f32; 3],
    ) -> (Vec3, Vec3, Vec3) {
        let g = self.g;
        let m = lobe[0];
        let n_v = s.n.dot(s.v).clamp(1e-4, 1.0);
        let ab = self.dfg(n_v, m, s.model);
        let spec = if g.specular_samples == 0 {
            let r = dominant_direction(s.n, reflect(s.d, s.n), m);
            let m_look = m * lerp(n_v.sqrt(), 1.0, smoothstep(0.5, 1.0, m));
            let mut pre = self.prefiltered(r, m_look, obj.layer_base as i32);
            if s.disc_t > 0.0 {
                let base = g.without_lights_layer as i32 + obj.layer_base as i32;
                pre = mix(pre, self.prefiltered(r, m_look, base), s.disc_t);
            }
            pre * (s.f0 * ab.x + Vec3::splat(ab.y))
        } else {
            self.fis_specular(s, lobe[1], m, obj.layer_base as i32)
        };
        let ms = if g.flags & FLAG_MULTISCATTER != 0 {
            multiscatter(s.f0, ab)
        } else {
            Vec3::ONE
        };
        (spec, ab, ms)
    }

    /// render/surface.wgsl's `add_lights`: `color` plus each distant light (its Lambert and
    /// specular parts as the diffuse and specular flags allow), then the point lights.
    pub(super) fn add_lights(&self, color: Vec3, s: &Surface) -> Vec3 {
        let g = self.g;
        // The distant lights' parts as the diffuse and specular flags allow.
        let mut lit = *s;
        if g.flags & FLAG_DIFFUSE == 0 {
            lit.kd = Vec3::ZERO;
        }
        if g.flags & FLAG_SPECULAR == 0 {
            lit.ks = 0.0;
        }
        let mut color = color;
        for i in 0..g.distant_count as usize {
            color += self.distant_light(i, &lit);
        }
        color + self.point_lights(s)
    }

    /// render/surface.wgsl's `point_lights`.
    pub(super) fn point_lights(&self, s: &Surface) -> Vec3 {
        let g = self.g;
        let mut color = Vec3::ZERO;
        for i in 0..g.light_count as usize {
            let lp = v3(g.lights[i].position) - s.p;
            let r2 = lp.dot(lp);
            if r2 <= 0.0 {
                continue;
            }
            let l = lp / r2.sqrt();
            let n_l = s.n.dot(l);
            if n_l <= 0.0 {
                continue;
            }
            let mut f = s.kd / PI;
            if s.ks > 0.0 {
                let taps = s.fp.taps();
                let mut spec = Vec3::ZERO;
                for j in 0..taps {
                    let nj = s.fp.tap_normal(s.n, j);
                    let nj_l = nj.dot(l);
                    if nj_l > 0.0 {
                        let (v_h, dv) = microfacet_dv(s.model, nj, l, s.v, nj_l, s.m_part);
                        spec += schlick(s.f0, v_h) * (dv * (nj_l / n_l));
                    }
                }
                f += s.ks * spec / taps as f32;
            }
            color +=
                f * n_l * v3(g.lights[i].intensity) * light_attenuation(&g.lights[i], l, r2) / r2;
        }
        color
    }
}

/// render/surface.wgsl's `light_attenuation`: the spot's cone and the range's window of
/// light `li` towards a point in direction −l at squared distance r2.
fn light_attenuation(li: &crate::uniforms::LightU, l: Vec3, r2: f32) -> f32 {
    let a = (v3(li.spot).dot(-l) * li.cone[0] + li.cone[1]).clamp(0.0, 1.0);
    let window = if li.spot[3] > 0.0 {
        let q = r2 / (li.spot[3] * li.spot[3]);
        (1.0 - q * q).clamp(0.0, 1.0)
    } else {
        1.0
    };
    a * a * window
}

/// render/surface.wgsl's `lobe_widths`: roughness `m` widened by the whole footprint, what
/// FIS samples, and each light tap's share.
pub(super) fn lobe_widths(m: f32, fp: &Footprint) -> [f32; 3] {
    let wide = (m * m + fp.m2).sqrt();
    if fp.sampled {
        [
            wide,
            m,
            (m * m + fp.m2 / FOOTPRINT_TAPS.len() as f32).sqrt(),
        ]
    } else {
        [wide; 3]
    }
}

/// WGSL's scalar `mix`.
fn lerp(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
}
