//! The `glint` binary end to end: schemas, formats, and bad input.

mod common;
use common::glint;

use glint_core::testing::{repo_dir, shared_dir, shared_file};
use std::path::{Path, PathBuf};
use std::process::Output;

fn bundled_map() -> PathBuf {
    repo_dir().join("assets/venice_sunset_1k.hdr")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "glint failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

const KEYS: [&str; 12] = [
    "input",
    "layout",
    "width",
    "height",
    "order",
    "basis",
    "frame",
    "kind",
    "window",
    "coefficients",
    "invalid_texels",
    "report",
];

fn check_schema(v: &serde_json::Value, order: usize) {
    let obj = v.as_object().unwrap();
    let keys: Vec<&str> = obj.keys().map(|k| k.as_str()).collect();
    let mut sorted = KEYS.to_vec();
    sorted.sort();
    let mut got = keys.clone();
    got.sort();
    assert_eq!(got, sorted, "exactly the documented keys");
    assert_eq!(
        v["basis"],
        "real SH, no Condon-Shortley phase, index l*l+l+m"
    );
    assert_eq!(v["frame"], "right-handed, +Y up");
    assert_eq!(v["order"], order);
    let c = v["coefficients"].as_array().unwrap();
    assert_eq!(c.len(), (order + 1) * (order + 1));
    assert!(c.iter().all(|t| t.as_array().unwrap().len() == 3));
}

#[test]
fn sh_json_schema_in_documented_key_order() {
    let out = glint(&["sh", bundled_map().to_str().unwrap(), "--report", "-q"]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    let v = json(&out);
    check_schema(&v, 2);
    // Keys appear in the documented order.
    let mut last = 0;
    for k in KEYS {
        let pos = text.find(&format!("\"{k}\"")).unwrap();
        assert!(pos >= last, "key {k} out of order");
        last = pos;
    }
    assert_eq!(v["kind"], "radiance");
    assert_eq!(v["report"]["normals"], 2000);
    assert!(
        v["report"]["max_rel_error"].as_f64().unwrap()
            > v["report"]["mean_rel_error"].as_f64().unwrap()
    );
}

#[test]
fn sh_runs_on_every_shared_map() {
    let Some(dir) = shared_dir() else {
        let _ = shared_file("data/hdr");
        return;
    };
    let mut inputs: Vec<PathBuf> = vec![];
    for sub in ["data/hdr", "data/hdr/dwab", "data/derived"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            let is_face = ["px", "nx", "py", "ny", "pz", "nz"]
                .iter()
                .any(|f| name == format!("{f}.hdr"));
            if p.is_file() && !is_face && ["hdr", "exr", "pfm"].iter().any(|x| name.ends_with(x)) {
                inputs.push(p);
            }
        }
    }
    inputs.push(dir.join("data/derived"));
    assert!(
        inputs.len() >= 18,
        "expected the shared maps, found {}",
        inputs.len()
    );
    for p in inputs {
        let out = glint(&[
            "sh",
            p.to_str().unwrap(),
            "--order",
            "3",
            "--irradiance",
            "-q",
        ]);
        let v = json(&out);
        check_schema(&v, 3);
        assert_eq!(v["kind"], "irradiance");
        let name = p.to_string_lossy();
        if name.contains("dwab") {
            assert!(
                v["invalid_texels"].as_u64().unwrap() > 0,
                "{name}: negative texels are counted"
            );
            assert!(
                String::from_utf8_lossy(&out.stderr).contains("warning"),
                "{name}: warned on stderr"
            );
        }
        let e00 = v["coefficients"][0][1].as_f64().unwrap();
        assert!(e00.is_finite() && e00 > 0.0, "{name}");
    }
}

#[test]
fn formats_three_filament_text_and_windows() {
    let map = bundled_map();
    let m = map.to_str().unwrap();
    let three: Vec<f64> =
        serde_json::from_slice(&glint(&["sh", m, "--format", "three", "-q"]).stdout).unwrap();
    assert_eq!(three.len(), 27);
    let base = json(&glint(&["sh", m, "-q"]));
    // In three.js's frame: glint's coefficients rotated by R_y(90°) (three.js's own code
    // checks it in tests/engines.rs).
    let turned = json(&glint(&["sh", m, "--rotate-y", "90", "-q"]));
    for i in 0..9 {
        for ch in 0..3 {
            let want = turned["coefficients"][i][ch].as_f64().unwrap();
            assert!((three[3 * i + ch] - want).abs() < 1e-9 * (1.0 + want.abs()));
        }
    }
    let fil = String::from_utf8(glint(&["sh", m, "--format", "filament", "-q"]).stdout).unwrap();
    assert_eq!(fil.lines().count(), 9);
    assert!(fil.lines().next().unwrap().contains("L00"));
    let text =
        String::from_utf8(glint(&["sh", m, "--format", "text", "--report", "-q"]).stdout).unwrap();
    assert!(text.contains("L2,2") && text.contains("mean rel err"));
    for w in ["hann", "lanczos", "auto"] {
        let v = json(&glint(&["sh", m, "--window", w, "--order", "4", "-q"]));
        assert_eq!(v["window"], w);
    }
    // Wrong combinations are refused with a reason.
    let out = glint(&["sh", m, "--format", "three", "--order", "4"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--order 2"));
    // --rotate-y 360 is the identity.
    let r = json(&glint(&["sh", m, "--rotate-y", "360", "-q"]));
    for i in 0..9 {
        let (a, b) = (
            r["coefficients"][i][0].as_f64().unwrap(),
            base["coefficients"][i][0].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 1e-9);
    }
}

#[test]
fn output_file_is_written_atomically() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sh.json");
    let o = glint(&[
        "sh",
        bundled_map().to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success());
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&out).unwrap()).unwrap();
    check_schema(&v, 2);
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left behind"
    );
}

