//! The real-time shading of shaders/render/ in Rust (f32, same operations in the same
//! order), for scenes of analytic spheres: the reference the GPU render is tested against
//! (`cpu_gpu_agreement`), so that the BRDF and SH code cannot drift between the two.
//! It reads the same uniform blocks ([`crate::uniforms`]) and the same texel data as the
//! GPU upload ([`Textures`]). One sample per pixel at the pixel centre (the MSAA = 1 path).

use crate::environment::BakedEnvironment;
use crate::mesh_bvh::Bvh;
use crate::uniforms::{
    material_kind, reflection_rays_traced, Globals, ObjectU, FLAG_DIFFUSE, FLAG_MULTISCATTER,
    FLAG_REFLECTION_RAYS, FLAG_SKYBOX, FLAG_SPECULAR, FLAG_SPECULAR_AA, FLAG_SPECULAR_OCCLUSION,
    FOOTPRINT_MAX, FOOTPRINT_TAPS, FOOTPRINT_VARIANCE, SELF_LOBE_MIN, SELF_MEAN_BOUND,
    SELF_RAY_GATE, SELF_RAY_OFFSET,
};
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;

/// Texel data exactly as uploaded.
pub struct Textures {
    /// Lat-long map, row-major RGB.
    pub sky: Vec<[f32; 3]>,
    /// Lat-long width, texels.
    pub sky_w: usize,
    /// Lat-long height, texels.
    pub sky_h: usize,
    /// `cube[level][layer]` = face texels (6 layers per model).
    pub cube: Vec<Vec<Vec<[f32; 3]>>>,
    /// `dfg[model]` = N×N texels (A, B, E_ss).
    pub dfg: [Vec<[f32; 3]>; 2],
    /// Edge of each DFG table, texels.
    pub dfg_size: usize,
}

impl Textures {
    /// The data of `env` as the renderer uploads it.
    pub fn new(env: &BakedEnvironment) -> Textures {
        let levels = env.levels();
        let cube = (0..levels)
            .map(|k| {
                env.specular
                    .iter()
                    .flat_map(|(_, c)| c.levels[k].iter().map(|f| f.pixels.clone()))
                    .collect()
            })
            .collect();
        let dfg = [0, 1].map(|m| {
            env.dfg[m]
                .data
                .iter()
                .map(|e| [e[0] as f32, e[1] as f32, e[2] as f32])
                .collect()
        });
        Textures {
            sky: env.latlong.pixels.clone(),
            sky_w: env.latlong.width,
            sky_h: env.latlong.height,
            cube,
            dfg,
            dfg_size: env.dfg[0].size,
        }
    }
}

fn v3(a: [f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

fn t3(a: [f32; 3]) -> Vec3 {
    Vec3::from_array(a)
}

fn mix(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a * (1.0 - t) + b * t
}

/// `reflect_f`.
fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - (2.0 * n.dot(i)) * n
}

/// `normalize_f`.
fn normalize(v: Vec3) -> Vec3 {
    v / v.dot(v).sqrt()
}

/// `refract_f`.
fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
    let d = n.dot(i);
    let k = 1.0 - eta * eta * (1.0 - d * d);
    if k < 0.0 {
        Vec3::ZERO
    } else {
        eta * i - (eta * d + k.sqrt()) * n
    }
}

/// A camera ray.
#[derive(Clone, Copy)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (unit for perspective rays).
    pub d: Vec3,
}

/// The PRT terms render/mesh.wgsl's `vs_mesh` passes to the fragment (interpolated there).
#[derive(Clone, Copy, Debug)]
pub struct MeshVertex {
    /// The PRT diffuse Σ T_i L_i.
    pub e_prt: Vec3,
    /// The visible share of the specular lobe.
    pub spec_vis: f32,
    /// The lobe's mean radiance from the object itself (its self radiance).
    pub self_lit: Vec3,
}

impl MeshVertex {
    /// No PRT terms: nothing occluded.
    pub const NONE: MeshVertex = MeshVertex {
        e_prt: Vec3::ZERO,
        spec_vis: 1.0,
        self_lit: Vec3::ZERO,
    };

    /// The barycentric blend w₀a + w₁b + w₂c (what the rasteriser interpolates).
    pub fn blend(v: [MeshVertex; 3], w: [f32; 3]) -> MeshVertex {
        MeshVertex {
            e_prt: v[0].e_prt * w[0] + v[1].e_prt * w[1] + v[2].e_prt * w[2],
            spec_vis: v[0].spec_vis * w[0] + v[1].spec_vis * w[1] + v[2].spec_vis * w[2],
            self_lit: v[0].self_lit * w[0] + v[1].self_lit * w[1] + v[2].self_lit * w[2],
        }
    }
}

/// The shading context: uniforms and textures.
pub struct Shader<'a> {
    /// The uniforms.
    pub g: &'a Globals,
    /// The textures.
    pub tex: &'a Textures,
}

