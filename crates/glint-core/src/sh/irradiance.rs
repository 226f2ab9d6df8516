//! Irradiance from radiance SH: convolution with the clamped cosine max(0, n·ω).
//!
//! By the Funk–Hecke theorem E_lm = A_l L_lm with A_0 = π, A_1 = 2π/3, A_l = 0 for odd
//! l > 1 and, for even l ≥ 2,
//!   A_l = 2π (−1)^{l/2−1} / ((l+2)(l−1)) · l! / (2^l ((l/2)!)²)
//! (A_2 = π/4, A_4 = −π/24, ...; Ramamoorthi & Hanrahan 2001, eq. 8 and 9).

use super::{index, Kind, ShCoeffs};

/// A_l, the clamped-cosine kernel's SH coefficient for band l (see the module doc).
pub fn cosine_lobe(l: usize) -> f64 {
    use std::f64::consts::PI;
    match l {
        0 => PI,
        1 => 2.0 * PI / 3.0,
        l if l % 2 == 1 => 0.0,
        l => {
            let half = l / 2;
            let sign = if half % 2 == 1 { 1.0 } else { -1.0 }; // (−1)^{l/2−1}
                                                               // l! / (2^l (l/2)!²) = C(l, l/2) / 2^l, computed as a product to stay exact.
            let mut binom_over_pow = 1.0;
            for k in 1..=half {
                binom_over_pow *= (half + k) as f64 / (k as f64 * 4.0);
            }
            2.0 * PI * sign / ((l + 2) as f64 * (l - 1) as f64) * binom_over_pow
        }
    }
}

/// The Ramamoorthi–Hanrahan 4×4 matrices (one per channel) of order-2 radiance
/// coefficients: E(n) = (n, 1)ᵀ M (n, 1) for unit n = (x, y, z), their eq. 12.
pub fn rh_matrices(radiance: &ShCoeffs) -> [[[f64; 4]; 4]; 3] {
    assert_eq!(
        radiance.kind,
        Kind::Radiance,
        "RH matrices take radiance coefficients"
    );
    assert!(radiance.order >= 2, "RH matrices need bands 0..2");
    const C1: f64 = 0.429043;
    const C2: f64 = 0.511664;
    const C3: f64 = 0.743125;
    const C4: f64 = 0.886227;
    const C5: f64 = 0.247708;
    let mut out = [[[0.0; 4]; 4]; 3];
    for (ch, m) in out.iter_mut().enumerate() {
        let l = |l: usize, mm: i64| radiance.coeffs[index(l, mm)][ch];
        *m = [
            [C1 * l(2, 2), C1 * l(2, -2), C1 * l(2, 1), C2 * l(1, 1)],
            [C1 * l(2, -2), -C1 * l(2, 2), C1 * l(2, -1), C2 * l(1, -1)],
            [C1 * l(2, 1), C1 * l(2, -1), C3 * l(2, 0), C2 * l(1, 0)],
            [
                C2 * l(1, 1),
                C2 * l(1, -1),
                C2 * l(1, 0),
                C4 * l(0, 0) - C5 * l(2, 0),
            ],
        ];
    }
    out
}

/// Evaluates (n, 1)ᵀ M (n, 1).
pub fn eval_rh(m: &[[f64; 4]; 4], n: [f64; 3]) -> f64 {
    let v = [n[0], n[1], n[2], 1.0];
    let mut e = 0.0;
    for i in 0..4 {
        for j in 0..4 {
            e += v[i] * m[i][j] * v[j];
        }
    }
    e
}
