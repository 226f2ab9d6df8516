//! The real-time renderer end to end: `glint render`, `glint view` (under xvfb-run),
//! `glint validate --renderer realtime` on the references of tests/references (the shared
//! cases' real-time rows are checked by tests/trace.rs, which validates every renderer on
//! them), `glint bench frame`, `glint bake --gpu`.
//! They need a wgpu adapter (Mesa's software Vulkan in CI): without one they skip, except
//! under CI=true, where they fail.

mod common;
use common::ci;
use common::glint;

use glint_core::testing::{repo_dir, shared_file};
use std::path::Path;
use std::process::Command;

/// True when a GPU adapter exists; under CI=true its absence fails the test.
fn have_gpu(dir: &Path) -> bool {
    let out = glint(&[
        "render",
        "--scene",
        "paper-glass",
        "--size",
        "16x16",
        "--cube-size",
        "16",
        "--samples",
        "8",
        "-q",
        "-o",
        dir.join("probe.png").to_str().unwrap(),
    ]);
    if out.status.success() {
        return true;
    }
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!ci(), "CI=true and the GPU renderer fails: {err}");
    assert!(err.contains("no GPU adapter"), "unexpected failure: {err}");
    eprintln!("skipping: {err}");
    false
}

/// Mean and standard deviation of an 8-bit RGB PNG's values.
fn png_stats(path: &Path) -> (u32, u32, f64, f64) {
    let img = image::open(path).expect("PNG decodes").to_rgb8();
    let v: Vec<f64> = img.as_raw().iter().map(|&b| b as f64).collect();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
    (img.width(), img.height(), mean, var.sqrt())
}

