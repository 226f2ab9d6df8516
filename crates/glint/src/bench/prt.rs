//! `glint bench prt`: BVH build, shadow rays per second with every traversal kernel the
//! CPU has (the scalar kernel is the baseline in the same run), the shadowed PRT bake.

use super::median;
use anyhow::Result;
use serde::Serialize;
use std::hint::black_box;
use web_time::Instant;

/// One traversal kernel's shadow-ray rate (fields: docs/cli.md).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct KernelRate {
    pub kernel: &'static str,
    pub shadow_rays_per_s: f64,
    /// This kernel's rate over the scalar kernel's, measured alternately in this run.
    pub ratio_to_scalar: f64,
}

/// The report (fields: docs/cli.md, `glint bench prt --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct PrtBench {
    pub vertices: usize,
    pub triangles: usize,
    pub threads: usize,
    pub bvh_build_ms: f64,
    pub bvh_nodes: usize,
    pub bvh_blocks: usize,
    pub bvh_depth: usize,
    /// The kernel `Bvh::build` picks, and its rate.
    pub kernel: &'static str,
    pub shadow_rays_per_s: f64,
    pub kernels: Vec<KernelRate>,
    /// The same rays traced as PRT traces them: each vertex's rays from its hemisphere
    /// cut (`Bvh::hemisphere_cut`, built in the timed loop), with `kernel`.
    pub cut_shadow_rays_per_s: f64,
    /// `cut_shadow_rays_per_s` over `shadow_rays_per_s`, measured alternately in this run.
    pub cut_ratio: f64,
    /// Mean number of subtrees and leaves per vertex's cut.
    pub cut_mean_entries: f64,
    pub prt_bake_s: f64,
    /// The interreflected bake (2 bounces, albedo 0.8) with the same rays: closest hits
    /// from each vertex's hemisphere cut.
    pub prt_interreflected_bake_s: f64,
    pub order: usize,
    pub rays_per_vertex: u32,
}

/// Each kernel's shadow-ray rate (rounds alternate between the kernels so that the
/// machine's drift hits all alike), and against the scalar kernel's (the last).
fn kernel_rates(
    trees: &[glint_trace::bvh::Bvh],
    rays: &[glint_trace::bvh::Ray],
) -> (Vec<f64>, Vec<KernelRate>) {
    let mut rates = vec![vec![]; trees.len()];
    for round in 0..6 {
        for (i, bvh) in trees.iter().enumerate() {
            let t = Instant::now();
            black_box(bvh.any_hit_batch(black_box(rays)));
            if round > 0 {
                rates[i].push(rays.len() as f64 / t.elapsed().as_secs_f64());
            }
        }
    }
    let rates: Vec<f64> = rates.into_iter().map(median).collect();
    let scalar = rates[trees.len() - 1];
    let kernels: Vec<KernelRate> = trees
        .iter()
        .zip(&rates)
        .map(|(b, &r)| KernelRate {
            kernel: b.kernel().name(),
            shadow_rays_per_s: r,
            ratio_to_scalar: r / scalar,
        })
        .collect();
    (rates, kernels)
}

