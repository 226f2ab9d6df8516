//! IBL bake stages against brute force: the specular prefilter, DFG table, energy
//! compensation (white furnace), irradiance cube, and KTX2 files read back by the
//! independent `ktx2` crate.

use glam::DVec3;
use glint_core::brdf::microfacet::{fresnel_schlick, specular, Distribution};
use glint_core::envmap::{EnvMap, LoadOptions};
use glint_core::ibl::dfg::{dfg_table, multiscatter_factor};
use glint_core::ibl::prefilter::{prefilter, prefiltered_reference, PrefilterParams};
use glint_core::ibl::{CubeMips, RoughnessLadder};
use glint_core::image::luminance;
use glint_core::reference::texels;
use glint_core::testing::shared_file;
use std::f64::consts::PI;
use std::time::Instant;

/// ∫ f(l)·(n·l) dl over the hemisphere for view `v`, by quadrature in the half-vector
/// domain: θ_h through the lobe's own CDF so that narrow lobes are resolved
/// (Gauss–Legendre-free midpoint rule, 2000 × 256 points), then l = reflect(v, h) with
/// dl = 4 (v·h) dh. Independent of the sampling code of the table.
fn albedo_quadrature(dist: Distribution, r: f64, n_v: f64, weight: impl Fn(f64) -> f64) -> f64 {
    let v = DVec3::new((1.0 - n_v * n_v).sqrt(), 0.0, n_v);
    let (nt, np) = (2000usize, 256usize);
    let mut s = 0.0;
    for i in 0..nt {
        // u ∈ (0,1) → tan²θ_h via the distribution's CDF of D cos (exact maps, written here).
        let u = (i as f64 + 0.5) / nt as f64;
        let (cos_h, pdf_h) = match dist {
            Distribution::Beckmann => {
                let tan2 = -r * r * (1.0 - u).ln();
                let c = 1.0 / (1.0 + tan2).sqrt();
                (c, glint_core::brdf::microfacet::beckmann_d(c, r) * c)
            }
            Distribution::Ggx => {
                let tan2 = r * r * u / (1.0 - u);
                let c = 1.0 / (1.0 + tan2).sqrt();
                (c, glint_core::brdf::microfacet::ggx_d(c, r) * c)
            }
        };
        let sin_h = (1.0 - cos_h * cos_h).sqrt();
        for j in 0..np {
            let phi = 2.0 * PI * (j as f64 + 0.5) / np as f64;
            let h = DVec3::new(sin_h * phi.cos(), sin_h * phi.sin(), cos_h);
            let v_h = v.dot(h);
            if v_h <= 0.0 {
                continue;
            }
            let l = 2.0 * v_h * h - v;
            if l.z <= 0.0 {
                continue;
            }
            let f = specular(dist, r, [1.0; 3], v, l)[0]; // F = 1
                                                          // dω_l = 4 (v·h) dω_h and dω_h = du dφ / pdf_h(θ) per unit (u, φ/2π) measure.
            let dw_h = (1.0 / nt as f64) * (1.0 / np as f64) / pdf_h;
            s += f * l.z * weight(v_h) * 4.0 * v_h * dw_h;
        }
    }
    s
}

#[test]
fn dfg_table_matches_numerical_integration() {
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        let lut = dfg_table(32, dist, 1024);
        let mut worst = 0.0f64;
        for (k, (mu, r)) in [
            (0.9, 0.1),
            (0.5, 0.5),
            (0.2, 0.8),
            (0.7, 0.3),
            (0.35, 0.95),
            (0.95, 0.6),
        ]
        .iter()
        .enumerate()
        {
            let got = lut.lookup(*mu, *r);
            let a = albedo_quadrature(dist, *r, *mu, |vh| 1.0 - (1.0 - vh).powi(5));
            let b = albedo_quadrature(dist, *r, *mu, |vh| (1.0 - vh).powi(5));
            let e = albedo_quadrature(dist, *r, *mu, |_| 1.0);
            for (g, x) in got.iter().zip([a, b, e]) {
                worst = worst.max((g - x).abs());
                // ≤ 0.5% absolute: 1024 Hammersley samples plus bilinear interpolation on
                // a 32² table (the default 128² is finer still).
                assert!(
                    (g - x).abs() <= 0.005,
                    "{dist:?} point {k} (μ={mu}, r={r}): table {g} vs quadrature {x}"
                );
            }
        }
        eprintln!("{dist:?}: worst DFG error {worst:.2e}");
    }
}

