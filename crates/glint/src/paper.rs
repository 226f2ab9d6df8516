//! The paper's cost claims, measured (`glint bench paper`; docs/paper-reproduction.md is
//! its `--doc` output). Xu & Fu (2015) claim that projecting a 2048×2048 map onto order-2
//! SH takes "36M operations", that shading a pixel by the SH dot product beats the
//! brute-force sum of their eq. 8 over every texel, and that their renderer is "≈1187×
//! faster" than ray tracing. Measured here, on this machine, in one run:
//!
//! 1. the order-2 SH projection of a 2048×2048 map (the bundled map resampled to an
//!    angular probe: the paper's square maps are probes), with its operation count
//!    (texels × 9 basis functions);
//! 2. per pixel, the brute-force irradiance of eq. 8, E(n) = Σ_i L_i max(0, n·ω_i) ΔΩ_i
//!    over every texel of that map (f64), against the order-2 SH irradiance dot product
//!    for the same normals, with the SH result's error against the brute force;
//! 3. per reference case, the honest speed-up: the error (block L1 against the Mitsuba
//!    reference, glint_trace::compare) and the frame time of the real-time renderer as
//!    `glint validate --renderer realtime` renders it, and the path tracer's time to
//!    reach that error (spp doubling from 1), with the images side by side and their
//!    error heat maps.

use crate::realtime::EnvironmentCache;
use crate::validate::{prepare_realtime_case, rendered_from_rgb, ValidateSettings};
use crate::{Error, Result};
use glint_core::encode::{encode_png_rgb8, tonemap_srgb8, write_atomic};
use glint_core::envmap::{EnvMap, LatLongRows, Layout, LoadOptions};
use glint_core::reference;
use glint_trace::compare::{compare, heat_map_rgb8, relative_error_map, Stats};
use glint_trace::exrio::Channels;
use glint_trace::integrator::{default_passes, render, Rendered, Settings};
use glint_trace::scene::TraceScene;
use serde::Serialize;
use std::path::{Path, PathBuf};
use web_time::Instant;

/// What `glint bench paper` measures.
#[derive(Clone, Debug)]
pub struct PaperSettings {
    /// A cases.json with Mitsuba references (the shared one by default).
    pub cases: PathBuf,
    /// The cases to time against the path tracer (names containing these).
    pub only: Vec<String>,
    /// The map of parts 1 and 2, resampled to an angular probe of `probe_size`².
    pub map: PathBuf,
    /// Side of the square probe map (the paper's 2048).
    pub probe_size: usize,
    /// Pixels (normals) of the eq. 8 comparison.
    pub pixels: usize,
    /// Highest spp the path tracer tries.
    pub max_spp: u32,
    /// Timed repetitions (medians reported).
    pub repeats: usize,
    /// Write each case's side-by-side PNG here.
    pub images: Option<PathBuf>,
}

/// Part 1: the SH projection of a map.
#[derive(Clone, Debug, Serialize)]
pub struct ShProjectionCost {
    /// Layout of the map projected.
    pub layout: &'static str,
    /// Its side, texels.
    pub size: usize,
    /// Texels inside the probe's disc (the ones projected).
    pub texels: usize,
    /// texels × 9 basis functions: the paper's "operations".
    pub operations: u64,
    /// Median wall-clock milliseconds of `glint_core::sh::project` at order 2.
    pub ms: f64,
    /// Operations per second.
    pub operations_per_s: f64,
}

/// Part 2: eq. 8 per pixel against the SH dot product.
#[derive(Clone, Debug, Serialize)]
pub struct Eq8Cost {
    /// Texels summed per pixel.
    pub texels: usize,
    /// Pixels (normals, Fibonacci sphere) evaluated.
    pub pixels: usize,
    /// Milliseconds per pixel of the brute-force sum (f64, all cores).
    pub brute_force_ms_per_pixel: f64,
    /// Nanoseconds per pixel of the order-2 SH irradiance (one core).
    pub sh_ns_per_pixel: f64,
    /// brute force ÷ SH, per pixel.
    pub ratio: f64,
    /// Mean relative luminance error of the SH irradiance against the brute force.
    pub sh_mean_rel_error: f64,
}

/// One path-traced render of a case.
#[derive(Clone, Debug, Serialize)]
pub struct TraceStep {
    /// Samples per pixel.
    pub spp: u32,
    /// Wall-clock seconds.
    pub seconds: f64,
    /// Block L1 against the reference.
    pub block_l1: f64,
}

