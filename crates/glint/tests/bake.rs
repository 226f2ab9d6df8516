//! `glint bake` end to end: the bundle's files, read back by the independent `ktx2` crate.

mod common;
use common::glint;

use glint_core::testing::{repo_dir, shared_dir};
use std::path::Path;

/// Checks one bundle directory; `size` is the specular level-0 edge.
fn check_bundle(dir: &Path, size: u32, format_vk: u32) {
    let spec = std::fs::read(dir.join("specular.ktx2")).unwrap();
    let r = ktx2::Reader::new(&spec[..]).expect("specular.ktx2 parses");
    let h = r.header();
    assert_eq!(
        (h.pixel_width, h.pixel_height, h.face_count),
        (size, size, 6)
    );
    // The texel-matched ladder's chain: level 0 down to 4×4 faces.
    let last = size.min(4);
    assert_eq!(
        h.level_count,
        (u32::BITS - size.leading_zeros()) - (u32::BITS - last.leading_zeros()) + 1,
        "every mip down to {last}×{last}"
    );
    assert_eq!(h.format.map(|f| f.value()), Some(format_vk));
    let kv: Vec<(String, Vec<u8>)> = r
        .key_value_data()
        .map(|(k, v)| (k.to_string(), v.to_vec()))
        .collect();
    let rough = kv
        .iter()
        .find(|(k, _)| k == "glint.roughness")
        .expect("roughness metadata");
    let rough: Vec<f64> = serde_json::from_slice(rough.1.strip_suffix(&[0]).unwrap()).unwrap();
    assert_eq!(rough.len() as u32, h.level_count);
    assert_eq!(rough[0], 0.0);
    if rough.len() > 1 {
        assert_eq!(*rough.last().unwrap(), 1.0);
        // Doubling per level above the mirror one.
        for k in 2..rough.len() {
            assert!((rough[k] / rough[k - 1] - 2.0).abs() < 1e-12, "{rough:?}");
        }
    }
    let irr = std::fs::read(dir.join("irradiance.ktx2")).unwrap();
    let ri = ktx2::Reader::new(&irr[..]).expect("irradiance.ktx2 parses");
    assert_eq!((ri.header().face_count, ri.header().level_count), (6, 1));
    let dfg = std::fs::read(dir.join("dfg.ktx2")).unwrap();
    let rd = ktx2::Reader::new(&dfg[..]).expect("dfg.ktx2 parses");
    assert_eq!(
        rd.header().format.map(|f| f.value()),
        Some(109),
        "DFG stored as 32-bit float"
    );
    assert_eq!(rd.header().face_count, 1);
    let exr = glint_core::decode::load(&dir.join("dfg.exr"))
        .unwrap()
        .image;
    assert_eq!(exr.width as u32, rd.header().pixel_width);
    // dfg.exr and dfg.ktx2 hold the same numbers.
    let level = rd.levels().next().unwrap();
    for (i, p) in exr.pixels.iter().enumerate() {
        for c in 0..3 {
            let o = i * 16 + 4 * c;
            assert_eq!(
                f32::from_le_bytes(level.data[o..o + 4].try_into().unwrap()),
                p[c]
            );
        }
    }
    let bake: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("bake.json")).unwrap()).unwrap();
    assert_eq!(
        bake["roughness_per_mip"].as_array().unwrap().len() as u32,
        h.level_count
    );
    for k in [
        "sh_ms",
        "irradiance_ms",
        "specular_ms",
        "dfg_ms",
        "total_ms",
    ] {
        assert!(bake["timings"][k].as_f64().unwrap() >= 0.0, "timing {k}");
    }
    assert_eq!(bake["sh_report"]["normals"], 2000);
    let sh: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("sh.json")).unwrap()).unwrap();
    assert_eq!(sh["coefficients"].as_array().unwrap().len(), 9);
    // No temporary files left behind.
    for e in std::fs::read_dir(dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!name.ends_with(".tmp"), "temporary file {name} left");
    }
}

