//! The glTF 2.0 metallic-roughness BRDF, as the specification's Appendix B writes it:
//!
//! ```text
//! α = roughness²
//! D = α² / (π ((n·h)²(α² − 1) + 1)²)                       (GGX)
//! V = G₂ / (4 |n·l| |n·v|),  G₂ the height-correlated Smith G (Heitz 2014)
//! specular  = D·V
//! F_metal   = base + (1 − base)(1 − |v·h|)⁵
//! F_dielec  = 0.04 + 0.96 (1 − |v·h|)⁵
//! dielectric = mix(base/π, specular, F_dielec) = (1 − F_dielec) base/π + F_dielec specular
//! metal      = F_metal · specular
//! f          = mix(dielectric, metal, metallic)
//! ```
//!
//! so the specular lobe carries F = F0 + (1 − F0)(1 − v·h)⁵ with F0 = mix(0.04, base,
//! metallic), and the diffuse (1 − metallic)(1 − F_dielec)·base/π — the dielectric's scalar
//! Fresnel, which is the issue's "(1 − F)(1 − metallic)" exactly where metallic is 0 or 1.
//! Local frame: n = +Z; values in 1/sr.

use super::microfacet::{fresnel_schlick, specular, Distribution};
use glam::DVec3;
use std::f64::consts::FRAC_1_PI;

/// Reflectance at normal incidence of the specification's dielectric (IOR 1.5).
pub const DIELECTRIC_F0: f64 = 0.04;

/// The GGX α of a perceptual `roughness` (α = roughness²).
#[inline]
pub fn alpha(roughness: f64) -> f64 {
    roughness * roughness
}

/// F0 = mix(0.04, base, metallic), per channel.
#[inline]
pub fn f0(base: [f64; 3], metallic: f64) -> [f64; 3] {
    base.map(|b| DIELECTRIC_F0 + (b - DIELECTRIC_F0) * metallic)
}

/// The diffuse albedo (1 − metallic)·base that the dielectric's Fresnel then scales.
#[inline]
pub fn diffuse_color(base: [f64; 3], metallic: f64) -> [f64; 3] {
    base.map(|b| b * (1.0 - metallic))
}

/// The dielectric's Schlick Fresnel 0.04 + 0.96 (1 − c)⁵ at cosine `c`.
#[inline]
pub fn dielectric_fresnel(c: f64) -> f64 {
    DIELECTRIC_F0 + (1.0 - DIELECTRIC_F0) * (1.0 - c.clamp(0.0, 1.0)).powi(5)
}

/// f(wo, wi) of the metallic-roughness material (unit local vectors, n = +Z); 0 below the
/// surface.
pub fn eval(base: [f64; 3], metallic: f64, roughness: f64, wo: DVec3, wi: DVec3) -> [f64; 3] {
    lobes(base, metallic, roughness, wo, wi).sum()
}

/// f(wo, wi) as its diffuse and specular parts ([`eval`] is their sum).
pub fn lobes(base: [f64; 3], metallic: f64, roughness: f64, wo: DVec3, wi: DVec3) -> super::Lobes {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return super::Lobes::default();
    }
    let specular = specular(
        Distribution::Ggx,
        alpha(roughness),
        f0(base, metallic),
        wo,
        wi,
    );
    let v_h = wo.dot((wo + wi).normalize());
    let kd = (1.0 - dielectric_fresnel(v_h)) * FRAC_1_PI;
    super::Lobes {
        diffuse: diffuse_color(base, metallic).map(|d| d * kd),
        specular,
    }
}

/// Probability of sampling the specular lobe (else the cosine lobe) for view cosine
/// `cos_o`: the lobes' weights at normal-ish incidence — the Fresnel's mean over the
/// channels against the diffuse colour's — kept within [0.05, 0.95] so neither lobe is
/// left unsampled.
pub fn specular_probability(base: [f64; 3], metallic: f64, cos_o: f64) -> f64 {
    let f = fresnel_schlick(f0(base, metallic), cos_o);
    let s = (f[0] + f[1] + f[2]) / 3.0;
    let d = diffuse_color(base, metallic);
    let d = (d[0] + d[1] + d[2]) / 3.0 * (1.0 - dielectric_fresnel(cos_o));
    (s / (s + d).max(1e-12)).clamp(0.05, 0.95)
}