/// Part 3, one case: the real-time renderer's error and frame time, and the path tracer's
/// time to the same error.
#[derive(Clone, Debug, Serialize)]
pub struct TimeToError {
    /// Case name.
    pub case: String,
    /// Image width, pixels.
    pub width: usize,
    /// Image height, pixels.
    pub height: usize,
    /// Block L1 of the real-time image against the reference.
    pub realtime_block_l1: f64,
    /// Median milliseconds of one real-time frame (submitted and completed).
    pub realtime_frame_ms: f64,
    /// The GPU adapter.
    pub adapter: String,
    /// The path tracer at 1, 2, 4, … spp until it matches or reaches the limit.
    pub trace: Vec<TraceStep>,
    /// The first spp whose error is at most the real-time one.
    pub matched_spp: Option<u32>,
    /// Its wall-clock seconds.
    pub matched_seconds: Option<f64>,
    /// matched_seconds ÷ one real-time frame: the honest "× faster".
    pub speedup: Option<f64>,
    /// The side-by-side PNG, if written.
    pub image: Option<String>,
}

/// Everything `glint bench paper` measures.
#[derive(Clone, Debug, Serialize)]
pub struct PaperReport {
    /// Part 1: the square probe, then a lat-long map of as many texels (2s × s/… ) read
    /// by the separable fast path.
    pub sh_projection: Vec<ShProjectionCost>,
    /// Part 2.
    pub eq8: Eq8Cost,
    /// Part 3, per case.
    pub cases: Vec<TimeToError>,
}

/// The median of `v` (total order; the mean of the middle two for an even count), as
/// every `glint bench` reports its timings.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Milliseconds of `f`, median of `repeats`.
fn time_ms(repeats: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..repeats.max(1))
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    )
}

/// Eq. 8 per pixel (the brute-force sum over the probe's texels `soa`) against the order-2
/// SH dot product of `sh`'s irradiance, at `s.pixels` Fibonacci normals.
fn eq8_cost(
    s: &PaperSettings,
    soa: &reference::TexelSoa,
    sh: &glint_core::sh::ShCoeffs,
) -> Eq8Cost {
    let normals = glint_core::sphere::fibonacci_sphere(s.pixels);
    let mut brute = vec![];
    let brute_ms = time_ms(s.repeats.min(3), || {
        brute = reference::irradiance_brute_force_texels(soa, &normals)
    });
    let irradiance = sh.to_irradiance();
    // What a shader does per pixel: the 9 basis values of the normal, dotted with the 9
    // RGB irradiance coefficients.
    let c: [[f64; 3]; 9] = std::array::from_fn(|i| irradiance.coeffs[i]);
    let dot = |n: [f64; 3]| {
        let y = glint_core::sh::basis::eval_order2(n);
        let mut e = [0.0; 3];
        for i in 0..9 {
            for ch in 0..3 {
                e[ch] += c[i][ch] * y[i];
            }
        }
        e
    };
    let reps = (2_000_000 / s.pixels).max(1);
    let mut sink = 0.0;
    let sh_ms = time_ms(s.repeats, || {
        for _ in 0..reps {
            for n in &normals {
                sink += dot(std::hint::black_box(*n))[1];
            }
        }
    });
    std::hint::black_box(sink);
    let sh_ns_per_pixel = sh_ms * 1e6 / (reps * s.pixels) as f64;
    let errors: Vec<f64> = normals
        .iter()
        .zip(&brute)
        .map(|(n, b)| {
            let (e, b) = (
                glint_core::image::luminance(dot(*n)),
                glint_core::image::luminance(*b),
            );
            (e - b).abs() / b
        })
        .collect();
    let brute_force_ms_per_pixel = brute_ms / s.pixels as f64;
    Eq8Cost {
        texels: soa.x.len(),
        pixels: s.pixels,
        brute_force_ms_per_pixel,
        sh_ns_per_pixel,
        ratio: brute_force_ms_per_pixel * 1e6 / sh_ns_per_pixel,
        sh_mean_rel_error: errors.iter().sum::<f64>() / errors.len() as f64,
    }
}