/// Runs a failing command; checks exit code 2, one stderr line naming `name`, no panic,
/// and that `-o` was not created.
fn expect_failure(args: &[&str], name: &str, fault: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.json");
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["-o", out.to_str().unwrap()]);
    let o = glint(&all);
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "exit code for {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "one line: {err}");
    assert!(
        lines[0].starts_with("error: ") && lines[0].contains(name),
        "names the file: {err}"
    );
    assert!(
        lines[0].to_lowercase().contains(fault),
        "names the fault '{fault}': {err}"
    );
    assert!(!out.exists(), "no output file on failure");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "no temporary file left"
    );
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

#[test]
fn bad_input_gives_one_line_exit_2_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let hdr = |w: usize, h: usize| -> Vec<u8> {
        let mut img = glint_core::RgbImage::new(w, h);
        img.pixels.iter_mut().for_each(|p| *p = [1.0, 0.5, 0.25]);
        glint_core::encode::encode_hdr(&img)
    };
    let e = write(d, "empty.hdr", b"");
    expect_failure(&["sh", e.to_str().unwrap()], "empty.hdr", "empty");
    let full = hdr(64, 32);
    let header_end = full.windows(2).position(|w| w == b"\n\n").unwrap() + 2;
    let header_len = header_end + full[header_end..].iter().position(|b| *b == b'\n').unwrap() + 1;
    let t = write(d, "header_only.hdr", &full[..header_len]);
    expect_failure(&["sh", t.to_str().unwrap()], "header_only.hdr", "truncated");
    let t = write(
        d,
        "half.hdr",
        &full[..header_len + (full.len() - header_len) / 2],
    );
    expect_failure(&["sh", t.to_str().unwrap()], "half.hdr", "truncated");
    let t = write(d, "magic.hdr", b"P6\n2 2\n255\n............");
    expect_failure(&["sh", t.to_str().unwrap()], "magic.hdr", "wrong magic");
    let t = write(
        d,
        "huge.hdr",
        b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n",
    );
    expect_failure(
        &["sh", t.to_str().unwrap()],
        "huge.hdr",
        "exceeds the limit",
    );
    let t = write(d, "aspect.hdr", &hdr(50, 30));
    expect_failure(&["sh", t.to_str().unwrap()], "aspect.hdr", "aspect ratio");
    let t = write(d, "missing.hdr", &[]);
    std::fs::remove_file(&t).unwrap();
    expect_failure(&["sh", t.to_str().unwrap()], "missing.hdr", "no such file");
    // EXR with no RGB or Y channel.
    {
        use exr::prelude::*;
        let layer = Layer::new(
            (8, 4),
            LayerAttributes::named("depth"),
            Encoding::FAST_LOSSLESS,
            AnyChannels::sort(smallvec::smallvec![AnyChannel::new(
                "Z",
                FlatSamples::F32(vec![1.0; 32])
            )]),
        );
        let p = d.join("depth.exr");
        Image::from_layer(layer).write().to_file(&p).unwrap();
        expect_failure(&["sh", p.to_str().unwrap()], "depth.exr", "no r,g,b or y");
    }
    // Face sets: one face missing, one face of another size.
    let faces = d.join("faces");
    std::fs::create_dir(&faces).unwrap();
    for f in ["px", "nx", "py", "ny", "pz"] {
        write(&faces, &format!("{f}.hdr"), &hdr(16, 16));
    }
    expect_failure(&["sh", faces.to_str().unwrap()], "faces", "nz is missing");
    write(&faces, "nz.hdr", &hdr(8, 8));
    expect_failure(&["sh", faces.to_str().unwrap()], "nz.hdr", "face is 8x8");
    let pattern = faces.join("{face}.hdr");
    expect_failure(&["sh", pattern.to_str().unwrap()], "nz.hdr", "face is 8x8");
    write(&faces, "nz.hdr", &hdr(16, 16));
    assert!(glint(&["sh", faces.to_str().unwrap(), "-q"])
        .status
        .success());
    // Order out of range.
    expect_failure(
        &["sh", bundled_map().to_str().unwrap(), "--order", "9"],
        "--order",
        "out of range",
    );
}

