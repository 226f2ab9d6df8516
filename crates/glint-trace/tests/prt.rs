//! PRT transfer against analytic answers and a brute-force ray-traced integral.

use glam::Vec3A;
use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use glint_core::reference::texels;
use glint_core::sh::{basis, project};
use glint_core::testing::shared_file;
use glint_scene::mesh::load_obj;
use glint_scene::prt::{decode, encode, Mode, PrtParams};
use glint_trace::bvh::{Bvh, Ray};
use glint_trace::prt::{bake, bake_vertices};
use rayon::prelude::*;

fn params(order: usize, mode: Mode, rays: u32) -> PrtParams {
    PrtParams {
        order,
        rays,
        bounces: 2,
        mode,
        albedo: 0.8,
    }
}

#[test]
fn unshadowed_transfer_is_the_clamped_cosine_projection() {
    let Some(p) = shared_file("data/mesh/icosphere_subdiv3.obj") else {
        return;
    };
    let mesh = load_obj(&p).unwrap();
    let bvh = Bvh::build(&mesh);
    let t = bake(&mesh, &bvh, params(4, Mode::Unshadowed, 0), &|_| {}).unwrap();
    // Independent: ∫ max(0, n·ω) Y(ω) dω by a 400×800 midpoint quadrature in (θ, φ).
    let k = basis::normalisation(4);
    let mut y = vec![0.0; 25];
    for v in [0usize, 100, 333, 641] {
        let n = Vec3A::from(mesh.normals[v]).as_dvec3();
        let mut q = [0.0f64; 25];
        let (nt, np) = (400, 800);
        for i in 0..nt {
            let th = std::f64::consts::PI * (i as f64 + 0.5) / nt as f64;
            for j in 0..np {
                let ph = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / np as f64;
                let w = [th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()];
                let c = n.x * w[0] + n.y * w[1] + n.z * w[2];
                if c <= 0.0 {
                    continue;
                }
                basis::eval_with(4, &k, w, &mut y);
                let dw = th.sin()
                    * (std::f64::consts::PI / nt as f64)
                    * (2.0 * std::f64::consts::PI / np as f64);
                for i in 0..25 {
                    q[i] += c * y[i] * dw;
                }
            }
        }
        for i in 0..25 {
            assert!(
                (t.vertex(v)[i] as f64 - q[i]).abs() < 2e-4,
                "vertex {v} coefficient {i}: {} vs {}",
                t.vertex(v)[i],
                q[i]
            );
        }
    }
}

#[test]
fn shadowed_transfer_of_a_convex_mesh_equals_unshadowed() {
    let Some(p) = shared_file("data/mesh/icosphere_subdiv3.obj") else {
        return;
    };
    let mesh = load_obj(&p).unwrap();
    let bvh = Bvh::build(&mesh);
    let u = bake(&mesh, &bvh, params(3, Mode::Unshadowed, 0), &|_| {}).unwrap();
    let s = bake(&mesh, &bvh, params(3, Mode::Shadowed, 1024), &|_| {}).unwrap();
    let mut worst = 0.0f32;
    for (a, b) in u.data.iter().zip(&s.data) {
        worst = worst.max((a - b).abs());
    }
    // Nothing is occluded on a convex mesh; what remains is the error of 1024 scrambled
    // Sobol directions on a smooth integrand (≲ 1e-2 of T_00 = √π ≈ 1.77).
    assert!(worst < 0.02, "worst difference {worst}");
    // Interreflection adds nothing on a convex mesh either.
    let i = bake(&mesh, &bvh, params(3, Mode::Interreflected, 256), &|_| {}).unwrap();
    let s256 = bake(&mesh, &bvh, params(3, Mode::Shadowed, 256), &|_| {}).unwrap();
    assert_eq!(i.data, s256.data);
}