#[test]
fn white_furnace_with_compensation_reflects_all_energy() {
    // Uniform white environment, F0 = 1: reflected fraction = E_ss(μ, r) (quadrature, not
    // the table); compensated = E_ss · (1 + F0 (1/E_ss,table − 1)).
    for dist in [Distribution::Beckmann, Distribution::Ggx] {
        let lut = dfg_table(64, dist, 1024);
        let mut worst_uncomp = 1.0f64;
        for r in [0.1, 0.3, 0.5, 0.7, 0.9, 1.0] {
            for mu in [0.2, 0.5, 0.9] {
                let e_ss = albedo_quadrature(dist, r, mu, |_| 1.0);
                let k = multiscatter_factor([1.0; 3], lut.lookup(mu, r)[2])[0];
                let comp = e_ss * k;
                assert!(
                    (0.99..=1.01).contains(&comp),
                    "{dist:?} r={r} μ={mu}: compensated {comp}"
                );
                worst_uncomp = worst_uncomp.min(e_ss);
            }
        }
        // Without compensation a rough conductor visibly loses energy.
        assert!(
            worst_uncomp < 0.8,
            "{dist:?}: uncompensated minimum {worst_uncomp}"
        );
        eprintln!("{dist:?}: uncompensated minimum albedo {worst_uncomp:.3}");
    }
    // Schlick at normal incidence is F0, at grazing 1.
    assert_eq!(fresnel_schlick([0.04; 3], 1.0)[0], 0.04);
    assert_eq!(fresnel_schlick([0.04; 3], 0.0)[0], 1.0);
}

/// Per level with a lobe (1..): mean and max relative luminance error of the prefiltered
/// cube against the brute-force convolution, at 120 texel centres per level.
fn prefilter_errors(env: &EnvMap, cube: &CubeMips, rough: &[f64]) -> Vec<(f64, f64)> {
    let tex = texels(env);
    (1..rough.len())
        .map(|level| {
            let r = rough[level];
            let faces = &cube.levels[level];
            let s = faces[0].width;
            let total = 6 * s * s;
            let stride = (total / 120).max(1);
            let mut errs = vec![];
            for t in (0..total).step_by(stride) {
                let (f, x, y) = (t / (s * s), t % s, (t / s) % s);
                let d = glint_core::envmap::cube::direction(f, s, x as f64 + 0.5, y as f64 + 0.5);
                let got = faces[f].get(x, y).map(|v| v as f64);
                let want = prefiltered_reference(env, &tex, d, r, Distribution::Beckmann);
                let (g, w) = (luminance(got), luminance(want));
                errs.push((g - w).abs() / w);
            }
            let mean = errs.iter().sum::<f64>() / errs.len() as f64;
            (mean, errs.iter().cloned().fold(0.0, f64::max))
        })
        .collect()
}

