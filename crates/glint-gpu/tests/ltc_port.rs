//! render/ltc.wgsl's disc integral (through its operation-for-operation port
//! glint_gpu::shade::ltc_disc, which the agreement tests tie to the GPU) against the f64
//! model it transcribes, glint_core::brdf::ltc::lobe_over_disc: the same tables, octagon,
//! 9-point rule and trust term, so the two cannot drift apart.

use glam::{DVec3, Vec3};
use glint_core::brdf::ltc::{lobe_over_disc, shading_frame, LtcTable};
use glint_core::brdf::microfacet::{d, g};
use glint_core::brdf::Distribution;
use glint_gpu::shade::{ltc_disc, ltc_inverse};

#[test]
fn the_shader_disc_integral_is_the_core_model_in_f32() {
    let mut worst = 0.0f64;
    for (model, dist) in [(0u32, Distribution::Beckmann), (1, Distribution::Ggx)] {
        for &m in &[0.03f64, 0.15, 0.5] {
            for &theta_deg in &[10.0f64, 50.0, 80.0] {
                for &sigma_deg in &[0.5f64, 3.0, 10.0] {
                    let th = theta_deg.to_radians();
                    let v = DVec3::new(th.sin(), 0.0, th.cos());
                    let refl = DVec3::new(-th.sin(), 0.0, th.cos());
                    let c = (refl + DVec3::new(0.0, 0.3 * m, 0.0)).normalize();
                    let sigma = sigma_deg.to_radians();
                    let e_ss = 0.8;
                    let lobe = |l: DVec3| {
                        if l.z <= 0.0 {
                            return 0.0;
                        }
                        let h = (v + l).normalize();
                        d(dist, h.z, m) * g(dist, h.z, v.z, l.z, v.dot(h), m) / (4.0 * v.z)
                    };
                    let inv = LtcTable::get(dist).inverse_matrix(v.z, m);
                    let want =
                        lobe_over_disc(inv, shading_frame(DVec3::Z, v), c, sigma.sin(), e_ss, lobe);
                    let (vf, cf) = (v.as_vec3(), c.as_vec3());
                    let n = Vec3::Z;
                    let got = ltc_disc(
                        ltc_inverse(vf.z, m as f32, model),
                        model,
                        n,
                        vf,
                        m as f32,
                        cf,
                        sigma.cos() as f32,
                        sigma.sin() as f32,
                        e_ss as f32,
                    ) as f64;
                    let rel = (got - want).abs() / want.abs().max(1e-6);
                    worst = worst.max(rel);
                    assert!(
                        // f32 against f64 (measured worst 8e-5; the edge sums cancel
                        // for small discs).
                        rel < 1e-3,
                        "{} m {m} θ {theta_deg}° σ {sigma_deg}°: port {got} vs model {want}",
                        dist.name()
                    );
                }
            }
        }
    }
    eprintln!("worst relative difference {worst:.2e}");
}
