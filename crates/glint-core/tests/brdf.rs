//! BRDF terms, sampling routines and low-discrepancy sequences against numerical answers.

use glam::DVec3;
use glint_core::brdf::material::Material;
use glint_core::brdf::microfacet::{beckmann_d, d, fresnel_dielectric, ggx_d, Distribution};
use glint_core::brdf::sampling::{
    beckmann_half_vector, cosine_hemisphere, cosine_hemisphere_pdf, ggx_half_vector,
    ggx_visible_normal, ggx_visible_normal_pdf, microfacet_reflection, microfacet_reflection_pdf,
};
use glint_core::brdf::sequence::{hammersley, sobol_owen};
use glint_core::brdf::shading::{shade_point_lights, PointLight};
use std::f64::consts::PI;

/// ∫ over the hemisphere of f(θ, φ) sin θ dθ dφ by a midpoint rule in (cos θ, φ) with the
/// θ grid refined towards the pole (where narrow lobes live): u = cos θ = 1 − t², t ∈ [0,1].
fn hemisphere_integral(f: impl Fn(DVec3) -> f64, nt: usize, nphi: usize) -> f64 {
    let mut s = 0.0;
    for i in 0..nt {
        let t = (i as f64 + 0.5) / nt as f64;
        let cos = 1.0 - t * t;
        let dcos = 2.0 * t / nt as f64;
        let sin = (1.0 - cos * cos).max(0.0).sqrt();
        for j in 0..nphi {
            let phi = 2.0 * PI * (j as f64 + 0.5) / nphi as f64;
            s += f(DVec3::new(sin * phi.cos(), sin * phi.sin(), cos)) * dcos * 2.0 * PI
                / nphi as f64;
        }
    }
    s
}

#[test]
fn beckmann_and_ggx_are_normalised() {
    for m in [0.05, 0.2, 0.5, 1.0] {
        // D depends on θ only: ∫ D cos dω = 2π ∫ D(u) u du over u = cos θ ∈ [0, 1].
        for dist in [Distribution::Beckmann, Distribution::Ggx] {
            let total = hemisphere_integral(|h| d(dist, h.z, m) * h.z, 200_000, 1);
            assert!(
                (total - 1.0).abs() < 1e-3,
                "{dist:?} m={m}: ∫D cos = {total}"
            );
        }
    }
}

#[test]
fn beckmann_formula_matches_its_definition() {
    // D = exp(−tan²θ/m²)/(π m² cos⁴θ) at a hand-computed point.
    let (m, th) = (0.3f64, 0.4f64);
    let expect = (-(th.tan().powi(2)) / (m * m)).exp() / (PI * m * m * th.cos().powi(4));
    assert!((beckmann_d(th.cos(), m) - expect).abs() < 1e-12 * expect);
    let a = 0.3f64;
    let expect = a * a / (PI * ((th.cos().powi(2)) * (a * a - 1.0) + 1.0).powi(2));
    assert!((ggx_d(th.cos(), a) - expect).abs() < 1e-12 * expect);
}

