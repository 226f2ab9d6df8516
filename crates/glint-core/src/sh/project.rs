//! Projection of an environment map onto SH: L_lm = Σ_texels L_i Y_lm(ω_i) ΔΩ_i, with the
//! exact texel solid angles of [`crate::envmap`] and each texel's radiance constant over
//! its cell (the same quadrature the brute-force reference uses).
//!
//! Lat-long maps take a separable fast path: along a row θ is fixed, so every Y_lm is a
//! trigonometric polynomial of degree ≤ order in φ. Per row we form the 2·order+1 Fourier
//! moments Σ_i L_i cos(kφ_i), Σ_i L_i sin(kφ_i) (one multiply-add per channel and moment,
//! laid out so the compiler vectorises it), and combine them with the Fourier
//! coefficients of Y_lm on that row (an exact DFT of 2·order+2 samples). This is the same
//! sum as the direct one, in (2·order+1)·3 multiply-adds per texel instead of
//! (order+1)²·3. Other layouts evaluate the basis per texel.
//!
//! Determinism: each row's contribution is computed alone (f32 lanes flushed to f64 every
//! 64 texels, then f64), rows are summed in row order; the result has the same bits for
//! any thread count.

use super::basis;
use super::{Kind, ShCoeffs};
use crate::envmap::{latlong, EnvMap, Layout};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Projects `env` onto bands 0..=order (radiance coefficients).
pub fn project(env: &EnvMap, order: usize) -> ShCoeffs {
    assert!(order <= basis::MAX_ORDER, "SH order {order} above {}", basis::MAX_ORDER);
    let n = basis::num_coeffs(order);
    let rows: Vec<Vec<[f64; 3]>> = if env.layout() == Layout::LatLong {
        project_latlong_rows(env, order)
    } else {
        project_generic_rows(env, order)
    };
    let mut coeffs = vec![[0.0f64; 3]; n];
    for r in &rows {
        for (c, v) in coeffs.iter_mut().zip(r) {
            for ch in 0..3 {
                c[ch] += v[ch];
            }
        }
    }
    ShCoeffs { order, kind: Kind::Radiance, coeffs }
}

/// Per-row contributions for cube and probe layouts.
fn project_generic_rows(env: &EnvMap, order: usize) -> Vec<Vec<[f64; 3]>> {
    let n = basis::num_coeffs(order);
    let k = basis::normalisation(order);
    let jobs: Vec<(usize, usize)> = env
        .images()
        .iter()
        .enumerate()
        .flat_map(|(i, img)| (0..img.height).map(move |y| (i, y)))
        .collect();
    jobs.par_iter()
        .map(|&(i, y)| {
            let img = &env.images()[i];
            let mut dirs = vec![[0.0; 3]; img.width];
            let mut omegas = vec![0.0; img.width];
            env.row_geometry(i, y, &mut dirs, &mut omegas);
            let mut acc = vec![[0.0f64; 3]; n];
            let mut ybuf = vec![0.0; n];
            for ((p, d), o) in img.row(y).iter().zip(&dirs).zip(&omegas) {
                if *o == 0.0 {
                    continue;
                }
                if order <= 2 {
                    let y2 = basis::eval_order2(*d);
                    ybuf[..n].copy_from_slice(&y2[..n]);
                } else {
                    basis::eval_with(order, &k, *d, &mut ybuf);
                }
                let w = [p[0] as f64 * o, p[1] as f64 * o, p[2] as f64 * o];
                for (a, yv) in acc.iter_mut().zip(&ybuf) {
                    for ch in 0..3 {
                        a[ch] += w[ch] * yv;
                    }
                }
            }
            acc
        })
        .collect()
}

/// Lanes of the vectorised dot product: 8 texels × RGB.
const LANES: usize = 24;
/// Chunks summed in f32 before a flush to f64 (64 texels).
const FLUSH: usize = 8;

/// Σ row[k]·w[k], split by channel k mod 3, for interleaved RGB `row`.
#[inline]
fn weighted_sum_rgb(row: &[f32], w: &[f32]) -> [f64; 3] {
    debug_assert_eq!(row.len(), w.len());
    let mut total = [0f64; LANES];
    let full = row.len() / LANES;
    let mut chunk = 0;
    while chunk < full {
        let end = (chunk + FLUSH).min(full);
        let mut acc = [0f32; LANES];
        for c in chunk..end {
            let r: &[f32; LANES] = row[c * LANES..(c + 1) * LANES].try_into().unwrap();
            let t: &[f32; LANES] = w[c * LANES..(c + 1) * LANES].try_into().unwrap();
            for k in 0..LANES {
                acc[k] += r[k] * t[k];
            }
        }
        for k in 0..LANES {
            total[k] += acc[k] as f64;
        }
        chunk = end;
    }
    for (k, (r, t)) in row[full * LANES..].iter().zip(&w[full * LANES..]).enumerate() {
        total[k] += (*r as f64) * (*t as f64);
    }
    let mut out = [0f64; 3];
    for (k, v) in total.iter().enumerate() {
        out[k % 3] += v;
    }
    out
}

