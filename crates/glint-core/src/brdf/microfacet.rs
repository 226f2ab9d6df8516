//! Microfacet terms: normal distributions D, shadowing G, Fresnel F.
//!
//! Roughness parameter r: for Beckmann, m, the RMS slope of the microfacets (the paper's
//! and Mitsuba's m); for GGX/Trowbridge–Reitz, α. Both are normalised so that
//! ∫ D(h)(n·h) dω_h = 1. The pairing is fixed: Beckmann uses the Cook–Torrance V-cavity G
//! (the paper), GGX uses the height-correlated Smith G (Heitz 2014).

use std::f64::consts::PI;

/// Which microfacet model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Distribution {
    /// Beckmann D with Cook–Torrance G (Xu & Fu, Mitsuba `cooktorrance` references).
    #[default]
    Beckmann,
    /// GGX D with height-correlated Smith G.
    Ggx,
}

impl Distribution {
    /// The name `parse` accepts (`beckmann`, `ggx`).
    pub fn name(self) -> &'static str {
        match self {
            Distribution::Beckmann => "beckmann",
            Distribution::Ggx => "ggx",
        }
    }
    /// Parses `beckmann` or `ggx`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "beckmann" => Some(Distribution::Beckmann),
            "ggx" | "trowbridge-reitz" => Some(Distribution::Ggx),
            _ => None,
        }
    }
}

/// Smallest roughness used in evaluation, to keep D finite (a mirror is handled apart).
pub const MIN_ROUGHNESS: f64 = 1e-4;

/// Beckmann D(h) = exp(−tan²θ_h/m²) / (π m² cos⁴θ_h), θ_h the angle between n and h
/// (`cos_h` = n·h). 0 for n·h ≤ 0. The paper writes the exponent as e^λ; it is −tan²α/m².
#[inline]
pub fn beckmann_d(cos_h: f64, m: f64) -> f64 {
    if cos_h <= 0.0 {
        return 0.0;
    }
    let m = m.max(MIN_ROUGHNESS);
    let c2 = cos_h * cos_h;
    let tan2 = (1.0 - c2).max(0.0) / c2;
    let e = -tan2 / (m * m);
    if e < -700.0 {
        return 0.0;
    }
    e.exp() / (PI * m * m * c2 * c2)
}

/// GGX D(h) = α² / (π ((n·h)²(α²−1) + 1)²).
#[inline]
pub fn ggx_d(cos_h: f64, a: f64) -> f64 {
    if cos_h <= 0.0 {
        return 0.0;
    }
    let a2 = a.max(MIN_ROUGHNESS).powi(2);
    let t = cos_h * cos_h * (a2 - 1.0) + 1.0;
    a2 / (PI * t * t)
}

/// D of `dist` with roughness `r`.
#[inline]
pub fn d(dist: Distribution, cos_h: f64, r: f64) -> f64 {
    match dist {
        Distribution::Beckmann => beckmann_d(cos_h, r),
        Distribution::Ggx => ggx_d(cos_h, r),
    }
}

/// Cook–Torrance V-cavity G = min(1, 2(n·h)(n·v)/(v·h), 2(n·h)(n·l)/(v·h)).
#[inline]
pub fn g_cook_torrance(n_h: f64, n_v: f64, n_l: f64, v_h: f64) -> f64 {
    if n_v <= 0.0 || n_l <= 0.0 || v_h <= 0.0 {
        return 0.0;
    }
    (2.0 * n_h * n_v / v_h).min(2.0 * n_h * n_l / v_h).min(1.0)
}

/// Smith Λ for GGX: (−1 + √(1 + α² tan²θ))/2.
#[inline]
fn ggx_lambda(cos: f64, a: f64) -> f64 {
    let c2 = (cos * cos).max(1e-300);
    let tan2 = (1.0 - c2).max(0.0) / c2;
    0.5 * (-1.0 + (1.0 + a * a * tan2).sqrt())
}

/// GGX Smith masking G1(v) = 1/(1 + Λ(v)).
#[inline]
pub fn g1_ggx(cos: f64, a: f64) -> f64 {
    if cos <= 0.0 {
        return 0.0;
    }
    1.0 / (1.0 + ggx_lambda(cos, a.max(MIN_ROUGHNESS)))
}

/// Height-correlated Smith G2 = 1/(1 + Λ(v) + Λ(l)) for GGX.
#[inline]
pub fn g2_ggx_correlated(n_v: f64, n_l: f64, a: f64) -> f64 {
    if n_v <= 0.0 || n_l <= 0.0 {
        return 0.0;
    }
    let a = a.max(MIN_ROUGHNESS);
    1.0 / (1.0 + ggx_lambda(n_v, a) + ggx_lambda(n_l, a))
}

/// G of `dist` (its fixed pairing).
#[inline]
pub fn g(dist: Distribution, n_h: f64, n_v: f64, n_l: f64, v_h: f64, r: f64) -> f64 {
    match dist {
        Distribution::Beckmann => g_cook_torrance(n_h, n_v, n_l, v_h),
        Distribution::Ggx => g2_ggx_correlated(n_v, n_l, r),
    }
}

/// Schlick's Fresnel F = F0 + (1 − F0)(1 − v·h)⁵, per channel.
#[inline]
pub fn fresnel_schlick(f0: [f64; 3], v_h: f64) -> [f64; 3] {
    let c = (1.0 - v_h.clamp(0.0, 1.0)).powi(5);
    [
        f0[0] + (1.0 - f0[0]) * c,
        f0[1] + (1.0 - f0[1]) * c,
        f0[2] + (1.0 - f0[2]) * c,
    ]
}

/// Exact unpolarised Fresnel reflectance of a dielectric interface for incidence cosine
/// `cos_i` (> 0 on the side the light comes from) and relative IOR `eta` = η_t/η_i.
/// Returns (R, cos_t); R = 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f64, eta: f64) -> (f64, f64) {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let sin2_t = (1.0 - cos_i * cos_i) / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, 0.0);
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    (0.5 * (rs * rs + rp * rp), cos_t)
}

/// The microfacet specular BRDF F·D·G / (4 (n·l)(n·v)) for unit local vectors (n = +Z),
/// per channel; 0 when either direction is below the surface.
pub fn specular(
    dist: Distribution,
    r: f64,
    f0: [f64; 3],
    wo: glam::DVec3,
    wi: glam::DVec3,
) -> [f64; 3] {
    let (n_v, n_l) = (wo.z, wi.z);
    if n_v <= 0.0 || n_l <= 0.0 {
        return [0.0; 3];
    }
    let h = (wo + wi).normalize();
    let v_h = wo.dot(h);
    let dg = d(dist, h.z, r) * g(dist, h.z, n_v, n_l, v_h, r) / (4.0 * n_l * n_v);
    let f = fresnel_schlick(f0, v_h);
    [f[0] * dg, f[1] * dg, f[2] * dg]
}