/// Histogram test: bins in (cos θ, φ); expected counts from the pdf integrated per bin.
fn histogram_matches_pdf(
    name: &str,
    sample: impl Fn([f64; 2]) -> Option<DVec3>,
    pdf: impl Fn(DVec3) -> f64,
) {
    let n = 400_000u32;
    let (nb_t, nb_p) = (16usize, 8usize);
    let mut hist = vec![0f64; nb_t * nb_p];
    let mut escaped = 0u32;
    for i in 0..n {
        match sample(sobol_owen(i, 7)) {
            Some(v) if v.z > 0.0 => {
                let bt = ((v.z * nb_t as f64) as usize).min(nb_t - 1);
                let mut phi = v.y.atan2(v.x);
                if phi < 0.0 {
                    phi += 2.0 * PI;
                }
                let bp = ((phi / (2.0 * PI) * nb_p as f64) as usize).min(nb_p - 1);
                hist[bt * nb_p + bp] += 1.0;
            }
            _ => escaped += 1,
        }
    }
    // Expected: ∫_bin pdf dω by a fine midpoint rule; the pdf must integrate to the
    // fraction of samples that stayed in the hemisphere.
    let mut total = 0.0;
    for bt in 0..nb_t {
        for bp in 0..nb_p {
            // Narrow lobes peak at z → 1: resolve the top bins finely.
            let (k, kk) = (if bt + 2 >= nb_t { 4000usize } else { 40 }, 20usize);
            let mut e = 0.0;
            for i in 0..k {
                let z = (bt as f64 + (i as f64 + 0.5) / k as f64) / nb_t as f64;
                let s = (1.0 - z * z).sqrt();
                for j in 0..kk {
                    let phi = 2.0 * PI * (bp as f64 + (j as f64 + 0.5) / kk as f64) / nb_p as f64;
                    e += pdf(DVec3::new(s * phi.cos(), s * phi.sin(), z));
                }
            }
            e *= (1.0 / nb_t as f64 / k as f64) * (2.0 * PI / nb_p as f64 / kk as f64);
            total += e;
            let expected = e * n as f64;
            let got = hist[bt * nb_p + bp];
            // Poisson noise (the QMC points do better) plus the bin-quadrature error.
            let tol = 5.0 * expected.sqrt() + 0.01 * expected + 5.0;
            assert!(
                (got - expected).abs() < tol,
                "{name}: bin ({bt},{bp}) got {got}, expected {expected:.1}"
            );
        }
    }
    let inside = 1.0 - escaped as f64 / n as f64;
    assert!(
        (total - inside).abs() < 5e-3,
        "{name}: pdf integrates to {total}, samples inside {inside}"
    );
}

#[test]
fn every_sampler_matches_its_pdf() {
    histogram_matches_pdf(
        "cosine",
        |u| Some(cosine_hemisphere(u).dir),
        cosine_hemisphere_pdf,
    );
    for m in [0.1, 0.4, 0.9] {
        histogram_matches_pdf(
            &format!("beckmann h m={m}"),
            |u| Some(beckmann_half_vector(u, m).dir),
            |h| beckmann_d(h.z, m) * h.z,
        );
        histogram_matches_pdf(
            &format!("ggx h a={m}"),
            |u| Some(ggx_half_vector(u, m).dir),
            |h| ggx_d(h.z, m) * h.z,
        );
        let wo = DVec3::new(0.6, 0.0, 0.8);
        histogram_matches_pdf(
            &format!("ggx vndf a={m}"),
            |u| Some(ggx_visible_normal(wo, m, u).dir),
            |h| ggx_visible_normal_pdf(wo, h, m),
        );
        for dist in [Distribution::Beckmann, Distribution::Ggx] {
            histogram_matches_pdf(
                &format!("{dist:?} reflection m={m}"),
                |u| Some(microfacet_reflection(dist, wo, m, u).dir),
                |wi| microfacet_reflection_pdf(dist, wo, wi, m),
            );
        }
    }
}

#[test]
fn sampler_pdfs_agree_with_returned_pdfs() {
    let wo = DVec3::new(0.3, -0.2, 0.93).normalize();
    for i in 0..200 {
        let u = hammersley(i, 200);
        for dist in [Distribution::Beckmann, Distribution::Ggx] {
            let s = microfacet_reflection(dist, wo, 0.35, u);
            if s.dir.z > 0.0 {
                let p = microfacet_reflection_pdf(dist, wo, s.dir, 0.35);
                assert!(
                    (p - s.pdf).abs() < 1e-9 * p.max(1.0),
                    "{dist:?}: {p} vs {}",
                    s.pdf
                );
            }
        }
    }
}

fn materials() -> Vec<Material> {
    let mut v = vec![Material::Diffuse {
        albedo: [0.8, 0.5, 0.2],
    }];
    for model in [Distribution::Beckmann, Distribution::Ggx] {
        for m in [1e-4, 0.05, 0.3, 1.0] {
            v.push(Material::CookTorrance {
                m,
                f0: [0.95, 0.64, 0.54],
                model,
            });
            v.push(Material::Paper {
                kd: [0.5, 0.1, 0.1],
                ks: 1.0,
                m,
                f0: [0.04; 3],
                model,
            });
        }
    }
    v
}

