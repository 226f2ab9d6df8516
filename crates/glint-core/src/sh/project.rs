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
//! (order+1)²·3; pairing each column with the one half a turn away (φ + π, where every
//! harmonic is the same up to its sign) halves that again on even widths. Other layouts
//! evaluate the basis per texel.
//!
//! Determinism: each row's contribution is computed alone (f32 lanes flushed to f64 every
//! 256 texel pairs — `FLUSH` chunks of 8 — then f64), rows are summed in row order; the
//! result has the same bits for any thread count.

use super::basis;
use super::{Kind, ShCoeffs};
use crate::envmap::{latlong, EnvMap, Layout};
use rayon::prelude::*;
use std::f64::consts::PI;

/// Projects `env` onto bands 0..=order (radiance coefficients).
pub fn project(env: &EnvMap, order: usize) -> ShCoeffs {
    assert!(
        order <= basis::MAX_ORDER,
        "SH order {order} above {}",
        basis::MAX_ORDER
    );
    let parts: Vec<Vec<[f64; 3]>> = if env.layout() == Layout::LatLong {
        let img = &env.images()[0];
        cached_plan(img.width, img.height, env.rows(), order).task_sums(img)
    } else {
        project_generic_rows(env, order)
    };
    ShCoeffs {
        order,
        kind: Kind::Radiance,
        coeffs: sum_in_order(&parts, order),
    }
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
/// Chunks summed in f32 before a flush to f64 (256 texels): 32 f32 additions per lane
/// keep the relative rounding error of a block below 32·2⁻²⁴ ≈ 2e-6 (typically ~3e-7).
const FLUSH: usize = 32;

/// The Fourier moments of one row: mc[k] = Σ_i L_i cos(kφ_i), ms[k] = Σ_i L_i sin(kφ_i)
/// for k = 0..=order, per channel.
///
/// When the row's width W is even (`tables.paired`), column i is paired with column
/// i + W/2, at φ_i + π: cos k(φ + π) = (−1)^k cos kφ and likewise for sin, so with
/// p_i = L_i + L_{i+W/2} and q_i = L_i − L_{i+W/2} the even moments are Σ_{i<W/2} p_i·t_k(φ_i)
/// and the odd ones Σ_{i<W/2} q_i·t_k(φ_i): half the multiplies and adds over tables half as
/// long. An odd width pairs each column with zero (p = q = L, the same bits as no pairing).
///
/// The half row is walked once, block by block (FLUSH chunks of LANES floats of each half,
/// 6 KiB): every moment of a block is taken while the block is in L1, so the arithmetic
/// overlaps the streaming of the row from memory. f32 lane sums are flushed to f64 after
/// each block. `scratch` is caller-owned (reused across rows).
fn row_moments(
    row: &[f32],
    tables: &ColumnTables,
    mc: &mut [[f64; 3]],
    ms: &mut [[f64; 3]],
    scratch: &mut RowScratch,
) {
    let RowScratch { tc, ts, p, q } = scratch;
    let (first, second) = if tables.paired {
        row.split_at(row.len() / 2)
    } else {
        (row, &[][..])
    };
    let h = mc.len();
    let block = LANES * FLUSH;
    let full = first.len() / block * block;
    tc.fill([0f64; LANES]);
    ts.fill([0f64; LANES]);
    for start in (0..full).step_by(block) {
        let a = &first[start..start + block];
        let b = if tables.paired {
            &second[start..start + block]
        } else {
            &ZERO_BLOCK[..]
        };
        let span = start..start + block;
        if h == 3 {
            let t = [
                &tables.cos[1][span.clone()],
                &tables.sin[1][span.clone()],
                &tables.cos[2][span.clone()],
                &tables.sin[2][span.clone()],
            ];
            if let Some([a0, c1, s1, c2, s2]) = lanes::moments_order2(a, b, t) {
                add_lanes(&mut tc[0], &a0);
                add_lanes(&mut tc[1], &c1);
                add_lanes(&mut ts[1], &s1);
                add_lanes(&mut tc[2], &c2);
                add_lanes(&mut ts[2], &s2);
                continue;
            }
        }
        let (even, odd): (&[f32], &[f32]) = if tables.paired {
            lanes::sum_and_difference(a, b, p, q);
            (&p[..], &q[..])
        } else {
            (a, a)
        };
        add_lanes(&mut tc[0], &lanes::sum(even));
        for m in 1..h {
            let src = if m % 2 == 0 { even } else { odd };
            let (ac, as_) = lanes::dot_pair(
                src,
                &tables.cos[m][span.clone()],
                &tables.sin[m][span.clone()],
            );
            add_lanes(&mut tc[m], &ac);
            add_lanes(&mut ts[m], &as_);
        }
    }
    for (k, i) in (full..first.len()).enumerate() {
        let b = second.get(i).map_or(0.0, |v| *v as f64);
        let (even, odd) = (first[i] as f64 + b, first[i] as f64 - b);
        tc[0][k % LANES] += even;
        for m in 1..h {
            let v = if m % 2 == 0 { even } else { odd };
            tc[m][k % LANES] += v * tables.cos[m][i] as f64;
            ts[m][k % LANES] += v * tables.sin[m][i] as f64;
        }
    }
    for m in 0..h {
        mc[m] = fold_channels(&tc[m]);
        ms[m] = if m == 0 {
            [0.0; 3]
        } else {
            fold_channels(&ts[m])
        };
    }
}

/// Per-task scratch of [`row_moments`]: f64 lane sums per moment (cos and sin), and one
/// block of p and q.
struct RowScratch {
    tc: Vec<[f64; LANES]>,
    ts: Vec<[f64; LANES]>,
    p: Vec<f32>,
    q: Vec<f32>,
}

impl RowScratch {
    fn new(moments: usize) -> Self {
        RowScratch {
            tc: vec![[0f64; LANES]; moments],
            ts: vec![[0f64; LANES]; moments],
            p: vec![0f32; LANES * FLUSH],
            q: vec![0f32; LANES * FLUSH],
        }
    }
}

/// The partner block of an unpaired (odd-width) row: L − 0 and L + 0 are L.
static ZERO_BLOCK: [f32; LANES * FLUSH] = [0.0; LANES * FLUSH];

/// Σ row[k] split by channel (the k = 0 moment), same lanes and flushing.
#[inline]
fn sum_rgb(row: &[f32]) -> [f64; 3] {
    let mut total = [0f64; LANES];
    let block = LANES * FLUSH;
    let full = row.len() / block * block;
    for b in row[..full].chunks_exact(block) {
        let acc = lanes::sum(b);
        for k in 0..LANES {
            total[k] += acc[k] as f64;
        }
    }
    for (k, v) in row[full..].iter().enumerate() {
        total[k % LANES] += *v as f64;
    }
    fold_channels(&total)
}

/// total[k] += f64(acc[k]) for every lane (vectorised f32 → f64 widening).
#[inline(always)]
fn add_lanes(total: &mut [f64; LANES], acc: &[f32; LANES]) {
    for (t, a) in total.chunks_exact_mut(4).zip(acc.chunks_exact(4)) {
        for i in 0..4 {
            t[i] += a[i] as f64;
        }
    }
}

/// Lane k holds channel k mod 3.
#[inline]
fn fold_channels(t: &[f64; LANES]) -> [f64; 3] {
    let mut out = [0f64; 3];
    for (k, v) in t.iter().enumerate() {
        out[k % 3] += v;
    }
    out
}

/// The vectorised inner loops over whole chunks of LANES floats. Each of the 24 lanes
/// accumulates the same elements in the same order (multiply, then add; no FMA) in every
/// implementation, so the AVX, SSE2 and portable versions give identical bits; AVX is
/// picked at run time when the CPU has it.
mod lanes {
    use super::LANES;

    /// Per-lane Σ r·c and Σ r·s.
    #[inline]
    pub fn dot_pair(r: &[f32], c: &[f32], s: &[f32]) -> ([f32; LANES], [f32; LANES]) {
        assert!(r.len() % LANES == 0 && r.len() == c.len() && r.len() == s.len());
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU has AVX (checked above); lengths checked by the assert.
                return unsafe { x86::dot_pair_avx(r, c, s) };
            }
            // SAFETY: SSE2 is part of the x86-64 baseline; lengths checked by the assert.
            unsafe { x86::dot_pair_sse2(r, c, s) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let mut oc = [0f32; LANES];
            let mut os = [0f32; LANES];
            for ((rc, cc), sc) in r
                .chunks_exact(LANES)
                .zip(c.chunks_exact(LANES))
                .zip(s.chunks_exact(LANES))
            {
                for k in 0..LANES {
                    oc[k] += rc[k] * cc[k];
                    os[k] += rc[k] * sc[k];
                }
            }
            (oc, os)
        }
    }

    /// Per-lane Σ r.
    #[inline]
    pub fn sum(r: &[f32]) -> [f32; LANES] {
        assert!(r.len() % LANES == 0);
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU has AVX; length checked by the assert.
                return unsafe { x86::sum_avx(r) };
            }
            // SAFETY: SSE2 is part of the x86-64 baseline.
            unsafe { x86::sum_sse2(r) }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let mut o = [0f32; LANES];
            for rc in r.chunks_exact(LANES) {
                for k in 0..LANES {
                    o[k] += rc[k];
                }
            }
            o
        }
    }

    /// p = a + b and q = a − b, element by element (exact IEEE operations: the same bits
    /// however the compiler vectorises them).
    #[inline]
    pub fn sum_and_difference(a: &[f32], b: &[f32], p: &mut [f32], q: &mut [f32]) {
        for (((a, b), p), q) in a.iter().zip(b).zip(p.iter_mut()).zip(q.iter_mut()) {
            *p = a + b;
            *q = a - b;
        }
    }

    /// The five per-lane sums of order 2 of a paired half row in one pass: with p = a + b
    /// and q = a − b, Σ p, Σ q·cos φ, Σ q·sin φ, Σ p·cos 2φ, Σ p·sin 2φ (tables `t[0..4]`).
    /// Each lane adds the same products in the same order as [`sum_and_difference`]
    /// followed by [`sum`] and [`dot_pair`] do, so the bits are theirs; one pass reads the
    /// block once and keeps 15 independent sums in flight. AVX only (None without it: the
    /// caller takes the separate passes).
    #[inline]
    pub fn moments_order2(a: &[f32], b: &[f32], t: [&[f32]; 4]) -> Option<[[f32; LANES]; 5]> {
        assert!(a.len() % LANES == 0 && b.len() == a.len() && t.iter().all(|t| t.len() == a.len()));
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the CPU has AVX (checked above); lengths checked by the assert.
                return Some(unsafe { x86::moments_order2_avx(a, b, t) });
            }
        }
        let _ = t;
        None
    }

    #[cfg(target_arch = "x86_64")]
    mod x86 {
        use super::LANES;
        use std::arch::x86_64::*;

        #[target_feature(enable = "avx")]
        pub unsafe fn moments_order2_avx(
            a: &[f32],
            b: &[f32],
            t: [&[f32]; 4],
        ) -> [[f32; LANES]; 5] {
            let mut acc = [[_mm256_setzero_ps(); LANES / 8]; 5];
            for i in 0..a.len() / LANES {
                for g in 0..LANES / 8 {
                    let o = i * LANES + 8 * g;
                    let x = _mm256_loadu_ps(a.as_ptr().add(o));
                    let y = _mm256_loadu_ps(b.as_ptr().add(o));
                    let p = _mm256_add_ps(x, y);
                    let q = _mm256_sub_ps(x, y);
                    acc[0][g] = _mm256_add_ps(acc[0][g], p);
                    for m in 0..4 {
                        let tm = _mm256_loadu_ps(t[m].as_ptr().add(o));
                        let src = if m < 2 { q } else { p };
                        acc[m + 1][g] = _mm256_add_ps(acc[m + 1][g], _mm256_mul_ps(src, tm));
                    }
                }
            }
            let mut out = [[0f32; LANES]; 5];
            for m in 0..5 {
                for g in 0..LANES / 8 {
                    _mm256_storeu_ps(out[m].as_mut_ptr().add(8 * g), acc[m][g]);
                }
            }
            out
        }

        #[target_feature(enable = "avx")]
        pub unsafe fn dot_pair_avx(
            r: &[f32],
            c: &[f32],
            s: &[f32],
        ) -> ([f32; LANES], [f32; LANES]) {
            let mut ac = [_mm256_setzero_ps(); LANES / 8];
            let mut as_ = [_mm256_setzero_ps(); LANES / 8];
            let n = r.len() / LANES;
            for i in 0..n {
                let base = i * LANES;
                for g in 0..LANES / 8 {
                    let o = base + 8 * g;
                    let x = _mm256_loadu_ps(r.as_ptr().add(o));
                    ac[g] =
                        _mm256_add_ps(ac[g], _mm256_mul_ps(x, _mm256_loadu_ps(c.as_ptr().add(o))));
                    as_[g] =
                        _mm256_add_ps(as_[g], _mm256_mul_ps(x, _mm256_loadu_ps(s.as_ptr().add(o))));
                }
            }
            let mut oc = [0f32; LANES];
            let mut os = [0f32; LANES];
            for g in 0..LANES / 8 {
                _mm256_storeu_ps(oc.as_mut_ptr().add(8 * g), ac[g]);
                _mm256_storeu_ps(os.as_mut_ptr().add(8 * g), as_[g]);
            }
            (oc, os)
        }

        #[target_feature(enable = "sse2")]
        pub unsafe fn dot_pair_sse2(
            r: &[f32],
            c: &[f32],
            s: &[f32],
        ) -> ([f32; LANES], [f32; LANES]) {
            let mut ac = [_mm_setzero_ps(); LANES / 4];
            let mut as_ = [_mm_setzero_ps(); LANES / 4];
            let n = r.len() / LANES;
            for i in 0..n {
                let base = i * LANES;
                for g in 0..LANES / 4 {
                    let o = base + 4 * g;
                    let x = _mm_loadu_ps(r.as_ptr().add(o));
                    ac[g] = _mm_add_ps(ac[g], _mm_mul_ps(x, _mm_loadu_ps(c.as_ptr().add(o))));
                    as_[g] = _mm_add_ps(as_[g], _mm_mul_ps(x, _mm_loadu_ps(s.as_ptr().add(o))));
                }
            }
            let mut oc = [0f32; LANES];
            let mut os = [0f32; LANES];
            for g in 0..LANES / 4 {
                _mm_storeu_ps(oc.as_mut_ptr().add(4 * g), ac[g]);
                _mm_storeu_ps(os.as_mut_ptr().add(4 * g), as_[g]);
            }
            (oc, os)
        }

        #[target_feature(enable = "avx")]
        pub unsafe fn sum_avx(r: &[f32]) -> [f32; LANES] {
            let mut a = [_mm256_setzero_ps(); LANES / 8];
            for i in 0..r.len() / LANES {
                for g in 0..LANES / 8 {
                    a[g] = _mm256_add_ps(a[g], _mm256_loadu_ps(r.as_ptr().add(i * LANES + 8 * g)));
                }
            }
            let mut o = [0f32; LANES];
            for g in 0..LANES / 8 {
                _mm256_storeu_ps(o.as_mut_ptr().add(8 * g), a[g]);
            }
            o
        }

        #[target_feature(enable = "sse2")]
        pub unsafe fn sum_sse2(r: &[f32]) -> [f32; LANES] {
            let mut a = [_mm_setzero_ps(); LANES / 4];
            for i in 0..r.len() / LANES {
                for g in 0..LANES / 4 {
                    a[g] = _mm_add_ps(a[g], _mm_loadu_ps(r.as_ptr().add(i * LANES + 4 * g)));
                }
            }
            let mut o = [0f32; LANES];
            for g in 0..LANES / 4 {
                _mm_storeu_ps(o.as_mut_ptr().add(4 * g), a[g]);
            }
            o
        }
    }

    #[cfg(all(test, target_arch = "x86_64"))]
    mod tests {
        use super::*;
        #[test]
        fn avx_sse2_and_portable_agree_bit_for_bit() {
            let n = LANES * 8;
            let r: Vec<f32> = (0..n)
                .map(|i| ((i * 7919) % 1000) as f32 * 0.0137)
                .collect();
            let c: Vec<f32> = (0..n).map(|i| (i as f32 * 0.01).cos()).collect();
            let s: Vec<f32> = (0..n).map(|i| (i as f32 * 0.01).sin()).collect();
            let mut pc = [0f32; LANES];
            let mut ps = [0f32; LANES];
            let mut p = [0f32; LANES];
            for i in 0..n {
                pc[i % LANES] += r[i] * c[i];
                ps[i % LANES] += r[i] * s[i];
                p[i % LANES] += r[i];
            }
            // SAFETY: SSE2 is baseline; AVX only when detected.
            unsafe {
                assert_eq!(x86::dot_pair_sse2(&r, &c, &s), (pc, ps));
                assert_eq!(x86::sum_sse2(&r), p);
                if std::arch::is_x86_feature_detected!("avx") {
                    assert_eq!(x86::dot_pair_avx(&r, &c, &s), (pc, ps));
                    assert_eq!(x86::sum_avx(&r), p);
                    // The fused order-2 pass over a pair of half rows: each of its sums
                    // is the separate passes' over p = a + b and q = a − b.
                    let b: Vec<f32> = r.iter().rev().map(|v| v * 0.7 - 1.0).collect();
                    let (mut pv, mut qv) = (vec![0f32; n], vec![0f32; n]);
                    sum_and_difference(&r, &b, &mut pv, &mut qv);
                    let c2: Vec<f32> = c.iter().map(|v| v * 0.5 + 0.1).collect();
                    let s2: Vec<f32> = s.iter().map(|v| v * 0.25 - 0.2).collect();
                    let (qc, qs) = x86::dot_pair_sse2(&qv, &c, &s);
                    let (pc2, ps2) = x86::dot_pair_sse2(&pv, &c2, &s2);
                    assert_eq!(
                        x86::moments_order2_avx(&r, &b, [&c, &s, &c2, &s2]),
                        [x86::sum_sse2(&pv), qc, qs, pc2, ps2]
                    );
                }
            }
        }
    }
}