#[test]
fn convert_writes_every_layout_and_reads_back() {
    let dir = tempfile::tempdir().unwrap();
    let src = bundled_map();
    let base = json(&glint(&["sh", src.to_str().unwrap(), "-q"]));
    let l00 = base["coefficients"][0][2].as_f64().unwrap();
    for (layout, size, out) in [
        ("faces", "128", "faces/{face}.exr"),
        ("cross-vertical", "128", "vc.hdr"),
        ("cross-horizontal", "128", "hc.pfm"),
        ("probe", "256", "probe.hdr"),
        ("latlong", "512", "ll.exr"),
    ] {
        let o = dir.path().join(out);
        std::fs::create_dir_all(dir.path().join("faces")).unwrap();
        let r = glint(&[
            "convert",
            src.to_str().unwrap(),
            o.to_str().unwrap(),
            "--layout",
            layout,
            "--size",
            size,
        ]);
        assert!(
            r.status.success(),
            "{layout}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
        let v = json(&glint(&["sh", o.to_str().unwrap(), "-q"]));
        assert_eq!(v["layout"], layout);
        let c = v["coefficients"][0][2].as_f64().unwrap();
        // Downsampled 4–8× with a box filter: band 0 moves well under 1%.
        assert!((c - l00).abs() < 0.01 * l00, "{layout}: L00 {c} vs {l00}");
    }
    let bad = glint(&[
        "convert",
        src.to_str().unwrap(),
        dir.path().join("x.png").to_str().unwrap(),
        "--layout",
        "latlong",
        "--size",
        "64",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("extension"));
}

#[test]
fn bench_sh_json_has_the_documented_fields() {
    let out = glint(&["bench", "sh", "--json", "--reps", "3"]);
    let v = json(&out);
    let cases = v["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 4);
    for c in cases {
        for k in [
            "width",
            "height",
            "order",
            "project_ms",
            "stream_ms",
            "ratio",
        ] {
            assert!(c.get(k).is_some(), "missing {k}");
        }
        assert!(c["project_ms"].as_f64().unwrap() > 0.0);
    }
}

/// `glint bench ladders`: every peer's chain (its ladder, its last face) and the error of
/// its lookup against the brute-force GGX convolution, per roughness.
#[test]
fn bench_ladders_measures_every_peer() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let out = glint(&[
        "bench",
        "ladders",
        "--json",
        "--size",
        "32",
        "--samples",
        "64",
    ]);
    let v = json(&out);
    let roughness = v["roughness"].as_array().unwrap().len();
    assert_eq!(roughness, 20);
    let peers = v["peers"].as_array().unwrap();
    // 32² level 0: Bevy/Khronos and Filament stop at 16² (2 levels), three.js at 8² (3),
    // glint's texel-matched ladder at 4² (4), the linear one at 1² (6).
    let want = [
        ("bevy / khronos", "perceptual-linear", 2),
        ("filament", "filament-quadratic", 2),
        ("three.js", "filament-quadratic", 3),
        ("glint texel-matched", "texel-matched", 4),
        ("glint linear", "linear", 6),
    ];
    assert_eq!(peers.len(), want.len());
    for (p, (name, ladder, levels)) in peers.iter().zip(want) {
        assert_eq!(p["peer"], name);
        assert_eq!(p["ladder"], ladder);
        assert_eq!(p["levels"].as_u64(), Some(levels));
        let (mean, max) = (
            p["mean_rel_error"].as_f64().unwrap(),
            p["max_rel_error"].as_f64().unwrap(),
        );
        assert!(
            mean > 0.0 && mean <= max && max.is_finite(),
            "{name}: {mean} {max}"
        );
        assert_eq!(p["by_roughness"].as_array().unwrap().len(), roughness);
    }
    let bad = glint(&["bench", "ladders", "--size", "48"]);
    assert_eq!(bad.status.code(), Some(2));
}

/// `glint sh --extract-lights`: the lights (world frame, after --rotate-y) and the
/// residual's coefficients; with --report the error with extraction is the lower one on
/// a lamp-lit map, and the energy of residual + lights is the map's (its L00 falls by
/// the lights' irradiance / (2√π)); --target-error picks the smallest order that meets it.
#[test]
fn sh_extract_lights_reports_lights_and_the_residual() {
    let Some(map) = shared_file("data/hdr/royal_esplanade_1k.hdr") else {
        return;
    };
    let m = map.to_str().unwrap();
    let plain = json(&glint(&["sh", m, "--report", "-q"]));
    let ex = json(&glint(&[
        "sh",
        m,
        "--report",
        "--extract-lights",
        "auto",
        "-q",
    ]));
    let lights = ex["lights"].as_array().expect("lights listed");
    assert!(!lights.is_empty() && lights.len() <= 8);
    for l in lights {
        let d: Vec<f64> = l["direction"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        assert!((d.iter().map(|x| x * x).sum::<f64>() - 1.0).abs() < 1e-9);
        assert_eq!(l["shape"], "disc");
        let e = l["irradiance"][1].as_f64().unwrap();
        let r = l["radiance"][1].as_f64().unwrap() * l["solid_angle_sr"].as_f64().unwrap();
        assert!((e - r).abs() <= 1e-9 * e.abs().max(1.0));
    }
    let with = ex["report"]["mean_rel_error"].as_f64().unwrap();
    let without = ex["report_without_extraction"]["mean_rel_error"]
        .as_f64()
        .unwrap();
    assert_eq!(without, plain["report"]["mean_rel_error"].as_f64().unwrap());
    assert!(with < 0.5 * without, "with {with} vs without {without}");
    // Energy: L00 · 2√π is the map's ∫ L dω; the lights carry the difference.
    let k = 2.0 * std::f64::consts::PI.sqrt();
    for c in 0..3 {
        let p0 = plain["coefficients"][0][c].as_f64().unwrap() * k;
        let p1 = ex["coefficients"][0][c].as_f64().unwrap() * k;
        let pl: f64 = lights
            .iter()
            .map(|l| l["irradiance"][c].as_f64().unwrap())
            .sum();
        assert!(
            ((p1 + pl) - p0).abs() <= 0.005 * p0,
            "channel {c}: {p1} + {pl} vs {p0}"
        );
    }
    // A rotation turns the lights with the coefficients.
    let rot = json(&glint(&[
        "sh",
        m,
        "--extract-lights",
        "auto",
        "--rotate-y",
        "90",
        "-q",
    ]));
    let (a, b) = (&lights[0]["direction"], &rot["lights"][0]["direction"]);
    let (x, z) = (a[0].as_f64().unwrap(), a[2].as_f64().unwrap());
    assert!((b[0].as_f64().unwrap() - z).abs() < 1e-9 && (b[2].as_f64().unwrap() + x).abs() < 1e-9);
    // --target-error: 2% is met at order 2 only with extraction on this map.
    let t = json(&glint(&["sh", m, "--target-error", "2%", "-q"]));
    assert_eq!(t["chosen"]["extract_lights"], true);
    assert_eq!(t["chosen"]["met"], true);
    assert!(t["chosen"]["order"].as_u64().unwrap() <= 2);
    assert!(t["report"]["mean_rel_error"].as_f64().unwrap() <= 0.02);
    for bad in [["--extract-lights", "nine"], ["--target-error", "-1"]] {
        let o = glint(&["sh", m, bad[0], bad[1], "-q"]);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
    }
}

/// `glint bake --extract-lights` writes lights.json beside the bundle (the bundle's SH is
/// the residual's).
#[test]
fn bake_extract_lights_writes_lights_json() {
    let Some(map) = shared_file("data/hdr/royal_esplanade_1k.hdr") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let o = glint(&[
        "bake",
        map.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--size",
        "16",
        "--samples",
        "16",
        "--lut-size",
        "16",
        "--extract-lights",
        "2",
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let l: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("lights.json")).unwrap()).unwrap();
    assert_eq!(l["lights"].as_array().unwrap().len(), 2);
    assert_eq!(l["count"], "2");
    assert!(l["extracted_fraction"].as_f64().unwrap() > 0.3);
}

/// The resource limits (docs/robustness.md, "Limits"): checked before allocating, each
/// named in its error with the flag that raises it; the flags lower and raise them, and
/// refuse values beyond what the code is built for.
#[test]
fn limits_are_checked_before_allocating_and_flags_move_them() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let map = bundled_map();
    let map = map.to_str().unwrap();
    // Decoded maps: --max-side lowered refuses the 1024×512 map, naming both flags.
    expect_failure(
        &["sh", map, "--max-side", "512"],
        "venice_sunset_1k.hdr",
        "--max-side and --max-texels raise it",
    );
    expect_failure(
        &["sh", map, "--max-texels", "100000"],
        "venice_sunset_1k.hdr",
        "exceeds the limit",
    );
    // A 40000×2 PFM (a side beyond the default 32768): refused by default; with the side
    // raised it decodes and fails later, on its aspect ratio.
    let mut pfm = b"PF\n40000 2\n-1.0\n".to_vec();
    pfm.extend(std::iter::repeat_n(0u8, 40000 * 2 * 12));
    let wide = write(d, "wide.pfm", &pfm);
    let wide = wide.to_str().unwrap();
    expect_failure(&["sh", wide], "wide.pfm", "exceeds the limit");
    expect_failure(&["sh", wide, "--max-side", "40000"], "wide.pfm", "aspect");
    // Converted outputs count texels: 6 faces of 8192² exceed 2²⁷.
    let o = glint(&[
        "convert",
        map,
        d.join("big.exr").to_str().unwrap(),
        "--layout",
        "cross-horizontal",
        "--size",
        "8192",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--max-texels raises it"), "{err}");
    assert!(!d.join("big.exr").exists());
    // Render and trace sizes.
    let wide = |extra: &[&str]| {
        let out = d.join("wide.exr");
        let mut args = vec![
            "trace",
            "--scene",
            "paper-glass",
            "--size",
            "20000x8",
            "--spp",
            "1",
            "-q",
        ];
        args.extend(extra);
        args.extend(["-o", out.to_str().unwrap()]);
        glint(&args)
    };
    let o = wide(&[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--max-image-side raises it"), "{err}");
    let o = wide(&["--max-image-side", "20000"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Scene-file spp.
    let scene = serde_json::json!({
        "name": "t", "env": map, "object": {"type": "sphere", "center": [0, 0, 0], "radius": 1},
        "material": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
        "camera": {"type": "orthographic", "origin": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "half_width": 1.1},
        "width": 2, "height": 2, "spp": 2_000_000
    });
    let scene_path = write(d, "scene.json", &serde_json::to_vec(&scene).unwrap());
    let trace = |extra: &[&str]| {
        let mut args = vec![
            "trace",
            "--scene",
            scene_path.to_str().unwrap(),
            "--spp",
            "1",
            "-q",
            "-o",
        ];
        let out = d.join("s.exr");
        let out = out.to_str().unwrap().to_string();
        args.push(&out);
        args.extend(extra);
        glint(&args)
    };
    let o = trace(&[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("spp") && err.contains("1048576"), "{err}");
    assert!(trace(&["--max-spp", "2000000"]).status.success());
    // Beyond the ceiling, and zero.
    for (flag, v) in [
        ("--max-texels", "0"),
        ("--max-side", "70000"),
        ("--max-spp", "99999999999"),
    ] {
        let o = glint(&["sh", map, flag, v]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(err.contains(flag) && err.contains("out of range"), "{err}");
    }
}

/// Non-manifold meshes (an edge shared by three triangles, a vertex joining two
/// surfaces) and open meshes are valid input: nothing in glint assumes a closed
/// 2-manifold; `glint prt` bakes them and writes a readable file.
#[test]
fn non_manifold_meshes_are_baked() {
    let dir = tempfile::tempdir().unwrap();
    let obj = write(
        dir.path(),
        "fan.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 1 1 1\nv 2 2 2\nv 2 3 2\n\
          f 1 2 3\nf 1 2 4\nf 1 2 5\nf 5 6 7\n",
    );
    let out = dir.path().join("fan.prt");
    let o = glint(&[
        "prt",
        obj.to_str().unwrap(),
        "--rays",
        "16",
        "-q",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = glint_scene::prt::decode(&out, &std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(t.vertices, 7);
    assert!(t.data.iter().all(|v| v.is_finite()));
}

/// Outputs that cannot be written (a folder below a regular file): one line naming the
/// file, exit 2, nothing written, for every command that writes a file.
#[test]
fn unwritable_outputs_are_one_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "file", b"");
    let map = bundled_map();
    let map = map.to_str().unwrap();
    let at = |name: &str| file.join(name).to_str().unwrap().to_string();
    let (sh, conv, prt, trace, render) = (
        at("sh.json"),
        at("c.exr"),
        at("t.prt"),
        at("t.exr"),
        at("r.png"),
    );
    let mut runs: Vec<Vec<&str>> = vec![
        vec!["sh", map, "-q", "-o", &sh],
        vec![
            "convert",
            map,
            &conv,
            "--layout",
            "cross-horizontal",
            "--size",
            "16",
        ],
        vec![
            "prt",
            "teapot",
            "--teapot-tess",
            "2",
            "--rays",
            "4",
            "-q",
            "-o",
            &prt,
        ],
        vec![
            "trace",
            "--scene",
            "paper-glass",
            "--size",
            "8x8",
            "--spp",
            "1",
            "-q",
            "-o",
            &trace,
        ],
    ];
    if common::renders(dir.path()) {
        runs.push(common::tiny_render_args(&render));
    }
    for args in runs {
        let o = glint(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
        assert_eq!(lines.len(), 1, "{args:?}: {err}");
        assert!(
            lines[0].contains("Not a directory") && lines[0].contains("file/"),
            "{err}"
        );
    }
    assert_eq!(std::fs::read(&file).unwrap(), b"");
}
