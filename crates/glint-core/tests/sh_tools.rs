//! Windows, export formats, reconstruction and layout conversion.

use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use glint_core::sh::export::{filament, filament_polynomials, three_js, three_js_radiance_at};
use glint_core::sh::reconstruct::reconstruct;
use glint_core::sh::window::{apply, lanczos_cutoff, weights, Window, AUTO_CHECK_DIRECTIONS};
use glint_core::sh::{project, Kind, ShCoeffs};
use glint_core::sphere::fibonacci_sphere;
use glint_core::testing::shared_file;
use std::f64::consts::PI;

fn sample_sh(order: usize) -> ShCoeffs {
    let mut sh = ShCoeffs::zeros(order, Kind::Radiance);
    for (i, c) in sh.coeffs.iter_mut().enumerate() {
        let v = if i == 0 {
            3.0
        } else {
            (i as f64 * 0.9).sin() * 0.8
        };
        *c = [v, 0.5 * v + 0.1, -0.3 * v + 0.05];
    }
    sh
}

#[test]
fn hann_and_lanczos_weights_have_their_closed_forms() {
    let h = weights(Window::Hann, 2);
    assert!(
        (h[0] - 1.0).abs() < 1e-15 && (h[1] - 0.75).abs() < 1e-15 && (h[2] - 0.25).abs() < 1e-15
    );
    let l = weights(Window::Lanczos, 2);
    let sinc = |x: f64| (PI * x).sin() / (PI * x);
    assert!((l[1] - sinc(1.0 / 3.0)).abs() < 1e-15 && (l[2] - sinc(2.0 / 3.0)).abs() < 1e-15);
    assert_eq!(weights(Window::None, 5), vec![1.0; 6]);
    assert_eq!(lanczos_cutoff(3, 3.0), 0.0);
}

