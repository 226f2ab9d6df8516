//! Layouts and SH projection against analytic answers.

use glint_core::envmap::{EnvMap, LatLongRows, Layout};
use glint_core::sh::basis::{eval, num_coeffs};
use glint_core::sh::project::{project, project_direct};
use glint_core::sh::rotate::rotate;
use glint_core::RgbImage;
use std::f64::consts::PI;

/// A blank map of `layout` with edge/width `size`.
fn blank(layout: Layout, size: usize, rows: LatLongRows) -> EnvMap {
    EnvMap::latlong(RgbImage::new(4, 2), rows)
        .convert(layout, size, rows)
        .unwrap()
}

/// Fills every texel with f(texel direction).
fn fill(env: &mut EnvMap, f: impl Fn([f64; 3]) -> [f32; 3]) {
    let geo = env.clone();
    for (k, img) in env.images_mut().iter_mut().enumerate() {
        let w = img.width;
        let mut dirs = vec![[0.0; 3]; w];
        let mut om = vec![0.0; w];
        for y in 0..img.height {
            geo.row_geometry(k, y, &mut dirs, &mut om);
            for x in 0..w {
                if om[x] > 0.0 {
                    *img.get_mut(x, y) = f(dirs[x]);
                }
            }
        }
    }
}

const CASES: [(Layout, usize, LatLongRows); 6] = [
    (Layout::LatLong, 256, LatLongRows::Centre),
    (Layout::LatLong, 256, LatLongRows::Poles),
    (Layout::AngularProbe, 256, LatLongRows::Centre),
    (Layout::CrossHorizontal, 128, LatLongRows::Centre),
    (Layout::CrossVertical, 128, LatLongRows::Centre),
    (Layout::Faces, 128, LatLongRows::Centre),
];

#[test]
fn solid_angles_sum_to_4pi_for_every_layout_and_odd_sizes() {
    for layout in Layout::ALL {
        for size in [1usize, 2, 3, 7, 17, 64, 101, 256] {
            if layout == Layout::LatLong && size < 2 {
                continue;
            }
            for rows in [LatLongRows::Centre, LatLongRows::Poles] {
                let env = blank(layout, size, rows);
                let total = env.total_solid_angle();
                let rel = (total - 4.0 * PI).abs() / (4.0 * PI);
                assert!(
                    rel < 1e-6,
                    "{} size {size} {:?}: total {total}, rel err {rel:e}",
                    layout.name(),
                    rows
                );
            }
        }
    }
    // An odd-height lat-long too (width 2·h + 1 is not 2:1, but the mapping is defined).
    let env = EnvMap::latlong(RgbImage::new(33, 17), LatLongRows::Poles);
    assert!((env.total_solid_angle() - 4.0 * PI).abs() < 4.0 * PI * 1e-12);
}

#[test]
fn constant_map_gives_only_l00_and_pi_c_irradiance() {
    let c = 0.7f32;
    for (layout, size, rows) in CASES {
        let mut env = blank(layout, size, rows);
        fill(&mut env, |_| [c, 2.0 * c, 0.5 * c]);
        let sh = project(&env, 4);
        let l00 = c as f64 * (4.0 * PI).sqrt();
        let rel = (sh.coeffs[0][0] - l00).abs() / l00;
        // The solid angles sum to 4π to 1e-6; the rest is f32 summation.
        assert!(
            rel < 1e-6,
            "{}: L00 {} vs {l00}, rel {rel:e}",
            layout.name(),
            sh.coeffs[0][0]
        );
        for (i, v) in sh.coeffs.iter().enumerate().skip(1) {
            // Texel-centre quadrature integrates Y_lm (l > 0) to zero only up to the
            // midpoint-rule error h²/24·|∂²Y| ≈ (π/256)²/24·l(l+1)·|Y| ≲ 1e-4 (l ≤ 4).
            assert!(
                v[0].abs() < 1e-4 * l00,
                "{}: coefficient {i} = {}",
                layout.name(),
                v[0]
            );
        }
        let e = sh.to_irradiance();
        for d in [
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, -1.0],
            [0.6, 0.0, 0.8],
        ] {
            let v = e.eval(d);
            assert!(
                (v[0] - PI * c as f64).abs() < 1e-4 * PI * c as f64,
                "{}: E = {}",
                layout.name(),
                v[0]
            );
        }
    }
}

#[test]
fn map_equal_to_one_basis_function_recovers_it_for_every_layout() {
    let order = 4;
    for (layout, size, rows) in CASES {
        for (l, m) in [
            (1usize, -1i64),
            (1, 1),
            (2, -2),
            (2, 0),
            (3, 2),
            (4, -3),
            (4, 4),
        ] {
            let q = l * l + (l as i64 + m) as usize;
            let mut env = blank(layout, size, rows);
            fill(&mut env, |d| {
                let v = eval(order, d)[q] as f32;
                [v, v, v]
            });
            let sh = project(&env, order);
            // Midpoint quadrature of a degree-≤8 polynomial over texels of angular size h:
            // error ~ h²·l(l+1)/24 with h ≈ π/256 (lat-long/probe) or π/256 (128² faces, texels of π/2/128 at the face centre);
            // the lat-long rows on the poles have half-size cells at the poles.
            let tol = 2e-3;
            for i in 0..num_coeffs(order) {
                let expect = if i == q { 1.0 } else { 0.0 };
                let got = sh.coeffs[i][0];
                assert!(
                    (got - expect).abs() < tol,
                    "{} {rows:?}: map Y_{l},{m}: coefficient {i} = {got}",
                    layout.name()
                );
            }
        }
    }
}

