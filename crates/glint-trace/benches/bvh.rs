//! Criterion benches of BVH build and traversal on the paper teapot (`glint bench prt`
//! reports the headline shadow-ray rate).

use criterion::{criterion_group, criterion_main, Criterion};
use glint_scene::teapot::{teapot, PAPER_TESSELLATION};
use glint_trace::bvh::Bvh;
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let mesh = teapot(PAPER_TESSELLATION);
    c.bench_function("bvh_build_teapot_87k_triangles", |b| {
        b.iter(|| Bvh::build(black_box(&mesh)))
    });
    let bvh = Bvh::build(&mesh);
    let rays = glint_trace::bvh::surface_shadow_rays(&mesh, 8, 4);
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