fn min_irradiance(sh: &ShCoeffs) -> f64 {
    let e = sh.to_irradiance();
    fibonacci_sphere(AUTO_CHECK_DIRECTIONS)
        .iter()
        .map(|d| {
            let v = e.eval(*d);
            v[0].min(v[1]).min(v[2])
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn auto_window_is_the_weakest_lanczos_cutoff_that_removes_negative_irradiance() {
    // A narrow bright lobe (a "sun") truncated at order 8 rings negative.
    let order = 8;
    let sun = [0.3f64, 0.8, 0.52];
    let n = (sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]).sqrt();
    let sun = sun.map(|v| v / n);
    let mut sh = ShCoeffs::zeros(order, Kind::Radiance);
    // Coefficients of a delta of power 100 at `sun`: 100·Y_lm(sun).
    let y = glint_core::sh::basis::eval(order, sun);
    for (c, yv) in sh.coeffs.iter_mut().zip(&y) {
        *c = [100.0 * yv; 3];
    }
    sh.coeffs[0][0] += 0.01;
    assert!(min_irradiance(&sh) < 0.0, "the test lobe must ring");
    let w = apply(&sh, Window::Auto);
    let cutoff = w.cutoff.expect("a cutoff is needed");
    assert!(min_irradiance(&w.coeffs) >= 0.0);
    // Slightly weaker is negative again: the chosen cutoff is (to bisection accuracy) the weakest.
    let weaker = sh.scaled_bands(
        &(0..=order)
            .map(|l| lanczos_cutoff(l, cutoff * 1.01))
            .collect::<Vec<_>>(),
    );
    assert!(min_irradiance(&weaker) < 0.0);
    // A map that does not ring is left alone.
    let mut flat = ShCoeffs::zeros(order, Kind::Radiance);
    flat.coeffs[0] = [1.0; 3];
    let a = apply(&flat, Window::Auto);
    assert!(a.cutoff.is_none() && a.coeffs == flat);
}

#[test]
fn three_js_export_matches_three_js_formulas() {
    let sh = sample_sh(2);
    let arr = three_js(&sh);
    let e = sh.to_irradiance();
    // three.js direction d sees glint's light from R_y(−90°)·d (the export's frame change).
    let r = glint_core::sh::rotate::rotation_y(-glint_core::sh::export::THREE_JS_ROTATION_Y_DEG);
    let to_glint =
        |d: [f64; 3]| [0, 1, 2].map(|i| r[i][0] * d[0] + r[i][1] * d[1] + r[i][2] * d[2]);
    for d in fibonacci_sphere(50) {
        let [x, y, z] = d;
        // three.js SphericalHarmonics3.getIrradianceAt, constants as printed in its source.
        let c = |i: usize, ch: usize| arr[3 * i + ch];
        for ch in 0..3 {
            let v = c(0, ch) * 0.886227
                + c(1, ch) * 2.0 * 0.511664 * y
                + c(2, ch) * 2.0 * 0.511664 * z
                + c(3, ch) * 2.0 * 0.511664 * x
                + c(4, ch) * 2.0 * 0.429043 * x * y
                + c(5, ch) * 2.0 * 0.429043 * y * z
                + c(6, ch) * (0.743125 * z * z - 0.247708)
                + c(7, ch) * 2.0 * 0.429043 * x * z
                + c(8, ch) * 0.429043 * (x * x - y * y);
            let ours = e.eval(to_glint(d))[ch];
            assert!((v - ours).abs() < 2e-5 * 3.0, "irradiance {v} vs {ours}");
        }
        let rad = three_js_radiance_at(&arr, d);
        let ours = sh.eval(to_glint(d));
        for ch in 0..3 {
            assert!((rad[ch] - ours[ch]).abs() < 1e-9, "{rad:?} vs {ours:?}");
        }
    }
}

#[test]
fn filament_export_gives_irradiance_over_pi_in_its_shader() {
    let sh = sample_sh(2);
    let f = filament(&sh);
    let e = sh.to_irradiance();
    for d in fibonacci_sphere(50) {
        let p = filament_polynomials(d);
        for ch in 0..3 {
            let v: f64 = (0..9).map(|i| f[i][ch] * p[i]).sum();
            assert!((v - e.eval(d)[ch] / PI).abs() < 1e-12);
        }
    }
    // White furnace: constant radiance c gives sh[0] = c (Lambert albedo 1 reflects c).
    let mut c = ShCoeffs::zeros(2, Kind::Radiance);
    c.coeffs[0] = [2.5 * (4.0 * PI).sqrt(); 3];
    assert!((filament(&c)[0][0] - 2.5).abs() < 1e-12);
}

#[test]
fn reconstruction_projects_back_to_the_same_coefficients() {
    let sh = sample_sh(4);
    for (layout, size) in [
        (Layout::LatLong, 512),
        (Layout::Faces, 128),
        (Layout::AngularProbe, 256),
    ] {
        let env = reconstruct(&sh, layout, size, LatLongRows::Centre).unwrap();
        let back = project(&env, 4);
        for (a, b) in back.coeffs.iter().zip(&sh.coeffs) {
            for ch in 0..3 {
                // Midpoint quadrature of a band-4 function: ≲ h²·l(l+1)/24·|c| ≈ 1e-3.
                assert!(
                    (a[ch] - b[ch]).abs() < 3e-3,
                    "{}: {} vs {}",
                    layout.name(),
                    a[ch],
                    b[ch]
                );
            }
        }
    }
}

#[test]
fn conversion_between_layouts_preserves_the_lighting() {
    let Some(p) = shared_file("data/hdr/venice_sunset_1k.hdr") else {
        return;
    };
    let src = EnvMap::load(&p, LoadOptions::default()).unwrap().env;
    let reference = project(&src, 2);
    let l00 = reference.coeffs[0][2];
    for (layout, size) in [
        (Layout::Faces, 256),
        (Layout::CrossHorizontal, 256),
        (Layout::CrossVertical, 256),
        (Layout::AngularProbe, 512),
        (Layout::LatLong, 1024),
    ] {
        let conv = src.convert(layout, size, LatLongRows::Centre).unwrap();
        let sh = project(&conv, 2);
        let worst = sh
            .coeffs
            .iter()
            .zip(&reference.coeffs)
            .flat_map(|(a, b)| (0..3).map(move |c| (a[c] - b[c]).abs()))
            .fold(0.0, f64::max);
        // Box-filtered bilinear resampling, as the shared derived files (≤ 0.25% of L00).
        assert!(
            worst < 0.003 * l00,
            "{}: {worst} vs L00 {l00}",
            layout.name()
        );
        // Writing and re-reading the layout's own files gives the same map.
        for (name, img) in conv.to_files() {
            if name.is_none() && layout != Layout::LatLong {
                let back =
                    EnvMap::from_image(std::path::Path::new("x"), img, None, LatLongRows::Centre)
                        .unwrap();
                assert_eq!(back.layout(), layout);
                assert!(
                    back.images() == conv.images(),
                    "{}: cross/probe round trip",
                    layout.name()
                );
            }
        }
    }
}

#[test]
fn bilinear_lookup_hits_texel_values_at_texel_centres() {
    let mut env = EnvMap::latlong(glint_core::RgbImage::new(16, 8), LatLongRows::Centre);
    for (i, p) in env.images_mut()[0].pixels.iter_mut().enumerate() {
        *p = [i as f32; 3];
    }
    for y in 0..8 {
        for x in 0..16 {
            let d = env.direction_of(0, x as f64, y as f64).unwrap();
            let v = env.radiance(d)[0];
            assert!((v - (y * 16 + x) as f32).abs() < 1e-3, "({x},{y}): {v}");
            assert_eq!(env.nearest_texel(d), (0, x, y));
        }
    }
    // Conventions: u = 0.25 → +X, u = 0.5 → +Z, u = 0 → −Z, row 0 → +Y.
    let d = glint_core::envmap::latlong::direction(PI / 2.0, 2.0 * PI * 0.25);
    assert!((d[0] - 1.0).abs() < 1e-12);
    let d = glint_core::envmap::latlong::direction(PI / 2.0, 2.0 * PI * 0.5);
    assert!((d[2] - 1.0).abs() < 1e-12);
    let d = glint_core::envmap::latlong::direction(PI / 2.0, 0.0);
    assert!((d[2] + 1.0).abs() < 1e-12);
}

#[test]
fn cube_and_probe_mappings_invert_their_directions() {
    for layout in [Layout::Faces, Layout::AngularProbe] {
        let env = EnvMap::latlong(glint_core::RgbImage::new(4, 2), LatLongRows::Centre)
            .convert(layout, 32, LatLongRows::Centre)
            .unwrap();
        for k in 0..env.images().len() {
            for (x, y) in [(0.0, 0.0), (5.0, 17.0), (31.0, 31.0), (16.0, 3.0)] {
                if let Some(d) = env.direction_of(k, x, y) {
                    let (k2, x2, y2) = env.texel_of(d);
                    assert_eq!(k2, k);
                    assert!(
                        (x2 - x).abs() < 1e-9 && (y2 - y).abs() < 1e-9,
                        "{}: ({x},{y}) → ({x2},{y2})",
                        layout.name()
                    );
                }
            }
        }
    }
    // OpenGL major-axis table: +X face centre, right → −Z, down → −Y.
    use glint_core::envmap::cube;
    let d = cube::direction(0, 2, 2.0, 1.0); // right edge, middle row of px
    assert!(d[2] < -0.7 && d[0] > 0.7);
    let d = cube::direction(4, 2, 1.0, 2.0); // bottom edge of pz
    assert!(d[1] < -0.7 && d[2] > 0.7);
}

#[test]
fn f32_face_selection_agrees_with_the_f64_mapping() {
    use glint_core::envmap::cube::{face_st_f32, texel_of};
    for d in fibonacci_sphere(5000) {
        let (f, x, y) = texel_of(1, d);
        let (g, s, t) = face_st_f32([d[0] as f32, d[1] as f32, d[2] as f32]);
        // Ties between two major axes may pick either face; elsewhere they must agree.
        let a = [d[0].abs(), d[1].abs(), d[2].abs()];
        let mut sorted = a;
        sorted.sort_by(|p, q| q.partial_cmp(p).unwrap());
        if sorted[0] - sorted[1] > 1e-6 {
            assert_eq!(f, g);
            assert!((x - s as f64).abs() < 1e-5 && (y - t as f64).abs() < 1e-5);
        }
    }
}