/// Column tables for the lat-long fast path: for k = 0..=order, cos(kφ_i) and (k ≥ 1)
/// sin(kφ_i), each value repeated for the three channels, for the columns of the first
/// half row when the width is even (`paired`: see [`row_moments`]), else for every column.
struct ColumnTables {
    paired: bool,
    cos: Vec<Vec<f32>>,
    sin: Vec<Vec<f32>>,
}

fn column_tables(w: usize, order: usize) -> ColumnTables {
    let paired = w % 2 == 0;
    let cols = if paired { w / 2 } else { w };
    // cos φ_i, sin φ_i once; higher harmonics by the f64 angle-addition recurrence
    // (rounding error ~k·1e-16, far below the f32 the tables are stored in).
    let base: Vec<(f64, f64)> = (0..cols)
        .map(|i| {
            let (s, c) = crate::portable::sin_cos(latlong::column_phi(w, i as f64));
            (c, s)
        })
        .collect();
    let mut cur: Vec<(f64, f64)> = vec![(1.0, 0.0); cols];
    let mut cos = Vec::with_capacity(order + 1);
    let mut sin = Vec::with_capacity(order + 1);
    for k in 0..=order {
        if k > 0 {
            for (c, b) in cur.iter_mut().zip(&base) {
                *c = (c.0 * b.0 - c.1 * b.1, c.1 * b.0 + c.0 * b.1);
            }
        }
        let mut cv = Vec::with_capacity(3 * cols);
        let mut sv = Vec::with_capacity(3 * cols);
        for &(c, s) in &cur {
            cv.extend_from_slice(&[c as f32; 3]);
            sv.extend_from_slice(&[s as f32; 3]);
        }
        cos.push(cv);
        sin.push(sv);
    }
    ColumnTables { paired, cos, sin }
}

