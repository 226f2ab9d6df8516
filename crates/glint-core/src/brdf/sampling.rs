//! Importance sampling of each lobe. Every sampler returns the sampled direction together
//! with its pdf (per unit solid angle), in the local frame (n = +Z); `u` is in [0, 1)².

use super::microfacet::{beckmann_d, g1_ggx, ggx_d, Distribution};
use glam::DVec3;
use std::f64::consts::PI;

/// A sampled direction and its pdf with respect to solid angle.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Sampled direction (unit, world frame).
    pub dir: DVec3,
    /// Its probability density, per steradian.
    pub pdf: f64,
}

/// Cosine-weighted hemisphere: pdf = cos θ/π (Malley's method).
pub fn cosine_hemisphere(u: [f64; 2]) -> Sample {
    let r = u[0].sqrt();
    let phi = 2.0 * PI * u[1];
    let z = (1.0 - u[0]).max(0.0).sqrt();
    Sample {
        dir: DVec3::new(r * phi.cos(), r * phi.sin(), z),
        pdf: z / PI,
    }
}

/// (sin 2πu, cos 2πu) in f32 for u = `bits`/2³², without a call into libm: the
/// quadrant q = round(4u) and the remainder θ = (4u − q)·π/2 ∈ [−π/4, π/4] come from the
/// bits exactly, the Taylor polynomials of degree 9 (sine) and 8 (cosine) are exact to
/// < 2·10⁻⁹ there, and the quadrant's rotation is applied by selects. Error < 2.5·10⁻⁷
/// (tested over 2²⁰ u).
#[inline(always)]
pub fn sin_cos_2pi(bits: u32) -> (f32, f32) {
    // 4u in 2.30 fixed point, rounded to the nearest quadrant (mod 4: the wrap of the
    // 32-bit sum takes q = 4 to 0), and the remainder 4u − q in [−½, ½) as a 2.30
    // fixed-point i32 (exact in 32 bits; 32-bit lanes vectorise).
    let q = bits.wrapping_add(1 << 29) >> 30;
    let rem = (bits.wrapping_sub(q << 30) as i32) as f32 * (1.0 / 1_073_741_824.0);
    let t = rem * std::f32::consts::FRAC_PI_2;
    let t2 = t * t;
    let s = t
        * (1.0
            + t2 * (-1.0 / 6.0
                + t2 * (1.0 / 120.0 + t2 * (-1.0 / 5040.0 + t2 * (1.0 / 362_880.0)))));
    let c = 1.0 + t2 * (-0.5 + t2 * (1.0 / 24.0 + t2 * (-1.0 / 720.0 + t2 * (1.0 / 40_320.0))));
    let q = q & 3;
    let (a, b) = if q & 1 != 0 { (s, c) } else { (c, s) };
    let cos = if q == 1 || q == 2 { -a } else { a };
    let sin = if q >= 2 { -b } else { b };
    (sin, cos)
}

/// [`cosine_hemisphere`] in f32 for `u` given as 32-bit fixed-point fractions (the
/// Sobol bits): the local direction (r cos φ, r sin φ, √(1−u₀)) with r = √u₀, φ = 2πu₁,
/// u₀ cut to f32's 24 bits.
#[inline(always)]
pub fn cosine_hemisphere_f32(bits: [u32; 2]) -> [f32; 3] {
    let u0 = (bits[0] >> 8) as f32 * (1.0 / 16_777_216.0);
    let r = u0.sqrt();
    let (s, c) = sin_cos_2pi(bits[1]);
    [r * c, r * s, (1.0 - u0).max(0.0).sqrt()]
}

/// [`cosine_hemisphere_f32`] of points `first`, `first` + 1, … of `sequence`, one per
/// entry of `x`, `y`, `z` (equal lengths): the same bits as one call per point, in
/// blocks whose loops the compiler vectorises (with AVX2 where the CPU has it).
pub fn cosine_hemisphere_f32_batch(
    sequence: &super::sequence::SobolOwen,
    first: u32,
    x: &mut [f32],
    y: &mut [f32],
    z: &mut [f32],
) {
    assert!(x.len() == y.len() && y.len() == z.len());
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked above).
        return unsafe { cosine_batch_avx2(sequence, first, x, y, z) };
    }
    cosine_batch(sequence, first, x, y, z)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn cosine_batch_avx2(
    sequence: &super::sequence::SobolOwen,
    first: u32,
    x: &mut [f32],
    y: &mut [f32],
    z: &mut [f32],
) {
    cosine_batch(sequence, first, x, y, z)
}

/// The loops of [`cosine_hemisphere_f32_batch`]: the Sobol bits of a block, then its
/// directions, each a straight-line loop over arrays.
#[inline(always)]
fn cosine_batch(
    sequence: &super::sequence::SobolOwen,
    first: u32,
    x: &mut [f32],
    y: &mut [f32],
    z: &mut [f32],
) {
    const BLOCK: usize = 64;
    let (mut b0, mut b1) = ([0u32; BLOCK], [0u32; BLOCK]);
    for (k, ((xs, ys), zs)) in x
        .chunks_mut(BLOCK)
        .zip(y.chunks_mut(BLOCK))
        .zip(z.chunks_mut(BLOCK))
        .enumerate()
    {
        let base = first.wrapping_add((k * BLOCK) as u32);
        let n = xs.len();
        for j in 0..n {
            [b0[j], b1[j]] = sequence.bits(base.wrapping_add(j as u32));
        }
        for j in 0..n {
            [xs[j], ys[j], zs[j]] = cosine_hemisphere_f32([b0[j], b1[j]]);
        }
    }
}

