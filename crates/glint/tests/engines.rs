//! glint's engine exports checked with the engines' own code, in node: three.js (its
//! HDRLoader/EXRLoader decode the map, SphericalHarmonics3 projects it in three.js's frame
//! and evaluates glint's `--format three` coefficients; ObjectLoader loads the
//! `--target three` LightProbe), ktx-parse (every KTX2 file of every target) and Filament's
//! WebAssembly build (its KTX1 reader, createIblFromKtx1 and SH light estimate on the
//! `--target filament` files), and the Khronos glTF Sample Viewer (its KtxDecoder through
//! libktx, its default environment rotation, on the `--target khronos` files).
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
        && engines_dir().join("node_modules/ktx-parse").is_dir()
        && engines_dir().join("node_modules/filament").is_dir()
        && engines_dir()
            .join("node_modules/@khronosgroup/gltf-viewer")
            .is_dir();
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

/// `glint bake MAP -o DIR --target TARGET ARGS… -q`.
fn bake_with(map: &Path, dir: &Path, target: &str, args: &[&str]) -> std::process::Output {
    let mut a = vec![
        "bake",
        map.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
        "--target",
        target,
        "-q",
    ];
    a.extend(args);
    glint(&a)
}

fn bake(map: &Path, dir: &Path, target: &str, format: &str) {
    bake_sized(map, dir, target, format, "32");
}

