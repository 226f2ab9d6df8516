//! GPU baking equals the CPU code: SH projection within the f32 summation bound, the
//! specular prefilter within f32 rounding of the same samples.

mod common;
use common::*;
use glint_core::brdf::microfacet::Distribution;
use glint_core::envmap::{latlong, LatLongRows};
use glint_core::ibl::cubemap::CubeMips;
use glint_core::ibl::prefilter::{prefilter, PrefilterParams};
use glint_core::sh::basis;
use glint_gpu::bake::GpuBaker;

#[test]
fn gpu_sh_projection_equals_cpu() {
    let Some(gpu) = gpu() else { return };
    let baker = GpuBaker::new(&gpu).unwrap();
    for rows in [LatLongRows::Centre, LatLongRows::Poles] {
        let env = bundled_env(rows);
        for order in [2usize, 5, 8] {
            let cpu = glint_core::sh::project(&env, order);
            let gpu_sh = baker.project_sh(&gpu, &env, order).unwrap();
            // Rigorous bound for the GPU's f32 row sums: each of the W terms of a row is
            // formed with a few roundings (basis recurrence ~ (order + 4) operations) and
            // the running sum adds ≤ W roundings, so |Δc| ≤ (W + order + 8)·2⁻²⁴·Σ|L Y ω|.
            let img = &env.images()[0];
            let (w, h) = (img.width, img.height);
            let k = basis::normalisation(order);
            let n = basis::num_coeffs(order);
            let mut abs_sum = vec![[0.0f64; 3]; n];
            let mut y = vec![0.0; n];
            for j in 0..h {
                let th = latlong::row_theta(rows, h, j as f64);
                let om = latlong::texel_solid_angle(rows, w, h, j);
                for i in 0..w {
                    let d = latlong::direction(th, latlong::column_phi(w, i as f64));
                    basis::eval_with(order, &k, d, &mut y);
                    let l = img.get(i, j);
                    for c in 0..n {
                        for ch in 0..3 {
                            abs_sum[c][ch] += (l[ch] as f64 * y[c] * om).abs();
                        }
                    }
                }
            }
            let eps = (w + order + 8) as f64 * 2f64.powi(-24);
            for c in 0..n {
                for ch in 0..3 {
                    let d = (gpu_sh.coeffs[c][ch] - cpu.coeffs[c][ch]).abs();
                    assert!(
                        d <= eps * abs_sum[c][ch] + 1e-9,
                        "{rows:?} order {order} coeff {c}: |Δ| = {d:e} > {:e}",
                        eps * abs_sum[c][ch]
                    );
                }
            }
        }
    }
}

#[test]
fn gpu_prefilter_equals_cpu() {
    let Some(gpu) = gpu() else { return };
    let baker = GpuBaker::new(&gpu).unwrap();
    let env = bundled_env(LatLongRows::Centre);
    let source = CubeMips::from_env(&env, 64).unwrap();
    // Fixed counts on the linear ladder, and counts from an error target on the
    // texel-matched one (the GPU takes the same per-level counts).
    use glint_core::ibl::ladder::RoughnessLadder;
    for (dist, error_target, ladder) in [
        (Distribution::Beckmann, 0.0, RoughnessLadder::Linear),
        (Distribution::Ggx, 0.0, RoughnessLadder::Linear),
        (Distribution::Beckmann, 0.002, RoughnessLadder::TexelMatched),
    ] {
        let params = PrefilterParams {
            size: 32,
            samples: 128,
            error_target,
            distribution: dist,
            ladder,
            min_face: 1,
        };
        let (cpu, _) = prefilter(&source, params).unwrap();
        let g = baker.prefilter(&gpu, &source, params).unwrap();
        assert_eq!(cpu.levels.len(), g.levels.len());
        let mut worst = 0.0f64;
        for (k, (a, b)) in cpu.levels.iter().zip(&g.levels).enumerate() {
            for (fa, fb) in a.iter().zip(b) {
                for (pa, pb) in fa.pixels.iter().zip(&fb.pixels) {
                    for c in 0..3 {
                        let rel =
                            (pa[c] as f64 - pb[c] as f64).abs() / (pa[c] as f64).abs().max(1e-6);
                        worst = worst.max(rel);
                        // Same samples, same taps; the sums differ only in f32 rounding
                        // order (≤ N·2⁻²⁴ ≈ 8e-6 relative for N = 128 positive terms) and
                        // a tap that lands on the other side of a texel edge (continuous).
                        assert!(rel < 1e-4, "{dist:?} level {k}: {} vs {}", pa[c], pb[c]);
                    }
                }
            }
        }
        eprintln!("{dist:?}: worst relative difference {worst:.2e}");
    }
}
