//! The real spherical-harmonic basis (docs/conventions.md §SH).
//!
//! Real, orthonormal, without the Condon–Shortley phase, on world (x, y, z), index
//! l² + l + m:
//!   Y_l0 = K_l0 P_l^0(z),
//!   Y_lm = √2 K_lm P_l^m(z) cos(mφ)   (m > 0),
//!   Y_lm = √2 K_l|m| P_l^|m|(z) sin(|m|φ)   (m < 0),
//! with K_lm = √((2l+1)/(4π) · (l−m)!/(l+m)!), φ = atan2(y, x), P_l^m without (−1)^m.
//! Band 1 is 0.488603·(y, z, x). The general path uses the associated-Legendre
//! recurrence with the sin^m θ factor carried by Re/Im (x + iy)^m, so no trigonometry.

/// Number of coefficients of bands 0..=order.
#[inline]
pub const fn num_coeffs(order: usize) -> usize {
    (order + 1) * (order + 1)
}

/// Index of (l, m).
#[inline]
pub const fn index(l: usize, m: i64) -> usize {
    ((l * l + l) as i64 + m) as usize
}

/// Highest order the general evaluator supports.
pub const MAX_ORDER: usize = 16;

/// K_lm = √((2l+1)/(4π) · (l−m)!/(l+m)!) for m ≥ 0.
pub fn k_lm(l: usize, m: usize) -> f64 {
    let mut ratio = 1.0; // (l-m)!/(l+m)!
    for k in (l - m + 1)..=(l + m) {
        ratio /= k as f64;
    }
    ((2 * l + 1) as f64 / (4.0 * std::f64::consts::PI) * ratio).sqrt()
}

/// Normalisation constants for bands 0..=order, per coefficient index, with the √2 of
/// m ≠ 0 included.
pub fn normalisation(order: usize) -> Vec<f64> {
    let mut k = vec![0.0; num_coeffs(order)];
    for l in 0..=order {
        k[index(l, 0)] = k_lm(l, 0);
        for m in 1..=l {
            let v = std::f64::consts::SQRT_2 * k_lm(l, m);
            k[index(l, m as i64)] = v;
            k[index(l, -(m as i64))] = v;
        }
    }
    k
}

/// Evaluates every basis function of bands 0..=order at unit direction `d` into `out`
/// (length ≥ (order+1)²), using precomputed [`normalisation`] constants `k`.
pub fn eval_with(order: usize, k: &[f64], d: [f64; 3], out: &mut [f64]) {
    if order == 2 {
        return eval_with_order2(k, d, out);
    }
    let [x, y, z] = d;
    // Q_l^m(z) = P_l^m(z) / sin^m θ by the standard recurrence in l, for each m.
    // (x + iy)^m = sin^m θ · e^{imφ} supplies the rest.
    let (mut cm, mut sm) = (1.0f64, 0.0f64); // Re, Im of (x + iy)^m
    let mut pmm = 1.0f64; // Q_m^m = (2m−1)!!
    for m in 0..=order {
        if m > 0 {
            pmm *= (2 * m - 1) as f64;
            let c = cm * x - sm * y;
            let s = sm * x + cm * y;
            cm = c;
            sm = s;
        }
        let mut p_prev = 0.0;
        let mut p = pmm;
        for l in m..=order {
            if l == m + 1 {
                p_prev = p;
                p = z * (2 * m + 1) as f64 * pmm;
            } else if l > m + 1 {
                let next =
                    ((2 * l - 1) as f64 * z * p - (l + m - 1) as f64 * p_prev) / (l - m) as f64;
                p_prev = p;
                p = next;
            }
            if m == 0 {
                out[index(l, 0)] = k[index(l, 0)] * p;
            } else {
                let kk = k[index(l, m as i64)] * p;
                out[index(l, m as i64)] = kk * cm;
                out[index(l, -(m as i64))] = kk * sm;
            }
        }
    }
}

/// [`eval_with`] at order 2 (the paper's 9 coefficients, the PRT bake's inner loop): the
/// recurrence's operations written out, in its order, so the values are the same bits.
#[inline]
fn eval_with_order2(k: &[f64], d: [f64; 3], out: &mut [f64]) {
    let [x, y, z] = d;
    let out = &mut out[..9];
    out[0] = k[0] * 1.0;
    // m = 0: Q_1 = z, Q_2 = (3z·z − 1)/2.
    let q1 = z * 1.0 * 1.0;
    out[2] = k[2] * q1;
    out[6] = k[6] * ((3.0 * z * q1 - 1.0 * 1.0) / 2.0);
    // m = 1: (x + iy)¹, Q_1^1 = 1, Q_2^1 = 3z.
    let (c1, s1) = (1.0 * x - 0.0 * y, 0.0 * x + 1.0 * y);
    let kk = k[3] * 1.0;
    out[3] = kk * c1;
    out[1] = kk * s1;
    let kk = k[7] * (z * 3.0 * 1.0);
    out[7] = kk * c1;
    out[5] = kk * s1;
    // m = 2: (x + iy)², Q_2^2 = 3.
    let (c2, s2) = (c1 * x - s1 * y, s1 * x + c1 * y);
    let kk = k[8] * (1.0 * 3.0);
    out[8] = kk * c2;
    out[4] = kk * s2;
}

/// Evaluates bands 0..=order at unit direction `d` (allocates the constants; use
/// [`eval_with`] in loops).
pub fn eval(order: usize, d: [f64; 3]) -> Vec<f64> {
    assert!(order <= MAX_ORDER, "SH order {order} above {MAX_ORDER}");
    let k = normalisation(order);
    let mut out = vec![0.0; num_coeffs(order)];
    eval_with(order, &k, d, &mut out);
    out
}

/// Bands 0..=2, hand-unrolled (the constants of docs/conventions.md).
#[inline]
pub fn eval_order2(d: [f64; 3]) -> [f64; 9] {
    let [x, y, z] = d;
    [
        0.282_094_791_773_878_14,
        0.488_602_511_902_919_9 * y,
        0.488_602_511_902_919_9 * z,
        0.488_602_511_902_919_9 * x,
        1.092_548_430_592_079_2 * x * y,
        1.092_548_430_592_079_2 * y * z,
        0.315_391_565_252_520_05 * (3.0 * z * z - 1.0),
        1.092_548_430_592_079_2 * x * z,
        0.546_274_215_296_039_6 * (x * x - y * y),
    ]
}
