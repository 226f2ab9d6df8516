//! Specular occlusion from a shadowed PRT transfer: the share of a specular lobe that a
//! surface point's unoccluded directions let through (docs/realtime.md, "Specular
//! occlusion").
//!
//! A shadowed transfer holds T_i = ∫ V(ω) max(n·ω, 0) Y_i(ω) dω. Read at the lobe's
//! direction r after both are low-passed by the lobe, T over the unoccluded transfer
//! T⁰_i = A_l Y_i(n) (A_l of the clamped cosine, `sh::irradiance::cosine_lobe`) is the visible share of the lobe; the
//! cosine and the horizon, which the BRDF's own terms already account for, cancel in the
//! ratio. The lobe is a Gaussian of variance 2m² per axis (Beckmann m, small-slope
//! limit: the half vector's slopes have variance m²/2, and reflection doubles angles),
//! whose SH band factor is exp(−l(l+1)m²).

use crate::sh::basis;
use crate::sh::irradiance::cosine_lobe;
use glam::DVec3;
use std::f64::consts::PI;

/// The visible share (0..=1) of the specular lobe around unit `r` (Beckmann `m`) at a
/// point with unit normal `n` and shadowed transfer `t` of SH order `order`
/// ((order+1)² coefficients, docs/conventions.md basis). 1 where the lobe meets no
/// occluder.
pub fn transfer_specular_visibility(t: &[f64], order: usize, n: DVec3, r: DVec3, m: f64) -> f64 {
    let y = basis::eval(order, r.to_array());
    let x = n.dot(r);
    let (mut occluded, mut open) = (0.0, 0.0);
    for l in 0..=order {
        let g = (-((l * (l + 1)) as f64) * m * m).exp();
        let band: f64 = (l * l..(l + 1) * (l + 1)).map(|i| t[i] * y[i]).sum();
        occluded += g * band;
        open += g * cosine_lobe(l) * (2 * l + 1) as f64 / (4.0 * PI) * legendre(l, x);
    }
    if open <= 1e-4 {
        return 1.0;
    }
    (occluded / open).clamp(0.0, 1.0)
}

/// The Legendre polynomial P_l(x).
fn legendre(l: usize, x: f64) -> f64 {
    let (mut p0, mut p1) = (1.0, x);
    if l == 0 {
        return p0;
    }
    for k in 2..=l {
        let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
        p0 = p1;
        p1 = p2;
    }
    p1
}
