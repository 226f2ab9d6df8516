//! Criterion benches of BVH build and traversal on the paper teapot, one thread: shadow
//! rays one at a time with every kernel the CPU has (the scalar kernel is the baseline),
//! the interleaved stream, PRT's rays (64 per vertex) through the whole tree and from each
//! vertex's hemisphere cut, and closest hits (`glint bench prt` reports the headline
//! shadow-ray rate on all threads).

use criterion::{criterion_group, criterion_main, Criterion};
use glint_scene::teapot::{teapot, PAPER_TESSELLATION};
use glint_trace::bvh::{Bvh, HemisphereCut, Kernel};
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
    // Rays as PRT traces them, 64 from every 32nd vertex: through the whole tree, and from
    // each vertex's hemisphere cut (built in the loop).
    let prt_rays = glint_trace::bvh::surface_shadow_rays(&mesh, 64, 32);
    let normals: Vec<glam::Vec3A> = mesh.normals.iter().step_by(32).map(|&n| n.into()).collect();
    let mut out = vec![false; prt_rays.len()];
    c.bench_function("bvh_any_hit_stream_88k_prt_rays_whole_tree", |b| {
        b.iter(|| {
            for (o, r) in out.chunks_mut(64).zip(prt_rays.chunks(64)) {
                bvh.any_hit_stream(black_box(r), o);
            }
        })
    });
    let mut cut = HemisphereCut::default();
    c.bench_function("bvh_any_hit_stream_88k_prt_rays_hemisphere_cut", |b| {
        b.iter(|| {
            for ((o, r), &n) in out.chunks_mut(64).zip(prt_rays.chunks(64)).zip(&normals) {
                bvh.hemisphere_cut(r[0].origin, n, &mut cut);
                bvh.any_hit_stream_cut(&cut, black_box(r), o);
            }
        })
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
