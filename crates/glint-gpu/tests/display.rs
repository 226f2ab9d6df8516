//! `Output::display`: an image drawn at a fraction of the shown size (the viewers while the
//! camera moves) is shown enlarged, each rendered pixel covering a block of shown ones,
//! exactly: the shown image at 3× is the offscreen render with every pixel repeated 3 × 3
//! (same post pass, same HDR texels, the same sRGB format).

mod common;
use common::*;
use glint_gpu::renderer::{read_texture, Output, Renderer, LDR_FORMAT};
use glint_gpu::{Frame, FrameSettings};

#[test]
fn an_image_shown_larger_repeats_each_rendered_pixel() {
    let Some(gpu) = gpu() else { return };
    let env = small_env(&bundled_env(glint_core::envmap::LatLongRows::Centre));
    let (w, h, k) = (24usize, 14usize, 3usize);
    let camera = glint_scene::Camera::look_at(
        glam::DVec3::new(0.0, 1.0, 6.0),
        glam::DVec3::ZERO,
        glam::DVec3::Y,
        glint_scene::Projection::Perspective { fov_deg: 40.0 },
        w,
        h,
    );
    let objects = four_spheres();
    let mut r = Renderer::new(&gpu, &objects, &camera, env, &[], 1).unwrap();
    let frame = Frame::new(
        camera,
        FrameSettings {
            msaa: 1,
            ..FrameSettings::interactive()
        },
    );
    let small = r.render_srgb8(&gpu, &frame).unwrap();
    let (sw, sh) = ((w * k) as u32, (h * k) as u32);
    let tex = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("shown"),
        size: wgpu::Extent3d {
            width: sw,
            height: sh,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: LDR_FORMAT,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = tex.create_view(&Default::default());
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    r.encode(
        &mut enc,
        &frame,
        Some(Output {
            view: &view,
            format: LDR_FORMAT,
            offset: [0, 0],
            display: Some([sw, sh]),
        }),
    );
    gpu.queue.submit([enc.finish()]);
    gpu.check("drawing").unwrap();
    let shown = read_texture(&gpu, &tex, 4).unwrap();
    let mut differing = 0;
    for y in 0..sh as usize {
        for x in 0..sw as usize {
            for c in 0..3 {
                let a = shown[(y * sw as usize + x) * 4 + c];
                let b = small[((y / k) * w + x / k) * 3 + c];
                differing += usize::from(a != b);
            }
        }
    }
    assert_eq!(
        differing, 0,
        "{differing} shown channels differ from their rendered pixel"
    );
    // The image is not blank (the spheres and the sky differ).
    assert!(small.iter().any(|&v| v != small[0]));
}