impl Shader<'_> {
    /// `camera_ray`.
    pub fn camera_ray(&self, x: f32, y: f32) -> Ray {
        let c = &self.g.cam;
        let sx = x / c.params[2] * 2.0 - 1.0;
        let sy = 1.0 - y / c.params[3] * 2.0;
        let aspect = c.params[3] / c.params[2];
        if c.params[0] < 0.5 {
            let o = v3(c.origin)
                + v3(c.right) * (sx * c.params[1])
                + v3(c.up) * (sy * c.params[1] * aspect);
            return Ray {
                o,
                d: v3(c.forward),
            };
        }
        let t = c.params[1];
        let d = v3(c.forward) + v3(c.right) * (sx * t) + v3(c.up) * (sy * t * aspect);
        Ray {
            o: v3(c.origin),
            d: normalize(d),
        }
    }

    fn to_map(&self, w: Vec3) -> Vec3 {
        let r = &self.g.env_rot;
        Vec3::new(v3(r[0]).dot(w), v3(r[1]).dot(w), v3(r[2]).dot(w))
    }

    fn sky_texel(&self, x: i32, y: i32) -> Vec3 {
        let (w, h) = (self.tex.sky_w as i32, self.tex.sky_h as i32);
        let xx = ((x % w) + w) % w;
        let yy = y.clamp(0, h - 1);
        t3(self.tex.sky[(yy * w + xx) as usize])
    }

    /// `env_radiance`.
    pub fn env_radiance(&self, world_dir: Vec3) -> Vec3 {
        let d = normalize(self.to_map(world_dir));
        let (w, h) = (self.g.latlong_width as f32, self.g.latlong_height as f32);
        let theta = atan2_precise((d.x * d.x + d.z * d.z).sqrt(), d.y);
        let mut phi = atan2_precise(d.x, -d.z);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let x = phi / (2.0 * PI) * w - 0.5;
        let y = if self.g.latlong_rows == 0 {
            theta / PI * h - 0.5
        } else {
            theta / PI * (h - 1.0)
        };
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i32, y0 as i32);
        let top = mix(self.sky_texel(xi, yi), self.sky_texel(xi + 1, yi), fx);
        let bot = mix(
            self.sky_texel(xi, yi + 1),
            self.sky_texel(xi + 1, yi + 1),
            fx,
        );
        mix(top, bot, fy)
    }

    fn cube_texel(&self, face: i32, i: i32, j: i32, n: i32, level: i32, base: i32) -> Vec3 {
        let data = &self.tex.cube[level as usize];
        if i >= 0 && i < n && j >= 0 && j < n {
            return t3(data[(base + face) as usize][(j * n + i) as usize]);
        }
        let nf = n as f32;
        let a = 2.0 * (i as f32 + 0.5) / nf - 1.0;
        let b = 2.0 * (j as f32 + 0.5) / nf - 1.0;
        let (qf, s, t) = face_st(face_point(face, a, b));
        let ii = ((s * nf).floor() as i32).clamp(0, n - 1);
        let jj = ((t * nf).floor() as i32).clamp(0, n - 1);
        t3(data[(base + qf) as usize][(jj * n + ii) as usize])
    }

    fn cube_bilinear(&self, d: Vec3, level: i32, base: i32) -> Vec3 {
        let n = ((self.g.cube_size as i32) >> level).max(1);
        let (f, s, t) = face_st(d);
        let x = s * n as f32 - 0.5;
        let y = t * n as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i32, y0 as i32);
        let top = mix(
            self.cube_texel(f, xi, yi, n, level, base),
            self.cube_texel(f, xi + 1, yi, n, level, base),
            fx,
        );
        let bot = mix(
            self.cube_texel(f, xi, yi + 1, n, level, base),
            self.cube_texel(f, xi + 1, yi + 1, n, level, base),
            fx,
        );
        mix(top, bot, fy)
    }

    /// `specular_lod`: the level of roughness `r` on the texel-matched ladder.
    pub fn specular_lod(&self, r: f32) -> f32 {
        let last = (self.g.specular_levels - 1) as f32;
        if self.g.specular_levels <= 1 {
            return 0.0;
        }
        let r1 = (1.0 - last).exp2();
        if r <= r1 {
            return r.max(0.0) / r1;
        }
        (last + r.log2()).clamp(0.0, last)
    }

    /// `prefiltered`.
    pub fn prefiltered(&self, world_dir: Vec3, r: f32, base: i32) -> Vec3 {
        let d = self.to_map(world_dir);
        let lod = self.specular_lod(r);
        let l0 = lod.floor();
        let t = lod - l0;
        let a = self.cube_bilinear(d, l0 as i32, base);
        if t == 0.0 {
            return a;
        }
        mix(a, self.cube_bilinear(d, l0 as i32 + 1, base), t)
    }

    /// `fis_specular`: filtered importance sampling of the specular BRDF, the samples
    /// drawn from the lobe of roughness `m` at the footprint's normals where `fp.sampled`,
    /// each read at the level of its density under the lobe of roughness `m_wide`.
    #[allow(clippy::too_many_arguments)]
    pub fn fis_specular(
        &self,
        n: Vec3,
        v: Vec3,
        m: f32,
        m_wide: f32,
        fp: &Footprint,
        model: u32,
        f0: Vec3,
        base: i32,
    ) -> Vec3 {
        let k = self.g.specular_samples;
        let kf = k as f32;
        let m2 = m * m;
        let mut acc = Vec3::ZERO;
        for i in 0..k {
            let ni = if fp.sampled {
                let o = [
                    radical_inverse_base(i, 3) - 0.5,
                    radical_inverse_base(i, 5) - 0.5,
                ];
                fp.normal_at(n, o)
            } else {
                n
            };
            let n_v = ni.dot(v).clamp(1e-4, 1.0);
            let up = if ni.z.abs() > 0.999 {
                Vec3::new(1.0, 0.0, 0.0)
            } else {
                Vec3::new(0.0, 0.0, 1.0)
            };
            let t = normalize(up.cross(ni));
            let b = ni.cross(t);
            let u1 = (i as f32 + 0.5) / kf;
            let u2 = i.reverse_bits() as f32 * 2.328_306_4e-10; // `radical_inverse`
            let tan2 = if model == 0 {
                -m2 * (1.0 - u1).ln()
            } else {
                m2 * u1 / (1.0 - u1)
            };
            let cos_t = 1.0 / (1.0 + tan2).sqrt();
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            let phi = 2.0 * PI * u2;
            let h = t * (sin_t * phi.cos()) + b * (sin_t * phi.sin()) + ni * cos_t;
            let v_h = v.dot(h);
            let l = (2.0 * v_h) * h - v;
            let n_l = ni.dot(l);
            if v_h > 0.0 && n_l > 0.0 {
                let c_w = n.dot(h).clamp(1e-4, 1.0);
                let pdf = distribution(model, c_w, m_wide) * c_w / (4.0 * v_h);
                let a_s = (1.0 / (kf * pdf * 4.0 * PI)).sqrt().clamp(0.0, 1.0);
                let w = 4.0 * visibility(model, cos_t, n_v, n_l, v_h, m) * v_h * n_l / cos_t;
                acc += self.prefiltered(l, a_s, base) * schlick(f0, v_h) * w;
            }
        }
        acc / kf
    }

    /// `dfg`.
    pub fn dfg(&self, mu: f32, r: f32, model: u32) -> Vec3 {
        let n = self.g.dfg_size as i32;
        let last = (n - 1) as f32;
        let x = mu.clamp(0.0, 1.0) * last;
        let y = r.clamp(0.0, 1.0) * last;
        let x0 = (x.floor() as i32).min(n - 2);
        let y0 = (y.floor() as i32).min(n - 2);
        let (fx, fy) = (x - x0 as f32, y - y0 as f32);
        let t = &self.tex.dfg[model as usize];
        let at = |i: i32, j: i32| t3(t[(j * n + i) as usize]);
        let top = mix(at(x0, y0), at(x0 + 1, y0), fx);
        let bot = mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), fx);
        mix(top, bot, fy)
    }

    /// `sh_sum_irr`.
    pub fn sh_sum_irr(&self, d: Vec3, order: u32) -> Vec3 {
        if order == 2 {
            let c = |i: usize| v3(self.g.sh_irr[i]);
            return c(0)
                + c(1) * d.y
                + c(2) * d.z
                + c(3) * d.x
                + c(4) * (6.0 * d.x * d.y)
                + c(5) * (3.0 * d.z * d.y)
                + c(6) * (1.5 * d.z * d.z - 0.5)
                + c(7) * (3.0 * d.z * d.x)
                + c(8) * (3.0 * (d.x * d.x - d.y * d.y));
        }
        let y = sh_unnormalised(d, order);
        let mut acc = Vec3::ZERO;
        for (i, yi) in y
            .iter()
            .enumerate()
            .take(((order + 1) * (order + 1)) as usize)
        {
            acc += v3(self.g.sh_irr[i]) * *yi;
        }
        acc
    }

    fn glass_sphere(&self, p: Vec3, d: Vec3, c: Vec3, radius: f32, ior: f32) -> Vec3 {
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

    /// render/distant_lights.wgsl's `distant_light` without the shadow lookup (the shadow maps are not
    /// ported: the agreement test runs with FLAG_SHADOWS off, and the shadows are
    /// checked against the path tracer instead).
    #[allow(clippy::too_many_arguments)]
    fn distant_light(
        &self,
        i: usize,
        n: Vec3,
        d: Vec3,
        v: Vec3,
        kd: Vec3,
        ks: f32,
        m_part: f32,
        fp: &Footprint,
        f0: Vec3,
        model: u32,
        ms: Vec3,
    ) -> Vec3 {
        let dl = &self.g.distant[i];
        let c = v3(dl.direction);
        let s2 = dl.radiance[3];
        let mut col = kd / PI * v3(dl.radiance) * cap_clamped_cosine(n.dot(c), s2);
        if ks > 0.0 {
            let sin_s = s2.sqrt();
            let m_wide = (m_part + 0.5 * sin_s).min(1.0);
            let norm = (m_part / m_wide) * (m_part / m_wide);
            let mut spec = Vec3::ZERO;
            let taps = fp.taps();
            for j in 0..taps {
                let nj = fp.tap_normal(n, j);
                let l = disc_representative(reflect(d, nj), c, dl.direction[3], sin_s);
                let n_l = nj.dot(l);
                if n_l > 0.0 {
                    let n_v = nj.dot(v).clamp(1e-4, 1.0);
                    let h = normalize(l + v);
                    let n_h = nj.dot(h);
                    let v_h = v.dot(h).max(1e-6);
                    let brdf = distribution(model, n_h, m_part)
                        * visibility(model, n_h, n_v, n_l, v_h, m_part)
                        * norm;
                    spec += schlick(f0, v_h) * (brdf * n_l);
                }
            }
            col += ks * ms * spec * (PI * s2 / taps as f32) * v3(dl.radiance);
        }
        col
    }

    /// `shade` for spheres (no PRT; mesh glass is not ported).
    pub fn shade(&self, obj: &ObjectU, p: Vec3, n: Vec3, d: Vec3) -> Vec3 {
        self.shade_surface(obj, p, n, d, MeshVertex::NONE, &Footprint::NONE, None)
    }

    /// render/mesh.wgsl's `view_dir_to`: the view direction towards `p`.
    pub fn view_dir_to(&self, p: Vec3) -> Vec3 {
        let c = &self.g.cam;
        if c.params[0] < 0.5 {
            return v3(c.forward);
        }
        normalize(p - v3(c.origin))
    }

    /// render/mesh.wgsl's `vs_mesh` per vertex: the PRT diffuse `e_prt` (the vertex's transfer
    /// `t` dotted with the lighting), the specular visibility and the lobe's radiance from
    /// the object itself (from the vertex's self radiance `s`, where the object has one
    /// bound: `obj.self_offset` > 0), for a vertex at `position` with `normal`.
    pub fn mesh_vertex(
        &self,
        obj: &ObjectU,
        position: Vec3,
        normal: Vec3,
        t: &[f32],
        s: Option<&[f32]>,
    ) -> MeshVertex {
        let g = self.g;
        let mut out = MeshVertex {
            e_prt: Vec3::ZERO,
            spec_vis: 1.0,
            self_lit: Vec3::ZERO,
        };
        if obj.has_prt == 1 {
            let order = g.prt_order;
            let nc = ((order + 1) * (order + 1)) as usize;
            for (i, ti) in t.iter().enumerate().take(nc) {
                out.e_prt += *ti * v3(g.sh_rad[i]);
            }
            if g.flags & FLAG_SPECULAR_OCCLUSION != 0 && obj.ks > 0.0 {
                let d = self.view_dir_to(position);
                let nn = normalize(normal);
                if nn.dot(d) < 0.0 {
                    let r = dominant_direction(nn, reflect(d, nn), obj.m);
                    let s = s.filter(|_| obj.self_offset > 0);
                    (out.spec_vis, out.self_lit) = transfer_specular(t, s, order, nn, r, obj.m);
                }
            }
        }
        out
    }

    /// render/mesh.wgsl's `fs_mesh` for interpolated `world`, `normal`, `e_prt`, `spec_vis`:
    /// two-sided, the shading normal facing the viewer.
    ///
    /// `dndx` and `dndy` are WGSL's `dpdxFine`/`dpdyFine` of the normalized interpolated
    /// normal: its value at the odd pixel of the 2×2 quad's row (column) minus the even
    /// one's, both from this pixel's triangle; `ng` the triangle's geometric normal (either
    /// side); `rays` the object's transfer and packed BVH where its reflection rays are
    /// traced (`ObjectU::rays_offset` > 0).
    #[allow(clippy::too_many_arguments)]
    pub fn mesh_fragment(
        &self,
        obj: &ObjectU,
        world: Vec3,
        normal: Vec3,
        vertex: MeshVertex,
        dndx: Vec3,
        dndy: Vec3,
        ng: Vec3,
        rays: Option<&ObjectRays>,
    ) -> Vec3 {
        let d = self.view_dir_to(world);
        let mut n = normalize(normal);
        let mut ng = normalize(ng);
        if ng.dot(d) > 0.0 {
            ng = -ng;
        }
        let mut fp = Footprint {
            ng,
            ..Footprint::NONE
        };
        if self.g.flags & FLAG_SPECULAR_AA != 0 {
            let spread = (dndx.dot(dndx) + dndy.dot(dndy)) * FOOTPRINT_VARIANCE;
            let m2 = spread.min(FOOTPRINT_MAX);
            let scale = if spread > FOOTPRINT_MAX {
                (FOOTPRINT_MAX / spread).sqrt()
            } else {
                1.0
            };
            fp = Footprint {
                dndx: dndx * scale,
                dndy: dndy * scale,
                m2,
                sampled: true,
                ng,
            };
        }
        let mut v = vertex;
        if n.dot(d) > 0.0 {
            n = -n;
            fp.dndx = -fp.dndx;
            fp.dndy = -fp.dndy;
            v.spec_vis = 1.0;
            v.self_lit = Vec3::ZERO;
        }
        self.shade_surface(obj, world, n, d, v, &fp, rays)
            .min(Vec3::splat(crate::renderer::HDR_MAX))
    }

    /// render/shade.wgsl's `shade` for spheres and meshes (mesh glass is not ported): `vertex`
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

    /// render/shade.wgsl's `add_lights`: `color` plus each distant light (its Lambert and
    /// specular parts as the diffuse and specular flags allow), then the point lights.
    #[allow(clippy::too_many_arguments)]
    fn add_lights(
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

    /// render/shade.wgsl's `point_lights`.
    #[allow(clippy::too_many_arguments)]
    fn point_lights(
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
        self.add_lights(color, p, n, d, kd, ks, m, &fp, f0, model, ms)
    }

    /// The nearest sphere hit by the ray through pixel `i` (row-major): (distance, index).
    fn nearest_sphere(&self, objects: &[ObjectU], i: usize) -> (Ray, Option<(f32, usize)>) {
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

    /// Renders spheres over the skybox, one ray per pixel centre. Returns row-major RGB.
    pub fn render_spheres(&self, objects: &[ObjectU]) -> Vec<[f32; 3]> {
        let (w, h) = (self.g.cam.params[2] as usize, self.g.cam.params[3] as usize);
        (0..w * h)
            .into_par_iter()
            .map(|i| {
                let (ray, best) = self.nearest_sphere(objects, i);
                let best = best.map(|(t, k)| (t, &objects[k]));
                let c = match best {
                    Some((t, o)) => {
                        let p = ray.o + t * ray.d;
                        let n = normalize(p - v3(o.sphere));
                        self.shade(o, p, n, ray.d)
                    }
                    None if self.g.flags & FLAG_SKYBOX != 0 => self.env_radiance(ray.d),
                    None => Vec3::ZERO,
                };
                c.min(Vec3::splat(crate::renderer::HDR_MAX)).to_array()
            })
            .collect()
    }
}

/// render/distant_lights.wgsl's `Footprint`: a mesh pixel's spread of normals (specular antialiasing,
/// docs/realtime.md): the normal's screen-space derivatives (scaled so that their spread
/// stays within FOOTPRINT_MAX), the m² they add to the lobe, and whether the specular
/// terms sample the footprint's normals.
#[derive(Clone, Copy, Debug)]
pub struct Footprint {
    /// ∂n/∂x per pixel, scaled.
    pub dndx: Vec3,
    /// ∂n/∂y per pixel, scaled.
    pub dndy: Vec3,
    /// The m² the footprint adds.
    pub m2: f32,
    /// The specular terms sample the footprint (meshes with FLAG_SPECULAR_AA).
    pub sampled: bool,
    /// The triangle's geometric normal, unit, facing the viewer (where reflection rays
    /// start from; zero for spheres, which trace none).
    pub ng: Vec3,
}

impl Footprint {
    /// No footprint: spheres, and meshes without specular antialiasing.
    pub const NONE: Footprint = Footprint {
        dndx: Vec3::ZERO,
        dndy: Vec3::ZERO,
        m2: 0.0,
        sampled: false,
        ng: Vec3::ZERO,
    };

    /// `footprint_normal`: the normal at offset `o` (pixels) from the centre, whose normal
    /// is `n`.
    pub fn normal_at(&self, n: Vec3, o: [f32; 2]) -> Vec3 {
        normalize(n + o[0] * self.dndx + o[1] * self.dndy)
    }

    /// How many taps the split sum and the lights take: FOOTPRINT_TAPS where sampled.
    fn taps(&self) -> usize {
        if self.sampled {
            FOOTPRINT_TAPS.len()
        } else {
            1
        }
    }

    /// The normal of tap `j` (`n` itself without sampling).
    fn tap_normal(&self, n: Vec3, j: usize) -> Vec3 {
        if self.sampled {
            self.normal_at(n, FOOTPRINT_TAPS[j])
        } else {
            n
        }
    }
}

/// What render/self_rays.wgsl's reflection rays read from an object's storage buffer: the
/// per-vertex transfer (coefficients of the renderer's PRT order) and the packed BVH.
pub struct ObjectRays<'a> {
    /// The transfer, vertex-major.
    pub transfer: &'a [f32],
    /// The mesh's packed BVH.
    pub bvh: &'a Bvh,
}

/// render/scene.wgsl's `material_weights`: the diffuse albedo and specular weight of `obj` as
/// a material of `kind` (not glass).
fn material_weights(obj: &ObjectU, kind: u32) -> (Vec3, f32) {
    match kind {
        material_kind::DIFFUSE => (v3(obj.kd), 0.0),
        material_kind::COOK_TORRANCE => (Vec3::ZERO, 1.0),
        _ => (v3(obj.kd), obj.ks),
    }
}

/// render/self_rays.wgsl's `edge_curvature`: the signed curvature along the edge a → b with vertex
/// normals na, nb, dot(Δn, Δp)/|Δp|² (1/R on a sphere of radius R seen from outside).
fn edge_curvature(a: Vec3, b: Vec3, na: Vec3, nb: Vec3) -> f32 {
    let e = b - a;
    let l2 = e.dot(e);
    if l2 <= 0.0 {
        return 0.0;
    }
    (nb - na).dot(e) / l2
}

/// render/scene.wgsl's `multiscatter`: the compensation factor of the specular terms.
fn multiscatter(f0: Vec3, ab: Vec3) -> Vec3 {
    Vec3::ONE + f0 * (1.0 / ab.z.max(1e-4) - 1.0)
}

/// `radical_inverse_base`: the radical inverse of `i` in `base`.
pub fn radical_inverse_base(i: u32, base: u32) -> f32 {
    let mut i = i;
    let mut f = 1.0f32;
    let mut r = 0.0f32;
    let inv = 1.0 / base as f32;
    while i > 0 {
        f *= inv;
        r += f * (i % base) as f32;
        i /= base;
    }
    r
}

/// `dominant_direction`: the lobe's dominant direction for the prefiltered lookup
/// (Lagarde & de Rousiers 2014, listing 22).
pub fn dominant_direction(n: Vec3, r: Vec3, a: f32) -> Vec3 {
    let s = (1.0 - a).clamp(0.0, 1.0);
    let f = s * (s.sqrt() + a);
    normalize(n + f * (r - n))
}

/// `sh_unnormalised` (common.wgsl): P̄_lm(d) for bands 0..=order.
pub fn sh_unnormalised(d: Vec3, order: u32) -> [f32; 81] {
    let mut out = [0.0f32; 81];
    let (mut cm, mut sm, mut pmm) = (1.0f32, 0.0f32, 1.0f32);
    for m in 0..=order {
        if m > 0 {
            pmm *= (2 * m - 1) as f32;
            let c = cm * d.x - sm * d.y;
            let s = sm * d.x + cm * d.y;
            cm = c;
            sm = s;
        }
        let mut p_prev = 0.0f32;
        let mut p = pmm;
        for l in m..=order {
            if l == m + 1 {
                p_prev = p;
                p = d.z * (2 * m + 1) as f32 * pmm;
            } else if l > m + 1 {
                let next =
                    ((2 * l - 1) as f32 * d.z * p - (l + m - 1) as f32 * p_prev) / (l - m) as f32;
                p_prev = p;
                p = next;
            }
            let i = (l * l + l) as usize;
            if m == 0 {
                out[i] = p;
            } else {
                out[i + m as usize] = p * cm;
                out[i - m as usize] = p * sm;
            }
        }
    }
    out
}

/// `atan_unit`: atan x for x ∈ [0, 1] (range reduction, Taylor series to x^15).
pub fn atan_unit(x: f32) -> f32 {
    let (a, off) = if x > 0.414_213_56 {
        ((x - 1.0) / (x + 1.0), PI * 0.25)
    } else {
        (x, 0.0)
    };
    let a2 = a * a;
    let p = (((((((-1.0 / 15.0) * a2 + 1.0 / 13.0) * a2 - 1.0 / 11.0) * a2 + 1.0 / 9.0) * a2
        - 1.0 / 7.0)
        * a2
        + 1.0 / 5.0)
        * a2
        - 1.0 / 3.0)
        * a2
        + 1.0;
    off + a * p
}

/// `atan2_precise`.
pub fn atan2_precise(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    if ax == 0.0 && ay == 0.0 {
        return 0.0;
    }
    let mut r = if ay <= ax {
        atan_unit(ay / ax)
    } else {
        PI * 0.5 - atan_unit(ax / ay)
    };
    if x < 0.0 {
        r = PI - r;
    }
    if y < 0.0 {
        r = -r;
    }
    r
}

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

/// `face_st`: glint-core's f32 major-axis rule, the same operations as the WGSL.
pub fn face_st(d: Vec3) -> (i32, f32, f32) {
    let (face, s, t) = glint_core::envmap::cube::face_st_f32(d.to_array());
    (face as i32, s, t)
}

/// `face_point`.
pub fn face_point(face: i32, a: f32, b: f32) -> Vec3 {
    match face {
        0 => Vec3::new(1.0, -b, -a),
        1 => Vec3::new(-1.0, -b, a),
        2 => Vec3::new(a, 1.0, b),
        3 => Vec3::new(a, -1.0, -b),
        4 => Vec3::new(a, -b, 1.0),
        _ => Vec3::new(-a, -b, -1.0),
    }
}

/// The visible share of the specular lobe around `r` from a shadowed transfer `t`
/// (glint_core::brdf::occlusion in f32; the first half of the render shaders'
/// `transfer_specular`).
pub fn transfer_specular_visibility(t: &[f32], order: u32, n: Vec3, r: Vec3, m: f32) -> f32 {
    transfer_specular(t, None, order, n, r, m).0
}

/// render/occlusion.wgsl's `transfer_specular`: the visible share of the specular lobe around `r`
/// from a shadowed transfer `t`, and with the vertex's self radiance `s` (3 floats per
/// coefficient) the radiance its occluded share receives from the object itself (zero
/// without; [`SELF_LOBE_MIN`], [`SELF_MEAN_BOUND`]).
pub fn transfer_specular(
    t: &[f32],
    s: Option<&[f32]>,
    order: u32,
    n: Vec3,
    r: Vec3,
    m: f32,
) -> (f32, Vec3) {
    // K_lm and A_l of the PRT orders, as wgsl_constants writes them for the shader.
    static K: std::sync::LazyLock<Vec<f64>> =
        std::sync::LazyLock::new(|| glint_core::sh::basis::normalisation(5));
    let y = sh_unnormalised(r, order);
    let k = &*K;
    let x = n.dot(r);
    let (mut occluded, mut open, mut self_lit) = (0.0f32, 0.0f32, Vec3::ZERO);
    let (mut p_prev, mut p) = (1.0f32, x);
    for l in 0..=order {
        let lf = l as f32;
        let g_l = (-lf * (lf + 1.0) * m * m).exp();
        let mut band = 0.0f32;
        let mut band_self = Vec3::ZERO;
        for i in (l * l)..((l + 1) * (l + 1)) {
            let i = i as usize;
            let yk = k[i] as f32 * y[i];
            band += t[i] * yk;
            if let Some(s) = s {
                band_self += Vec3::new(s[3 * i], s[3 * i + 1], s[3 * i + 2]) * yk;
            }
        }
        occluded += g_l * band;
        self_lit += g_l * band_self;
        let p_l = match l {
            0 => 1.0,
            1 => x,
            _ => {
                let next = ((2.0 * lf - 1.0) * x * p - (lf - 1.0) * p_prev) / lf;
                p_prev = p;
                p = next;
                p
            }
        };
        let a_l = glint_core::sh::irradiance::cosine_lobe(l as usize) as f32;
        open += g_l * a_l * (2.0 * lf + 1.0) / (4.0 * PI) * p_l;
    }
    if open <= 1e-4 {
        return (1.0, Vec3::ZERO);
    }
    let vis = (occluded / open).clamp(0.0, 1.0);
    let mut mean_self = Vec3::ZERO;
    if let Some(s) = s {
        let a0 = glint_core::sh::irradiance::cosine_lobe(0) as f32;
        let occ0 = a0 * k[0] as f32 - t[0];
        if occ0 > 1e-3 {
            mean_self = (Vec3::new(s[0], s[1], s[2]) / occ0).max(Vec3::ZERO);
        }
        let occ_lobe = open - occluded;
        if occ_lobe > SELF_LOBE_MIN * open {
            mean_self = (self_lit / occ_lobe)
                .max(Vec3::ZERO)
                .min(SELF_MEAN_BOUND * mean_self);
        }
    }
    (vis, (1.0 - vis) * mean_self)
}

/// render/distant_lights.wgsl's `cap_clamped_cosine` (glint_core::lights::cap_clamped_cosine in f32).
pub fn cap_clamped_cosine(ct_in: f32, s2_in: f32) -> f32 {
    let s2 = s2_in.max(1e-12);
    let ct = ct_in.clamp(-1.0, 1.0);
    if ct * ct > s2 {
        return PI * s2 * ct.max(0.0);
    }
    let st = (1.0 - ct * ct).max(0.0).sqrt();
    let x = (1.0 / s2 - 1.0).max(0.0).sqrt();
    let y = (-x * ct / st.max(1e-6)).clamp(-1.0, 1.0);
    let sty = st * (1.0 - y * y).max(0.0).sqrt();
    ((ct * y.acos() - x * sty) * s2 + (sty / x.max(1e-6)).atan()).max(0.0)
}

/// render/distant_lights.wgsl's `disc_representative`.
pub fn disc_representative(r: Vec3, c: Vec3, cos_s: f32, sin_s: f32) -> Vec3 {
    let cr = r.dot(c);
    if cr >= cos_s {
        return r;
    }
    let t = r - cr * c;
    let tl = t.dot(t).sqrt();
    if tl < 1e-6 {
        return c;
    }
    c * cos_s + (t / tl) * sin_s
}

/// `schlick`.
pub fn schlick(f0: Vec3, v_h: f32) -> Vec3 {
    let fc = (1.0 - v_h.clamp(0.0, 1.0)).powf(5.0);
    f0 + (Vec3::ONE - f0) * fc
}

/// `distribution`.
pub fn distribution(model: u32, n_h: f32, m: f32) -> f32 {
    if n_h <= 0.0 {
        return 0.0;
    }
    let c2 = n_h * n_h;
    let m2 = m * m;
    if model == 0 {
        let tan2 = (1.0 - c2) / c2;
        return (-tan2 / m2).exp() / (PI * m2 * c2 * c2);
    }
    let k = c2 * (m2 - 1.0) + 1.0;
    m2 / (PI * k * k)
}

/// `visibility`: G/(4 (n·l)(n·v)).
pub fn visibility(model: u32, n_h: f32, n_v: f32, n_l: f32, v_h: f32, m: f32) -> f32 {
    if model == 0 {
        let gg = 1.0f32.min((2.0 * n_h * n_v / v_h).min(2.0 * n_h * n_l / v_h));
        return gg / (4.0 * n_l * n_v);
    }
    let a2 = m * m;
    let lv = n_l * (n_v * n_v * (1.0 - a2) + a2).sqrt();
    let ll = n_v * (n_l * n_l * (1.0 - a2) + a2).sqrt();
    0.5 / (lv + ll)
}

/// `fresnel_dielectric`.
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let c = cos_i.clamp(0.0, 1.0);
    let s2 = (1.0 - c * c) / (eta * eta);
    if s2 >= 1.0 {
        return 1.0;
    }
    let ct = (1.0 - s2).sqrt();
    let rs = (c - eta * ct) / (c + eta * ct);
    let rp = (eta * c - ct) / (eta * c + ct);
    0.5 * (rs * rs + rp * rp)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lookup of the render shaders / this port (f32) is the inverse glint-core's ladder
    /// defines for the bake (`RoughnessLadder::TexelMatched::level`, f64).
    #[test]
    fn specular_lod_is_the_bake_ladders_inverse() {
        use glint_core::ibl::RoughnessLadder;
        let tex = Textures {
            sky: vec![],
            sky_w: 0,
            sky_h: 0,
            cube: vec![],
            dfg: [vec![], vec![]],
            dfg_size: 0,
        };
        for levels in [1u32, 2, 5, 7, 9] {
            let mut g = <Globals as bytemuck::Zeroable>::zeroed();
            g.specular_levels = levels;
            let shader = Shader { g: &g, tex: &tex };
            for i in 0..=200 {
                let r = i as f64 / 200.0;
                let want = RoughnessLadder::TexelMatched.level(r, levels as usize);
                let got = shader.specular_lod(r as f32) as f64;
                assert!(
                    (got - want).abs() < 1e-5,
                    "L = {levels}, r = {r}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn transfer_specular_visibility_port_matches_glint_core() {
        // A wall at x > 0.3 over a point with normal +Y (the transfer by quadrature), and
        // the analytic unoccluded transfer, at orders 2..=5 and several roughnesses.
        use glam::DVec3;
        use glint_core::sh::basis;
        let dirs = glint_core::sphere::fibonacci_sphere(20_000);
        for order in 2..=5usize {
            let nc = basis::num_coeffs(order);
            let mut t = vec![0.0f64; nc];
            for d in &dirs {
                if d[1] > 0.0 && d[0] <= 0.3 {
                    for (ti, y) in t.iter_mut().zip(basis::eval(order, *d)) {
                        *ti += 4.0 * std::f64::consts::PI / dirs.len() as f64 * d[1] * y;
                    }
                }
            }
            let t32: Vec<f32> = t.iter().map(|&v| v as f32).collect();
            for m in [0.02f64, 0.1, 0.5] {
                for th in [-1.0f64, 0.0, 0.7, 1.3] {
                    let r = DVec3::new(th.sin(), th.cos(), 0.0);
                    let want = glint_core::brdf::occlusion::transfer_specular_visibility(
                        &t,
                        order,
                        DVec3::Y,
                        r,
                        m,
                    );
                    let got = super::transfer_specular_visibility(
                        &t32,
                        order as u32,
                        Vec3::Y,
                        r.as_vec3(),
                        m as f32,
                    ) as f64;
                    assert!(
                        (got - want).abs() <= 1e-4,
                        "order {order} m {m} θ {th}: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn cap_clamped_cosine_port_matches_glint_core() {
        // The f32 port (and so the render shaders, tied to it by the agreement test) against
        // glint-core's f64 integral, across and around the horizon.
        for sigma_deg in [0.2f64, 2.0, 10.0, 30.0, 57.0] {
            let sigma = sigma_deg.to_radians();
            for k in 0..=200 {
                let ct = -1.0 + 2.0 * k as f64 / 200.0;
                let want = glint_core::lights::cap_clamped_cosine(ct, sigma);
                let got = super::cap_clamped_cosine(ct as f32, sigma.sin().powi(2) as f32) as f64;
                let scale = std::f64::consts::PI * sigma.sin().powi(2);
                assert!(
                    (got - want).abs() <= 2e-3 * scale,
                    "σ {sigma_deg}°, cos θ {ct}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn atan2_precise_matches_f64() {
        let mut worst = 0.0f64;
        for i in 0..20000 {
            let a = i as f64 / 20000.0 * 2.0 * std::f64::consts::PI;
            for r in [1e-3, 0.5, 1.0, 7.0] {
                let (y, x) = ((a.sin() * r) as f32, (a.cos() * r) as f32);
                let e = (atan2_precise(y, x) as f64 - (y as f64).atan2(x as f64)).abs();
                worst = worst.max(e.min(2.0 * std::f64::consts::PI - e));
            }
        }
        // Series truncation 2e-8 plus a few f32 roundings of values ≤ π.
        assert!(worst < 1e-6, "worst {worst:e}");
    }
}