#[test]
fn bake_writes_a_bundle_the_ktx2_crate_reads() {
    let dir = tempfile::tempdir().unwrap();
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    for (format, vk) in [("rgba16f", 97), ("rgb9e5", 123), ("rgba32f", 109)] {
        let out = dir.path().join(format);
        let o = glint(&[
            "bake",
            map.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--size",
            "32",
            "--samples",
            "64",
            "--lut-size",
            "16",
            "--format",
            format,
            "--previews",
            "-q",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        check_bundle(&out, 32, vk);
        assert!(
            out.join("preview_specular_0.exr").exists()
                && out.join("preview_irradiance.exr").exists()
        );
    }
    let ggx = dir.path().join("ggx");
    let o = glint(&[
        "bake",
        map.to_str().unwrap(),
        "-o",
        ggx.to_str().unwrap(),
        "--size",
        "16",
        "--samples",
        "32",
        "--lut-size",
        "8",
        "--model",
        "ggx",
        "-q",
    ]);
    assert!(o.status.success());
    check_bundle(&ggx, 16, 97);
}

#[test]
fn bake_runs_on_every_shared_map() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let Some(shared) = shared_dir() else {
        let _ = glint_core::testing::shared_file("data/hdr");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let mut n = 0;
    for sub in ["data/hdr", "data/hdr/dwab"] {
        for e in std::fs::read_dir(shared.join(sub)).unwrap() {
            let p = e.unwrap().path();
            if !p.is_file() {
                continue;
            }
            let out = dir.path().join(p.file_stem().unwrap());
            let o = glint(&[
                "bake",
                p.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "--size",
                "16",
                "--samples",
                "32",
                "--lut-size",
                "8",
                "-q",
            ]);
            assert!(
                o.status.success(),
                "{}: {}",
                p.display(),
                String::from_utf8_lossy(&o.stderr)
            );
            check_bundle(&out, 16, 97);
            n += 1;
        }
    }
    assert!(n >= 12, "baked {n} maps");
}

#[test]
fn bake_bad_input_is_refused_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    let m = map.to_str().unwrap();
    let out = dir.path().join("b");
    let o_s = out.to_str().unwrap();
    for (args, needle) in [
        (vec!["--size", "0"], "zero-size"),
        (vec!["--size", "100"], "power of two"),
        (vec!["--samples", "0"], "--samples"),
        (vec!["--lut-size", "1"], "--lut-size"),
        (vec!["--irradiance-size", "0"], "--irradiance-size"),
    ] {
        let mut a = vec!["bake", m, "-o", o_s];
        a.extend(args);
        let o = glint(&a);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle) && err.lines().count() == 1, "{err}");
        assert!(!out.exists(), "nothing written on a refused bake");
    }
    // An output "directory" below a regular file cannot be created.
    let file = dir.path().join("file.txt");
    std::fs::write(&file, b"x").unwrap();
    let bad = file.join("bundle");
    let o = glint(&[
        "bake",
        m,
        "-o",
        bad.to_str().unwrap(),
        "--size",
        "8",
        "--samples",
        "8",
        "--lut-size",
        "4",
        "-q",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bundle") && err.contains("output directory"),
        "{err}"
    );
}

/// Small, fast bake settings.
const FAST: [&str; 7] = ["--size", "16", "--samples", "16", "--lut-size", "8", "-q"];

#[test]
fn batch_bake_writes_one_bundle_per_map_and_reports_failures() {
    let Some(shared) = shared_dir() else {
        let _ = glint_core::testing::shared_file("data/hdr");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let hdr = shared.join("data/hdr");
    let missing = dir.path().join("missing.hdr");
    let mut args = vec![
        "bake",
        hdr.to_str().unwrap(),
        missing.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--json",
    ];
    args.extend(FAST);
    let o = glint(&args);
    // One map failed: non-zero exit, the others baked, the failure named in the summary.
    assert_eq!(o.status.code(), Some(2));
    let reports: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let reports = reports.as_array().unwrap();
    let maps: Vec<_> = std::fs::read_dir(&hdr)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    assert_eq!(reports.len(), maps.len() + 1);
    for r in reports {
        let input = r["input"].as_str().unwrap();
        if input.ends_with("missing.hdr") {
            assert!(r["error"].as_str().unwrap().contains("missing.hdr"), "{r}");
        } else {
            assert!(r["error"].is_null(), "{r}");
            let folder = Path::new(r["output"].as_str().unwrap());
            check_bundle(folder, 16, 97);
        }
    }
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("1 of") && err.contains("failed"), "{err}");
    // No temporary folders are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// The bake arguments of `map` into `out` with [`FAST`] settings.
fn fast_bake(map: &Path, out: &Path) -> Vec<String> {
    let mut args: Vec<String> = ["bake", map.to_str().unwrap(), "-o", out.to_str().unwrap()]
        .map(String::from)
        .to_vec();
    args.extend(FAST.map(String::from));
    args
}

/// A bundle of the bundled map in a fresh folder: (the folder's parent, the map, the
/// bundle, its specular.ktx2 bytes).
fn bundle_baked_once() -> (
    tempfile::TempDir,
    std::path::PathBuf,
    std::path::PathBuf,
    Vec<u8>,
) {
    let dir = tempfile::tempdir().unwrap();
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    let out = dir.path().join("bundle");
    let args = fast_bake(&map, &out);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    assert!(glint(&args).status.success());
    let before = std::fs::read(out.join("specular.ktx2")).unwrap();
    (dir, map, out, before)
}

/// Ctrl-C (SIGINT) during a bake: exit status 130, one line, the previous bundle
/// byte-identical and nothing else beside it (no temporary folder: the handler removes
/// those of writes in flight).
#[test]
fn ctrl_c_during_a_bake_exits_130_and_leaves_the_previous_bundle() {
    let (dir, map, out, before) = bundle_baked_once();
    for wait_ms in [300u64, 1500] {
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_glint"))
            .args(["bake", map.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .args(["--size", "512", "--samples", "4096", "-q"])
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(wait_ms));
        let sent = std::process::Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let done = child.wait_with_output().unwrap();
        assert_eq!(done.status.code(), Some(130), "after {wait_ms} ms");
        let err = String::from_utf8_lossy(&done.stderr);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("error: interrupted"), "{err}");
        assert_eq!(std::fs::read(out.join("specular.ktx2")).unwrap(), before);
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["bundle".to_string()], "{names:?}");
    }
}

