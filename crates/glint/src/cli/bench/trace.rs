//! `glint bench trace`: path-traced samples per second.

use anyhow::Result;
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

#[derive(Serialize)]
pub struct TraceBench {
    pub case: String,
    pub width: usize,
    pub height: usize,
    pub spp: u32,
    pub seconds: f64,
    pub samples_per_s: f64,
}

/// Path-traced samples per second on shared case 6 (the teapot).
pub fn bench_trace(json: bool, cases: Option<std::path::PathBuf>, spp: u32) -> Result<()> {
    use glint_trace::integrator::{default_passes, render, Settings};
    let cases = cases.unwrap_or_else(|| {
        std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/references/cases.json"
        ))
    });
    let names = glint_scene::file::case_names(&cases)?;
    let name = names
        .iter()
        .find(|n| n.starts_with("s6"))
        .cloned()
        .unwrap_or_else(|| names[0].clone());
    let scene = glint_scene::file::load_case(&cases, &name)?;
    let scene = glint_trace::scene::TraceScene::new(&scene)?;
    let s = Settings {
        spp,
        max_depth: scene.scene.max_depth,
        seed: 1,
        passes: default_passes(spp),
    };
    black_box(render(
        &scene,
        Settings {
            spp: 1,
            passes: 1,
            ..s
        },
        &|_| {},
    ));
    let t = Instant::now();
    let img = render(&scene, s, &|_| {});
    let secs = t.elapsed().as_secs_f64();
    let out = TraceBench {
        case: name,
        width: img.width,
        height: img.height,
        spp,
        seconds: secs,
        samples_per_s: img.samples as f64 / secs,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{}: {}x{} at {} spp in {:.2} s: {:.2} M samples/s",
            out.case,
            out.width,
            out.height,
            spp,
            secs,
            out.samples_per_s / 1e6
        );
    }
    Ok(())
}