#[test]
fn reciprocity_and_no_nan_at_grazing_angles() {
    let dirs: Vec<DVec3> = (0..64)
        .map(|i| {
            let u = hammersley(i, 64);
            let z = u[0];
            let s = (1.0 - z * z).sqrt();
            DVec3::new(s * (2.0 * PI * u[1]).cos(), s * (2.0 * PI * u[1]).sin(), z)
        })
        .chain([
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 1.0, 1e-12).normalize(),
            DVec3::Z,
            DVec3::new(-1.0, 0.0, 0.0),
        ])
        .collect();
    for mat in materials() {
        for a in &dirs {
            for b in &dirs {
                let f1 = mat.eval(*a, *b);
                let f2 = mat.eval(*b, *a);
                for c in 0..3 {
                    assert!(
                        f1[c].is_finite() && f1[c] >= 0.0,
                        "{mat:?}: f({a},{b}) = {f1:?}"
                    );
                    assert!(
                        (f1[c] - f2[c]).abs() <= 1e-9 * f1[c].abs().max(1e-300),
                        "{mat:?}: reciprocity"
                    );
                }
            }
        }
        // N·V = 0 exactly.
        let f = mat.eval(DVec3::X, DVec3::Z);
        assert!(f.iter().all(|v| v.is_finite() && *v == 0.0));
    }
}

#[test]
fn fresnel_dielectric_limits() {
    let (r0, _) = fresnel_dielectric(1.0, 1.5);
    assert!((r0 - 0.04).abs() < 1e-12); // ((1.5−1)/(1.5+1))²
    let (r, _) = fresnel_dielectric(0.1, 1.0 / 1.5); // inside glass beyond the critical angle
    assert_eq!(r, 1.0);
    let (rg, _) = fresnel_dielectric(0.0, 1.5);
    assert!((rg - 1.0).abs() < 1e-12);
}

#[test]
fn paper_point_light_model_has_inverse_square_falloff_and_lambert_limit() {
    let white = Material::Diffuse { albedo: [1.0; 3] };
    let n = DVec3::Y;
    let v = DVec3::Y;
    let light = |d: f64| PointLight::new(DVec3::new(0.0, d, 0.0), [10.0; 3]);
    let a = shade_point_lights(&white, DVec3::ZERO, n, v, &[light(1.0)], [0.0; 3]);
    let b = shade_point_lights(&white, DVec3::ZERO, n, v, &[light(2.0)], [0.0; 3]);
    assert!((a[0] / b[0] - 4.0).abs() < 1e-12, "1/r²");
    assert!((a[0] - 10.0 / PI).abs() < 1e-12, "Lambert: albedo/π · I/r²");
    let amb = shade_point_lights(&white, DVec3::ZERO, n, v, &[], [0.3; 3]);
    assert!((amb[0] - 0.3).abs() < 1e-15, "ambient k_d I_a");
}

#[test]
fn material_json_errors_name_the_field() {
    let ok = serde_json::json!({"type": "cooktorrance", "m": 0.15, "f0": [0.967, 0.802, 0.325]});
    assert!(matches!(
        Material::from_json(&ok, "c").unwrap(),
        Material::CookTorrance { .. }
    ));
    for (bad, needle) in [
        (
            serde_json::json!({"type": "metal"}),
            "unknown material type 'metal'",
        ),
        (
            serde_json::json!({"type": "cooktorrance", "m": 0.0, "f0": 0.5}),
            "roughness",
        ),
        (
            serde_json::json!({"type": "cooktorrance", "m": 3.0, "f0": 0.5}),
            "roughness",
        ),
        (
            serde_json::json!({"type": "paper", "kd": [0.5, 0.1], "ks": 1, "m": 0.3, "f0": 0.04}),
            "kd",
        ),
        (serde_json::json!({"type": "dielectric"}), "ior"),
        (
            serde_json::json!({"type": "cooktorrance", "m": 0.2, "f0": 0.5, "model": "phong"}),
            "phong",
        ),
    ] {
        let e = Material::from_json(&bad, "scene.json: material")
            .unwrap_err()
            .to_string();
        assert!(e.contains(needle) && e.starts_with("scene.json"), "{e}");
    }
}

