//! Path-traces a built-in scene (or a scene file) to an EXR with the references' channels.
//!
//! `cargo run --release --example trace_scene [SCENE] [OUT.exr]` (default: paper-glass,
//! trace_scene.exr), 160×90 at 16 samples per pixel.

use glint::scene::{SceneRequest, SceneSource};
use glint::trace::integrator::{default_passes, render, Settings};
use glint::trace::TraceScene;

fn main() -> glint::Result<()> {
    let mut args = std::env::args().skip(1);
    let name = args.next().unwrap_or_else(|| "paper-glass".into());
    let out = args.next().unwrap_or_else(|| "trace_scene.exr".into());
    let mut request = SceneRequest::new(SceneSource::from_name(&name));
    request.size = Some((160, 90));
    let scene = glint::scene::load(&request)?;
    let traced = TraceScene::new(&scene)?;
    let spp = 16;
    let settings = Settings {
        spp,
        max_depth: scene.max_depth,
        seed: 1,
        passes: default_passes(spp),
    };
    let image = render(&traced, settings, &|_| {});
    glint::trace::exrio::write_rendered(out.as_ref(), &image)?;
    println!("{}: {} samples → {out}", scene.name, image.samples);
    Ok(())
}
