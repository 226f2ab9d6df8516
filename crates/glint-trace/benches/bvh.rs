//! Criterion benches of BVH build and traversal on the paper teapot, one thread: shadow
//! rays one at a time with every kernel the CPU has (the scalar kernel is the baseline),
//! the interleaved stream, and closest hits (`glint bench prt` reports the headline
//! shadow-ray rate on all threads).

use criterion::{criterion_group, criterion_main, Criterion};
use glint_scene::teapot::{teapot, PAPER_TESSELLATION};
use glint_trace::bvh::{Bvh, Kernel};
use std::hint::black_box;

fn benches(c: &mut Criterion) {
    let mesh = teapot(PAPER_TESSELLATION);
    c.bench_function("bvh_build_teapot_87k_triangles", |b| {
        b.iter(|| Bvh::build(black_box(&mesh)))
    });
    let rays = glint_trace::bvh::surface_shadow_rays(&mesh, 8, 4);
    for kernel in Kernel::ALL {
        let Some(bvh) = Bvh::build(&mesh).with_kernel(kernel) else {
            continue;
        };
        c.bench_function(
            &format!("bvh_any_hit_88k_shadow_rays_{}", kernel.name()),
            |b| b.iter(|| rays.iter().filter(|r| bvh.any_hit(black_box(r))).count()),
        );
        let mut out = vec![false; rays.len()];
        c.bench_function(
            &format!("bvh_any_hit_stream_88k_shadow_rays_{}", kernel.name()),
            |b| b.iter(|| bvh.any_hit_stream(black_box(&rays), &mut out)),
        );
    }
    let bvh = Bvh::build(&mesh);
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
