//! The SH basis, irradiance kernel, rotation and windows against independent answers.

use glint_core::sh::basis::{eval, eval_order2, index, num_coeffs};
use glint_core::sh::irradiance::{eval_rh, rh_matrices};
use glint_core::sh::rotate::{band_matrices, rotate, rotation_y};
use glint_core::sh::{cosine_lobe, Kind, ShCoeffs};
use std::f64::consts::PI;

fn random_dirs(n: usize, seed: u64) -> Vec<[f64; 3]> {
    // xorshift; deterministic
    let mut s = seed;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let z = 2.0 * next() - 1.0;
            let phi = 2.0 * PI * next();
            let r = (1.0 - z * z).sqrt();
            [r * phi.cos(), r * phi.sin(), z]
        })
        .collect()
}

fn random_rotation(seed: u64) -> [[f64; 3]; 3] {
    // Rodrigues from a random axis and angle.
    let d = random_dirs(2, seed);
    let axis = d[0];
    let angle = (d[1][0] + 1.0) * PI;
    let (s, c) = angle.sin_cos();
    let [x, y, z] = axis;
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
}

fn mat_vec(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
        r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
        r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2],
    ]
}

#[test]
fn fast_path_matches_general_recurrence_and_constants() {
    for d in random_dirs(200, 7) {
        let g = eval(2, d);
        let f = eval_order2(d);
        for i in 0..9 {
            assert!(
                (g[i] - f[i]).abs() < 1e-14,
                "coefficient {i}: {} vs {}",
                g[i],
                f[i]
            );
        }
        // The printed constants of DEVELOPERS.md, to their 6 digits.
        let [x, y, z] = d;
        let spec = [
            0.282095,
            0.488603 * y,
            0.488603 * z,
            0.488603 * x,
            1.092548 * x * y,
            1.092548 * y * z,
            0.315392 * (3.0 * z * z - 1.0),
            1.092548 * x * z,
            0.546274 * (x * x - y * y),
        ];
        for i in 0..9 {
            assert!((f[i] - spec[i]).abs() < 2e-6, "coefficient {i}");
        }
    }
}

#[test]
fn basis_is_orthonormal_up_to_order_8() {
    // Gauss–Legendre in z × uniform in φ integrates polynomials of degree ≤ 16 exactly.
    let order = 8;
    let n = num_coeffs(order);
    let nz = 24;
    let nphi = 40;
    let (zs, ws) = gauss_legendre(nz);
    let mut gram = vec![0.0; n * n];
    for (z, w) in zs.iter().zip(&ws) {
        for j in 0..nphi {
            let phi = 2.0 * PI * j as f64 / nphi as f64;
            let r = (1.0 - z * z).sqrt();
            let y = eval(order, [r * phi.cos(), r * phi.sin(), *z]);
            let wt = w * 2.0 * PI / nphi as f64;
            for a in 0..n {
                for b in 0..n {
                    gram[a * n + b] += wt * y[a] * y[b];
                }
            }
        }
    }
    for a in 0..n {
        for b in 0..n {
            let expect = if a == b { 1.0 } else { 0.0 };
            assert!(
                (gram[a * n + b] - expect).abs() < 1e-12,
                "<Y{a}, Y{b}> = {}",
                gram[a * n + b]
            );
        }
    }
}

/// Gauss–Legendre nodes and weights on [−1, 1] by Newton iteration.
fn gauss_legendre(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut x = vec![0.0; n];
    let mut w = vec![0.0; n];
    for i in 0..n {
        let mut z = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, z);
            for l in 2..=n {
                let p2 = ((2 * l - 1) as f64 * z * p1 - (l - 1) as f64 * p0) / l as f64;
                p0 = p1;
                p1 = p2;
            }
            let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            let dz = p1 / dp;
            z -= dz;
            if dz.abs() < 1e-16 {
                let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
                w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
                break;
            }
        }
        x[i] = z;
        if w[i] == 0.0 {
            let (mut p0, mut p1) = (1.0, z);
            for l in 2..=n {
                let p2 = ((2 * l - 1) as f64 * z * p1 - (l - 1) as f64 * p0) / l as f64;
                p0 = p1;
                p1 = p2;
            }
            let dp = n as f64 * (z * p1 - p0) / (z * z - 1.0);
            w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
        }
    }
    (x, w)
}

