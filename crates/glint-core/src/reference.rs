//! Brute-force references that the fast paths are tested against.
//!
//! [`irradiance_brute_force`] is the paper's eq. 8 summed over every texel in f64:
//! E(n) = Σ_i L_i max(0, n·ω_i) ΔΩ_i, with the same texel directions and exact solid
//! angles as the SH projection. [`error_report`] compares SH irradiance with it over the
//! fixed normals of [`crate::sphere::fibonacci_sphere`] (2000 by default), on luminance
//! (Rec. 709 weights) so that the relative error is defined wherever any light arrives.

use crate::envmap::EnvMap;
use crate::image::{luminance, LUMINANCE};
use crate::sh::{self, Kind, ShCoeffs};
use crate::sphere::fibonacci_sphere;
use rayon::prelude::*;
use serde::Serialize;

/// Number of normals of the standard error report.
pub const REPORT_NORMALS: usize = 2000;

/// Every texel with non-zero solid angle as (direction, radiance·ΔΩ), in structure-of-
/// arrays form for a vectorisable inner loop.
pub struct TexelSoa {
    /// Direction x of each texel.
    pub x: Vec<f64>,
    /// Direction y.
    pub y: Vec<f64>,
    /// Direction z.
    pub z: Vec<f64>,
    /// Red radiance × ΔΩ.
    pub r: Vec<f64>,
    /// Green radiance × ΔΩ.
    pub g: Vec<f64>,
    /// Blue radiance × ΔΩ.
    pub b: Vec<f64>,
    /// ΔΩ_i.
    pub omega: Vec<f64>,
}

impl TexelSoa {
    /// Rotates every direction by the matrix `r` (rows), d ← r d.
    pub fn rotate(&mut self, r: [[f64; 3]; 3]) {
        for i in 0..self.x.len() {
            let (x, y, z) = (self.x[i], self.y[i], self.z[i]);
            self.x[i] = r[0][0] * x + r[0][1] * y + r[0][2] * z;
            self.y[i] = r[1][0] * x + r[1][1] * y + r[1][2] * z;
            self.z[i] = r[2][0] * x + r[2][1] * y + r[2][2] * z;
        }
    }
}

/// Collects the texels of `env`.
pub fn texels(env: &EnvMap) -> TexelSoa {
    let mut t = TexelSoa {
        x: vec![],
        y: vec![],
        z: vec![],
        r: vec![],
        g: vec![],
        b: vec![],
        omega: vec![],
    };
    for (k, img) in env.images().iter().enumerate() {
        let mut dirs = vec![[0.0; 3]; img.width];
        let mut om = vec![0.0; img.width];
        for yy in 0..img.height {
            env.row_geometry(k, yy, &mut dirs, &mut om);
            for ((p, d), o) in img.row(yy).iter().zip(&dirs).zip(&om) {
                if *o > 0.0 {
                    t.x.push(d[0]);
                    t.y.push(d[1]);
                    t.z.push(d[2]);
                    t.r.push(p[0] as f64 * o);
                    t.g.push(p[1] as f64 * o);
                    t.b.push(p[2] as f64 * o);
                    t.omega.push(*o);
                }
            }
        }
    }
    t
}

/// E(n) at each normal by summing over every texel (f64, parallel over normals).
pub fn irradiance_brute_force(env: &EnvMap, normals: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let t = texels(env);
    irradiance_brute_force_texels(&t, normals)
}

/// [`irradiance_brute_force`] on collected texels. Normals are processed in chunks of 32
/// and texels in blocks of 4096 (which stay in cache for the whole chunk), so the texel
/// arrays stream from memory once per chunk instead of once per normal. Each normal's sum
/// runs over the texels in their order: the result does not depend on the thread count.
pub fn irradiance_brute_force_texels(t: &TexelSoa, normals: &[[f64; 3]]) -> Vec<[f64; 3]> {
    const NORMALS_PER_TASK: usize = 32;
    const BLOCK: usize = 4096;
    let chunks: Vec<Vec<[f64; 3]>> = normals
        .par_chunks(NORMALS_PER_TASK)
        .map(|ns| {
            let mut acc = vec![[0.0f64; 3]; ns.len()];
            let n = t.x.len();
            let mut start = 0;
            while start < n {
                let end = (start + BLOCK).min(n);
                for (a, nrm) in acc.iter_mut().zip(ns) {
                    let s = block_sum(t, start, end, *nrm);
                    for c in 0..3 {
                        a[c] += s[c];
                    }
                }
                start = end;
            }
            acc
        })
        .collect();
    chunks.into_iter().flatten().collect()
}