/// The whole tree's and the hemisphere cuts' shadow-ray rates (alternating), and the
/// cuts' entries in all; `rays` are `per_vertex` per vertex of `mesh`, in vertex order.
fn cut_rates(
    bvh: &glint_trace::bvh::Bvh,
    mesh: &glint_scene::mesh::Mesh,
    rays: &[glint_trace::bvh::Ray],
    per_vertex: usize,
) -> Result<(f64, f64, usize)> {
    use glint_trace::bvh::HemisphereCut;
    use rayon::prelude::*;
    // The same rays from each vertex's hemisphere cut, alternating with the whole tree.
    let normals: Vec<glam::Vec3A> = mesh.normals.iter().map(|&n| n.into()).collect();
    let from_cuts = || {
        let mut out = vec![false; rays.len()];
        let entries: usize = out
            .par_chunks_mut(per_vertex)
            .zip(rays.par_chunks(per_vertex))
            .zip(normals.par_iter())
            .map_init(HemisphereCut::default, |cut, ((o, r), &n)| {
                bvh.hemisphere_cut(r[0].origin, n, cut);
                bvh.any_hit_stream_cut(cut, r, o);
                cut.entries()
            })
            .sum();
        (out, entries)
    };
    let whole = bvh.any_hit_batch(rays);
    let (cut_answers, entries) = from_cuts();
    anyhow::ensure!(
        cut_answers == whole,
        "hemisphere cuts changed shadow-ray answers"
    );
    let (mut whole_rates, mut cut_rates) = (vec![], vec![]);
    for _ in 0..5 {
        let t = Instant::now();
        black_box(bvh.any_hit_batch(black_box(rays)));
        whole_rates.push(rays.len() as f64 / t.elapsed().as_secs_f64());
        let t = Instant::now();
        black_box(from_cuts());
        cut_rates.push(rays.len() as f64 / t.elapsed().as_secs_f64());
    }
    Ok((median(whole_rates), median(cut_rates), entries))
}

/// Runs the benchmark. Incoherent shadow rays from every vertex of the paper teapot along cosine-distributed
/// directions, the BVH build, and the full shadowed order-2 bake with 1024 rays per vertex.
pub fn run() -> Result<PrtBench> {
    use glint_trace::bvh::{Bvh, Kernel};
    use glint_trace::prt::{bake, Mode, PrtParams};
    let mesh = glint_scene::teapot::teapot(glint_scene::teapot::PAPER_TESSELLATION);
    let mut builds = vec![];
    for _ in 0..5 {
        let t = Instant::now();
        black_box(Bvh::build(&mesh));
        builds.push(t.elapsed().as_secs_f64() * 1e3);
    }
    const PER_VERTEX: usize = 64;
    let rays = glint_trace::bvh::surface_shadow_rays(&mesh, PER_VERTEX as u32, 1);
    let trees: Vec<Bvh> = Kernel::ALL
        .into_iter()
        .filter_map(|k| Bvh::build(&mesh).with_kernel(k))
        .collect();
    let (rates, kernels) = kernel_rates(&trees, &rays);
    let bvh = &trees[0];
    let (whole_rate, cut_rate, entries) = cut_rates(bvh, &mesh, &rays, PER_VERTEX)?;
    let normals = &mesh.normals;
    let params = PrtParams {
        order: 2,
        rays: 1024,
        bounces: 0,
        mode: Mode::Shadowed,
        albedo: 0.8,
    };
    let t = Instant::now();
    black_box(bake(&mesh, bvh, params, &|_| {})?);
    let bake_s = t.elapsed().as_secs_f64();
    let interreflected = PrtParams {
        mode: Mode::Interreflected,
        bounces: 2,
        ..params
    };
    let t = Instant::now();
    black_box(bake(&mesh, bvh, interreflected, &|_| {})?);
    let interreflected_s = t.elapsed().as_secs_f64();
    Ok(PrtBench {
        vertices: mesh.positions.len(),
        triangles: mesh.indices.len(),
        threads: rayon::current_num_threads(),
        bvh_build_ms: median(builds),
        bvh_nodes: bvh.node_count(),
        bvh_blocks: bvh.block_count(),
        bvh_depth: bvh.depth(),
        kernel: bvh.kernel().name(),
        shadow_rays_per_s: rates[0],
        kernels,
        cut_shadow_rays_per_s: cut_rate,
        cut_ratio: cut_rate / whole_rate,
        cut_mean_entries: entries as f64 / normals.len() as f64,
        prt_bake_s: bake_s,
        prt_interreflected_bake_s: interreflected_s,
        order: 2,
        rays_per_vertex: 1024,
    })
}