#[test]
fn cosine_lobe_matches_numerical_funk_hecke() {
    // A_l = 2π ∫_0^1 t P_l(t) dt, integrated with 64-point Gauss–Legendre on [0, 1].
    let (xs, ws) = gauss_legendre(64);
    for l in 0..=12 {
        let mut a = 0.0;
        for (x, w) in xs.iter().zip(&ws) {
            let t = 0.5 * (x + 1.0);
            let (mut p0, mut p1) = (1.0, t);
            let p = if l == 0 {
                1.0
            } else {
                for k in 2..=l {
                    let p2 = ((2 * k - 1) as f64 * t * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                p1
            };
            a += 0.5 * w * t * p;
        }
        a *= 2.0 * PI;
        assert!(
            (a - cosine_lobe(l)).abs() < 1e-12,
            "A_{l}: numeric {a} vs {}",
            cosine_lobe(l)
        );
    }
    assert!((cosine_lobe(0) - PI).abs() < 1e-15);
    assert!((cosine_lobe(1) - 2.0 * PI / 3.0).abs() < 1e-15);
    assert!((cosine_lobe(2) - PI / 4.0).abs() < 1e-15);
}

#[test]
fn rh_matrix_equals_sh_irradiance() {
    let mut sh = ShCoeffs::zeros(2, Kind::Radiance);
    for (i, c) in sh.coeffs.iter_mut().enumerate() {
        *c = [
            (i as f64 * 0.37).sin(),
            (i as f64 * 0.71).cos(),
            0.1 * i as f64 - 0.3,
        ];
    }
    let m = rh_matrices(&sh);
    let e = sh.to_irradiance();
    for d in random_dirs(100, 3) {
        let v = e.eval(d);
        for ch in 0..3 {
            // The RH constants are printed to 6 digits: relative 1e-5 of the coefficient scale.
            assert!((eval_rh(&m[ch], d) - v[ch]).abs() < 2e-5, "channel {ch}");
        }
    }
}

#[test]
fn rotation_satisfies_y_of_rd_equals_d_y_of_d_for_every_band() {
    let order = 8;
    for seed in 1..6 {
        let r = random_rotation(seed * 17);
        let bands = band_matrices(r, order);
        for d in random_dirs(20, seed) {
            let y = eval(order, d);
            let yr = eval(order, mat_vec(&r, d));
            for l in 0..=order {
                let w = 2 * l + 1;
                for m in 0..w {
                    let mut acc = 0.0;
                    for n in 0..w {
                        acc += bands[l][m * w + n] * y[l * l + n];
                    }
                    assert!(
                        (acc - yr[l * l + m]).abs() < 1e-11,
                        "band {l} row {m}: {acc} vs {}",
                        yr[l * l + m]
                    );
                }
            }
        }
    }
}

#[test]
fn rotation_identity_and_inverse_are_exact() {
    let order = 8;
    let mut sh = ShCoeffs::zeros(order, Kind::Radiance);
    for (i, c) in sh.coeffs.iter_mut().enumerate() {
        *c = [
            (i as f64).sin(),
            (i as f64 * 1.3).cos(),
            1.0 / (1.0 + i as f64),
        ];
    }
    let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(rotate(&sh, id), sh, "identity must be exact");
    let r = random_rotation(99);
    let rt = [
        [r[0][0], r[1][0], r[2][0]],
        [r[0][1], r[1][1], r[2][1]],
        [r[0][2], r[1][2], r[2][2]],
    ];
    let back = rotate(&rotate(&sh, r), rt);
    for (a, b) in back.coeffs.iter().zip(&sh.coeffs) {
        for ch in 0..3 {
            assert!((a[ch] - b[ch]).abs() < 1e-12);
        }
    }
    // Rotated function: (Rf)(d) = f(R⁻¹ d).
    let rot = rotate(&sh, r);
    for d in random_dirs(20, 5) {
        let a = rot.eval(d);
        let b = sh.eval(mat_vec(&rt, d));
        for ch in 0..3 {
            assert!((a[ch] - b[ch]).abs() < 1e-11);
        }
    }
    // rotation_y follows cases.json: +X → −Z for +90°.
    let ry = rotation_y(90.0);
    let v = mat_vec(&ry, [1.0, 0.0, 0.0]);
    assert!((v[2] + 1.0).abs() < 1e-15 && v[0].abs() < 1e-15);
    let _ = index(1, 0);
}

#[test]
fn order_2_fast_path_gives_the_recurrence_bits() {
    use glint_core::sh::basis::{eval_with, normalisation};
    // Order 3 takes the general recurrence; its first 9 values are the order-2 ones,
    // computed by the same operations, so the unrolled order-2 path must equal them bit
    // for bit.
    let (k2, k3) = (normalisation(2), normalisation(3));
    let (mut a, mut b) = ([0.0; 9], [0.0; 16]);
    let mut s = 0x1234_5678u64;
    for _ in 0..20_000 {
        let mut r = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let v = [r(), r(), r()];
        let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if l < 1e-3 {
            continue;
        }
        let d = [v[0] / l, v[1] / l, v[2] / l];
        eval_with(2, &k2, d, &mut a);
        eval_with(3, &k3, d, &mut b);
        for i in 0..9 {
            assert_eq!(a[i].to_bits(), b[i].to_bits(), "coefficient {i} at {d:?}");
        }
    }
}
