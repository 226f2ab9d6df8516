//! `glint bench prt`: BVH build, shadow rays per second, the shadowed PRT bake.

use super::median;
use anyhow::Result;
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

#[derive(Serialize)]
pub struct PrtBench {
    pub vertices: usize,
    pub triangles: usize,
    pub bvh_build_ms: f64,
    pub shadow_rays_per_s: f64,
    pub prt_bake_s: f64,
    pub order: usize,
    pub rays_per_vertex: u32,
}

/// Incoherent shadow rays from every vertex of the paper teapot along cosine-distributed
/// directions, the BVH build, and the full shadowed order-2 bake with 1024 rays per vertex.
pub fn bench_prt(json: bool) -> Result<()> {
    use glint_trace::bvh::Bvh;
    use glint_trace::prt::{bake, Mode, PrtParams};
    let mesh = glint_scene::teapot::teapot(glint_scene::teapot::PAPER_TESSELLATION);
    let mut builds = vec![];
    let mut bvh = None;
    for _ in 0..5 {
        let t = Instant::now();
        bvh = Some(Bvh::build(&mesh));
        builds.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let bvh = bvh.unwrap();
    let rays = glint_trace::bvh::surface_shadow_rays(&mesh, 64, 1);
    black_box(bvh.any_hit_batch(&rays));
    let mut rates = vec![];
    for _ in 0..5 {
        let t = Instant::now();
        black_box(bvh.any_hit_batch(black_box(&rays)));
        rates.push(rays.len() as f64 / t.elapsed().as_secs_f64());
    }
    let params = PrtParams {
        order: 2,
        rays: 1024,
        bounces: 0,
        mode: Mode::Shadowed,
        albedo: 0.8,
    };
    let t = Instant::now();
    black_box(bake(&mesh, &bvh, params, &|_| {})?);
    let bake_s = t.elapsed().as_secs_f64();
    let out = PrtBench {
        vertices: mesh.positions.len(),
        triangles: mesh.indices.len(),
        bvh_build_ms: median(builds),
        shadow_rays_per_s: median(rates),
        prt_bake_s: bake_s,
        order: 2,
        rays_per_vertex: 1024,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "teapot {} vertices, {} triangles: BVH build {:.1} ms, {:.2} M shadow rays/s ({} threads), shadowed PRT order 2 × 1024 rays: {:.2} s",
            out.vertices,
            out.triangles,
            out.bvh_build_ms,
            out.shadow_rays_per_s / 1e6,
            rayon::current_num_threads(),
            out.prt_bake_s
        );
    }
    Ok(())
}