#[test]
fn bunny_shadowed_irradiance_converges_with_order_to_the_ray_traced_integral() {
    let (Some(mp), Some(ep)) = (
        shared_file("data/mesh/bunny.obj"),
        shared_file("data/hdr/polyhaven_forest.hdr"),
    ) else {
        return;
    };
    let mesh = load_obj(&mp).unwrap();
    let bvh = Bvh::build(&mesh);
    // A 128×64 version of the map keeps the brute force affordable (8192 texels).
    let env = EnvMap::load(&ep, LoadOptions::default())
        .unwrap()
        .env
        .convert(Layout::LatLong, 128, LatLongRows::Centre)
        .unwrap();
    let tex = texels(&env);
    let verts: Vec<usize> = (0..mesh.positions.len())
        .step_by(mesh.positions.len() / 150)
        .collect();
    let size = 2.0f32;
    // Brute force: E(x) = Σ_i L_i V(x, ω_i) max(0, n·ω_i) ΔΩ_i, luminance.
    let brute: Vec<f64> = verts
        .par_iter()
        .map(|&v| {
            let n = Vec3A::from(mesh.normals[v]);
            let o = Vec3A::from(mesh.positions[v]) + n * (1e-4 * size);
            let mut e = 0.0;
            for i in 0..tex.x.len() {
                let d = Vec3A::new(tex.x[i] as f32, tex.y[i] as f32, tex.z[i] as f32);
                let c = n.dot(d);
                if c <= 0.0
                    || bvh.any_hit(&Ray {
                        origin: o,
                        dir: d,
                        t_max: f32::INFINITY,
                    })
                {
                    continue;
                }
                e += c as f64 * (0.2126 * tex.r[i] + 0.7152 * tex.g[i] + 0.0722 * tex.b[i]);
            }
            e
        })
        .collect();
    let sh = project(&env, 5);
    let mut errs = vec![];
    for order in [2usize, 3, 4, 5] {
        let t = bake_vertices(
            &mesh,
            &bvh,
            params(order, Mode::Shadowed, 8192),
            &verts,
            &|_| {},
        )
        .unwrap();
        let mut err = 0.0;
        for (k, _) in verts.iter().enumerate() {
            let tv = t.vertex(k);
            let mut e = [0.0f64; 3];
            for i in 0..tv.len() {
                for c in 0..3 {
                    e[c] += tv[i] as f64 * sh.coeffs[i][c];
                }
            }
            let y = 0.2126 * e[0] + 0.7152 * e[1] + 0.0722 * e[2];
            err += (y - brute[k]).abs() / brute[k].max(1e-9);
        }
        errs.push(err / verts.len() as f64);
    }
    eprintln!("bunny shadowed irradiance, mean rel error by order 2..5: {errs:?}");
    assert!(errs[3] < errs[0], "order 5 must beat order 2: {errs:?}");
    assert!(
        errs[2] < errs[0] && errs[3] <= errs[1] * 1.05,
        "error falls with order: {errs:?}"
    );
}

#[test]
fn prt_file_round_trips_and_rejects_garbage() {
    let Some(p) = shared_file("data/mesh/icosphere_subdiv3.obj") else {
        return;
    };
    let mesh = load_obj(&p).unwrap();
    let bvh = Bvh::build(&mesh);
    let pp = params(2, Mode::Shadowed, 64);
    let t = bake(&mesh, &bvh, pp, &|_| {}).unwrap();
    let bytes = encode(&t, &pp);
    assert_eq!(&bytes[..8], b"GLINTPRT");
    let back = decode(std::path::Path::new("x.prt"), &bytes).unwrap();
    assert_eq!(back.data, t.data);
    assert_eq!(
        (back.order, back.vertices, back.mode),
        (2, mesh.positions.len(), Mode::Shadowed)
    );
    assert!(decode(std::path::Path::new("x.prt"), &bytes[..100])
        .unwrap_err()
        .to_string()
        .contains("bytes"));
    assert!(decode(
        std::path::Path::new("x.prt"),
        b"NOTAPRTFILE......................................."
    )
    .is_err());
    // Deterministic.
    assert_eq!(bake(&mesh, &bvh, pp, &|_| {}).unwrap().data, t.data);
}

/// A 0.2-wide floor quad (normal +Y at y = 0) under, optionally, a closed 10-wide box
/// around it.
fn floor_in_box(with_box: bool) -> glint_scene::mesh::Mesh {
    let mut positions = vec![
        [-0.1f32, 0.0, -0.1],
        [0.1, 0.0, -0.1],
        [0.1, 0.0, 0.1],
        [-0.1, 0.0, 0.1],
    ];
    let mut normals = vec![[0.0f32, 1.0, 0.0]; 4];
    let mut indices = vec![[0u32, 2, 1], [0, 3, 2]];
    if with_box {
        let b = 5.0f32;
        for i in 0..8 {
            let c = [
                if i & 1 == 0 { -b } else { b },
                if i & 2 == 0 { -b } else { b },
                if i & 4 == 0 { -b } else { b },
            ];
            positions.push(c);
            let l = (3.0f32).sqrt();
            normals.push([-c[0].signum() / l, -c[1].signum() / l, -c[2].signum() / l]);
        }
        // The 12 triangles of the box's faces (corners 4 + bit pattern).
        for f in [
            [0u32, 1, 3, 2],
            [4, 6, 7, 5],
            [0, 4, 5, 1],
            [2, 3, 7, 6],
            [0, 2, 6, 4],
            [1, 5, 7, 3],
        ] {
            let q = f.map(|k| k + 4);
            indices.push([q[0], q[1], q[2]]);
            indices.push([q[0], q[2], q[3]]);
        }
    }
    glint_scene::mesh::Mesh {
        positions,
        normals,
        indices,
        ..Default::default()
    }
}