/// The P = 2·order+2 equally spaced sample angles φ_p = 2πp/P of the per-row DFT, with
/// (cos φ_p, sin φ_p) and cos(kφ_p), sin(kφ_p) for k = 0..=order, computed once.
struct FourierPoints {
    p: usize,
    phi_cs: Vec<(f64, f64)>,
    /// [p][k] → (cos kφ_p, sin kφ_p)
    harmonics: Vec<Vec<(f64, f64)>>,
}

fn fourier_points(order: usize) -> FourierPoints {
    let p = 2 * order + 2;
    let phi = |s: usize| 2.0 * PI * s as f64 / p as f64;
    FourierPoints {
        p,
        phi_cs: (0..p)
            .map(|s| {
                let (sn, cs) = crate::portable::sin_cos(phi(s));
                (cs, sn)
            })
            .collect(),
        harmonics: (0..p)
            .map(|s| {
                (0..=order)
                    .map(|k| {
                        let (sn, cs) = crate::portable::sin_cos(k as f64 * phi(s));
                        (cs, sn)
                    })
                    .collect()
            })
            .collect(),
    }
}

/// Fourier coefficients in φ of every Y_q on the lat-long row at polar angle θ:
/// Y_q(θ, φ) = a[q][0] + Σ_k a[q][k] cos kφ + b[q][k] sin kφ, exact from the P samples
/// (the highest frequency, order, is below P/2). Writes a and b, each n·(order+1).
fn row_fourier(
    order: usize,
    k_norm: &[f64],
    fp: &FourierPoints,
    theta: f64,
    y: &mut [f64],
    a: &mut [f64],
    b: &mut [f64],
) {
    let n = basis::num_coeffs(order);
    let h = order + 1;
    a.fill(0.0);
    b.fill(0.0);
    let (st, ct) = crate::portable::sin_cos(theta);
    for s in 0..fp.p {
        let (cp, sp) = fp.phi_cs[s];
        basis::eval_with(order, k_norm, [sp * st, ct, -cp * st], y);
        for k in 0..h {
            let (ck, sk) = fp.harmonics[s][k];
            let scale = if k == 0 { 1.0 } else { 2.0 } / fp.p as f64;
            for q in 0..n {
                a[q * h + k] += scale * y[q] * ck;
                b[q * h + k] += scale * y[q] * sk;
            }
        }
    }
}