/// Runs the three parts; `stage` is told what is running.
pub fn reproduce(s: &PaperSettings, stage: &dyn Fn(&str)) -> Result<PaperReport> {
    if s.probe_size < 16 || s.probe_size > 8192 {
        return Err(Error::setting(
            "probe_size",
            format!("{} must be in 16..=8192", s.probe_size),
        ));
    }
    if s.pixels == 0 || s.pixels > 1 << 16 {
        return Err(Error::setting(
            "pixels",
            format!("{} must be in 1..=65536", s.pixels),
        ));
    }
    if s.max_spp == 0 || s.max_spp > 1 << 16 {
        return Err(Error::setting(
            "max_spp",
            format!("{} must be in 1..=65536", s.max_spp),
        ));
    }
    stage("SH projection of the square map");
    let loaded = EnvMap::load(
        &s.map,
        LoadOptions {
            layout: None,
            rows: LatLongRows::Centre,
        },
    )?;
    let probe = loaded
        .env
        .convert(Layout::AngularProbe, s.probe_size, LatLongRows::Centre)?;
    let soa = reference::texels(&probe);
    let texels = soa.x.len();
    let mut sh = glint_core::sh::project(&probe, 2);
    let cost = |layout, size, texels: usize, ms: f64| ShProjectionCost {
        layout,
        size,
        texels,
        operations: texels as u64 * 9,
        ms,
        operations_per_s: (texels * 9) as f64 / (ms * 1e-3),
    };
    let ms = time_ms(s.repeats, || sh = glint_core::sh::project(&probe, 2));
    let mut sh_projection = vec![cost("angular probe", s.probe_size, texels, ms)];
    // The same texel count as the square (s² texels: √2·s × s/√2, rounded to 2:1).
    let lw = ((2.0f64).sqrt() * s.probe_size as f64).round() as usize & !1;
    let latlong = loaded
        .env
        .convert(Layout::LatLong, lw, LatLongRows::Centre)?;
    let ms = time_ms(s.repeats, || {
        std::hint::black_box(glint_core::sh::project(&latlong, 2));
    });
    sh_projection.push(cost("lat-long", lw, lw * (lw / 2), ms));

    stage("eq. 8 per pixel against the SH dot product");
    let eq8 = eq8_cost(s, &soa, &sh);

    let cases = time_to_error(s, stage)?;
    Ok(PaperReport {
        sh_projection,
        eq8,
        cases,
    })
}

/// Statistics of `img` against `reference` over `mask`, and `img` as channels.
fn stats(img: &Rendered, reference: &Channels, mask: &[bool]) -> Result<(Stats, Channels)> {
    let ours = Channels::from_rendered(img);
    Ok((compare(&ours, reference, Some(mask))?, ours))
}

/// The path tracer's sweep: `scene` at 1, 2, 4, … ≤ `max_spp` spp until its block L1
/// against `reference` is at most `target`; every step, the matching (spp, seconds), and the
/// last image. `stage` is told each spp before it renders.
#[allow(clippy::type_complexity)]
fn trace_to_error(
    ts: &TraceScene,
    scene: &glint_scene::Scene,
    max_spp: u32,
    target: f64,
    reference: &Channels,
    mask: &[bool],
    stage: &dyn Fn(u32),
) -> Result<(Vec<TraceStep>, Option<(u32, f64)>, Option<Channels>)> {
    let mut steps = vec![];
    let mut matched = None;
    let mut traced = None;
    let mut spp = 1;
    while spp <= max_spp {
        stage(spp);
        let t = Instant::now();
        let img = render(
            ts,
            Settings {
                spp,
                max_depth: scene.max_depth.max(1),
                seed: 1,
                passes: default_passes(spp),
            },
            &|_| {},
        );
        let seconds = t.elapsed().as_secs_f64();
        let (st, channels) = stats(&img, reference, mask)?;
        steps.push(TraceStep {
            spp,
            seconds,
            block_l1: st.block_l1,
        });
        traced = Some(channels);
        if st.block_l1 <= target {
            matched = Some((spp, seconds));
            break;
        }
        spp *= 2;
    }
    Ok((steps, matched, traced))
}

