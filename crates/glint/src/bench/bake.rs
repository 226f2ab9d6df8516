//! `glint bench bake`: the bundle bake per stage, its accuracy, and the peer forge-ibl-bake.

use super::median;
use anyhow::Result;
use glint_core::envmap::EnvMap;
use glint_core::RgbImage;
use serde::Serialize;
use web_time::Instant;

/// The report (fields: docs/cli.md, `glint bench bake --json`).
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct BakeBench {
    pub input: String,
    pub size: usize,
    pub samples: u32,
    /// The error target of the specular sample counts, and the samples each level took.
    pub sample_error: f64,
    pub samples_per_level: Vec<u32>,
    pub lut_size: usize,
    pub reps: usize,
    /// Median wall time of each stage, ms.
    pub sh_ms: f64,
    pub report_ms: f64,
    pub irradiance_ms: f64,
    pub specular_ms: f64,
    pub dfg_ms: f64,
    pub total_ms: f64,
    /// Prefiltered specular against the brute-force convolution (luminance, texel centres
    /// of every level with a lobe).
    pub accuracy: Accuracy,
    pub peer: Option<PeerBench>,
}

/// Prefiltered specular against the brute-force convolution.
#[allow(missing_docs)]
#[derive(Serialize, Clone, Copy, Default)]
pub struct Accuracy {
    pub mean_rel_error: f64,
    pub max_rel_error: f64,
    pub texels: usize,
}

/// The peer forge-ibl-bake on the same bake.
#[allow(missing_docs)]
#[derive(Serialize)]
pub struct PeerBench {
    pub command: String,
    pub total_ms: f64,
    pub speedup: f64,
    pub accuracy: Option<Accuracy>,
}

fn accuracy_of(
    env: &EnvMap,
    levels: &[Vec<RgbImage>],
    roughness: impl Fn(usize) -> f64,
    dist: glint_core::brdf::Distribution,
    to_env_frame: impl Fn([f64; 3]) -> [f64; 3],
) -> Accuracy {
    use glint_core::ibl::prefilter::prefiltered_reference;
    let tex = glint_core::reference::texels(env);
    let mut errs = vec![];
    for (k, faces) in levels.iter().enumerate().skip(1) {
        let s = faces[0].width;
        let total = 6 * s * s;
        let stride = (total / 60).max(1);
        for t in (0..total).step_by(stride) {
            let (f, x, y) = (t / (s * s), t % s, (t / s) % s);
            let d = glint_core::envmap::cube::direction(f, s, x as f64 + 0.5, y as f64 + 0.5);
            let want = prefiltered_reference(env, &tex, to_env_frame(d), roughness(k), dist);
            let got = faces[f].get(x, y).map(|v| v as f64);
            let (g, w) = (
                glint_core::image::luminance(got),
                glint_core::image::luminance(want),
            );
            if w > 0.0 {
                errs.push((g - w).abs() / w);
            }
        }
    }
    Accuracy {
        mean_rel_error: errs.iter().sum::<f64>() / errs.len().max(1) as f64,
        max_rel_error: errs.iter().cloned().fold(0.0, f64::max),
        texels: errs.len(),
    }
}

/// Reads an RGBA16F cube KTX2 (as the peer writes it) into levels of faces.
fn read_ktx2_cube(path: &std::path::Path) -> Option<Vec<Vec<RgbImage>>> {
    let bytes = std::fs::read(path).ok()?;
    let r = ktx2::Reader::new(&bytes[..]).ok()?;
    let h = r.header();
    if h.format.map(|f| f.value()) != Some(97) || h.face_count != 6 {
        return None;
    }
    let mut out = vec![];
    for (k, level) in r.levels().enumerate() {
        let s = (h.pixel_width as usize >> k).max(1);
        let mut faces = vec![];
        for f in 0..6 {
            let mut img = RgbImage::new(s, s);
            for (i, p) in img.pixels.iter_mut().enumerate() {
                let o = ((f * s * s) + i) * 8;
                let c = |j: usize| {
                    half::f16::from_le_bytes([level.data[o + 2 * j], level.data[o + 2 * j + 1]])
                        .to_f32()
                };
                *p = [c(0), c(1), c(2)];
            }
            faces.push(img);
        }
        out.push(faces);
    }
    Some(out)
}

