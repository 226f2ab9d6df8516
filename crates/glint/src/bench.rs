//! `glint bench`: wall-clock benchmarks whose figures are ratios against a baseline
//! measured in the same run (the machines are shared and noisy).

use anyhow::Result;
use clap::{Args, Subcommand};
use glint_core::envmap::{EnvMap, LatLongRows};
use glint_core::sh::project::{project, streaming_sum};
use glint_core::RgbImage;
use serde::Serialize;
use std::hint::black_box;
use std::time::Instant;

#[derive(Args)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub what: BenchWhat,
}

#[derive(Subcommand)]
pub enum BenchWhat {
    /// SH projection of synthetic 2048×1024 and 4096×2048 lat-long maps against a plain
    /// streaming sum over the same buffer.
    Sh {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Timed repetitions per case (median reported).
        #[arg(long, default_value_t = 15)]
        reps: usize,
    },
    /// Bake a 1024×512 lat-long map to a 256² cube with 1024 samples per texel and a 128²
    /// DFG table: wall time per stage, accuracy against the brute-force convolution, and
    /// (with --peer) the Rust peer forge-ibl-bake measured side by side.
    Bake {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Repetitions (median reported).
        #[arg(long, default_value_t = 3)]
        reps: usize,
        /// Map to bake (default: the bundled venice_sunset_1k.hdr).
        #[arg(long)]
        input: Option<std::path::PathBuf>,
        /// Also run `forge-ibl-bake` (if installed) with the same parameters.
        #[arg(long)]
        peer: bool,
    },
    /// BVH build time, shadow rays per second and the shadowed PRT bake (order 2, 1024
    /// rays per vertex) on the paper teapot.
    Prt {
        #[arg(long)]
        json: bool,
    },
    /// Path-traced samples per second on case 6 (the teapot) of a cases.json.
    Trace {
        #[arg(long)]
        json: bool,
        /// cases.json (default ../shared/references/cases.json).
        #[arg(long)]
        cases: Option<std::path::PathBuf>,
        #[arg(long, default_value_t = 64)]
        spp: u32,
    },
    /// Real-time frames of a scene (default `paper`) at 1280×720 and 1920×1080, SH and PRT
    /// diffuse, 4× MSAA, on the adapter found: median of submitted-and-completed frames.
    Frame {
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Timed frames per case (median reported).
        #[arg(long, default_value_t = 30)]
        frames: usize,
        /// Built-in scene or scene file.
        #[arg(long, default_value = "paper")]
        scene: String,
    },
}

#[derive(Serialize)]
struct FrameCase {
    scene: String,
    mode: &'static str,
    width: usize,
    height: usize,
    frame_ms: f64,
    fps: f64,
    /// frame_ms over the sky-only frame of the same size, measured in the same run.
    ratio_to_sky: f64,
}

#[derive(Serialize)]
struct SkyCase {
    width: usize,
    height: usize,
    frame_ms: f64,
}

#[derive(Serialize)]
struct FrameBench {
    adapter: String,
    backend: String,
    frames: usize,
    cases: Vec<FrameCase>,
    /// Baseline: the environment alone (skybox pass + output pass), same sizes.
    sky_only: Vec<SkyCase>,
}

