//! render/distant_lights.wgsl in Rust — distant (extracted) lights: disc irradiance and specular.

use super::*;

impl Shader<'_> {
    /// render/distant_lights.wgsl's `distant_light` without the shadow lookup (the shadow maps are not
    /// ported: the agreement test runs with FLAG_SHADOWS off, and the shadows are
    /// checked against the path tracer instead).
    pub(super) fn distant_light(&self, i: usize, s: &Surface) -> Vec3 {
        let dl = &self.g.distant[i];
        let c = v3(dl.direction);
        let s2 = dl.radiance[3];
        let mut col = s.kd / PI * v3(dl.radiance) * cap_clamped_cosine(s.n.dot(c), s2);
        // A broad source's specular is in the prefiltered map (shadow_params.w = 1); a
        // disc-like one's (w = 2) the disc takes its share disc_t of.
        let spec_weight = if dl.shadow_params[3] == 2.0 {
            s.disc_t
        } else if dl.shadow_params[3] != 0.0 {
            0.0
        } else {
            1.0
        };
        if s.ks > 0.0 && spec_weight > 0.0 {
            let sin_s = s2.sqrt();
            let mut spec = Vec3::ZERO;
            let taps = s.fp.taps();
            for j in 0..taps {
                let nj = s.fp.tap_normal(s.n, j);
                let n_v = nj.dot(s.v).clamp(1e-4, 1.0);
                let ab = self.dfg(n_v, s.m_part, s.model);
                let inv = ltc_inverse(n_v, s.m_part, s.model);
                let i = ltc_disc(
                    inv,
                    s.model,
                    nj,
                    s.v,
                    s.m_part,
                    c,
                    dl.direction[3],
                    sin_s,
                    ab.x + ab.y,
                );
                spec += (s.f0 * ab.x + Vec3::splat(ab.y)) * i;
            }
            col += s.ks * s.ms * spec * (spec_weight / taps as f32) * v3(dl.radiance);
        }
        col
    }

    /// render/distant_lights.wgsl's `disc_share`.
    pub fn disc_share(&self, m: f32) -> f32 {
        let g = self.g;
        if g.without_lights_layer == 0 {
            return 0.0;
        }
        let (lo, hi) = if g.specular_samples > 0 {
            (
                crate::uniforms::DISC_SHARE_FIS_LOW,
                crate::uniforms::DISC_SHARE_FIS_HIGH,
            )
        } else {
            (
                crate::uniforms::DISC_SHARE_LOW,
                crate::uniforms::DISC_SHARE_HIGH,
            )
        };
        let mut t = 1.0f32;
        let mut found = false;
        for dl in &g.distant[..g.distant_count as usize] {
            if dl.shadow_params[3] == 2.0 {
                let sigma = dl.radiance[3].clamp(0.0, 1.0).sqrt().asin();
                let x = m / sigma.max(1e-6);
                t = t.min(smoothstep(lo, hi, x));
                found = true;
            }
        }
        if found {
            t
        } else {
            0.0
        }
    }
}

/// WGSL's `smoothstep`.
pub(super) fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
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