/// One bake by forge-ibl-bake of `input` into `out` (the benchmark's cube, samples and
/// LUT sizes); its wall milliseconds, None where it failed.
fn run_peer(input: &std::path::Path, out: &std::path::Path) -> Result<Option<f64>> {
    let t = Instant::now();
    let st = std::process::Command::new("forge-ibl-bake")
        .args(["--input", &input.to_string_lossy()])
        .args(["--out", &out.to_string_lossy()])
        .args([
            "--specular-size",
            "256",
            "--samples",
            "1024",
            "--lut-size",
            "128",
        ])
        .output()?;
    Ok(st.status.success().then(|| t.elapsed().as_secs_f64() * 1e3))
}

/// Runs the benchmark: `reps` bakes of `input` (default: the bundled map) with
/// `sample_error`, and the peer where `peer` asks and it is installed.
pub fn run(
    reps: usize,
    input: Option<std::path::PathBuf>,
    peer: bool,
    sample_error: f64,
) -> Result<BakeBench> {
    use glint_core::ibl::bundle::{bake_bundle, Bundle, BundleSettings};
    let input = input.unwrap_or_else(glint_scene::builtin::default_environment_path);
    let args = BundleSettings {
        sample_error,
        ..BundleSettings::default()
    };
    let env = EnvMap::load(&input, Default::default())?.env;
    let mut runs = vec![];
    let mut peer_ms = vec![];
    let peer_dir = std::env::temp_dir().join(format!("glint-peer-{}", std::process::id()));
    let peer_cmd = format!(
        "forge-ibl-bake --input {} --out {} --specular-size 256 --samples 1024 --lut-size 128",
        input.display(),
        peer_dir.display()
    );
    let have_peer = peer
        && std::process::Command::new("forge-ibl-bake")
            .arg("--help")
            .output()
            .is_ok();
    for _ in 0..reps {
        let t = Instant::now();
        let b = bake_bundle(&env, args, None, &|_| {})?;
        let total = t.elapsed().as_secs_f64() * 1e3;
        runs.push((b, total));
        if have_peer {
            peer_ms.extend(run_peer(&input, &peer_dir)?);
        }
    }
    let med =
        |f: &dyn Fn(&Bundle, f64) -> f64| median(runs.iter().map(|(b, t)| f(b, *t)).collect());
    let last = &runs.last().unwrap().0;
    let ours = accuracy_of(
        &env,
        &last.specular.levels,
        |k| last.roughness[k],
        glint_core::brdf::Distribution::Beckmann,
        |d| d,
    );
    let total_ms = med(&|_, t| t);
    let peer_result = if !peer_ms.is_empty() {
        let p = median(peer_ms);
        // The peer's frame: its lat-long puts u = 0.5 at +X (three.js style); glint's at +Z.
        // Its GGX uses α = roughness², roughness = k/(levels−1).
        let acc = read_ktx2_cube(&peer_dir.join("ibl_specular.ktx2")).map(|levels| {
            let n = levels.len();
            accuracy_of(
                &env,
                &levels,
                |k| (k as f64 / (n - 1) as f64).powi(2),
                glint_core::brdf::Distribution::Ggx,
                |d| [-d[2], d[1], d[0]],
            )
        });
        let _ = std::fs::remove_dir_all(&peer_dir);
        Some(PeerBench {
            command: peer_cmd,
            total_ms: p,
            speedup: p / total_ms,
            accuracy: acc,
        })
    } else {
        None
    };
    Ok(BakeBench {
        input: input.display().to_string(),
        size: args.size,
        samples: args.samples,
        sample_error,
        samples_per_level: last.samples_per_level.clone(),
        lut_size: args.lut_size,
        reps,
        sh_ms: med(&|b, _| b.timings.sh_ms),
        report_ms: med(&|b, _| b.timings.report_ms),
        irradiance_ms: med(&|b, _| b.timings.irradiance_ms),
        specular_ms: med(&|b, _| b.timings.specular_ms),
        dfg_ms: med(&|b, _| b.timings.dfg_ms),
        total_ms,
        accuracy: ours,
        peer: peer_result,
    })
}