/// Rows per parallel task of the lat-long path. Fixed, so that the order of every f64
/// addition, and hence the result, does not depend on the thread count.
const ROWS_PER_TASK: usize = 16;

/// Everything the lat-long fast path needs for one map size, row placement and order:
/// the column tables and, per row j, the Fourier coefficients of every Y_q on that row
/// premultiplied by the row's texel solid angle ω_j. Built once per size (like an FFT
/// plan) and cached by [`project`], so re-projecting frames of one size costs only the
/// pass over the pixels.
pub struct LatLongPlan {
    w: usize,
    h: usize,
    rows: latlong::LatLongRows,
    order: usize,
    tables: ColumnTables,
    /// [j][q·(order+1) + k] = ω_j a_jqk, and the same for b.
    wa: Vec<f64>,
    wb: Vec<f64>,
}

impl LatLongPlan {
    /// Builds the tables for `w`×`h` lat-long maps with row placement `rows`.
    pub fn new(w: usize, h: usize, rows: latlong::LatLongRows, order: usize) -> Self {
        assert!(order <= basis::MAX_ORDER);
        let n = basis::num_coeffs(order);
        let hh = order + 1;
        let k_norm = basis::normalisation(order);
        let fp = fourier_points(order);
        let per_row: Vec<(Vec<f64>, Vec<f64>)> = (0..h)
            .into_par_iter()
            .map(|j| {
                let omega = latlong::texel_solid_angle(rows, w, h, j);
                let theta = latlong::row_theta(rows, h, j as f64);
                let mut y = vec![0.0; n];
                let mut a = vec![0.0; n * hh];
                let mut b = vec![0.0; n * hh];
                row_fourier(order, &k_norm, &fp, theta, &mut y, &mut a, &mut b);
                (
                    a.iter().map(|v| v * omega).collect(),
                    b.iter().map(|v| v * omega).collect(),
                )
            })
            .collect();
        let mut wa = Vec::with_capacity(h * n * hh);
        let mut wb = Vec::with_capacity(h * n * hh);
        for (a, b) in per_row {
            wa.extend(a);
            wb.extend(b);
        }
        LatLongPlan {
            w,
            h,
            rows,
            order,
            tables: column_tables(w, order),
            wa,
            wb,
        }
    }