#[test]
fn self_radiance_of_an_enclosed_floor_is_the_cosine_projection_of_what_it_sees() {
    use glint_trace::prt::bake_self_radiance;
    let mesh = floor_in_box(true);
    let bvh = Bvh::build(&mesh);
    let rgb = [1.0f32, 2.0, 3.0];
    let s = bake_self_radiance(&mesh, &bvh, 2, 512, &|_, _, _, _| rgb).unwrap();
    assert_eq!((s.order, s.vertices, s.data.len()), (2, 12, 12 * 9 * 3));
    // Every ray from the floor hits the box, which sends back a constant radiance: S_lm =
    // L ∫_{n·ω>0} (n·ω) Y_lm(ω) dω with n = +Y: π Y_00 for l = 0 (exactly, every sample
    // weighs the same), 0.488603 · 2π/3 for Y_1,−1 = 0.488603 y, 0.315392 · (−π/4) for
    // Y_20 = 0.315392 (3z² − 1), 0 for the odd-in-x or odd-in-z ones.
    let want = [
        (0usize, std::f64::consts::PI * 0.282_094_8, 1e-5),
        (1, 0.488_603 * 2.0 * std::f64::consts::PI / 3.0, 0.01),
        (2, 0.0, 0.01),
        (3, 0.0, 0.01),
        (6, 0.315_392 * -std::f64::consts::FRAC_PI_4, 0.01),
    ];
    for v in 0..4 {
        for &(i, value, tol) in &want {
            for c in 0..3 {
                let got = s.data[(v * 9 + i) * 3 + c] as f64;
                let expect = value * rgb[c] as f64;
                assert!(
                    (got - expect).abs() <= tol * rgb[c] as f64,
                    "vertex {v} coefficient {i} channel {c}: {got} vs {expect}"
                );
            }
        }
    }
    // Without the box every ray escapes: nothing comes back.
    let open = floor_in_box(false);
    let s = bake_self_radiance(&open, &Bvh::build(&open), 2, 64, &|_, _, _, _| rgb).unwrap();
    assert!(s.data.iter().all(|&x| x == 0.0));
    // The same bits again (deterministic), and bad parameters are errors.
    let again = bake_self_radiance(&mesh, &bvh, 2, 512, &|_, _, _, _| rgb).unwrap();
    let first = bake_self_radiance(&mesh, &bvh, 2, 512, &|_, _, _, _| rgb).unwrap();
    assert_eq!(again.data, first.data);
    assert!(bake_self_radiance(&mesh, &bvh, 6, 64, &|_, _, _, _| rgb).is_err());
    assert!(bake_self_radiance(&mesh, &bvh, 2, 0, &|_, _, _, _| rgb).is_err());
}

#[test]
fn a_transfer_through_partial_cover_weights_each_ray_by_its_transmittance() {
    // An upward-facing floor under a cover that passes a quarter of the light from +x
    // and all from −x: T_lm = ∫_{y>0} V(ω) cos θ Y_lm(ω) dω, in closed form T_00 =
    // Y_00 (π/2)(1/4 + 1) and T_{1,1} = 0.488603 (2/3)(1/4 − 1) (∫ y·x over the quarter
    // sphere x, y > 0 is 2/3).
    let mesh = floor_in_box(false);
    let bvh = Bvh::build(&mesh);
    let p = params(2, Mode::Shadowed, 4096);
    let through = |_: glam::DVec3, d: glam::DVec3| if d.x > 0.0 { 0.25 } else { 1.0 };
    let t = glint_trace::prt::bake_through(&mesh, &bvh, p, &through, &|_| {}).unwrap();
    let y00 = 0.5 / std::f64::consts::PI.sqrt();
    let want_00 = y00 * std::f64::consts::FRAC_PI_2 * 1.25;
    let want_11 = 0.488603 * (2.0 / 3.0) * (0.25 - 1.0);
    for v in 0..4 {
        let c = t.vertex(v);
        // 4096 scrambled Sobol directions over a step in V: ≲ 1e-2 of T_00.
        assert!(
            (c[0] as f64 - want_00).abs() < 0.01,
            "T_00 {} vs {want_00}",
            c[0]
        );
        assert!(
            (c[3] as f64 - want_11).abs() < 0.01,
            "T_11 {} vs {want_11}",
            c[3]
        );
    }
    // Passing everything is the plain shadowed bake (the floor does not shadow itself).
    let all = |_: glam::DVec3, _: glam::DVec3| 1.0;
    let a = glint_trace::prt::bake_through(&mesh, &bvh, p, &all, &|_| {}).unwrap();
    let s = bake(&mesh, &bvh, p, &|_| {}).unwrap();
    for (x, y) in a.data.iter().zip(&s.data) {
        assert!((x - y).abs() < 1e-6, "{x} vs {y}");
    }
    // Only the shadowed mode is baked this way.
    let r = glint_trace::prt::bake_through(
        &mesh,
        &bvh,
        params(2, Mode::Interreflected, 64),
        &all,
        &|_| {},
    );
    assert!(r.is_err());
}