fn lcg_map(w: usize, h: usize, seed: u64) -> RgbImage {
    let mut img = RgbImage::new(w, h);
    let mut s = seed;
    for p in &mut img.pixels {
        for c in p.iter_mut() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            *c = ((s >> 40) as f32 / (1u64 << 24) as f32).powi(3) * 10.0;
        }
    }
    img
}

#[test]
fn latlong_fast_path_equals_direct_projection() {
    // An odd width (no column pairing) and an even one whose half rows hold two full
    // blocks of 256 texels and a tail of 3 (columns paired half a turn apart).
    for (rows, w, h) in [
        (LatLongRows::Centre, 203, 101),
        (LatLongRows::Poles, 203, 101),
        (LatLongRows::Centre, 1030, 37),
        (LatLongRows::Poles, 1030, 37),
    ] {
        let env = EnvMap::latlong(lcg_map(w, h, 5), rows);
        for order in [0, 1, 2, 5, 8] {
            let fast = project(&env, order);
            let direct = project_direct(&env, order);
            let scale = direct.coeffs[0][0].abs();
            for (a, b) in fast.coeffs.iter().zip(&direct.coeffs) {
                for ch in 0..3 {
                    // f32 moment lanes against f64 per-texel sums: ~1e-6 relative.
                    assert!(
                        (a[ch] - b[ch]).abs() < 2e-6 * scale,
                        "{w}×{h} order {order}: {} vs {}",
                        a[ch],
                        b[ch]
                    );
                }
            }
        }
    }
}

#[test]
fn projection_has_the_same_bits_for_one_and_two_threads() {
    let env = EnvMap::latlong(lcg_map(512, 256, 9), LatLongRows::Centre);
    let cube = env.convert(Layout::Faces, 48, LatLongRows::Centre).unwrap();
    let run = |threads: usize, e: &EnvMap| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| project(e, 8))
    };
    for e in [&env, &cube] {
        let a = run(1, e);
        let b = run(2, e);
        let c = run(3, e);
        let bits = |s: &glint_core::sh::ShCoeffs| {
            s.coeffs
                .iter()
                .flat_map(|c| c.map(f64::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b));
        assert_eq!(bits(&a), bits(&c));
    }
}

#[test]
fn rotating_coefficients_equals_projecting_the_rotated_map() {
    // A smooth band-limited map (order 8) so that resampling error is small and known.
    let order = 8;
    let mut src = glint_core::sh::ShCoeffs::zeros(order, glint_core::sh::Kind::Radiance);
    for (i, c) in src.coeffs.iter_mut().enumerate() {
        let v = 1.0 / (1.0 + i as f64) * ((i as f64 * 1.7).sin());
        *c = [v, 0.5 * v, if i == 0 { 3.0 } else { v }];
    }
    let r = glint_core::sh::rotate::rotation_y(37.0);
    let r2 = {
        // then about X by 23°
        let (s, c) = 23f64.to_radians().sin_cos();
        let rx = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    m[i][j] += rx[i][k] * r[k][j];
                }
            }
        }
        m
    };
    let rt = [
        [r2[0][0], r2[1][0], r2[2][0]],
        [r2[0][1], r2[1][1], r2[2][1]],
        [r2[0][2], r2[1][2], r2[2][2]],
    ];
    let mut env = EnvMap::latlong(RgbImage::new(512, 256), LatLongRows::Centre);
    let mut rotated = env.clone();
    fill(&mut env, |d| src.eval(d).map(|v| v as f32));
    // (Rf)(d) = f(R⁻¹ d)
    fill(&mut rotated, |d| {
        let di = [
            rt[0][0] * d[0] + rt[0][1] * d[1] + rt[0][2] * d[2],
            rt[1][0] * d[0] + rt[1][1] * d[1] + rt[1][2] * d[2],
            rt[2][0] * d[0] + rt[2][1] * d[1] + rt[2][2] * d[2],
        ];
        src.eval(di).map(|v| v as f32)
    });
    let a = rotate(&project(&env, order), r2);
    let b = project(&rotated, order);
    for (i, (x, y)) in a.coeffs.iter().zip(&b.coeffs).enumerate() {
        for ch in 0..3 {
            // Both are midpoint quadratures of the same band-limited function on a 512×256
            // grid: each differs from the exact coefficient by ~h²·l(l+1)/24·|c| ≲ 1e-3·|c|.
            assert!(
                (x[ch] - y[ch]).abs() < 2e-3,
                "coefficient {i}: {} vs {}",
                x[ch],
                y[ch]
            );
        }
    }
}
