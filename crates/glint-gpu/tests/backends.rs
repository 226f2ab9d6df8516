//! What keeps the renderer correct on every wgpu backend: the alpha-to-coverage fallback
//! for sphere impostors (used where the sample-mask output does not translate, i.e.
//! OpenGL) resolves to the same image as the exact sample mask; wgpu errors become
//! `Error::Gpu` results, never panics. scripts/test.sh runs the GPU tests on Vulkan and on
//! OpenGL (WGPU_BACKEND=gl).

mod common;
use common::*;
use glint_gpu::renderer::{Renderer, SphereCoverage};
use glint_gpu::Specular;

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
    let view = frame_of(camera);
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
    r.render_srgb8(&gpu, &frame_of(camera)).unwrap();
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

/// The teapot scaled into a sphere of radius `r` around `c`.
fn teapot_at(c: [f32; 3], r: f32) -> glint_scene::scene::Object {
    let mut mesh = glint_scene::teapot::teapot(6);
    let (mut lo, mut hi) = ([f32::MAX; 3], [f32::MIN; 3]);
    for p in &mesh.positions {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let mid = [0, 1, 2].map(|k| 0.5 * (lo[k] + hi[k]));
    let half = (0..3).map(|k| 0.5 * (hi[k] - lo[k])).fold(0.0f32, f32::max);
    for p in &mut mesh.positions {
        *p = [0, 1, 2].map(|k| c[k] + (p[k] - mid[k]) * r / half);
    }
    glint_scene::scene::Object {
        shape: glint_scene::scene::Shape::Mesh {
            mesh: std::sync::Arc::new(mesh),
        },
        material: glint_scene::builtin::teapot_material(),
        gltf: None,
    }
}

/// Occlusion culling (renderer/culling.rs) leaves the image as it is, bit for bit: two
/// teapots, one behind the other, and a glass sphere in front of both, at 4× MSAA, with
/// the split sum and with an extracted-light-free FIS frame.
#[test]
fn occlusion_culling_keeps_the_image() {
    let Some(gpu) = gpu() else { return };
    let map = bundled_env(glint_core::envmap::LatLongRows::Centre);
    let camera = perspective(160, 120);
    let mut objects = vec![
        teapot_at([0.0, 0.0, 0.0], 0.8),
        teapot_at([0.5, 0.3, -1.0], 0.9),
    ];
    objects.push(four_spheres().pop().unwrap());
    let mut r = Renderer::new(&gpu, &objects, &camera, small_env(&map), &[], 4).unwrap();
    if r.set_occlusion_culling(true).is_err() {
        let info = gpu.adapter.get_info();
        assert!(
            std::env::var("CI").as_deref() != Ok("true")
                || info.device_type != wgpu::DeviceType::Cpu
                || info.backend == wgpu::Backend::Gl,
            "occlusion culling is unavailable on the CPU adapter"
        );
        eprintln!("skipping: no occlusion culling on this adapter");
        return;
    }
    for samples in [0u32, 4] {
        let mut view = frame_of(camera);
        view.settings.msaa = 4;
        view.settings.specular = Specular::from_samples(samples);
        r.set_occlusion_culling(true).unwrap();
        let culled = r.render_linear(&gpu, &view).unwrap();
        r.set_occlusion_culling(false).unwrap();
        let full = r.render_linear(&gpu, &view).unwrap();
        let mesh_pixels = full.iter().filter(|p| p.iter().any(|&c| c > 0.0)).count();
        let differ = culled.iter().zip(&full).filter(|(a, b)| a != b).count();
        eprintln!(
            "{samples} FIS samples: {differ} of {} pixels differ",
            full.len()
        );
        assert!(mesh_pixels > 0);
        assert_eq!(differ, 0, "culling changed {differ} pixels");
    }
}
