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
        // A broad source's specular is in the prefiltered map (shadow_params.w).
        if s.ks > 0.0 && dl.shadow_params[3] == 0.0 {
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
            col += s.ks * s.ms * spec * (1.0 / taps as f32) * v3(dl.radiance);
        }
        col
    }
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