#[test]
fn low_discrepancy_sequences_are_deterministic_and_stratified() {
    assert_eq!(sobol_owen(5, 1), sobol_owen(5, 1));
    assert_ne!(sobol_owen(5, 1), sobol_owen(5, 2));
    // Every 16-point prefix of the scrambled (0,2)-sequence fills each of 16 strata once.
    for seed in [0u32, 3, 99] {
        let mut cols = [0; 16];
        let mut rows = [0; 16];
        for i in 0..16 {
            let p = sobol_owen(i, seed);
            cols[(p[0] * 16.0) as usize] += 1;
            rows[(p[1] * 16.0) as usize] += 1;
        }
        assert!(
            cols.iter().all(|c| *c == 1) && rows.iter().all(|c| *c == 1),
            "seed {seed}"
        );
    }
}

#[test]
fn f32_sin_cos_and_cosine_directions_match_f64() {
    use glint_core::brdf::sampling::{cosine_hemisphere_f32, sin_cos_2pi};
    use glint_core::brdf::sequence::sobol_owen_bits;
    let mut worst = 0.0f64;
    for k in (0..(1u32 << 20)).chain([u32::MAX, (1 << 29) - 1, 1 << 29, 3 << 30]) {
        let bits = k.wrapping_mul(4096).wrapping_add(k >> 8);
        let (s, c) = sin_cos_2pi(bits);
        let phi = 2.0 * PI * bits as f64 / 4_294_967_296.0;
        worst = worst
            .max((s as f64 - phi.sin()).abs())
            .max((c as f64 - phi.cos()).abs());
    }
    assert!(worst < 2.5e-7, "sin/cos error {worst:e}");
    // The f32 sampler gives the f64 one's directions to f32 precision.
    for seed in [0u32, 7, 43956] {
        for i in 0..4096 {
            let bits = sobol_owen_bits(i, seed);
            let want = cosine_hemisphere(sobol_owen(i, seed)).dir;
            let got = cosine_hemisphere_f32(bits);
            let err = (DVec3::new(got[0] as f64, got[1] as f64, got[2] as f64) - want).length();
            // u₀ cut to 24 bits (δ < 2⁻²⁴) moves r = √u₀ by < δ/(2√u₀) and z = √(1−u₀) by
            // < δ/(2√(1−u₀)) (at most √δ = 2⁻¹² at either end); the rest is f32 rounding
            // and the sine's 2.5e-7.
            let d = 2f64.powi(-24);
            let (r2, z2) = ((1.0 - want.z * want.z).max(d), (want.z * want.z).max(d));
            let bound = d / (2.0 * r2.sqrt()) + d / (2.0 * z2.sqrt()) + 1e-6;
            assert!(err < bound, "seed {seed}, i {i}: {err:e} > {bound:e}");
            let l = (got[0] * got[0] + got[1] * got[1] + got[2] * got[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-6, "unit length {l}");
        }
    }
}

#[test]
fn batched_f32_cosine_directions_are_the_single_ones() {
    use glint_core::brdf::sampling::{cosine_hemisphere_f32, cosine_hemisphere_f32_batch};
    use glint_core::brdf::sequence::SobolOwen;
    // Lengths around the block size, a start off zero and one near the index's wrap.
    for (seed, first, n) in [
        (0u32, 0u32, 1024usize),
        (7, 5, 1),
        (43956, 63, 130),
        (9, u32::MAX - 40, 100),
    ] {
        let s = SobolOwen::new(seed);
        let (mut x, mut y, mut z) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
        cosine_hemisphere_f32_batch(&s, first, &mut x, &mut y, &mut z);
        for i in 0..n {
            let want = cosine_hemisphere_f32(s.bits(first.wrapping_add(i as u32)));
            assert_eq!(
                [x[i].to_bits(), y[i].to_bits(), z[i].to_bits()],
                want.map(f32::to_bits),
                "seed {seed}, point {}",
                first.wrapping_add(i as u32)
            );
        }
    }
}