/// The share of light the diffuse lobe keeps at view cosine `cos_v`:
/// ∫ (1 − F_dielec(v·h)) cos θ_l/π dω_l over the hemisphere, h the half vector of v and l
/// (independent of roughness). Real-time shading multiplies the diffuse colour by it
/// where it cannot integrate the Fresnel per light direction (docs/realtime.md). By a
/// midpoint sum in (θ_l, φ_l), 256 × 128, in double precision.
pub fn diffuse_share(cos_v: f64) -> f64 {
    use std::f64::consts::PI;
    let c = cos_v.clamp(0.0, 1.0);
    let v = DVec3::new((1.0 - c * c).sqrt(), 0.0, c);
    let (nt, np) = (256, 128);
    let mut acc = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) / nt as f64 * 0.5 * PI;
        for j in 0..np {
            // φ over [0, π] twice (the integrand is even in φ).
            let p = (j as f64 + 0.5) / np as f64 * PI;
            let l = DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos());
            let h = (v + l).normalize_or_zero();
            let w = t.cos() * t.sin() * (0.5 * PI / nt as f64) * (2.0 * PI / np as f64);
            acc += (1.0 - dielectric_fresnel(v.dot(h))) * w;
        }
    }
    acc * FRAC_1_PI
}

/// Entries of [`diffuse_share_table`]: n·v = k/(N − 1), k = 0 … N − 1.
pub const DIFFUSE_SHARE_ENTRIES: usize = 33;