#[test]
fn render_writes_the_default_paper_scene() {
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    // The default: scene `paper` under the bundled map, 1280×720, glint.png in the cwd.
    let out = Command::new(env!("CARGO_BIN_EXE_glint"))
        .args(["render", "--cube-size", "64", "--samples", "32", "--json"])
        .current_dir(dir.path())
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["scene"], "paper");
    assert!(v["adapter"].as_str().is_some_and(|s| !s.is_empty()));
    let (w, h, mean, sd) = png_stats(&dir.path().join("glint.png"));
    assert_eq!((w, h), (1280, 720));
    assert!(
        mean > 20.0 && mean < 250.0 && sd > 10.0,
        "not blank: mean {mean}, sd {sd}"
    );
    // Linear EXR of the same scene at another size.
    let exr = dir.path().join("paper.exr");
    let out = glint(&[
        "render",
        "--scene",
        "paper-teapot",
        "--size",
        "96x64",
        "--cube-size",
        "32",
        "--samples",
        "16",
        "-q",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(exr.is_file());
}

/// `glint render` on wgpu's OpenGL backend (Mesa llvmpipe GL here): the default image is
/// written, and a linear render agrees with the Vulkan one (the OpenGL path uses an f16
/// target and alpha-to-coverage for the spheres: bias within 0.1%, mean relative error
/// within 0.5%; measured 5e-6 and 5e-5).
#[test]
fn render_on_opengl_writes_the_image_vulkan_writes() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let run = |backend: &str, out: &str, size: &str| {
        Command::new(env!("CARGO_BIN_EXE_glint"))
            .args(["render", "--cube-size", "32", "--samples", "16", "--json"])
            .args(["--size", size, "-o", out])
            .current_dir(dir.path())
            .env("NODEVICE_SELECT", "1")
            .env("WGPU_BACKEND", backend)
            .output()
            .unwrap()
    };
    let out = run("gl", "glint.png", "320x180");
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && err.contains("no GPU adapter") && !ci() {
        eprintln!("skipping: no OpenGL adapter: {err}");
        return;
    }
    assert!(out.status.success(), "WGPU_BACKEND=gl glint render: {err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["backend"], "gl", "{v}");
    let (w, h, mean, sd) = png_stats(&dir.path().join("glint.png"));
    assert_eq!((w, h), (320, 180));
    assert!(mean > 20.0 && sd > 10.0, "not blank: mean {mean}, sd {sd}");
    for b in ["gl", "vulkan"] {
        let out = run(b, &format!("{b}.exr"), "128x72");
        assert!(
            out.status.success(),
            "{b}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = glint(&[
        "compare",
        dir.path().join("gl.exr").to_str().unwrap(),
        dir.path().join("vulkan.exr").to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (bias, mre) = (
        v["bias"].as_f64().unwrap(),
        v["mean_rel_err"].as_f64().unwrap(),
    );
    eprintln!("OpenGL vs Vulkan: bias {bias:.2e}, mean relative error {mre:.2e}");
    assert!(bias.abs() < 1e-3 && mre < 5e-3, "{v}");
}

#[test]
fn render_rejects_bad_input_without_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out_png = dir.path().join("x.png");
    let o = out_png.to_str().unwrap();
    for (args, needle) in [
        (
            vec!["render", "--scene", "no-such-scene", "-o", o],
            "unknown scene",
        ),
        (vec!["render", "--size", "12", "-o", o], "--size"),
        (vec!["render", "--size", "0x10", "-o", o], "--size"),
        (vec!["render", "--tonemap", "fancy", "-o", o], "--tonemap"),
        (
            vec!["render", "--env", "/nonexistent.hdr", "-o", o],
            "nonexistent",
        ),
        (
            vec!["render", "-o", dir.path().join("x.bmp").to_str().unwrap()],
            ".png or .exr",
        ),
        (vec!["render", "--light", "1,2,3", "-o", o], "--light"),
        (
            vec!["render", "--supersample", "0", "-o", o],
            "--supersample",
        ),
        (
            vec!["render", "--supersample", "5", "-o", o],
            "--supersample",
        ),
    ] {
        let out = glint(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
        assert!(!out_png.exists(), "{args:?} left an output file");
    }
    // A size within --max-image-side but beyond the GPU's largest texture (16384 at most,
    // as glint asks for): an input error naming the device's limit.
    if have_gpu(dir.path()) {
        let args = [
            "render",
            "--max-image-side",
            "20000",
            "--size",
            "17000x8",
            "-o",
            o,
        ];
        let out = glint(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(err.contains("largest texture"), "{err}");
        assert!(!out_png.exists());
        // Within the limit, but not once supersampled.
        let args = ["render", "--size", "8192x8", "--supersample", "3", "-o", o];
        let out = glint(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("supersampled 3×") && err.contains("largest texture"),
            "{err}"
        );
        // (Mesa's device-select layer may add its XDG_RUNTIME_DIR warning.)
        let lines = err.lines().filter(|l| !l.contains("XDG_RUNTIME_DIR"));
        assert_eq!(lines.count(), 1, "{err}");
        assert!(!out_png.exists());
    }
}

#[test]
fn viewer_draws_frames_under_xvfb_and_exits() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let has_xvfb = Command::new("sh")
        .args(["-c", "command -v xvfb-run"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !has_xvfb {
        assert!(!ci(), "CI=true and xvfb-run is missing");
        eprintln!("skipping: xvfb-run not installed");
        return;
    }
    let shot = dir.path().join("view.png");
    let out = Command::new("xvfb-run")
        .args([
            "-a",
            "-s",
            "-screen 0 1280x720x24",
            env!("CARGO_BIN_EXE_glint"),
        ])
        .args([
            "view",
            "--cube-size",
            "64",
            "--samples",
            "32",
            "--frames",
            "5",
        ])
        .arg("--screenshot")
        .arg(&shot)
        .env("NODEVICE_SELECT", "1")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "viewer failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let (w, h, mean, sd) = png_stats(&shot);
    assert!(w > 0 && h > 0);
    assert!(
        mean > 20.0 && sd > 10.0,
        "screenshot blank: mean {mean}, sd {sd}"
    );
}

#[test]
fn bench_frame_reports_frame_times() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let out = glint(&[
        "bench",
        "frame",
        "--json",
        "--frames",
        "3",
        "--scene",
        "paper-glass",
        "--sizes",
        "320x180,160x90",
        "--msaa",
        "1,4",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["adapter"].as_str().is_some_and(|s| !s.is_empty()));
    assert!(v["backend"].as_str().is_some());
    let cases = v["cases"].as_array().unwrap();
    let modes = [
        "sh",
        "prt",
        "prt-noscene",
        "prt-nocull",
        "prt+fis16",
        "prt+fis64",
        "prt+fis64-norays",
        "prt+fis64-noscene",
        "prt+lights",
        "prt+lights+shadows",
    ];
    assert_eq!(cases.len(), 2 * 2 * modes.len());
    for c in cases {
        let ms = c["frame_ms"].as_f64().unwrap();
        assert!(ms > 0.0 && (c["fps"].as_f64().unwrap() * ms - 1000.0).abs() < 1e-6);
        assert!(modes.contains(&c["mode"].as_str().unwrap()));
        assert!([180, 90].contains(&c["height"].as_u64().unwrap()));
        assert!([1, 4].contains(&c["msaa"].as_u64().unwrap()));
        let culled = c["occlusion_culling"].as_bool().unwrap();
        assert!(!culled || (c["msaa"] == 4 && c["mode"] != "prt-nocull"));
        // The ratios are to the baselines timed in the same rounds as the case.
        for (ratio, base) in [
            ("ratio_to_sky", "sky_ms"),
            ("ratio_to_trivial", "trivial_ms"),
        ] {
            let base = c[base].as_f64().unwrap();
            assert!(base > 0.0);
            assert!((c[ratio].as_f64().unwrap() * base - ms).abs() < 1e-9 * ms);
        }
    }
    // One sky-only and one trivial baseline per size and sample count.
    for list in ["sky_only", "trivial"] {
        assert_eq!(v[list].as_array().unwrap().len(), 2 * 2, "{list}");
    }
}

#[test]
fn bench_paper_measures_the_papers_claims_and_writes_its_document() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let Some(cases) = glint_core::testing::shared_file("references/cases.json") else {
        return;
    };
    let doc = dir.path().join("paper-reproduction.md");
    let out = glint(&[
        "bench",
        "paper",
        "--json",
        "--cases",
        cases.to_str().unwrap(),
        "--only",
        "s9",
        "--probe-size",
        "64",
        "--pixels",
        "8",
        "--spp-limit",
        "4",
        "--repeats",
        "1",
        "--doc",
        doc.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Part 1: the probe (texels inside its disc, about π/4 of 64²) and the lat-long map
    // of as many texels; operations = texels × 9.
    let proj = v["sh_projection"].as_array().unwrap();
    assert_eq!(proj.len(), 2);
    for p in proj {
        let texels = p["texels"].as_u64().unwrap();
        assert_eq!(p["operations"].as_u64().unwrap(), texels * 9);
        assert!(p["ms"].as_f64().unwrap() > 0.0);
    }
    // Texels with any part inside the disc count: π/4 of the square plus at most the rim,
    // π·64 texels of 64².
    let disc = proj[0]["texels"].as_f64().unwrap() / (64.0 * 64.0);
    let rim = std::f64::consts::PI * 64.0 / (64.0 * 64.0);
    assert!(
        disc > std::f64::consts::FRAC_PI_4 && disc < std::f64::consts::FRAC_PI_4 + rim,
        "{disc}"
    );
    // Part 2: the brute force sums every texel of the probe; the SH error is small.
    let e = &v["eq8"];
    assert_eq!(e["texels"], proj[0]["texels"]);
    assert_eq!(e["pixels"].as_u64(), Some(8));
    let ratio = e["ratio"].as_f64().unwrap();
    let per_pixel = e["brute_force_ms_per_pixel"].as_f64().unwrap() * 1e6
        / e["sh_ns_per_pixel"].as_f64().unwrap();
    assert!((ratio / per_pixel - 1.0).abs() < 1e-9 && ratio > 1.0);
    assert!(e["sh_mean_rel_error"].as_f64().unwrap() < 0.05);
    // Part 3: one case, the tracer doubling its spp from 1 up to the limit or a match.
    let c = &v["cases"].as_array().unwrap()[0];
    assert!(c["case"].as_str().unwrap().starts_with("s9"));
    assert!(c["realtime_block_l1"].as_f64().unwrap() > 0.0);
    assert!(c["realtime_frame_ms"].as_f64().unwrap() > 0.0);
    let steps = c["trace"].as_array().unwrap();
    for (k, st) in steps.iter().enumerate() {
        assert_eq!(st["spp"].as_u64(), Some(1 << k));
    }
    let last = steps.last().unwrap();
    match c["matched_spp"].as_u64() {
        Some(spp) => {
            assert_eq!(Some(spp), last["spp"].as_u64());
            assert!(last["block_l1"].as_f64() <= c["realtime_block_l1"].as_f64());
        }
        None => assert_eq!(last["spp"].as_u64(), Some(4)),
    }
    // The document: the three tables, the case's row and its side-by-side image.
    let text = std::fs::read_to_string(&doc).unwrap();
    for heading in [
        "## 1. SH projection",
        "## 2. Eq. 8",
        "## 3. The real-time renderer",
    ] {
        assert!(text.contains(heading), "{heading}");
    }
    assert!(text.contains("| s9_diffuse_sphere_royal_esplanade_rot90 |"));
    let png = dir
        .path()
        .join("images/paper/s9_diffuse_sphere_royal_esplanade_rot90.png");
    let img = image::open(&png).unwrap();
    let (w, h) = (
        c["width"].as_u64().unwrap() as u32,
        c["height"].as_u64().unwrap() as u32,
    );
    assert_eq!((img.width(), img.height()), (5 * w, h));
}

#[test]
fn bake_gpu_writes_a_bundle_like_the_cpu() {
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    let mut sh = vec![];
    for (name, gpu) in [("cpu", false), ("gpu", true)] {
        let out_dir = dir.path().join(name);
        let mut args = vec![
            "bake",
            map.to_str().unwrap(),
            "-o",
            out_dir.to_str().unwrap(),
            "--size",
            "32",
            "--samples",
            "64",
            "--lut-size",
            "16",
            "-q",
        ];
        if gpu {
            args.push("--gpu");
        }
        let out = glint(&args);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        for f in [
            "sh.json",
            "specular.ktx2",
            "irradiance.ktx2",
            "dfg.ktx2",
            "bake.json",
        ] {
            assert!(out_dir.join(f).is_file(), "{name}: {f}");
        }
        let v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out_dir.join("sh.json")).unwrap()).unwrap();
        sh.push(v["coefficients"].clone());
    }
    let (a, b) = (sh[0].as_array().unwrap(), sh[1].as_array().unwrap());
    let l00 = a[0][0].as_f64().unwrap().abs();
    for (x, y) in a.iter().zip(b) {
        for c in 0..3 {
            let d = (x[c].as_f64().unwrap() - y[c].as_f64().unwrap()).abs();
            // f32 row sums on the GPU: ≤ W·2⁻²⁴ relative to Σ|terms| ≲ 1e-4·L00 here.
            assert!(d <= 1e-4 * l00, "SH differs by {d} (L00 {l00})");
        }
    }
}

/// The set-up of a slow real-time test against references: None (the test returns) where
/// slow tests are skipped, no adapter is found or the shared file `shared` is absent;
/// else a temporary folder.
fn slow_gpu_test(shared: &str) -> Option<tempfile::TempDir> {
    if glint_core::testing::skip_slow_tests() {
        return None;
    }
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return None;
    }
    shared_file(shared)?;
    Some(dir)
}

/// Runs `glint validate --renderer realtime --prt-rays 256` on `cases` with `extra`
/// flags; returns (name, block L1) per case.
fn validate_rows(cases: &Path, extra: &[&str]) -> Vec<(String, f64)> {
    validate_json(cases, extra)
        .iter()
        .map(|r| {
            (
                r["name"].as_str().unwrap().to_string(),
                r["block_l1"].as_f64().unwrap(),
            )
        })
        .collect()
}

/// `glint validate --json`'s rows of the real-time renderer on `cases` (256 PRT rays),
/// with `extra` arguments.
fn validate_json(cases: &Path, extra: &[&str]) -> Vec<serde_json::Value> {
    let mut args = vec![
        "validate",
        "--cases",
        cases.to_str().unwrap(),
        "--renderer",
        "realtime",
        "--prt-rays",
        "256",
        "--json",
        "-q",
    ];
    args.extend(extra);
    let out = glint(&args);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
    v["cases"].as_array().unwrap().clone()
}

/// The ground-plane references of docs/validation.md ("Extracted lights and shadows"):
/// a diffuse teapot and three spheres on a ground under a sunny map and a lamp-lit
/// interior, direct light only. With extraction and shadow maps every case is within the
/// goal of 5% block L1 (object and ground pixels, shadows included; measured worst 4.3%,
/// reference noise ≤ 0.5%); extraction does better than SH + PRT alone on every case.
#[test]
fn ground_plane_scenes_with_extracted_lights_are_within_five_percent() {
    let Some(_dir) = slow_gpu_test("data/hdr/royal_esplanade_1k.hdr") else {
        return;
    };
    let cases = repo_dir().join("tests/references/ground/cases.json");
    let with = validate_rows(&cases, &["--extract-lights", "auto"]);
    let without = validate_rows(&cases, &["--extract-lights", "off"]);
    assert_eq!(with.len(), 4);
    for ((name, l1), (_, l1_sh)) in with.iter().zip(&without) {
        assert!(*l1 <= 0.05, "{name}: block L1 {:.2}% > 5%", 100.0 * l1);
        assert!(
            l1 < l1_sh,
            "{name}: extraction {:.2}% vs SH + PRT {:.2}%",
            100.0 * l1,
            100.0 * l1_sh
        );
    }
}

/// The metal-sphere references of docs/validation.md ("Specular accuracy") in validate's
/// default mode (FIS, 64 samples, the map's lights extracted as analytic discs with the
/// full BRDF, their specular by LTC, the spheres' lights sampling the pixel's footprint):
/// measured worst 3.98% block L1 over all 36 cases (mean 1.59%; with Karis'
/// representative point and no footprint 4.66% / 2.08%; without extraction 15.6% / 4.9%),
/// held to the accuracy goal of 5%
/// (the renders are deterministic; the reference block noise is ≤ 2.7%, in the figure).
#[test]
fn metal_spheres_with_extracted_lights_are_within_five_percent() {
    let Some(_dir) = slow_gpu_test("data/hdr/royal_esplanade_1k.hdr") else {
        return;
    };
    let cases = repo_dir().join("tests/references/metal/cases.json");
    let rows = validate_rows(&cases, &["--extract-lights", "auto"]);
    assert_eq!(rows.len(), 36);
    for (name, l1) in rows.iter().cloned() {
        assert!(l1 <= 0.05, "{name}: block L1 {:.2}% > 5%", 100.0 * l1);
    }
}

/// The light-extraction references of docs/validation.md ("Extracted lights on every
/// map"): metals under the studio's softboxes, blouberg_sunrise's glow and
/// spruit_sunrise's low sun, and a polished teapot under the glow. Extraction `auto`
/// never costs the reflections more than a point of block L1 against leaving every light
/// in the map (`off`), in the default mode and with FIS: a source wider than 2° keeps its
/// specular in the prefiltered map (before: up to 114% against 8.8%), and the softboxes'
/// discs take over their reflections as the lobe widens (`disc_share`). With FIS every
/// metal is within 6% (measured worst 5.8%, the near-mirror under the softboxes; the m =
/// 0.3 sphere under them 3.6%, 11.6% with its reflections from the map alone). In the
/// default mode (the split sum, read at the grazing lobe's width) the m = 0.12 and 0.3
/// spheres under the softboxes are within 10% and 5% (measured 9.1% and 4.2%; 22.8% and
/// 29.3% from the map alone and the isotropic lookup).
/// The glass cases are left out: extraction does not touch glass.
#[test]
fn extraction_never_costs_the_reflections_more_than_a_point() {
    let Some(_dir) = slow_gpu_test("data/hdr/polyhaven_studio.hdr") else {
        return;
    };
    let cases = repo_dir().join("tests/references/lights/cases.json");
    for preset in ["interactive", "validate"] {
        let only = |rows: Vec<(String, f64)>| -> Vec<(String, f64)> {
            rows.into_iter()
                .filter(|(n, _)| !n.starts_with("glass") && !n.ends_with("bounces"))
                .collect()
        };
        let auto = only(validate_rows(
            &cases,
            &["--preset", preset, "--extract-lights", "auto"],
        ));
        let off = only(validate_rows(
            &cases,
            &["--preset", preset, "--extract-lights", "off"],
        ));
        assert_eq!(auto.len(), 9);
        for ((name, l1), (_, l1_off)) in auto.iter().zip(&off) {
            assert!(
                *l1 <= l1_off + 0.01,
                "{preset} {name}: auto {:.2}% vs off {:.2}%",
                100.0 * l1,
                100.0 * l1_off
            );
            let softbox = match name.as_str() {
                "silver_m0.12_studio_front" => Some(0.10),
                "silver_m0.3_studio_front" => Some(0.05),
                _ => None,
            };
            if let (Some(bound), "interactive") = (softbox, preset) {
                assert!(
                    *l1 <= bound,
                    "{name}: split-sum block L1 {:.2}%",
                    100.0 * l1
                );
            }
            if preset == "validate" {
                assert!(*l1 <= 0.06, "{name}: FIS block L1 {:.2}%", 100.0 * l1);
            }
        }
    }
}

/// Diffuse spheres on a ground with every bounce (tests/references/lights,
/// `ground_spheres_*_bounces`): the analytic spheres' lower halves see the ground's
/// radiance in place of the map's lower half (`Frame::sphere_ground`), which took them
/// from 4.4% and 7.2% block L1 to 2.8% and 5.6%; the ground's coloured bounce transfer
/// (the spheres' light on it) to 1.99% and 3.01%, the spheres' own grid transfers
/// (visibility and bounce) to 0.61% and 2.63% (measured; held at 1.2% and 3.2%, and
/// without the bounce at least a point worse on moonless_golf: the check can fail).
#[test]
fn spheres_on_a_ground_see_the_ground_below_them() {
    let Some(_dir) = slow_gpu_test("data/hdr/moonless_golf_1k.hdr") else {
        return;
    };
    let cases = repo_dir().join("tests/references/lights/cases.json");
    let rows = validate_rows(&cases, &["--only", "bounces"]);
    assert_eq!(rows.len(), 2);
    for (name, l1) in &rows {
        let bound = if name.contains("moonless") {
            0.032
        } else {
            0.012
        };
        assert!(*l1 <= bound, "{name}: block L1 {:.2}%", 100.0 * l1);
    }
    let plain = validate_rows(
        &cases,
        &["--only", "moonless_golf_1k_bounces", "--bounce-rays", "0"],
    );
    let with = rows.iter().find(|(n, _)| n.contains("moonless")).unwrap().1;
    assert!(
        plain[0].1 - with >= 0.01,
        "the bounce: {:.2}% without, {:.2}% with",
        100.0 * plain[0].1,
        100.0 * with
    );
}

/// Light between objects (tests/references/between, docs/validation.md "Light between
/// objects"; Mitsuba, full interreflection): measured block L1 per preset, each held with
/// headroom for the adapters' float differences, and without the rays between objects and
/// the coloured bounce (`--no-scene-rays --bounce-rays 0`, what glint drew before) the
/// scenes whose light comes from other objects are far worse (the checks can fail).
///
/// | case | validate | interactive | quality | validate, neither |
/// |---|---|---|---|---|
/// | mirror sphere on a ground | 6.88% | 14.72% | 4.54% | 17.25% |
/// | glass and chrome by the red teapot | 1.35% | 1.62% | | 10.06% |
/// | red and white spheres on a ground | 3.14% | 3.14% | | 8.13% |
/// | the paper scene | 2.36% | 3.83% | 1.78% | 4.44% |
#[test]
fn light_between_objects_against_the_references() {
    let Some(_dir) = slow_gpu_test("data/hdr/moonless_golf_1k.hdr") else {
        return;
    };
    let cases = repo_dir().join("tests/references/between/cases.json");
    let check = |extra: &[&str], bounds: &[(&str, f64)]| {
        let rows = validate_rows(&cases, extra);
        for (prefix, bound) in bounds {
            let (name, l1) = rows
                .iter()
                .find(|(n, _)| n.starts_with(prefix))
                .unwrap_or_else(|| panic!("no case {prefix}"));
            assert!(
                *l1 <= *bound,
                "{name} ({extra:?}): block L1 {:.2}% > {:.1}%",
                100.0 * l1,
                100.0 * bound
            );
        }
        rows
    };
    check(
        &[],
        &[
            ("mirror", 0.075),
            ("glass_chrome", 0.02),
            ("red_white", 0.038),
            ("paper", 0.03),
        ],
    );
    check(
        &["--preset", "interactive", "--only", "glass_chrome"],
        &[("glass_chrome", 0.022)],
    );
    check(
        &["--preset", "interactive", "--only", "paper"],
        &[("paper", 0.046)],
    );
    check(
        &["--preset", "interactive", "--only", "mirror"],
        &[("mirror", 0.16)],
    );
    check(
        &["--preset", "quality", "--only", "mirror"],
        &[("mirror", 0.05)],
    );
    let before = validate_rows(&cases, &["--no-scene-rays", "--bounce-rays", "0"]);
    for (name, l1) in before {
        let floor = match name.as_str() {
            n if n.starts_with("mirror") => 0.15,
            n if n.starts_with("glass_chrome") => 0.08,
            n if n.starts_with("red_white") => 0.07,
            _ => 0.038,
        };
        assert!(
            l1 >= floor,
            "{name} without: block L1 {:.2}% < {:.1}%",
            100.0 * l1,
            100.0 * floor
        );
    }
}

/// `glint render` and `glint trace` draw one material with no flag: both default to
/// multiple scattering (docs/conventions.md, "Scattering"), so on the metal references'
/// scenes the real-time image (FIS 64) matches the path-traced one (256 spp) within 5%
/// block L1 (measured 1.3–3.6% on these three; 4.2% worst over m ≥ 0.1 of all 36, 5.5% on
/// the near-mirror under royal_esplanade's lamps against 2048 spp). A single-scattering
/// trace of the rough sphere is far from the real-time default (the check can fail).
#[test]
fn render_and_trace_draw_one_material_by_default() {
    let Some(dir) = slow_gpu_test("data/hdr/venice_sunset_1k.hdr") else {
        return;
    };
    let cases = repo_dir().join("tests/references/metal/cases.json");
    let cases = cases.to_str().unwrap();
    let block_l1 = |a: &Path, b: &Path| -> f64 {
        let out = glint(&[
            "compare",
            a.to_str().unwrap(),
            b.to_str().unwrap(),
            "--mask-from-normals",
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
        v["block_l1"].as_f64().unwrap()
    };
    for name in [
        "metal_m0.8_venice_sunset_1k_front",
        "metal_m0.5_spruit_sunrise_1k_behind",
        "metal_m0.3_royal_esplanade_1k_front",
    ] {
        let rt = dir.path().join(format!("{name}.rt.exr"));
        let tr = dir.path().join(format!("{name}.tr.exr"));
        // The cases name Mitsuba references, so their own scattering is single: ask for
        // the commands' default for scenes without one.
        let common = ["--cases", cases, "--case", name, "--scattering", "multiple"];
        let out = glint(
            &[
                &["render", "-o", rt.to_str().unwrap(), "--specular", "fis"][..],
                &common,
                &["--fis-samples", "64"],
            ]
            .concat(),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let out = glint(
            &[
                &["trace", "-o", tr.to_str().unwrap(), "--spp", "256"][..],
                &common,
            ]
            .concat(),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let l1 = block_l1(&rt, &tr);
        assert!(l1 <= 0.05, "{name}: render vs trace {:.2}%", 100.0 * l1);
        if name.contains("m0.8") {
            let single = dir.path().join("single.exr");
            let out = glint(&[
                "trace",
                "-o",
                single.to_str().unwrap(),
                "--spp",
                "256",
                "--cases",
                cases,
                "--case",
                name,
            ]);
            assert!(out.status.success());
            let l1 = block_l1(&rt, &single);
            assert!(
                l1 > 0.08,
                "{name}: single-scattering trace only {:.2}% off",
                100.0 * l1
            );
        }
    }
}

/// Shadowed PRT is the default for meshes; its bake is cached per scene geometry and
/// settings (the second render reads it and writes the same image), and `--no-prt`
/// turns it off (a different image: the ground darkens under the mesh only with PRT).
#[test]
fn prt_is_the_default_for_meshes_and_its_bake_is_cached() {
    let Some(mesh) = shared_file("data/mesh/icosphere_subdiv3.obj") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let cache = dir.path().join("cache");
    let render = |name: &str, extra: &[&str]| -> (Vec<u8>, f64) {
        let out = dir.path().join(name);
        let mut args = vec![
            "render",
            "--scene",
            mesh.to_str().unwrap(),
            "--ground",
            "--size",
            "64x48",
            "--cube-size",
            "16",
            "--samples",
            "16",
            "--prt-rays",
            "64",
            "--json",
            "-o",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = Command::new(env!("CARGO_BIN_EXE_glint"))
            .args(&args)
            .env("GLINT_CACHE_DIR", &cache)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        (std::fs::read(&out).unwrap(), v["prt_ms"].as_f64().unwrap())
    };
    let (first, _) = render("a.png", &[]);
    let files: Vec<_> = std::fs::read_dir(cache.join("prt")).unwrap().collect();
    assert_eq!(
        files.len(),
        4,
        "per diffuse mesh (sphere, ground), its shadowed transfer and that with its bounce"
    );
    let (second, _) = render("b.png", &[]);
    assert_eq!(first, second, "the cached transfer renders the same image");
    let (plain, _) = render("c.png", &["--no-prt"]);
    assert_ne!(first, plain, "--no-prt renders SH irradiance instead");
}

/// The teapot references of docs/validation.md ("Polished teapots and specular
/// occlusion"): validate's defaults (specular occlusion with the mesh's self radiance)
/// stay within the measured block L1 plus the references' block noise (venice ≤ 0.1%,
/// royal_esplanade 2.4%) and a margin: polished silver under venice_sunset 2.02% ≤ 2.4%,
/// under royal_esplanade 12.8% ≤ 15% (the goal of 8% is not met), the glossy red
/// teapot 3.03% ≤ 3.5% (the footprint sampled by FIS and the lights, reflection rays
/// against the mesh with the hit's lobe widened by the ray's, 2026-12-21). Without the
/// rays the royal_esplanade teapot measured 18.8%: they must keep at least 4 of those 6
/// points. In the quality mode, shaded per sample and supersampled 2× (`--sample-shading
/// --supersample 2`: 16 shading samples per pixel), the royal_esplanade teapot measured
/// 6.71%: it must meet the goal of ≤ 8% and stay at least 4 points below the
/// default. Without the occlusion the
/// polished venice case measured 3.77%: the occlusion must keep at least half of that
/// 1.75-point gain.
#[test]
fn teapot_references_stay_within_their_measured_accuracy() {
    let Some(_dir) = slow_gpu_test("data/mesh/teapot_newell.obj") else {
        return;
    };
    let cases = repo_dir().join("tests/references/teapot/cases.json");
    let json = validate_json(&cases, &[]);
    let rows: Vec<(String, f64)> = json
        .iter()
        .map(|r| {
            (
                r["name"].as_str().unwrap().to_string(),
                r["block_l1"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(rows.len(), 3);
    // The glossy red teapot's own red bounce (the coloured bounce transfer, two bounces):
    // bias −1.9% without it, −0.35% with it (block L1 3.03% → 1.52%).
    let red = json
        .iter()
        .find(|r| r["name"].as_str().unwrap().starts_with("glossy_red"))
        .expect("the red teapot");
    let bias = red["bias"].as_f64().unwrap();
    assert!(
        bias.abs() <= 0.005,
        "glossy red teapot: bias {:.2}%",
        100.0 * bias
    );
    for (name, l1) in rows.iter().cloned() {
        let bound = if name.starts_with("polished_teapot_royal") {
            0.15
        } else if name.starts_with("polished_teapot_venice") {
            0.024
        } else {
            0.02
        };
        assert!(
            l1 <= bound,
            "{name}: block L1 {:.2}% > {:.1}%",
            100.0 * l1,
            100.0 * bound
        );
    }
    let occluded = rows
        .iter()
        .find(|(n, _)| n.starts_with("polished_teapot_venice"))
        .expect("the venice case")
        .1;
    let traced = rows
        .iter()
        .find(|(n, _)| n.starts_with("polished_teapot_royal"))
        .expect("the royal_esplanade case")
        .1;
    // The quality mode: 4 shading samples per rendered pixel (4× MSAA), 2×2 rendered
    // pixels per output pixel; measured 6.71% there.
    let quality = validate_rows(
        &cases,
        &[
            "--sample-shading",
            "--supersample",
            "2",
            "--only",
            "polished_teapot_royal",
        ],
    );
    assert_eq!(quality.len(), 1);
    assert!(
        quality[0].1 <= 0.08 && traced - quality[0].1 >= 0.04,
        "{}: {:.2}% shaded per sample and supersampled 2×, {:.2}% by default",
        quality[0].0,
        100.0 * quality[0].1,
        100.0 * traced
    );
    let untraced = validate_rows(
        &cases,
        &["--no-reflection-rays", "--only", "polished_teapot_royal"],
    );
    assert_eq!(untraced.len(), 1);
    assert!(
        untraced[0].1 - traced >= 0.04,
        "{}: {:.2}% without reflection rays, {:.2}% with them",
        untraced[0].0,
        100.0 * untraced[0].1,
        100.0 * traced
    );
    let rows = validate_rows(
        &cases,
        &[
            "--no-specular-occlusion",
            "--only",
            "polished_teapot_venice",
        ],
    );
    assert_eq!(rows.len(), 1);
    assert!(
        rows[0].1 - occluded >= 0.0087,
        "{}: {:.2}% without specular occlusion, {:.2}% with it",
        rows[0].0,
        100.0 * rows[0].1,
        100.0 * occluded
    );
}

/// Case `case` of tests/references/gltf/cases.json rendered in real time with
/// `--preset validate`, and its reference `reference` beside the cases: (render,
/// reference), or None where the validation tier is off or there is no adapter.
fn gltf_case_in_real_time(
    case: &str,
    reference: &str,
) -> Option<(glint_trace::exrio::Channels, glint_trace::exrio::Channels)> {
    gltf_case_in_real_time_with(case, reference, "validate")
}

/// [`gltf_case_in_real_time`] with `preset`.
fn gltf_case_in_real_time_with(
    case: &str,
    reference: &str,
    preset: &str,
) -> Option<(glint_trace::exrio::Channels, glint_trace::exrio::Channels)> {
    if glint_core::testing::skip_slow_tests() {
        return None;
    }
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return None;
    }
    let refs = repo_dir().join("tests/references/gltf");
    let realtime = dir.path().join("realtime.exr");
    let out = glint(&[
        "render",
        "--cases",
        refs.join("cases.json").to_str().unwrap(),
        "--case",
        case,
        "--preset",
        preset,
        "-q",
        "-o",
        realtime.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some((
        glint_trace::exrio::read_channels(&realtime).unwrap(),
        glint_trace::exrio::read_channels(&refs.join(reference)).unwrap(),
    ))
}

/// The glTF sphere grid (tests/references/gltf/spheres.glb: metallic 0 … 1 down the rows,
/// roughness 0.1 … 1 across) in real time against its Mitsuba reference (spheres.exr,
/// render_reference.py's glTF BSDF, single scattering, 2048 spp), 256×256: block L1 of
/// 4×4 means on each sphere's pixels, printed as a table. The real-time frame is
/// `--preset validate` (FIS 64) with the case's single scattering (so both sides render
/// one model); the bound on each sphere is the worst measured with headroom (the renders
/// are deterministic) — the goal is 5%, and docs/validation.md has where the grid
/// stands: worst 12.3% before the spheres' light on each other (the coloured bounce
/// transfer and the rays between objects), 7.66% with it (metallic 0.75, roughness
/// 0.325), 8.88% (metallic 1, roughness 0.55) once glTF meshes traced those rays too, their
/// hits taking the whole lobe; 8.19% (metallic 1, roughness 0.325) since a hit takes only
/// the share of the lobe the PRT visibility finds occluded (render/scene_rays.wgsl
/// `scene_hit_share`). `glint render`'s SH order 2 is this frame's transfer order too
/// (`glint validate`'s order 4 gives 5.27%).
#[test]
fn gltf_sphere_grid_in_real_time_against_its_reference() {
    let Some((a, b)) = gltf_case_in_real_time("gltf-spheres", "spheres.exr") else {
        return;
    };
    let object = glint_trace::compare::mask_from_normals(&b).unwrap();
    // Sphere (row, column) at world (2.5 (c − 2), 2.5 (2 − r)), radius 1; the orthographic
    // view spans 13 units over 256 pixels.
    let px = 256.0 / 13.0;
    let mut worst: f64 = 0.0;
    let mut table = String::new();
    for r in 0..5 {
        for c in 0..5 {
            let (cx, cy) = (
                (2.5 * (c as f64 - 2.0) + 6.5) * px,
                (6.5 - 2.5 * (2.0 - r as f64)) * px,
            );
            let mask: Vec<bool> = (0..256 * 256)
                .map(|i| {
                    let (x, y) = ((i % 256) as f64 + 0.5, (i / 256) as f64 + 0.5);
                    object[i] && (x - cx).hypot(y - cy) < px
                })
                .collect();
            let st = glint_trace::compare::compare(&a, &b, Some(&mask)).unwrap();
            table += &format!(
                "metallic {:.2} roughness {:.3}: bias {:+.2}%, block L1 {:.2}%\n",
                r as f64 / 4.0,
                0.1 + 0.9 * c as f64 / 4.0,
                100.0 * st.bias,
                100.0 * st.block_l1
            );
            worst = worst.max(st.block_l1);
        }
    }
    eprintln!("glTF sphere grid, real time (validate preset) against Mitsuba:\n{table}");
    assert!(
        worst < 0.088,
        "worst sphere {:.2}% block L1:\n{table}",
        100.0 * worst
    );
}

/// The textured glTF sphere (tests/references/gltf/textured.glb: a checker base colour
/// and metallic-roughness stripes) in real time, `--preset validate`, against its Mitsuba
/// reference (textured.exr, 1024 spp): block L1 of 4×4 means over the sphere within 2.5%
/// (measured 1.37%, bias −0.44%), and the Render Fidelity metric within −30 dB (measured
/// −33.5 dB; −21.4 dB before the nearest-magnified checker was read as the pixel
/// footprint's mean, render/gltf.wgsl `magnified_coordinate`: its texel edges inside
/// pixels held 98% of the metric).
#[test]
fn gltf_textured_sphere_in_real_time_against_its_reference() {
    let Some((a, b)) = gltf_case_in_real_time("gltf-textured", "textured.exr") else {
        return;
    };
    let mask = glint_trace::compare::mask_from_normals(&b).unwrap();
    let st = glint_trace::compare::compare(&a, &b, Some(&mask)).unwrap();
    eprintln!(
        "textured glTF sphere, real time against Mitsuba: bias {:+.2}%, block L1 {:.2}%, fidelity {:.2} dB",
        100.0 * st.bias,
        100.0 * st.block_l1,
        st.fidelity_db
    );
    assert!(st.block_l1 < 0.025, "block L1 {:.2}%", 100.0 * st.block_l1);
    assert!(st.fidelity_db < -30.0, "fidelity {:.2} dB", st.fidelity_db);
}

/// The Flight Helmet (../shared/data/gltf/FlightHelmet: six textured, normal-mapped
/// materials, a BLEND lens) in real time, default (interactive) mode, against its Mitsuba
/// reference (tests/references/gltf/flight_helmet.exr, 2048 spp; glint's path tracer
/// within noise of it, tests/trace.rs): block L1 of 4×4 means within issue 30's 8%
/// (measured 5.88%, bias +0.08%; 6.93% and +2.0% before the rays between objects read
/// textured glTF materials at their hits), |bias| within 2%, and the Render Fidelity
/// metric over its pixels within issue 30's −25 dB (measured −25.37 dB; −23.8 dB while
/// pixels that MSAA shades at their centre outside a sliver triangle read its
/// extrapolated lobe visibility, −9 at worst: two such pixels of negative light held half
/// of the metric, which is the RMS of squared colour differences).
#[test]
fn gltf_flight_helmet_in_real_time_against_its_reference() {
    let Some((a, b)) =
        gltf_case_in_real_time_with("gltf-flight-helmet", "flight_helmet.exr", "interactive")
    else {
        return;
    };
    let mask = glint_trace::compare::mask_from_normals(&b).unwrap();
    let st = glint_trace::compare::compare(&a, &b, Some(&mask)).unwrap();
    eprintln!(
        "Flight Helmet, real time against Mitsuba: bias {:+.2}%, block L1 {:.2}%, fidelity {:.2} dB",
        100.0 * st.bias,
        100.0 * st.block_l1,
        st.fidelity_db
    );
    assert!(st.block_l1 < 0.08, "block L1 {:.2}%", 100.0 * st.block_l1);
    assert!(st.bias.abs() < 0.02, "bias {:+.2}%", 100.0 * st.bias);
    assert!(st.fidelity_db < -25.0, "fidelity {:.2} dB", st.fidelity_db);
}

/// The point and spot lights of a glTF file (KHR_lights_punctual) cast shadows in real time
/// as in the path tracer: tests/references/gltf/lamps.glb (make_assets.py: a grey ball over a
/// grey ground, a point light beside it and a spot light above, the file's camera) under a
/// dim uniform map (dark.hdr, 0.01), `glint render` against `glint trace` (64 spp, every
/// bounce), 320×240: block L1 of 4×4 means within 3% (measured 1.92%, bias −1.9%: the
/// light the lit ground sends the ball's shadowed side, which the real-time point lights do
/// not bounce; 0.75% of it the trace's noise), and without the shadow maps (`--no-shadows`)
/// beyond 5% (measured 6.69%: the ball's shadows from both lamps missing).
#[test]
fn point_and_spot_lights_of_a_gltf_file_cast_shadows_in_real_time() {
    let dir = tempfile::tempdir().unwrap();
    if !have_gpu(dir.path()) {
        return;
    }
    let assets = repo_dir().join("tests/references/gltf");
    let scene = assets.join("lamps.glb");
    let env = assets.join("dark.hdr");
    let common = [
        "--scene",
        scene.to_str().unwrap(),
        "--env",
        env.to_str().unwrap(),
        "--size",
        "320x240",
        "-q",
    ];
    let run = |args: &[&str]| {
        let out = glint(&[args, &common[..]].concat());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    let (rt, flat, tr) = (
        dir.path().join("rt.exr"),
        dir.path().join("flat.exr"),
        dir.path().join("tr.exr"),
    );
    run(&["render", "-o", rt.to_str().unwrap()]);
    run(&["render", "--no-shadows", "-o", flat.to_str().unwrap()]);
    run(&["trace", "--spp", "64", "-o", tr.to_str().unwrap()]);
    let block_l1 = |a: &Path| -> f64 {
        let out = glint(&[
            "compare",
            a.to_str().unwrap(),
            tr.to_str().unwrap(),
            "--json",
        ]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout)
            .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stderr)));
        v["block_l1"].as_f64().unwrap()
    };
    let (shadowed, unshadowed) = (block_l1(&rt), block_l1(&flat));
    eprintln!(
        "lamps.glb, render vs trace: {:.2}% block L1 with the shadow maps, {:.2}% without",
        100.0 * shadowed,
        100.0 * unshadowed
    );
    assert!(shadowed <= 0.03, "with shadows {:.2}%", 100.0 * shadowed);
    assert!(
        unshadowed > 0.05,
        "without shadows {:.2}%",
        100.0 * unshadowed
    );
    // The same on OpenGL (whose backend once read the six-layer cube of maps as zeros).
    let gl = dir.path().join("gl.exr");
    let out = Command::new(env!("CARGO_BIN_EXE_glint"))
        .args([&["render", "-o", gl.to_str().unwrap()][..], &common[..]].concat())
        .env("NODEVICE_SELECT", "1")
        .env("WGPU_BACKEND", "gl")
        .env("GLINT_CACHE_DIR", dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && err.contains("no GPU adapter") && !ci() {
        eprintln!("skipping OpenGL: no OpenGL adapter: {err}");
        return;
    }
    assert!(out.status.success(), "WGPU_BACKEND=gl glint render: {err}");
    let on_gl = block_l1(&gl);
    assert!(on_gl <= 0.03, "OpenGL, with shadows {:.2}%", 100.0 * on_gl);
}
