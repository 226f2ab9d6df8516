//! Rotation of SH coefficient vectors by any 3×3 rotation, every band, by the
//! Ivanic–Ruedenberg recurrence (J. Phys. Chem. 1996, 100, 6342, with the 1998 erratum).
//!
//! For rotation R, the band matrices D^l satisfy Y_l(R d) = D^l(R) Y_l(d); the rotated
//! function (Rf)(d) = f(R⁻¹ d) then has coefficients c'_l = D^l c_l. Band 1 is R itself
//! in the (y, z, x) order of m = −1, 0, 1.

use super::{index, ShCoeffs};

/// Band matrices D^0..D^order of rotation `r` (row-major 3×3, acting on column vectors),
/// each (2l+1)² row-major.
pub fn band_matrices(r: [[f64; 3]; 3], order: usize) -> Vec<Vec<f64>> {
    let mut bands = vec![vec![1.0]];
    if order == 0 {
        return bands;
    }
    // Band 1 in (y, z, x) order: D1[m][n] = R[p(m)][p(n)], p = (1, 2, 0).
    let p = [1usize, 2, 0];
    let mut d1 = vec![0.0; 9];
    for m in 0..3 {
        for n in 0..3 {
            d1[m * 3 + n] = r[p[m]][p[n]];
        }
    }
    bands.push(d1.clone());
    let r1 = |i: i64, j: i64| d1[((i + 1) * 3 + (j + 1)) as usize];
    for l in 2..=order as i64 {
        let prev = &bands[(l - 1) as usize];
        let w_prev = 2 * (l - 1) + 1;
        let rp = |a: i64, b: i64| prev[((a + l - 1) * w_prev + (b + l - 1)) as usize];
        // P(i, a, b) of Ivanic–Ruedenberg.
        let pf = |i: i64, a: i64, b: i64| -> f64 {
            if b == l {
                r1(i, 1) * rp(a, l - 1) - r1(i, -1) * rp(a, -l + 1)
            } else if b == -l {
                r1(i, 1) * rp(a, -l + 1) + r1(i, -1) * rp(a, l - 1)
            } else {
                r1(i, 0) * rp(a, b)
            }
        };
        let width = (2 * l + 1) as usize;
        let mut d = vec![0.0; width * width];
        for m in -l..=l {
            for n in -l..=l {
                let denom = if n.abs() < l {
                    ((l + n) * (l - n)) as f64
                } else {
                    (2 * l * (2 * l - 1)) as f64
                };
                let dm0 = (m == 0) as i64 as f64;
                let am = m.abs();
                let u = (((l + m) * (l - m)) as f64 / denom).sqrt();
                let v = 0.5
                    * ((1.0 + dm0) * ((l + am - 1) * (l + am)) as f64 / denom).sqrt()
                    * (1.0 - 2.0 * dm0);
                let w = -0.5 * (((l - am - 1) * (l - am)) as f64 / denom).sqrt() * (1.0 - dm0);
                let mut val = 0.0;
                if u != 0.0 {
                    val += u * pf(0, m, n);
                }
                if v != 0.0 {
                    let vv = if m == 0 {
                        pf(1, 1, n) + pf(-1, -1, n)
                    } else if m > 0 {
                        let d1 = (m == 1) as i64 as f64;
                        pf(1, m - 1, n) * (1.0 + d1).sqrt() - pf(-1, -m + 1, n) * (1.0 - d1)
                    } else {
                        let d1 = (m == -1) as i64 as f64;
                        pf(1, m + 1, n) * (1.0 - d1) + pf(-1, -m - 1, n) * (1.0 + d1).sqrt()
                    };
                    val += v * vv;
                }
                if w != 0.0 {
                    let ww = if m > 0 {
                        pf(1, m + 1, n) + pf(-1, -m - 1, n)
                    } else {
                        pf(1, m - 1, n) - pf(-1, -m + 1, n)
                    };
                    val += w * ww;
                }
                d[((m + l) as usize) * width + (n + l) as usize] = val;
            }
        }
        bands.push(d);
    }
    bands
}

/// Coefficients of the rotated function (Rf)(d) = f(R⁻¹ d).
pub fn rotate(sh: &ShCoeffs, r: [[f64; 3]; 3]) -> ShCoeffs {
    let bands = band_matrices(r, sh.order);
    let mut out = sh.clone();
    for l in 0..=sh.order {
        let w = 2 * l + 1;
        let d = &bands[l];
        for m in 0..w {
            let mut acc = [0.0; 3];
            for n in 0..w {
                let c = sh.coeffs[index(l, n as i64 - l as i64)];
                for ch in 0..3 {
                    acc[ch] += d[m * w + n] * c[ch];
                }
            }
            out.coeffs[index(l, m as i64 - l as i64)] = acc;
        }
    }
    out
}

/// Rotation about +Y by `degrees`, right-handed: x' = x cos + z sin, z' = −x sin + z cos
/// (the env_rotation_deg of cases.json).
pub fn rotation_y(degrees: f64) -> [[f64; 3]; 3] {
    let (s, c) = degrees.to_radians().sin_cos();
    [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
}