/// [`diffuse_share`] at n·v = k/32, k = 0 … 32, computed once (the real-time shaders
/// interpolate it linearly).
pub fn diffuse_share_table() -> &'static [f32; DIFFUSE_SHARE_ENTRIES] {
    static TABLE: std::sync::OnceLock<[f32; DIFFUSE_SHARE_ENTRIES]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        std::array::from_fn(|k| diffuse_share(k as f64 / (DIFFUSE_SHARE_ENTRIES - 1) as f64) as f32)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Directional albedo ∫ f cos dω by the brute-force hemisphere sum.
    fn albedo(base: [f64; 3], metallic: f64, roughness: f64, wo: DVec3) -> [f64; 3] {
        crate::brdf::hemisphere_sum(1024, 512, |wi| {
            eval(base, metallic, roughness, wo, wi).map(|f| f * wi.z)
        })
    }

    /// Appendix B transcribed independently: the closed-form height-correlated
    /// visibility V = 0.5 / (n·l √((n·v)²(1−α²)+α²) + n·v √((n·l)²(1−α²)+α²)) and the
    /// mix of the dielectric and metal BRDFs.
    fn appendix_b(base: [f64; 3], metallic: f64, roughness: f64, v: DVec3, l: DVec3) -> [f64; 3] {
        let a = roughness * roughness;
        let a2 = a * a;
        let h = (v + l).normalize();
        let (nl, nv, nh, vh) = (l.z, v.z, h.z, v.dot(h));
        let d = a2 / (PI * (nh * nh * (a2 - 1.0) + 1.0).powi(2));
        let vis = 0.5
            / (nl * (nv * nv * (1.0 - a2) + a2).sqrt() + nv * (nl * nl * (1.0 - a2) + a2).sqrt());
        let spec = d * vis;
        let c5 = (1.0 - vh).powi(5);
        base.map(|b| {
            let metal = spec * (b + (1.0 - b) * c5);
            let fd = 0.04 + 0.96 * c5;
            let dielectric = (1.0 - fd) * b / PI + fd * spec;
            dielectric * (1.0 - metallic) + metal * metallic
        })
    }

    #[test]
    fn matches_the_specifications_closed_form() {
        let dirs = [
            DVec3::new(0.3, -0.2, 0.93),
            DVec3::new(-0.7, 0.1, 0.4),
            DVec3::new(0.05, 0.9, 0.1),
            DVec3::Z,
        ]
        .map(|d| d.normalize());
        for &v in &dirs {
            for &l in &dirs {
                for (m, r) in [(0.0, 0.05), (0.3, 0.5), (1.0, 1.0), (0.7, 0.2)] {
                    let base = [0.9, 0.5, 0.1];
                    let got = eval(base, m, r, v, l);
                    let want = appendix_b(base, m, r, v, l);
                    for c in 0..3 {
                        assert!(
                            (got[c] - want[c]).abs() <= 1e-9 * want[c].abs().max(1.0),
                            "m {m} r {r}: {got:?} vs {want:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn white_dielectric_albedo_is_the_models_own() {
        // The specification's model is not energy conserving: the diffuse keeps
        // 1 − F(v·h) while the specular adds F(v·h)·D·V, so a white rough dielectric
        // can reflect more than it receives at grazing view: 1.054 at roughness 0.5 and
        // 74.5° by this sum, 0.972 at roughness 1 and normal incidence. Bounded both ways
        // so a lost or doubled lobe fails.
        let a = albedo([1.0; 3], 0.0, 1.0, DVec3::Z);
        assert!((a[0] - 0.972).abs() < 0.005, "{a:?}");
        let grazing = DVec3::new((1.3f64).sin(), 0.0, (1.3f64).cos());
        let a = albedo([1.0; 3], 0.0, 0.5, grazing);
        assert!((a[0] - 1.054).abs() < 0.005, "{a:?}");
    }

    #[test]
    fn smooth_metal_reflects_its_base_colour_at_normal_incidence() {
        // A nearly smooth metal: the whole lobe reflects F0 = base (G₂ ≈ 1).
        let a = albedo([0.9, 0.6, 0.3], 1.0, 0.2, DVec3::Z);
        for (c, want) in [0.9, 0.6, 0.3].into_iter().enumerate() {
            assert!((a[c] - want).abs() < 0.01 * want, "{a:?}");
        }
    }

    #[test]
    fn metallic_mixes_the_two_brdfs_linearly() {
        let wo = DVec3::new(0.3, -0.2, 0.93).normalize();
        let wi = DVec3::new(-0.5, 0.1, 0.86).normalize();
        let base = [0.8, 0.4, 0.2];
        let d = eval(base, 0.0, 0.4, wo, wi);
        let m = eval(base, 1.0, 0.4, wo, wi);
        let half = eval(base, 0.3, 0.4, wo, wi);
        for c in 0..3 {
            let want = 0.7 * d[c] + 0.3 * m[c];
            assert!((half[c] - want).abs() < 1e-12 * want.max(1.0), "{half:?}");
        }
    }

    #[test]
    fn the_diffuse_share_is_the_diffuse_lobes_albedo_over_the_base_colour() {
        // Against the BRDF itself: a metallic-0 material's albedo less its specular
        // part, over base/π·π, at three view angles.
        for c in [1.0f64, 0.6, 0.2] {
            let wo = DVec3::new((1.0 - c * c).sqrt(), 0.0, c);
            let base = [0.5, 0.5, 0.5];
            let total = albedo(base, 0.0, 0.5, wo)[0];
            let spec = albedo([0.0; 3], 0.0, 0.5, wo)[0];
            let share = (total - spec) / 0.5;
            assert!(
                (share - diffuse_share(c)).abs() < 2e-3,
                "{c}: {share} vs {}",
                diffuse_share(c)
            );
        }
        // At normal incidence nearly 1 − 0.04, at grazing view much less.
        assert!(diffuse_share(1.0) > 0.9 && diffuse_share(1.0) < 0.96);
        assert!(diffuse_share(0.0) < diffuse_share(1.0));
    }

    #[test]
    fn reciprocal() {
        let a = DVec3::new(0.3, -0.2, 0.93).normalize();
        let b = DVec3::new(-0.7, 0.1, 0.4).normalize();
        let x = eval([0.5, 0.7, 0.2], 0.4, 0.6, a, b);
        let y = eval([0.5, 0.7, 0.2], 0.4, 0.6, b, a);
        for c in 0..3 {
            assert!((x[c] - y[c]).abs() < 1e-12);
        }
    }
}