#[test]
fn a_failed_bake_leaves_the_previous_bundle_intact() {
    let (dir, map, out, before) = bundle_baked_once();
    // A truncated map: the bake fails after the output folder was named.
    let bad = dir.path().join("bad.hdr");
    std::fs::write(&bad, &std::fs::read(&map).unwrap()[..4000]).unwrap();
    let args = fast_bake(&bad, &out);
    let o = glint(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(std::fs::read(out.join("specular.ktx2")).unwrap(), before);
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert!(names.iter().all(|n| !n.starts_with('.')), "{names:?}");
}

#[test]
fn engine_targets_write_their_files_and_refuse_what_the_engine_cannot_read() {
    let dir = tempfile::tempdir().unwrap();
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    for (target, files) in [
        ("bevy", vec!["specular.ktx2", "diffuse.ktx2", "bake.json"]),
        (
            "khronos",
            vec!["ggx.ktx2", "lambertian.ktx2", "ggx_lut.ktx2", "bake.json"],
        ),
        (
            "filament",
            vec!["ibl.ktx", "skybox.ktx", "sh.txt", "bake.json"],
        ),
        ("three", vec!["lightprobe.json", "bake.json"]),
    ] {
        let out = dir.path().join(target);
        let mut args = vec![
            "bake",
            map.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--target",
            target,
        ];
        args.extend(FAST);
        let o = glint(&args);
        assert!(
            o.status.success(),
            "{target}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        for f in &files {
            assert!(out.join(f).is_file(), "{target}: {f}");
        }
        let bake: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("bake.json")).unwrap()).unwrap();
        assert_eq!(bake["target"], target);
        if target == "filament" {
            assert_eq!(bake["roughness_ladder"], "filament-quadratic");
            assert_eq!(bake["parameters"]["format"], "r11g11b10f");
        } else if target != "three" {
            assert_eq!(bake["roughness_ladder"], "perceptual-linear");
            assert_eq!(bake["parameters"]["model"], "ggx");
            // 16² level 0 down to the 16² last level: one level; the ladder is then [0].
            assert_eq!(bake["specular_levels"], 1);
        }
    }
    for (args, needle) in [
        (
            vec!["--target", "bevy", "--format", "rgba32f"],
            "float32-filterable",
        ),
        (vec!["--target", "bevy", "--model", "beckmann"], "GGX"),
        (vec!["--target", "khronos", "--model", "beckmann"], "GGX"),
        (vec!["--target", "filament", "--model", "beckmann"], "GGX"),
        (
            vec!["--target", "filament", "--format", "rgb9e5"],
            "toPixelDataType",
        ),
    ] {
        let out = dir.path().join("refused");
        let mut a = vec!["bake", map.to_str().unwrap(), "-o", out.to_str().unwrap()];
        a.extend(args);
        let o = glint(&a);
        assert_eq!(o.status.code(), Some(2));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle) && err.lines().count() == 1, "{err}");
        assert!(!out.exists());
    }
}

#[test]
fn a_killed_bake_leaves_the_previous_bundle_intact() {
    let (dir, map, out, before) = bundle_baked_once();
    let args = fast_bake(&map, &out);
    // A slow bake of the same folder, killed mid-bake.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_glint"))
        .args(["bake", map.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(["--size", "512", "--samples", "4096", "-q"])
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(std::fs::read(out.join("specular.ktx2")).unwrap(), before);
    // What a bake killed while writing leaves: its temporary folder, partly written. The
    // next bake of the folder removes it.
    let stale = dir.path().join(".bundle.tmp-999999");
    std::fs::create_dir(&stale).unwrap();
    std::fs::write(stale.join("specular.ktx2"), b"partial").unwrap();
    assert!(glint(&args.iter().map(String::as_str).collect::<Vec<_>>())
        .status
        .success());
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, vec!["bundle".to_string()], "{names:?}");
}