#[test]
fn prefiltered_specular_matches_brute_force_on_a_sunny_map() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    use glint_core::ibl::bundle::DEFAULT_SAMPLE_ERROR;
    use glint_core::ibl::prefilter::prefilter_counted;
    let Some(p) = shared_file("data/hdr/venice_sunset_1k.hdr") else {
        return;
    };
    let env = EnvMap::load(&p, LoadOptions::default()).unwrap().env;
    let source = CubeMips::from_env(&env, 256).unwrap();
    let ladder_params = |ladder, min_face, error_target: f64| PrefilterParams {
        size: 128,
        samples: 1024,
        error_target,
        distribution: Distribution::Beckmann,
        ladder,
        min_face,
    };
    let params = |e| ladder_params(RoughnessLadder::Linear, 1, e);
    let t0 = Instant::now();
    let (cube, rough) = prefilter(&source, params(0.0)).unwrap();
    eprintln!(
        "prefilter 128² (+source 256²): {:.2} s",
        t0.elapsed().as_secs_f64()
    );
    let fixed = prefilter_errors(&env, &cube, &rough);
    for (k, (mean, max)) in fixed.iter().enumerate() {
        let level = k + 1;
        eprintln!(
            "level {level} (m = {:.3}), 1024 samples: mean rel err {:.3}%, max {:.3}%",
            rough[level],
            100.0 * mean,
            100.0 * max
        );
        assert!(
            *mean <= 0.02 && *max <= 0.10,
            "level {level}: mean {mean}, max {max}"
        );
    }
    // With the error target (on glint's texel-matched ladder, whose fine levels hold
    // narrow lobes), each level takes the fewest samples whose estimated mean error is
    // within it: the narrow lobes fewer than the cap, every level at most the cap; each
    // level's mean error then stays within the fixed count's plus 3 × the target (an
    // estimate of the error, not a bound), its max within the same 10%.
    let matched = |e| ladder_params(RoughnessLadder::TexelMatched, 4, e);
    let (cube, rough) = prefilter(&source, matched(0.0)).unwrap();
    let fixed = prefilter_errors(&env, &cube, &rough);
    let (cube, rough, counts) = prefilter_counted(&source, matched(DEFAULT_SAMPLE_ERROR)).unwrap();
    eprintln!("samples per level with error target {DEFAULT_SAMPLE_ERROR}: {counts:?}");
    assert_eq!(counts[0], 0);
    assert!(counts[1..].iter().all(|&n| (32..=1024).contains(&n)));
    assert!(
        counts[1] < 1024,
        "the narrowest lobe takes fewer samples: {counts:?}"
    );
    let adaptive = prefilter_errors(&env, &cube, &rough);
    for (k, ((mean, max), (fixed_mean, _))) in adaptive.iter().zip(&fixed).enumerate() {
        let level = k + 1;
        eprintln!(
            "level {level}, {} samples: mean rel err {:.3}%, max {:.3}%",
            counts[level],
            100.0 * mean,
            100.0 * max
        );
        assert!(
            *mean <= fixed_mean + 3.0 * DEFAULT_SAMPLE_ERROR && *max <= 0.10,
            "level {level} with {} samples: mean {mean} (fixed {fixed_mean}), max {max}",
            counts[level]
        );
    }
    // An invalid target is an error, not a panic.
    assert!(prefilter(&source, params(f64::NAN)).is_err());
    assert!(prefilter(&source, params(-1.0)).is_err());
}

#[test]
fn irradiance_cube_from_sh_matches_direct_convolution() {
    use glint_core::envmap::{EnvMap, LatLongRows};
    use glint_core::ibl::irradiance::{irradiance_cube_direct, irradiance_cube_from_sh};
    use glint_core::sh::{Kind, ShCoeffs};
    // A positive band-limited map (bands 0..2): its irradiance is exactly order 2, so the
    // SH cube and the direct convolution differ only by the quadrature of the 256×128 map.
    let mut sh = ShCoeffs::zeros(2, Kind::Radiance);
    sh.coeffs[0] = [3.0, 2.0, 1.0];
    sh.coeffs[1] = [0.8, 0.5, 0.2];
    sh.coeffs[3] = [-0.4, 0.1, 0.3];
    sh.coeffs[6] = [0.3, -0.2, 0.1];
    let env = glint_core::sh::reconstruct::reconstruct(
        &sh,
        glint_core::envmap::Layout::LatLong,
        256,
        LatLongRows::Centre,
    )
    .unwrap();
    let env = EnvMap::latlong(env.images()[0].clone(), LatLongRows::Centre);
    let a = irradiance_cube_from_sh(&glint_core::sh::project(&env, 2).to_irradiance(), 8);
    let b = irradiance_cube_direct(&env, 8);
    for (fa, fb) in a.iter().zip(&b) {
        for (pa, pb) in fa.pixels.iter().zip(&fb.pixels) {
            for c in 0..3 {
                // Midpoint quadrature on π/128 texels: ≲ 1e-3 relative.
                assert!(
                    (pa[c] - pb[c]).abs() <= 2e-3 * pb[c].abs().max(0.1),
                    "{pa:?} vs {pb:?}"
                );
            }
        }
    }
}
