//! The DFG table, the second factor of the split sum (Karis 2013), with the single-scatter
//! directional albedo for multiple-scattering compensation (Turquin 2019; Fdez-Agüera 2019).
//!
//! For view cosine μ = n·v and roughness r, with Schlick F = F0 + (1−F0)F_c, F_c = (1−v·h)⁵:
//!   A(μ, r) = ∫ f_ss/F · (1 − F_c) (n·l) dl,   B(μ, r) = ∫ f_ss/F · F_c (n·l) dl,
//!   E_ss(μ, r) = ∫ f_ss|_{F=1} (n·l) dl = A + B,
//! so the split-sum specular is prefiltered(r)·(F0·A + B), and shading multiplies it by
//! the compensation 1 + F0(1/E_ss − 1). Texel (i, j) of an N×N table holds μ = i/(N−1)
//! (column) and r = j/(N−1) (row, top row = r = 0), so both ends of each axis are
//! stored exactly; a shader samples it at uv = (x·(N−1) + 0.5)/N for x = μ, r. Lookups are
//! bilinear, clamped. μ = 0 is evaluated at μ = 10⁻⁴. Integrals by N_s Hammersley half vectors h ~ D(h)(n·h):
//! weight f·(n·l)/pdf(l) = G (v·h) / ((n·h)(n·v)).

use crate::brdf::microfacet::{g, Distribution};
use crate::brdf::sampling::half_vector;
use crate::brdf::sequence::hammersley;
use glam::DVec3;
use rayon::prelude::*;

/// An N×N DFG table: entries [A, B, E_ss], row-major, row = roughness.
#[derive(Clone, Debug)]
pub struct DfgTable {
    /// Edge of the table (N×N over (N·V, roughness)).
    pub size: usize,
    /// Microfacet distribution it was integrated for.
    pub distribution: Distribution,
    /// Row-major texels (A, B, E_ss).
    pub data: Vec<[f64; 3]>,
}

/// The `samples` Hammersley half vectors of roughness `r` (they do not depend on μ).
pub fn half_vectors(dist: Distribution, r: f64, samples: u32) -> Vec<DVec3> {
    (0..samples)
        .map(|i| half_vector(dist, hammersley(i, samples), r).dir)
        .collect()
}

/// (A, B, E_ss) at one (μ, r) from the half vectors of [`half_vectors`].
pub fn dfg_entry_with(dist: Distribution, n_v: f64, r: f64, hs: &[DVec3]) -> [f64; 3] {
    let n_v = n_v.clamp(1e-4, 1.0);
    let v = DVec3::new((1.0 - n_v * n_v).sqrt(), 0.0, n_v);
    let (mut a, mut b) = (0.0, 0.0);
    for h in hs {
        let v_h = v.dot(*h);
        let l = 2.0 * v_h * *h - v;
        if l.z <= 0.0 || v_h <= 0.0 {
            continue;
        }
        let w = g(dist, h.z, n_v, l.z, v_h, r) * v_h / (h.z * n_v);
        let fc = (1.0 - v_h).powi(5);
        a += (1.0 - fc) * w;
        b += fc * w;
    }
    let n = hs.len() as f64;
    [a / n, b / n, (a + b) / n]
}

/// (A, B, E_ss) at one (μ, r) by `samples` Hammersley half vectors.
pub fn dfg_entry(dist: Distribution, n_v: f64, r: f64, samples: u32) -> [f64; 3] {
    dfg_entry_with(dist, n_v, r, &half_vectors(dist, r, samples))
}

/// A size×size grid of (A, B, E_ss), row-major: texel (i, j) at μ = `n_v(i)` and
/// roughness `roughness(j)` (rows in parallel; each row's half vectors are drawn once).
pub fn dfg_grid(
    size: usize,
    dist: Distribution,
    samples: u32,
    n_v: impl Fn(usize) -> f64 + Sync,
    roughness: impl Fn(usize) -> f64 + Sync,
) -> Vec<[f64; 3]> {
    let rows: Vec<Vec<[f64; 3]>> = (0..size)
        .into_par_iter()
        .map(|j| {
            let r = roughness(j);
            let hs = half_vectors(dist, r, samples);
            (0..size)
                .map(|i| dfg_entry_with(dist, n_v(i), r, &hs))
                .collect()
        })
        .collect();
    rows.into_iter().flatten().collect()
}

/// The full table: texel (i, j) at μ = i/(N−1) (at least 1e-4), r = j/(N−1).
pub fn dfg_table(size: usize, dist: Distribution, samples: u32) -> DfgTable {
    let n = (size.max(2) - 1) as f64;
    DfgTable {
        size,
        distribution: dist,
        data: dfg_grid(
            size,
            dist,
            samples,
            |i| (i as f64 / n).max(1e-4),
            |j| j as f64 / n,
        ),
    }
}

impl DfgTable {
    /// Bilinear lookup at (μ, r).
    pub fn lookup(&self, n_v: f64, r: f64) -> [f64; 3] {
        let n = (self.size.max(2) - 1) as f64;
        let x = (n_v * n).clamp(0.0, n);
        let y = (r * n).clamp(0.0, n);
        let (x0, y0) = (x.floor() as usize, y.floor() as usize);
        let (x1, y1) = ((x0 + 1).min(self.size - 1), (y0 + 1).min(self.size - 1));
        let (fx, fy) = (x - x0 as f64, y - y0 as f64);
        let at = |x: usize, y: usize| self.data[y * self.size + x];
        let mut out = [0.0; 3];
        for c in 0..3 {
            let top = at(x0, y0)[c] * (1.0 - fx) + at(x1, y0)[c] * fx;
            let bot = at(x0, y1)[c] * (1.0 - fx) + at(x1, y1)[c] * fx;
            out[c] = top * (1.0 - fy) + bot * fy;
        }
        out
    }
}

/// Multiple-scattering compensation factor 1 + F0(1/E_ss − 1) (per channel of F0).
#[inline]
pub fn multiscatter_factor(f0: [f64; 3], e_ss: f64) -> [f64; 3] {
    let k = 1.0 / e_ss.max(1e-6) - 1.0;
    [1.0 + f0[0] * k, 1.0 + f0[1] * k, 1.0 + f0[2] * k]
}
