//! `glint bench trace`: path-traced samples per second.

use anyhow::Result;
use glint_core::image::luminance;
use serde::Serialize;
use std::hint::black_box;
use web_time::Instant;

/// The report of `run` (fields: docs/cli.md, `glint bench trace --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct TraceBench {
    pub case: String,
    pub width: usize,
    pub height: usize,
    pub spp: u32,
    pub seconds: f64,
    pub samples_per_s: f64,
}

/// Path-traced samples per second on shared case 6 (the teapot), with the case's
/// scattering unless `scattering` replaces it.
pub fn run(
    cases: Option<std::path::PathBuf>,
    spp: u32,
    scattering: Option<glint_core::brdf::Scattering>,
) -> Result<TraceBench> {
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
    let scene = glint_scene::load(&glint_scene::SceneRequest {
        scattering,
        ..glint_scene::SceneRequest::new(glint_scene::SceneSource::Case {
            cases: cases.clone(),
            name: name.clone(),
        })
    })?;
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
    Ok(TraceBench {
        case: name,
        width: img.width,
        height: img.height,
        spp,
        seconds: secs,
        samples_per_s: img.samples as f64 / secs,
    })
}

/// One renderer's run of a peer case.
/// One renderer's run of a peer case.
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct PeerRun {
    /// Wall-clock seconds of the render at `spp` (for Mitsuba: the whole process).
    pub seconds: f64,
    /// Seconds spent rendering: for Mitsuba, the time render_case.py reports for its
    /// render (Python start-up and scene loading excluded); for glint, `seconds`.
    pub render_seconds: f64,
    /// Mean over object pixels of (SE of luminance / reference luminance)².
    pub relative_variance: f64,
    /// relative_variance × render_seconds: lower is more efficient.
    pub efficiency: f64,
}

/// One case rendered by glint and by Mitsuba at the same spp.
/// One case rendered by glint and Mitsuba.
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct PeerCase {
    pub case: String,
    pub width: usize,
    pub height: usize,
    pub spp: u32,
    pub glint: PeerRun,
    pub mitsuba: PeerRun,
    /// glint's efficiency over Mitsuba's (≤ 1: glint at least as efficient).
    pub ratio: f64,
}

/// The report of `run_peer` (fields: docs/cli.md, `glint bench trace --peer --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct PeerBench {
    pub python: String,
    pub cases: Vec<PeerCase>,
}

/// Mean over `mask` of (Σ w_c SE_c / Y_ref)², the SEs of the channels adding linearly
/// (they are correlated; glint_trace::compare does the same).
fn relative_variance(se: &[[f32; 3]], reference: &[[f32; 3]], mask: &[bool]) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for ((s, r), m) in se.iter().zip(reference).zip(mask) {
        let y = luminance(r.map(|v| v as f64));
        if !*m || y <= 0.0 {
            continue;
        }
        let e = luminance(s.map(|v| v as f64));
        sum += (e / y).powi(2);
        n += 1;
    }
    sum / n.max(1) as f64
}

/// The Python with Mitsuba 3: `--python`, else $GLINT_MITSUBA_PYTHON, else
/// target/mitsuba-venv (made with `python3 -m venv` and `pip install mitsuba numpy openexr`
/// when missing, as ../shared/tools/mitsuba/README.md sets it up).
fn mitsuba_python(python: Option<std::path::PathBuf>) -> Result<std::path::PathBuf> {
    use std::process::Command;
    let works = |p: &std::path::Path| {
        Command::new(p)
            .args(["-c", "import mitsuba, numpy, OpenEXR"])
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if let Some(p) = python.or_else(|| std::env::var_os("GLINT_MITSUBA_PYTHON").map(Into::into)) {
        anyhow::ensure!(
            works(&p),
            "{}: cannot import mitsuba, numpy and OpenEXR",
            p.display()
        );
        return Ok(p);
    }
    let venv = std::path::PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../target/mitsuba-venv"
    ));
    let py = venv.join("bin/python");
    if works(&py) {
        return Ok(py);
    }
    eprintln!(
        "making {} (pip install mitsuba numpy openexr)…",
        venv.display()
    );
    let ok = Command::new("python3")
        .args(["-m", "venv"])
        .arg(&venv)
        .status()
        .is_ok_and(|s| s.success())
        && Command::new(venv.join("bin/pip"))
            .args(["install", "-q", "mitsuba", "numpy", "openexr"])
            .status()
            .is_ok_and(|s| s.success());
    anyhow::ensure!(
        ok && works(&py),
        "--peer: could not set up Mitsuba 3 in {} (needs python3-venv and pip access; or pass --python)",
        venv.display()
    );
    Ok(py)
}

