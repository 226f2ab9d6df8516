//! Rendering with the environment rotated by θ equals rendering the re-baked rotated map.
//! θ = 90° about +Y: the rotated lat-long map is an exact shift by W/4 columns
//! (map'(φ) = map(φ + θ)), and a 90° turn maps cube texels onto cube texels, so SH,
//! skybox and glass lookups agree to f32 rounding (1e-3 relative, the map clamped to 64 as
//! in the agreement test). The prefiltered lobe of a rough sphere is estimated with a
//! sample pattern tied to each texel's tangent frame, which is not rotation equivariant:
//! there the two renders differ by the prefilter's Monte Carlo error, bounded here by 2%
//! mean (512 samples).

mod common;
use common::*;
use glint_core::brdf::microfacet::Distribution;
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_gpu::environment::{BakedEnvironment, EnvOptions};
use glint_gpu::renderer::Renderer;

#[test]
fn rotated_environment_equals_rebaked_rotated_map() {
    let Some(gpu) = gpu() else { return };
    let mut map = bundled_env(LatLongRows::Poles);
    for img in map.images_mut() {
        for p in &mut img.pixels {
            *p = p.map(|v| v.min(64.0));
        }
    }
    let img = map.images()[0].clone();
    let (w, h) = (img.width, img.height);
    let mut shifted = img.clone();
    for j in 0..h {
        for i in 0..w {
            *shifted.get_mut(i, j) = img.get((i + w / 4) % w, j);
        }
    }
    let rotated = EnvMap::latlong(shifted, LatLongRows::Poles);
    let opts = EnvOptions {
        cube_size: 64,
        samples: 512,
        dfg_size: 32,
        sh_order: 2,
        max_sky_width: 4096,
    };
    let models = [Distribution::Beckmann, Distribution::Ggx];
    let objects = four_spheres();
    let camera = ortho(128, 128);
    let render = |env: BakedEnvironment, deg: f64| {
        let mut r = Renderer::new(&gpu, &objects, &camera, env, &[], 1).unwrap();
        let mut v = frame_of(camera);
        v.env_rotation_deg = deg;
        r.render_linear(&gpu, &v).unwrap()
    };
    let a = render(BakedEnvironment::bake(&map, &models, opts).unwrap(), 90.0);
    let b = render(
        BakedEnvironment::bake(&rotated, &models, opts).unwrap(),
        0.0,
    );
    // Object of each pixel: quadrants (diffuse, GGX metal, paper, glass) as in four_spheres.
    let mut glossy = (0.0f64, 0usize);
    for (i, (pa, pb)) in a.iter().zip(&b).enumerate() {
        let (x, y) = (i % 128, i / 128);
        let quadrant = (y >= 64) as usize * 2 + (x >= 64) as usize;
        for c in 0..3 {
            let rel = (pa[c] as f64 - pb[c] as f64).abs() / (pb[c] as f64).abs().max(1e-3);
            if quadrant == 1 || quadrant == 2 {
                glossy.0 += rel;
                glossy.1 += 1;
            } else {
                assert!(rel < 1e-3, "pixel ({x}, {y}): {pa:?} vs {pb:?}");
            }
        }
    }
    let mean = glossy.0 / glossy.1 as f64;
    eprintln!("glossy quadrants: mean relative difference {mean:.2e}");
    assert!(mean < 0.02, "glossy mean difference {mean}");
}
