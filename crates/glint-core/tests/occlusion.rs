//! Specular occlusion from a shadowed transfer (glint_core::brdf::occlusion) against
//! analytic values and a brute-force quadrature.

use glam::DVec3;
use glint_core::brdf::occlusion::transfer_specular_visibility;
use glint_core::sh::basis;
use glint_core::sh::irradiance::cosine_lobe;
use glint_core::sphere::fibonacci_sphere;
use std::f64::consts::PI;

/// The transfer of a point with normal `n` and visibility `v`, by quadrature.
fn transfer(order: usize, n: DVec3, v: impl Fn(DVec3) -> bool, dirs: &[DVec3]) -> Vec<f64> {
    let mut t = vec![0.0; basis::num_coeffs(order)];
    let w = 4.0 * PI / dirs.len() as f64;
    for &d in dirs {
        let c = n.dot(d);
        if c > 0.0 && v(d) {
            for (ti, y) in t.iter_mut().zip(basis::eval(order, d.to_array())) {
                *ti += w * c * y;
            }
        }
    }
    t
}

#[test]
fn unoccluded_points_keep_the_whole_lobe_and_occluders_remove_their_share() {
    let dirs: Vec<DVec3> = fibonacci_sphere(200_000)
        .into_iter()
        .map(DVec3::from_array)
        .collect();
    let n = DVec3::Y;
    let order = 4;
    // Unoccluded: the analytic transfer A_l Y_i(n) gives exactly 1 at every r above the
    // horizon and every roughness.
    let y = basis::eval(order, n.to_array());
    let open: Vec<f64> = (0..basis::num_coeffs(order))
        .map(|i| cosine_lobe((i as f64).sqrt() as usize) * y[i])
        .collect();
    for &m in &[0.02, 0.1, 0.5] {
        for &th in &[0.0f64, 0.5, 1.0, 1.4] {
            let r = DVec3::new(th.sin(), th.cos(), 0.0);
            let s = transfer_specular_visibility(&open, order, n, r, m);
            assert!((s - 1.0).abs() < 1e-9, "m {m} θ {th}: {s}");
        }
    }
    // A wall: everything with x > 0.3 is hidden. Lobes pointing into the wall lose most,
    // lobes pointing away keep nearly all.
    let wall = transfer(order, n, |d| d.x <= 0.3, &dirs);
    let mut shares = vec![];
    for &th in &[-1.2f64, -0.6, 0.0, 0.6, 1.2] {
        let r = DVec3::new(th.sin(), th.cos(), 0.0);
        let s = transfer_specular_visibility(&wall, order, n, r, 0.3);
        // Brute force: the share of the Gaussian lobe above the horizon that is visible.
        let (mut vis, mut all) = (0.0, 0.0);
        for &d in &dirs {
            if d.y > 0.0 {
                let a = d.dot(r).clamp(-1.0, 1.0).acos();
                let w = (-a * a / (4.0 * 0.3 * 0.3)).exp();
                all += w;
                if d.x <= 0.3 {
                    vis += w;
                }
            }
        }
        let brute = vis / all;
        eprintln!("θ {th}: estimate {s:.3}, brute force {brute:.3}");
        shares.push(s);
        // Order 4 truncates the wall's step: measured worst 0.081.
        assert!((s - brute).abs() <= 0.1, "θ {th}: {s} vs {brute}");
    }
    assert!(shares[0] > 0.95 && shares[4] < 0.25, "{shares:?}");
}