/// One Mitsuba render of case `name` of `file` at `spp` by render_case.py (`script`) into
/// `exr`: the wall seconds, the rendering seconds it reports, and the image.
fn run_mitsuba(
    python: &std::path::Path,
    script: &std::path::Path,
    file: &std::path::Path,
    name: &str,
    spp: u32,
    exr: &std::path::Path,
) -> Result<(f64, f64, glint_trace::exrio::Channels)> {
    let t = Instant::now();
    let o = std::process::Command::new(python)
        .arg(script)
        .arg(file)
        .arg(name)
        .args(["--spp", &spp.to_string(), "-o"])
        .arg(exr)
        .output()?;
    let secs = t.elapsed().as_secs_f64();
    anyhow::ensure!(
        o.status.success(),
        "Mitsuba failed on {name}: {}",
        String::from_utf8_lossy(&o.stderr)
            .lines()
            .last()
            .unwrap_or("")
    );
    // render_case.py prints "NAME: N spp in T s -> OUT".
    let stdout = String::from_utf8_lossy(&o.stdout);
    let render = stdout
        .split(" spp in ")
        .nth(1)
        .and_then(|r| r.split(" s").next())
        .and_then(|t| t.trim().parse::<f64>().ok())
        .unwrap_or(secs);
    Ok((secs, render, glint_trace::exrio::read_channels(exr)?))
}

/// `glint bench trace --peer`: glint's path tracer against Mitsuba 3 (llvm_ad_rgb when it
/// runs, as ../shared/tools/mitsuba/reference.py picks) on a rough metal sphere and the
/// teapot, same spp, efficiency = relative variance × render time.
pub fn run_peer(spp: u32, python: Option<std::path::PathBuf>) -> Result<PeerBench> {
    // Mitsuba's SE channels come from spp/64 passes: at least two.
    anyhow::ensure!(
        spp >= 128,
        "--peer needs --spp 128 or more (standard errors from spp/64 passes)"
    );
    use glint_trace::integrator::{default_passes, render, Settings};
    let python = mitsuba_python(python)?;
    let root = std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let script = root.join("../shared/tools/mitsuba/render_case.py");
    anyhow::ensure!(
        script.is_file(),
        "{}: missing (../shared)",
        script.display()
    );
    let cases = [
        (
            root.join("tests/references/metal/cases.json"),
            "metal_m0.5_venice_sunset_1k_front",
        ),
        (
            root.join("../shared/references/cases.json"),
            "s6_cooktorrance_m0.1_teapot_venice_sunset",
        ),
    ];
    let tmp_dir = std::env::temp_dir().join(format!("glint-bench-peer-{}", std::process::id()));
    std::fs::create_dir_all(&tmp_dir)?;
    struct Cleanup(std::path::PathBuf);
    impl Drop for Cleanup {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
    let tmp = Cleanup(tmp_dir);
    let mut out = vec![];
    for (file, name) in cases {
        let scene = glint_scene::file::load_case(&file, name)?;
        let refp = scene
            .reference
            .clone()
            .ok_or_else(|| anyhow::anyhow!("{name}: no reference"))?;
        let reference = glint_trace::exrio::read_channels(&refp)?;
        let mask = glint_trace::compare::mask_from_normals(&reference)
            .ok_or_else(|| anyhow::anyhow!("{}: no N channels", refp.display()))?;
        let ref_rgb = reference.triplets(["R", "G", "B"]).unwrap_or_default();
        let ts = glint_trace::scene::TraceScene::new(&scene)?;
        let settings = Settings {
            spp,
            max_depth: scene.max_depth.max(1),
            seed: 1,
            passes: default_passes(spp),
        };
        let t = Instant::now();
        let img = render(&ts, settings, &|_| {});
        let secs = t.elapsed().as_secs_f64();
        let gv = relative_variance(&img.se, &ref_rgb, &mask);
        let glint = PeerRun {
            seconds: secs,
            render_seconds: secs,
            relative_variance: gv,
            efficiency: gv * secs,
        };
        let exr = tmp.0.join(format!("{name}_{spp}.exr"));
        let (total, render_seconds, m) = run_mitsuba(&python, &script, &file, name, spp, &exr)?;
        let se = m.triplets(["SE.R", "SE.G", "SE.B"]).unwrap_or_default();
        let mv = relative_variance(&se, &ref_rgb, &mask);
        let mitsuba = PeerRun {
            seconds: total,
            render_seconds,
            relative_variance: mv,
            efficiency: mv * render_seconds,
        };
        out.push(PeerCase {
            case: name.to_string(),
            width: img.width,
            height: img.height,
            spp,
            ratio: glint.efficiency / mitsuba.efficiency,
            glint,
            mitsuba,
        });
    }
    Ok(PeerBench {
        python: python.display().to_string(),
        cases: out,
    })
}
