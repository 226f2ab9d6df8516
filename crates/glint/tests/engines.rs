//! glint's engine exports checked with the engines' own code, in node: three.js (its
//! HDRLoader/EXRLoader decode the map, SphericalHarmonics3 projects it in three.js's frame
//! and evaluates glint's `--format three` coefficients; ObjectLoader loads the
//! `--target three` LightProbe) and ktx-parse (every KTX2 file of every target).
//! Needs node and tests/engines/node_modules (scripts/test.sh installs both); skips with a
//! message without them, except under CI=true, where it fails.

mod common;
use common::{ci, glint};
use glint_core::testing::{repo_dir, shared_file};
use std::path::{Path, PathBuf};
use std::process::Command;

fn engines_dir() -> PathBuf {
    repo_dir().join("tests/engines")
}

/// True when node and the npm packages are there.
fn node_ready() -> bool {
    let node = Command::new("node").arg("--version").output();
    let modules = engines_dir().join("node_modules/three").is_dir()
        && engines_dir().join("node_modules/ktx-parse").is_dir();
    if node.is_ok_and(|o| o.status.success()) && modules {
        return true;
    }
    assert!(
        !ci(),
        "CI=true and node or tests/engines/node_modules is missing (npm ci --prefix tests/engines)"
    );
    eprintln!(
        "skipping: node or tests/engines/node_modules missing (npm ci --prefix tests/engines)"
    );
    false
}

fn node(script: &str, args: &[&Path]) -> (bool, String) {
    let out = Command::new("node")
        .arg(engines_dir().join(script))
        .args(args)
        .output()
        .expect("run node");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

fn bake(map: &Path, dir: &Path, target: &str, format: &str) {
    let out = glint(&[
        "bake",
        map.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
        "--target",
        target,
        "--format",
        format,
        "--size",
        "32",
        "--samples",
        "32",
        "--lut-size",
        "16",
        "--irradiance-size",
        "8",
        "-q",
    ]);
    assert!(
        out.status.success(),
        "bake --target {target}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_ktx2_file_of_every_target_passes_ktx_parse() {
    if !node_ready() {
        return;
    }
    let map = repo_dir().join("assets/venice_sunset_1k.hdr");
    let tmp = tempfile::tempdir().unwrap();
    let mut spec = vec![];
    // (target, formats, [(file, faces, levels)]); 32² level 0: glint's chain stops at 4²
    // (4 levels), the engine targets at 16² (2 levels).
    /// (file, faces, levels)
    type Files = &'static [(&'static str, u32, u32)];
    let targets: [(&str, &[&str], Files); 3] = [
        (
            "glint",
            &["rgba16f", "rgb9e5", "rgba32f"],
            &[
                ("specular.ktx2", 6, 4),
                ("irradiance.ktx2", 6, 1),
                ("dfg.ktx2", 1, 1),
            ],
        ),
        (
            "bevy",
            &["rgba16f", "rgb9e5"],
            &[("specular.ktx2", 6, 2), ("diffuse.ktx2", 6, 1)],
        ),
        (
            "khronos",
            &["rgba16f", "rgb9e5", "rgba32f"],
            &[
                ("ggx.ktx2", 6, 2),
                ("lambertian.ktx2", 6, 1),
                ("ggx_lut.ktx2", 1, 1),
            ],
        ),
    ];
    for (target, formats, files) in targets {
        for format in formats {
            let dir = tmp.path().join(format!("{target}-{format}"));
            bake(&map, &dir, target, format);
            for (file, faces, levels) in files {
                let vk = match (*file, *format) {
                    ("dfg.ktx2", _) => 109,
                    ("ggx_lut.ktx2", _) => 97,
                    (_, "rgba16f") => 97,
                    (_, "rgb9e5") => 123,
                    _ => 109,
                };
                let width = match *file {
                    "irradiance.ktx2" | "diffuse.ktx2" | "lambertian.ktx2" => 8,
                    _ => 32,
                };
                let width = if matches!(*file, "dfg.ktx2" | "ggx_lut.ktx2") {
                    16
                } else {
                    width
                };
                spec.push(serde_json::json!({
                    "path": dir.join(file), "vk_format": vk, "faces": faces,
                    "levels": levels, "width": width,
                }));
            }
        }
    }
    let spec_path = tmp.path().join("spec.json");
    std::fs::write(&spec_path, serde_json::to_vec(&spec).unwrap()).unwrap();
    let (ok, text) = node("ktx_check.mjs", &[&spec_path]);
    eprintln!("{text}");
    assert!(ok, "ktx-parse rejects glint's files:\n{text}");
    assert_eq!(text.matches("\"ok\":true").count(), spec.len());
}

#[test]
fn three_js_exports_agree_with_three_js_own_projection() {
    if !node_ready() {
        return;
    }
    let mut maps = vec![repo_dir().join("assets/venice_sunset_1k.hdr")];
    for rel in [
        "data/hdr/polyhaven_studio.hdr",
        "data/hdr/moonless_golf_1k.hdr",
        "data/derived/royal_esplanade_1k_zip.exr",
    ] {
        match shared_file(rel) {
            Some(p) => maps.push(p),
            None => return,
        }
    }
    let tmp = tempfile::tempdir().unwrap();
    for (i, map) in maps.iter().enumerate() {
        let out = glint(&["sh", map.to_str().unwrap(), "--format", "three"]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let sh = tmp.path().join(format!("three{i}.json"));
        std::fs::write(&sh, &out.stdout).unwrap();
        let probe_dir = tmp.path().join(format!("probe{i}"));
        bake(map, &probe_dir, "three", "rgba16f");
        let probe = probe_dir.join("lightprobe.json");
        let (ok, text) = node("three_sh.mjs", &[map, &sh, &probe]);
        eprintln!("{text}");
        assert!(ok, "three.js disagrees for {}:\n{text}", map.display());
    }
}
