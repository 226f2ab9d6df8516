//! What keeps the renderer correct on every wgpu backend: the alpha-to-coverage fallback
//! for sphere impostors (used where the sample-mask output does not translate, i.e.
//! OpenGL) resolves to the same image as the exact sample mask; wgpu errors become
//! `Error::Gpu` results, never panics. scripts/test.sh runs the GPU tests on Vulkan and on
//! OpenGL (WGPU_BACKEND=gl).

mod common;
use common::*;
use glint_gpu::renderer::{Renderer, SphereCoverage};
use glint_gpu::uniforms::View;

#[test]
fn alpha_to_coverage_resolves_like_the_sample_mask() {
    let Some(gpu) = gpu() else { return };
    if SphereCoverage::for_backend(gpu.adapter.get_info().backend) != SphereCoverage::SampleMask {
        eprintln!("skipping: this backend has only alpha-to-coverage");
        return;
    }
    let map = bundled_env(glint_core::envmap::LatLongRows::Centre);
    let camera = perspective(160, 120);
    let objects = four_spheres();
    let mut r = Renderer::new(&gpu, &objects, &camera, small_env(&map), &[], 4).unwrap();
    let view = View::new(camera);
    let mask = r.render_linear(&gpu, &view).unwrap();
    r.set_sphere_coverage(&gpu, SphereCoverage::AlphaToCoverage)
        .unwrap();
    let a2c = r.render_linear(&gpu, &view).unwrap();
    // Interior pixels (all four samples covered) are the same shading; edge pixels weight
    // sphere and background by the same covered fraction, so they agree up to the f16
    // target's rounding unless the driver dithers the coverage pattern.
    let (mut worst, mut differ) = (0.0f64, 0);
    for (a, b) in mask.iter().zip(&a2c) {
        for c in 0..3 {
            let rel = (a[c] as f64 - b[c] as f64).abs() / (b[c] as f64).abs().max(1e-2);
            worst = worst.max(rel);
            differ += (rel > 2e-3) as usize;
        }
    }
    eprintln!("sample mask vs alpha-to-coverage: worst {worst:.3e}, {differ} channels > 2e-3");
    assert_eq!(
        differ, 0,
        "alpha-to-coverage resolves differently from the sample mask"
    );
}

#[test]
fn wgpu_errors_are_results_not_panics() {
    let Some(gpu) = gpu() else { return };
    // A texture beyond every limit: a validation error, captured instead of panicking.
    let _t = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("too large"),
        size: wgpu::Extent3d {
            width: 1 << 20,
            height: 1 << 20,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8Unorm,
        usage: wgpu::TextureUsages::TEXTURE_BINDING,
        view_formats: &[],
    });
    let err = gpu.check("making a test texture").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, glint_core::Error::Gpu(_)), "{msg}");
    assert!(msg.starts_with("GPU error: making a test texture"), "{msg}");
    assert!(!msg.contains('\n'), "one line: {msg}");
    // Reported once: the next check is clean, and the device still renders.
    gpu.check("after").unwrap();
    let camera = perspective(32, 24);
    let map = bundled_env(glint_core::envmap::LatLongRows::Centre);
    let mut r = Renderer::new(&gpu, &four_spheres(), &camera, small_env(&map), &[], 1).unwrap();
    r.render_srgb8(&gpu, &View::new(camera)).unwrap();
    // Where the sample mask cannot be compiled (OpenGL), forcing it is an error too.
    if gpu.adapter.get_info().backend == wgpu::Backend::Gl {
        let mut r4 =
            Renderer::new(&gpu, &four_spheres(), &camera, small_env(&map), &[], 4).unwrap();
        let e = r4
            .set_sphere_coverage(&gpu, SphereCoverage::SampleMask)
            .unwrap_err();
        assert!(e.to_string().starts_with("GPU error:"), "{e}");
    }
}