    /// True when this plan fits a `w`×`h` map with `rows` at `order`.
    pub fn fits(&self, w: usize, h: usize, rows: latlong::LatLongRows, order: usize) -> bool {
        self.w == w && self.h == h && self.rows == rows && self.order == order
    }

    /// Per-task contributions (ROWS_PER_TASK rows each, in row order).
    fn task_sums(&self, img: &crate::RgbImage) -> Vec<Vec<[f64; 3]>> {
        assert!(
            img.width == self.w && img.height == self.h,
            "plan does not fit the image"
        );
        let (w, hgt) = (self.w, self.h);
        let n = basis::num_coeffs(self.order);
        let hh = self.order + 1;
        let flat = img.as_flat();
        (0..hgt.div_ceil(ROWS_PER_TASK))
            .into_par_iter()
            .map(|t| {
                let mut acc = vec![[0f64; 3]; n];
                let mut mc = vec![[0f64; 3]; hh];
                let mut ms = vec![[0f64; 3]; hh];
                let mut scratch = RowScratch::new(hh);
                for j in t * ROWS_PER_TASK..((t + 1) * ROWS_PER_TASK).min(hgt) {
                    row_moments(
                        &flat[3 * w * j..3 * w * (j + 1)],
                        &self.tables,
                        &mut mc,
                        &mut ms,
                        &mut scratch,
                    );
                    let base = j * n * hh;
                    for (q, aq) in acc.iter_mut().enumerate() {
                        let wa = &self.wa[base + q * hh..base + (q + 1) * hh];
                        let wb = &self.wb[base + q * hh..base + (q + 1) * hh];
                        for k in 0..hh {
                            for ch in 0..3 {
                                aq[ch] += wa[k] * mc[k][ch] + wb[k] * ms[k][ch];
                            }
                        }
                    }
                }
                acc
            })
            .collect()
    }

