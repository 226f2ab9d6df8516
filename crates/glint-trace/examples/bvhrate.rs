use glint_trace::bvh::*;
use std::time::Instant;
fn main() {
    for tess in std::env::args().skip(1).map(|a| a.parse::<usize>().unwrap()) {
        let mesh = glint_scene::teapot::teapot(tess);
        let bvh = Bvh::build(&mesh);
        let rays = surface_shadow_rays(&mesh, 64, (mesh.positions.len() / 2000).max(1));
        let mut best = 0f64;
        for _ in 0..std::env::var("REPS").ok().and_then(|v| v.parse().ok()).unwrap_or(7) {
            let t = Instant::now();
            let c = rays.iter().filter(|r| bvh.any_hit(r)).count();
            std::hint::black_box(c);
            best = best.max(rays.len() as f64 / t.elapsed().as_secs_f64());
        }
         println!("tess {tess}: tris {} nodes {} blocks {} depth {}: {:.2} M rays/s single thread", mesh.triangle_count(), bvh.node_count(), bvh.block_count(), bvh.depth(), best / 1e6);
    }
}