fn time_to_error(s: &PaperSettings, stage: &dyn Fn(&str)) -> Result<Vec<TimeToError>> {
    let gpu = glint_gpu::Gpu::new()?;
    let adapter = gpu.describe().0;
    let vs = ValidateSettings::new(s.cases.clone());
    let mut cache = EnvironmentCache::default();
    let mut out = vec![];
    for name in glint_scene::file::case_names(&s.cases)? {
        if !s.only.iter().any(|o| name.contains(o.as_str())) {
            continue;
        }
        stage(&format!("{name}: real-time frame"));
        let scene = glint_scene::file::load_case(&s.cases, &name)?;
        let (reference, mask) =
            crate::validate::read_reference(&s.cases, &name, scene.reference.as_deref())?;
        let ts = TraceScene::new(&scene)?;
        let (p, _) = prepare_realtime_case(&gpu, &ts, &vs, &mut cache)?;
        let (w, h) = (p.scene.camera.width, p.scene.camera.height);
        let mut r = p.renderer(&gpu)?;
        for _ in 0..2 {
            r.render(&gpu, &p.view)?;
        }
        let mut frame_err = Ok(());
        let frame_ms = time_ms(s.repeats.max(3), || {
            if let Err(e) = r.render(&gpu, &p.view) {
                frame_err = Err(e);
            }
        });
        frame_err?;
        let realtime = rendered_from_rgb(w, h, r.render_linear(&gpu, &p.view)?);
        let (rt_stats, rt_channels) = stats(&realtime, &reference, &mask)?;
        let (steps, matched, traced) = trace_to_error(
            &ts,
            &scene,
            s.max_spp,
            rt_stats.block_l1,
            &reference,
            &mask,
            &|spp| stage(&format!("{name}: path tracer at {spp} spp")),
        )?;
        let image = match (&s.images, &traced) {
            (Some(dir), Some(pt)) => {
                let file = format!("{name}.png");
                write_side_by_side(
                    &dir.join(&file),
                    w,
                    h,
                    [&reference, &rt_channels, pt],
                    &mask,
                )?;
                Some(file)
            }
            _ => None,
        };
        out.push(TimeToError {
            case: name.clone(),
            width: w,
            height: h,
            realtime_block_l1: rt_stats.block_l1,
            realtime_frame_ms: frame_ms,
            adapter: adapter.clone(),
            trace: steps,
            matched_spp: matched.map(|m| m.0),
            matched_seconds: matched.map(|m| m.1),
            speedup: matched.map(|m| m.1 * 1e3 / frame_ms),
            image,
        });
    }
    if out.is_empty() {
        return Err(Error::Invalid(format!(
            "{}: no case matches {}",
            s.cases.display(),
            s.only.join(", ")
        )));
    }
    Ok(out)
}

/// One PNG: reference | real time | path traced | real-time error | path-traced error
/// (relative luminance error over the object's pixels, 0 black to ≥ 50% white).
fn write_side_by_side(
    path: &Path,
    w: usize,
    h: usize,
    [reference, realtime, traced]: [&Channels; 3],
    mask: &[bool],
) -> Result<()> {
    let rgb = |c: &Channels| c.triplets(["R", "G", "B"]).unwrap_or_default();
    let panels: Vec<Vec<u8>> = vec![
        tonemap_srgb8(&rgb(reference), 1.0),
        tonemap_srgb8(&rgb(realtime), 1.0),
        tonemap_srgb8(&rgb(traced), 1.0),
        heat_map_rgb8(&relative_error_map(realtime, reference, Some(mask)), 0.5),
        heat_map_rgb8(&relative_error_map(traced, reference, Some(mask)), 0.5),
    ];
    let width = w * panels.len();
    let mut out = vec![0u8; width * h * 3];
    for (k, panel) in panels.iter().enumerate() {
        for y in 0..h {
            let src = &panel[y * w * 3..(y + 1) * w * 3];
            let at = (y * width + k * w) * 3;
            out[at..at + w * 3].copy_from_slice(src);
        }
    }
    let mut png = vec![];
    encode_png_rgb8(&mut png, width as u32, h as u32, &out)?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    write_atomic(path, &png)
}

/// One row of section 3's table: the case, its real-time error and frame, and the path
/// tracer's spp, time and speed-up to that error.
fn case_row(c: &TimeToError) -> String {
    let last = c.trace.last();
    let (spp, secs, speed) = match (c.matched_spp, c.matched_seconds, c.speedup) {
        (Some(n), Some(t), Some(x)) => (
            n.to_string(),
            format!("{t:.2} s"),
            if x >= 10.0 {
                format!("{x:.0}×")
            } else {
                format!("{x:.2}×")
            },
        ),
        _ => (
            format!("not by {}", last.map(|l| l.spp).unwrap_or(0)),
            format!("> {:.2} s", last.map(|l| l.seconds).unwrap_or(0.0)),
            "—".to_string(),
        ),
    };
    format!(
        "| {} | {}×{} | {:.2}% | {:.1} ms | {} | {} | {} |\n",
        c.case,
        c.width,
        c.height,
        c.realtime_block_l1 * 100.0,
        c.realtime_frame_ms,
        spp,
        secs,
        speed
    )
}

