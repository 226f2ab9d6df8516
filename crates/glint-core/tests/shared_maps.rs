//! Real maps from ../shared: every decoder and layout on real files, and SH irradiance
//! against the brute-force sum with a rigorous bound.

use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use glint_core::image::luminance;
use glint_core::reference::{
    irradiance_brute_force_texels, radiant_integral, relative_errors, summarise, texels,
    truncation_bound, REPORT_NORMALS,
};
use glint_core::sh::project;
use glint_core::sphere::fibonacci_sphere;
use glint_core::testing::shared_file;

const MAPS: [&str; 10] = [
    "venice_sunset_1k.hdr",
    "royal_esplanade_1k.hdr",
    "pedestrian_overpass_1k.hdr",
    "spruit_sunrise_1k.hdr",
    "blouberg_sunrise_2_1k.hdr",
    "moonless_golf_1k.hdr",
    "polyhaven_studio.hdr",
    "polyhaven_forest.hdr",
    "polyhaven_apartment.hdr",
    "polyhaven_night.hdr",
];

fn load(
    rel: &str,
    rows: LatLongRows,
    layout: Option<Layout>,
) -> Option<glint_core::envmap::Loaded> {
    let p = shared_file(rel)?;
    Some(EnvMap::load(&p, LoadOptions { layout, rows }).unwrap_or_else(|e| panic!("{rel}: {e}")))
}

#[test]
fn derived_layouts_match_the_latlong_read_with_rows_on_the_poles() {
    let Some(src) = load("data/hdr/royal_esplanade_1k.hdr", LatLongRows::Poles, None) else {
        return;
    };
    let reference = project(&src.env, 2);
    let l00 = reference.coeffs[0].iter().cloned().fold(0.0, f64::max);
    let files = [
        ("data/derived/cross_horizontal.hdr", Layout::CrossHorizontal),
        ("data/derived/cross_vertical.hdr", Layout::CrossVertical),
        ("data/derived/angular_probe_512.hdr", Layout::AngularProbe),
        ("data/derived", Layout::Faces),
        ("data/derived/royal_esplanade_1k_zip.exr", Layout::LatLong),
        ("data/derived/royal_esplanade_1k.pfm", Layout::LatLong),
    ];
    for (rel, layout) in files {
        let Some(d) = load(rel, LatLongRows::Poles, None) else {
            return;
        };
        assert_eq!(d.env.layout(), layout, "{rel}: detected layout");
        let sh = project(&d.env, 2);
        let mut worst = 0.0f64;
        for (a, b) in sh.coeffs.iter().zip(&reference.coeffs) {
            for ch in 0..3 {
                worst = worst.max((a[ch] - b[ch]).abs());
            }
        }
        eprintln!(
            "{rel}: max |ΔL| = {worst:.5} = {:.4}% of L00",
            100.0 * worst / l00
        );
        // LAYOUTS.md: resampling moved the SH by ≤ 0.25% of L00; the test holds it to 0.3%.
        assert!(
            worst < 0.003 * l00,
            "{rel}: max coefficient difference {worst} > 0.3% of L00 {l00}"
        );
    }
    // The same file read with texel-centre rows differs by ~1.7% (LAYOUTS.md): the option matters.
    let centre = load("data/hdr/royal_esplanade_1k.hdr", LatLongRows::Centre, None).unwrap();
    let shc = project(&centre.env, 2);
    let diff = shc
        .coeffs
        .iter()
        .zip(&reference.coeffs)
        .map(|(a, b)| (a[0] - b[0]).abs())
        .fold(0.0, f64::max);
    assert!(
        diff > 0.01 * l00,
        "row placement should move SH by ~1.7% of L00, moved {diff}"
    );
}

#[test]
fn shared_layouts_sh_json_agrees_with_our_projection() {
    // layouts_sh.json was made by an independent (Python) integration of the same files.
    let Some(p) = shared_file("data/derived/layouts_sh.json") else {
        return;
    };
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap();
    let expect = &json["sh_source_texel_centre_convention"];
    let src = load("data/hdr/royal_esplanade_1k.hdr", LatLongRows::Centre, None).unwrap();
    let sh = project(&src.env, 2);
    for i in 0..9 {
        for ch in 0..3 {
            let e = expect[i][ch].as_f64().unwrap();
            // The file prints 6 decimals; our f32 moments add ~1e-6 relative.
            assert!(
                (sh.coeffs[i][ch] - e).abs() < 2e-5 + 1e-5 * e.abs(),
                "coefficient {i}/{ch}: {} vs {e}",
                sh.coeffs[i][ch]
            );
        }
    }
}