/// Pdf of [`cosine_hemisphere`].
pub fn cosine_hemisphere_pdf(wi: DVec3) -> f64 {
    wi.z.max(0.0) / PI
}

/// Beckmann half vector: tan²θ_h = −m² ln(1 − u₀), φ = 2πu₁; pdf_h = D(h) cos θ_h.
pub fn beckmann_half_vector(u: [f64; 2], m: f64) -> Sample {
    let tan2 = -m * m * (1.0 - u[0]).max(1e-300).ln();
    let cos = 1.0 / (1.0 + tan2).sqrt();
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * u[1];
    let h = DVec3::new(sin * phi.cos(), sin * phi.sin(), cos);
    Sample {
        dir: h,
        pdf: beckmann_d(cos, m) * cos,
    }
}

/// GGX visible-normal sampling (Heitz 2018): h ~ G1(wo) max(0, wo·h) D(h) / wo.z.
pub fn ggx_visible_normal(wo: DVec3, a: f64, u: [f64; 2]) -> Sample {
    let a = a.max(super::microfacet::MIN_ROUGHNESS);
    let vh = DVec3::new(a * wo.x, a * wo.y, wo.z).normalize();
    let lensq = vh.x * vh.x + vh.y * vh.y;
    let t1 = if lensq > 0.0 {
        DVec3::new(-vh.y, vh.x, 0.0) / lensq.sqrt()
    } else {
        DVec3::X
    };
    let t2 = vh.cross(t1);
    let r = u[0].sqrt();
    let phi = 2.0 * PI * u[1];
    let p1 = r * phi.cos();
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
    let nh = t1 * p1 + t2 * p2 + vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
    let h = DVec3::new(a * nh.x, a * nh.y, nh.z.max(1e-12)).normalize();
    Sample {
        dir: h,
        pdf: ggx_visible_normal_pdf(wo, h, a),
    }
}

/// Pdf of [`ggx_visible_normal`] for half vector `h`.
pub fn ggx_visible_normal_pdf(wo: DVec3, h: DVec3, a: f64) -> f64 {
    if wo.z <= 0.0 {
        return 0.0;
    }
    g1_ggx(wo.z, a) * wo.dot(h).max(0.0) * ggx_d(h.z, a) / wo.z
}

/// A reflected direction sampled through the microfacet half vector, with its pdf:
/// pdf(wi) = pdf(h) / (4 |wo·h|). `dir.z` ≤ 0 means the sample left the hemisphere.
pub fn microfacet_reflection(dist: Distribution, wo: DVec3, r: f64, u: [f64; 2]) -> Sample {
    let h = match dist {
        Distribution::Beckmann => beckmann_half_vector(u, r.max(super::microfacet::MIN_ROUGHNESS)),
        Distribution::Ggx => ggx_visible_normal(wo, r, u),
    };
    let wo_h = wo.dot(h.dir);
    let wi = 2.0 * wo_h * h.dir - wo;
    Sample {
        dir: wi,
        pdf: if wo_h > 0.0 {
            h.pdf / (4.0 * wo_h)
        } else {
            0.0
        },
    }
}

/// Pdf of [`microfacet_reflection`] producing `wi`.
pub fn microfacet_reflection_pdf(dist: Distribution, wo: DVec3, wi: DVec3, r: f64) -> f64 {
    let h = (wo + wi).normalize_or_zero();
    let wo_h = wo.dot(h);
    if h == DVec3::ZERO || wo_h <= 0.0 {
        return 0.0;
    }
    let ph = match dist {
        Distribution::Beckmann => {
            beckmann_d(h.z, r.max(super::microfacet::MIN_ROUGHNESS)) * h.z.max(0.0)
        }
        Distribution::Ggx => ggx_visible_normal_pdf(wo, h, r),
    };
    ph / (4.0 * wo_h)
}

/// GGX half vector from D(h)·cos θ_h: tan²θ_h = α² u₀/(1 − u₀), φ = 2πu₁;
/// pdf_h = D(h) cos θ_h. (With n = v, as in the split-sum prefilter.)
pub fn ggx_half_vector(u: [f64; 2], a: f64) -> Sample {
    let a = a.max(super::microfacet::MIN_ROUGHNESS);
    let tan2 = a * a * u[0] / (1.0 - u[0]).max(1e-300);
    let cos = 1.0 / (1.0 + tan2).sqrt();
    let sin = (1.0 - cos * cos).max(0.0).sqrt();
    let phi = 2.0 * PI * u[1];
    Sample {
        dir: DVec3::new(sin * phi.cos(), sin * phi.sin(), cos),
        pdf: ggx_d(cos, a) * cos,
    }
}

/// Half vector distributed as D(h)·cos θ_h for either model.
pub fn half_vector(dist: Distribution, u: [f64; 2], r: f64) -> Sample {
    match dist {
        Distribution::Beckmann => beckmann_half_vector(u, r.max(super::microfacet::MIN_ROUGHNESS)),
        Distribution::Ggx => ggx_half_vector(u, r),
    }
}
