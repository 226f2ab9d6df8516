//! `glint bench frame`'s flags parsed into [`glint::bench::frame::FrameParams`], and its
//! report printed as JSON or text.

use anyhow::Result;
use glint::bench::frame::*;

/// Runs `glint bench frame` on `scene` (as `glint render --scene` names it, with
/// render's defaults).
pub fn run(
    json: bool,
    frames: usize,
    scene: String,
    sizes: &str,
    msaa: &str,
    modes: Option<&str>,
    scattering: Option<glint_core::brdf::Scattering>,
) -> Result<()> {
    let (mut request, settings) = crate::cli::render::SceneArgs::new(scene.clone()).settings()?;
    request.scattering = scattering;
    let params = FrameParams {
        scene,
        request,
        settings,
        frames,
        sizes: parse_sizes(sizes)?,
        msaa: parse_msaa(msaa)?,
        modes: parse_modes(modes)?,
    };
    let progress = |line: &str| {
        if !json {
            eprintln!("{line}");
        }
    };
    print(&glint::bench::frame::run(&params, &progress)?, json)
}

/// Prints `out` as JSON or as text.
fn print(out: &FrameBench, json: bool) -> Result<()> {
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("adapter: {} ({})", out.adapter, out.backend);
        println!(
            "{:<14} {:<19} {:>10} {:>5} {:>10} {:>8} {:>8} {:>10} {:>12}",
            "scene",
            "mode",
            "size",
            "MSAA",
            "frame ms",
            "FPS",
            "÷ sky",
            "÷ trivial",
            "÷ untextured"
        );
        for c in &out.cases {
            println!(
                "{:<14} {:<19} {:>10} {:>5} {:>10.2} {:>8.1} {:>8.2} {:>10.2} {:>12}",
                c.scene,
                c.mode,
                format!("{}x{}", c.width, c.height),
                format!("{}x", c.msaa),
                c.frame_ms,
                c.fps,
                c.ratio_to_sky,
                c.ratio_to_trivial,
                c.ratio_to_untextured
                    .map(|r| format!("{r:.2}"))
                    .unwrap_or("-".into())
            );
        }
        if out.texture_mips_ms > 0.0 || out.texture_upload_ms > 0.0 {
            println!(
                "glTF textures: mip levels {:.1} ms, upload {:.1} ms (all renderers made)",
                out.texture_mips_ms, out.texture_upload_ms
            );
        }
        for t in &out.trivial {
            println!(
                "trivial full-screen pass {}x{} {}x: {:.2} ms",
                t.width, t.height, t.msaa, t.frame_ms
            );
        }
    }
    Ok(())
}

/// Parses `--sizes`: comma-separated WxH.
fn parse_sizes(sizes: &str) -> Result<Vec<(usize, usize)>> {
    sizes
        .split(',')
        .map(|s| crate::cli::args::parse_size(s.trim()))
        .collect()
}

/// Parses `--modes`: comma-separated names of [`MODES`] and [`OPT_IN_MODES`].
fn parse_modes(modes: Option<&str>) -> Result<Vec<&'static str>> {
    let Some(modes) = modes else {
        return Ok(MODES.to_vec());
    };
    modes
        .split(',')
        .map(|m| {
            MODES
                .iter()
                .chain(&OPT_IN_MODES)
                .copied()
                .find(|&known| known == m.trim())
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "unknown mode {m:?} (known: {}, {})",
                        MODES.join(", "),
                        OPT_IN_MODES.join(", ")
                    )
                })
        })
        .collect()
}

fn parse_msaa(msaa: &str) -> Result<Vec<u32>> {
    msaa.split(',')
        .map(|m| match m.trim() {
            "1" => Ok(1),
            "4" => Ok(4),
            other => Err(anyhow::anyhow!("--msaa: '{other}' is not 1 or 4")),
        })
        .collect()
}