    /// Projects a lat-long image of the plan's size.
    pub fn project(&self, img: &crate::RgbImage) -> ShCoeffs {
        ShCoeffs {
            order: self.order,
            kind: Kind::Radiance,
            coeffs: sum_in_order(&self.task_sums(img), self.order),
        }
    }
}

/// Sums per-task vectors in task order (fixed order: thread-count independent bits).
fn sum_in_order(parts: &[Vec<[f64; 3]>], order: usize) -> Vec<[f64; 3]> {
    let mut coeffs = vec![[0.0f64; 3]; basis::num_coeffs(order)];
    for r in parts {
        for (c, v) in coeffs.iter_mut().zip(r) {
            for ch in 0..3 {
                c[ch] += v[ch];
            }
        }
    }
    coeffs
}

/// The plan cache: the last few plans used, most recent first.
fn cached_plan(
    w: usize,
    h: usize,
    rows: latlong::LatLongRows,
    order: usize,
) -> std::sync::Arc<LatLongPlan> {
    use std::sync::{Arc, Mutex, OnceLock};
    static CACHE: OnceLock<Mutex<Vec<Arc<LatLongPlan>>>> = OnceLock::new();
    const CAPACITY: usize = 4;
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    if let Ok(mut c) = cache.lock() {
        if let Some(i) = c.iter().position(|p| p.fits(w, h, rows, order)) {
            let p = c.remove(i);
            c.insert(0, p.clone());
            return p;
        }
    }
    let plan = Arc::new(LatLongPlan::new(w, h, rows, order));
    if let Ok(mut c) = cache.lock() {
        c.insert(0, plan.clone());
        c.truncate(CAPACITY);
    }
    plan
}

/// Plain per-texel projection of a lat-long map (no separable trick), for tests and
/// benchmarks of the fast path.
pub fn project_direct(env: &EnvMap, order: usize) -> ShCoeffs {
    let rows = project_generic_rows(env, order);
    ShCoeffs {
        order,
        kind: Kind::Radiance,
        coeffs: sum_in_order(&rows, order),
    }
}

/// Sum of every channel of every texel, parallel over rows with the same vectorised lanes
/// and f64 flushing as the projection's k = 0 moment: the memory-bandwidth floor the projection is
/// benchmarked against (`glint bench sh`).
pub fn streaming_sum(img: &crate::RgbImage) -> f64 {
    let w3 = 3 * img.width;
    let rows: Vec<f64> = img
        .as_flat()
        .par_chunks(w3.max(1))
        .map(|row| {
            let t = sum_rgb(row);
            t[0] + t[1] + t[2]
        })
        .collect();
    rows.iter().sum()
}
