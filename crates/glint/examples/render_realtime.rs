//! Renders the paper's scene with the real-time renderer, headless, to a PNG.
//!
//! `cargo run --release --example render_realtime [OUT.png]` (default:
//! render_realtime.png), 320×180; needs a wgpu adapter (Mesa's software Vulkan will do).

use glint::realtime::{prepare, RealtimeSettings};
use glint::scene::{SceneRequest, SceneSource};

fn main() -> glint::Result<()> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "render_realtime.png".into());
    let gpu = glint::gpu::Gpu::new()?;
    let mut request = SceneRequest::new(SceneSource::Builtin("paper".into()));
    request.size = Some((320, 180));
    let settings = RealtimeSettings {
        cube_size: 64,
        samples: 64,
        ..RealtimeSettings::default()
    };
    let prepared = prepare(&request, &settings, Some(&gpu))?;
    let mut renderer = prepared.renderer(&gpu)?;
    let rgb = renderer.render_srgb8(&gpu, &prepared.view)?;
    let (w, h) = (prepared.scene.camera.width, prepared.scene.camera.height);
    let mut png = vec![];
    glint::core::encode::encode_png_rgb8(&mut png, w as u32, h as u32, &rgb)?;
    glint::core::encode::write_atomic(out.as_ref(), &png)?;
    let (adapter, backend) = gpu.describe();
    println!(
        "{}: {w}x{h} on {adapter} ({backend}) → {out}",
        prepared.scene.name
    );
    Ok(())
}
