//! `glint bench prt`'s output: the report of [`glint::bench::prt`] as JSON or text.

use anyhow::Result;
use glint::bench::prt::*;

/// Prints `out` as JSON or as text.
pub fn print(out: &PrtBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "teapot {} vertices, {} triangles: BVH build {:.1} ms ({} 8-wide nodes, {} blocks of 4 triangles, depth {})",
            out.vertices, out.triangles, out.bvh_build_ms, out.bvh_nodes, out.bvh_blocks, out.bvh_depth
        );
        for k in &out.kernels {
            println!(
                "  {:>6}: {:.2} M shadow rays/s ({} threads), {:.2}× scalar",
                k.kernel,
                k.shadow_rays_per_s / 1e6,
                out.threads,
                k.ratio_to_scalar
            );
        }
        println!(
            "  {:>6}: {:.2} M shadow rays/s from each vertex's hemisphere cut ({:.1} entries on average), {:.2}× the whole tree",
            out.kernel,
            out.cut_shadow_rays_per_s / 1e6,
            out.cut_mean_entries,
            out.cut_ratio
        );
        println!(
            "shadowed PRT order 2 × 1024 rays per vertex ({}): {:.2} s; interreflected (2 bounces): {:.2} s",
            out.kernel, out.prt_bake_s, out.prt_interreflected_bake_s
        );
    }
    Ok(())
}