/// docs/paper-reproduction.md for `r`, with images under `images` (a path relative to the
/// document) and the command that made it.
pub fn markdown(r: &PaperReport, images: Option<&str>, command: &str) -> String {
    let mut m = String::new();
    let e = &r.eq8;
    let rows: String = r
        .sh_projection
        .iter()
        .map(|p| {
            let shape = if p.layout == "lat-long" {
                format!("{}×{} lat-long", p.size, p.size / 2)
            } else {
                format!("{}×{} {}", p.size, p.size, p.layout)
            };
            format!(
                "| {shape} (the bundled map resampled) | {} | {:.1} M | {:.1} ms | {:.2} G/s |\n",
                p.texels,
                p.operations as f64 / 1e6,
                p.ms,
                p.operations_per_s / 1e9
            )
        })
        .collect();
    m.push_str(&format!(
        "# The paper's cost claims, measured\n\n\
Generated by `{command}` (crates/glint/src/paper.rs); every figure is from that one run on \
this machine. Xu & Fu (2015) claim an order-2 SH projection of a 2048×2048 map in \"36M \
operations\", SH shading far cheaper than the brute-force sum of their eq. 8, and a renderer \
\"≈1187× faster\" than ray tracing.\n\n\
## 1. SH projection\n\
| map | texels projected | operations (texels × 9) | time | operations per second |\n\
|---|---|---|---|---|\n\
{rows}\n\
The paper counts 2048² × 9 = 37.7 M; a probe's disc holds π/4 of the square's texels. The \
probe is projected texel by texel, and most of its time is the exact solid angle of every \
texel (adaptive quadrature), computed afresh on each projection; the lat-long map of about \
as many texels goes through glint's separable fast path (per-row Fourier moments).\n\n\
## 2. Eq. 8 per pixel against the SH dot product\n\
| texels per pixel | pixels | brute force per pixel | SH per pixel | ratio | SH error (mean, luminance) |\n\
|---|---|---|---|---|---|\n\
| {} | {} | {:.3} ms | {:.1} ns | {:.3e} | {:.2}% |\n\n\
The brute force is the f64 sum over every texel with its exact solid angle (all cores); \
the SH figure is the order-2 irradiance dot product on one core. The ratio is what \
shading by the SH dot product saves per pixel; the last column is what it costs in \
accuracy on this map.\n\n\
## 3. The real-time renderer against the path tracer, at equal error\n\
The real-time renderer as `glint validate --renderer realtime` renders each reference case \
(its most accurate settings); its error is the block L1 against the Mitsuba reference \
(docs/validation.md). The path tracer renders the same case at 1, 2, 4, … spp until its \
block L1 is at most that. The speed-up is the path tracer's time to that error over one \
real-time frame (below 1: the path tracer got there first).\n\n\
| case | size | real-time block L1 | frame | path tracer: spp to match | its time | speed-up |\n\
|---|---|---|---|---|---|---|\n",
        e.texels, e.pixels, e.brute_force_ms_per_pixel, e.sh_ns_per_pixel, e.ratio,
        e.sh_mean_rel_error * 100.0,
    ));
    for c in &r.cases {
        m.push_str(&case_row(c));
    }
    if let Some(adapter) = r.cases.first().map(|c| &c.adapter) {
        m.push_str(&format!("\nReal-time frames on {adapter}.\n"));
        if adapter.contains("llvmpipe") {
            m.push_str(
                "That is Mesa's software rasterizer: the real-time frames ran on the same CPU \
cores as the path tracer, so these speed-ups compare two CPU renderers and say nothing of \
a GPU, where the paper measured its frames (a GeForce GT430) — run this where a GPU is \
present for the figure the paper's \"≈1187× faster\" stands for. The error and spp \
columns hold on any adapter (the images are the same): they say how many samples per \
pixel the path tracer needs to be as close to the reference as the real-time image, and \
the teapot's self-reflections are where the real-time image is furthest off.\n",
            );
        }
    }
    m.push_str("\nThe path tracer's sweep (spp: seconds, block L1):\n\n");
    for c in &r.cases {
        let steps: Vec<String> = c
            .trace
            .iter()
            .map(|t| format!("{}: {:.2} s, {:.2}%", t.spp, t.seconds, t.block_l1 * 100.0))
            .collect();
        m.push_str(&format!("- {}: {}\n", c.case, steps.join("; ")));
    }
    if let Some(dir) = images {
        m.push_str(
            "\n## Images\nEach row: reference (Mitsuba) | real time | path traced at the matching \
spp | real-time error | path-traced error (relative luminance error, black 0 to white ≥ 50%).\n\n",
        );
        for c in &r.cases {
            if let Some(img) = &c.image {
                m.push_str(&format!("{}\n\n![{}]({dir}/{img})\n\n", c.case, c.case));
            }
        }
    }
    m
}
