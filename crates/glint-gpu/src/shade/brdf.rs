//! render/brdf.wgsl in Rust — BRDF terms (glint_core::brdf::microfacet), the pixel's footprint of normals, filtered importance sampling of the specular lobe.

use super::*;

impl Shader<'_> {
    /// `fis_specular`: filtered importance sampling of the specular BRDF, the samples
    /// drawn from the lobe of roughness `m` at the footprint's normals where `fp.sampled`,
    /// each read at the level of its density under the lobe of roughness `m_wide`.
    pub fn fis_specular(&self, s: &Surface, m: f32, m_wide: f32, base: i32) -> Vec3 {
        let k = self.g.specular_samples;
        let kf = k as f32;
        let m2 = m * m;
        let mut acc = Vec3::ZERO;
        for i in 0..k {
            let ni = if s.fp.sampled {
                let o = [
                    radical_inverse_base(i, 3) - 0.5,
                    radical_inverse_base(i, 5) - 0.5,
                ];
                s.fp.normal_at(s.n, o)
            } else {
                s.n
            };
            let n_v = ni.dot(s.v).clamp(1e-4, 1.0);
            let up = if ni.z.abs() > 0.999 {
                Vec3::new(1.0, 0.0, 0.0)
            } else {
                Vec3::new(0.0, 0.0, 1.0)
            };
            let t = normalize(up.cross(ni));
            let b = ni.cross(t);
            let u1 = (i as f32 + 0.5) / kf;
            let u2 = i.reverse_bits() as f32 * 2.328_306_4e-10; // `radical_inverse`
            let tan2 = if s.model == 0 {
                -m2 * (1.0 - u1).ln()
            } else {
                m2 * u1 / (1.0 - u1)
            };
            let cos_t = 1.0 / (1.0 + tan2).sqrt();
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            let phi = 2.0 * PI * u2;
            let h = t * (sin_t * phi.cos()) + b * (sin_t * phi.sin()) + ni * cos_t;
            let v_h = s.v.dot(h);
            let l = (2.0 * v_h) * h - s.v;
            let n_l = ni.dot(l);
            if v_h > 0.0 && n_l > 0.0 {
                let c_w = s.n.dot(h).clamp(1e-4, 1.0);
                let pdf = distribution(s.model, c_w, m_wide) * c_w / (4.0 * v_h);
                let a_s = (1.0 / (kf * pdf * 4.0 * PI)).sqrt().clamp(0.0, 1.0);
                let w = 4.0 * visibility(s.model, cos_t, n_v, n_l, v_h, m) * v_h * n_l / cos_t;
                let mut pre = self.prefiltered(l, a_s, base);
                if s.disc_t > 0.0 {
                    let without = self.g.without_lights_layer as i32 + base;
                    pre = mix(pre, self.prefiltered(l, a_s, without), s.disc_t);
                }
                acc += pre * schlick(s.f0, v_h) * w;
            }
        }
        acc / kf
    }
}

/// render/brdf.wgsl's `Footprint`: a mesh pixel's spread of normals (specular antialiasing,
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

/// render/brdf.wgsl's `microfacet_dv`: for light direction `l` at normal `n` seen from
/// `v` (n·l = `n_l` > 0), v·h and D·V of roughness `m` (the lights' specular is
/// F(v·h) D V n·l).
pub fn microfacet_dv(model: u32, n: Vec3, l: Vec3, v: Vec3, n_l: f32, m: f32) -> (f32, f32) {
    let n_v = n.dot(v).clamp(1e-4, 1.0);
    let h = normalize(l + v);
    let n_h = n.dot(h);
    let v_h = v.dot(h).max(1e-6);
    (
        v_h,
        distribution(model, n_h, m) * visibility(model, n_h, n_v, n_l, v_h, m),
    )
}

/// render/brdf.wgsl's `Surface`: a shading point as the light and specular terms read it
/// — position, unit normal facing the viewer, the view ray's direction `d` and `v = −d`,
/// the material's diffuse albedo, specular weight, F0 and microfacet model, the lights'
/// lobe roughness `m_part`, the multiple-scattering factor `ms` of the specular terms, and
/// the pixel's footprint of normals.
#[derive(Clone, Copy, Debug)]
pub struct Surface {
    /// Position, world space.
    pub p: Vec3,
    /// Unit shading normal, facing the viewer.
    pub n: Vec3,
    /// Direction of the view ray arriving at `p`.
    pub d: Vec3,
    /// −d.
    pub v: Vec3,
    /// Diffuse albedo.
    pub kd: Vec3,
    /// Specular weight.
    pub ks: f32,
    /// Fresnel reflectance at normal incidence.
    pub f0: Vec3,
    /// Microfacet model (0 Beckmann, 1 GGX).
    pub model: u32,
    /// Roughness of the lights' specular lobes (widened by the footprint's share).
    pub m_part: f32,
    /// Multiple-scattering factor of the specular terms.
    pub ms: Vec3,
    /// The pixel's footprint of normals.
    pub fp: Footprint,
    /// The share of the disc-like lights' reflections their discs take (`disc_share`).
    pub disc_t: f32,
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

    /// render/brdf.wgsl's `footprint_of`: the footprint of a pixel whose unit normal
    /// changes by `dndx`, `dndy` per pixel (geometric normal `ng`) under the `flags`.
    pub fn from_differences(flags: u32, dndx: Vec3, dndy: Vec3, ng: Vec3) -> Footprint {
        if flags & FLAG_SPECULAR_AA == 0 {
            return Footprint {
                ng,
                ..Footprint::NONE
            };
        }
        let spread = (dndx.dot(dndx) + dndy.dot(dndy)) * FOOTPRINT_VARIANCE;
        let m2 = spread.min(FOOTPRINT_MAX);
        let scale = if spread > FOOTPRINT_MAX {
            (FOOTPRINT_MAX / spread).sqrt()
        } else {
            1.0
        };
        Footprint {
            dndx: dndx * scale,
            dndy: dndy * scale,
            m2,
            sampled: true,
            ng,
        }
    }

    /// `footprint_normal`: the normal at offset `o` (pixels) from the centre, whose normal
    /// is `n`.
    pub fn normal_at(&self, n: Vec3, o: [f32; 2]) -> Vec3 {
        normalize(n + o[0] * self.dndx + o[1] * self.dndy)
    }

    /// How many taps the split sum and the lights take: FOOTPRINT_TAPS where sampled.
    pub(super) fn taps(&self) -> usize {
        if self.sampled {
            FOOTPRINT_TAPS.len()
        } else {
            1
        }
    }

    /// The normal of tap `j` (`n` itself without sampling).
    pub(super) fn tap_normal(&self, n: Vec3, j: usize) -> Vec3 {
        if self.sampled {
            self.normal_at(n, FOOTPRINT_TAPS[j])
        } else {
            n
        }
    }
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