/// Median time of `frames` frames, each submitted and waited for (GPU completion).
fn time_frames(
    gpu: &glint_gpu::Gpu,
    r: &mut glint_gpu::renderer::Renderer,
    view: &glint_gpu::uniforms::View,
    frames: usize,
) -> f64 {
    for _ in 0..3 {
        r.render(gpu, view);
    }
    median(
        (0..frames)
            .map(|_| {
                let t = Instant::now();
                r.render(gpu, view);
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

fn bench_frame(json: bool, frames: usize, scene: String) -> Result<()> {
    use glint_gpu::renderer::Renderer;
    let gpu = glint_gpu::Gpu::new()?;
    let (adapter, backend) = gpu.describe();
    let mut args = crate::render::SceneArgs::new(scene.clone());
    args.prt = true;
    if !json {
        eprintln!("preparing {scene} (environment and PRT bake)…");
    }
    let p = crate::render::prepare(&args, Some(&gpu))?;
    let mut cases = vec![];
    let mut sky_only = vec![];
    for (w, h) in [(1280usize, 720usize), (1920, 1080)] {
        let camera = crate::render::resized(&p.scene.camera, w, h);
        let mut view = p.view.clone();
        view.camera = camera;
        let mut sky = Renderer::new(&gpu, &[], &camera, p.environment.clone(), &[], 4)?;
        let sky_ms = time_frames(&gpu, &mut sky, &view, frames);
        sky_only.push(SkyCase {
            width: w,
            height: h,
            frame_ms: sky_ms,
        });
        let mut r = Renderer::new(
            &gpu,
            &p.scene.objects,
            &camera,
            p.environment.clone(),
            &p.transfers,
            4,
        )?;
        for mode in ["sh", "prt"] {
            view.prt = mode == "prt";
            let ms = time_frames(&gpu, &mut r, &view, frames);
            cases.push(FrameCase {
                scene: scene.clone(),
                mode,
                width: w,
                height: h,
                frame_ms: ms,
                fps: 1000.0 / ms,
                ratio_to_sky: ms / sky_ms,
            });
            if !json {
                eprintln!(
                    "{scene} {mode} {w}x{h}: {ms:.2} ms ({:.1} FPS; sky only {sky_ms:.2} ms)",
                    1000.0 / ms
                );
            }
        }
    }
    let out = FrameBench {
        adapter,
        backend,
        frames,
        cases,
        sky_only,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("adapter: {} ({})", out.adapter, out.backend);
        println!(
            "{:<14} {:<5} {:>10} {:>10} {:>8} {:>8}",
            "scene", "mode", "size", "frame ms", "FPS", "÷ sky"
        );
        for c in &out.cases {
            println!(
                "{:<14} {:<5} {:>10} {:>10.2} {:>8.1} {:>8.2}",
                c.scene,
                c.mode,
                format!("{}x{}", c.width, c.height),
                c.frame_ms,
                c.fps,
                c.ratio_to_sky
            );
        }
    }
    Ok(())
}

#[derive(Serialize)]
struct ShCase {
    width: usize,
    height: usize,
    order: usize,
    project_ms: f64,
    stream_ms: f64,
    ratio: f64,
}

#[derive(Serialize)]
struct ShBench {
    cases: Vec<ShCase>,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// A deterministic synthetic HDR map: smooth sky gradient plus a bright "sun" and noise.
fn synthetic_map(w: usize, h: usize) -> RgbImage {
    let mut img = RgbImage::new(w, h);
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    for y in 0..h {
        for x in 0..w {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let n = (s >> 40) as f32 / (1u64 << 24) as f32;
            let sky = 1.0 - y as f32 / h as f32;
            let sun =
                if (x as i64 - (w / 3) as i64).abs() < 6 && (y as i64 - (h / 4) as i64).abs() < 6 {
                    5e4
                } else {
                    0.0
                };
            *img.get_mut(x, y) = [
                sky * 0.6 + 0.1 * n + sun,
                sky * 0.8 + 0.1 * n + sun,
                sky + 0.1 * n + sun,
            ];
        }
    }
    img
}

pub fn run(args: BenchArgs) -> Result<()> {
    match args.what {
        BenchWhat::Sh { json, reps } => bench_sh(json, reps.max(3)),
        BenchWhat::Bake {
            json,
            reps,
            input,
            peer,
        } => bench_bake(json, reps.max(1), input, peer),
        BenchWhat::Prt { json } => bench_prt(json),
        BenchWhat::Trace { json, cases, spp } => bench_trace(json, cases, spp),
        BenchWhat::Frame {
            json,
            frames,
            scene,
        } => bench_frame(json, frames.max(3), scene),
    }
}

fn bench_sh(json: bool, reps: usize) -> Result<()> {
    let mut cases = vec![];
    for (w, h) in [(2048usize, 1024usize), (4096, 2048)] {
        let env = EnvMap::latlong(synthetic_map(w, h), LatLongRows::Centre);
        for order in [2usize, 8] {
            // Warm-up, then interleave the two measurements so that machine noise hits both.
            black_box(project(&env, order));
            black_box(streaming_sum(&env.images()[0]));
            let (mut tp, mut ts) = (vec![], vec![]);
            for _ in 0..reps {
                let t = Instant::now();
                black_box(streaming_sum(black_box(&env.images()[0])));
                ts.push(t.elapsed().as_secs_f64() * 1e3);
                let t = Instant::now();
                black_box(project(black_box(&env), order));
                tp.push(t.elapsed().as_secs_f64() * 1e3);
            }
            let (p, s) = (median(tp), median(ts));
            cases.push(ShCase {
                width: w,
                height: h,
                order,
                project_ms: p,
                stream_ms: s,
                ratio: p / s,
            });
        }
    }
    let threads = rayon::current_num_threads();
    if json {
        println!("{}", serde_json::to_string_pretty(&ShBench { cases })?);
    } else {
        println!("SH projection vs streaming sum ({threads} threads, median of {reps})");
        println!(
            "{:>10} {:>6} {:>12} {:>12} {:>7}",
            "size", "order", "project ms", "stream ms", "ratio"
        );
        for c in &cases {
            println!(
                "{:>10} {:>6} {:>12.3} {:>12.3} {:>7.2}",
                format!("{}x{}", c.width, c.height),
                c.order,
                c.project_ms,
                c.stream_ms,
                c.ratio
            );
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// glint bench bake
// ---------------------------------------------------------------------------------------

#[derive(Serialize)]
pub struct BakeBench {
    pub input: String,
    pub size: usize,
    pub samples: u32,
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

#[derive(Serialize, Clone, Copy, Default)]
pub struct Accuracy {
    pub mean_rel_error: f64,
    pub max_rel_error: f64,
    pub texels: usize,
}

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
                glint_core::reference::luminance(got),
                glint_core::reference::luminance(want),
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

pub fn bench_bake(
    json: bool,
    reps: usize,
    input: Option<std::path::PathBuf>,
    peer: bool,
) -> Result<()> {
    use crate::bake::{bench_args, compute};
    let input = input.unwrap_or_else(|| {
        std::path::PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/venice_sunset_1k.hdr"
        ))
    });
    let args = bench_args(&input);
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
        let b = compute(&args, &env, true)?;
        let total = t.elapsed().as_secs_f64() * 1e3;
        runs.push((b, total));
        if have_peer {
            let t = Instant::now();
            let st = std::process::Command::new("forge-ibl-bake")
                .args([
                    "--input",
                    &input.to_string_lossy(),
                    "--out",
                    &peer_dir.to_string_lossy(),
                ])
                .args([
                    "--specular-size",
                    "256",
                    "--samples",
                    "1024",
                    "--lut-size",
                    "128",
                ])
                .output()?;
            if st.status.success() {
                peer_ms.push(t.elapsed().as_secs_f64() * 1e3);
            }
        }
    }
    let med = |f: &dyn Fn(&crate::bake::Bundle, f64) -> f64| {
        median(runs.iter().map(|(b, t)| f(b, *t)).collect())
    };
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
    let out = BakeBench {
        input: input.display().to_string(),
        size: args.size,
        samples: args.samples,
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
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "bake of {} to a {}² cube, {} samples, {}² DFG (median of {reps})",
            out.input, out.size, out.samples, out.lut_size
        );
        println!("  SH {:.1} ms, SH report {:.1} ms, irradiance {:.1} ms, specular {:.1} ms, DFG {:.1} ms; total {:.1} ms",
            out.sh_ms, out.report_ms, out.irradiance_ms, out.specular_ms, out.dfg_ms, out.total_ms);
        println!(
            "  specular vs brute force: mean {:.3}%, max {:.3}% ({} texels)",
            100.0 * ours.mean_rel_error,
            100.0 * ours.max_rel_error,
            ours.texels
        );
        match &out.peer {
            Some(p) => {
                println!("  peer `{}`: {:.1} ms → glint is {:.1}× faster", p.command, p.total_ms, p.speedup);
                if let Some(a) = p.accuracy {
                    println!("  peer specular vs brute force: mean {:.3}%, max {:.3}% ({} texels)", 100.0 * a.mean_rel_error, 100.0 * a.max_rel_error, a.texels);
                }
            }
            None => println!("  peer: not measured (install with `cargo install forge-ibl-bake` and pass --peer)"),
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// glint bench prt / glint bench trace
// ---------------------------------------------------------------------------------------

#[derive(Serialize)]
pub struct PrtBench {
    pub vertices: usize,
    pub triangles: usize,
    pub bvh_build_ms: f64,
    pub shadow_rays_per_s: f64,
    pub prt_bake_s: f64,
    pub order: usize,
    pub rays_per_vertex: u32,
}

/// Incoherent shadow rays from every vertex of the paper teapot along cosine-distributed
/// directions, the BVH build, and the full shadowed order-2 bake with 1024 rays per vertex.
pub fn bench_prt(json: bool) -> Result<()> {
    use glint_trace::bvh::Bvh;
    use glint_trace::prt::{bake, Mode, PrtParams};
    let mesh = glint_trace::teapot::teapot(glint_trace::teapot::PAPER_TESSELLATION);
    let mut builds = vec![];
    let mut bvh = None;
    for _ in 0..5 {
        let t = Instant::now();
        bvh = Some(Bvh::build(&mesh));
        builds.push(t.elapsed().as_secs_f64() * 1e3);
    }
    let bvh = bvh.unwrap();
    let rays = glint_trace::bvh::surface_shadow_rays(&mesh, 64, 1);
    black_box(bvh.any_hit_batch(&rays));
    let mut rates = vec![];
    for _ in 0..5 {
        let t = Instant::now();
        black_box(bvh.any_hit_batch(black_box(&rays)));
        rates.push(rays.len() as f64 / t.elapsed().as_secs_f64());
    }
    let params = PrtParams {
        order: 2,
        rays: 1024,
        bounces: 0,
        mode: Mode::Shadowed,
        albedo: 0.8,
    };
    let t = Instant::now();
    black_box(bake(&mesh, &bvh, params, &|_| {})?);
    let bake_s = t.elapsed().as_secs_f64();
    let out = PrtBench {
        vertices: mesh.positions.len(),
        triangles: mesh.indices.len(),
        bvh_build_ms: median(builds),
        shadow_rays_per_s: median(rates),
        prt_bake_s: bake_s,
        order: 2,
        rays_per_vertex: 1024,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "teapot {} vertices, {} triangles: BVH build {:.1} ms, {:.2} M shadow rays/s ({} threads), shadowed PRT order 2 × 1024 rays: {:.2} s",
            out.vertices,
            out.triangles,
            out.bvh_build_ms,
            out.shadow_rays_per_s / 1e6,
            rayon::current_num_threads(),
            out.prt_bake_s
        );
    }
    Ok(())
}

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
    let names = glint_trace::scene::case_names(&cases)?;
    let name = names
        .iter()
        .find(|n| n.starts_with("s6"))
        .cloned()
        .unwrap_or_else(|| names[0].clone());
    let scene = glint_trace::scene::load_case(&cases, &name)?;
    let s = Settings {
        spp,
        max_depth: scene.max_depth,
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