/// Column tables for the lat-long fast path: for k = 0..=order, cos(kφ_i) and (k ≥ 1)
/// sin(kφ_i), each value repeated for the three channels.
struct ColumnTables {
    cos: Vec<Vec<f32>>,
    sin: Vec<Vec<f32>>,
}

fn column_tables(w: usize, order: usize) -> ColumnTables {
    let mut cos = Vec::with_capacity(order + 1);
    let mut sin = Vec::with_capacity(order + 1);
    for k in 0..=order {
        let mut c = Vec::with_capacity(3 * w);
        let mut s = Vec::with_capacity(3 * w);
        for i in 0..w {
            let phi = latlong::column_phi(w, i as f64);
            let (sv, cv) = (k as f64 * phi).sin_cos();
            for _ in 0..3 {
                c.push(cv as f32);
                s.push(sv as f32);
            }
        }
        cos.push(c);
        sin.push(s);
    }
    ColumnTables { cos, sin }
}

/// Fourier coefficients in φ of every Y_q on the lat-long row at polar angle θ:
/// Y_q(θ, φ) = a[q][0] + Σ_k a[q][k] cos kφ + b[q][k] sin kφ, exact from P = 2·order+2
/// equally spaced samples (the highest frequency, order, is below P/2).
fn row_fourier(order: usize, k_norm: &[f64], theta: f64) -> (Vec<f64>, Vec<f64>) {
    let n = basis::num_coeffs(order);
    let p = 2 * order + 2;
    let h = order + 1;
    let mut a = vec![0.0; n * h];
    let mut b = vec![0.0; n * h];
    let mut y = vec![0.0; n];
    for s in 0..p {
        let phi = 2.0 * PI * s as f64 / p as f64;
        basis::eval_with(order, k_norm, latlong::direction(theta, phi), &mut y);
        for k in 0..h {
            let (sk, ck) = (k as f64 * phi).sin_cos();
            let scale = if k == 0 { 1.0 } else { 2.0 } / p as f64;
            for q in 0..n {
                a[q * h + k] += scale * y[q] * ck;
                b[q * h + k] += scale * y[q] * sk;
            }
        }
    }
    (a, b)
}

fn project_latlong_rows(env: &EnvMap, order: usize) -> Vec<Vec<[f64; 3]>> {
    let img = &env.images()[0];
    let (w, hgt) = (img.width, img.height);
    let rows = env.rows();
    let n = basis::num_coeffs(order);
    let h = order + 1;
    let tables = column_tables(w, order);
    let k_norm = basis::normalisation(order);
    let flat = img.as_flat();
    (0..hgt)
        .into_par_iter()
        .map(|j| {
            let omega = latlong::texel_solid_angle(rows, w, hgt, j);
            let row = &flat[3 * w * j..3 * w * (j + 1)];
            let mut mc = vec![[0f64; 3]; h];
            let mut ms = vec![[0f64; 3]; h];
            for k in 0..h {
                mc[k] = weighted_sum_rgb(row, &tables.cos[k]);
                if k > 0 {
                    ms[k] = weighted_sum_rgb(row, &tables.sin[k]);
                }
            }
            let theta = latlong::row_theta(rows, hgt, j as f64);
            let (a, b) = row_fourier(order, &k_norm, theta);
            let mut acc = vec![[0f64; 3]; n];
            for q in 0..n {
                for k in 0..h {
                    let (aq, bq) = (a[q * h + k], b[q * h + k]);
                    for ch in 0..3 {
                        acc[q][ch] += aq * mc[k][ch] + bq * ms[k][ch];
                    }
                }
                for ch in 0..3 {
                    acc[q][ch] *= omega;
                }
            }
            acc
        })
        .collect()
}

/// Plain per-texel projection of a lat-long map (no separable trick), for tests and
/// benchmarks of the fast path.
pub fn project_direct(env: &EnvMap, order: usize) -> ShCoeffs {
    let rows = project_generic_rows(env, order);
    let mut coeffs = vec![[0.0f64; 3]; basis::num_coeffs(order)];
    for r in &rows {
        for (c, v) in coeffs.iter_mut().zip(r) {
            for ch in 0..3 {
                c[ch] += v[ch];
            }
        }
    }
    ShCoeffs { order, kind: Kind::Radiance, coeffs }
}
