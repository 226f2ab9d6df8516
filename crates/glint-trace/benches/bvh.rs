//! Criterion benches of BVH build and traversal on the paper teapot (`glint bench prt`
//! reports the headline shadow-ray rate).

use criterion::{criterion_group, criterion_main, Criterion};
use glam::Vec3A;
use glint_core::brdf::{sampling::cosine_hemisphere, sequence::sobol_owen, Frame};
use glint_trace::bvh::{Bvh, Ray};
use glint_trace::teapot::{teapot, PAPER_TESSELLATION};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let mesh = teapot(PAPER_TESSELLATION);
    c.bench_function("bvh_build_teapot_87k_triangles", |b| {
        b.iter(|| Bvh::build(black_box(&mesh)))
    });
    let bvh = Bvh::build(&mesh);
    let rays: Vec<Ray> = (0..mesh.positions.len())
        .step_by(4)
        .flat_map(|v| {
            let n = Vec3A::from(mesh.normals[v]);
            let f = Frame::from_normal(n.as_dvec3());
            let o = Vec3A::from(mesh.positions[v]) + n * 2e-4;
            (0..8u32).map(move |k| Ray {
                origin: o,
                dir: Vec3A::from(
                    f.to_world(cosine_hemisphere(sobol_owen(k, v as u32)).dir)
                        .as_vec3(),
                ),
                t_max: f32::INFINITY,
            })
        })
        .collect();
    c.bench_function("bvh_any_hit_88k_shadow_rays", |b| {
        b.iter(|| rays.iter().filter(|r| bvh.any_hit(black_box(r))).count())
    });
    c.bench_function("bvh_closest_88k_rays", |b| {
        b.iter(|| {
            rays.iter()
                .filter_map(|r| bvh.closest(black_box(r)))
                .count()
        })
    });
}

criterion_group! {
    name = bvh;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(bvh);