#[test]
fn dwab_exr_decodes_with_negative_texels_reported() {
    for rel in ["data/hdr/dwab/sky.exr", "data/hdr/dwab/sunset.exr"] {
        let Some(d) = load(rel, LatLongRows::Centre, None) else {
            return;
        };
        assert_eq!((d.width, d.height), (512, 256));
        assert!(d.invalid_texels > 0, "{rel}: the file has negative texels");
        assert!(d.env.images()[0]
            .pixels
            .iter()
            .all(|p| p.iter().all(|c| c.is_finite() && *c >= 0.0)));
    }
}

#[test]
fn exr_and_pfm_copies_are_bit_identical_to_the_hdr() {
    let Some(h) = load("data/hdr/royal_esplanade_1k.hdr", LatLongRows::Centre, None) else {
        return;
    };
    for rel in [
        "data/derived/royal_esplanade_1k_zip.exr",
        "data/derived/royal_esplanade_1k.pfm",
    ] {
        let d = load(rel, LatLongRows::Centre, None).unwrap();
        assert!(
            d.env.images()[0] == h.env.images()[0],
            "{rel} differs from the .hdr"
        );
    }
}

/// SH irradiance against the brute-force sum on every CC0 map.
///
/// Both use the same texels, directions and solid angles, so they differ only by SH
/// truncation, which the addition theorem bounds per normal:
///   |E(n) − E_N(n)| ≤ κ_N ∫ L dω   (κ_N from `truncation_bound`),
/// a bound that holds for any non-negative map and fails if projection or irradiance
/// convolution is wrong. Also asserted: higher orders are more accurate on average, and
/// the sunny maps' order-2 error is large (a fact of SH9, not hidden).
#[test]
fn sh_irradiance_against_brute_force_on_every_map() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let normals = fibonacci_sphere(REPORT_NORMALS);
    println!("map | order | mean rel err | max rel err | bound kappa_N*Phi/min E");
    for name in MAPS {
        let Some(d) = load(&format!("data/hdr/{name}"), LatLongRows::Centre, None) else {
            return;
        };
        let t = texels(&d.env);
        let brute = irradiance_brute_force_texels(&t, &normals);
        let phi = luminance(radiant_integral(&t));
        let sh8 = project(&d.env, 8);
        let mut means = vec![];
        for order in [1usize, 2, 4, 6, 8] {
            let e = sh8.truncated(order).to_irradiance();
            let kappa = truncation_bound(order);
            let k = glint_core::sh::basis::normalisation(order);
            let mut scratch = vec![0.0; e.coeffs.len()];
            let mut min_e = f64::INFINITY;
            for (n, b) in normals.iter().zip(&brute) {
                let ys = luminance(e.eval_with(&k, *n, &mut scratch));
                let yb = luminance(*b);
                min_e = min_e.min(yb);
                assert!(
                    (ys - yb).abs() <= kappa * phi * (1.0 + 1e-9) + 1e-12,
                    "{name} order {order}: |E_sh − E_bf| = {} > κΦ = {}",
                    (ys - yb).abs(),
                    kappa * phi
                );
            }
            let r = summarise(&relative_errors(&e, &normals, &brute), normals.len());
            println!(
                "{name} | {order} | {:.4}% | {:.4}% | {:.1}%",
                100.0 * r.mean_rel_error,
                100.0 * r.max_rel_error,
                100.0 * kappa * phi / min_e
            );
            means.push(r.mean_rel_error);
        }
        // Truncation error falls with each even band added (A_l = 0 for odd l > 1).
        for w in means.windows(2) {
            assert!(
                w[1] < w[0],
                "{name}: mean error must fall with order ({means:?})"
            );
        }
        if name == "polyhaven_studio.hdr" || name == "royal_esplanade_1k.hdr" {
            // Small bright sources over a dark surround: where E(n) is small the SH9 ringing
            // of the bright lobe dominates; the relative error there is tens of percent.
            let e2 = sh8.truncated(2).to_irradiance();
            let r = summarise(&relative_errors(&e2, &normals, &brute), normals.len());
            assert!(
                r.max_rel_error > 0.2,
                "{name}: SH9 max relative error {} (expected large)",
                r.max_rel_error
            );
        }
    }
}
