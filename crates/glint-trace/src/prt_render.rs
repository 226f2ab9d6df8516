//! The PRT renderer (`glint validate --renderer prt`): the paper's fast path on the CPU.
//! Diffuse objects only: the radiance leaving a surface point is (ρ/π) Σ_i T_i L_i with
//! L_i the SH coefficients of the (rotated) environment and T the transfer at the point —
//! analytic clamped-cosine transfer for spheres (convex, so unshadowed is exact), the
//! per-vertex transfer of the mesh's PRT bake interpolated with barycentrics otherwise.
//! Background pixels show the environment itself. Each pixel is the mean of `spp`
//! jittered camera rays (the box filter of the references).

use crate::integrator::Rendered;
use crate::prt::Transfer;
use crate::rng::{mix64, Pcg32};
use crate::scene::TraceScene;
use glint_core::brdf::Material;
use glint_core::sh::{basis, cosine_lobe, ShCoeffs};
use glint_scene::scene::Shape;
use rayon::prelude::*;

/// Renders `scene` with PRT; `transfers[i]` is the bake of object i (None for spheres).
/// Returns None if an object is not diffuse.
pub fn render_prt(
    scene: &TraceScene,
    transfers: &[Option<Transfer>],
    light: &ShCoeffs,
    spp: u32,
    seed: u64,
) -> Option<Rendered> {
    if scene
        .scene
        .objects
        .iter()
        .any(|o| !matches!(o.material, Material::Diffuse { .. }))
    {
        return None;
    }
    let (w, h) = (scene.scene.camera.width, scene.scene.camera.height);
    let order = light.order;
    let n = basis::num_coeffs(order);
    let k = basis::normalisation(order);
    let a: Vec<f64> = (0..=order).map(cosine_lobe).collect();
    let px: Vec<([f32; 3], [f32; 3])> = (0..w * h)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let mut rng = Pcg32::new(mix64(seed ^ mix64(i as u64)), 7);
            let mut acc = [0.0f64; 3];
            let mut nsum = glam::DVec3::ZERO;
            let mut yb = vec![0.0; n];
            let mut t = vec![0.0f64; n];
            for _ in 0..spp {
                let [ux, uy] = rng.next_2d();
                let (o, d) = scene.scene.camera.ray(x as f64 + ux, y as f64 + uy);
                let Some(hit) = scene.intersect(o, d) else {
                    let l = scene.env.eval(d);
                    for c in 0..3 {
                        acc[c] += l[c];
                    }
                    continue;
                };
                nsum += hit.n_shade;
                let obj = &scene.scene.objects[hit.object];
                let Material::Diffuse { albedo } = obj.material else {
                    unreachable!()
                };
                match (&obj.shape, &transfers[hit.object]) {
                    (Shape::Mesh { mesh, .. }, Some(tr)) => {
                        let [va, vb, vc] = mesh.indices[hit.tri as usize];
                        let (wa, wb, wc) =
                            ((1.0 - hit.b1 - hit.b2) as f64, hit.b1 as f64, hit.b2 as f64);
                        let (ta, tb, tc) = (
                            tr.vertex(va as usize),
                            tr.vertex(vb as usize),
                            tr.vertex(vc as usize),
                        );
                        for i in 0..n {
                            t[i] = wa * ta[i] as f64 + wb * tb[i] as f64 + wc * tc[i] as f64;
                        }
                    }
                    _ => {
                        basis::eval_with(order, &k, hit.n_shade.to_array(), &mut yb);
                        for l in 0..=order {
                            for m in 0..2 * l + 1 {
                                t[l * l + m] = a[l] * yb[l * l + m];
                            }
                        }
                    }
                }
                for c in 0..3 {
                    let e: f64 = (0..n).map(|i| t[i] * light.coeffs[i][c]).sum();
                    acc[c] += albedo[c] / std::f64::consts::PI * e.max(0.0);
                }
            }
            let s = spp as f64;
            (acc.map(|v| (v / s) as f32), (nsum / s).as_vec3().to_array())
        })
        .collect();
    Some(Rendered {
        width: w,
        height: h,
        rgb: px.iter().map(|p| p.0).collect(),
        se: vec![[0.0; 3]; w * h],
        normal: px.iter().map(|p| p.1).collect(),
        samples: (w * h) as u64 * spp as u64,
    })
}