/// Σ_{i in start..end} max(0, n·ω_i) L_i ΔΩ_i over one block: four independent partial
/// sums (texel i goes to lane i mod 4, so the loop vectorises and is not bound by the
/// latency of one addition chain), combined in a fixed order at the end. Compiled twice,
/// for AVX (picked at run time) and the x86-64 baseline; Rust never fuses a multiply and
/// an add, so both give the same bits.
#[inline]
fn block_sum(t: &TexelSoa, start: usize, end: usize, n: [f64; 3]) -> [f64; 3] {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked just above).
            return unsafe { block_sum_avx(t, start, end, n) };
        }
    }
    block_sum_portable(t, start, end, n)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn block_sum_avx(t: &TexelSoa, start: usize, end: usize, n: [f64; 3]) -> [f64; 3] {
    use std::arch::x86_64::*;
    let len = end - start;
    let full = len / 4 * 4;
    let p = |v: &Vec<f64>| v[start..end].as_ptr();
    let (px, py, pz, pr, pg, pb) = (p(&t.x), p(&t.y), p(&t.z), p(&t.r), p(&t.g), p(&t.b));
    let (nx, ny, nz) = (
        _mm256_set1_pd(n[0]),
        _mm256_set1_pd(n[1]),
        _mm256_set1_pd(n[2]),
    );
    let zero = _mm256_setzero_pd();
    let (mut ar, mut ag, mut ab) = (zero, zero, zero);
    let mut i = 0;
    while i < full {
        // Same operation order as the portable loop: ((n0·x + n1·y) + n2·z), then max.
        let d = _mm256_add_pd(
            _mm256_add_pd(
                _mm256_mul_pd(nx, _mm256_loadu_pd(px.add(i))),
                _mm256_mul_pd(ny, _mm256_loadu_pd(py.add(i))),
            ),
            _mm256_mul_pd(nz, _mm256_loadu_pd(pz.add(i))),
        );
        let c = _mm256_max_pd(d, zero);
        ar = _mm256_add_pd(ar, _mm256_mul_pd(c, _mm256_loadu_pd(pr.add(i))));
        ag = _mm256_add_pd(ag, _mm256_mul_pd(c, _mm256_loadu_pd(pg.add(i))));
        ab = _mm256_add_pd(ab, _mm256_mul_pd(c, _mm256_loadu_pd(pb.add(i))));
        i += 4;
    }
    let mut lanes = [[0.0f64; 4]; 3];
    _mm256_storeu_pd(lanes[0].as_mut_ptr(), ar);
    _mm256_storeu_pd(lanes[1].as_mut_ptr(), ag);
    _mm256_storeu_pd(lanes[2].as_mut_ptr(), ab);
    for k in full..len {
        let v = n[0] * t.x[start + k] + n[1] * t.y[start + k] + n[2] * t.z[start + k];
        let c = if v > 0.0 { v } else { 0.0 };
        lanes[0][k - full] += c * t.r[start + k];
        lanes[1][k - full] += c * t.g[start + k];
        lanes[2][k - full] += c * t.b[start + k];
    }
    lanes.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

#[inline(always)]
fn block_sum_portable(t: &TexelSoa, start: usize, end: usize, n: [f64; 3]) -> [f64; 3] {
    const L: usize = 4;
    let (x, y, z) = (&t.x[start..end], &t.y[start..end], &t.z[start..end]);
    let (r, g, b) = (&t.r[start..end], &t.g[start..end], &t.b[start..end]);
    let (mut ar, mut ag, mut ab) = ([0.0f64; L], [0.0f64; L], [0.0f64; L]);
    let full = x.len() / L * L;
    let it = x[..full]
        .chunks_exact(L)
        .zip(y[..full].chunks_exact(L))
        .zip(z[..full].chunks_exact(L))
        .zip(
            r[..full]
                .chunks_exact(L)
                .zip(g[..full].chunks_exact(L))
                .zip(b[..full].chunks_exact(L)),
        );
    for (((xs, ys), zs), ((rs, gs), bs)) in it {
        let xs: &[f64; L] = xs.try_into().unwrap();
        let ys: &[f64; L] = ys.try_into().unwrap();
        let zs: &[f64; L] = zs.try_into().unwrap();
        let rs: &[f64; L] = rs.try_into().unwrap();
        let gs: &[f64; L] = gs.try_into().unwrap();
        let bs: &[f64; L] = bs.try_into().unwrap();
        let mut c = [0.0f64; L];
        for k in 0..L {
            let v = n[0] * xs[k] + n[1] * ys[k] + n[2] * zs[k];
            c[k] = if v > 0.0 { v } else { 0.0 }; // maxpd; no NaN can occur here
        }
        for k in 0..L {
            ar[k] += c[k] * rs[k];
            ag[k] += c[k] * gs[k];
            ab[k] += c[k] * bs[k];
        }
    }
    for i in full..x.len() {
        let c = (n[0] * x[i] + n[1] * y[i] + n[2] * z[i]).max(0.0);
        ar[i - full] += c * r[i];
        ag[i - full] += c * g[i];
        ab[i - full] += c * b[i];
    }
    [ar, ag, ab].map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

/// The luminance of [`irradiance_brute_force_texels`] at each normal, computed directly:
/// Y(E(n)) = Σ_i max(0, n·ω_i) Y(L_i) ΔΩ_i (luminance is linear, so this is the same sum
/// with one channel instead of three). Four normals share each pass over a texel block.
pub fn irradiance_luminance_brute_force(t: &TexelSoa, normals: &[[f64; 3]]) -> Vec<f64> {
    let lum: Vec<f64> = (0..t.x.len())
        .map(|i| LUMINANCE[0] * t.r[i] + LUMINANCE[1] * t.g[i] + LUMINANCE[2] * t.b[i])
        .collect();
    const NORMALS_PER_TASK: usize = 32;
    const BLOCK: usize = 4096;
    let chunks: Vec<Vec<f64>> = normals
        .par_chunks(NORMALS_PER_TASK)
        .map(|ns| {
            let mut acc = vec![0.0f64; ns.len()];
            let n = t.x.len();
            let mut start = 0;
            while start < n {
                let end = (start + BLOCK).min(n);
                for (a, quad) in acc.chunks_mut(4).zip(ns.chunks(4)) {
                    let mut q = [[0.0; 3]; 4];
                    q[..quad.len()].copy_from_slice(quad);
                    let s = lum_block4(t, &lum, start, end, q);
                    for (k, v) in a.iter_mut().enumerate() {
                        *v += s[k];
                    }
                }
                start = end;
            }
            acc
        })
        .collect();
    chunks.into_iter().flatten().collect()
}

/// For four normals: Σ_{i in start..end} max(0, n·ω_i) Y_i, each in lane order i mod 4.
#[inline]
fn lum_block4(t: &TexelSoa, lum: &[f64], start: usize, end: usize, ns: [[f64; 3]; 4]) -> [f64; 4] {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (checked just above).
            return unsafe { lum_block4_avx(t, lum, start, end, ns) };
        }
    }
    lum_block4_portable(t, lum, start, end, ns)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn lum_block4_avx(
    t: &TexelSoa,
    lum: &[f64],
    start: usize,
    end: usize,
    ns: [[f64; 3]; 4],
) -> [f64; 4] {
    use std::arch::x86_64::*;
    let len = end - start;
    let full = len / 4 * 4;
    let (px, py, pz, pl) = (
        t.x[start..end].as_ptr(),
        t.y[start..end].as_ptr(),
        t.z[start..end].as_ptr(),
        lum[start..end].as_ptr(),
    );
    let zero = _mm256_setzero_pd();
    let nb: [[__m256d; 3]; 4] = ns.map(|n| {
        [
            _mm256_set1_pd(n[0]),
            _mm256_set1_pd(n[1]),
            _mm256_set1_pd(n[2]),
        ]
    });
    let mut acc = [zero; 4];
    let mut i = 0;
    while i < full {
        let (x, y, z, l) = (
            _mm256_loadu_pd(px.add(i)),
            _mm256_loadu_pd(py.add(i)),
            _mm256_loadu_pd(pz.add(i)),
            _mm256_loadu_pd(pl.add(i)),
        );
        for k in 0..4 {
            let d = _mm256_add_pd(
                _mm256_add_pd(_mm256_mul_pd(nb[k][0], x), _mm256_mul_pd(nb[k][1], y)),
                _mm256_mul_pd(nb[k][2], z),
            );
            acc[k] = _mm256_add_pd(acc[k], _mm256_mul_pd(_mm256_max_pd(d, zero), l));
        }
        i += 4;
    }
    let mut lanes = [[0.0f64; 4]; 4];
    for k in 0..4 {
        _mm256_storeu_pd(lanes[k].as_mut_ptr(), acc[k]);
    }
    for j in full..len {
        for k in 0..4 {
            let v =
                ns[k][0] * t.x[start + j] + ns[k][1] * t.y[start + j] + ns[k][2] * t.z[start + j];
            lanes[k][j - full] += (if v > 0.0 { v } else { 0.0 }) * lum[start + j];
        }
    }
    lanes.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

#[inline(always)]
fn lum_block4_portable(
    t: &TexelSoa,
    lum: &[f64],
    start: usize,
    end: usize,
    ns: [[f64; 3]; 4],
) -> [f64; 4] {
    let mut lanes = [[0.0f64; 4]; 4];
    for j in 0..end - start {
        let i = start + j;
        for k in 0..4 {
            let v = ns[k][0] * t.x[i] + ns[k][1] * t.y[i] + ns[k][2] * t.z[i];
            lanes[k][j % 4] += (if v > 0.0 { v } else { 0.0 }) * lum[i];
        }
    }
    lanes.map(|a| (a[0] + a[1]) + (a[2] + a[3]))
}

/// Relative luminance errors against brute-force luminance irradiance (see
/// [`relative_errors`]).
pub fn relative_errors_luminance(
    sh_irradiance: &ShCoeffs,
    normals: &[[f64; 3]],
    brute_lum: &[f64],
) -> Vec<f64> {
    relative_errors_luminance_lit(sh_irradiance, &[], normals, brute_lum)
}

/// Relative luminance errors of SH irradiance plus the analytic irradiance of `lights`
/// (world frame) against brute-force luminance irradiance of the original map.
pub fn relative_errors_luminance_lit(
    sh_irradiance: &ShCoeffs,
    lights: &[crate::lights::DistantLight],
    normals: &[[f64; 3]],
    brute_lum: &[f64],
) -> Vec<f64> {
    assert_eq!(sh_irradiance.kind, Kind::Irradiance);
    let k = sh::basis::normalisation(sh_irradiance.order);
    let mut scratch = vec![0.0; sh_irradiance.coeffs.len()];
    normals
        .iter()
        .zip(brute_lum)
        .filter(|(_, &yb)| yb > 0.0)
        .map(|(n, &yb)| {
            let mut e = sh_irradiance.eval_with(&k, *n, &mut scratch);
            for l in lights {
                let el = l.irradiance_at(*n);
                for c in 0..3 {
                    e[c] += el[c];
                }
            }
            (luminance(e) - yb).abs() / yb
        })
        .collect()
}

/// Relative error of SH irradiance against brute force over a set of normals.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ErrorReport {
    /// Normals tested.
    pub normals: usize,
    /// Mean relative error (luminance).
    pub mean_rel_error: f64,
    /// Largest relative error.
    pub max_rel_error: f64,
}

/// Per-normal relative luminance errors |E_sh − E_bf| / E_bf (normals with E_bf = 0 are
/// skipped).
pub fn relative_errors(
    sh_irradiance: &ShCoeffs,
    normals: &[[f64; 3]],
    brute: &[[f64; 3]],
) -> Vec<f64> {
    let lum: Vec<f64> = brute.iter().map(|b| luminance(*b)).collect();
    relative_errors_luminance(sh_irradiance, normals, &lum)
}

/// Summarises relative errors.
pub fn summarise(errors: &[f64], normals: usize) -> ErrorReport {
    let mean = if errors.is_empty() {
        0.0
    } else {
        errors.iter().sum::<f64>() / errors.len() as f64
    };
    let max = errors.iter().cloned().fold(0.0, f64::max);
    ErrorReport {
        normals,
        mean_rel_error: mean,
        max_rel_error: max,
    }
}

/// SH irradiance (from `irradiance`, any order) against brute force on the standard
/// [`REPORT_NORMALS`] normals.
pub fn error_report(env: &EnvMap, irradiance: &ShCoeffs) -> ErrorReport {
    let normals = fibonacci_sphere(REPORT_NORMALS);
    let brute = irradiance_luminance_brute_force(&texels(env), &normals);
    summarise(
        &relative_errors_luminance(irradiance, &normals, &brute),
        normals.len(),
    )
}

/// κ_N = sup_{t∈[−1,1]} |max(0, t) − k_N(t)|, the largest error of the clamped cosine's
/// truncated Legendre series k_N(t) = Σ_{l≤N} A_l (2l+1)/(4π) P_l(t). By the addition
/// theorem, |E(n) − E_N(n)| ≤ κ_N ∫ L dω for any non-negative L and every n: a rigorous
/// bound on the SH irradiance truncation error (evaluated on 200001 points of t; the
/// kink at t = 0 is one of them).
pub fn truncation_bound(order: usize) -> f64 {
    let coef: Vec<f64> = (0..=order)
        .map(|l| sh::cosine_lobe(l) * (2 * l + 1) as f64 / (4.0 * std::f64::consts::PI))
        .collect();
    let n = 200_001;
    (0..n)
        .map(|i| {
            let t = -1.0 + 2.0 * i as f64 / (n - 1) as f64;
            let (mut p0, mut p1) = (1.0, t);
            let mut k = coef[0];
            if order >= 1 {
                k += coef[1] * t;
            }
            for l in 2..=order {
                let p2 = ((2 * l - 1) as f64 * t * p1 - (l - 1) as f64 * p0) / l as f64;
                p0 = p1;
                p1 = p2;
                k += coef[l] * p2;
            }
            (t.max(0.0) - k).abs()
        })
        .fold(0.0, f64::max)
}

/// ∫ L dω over the map, per channel (Σ L_i ΔΩ_i).
pub fn radiant_integral(t: &TexelSoa) -> [f64; 3] {
    [t.r.iter().sum(), t.g.iter().sum(), t.b.iter().sum()]
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;

    #[test]
    fn luminance_brute_force_is_the_luminance_of_the_rgb_one() {
        let n = 1003;
        let v = |k: usize| {
            (0..n)
                .map(|i| (((i * 7919 + k * 104729) % 1000) as f64 / 500.0) - 1.0)
                .collect::<Vec<_>>()
        };
        let pos = |k: usize| v(k).iter().map(|x| x.abs()).collect::<Vec<_>>();
        let t = TexelSoa {
            x: v(1),
            y: v(2),
            z: v(3),
            r: pos(4),
            g: pos(5),
            b: pos(6),
            omega: pos(7),
        };
        let normals: Vec<[f64; 3]> = crate::sphere::fibonacci_sphere(37);
        let rgb = irradiance_brute_force_texels(&t, &normals);
        let lum = irradiance_luminance_brute_force(&t, &normals);
        for (a, b) in rgb.iter().zip(&lum) {
            assert!((luminance(*a) - b).abs() <= 1e-12 * b.abs().max(1.0));
        }
        if std::arch::is_x86_feature_detected!("avx") {
            let l: Vec<f64> = (0..n).map(|i| t.r[i]).collect();
            let ns = [normals[0], normals[1], normals[2], normals[3]];
            // SAFETY: AVX checked just above.
            assert_eq!(
                unsafe { lum_block4_avx(&t, &l, 5, n, ns) },
                lum_block4_portable(&t, &l, 5, n, ns)
            );
        }
    }

    #[test]
    fn avx_and_portable_block_sums_have_the_same_bits() {
        let n = 1003;
        let v = |k: usize| {
            (0..n)
                .map(|i| (((i * 7919 + k * 104729) % 1000) as f64 / 500.0) - 1.0)
                .collect::<Vec<_>>()
        };
        let t = TexelSoa {
            x: v(1),
            y: v(2),
            z: v(3),
            r: v(4),
            g: v(5),
            b: v(6),
            omega: v(7),
        };
        let nrm = [0.48, 0.6, 0.64];
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: AVX checked just above.
            let a = unsafe { block_sum_avx(&t, 3, n, nrm) };
            assert_eq!(a, block_sum_portable(&t, 3, n, nrm));
        }
    }
}