fn bake_sized(map: &Path, dir: &Path, target: &str, format: &str, size: &str) {
    let out = bake_with(
        map,
        dir,
        target,
        &[
            "--format",
            format,
            "--size",
            size,
            "--samples",
            "32",
            "--lut-size",
            "16",
            "--irradiance-size",
            "8",
        ],
    );
    assert!(
        out.status.success(),
        "bake --target {target}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn every_ktx2_file_of_every_target_passes_ktx_parse() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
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
            &["rgba16f", "rgb9e5", "rgba32f", "r11g11b10f"],
            &[
                ("specular.ktx2", 6, 4),
                ("irradiance.ktx2", 6, 1),
                ("dfg.ktx2", 1, 1),
            ],
        ),
        (
            "bevy",
            &["rgba16f", "rgb9e5", "r11g11b10f"],
            &[("specular.ktx2", 6, 2), ("diffuse.ktx2", 6, 1)],
        ),
        (
            "khronos",
            &["rgba16f", "rgb9e5", "rgba32f", "r11g11b10f"],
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
                    (_, "r11g11b10f") => 122,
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
    if glint_core::testing::skip_slow_tests() {
        return;
    }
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

/// glint's lat-long direction of (u, v) (docs/conventions.md), written out here.
fn latlong_direction(u: f64, v: f64) -> [f64; 3] {
    let (phi, theta) = (2.0 * std::f64::consts::PI * u, std::f64::consts::PI * v);
    [
        phi.sin() * theta.sin(),
        theta.cos(),
        -phi.cos() * theta.sin(),
    ]
}

/// The disc test map: where it is and its analytic order-2 SH irradiance.
struct DiscMap {
    u: f64,
    v: f64,
    sh_irradiance: f64,
}

/// Writes a black 512×256 PFM holding one disc of radiance 1000 and radius 2°, centred on
/// a texel centre, to `path`.
fn disc_map(path: &Path) -> DiscMap {
    use std::f64::consts::PI;
    // A black 512×256 map with one disc of radiance 1000 and radius 2°, centred on a
    // texel centre.
    let (w, h) = (512usize, 256usize);
    let (i0, j0) = (153usize, 89usize);
    let (u0, v0) = ((i0 as f64 + 0.5) / w as f64, (j0 as f64 + 0.5) / h as f64);
    let centre = latlong_direction(u0, v0);
    let radiance = 1000.0;
    let cos_radius = 2f64.to_radians().cos();
    let mut img = glint_core::RgbImage::new(w, h);
    // The order-2 SH irradiance at the normal facing the disc, Σ L ΔΩ Σ_l A_l (2l+1)/(4π)
    // P_l(cos γ): what Filament's getColorEstimate reconstructs (π Σ Ld_i Le_i). ΔΩ of a
    // lat-long texel is (2π/W)(cos θ_j − cos θ_j+1).
    let mut sh_irradiance = 0.0;
    for j in 0..h {
        let d_omega = 2.0 * PI / w as f64
            * ((PI * j as f64 / h as f64).cos() - (PI * (j + 1) as f64 / h as f64).cos());
        for i in 0..w {
            let d = latlong_direction((i as f64 + 0.5) / w as f64, (j as f64 + 0.5) / h as f64);
            let t = d[0] * centre[0] + d[1] * centre[1] + d[2] * centre[2];
            if t >= cos_radius {
                img.pixels[j * w + i] = [radiance as f32; 3];
                let p2 = 0.5 * (3.0 * t * t - 1.0);
                let lobe = (PI + (2.0 * PI / 3.0) * 3.0 * t + (PI / 4.0) * 5.0 * p2) / (4.0 * PI);
                sh_irradiance += radiance * d_omega * lobe;
            }
        }
    }
    std::fs::write(path, glint_core::encode::encode_pfm(&img)).unwrap();
    DiscMap {
        u: u0,
        v: v0,
        sh_irradiance,
    }
}

#[test]
fn filament_target_passes_filaments_own_loader_and_light_estimate() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    if !node_ready() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let map = tmp.path().join("disc.pfm");
    let disc = disc_map(&map);
    let (u0, v0, sh_irradiance) = (disc.u, disc.v, disc.sh_irradiance);
    let reference = tmp.path().join("glint");
    bake_sized(&map, &reference, "glint", "rgba32f", "64");
    let mut bundles = vec![];
    for format in ["r11g11b10f", "rgba32f"] {
        let dir = tmp.path().join(format!("filament-{format}"));
        bake_sized(&map, &dir, "filament", format, "64");
        // 64² down to Filament's 16² last level: 3 levels.
        bundles.push(serde_json::json!({ "dir": dir, "format": format, "size": 64, "levels": 3 }));
    }
    // `glint sh --format filament` writes the same coefficients as the bundle's sh.txt,
    // which Filament's code reads below.
    let sh_out = glint(&["sh", map.to_str().unwrap(), "--format", "filament", "-q"]);
    assert!(sh_out.status.success());
    assert_eq!(
        String::from_utf8_lossy(&sh_out.stdout),
        std::fs::read_to_string(tmp.path().join("filament-rgba32f/sh.txt")).unwrap()
    );
    // The default format is cmgen's.
    let default_dir = tmp.path().join("filament-default");
    let out = bake_with(
        &map,
        &default_dir,
        "filament",
        &["--size", "16", "--samples", "8"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bake_json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(default_dir.join("bake.json")).unwrap()).unwrap();
    assert_eq!(bake_json["parameters"]["format"], "r11g11b10f");
    assert_eq!(bake_json["roughness_ladder"], "filament-quadratic");
    // rgb9e5 has no pixel type in Filament's KTX1 reader, and filament.js warns about
    // RGB16F IBLs: both refused, nothing written.
    for (format, why) in [
        ("rgb9e5", "toPixelDataType"),
        ("rgba16f", "createIblFromKtx1"),
    ] {
        let refused = tmp.path().join(format!("refused-{format}"));
        let out = bake_with(&map, &refused, "filament", &["--format", format]);
        assert_eq!(out.status.code(), Some(2), "{format}");
        assert!(
            String::from_utf8_lossy(&out.stderr).contains(why),
            "{format}"
        );
        assert!(!refused.exists());
    }
    let spec = serde_json::json!({
        "map": { "u": u0, "v": v0, "sh_irradiance": sh_irradiance },
        "reference": reference,
        "bundles": bundles,
    });
    let spec_path = tmp.path().join("filament.json");
    std::fs::write(&spec_path, serde_json::to_vec(&spec).unwrap()).unwrap();
    let (ok, text) = node("filament_check.mjs", &[&spec_path]);
    eprintln!("{text}");
    assert!(
        ok,
        "Filament's code disagrees with glint's filament bundle:\n{text}"
    );
    assert_eq!(text.matches("\"ok\":true").count(), 2);
}

#[test]
fn khronos_target_loads_in_the_sample_viewer_in_its_frame() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    if !node_ready() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let map = tmp.path().join("disc.pfm");
    let disc = disc_map(&map);
    let mut bundles = vec![];
    for format in ["rgba16f", "rgb9e5", "rgba32f", "r11g11b10f"] {
        let dir = tmp.path().join(format!("khronos-{format}"));
        let out = bake_with(
            &map,
            &dir,
            "khronos",
            &[
                "--format",
                format,
                "--size",
                "64",
                "--samples",
                "32",
                "--lut-size",
                "16",
                "--irradiance-size",
                "32",
            ],
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // 64² down to the 16² last level: 3 levels.
        bundles.push(serde_json::json!({
            "dir": dir, "format": format, "size": 64, "levels": 3, "irradiance_size": 32,
            "lut_size": 16,
        }));
    }
    let spec = serde_json::json!({ "map": { "u": disc.u, "v": disc.v }, "bundles": bundles });
    let spec_path = tmp.path().join("khronos.json");
    std::fs::write(&spec_path, serde_json::to_vec(&spec).unwrap()).unwrap();
    let (ok, text) = node("khronos_check.mjs", &[&spec_path]);
    eprintln!("{text}");
    assert!(
        ok,
        "the Sample Viewer's code disagrees with glint's khronos bundle:\n{text}"
    );
    assert_eq!(text.matches("\"ok\":true").count(), 4);
}
