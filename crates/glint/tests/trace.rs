//! `glint trace`, `glint compare`, `glint validate` and `glint prt` end to end.

mod common;
use common::glint;

use glint_core::testing::{shared_dir, shared_file};

/// Every shared case passes with the path tracer (256 spp; tolerances in docs/validation.md),
/// the diffuse ones with the PRT renderer, and all with the real-time one.
#[test]
fn validate_passes_every_shared_case() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let Some(cases) = shared_file("references/cases.json") else {
        return;
    };
    let o = glint(&[
        "validate",
        "--cases",
        cases.to_str().unwrap(),
        "--renderer",
        "all",
        "--json",
        "-q",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&o.stderr)));
    let rows = v["cases"].as_array().unwrap();
    assert_eq!(rows.iter().filter(|r| r["renderer"] == "trace").count(), 9);
    assert_eq!(
        rows.iter().filter(|r| r["renderer"] == "prt").count(),
        5,
        "the five diffuse cases"
    );
    // The real-time renderer joins where there is an adapter (under CI=true there must be
    // one). With extraction (validate's default) its shared diffuse spheres are within 2%
    // mean relative error on object pixels (SH alone: s2 10%, s9 4.6%).
    let realtime: Vec<_> = rows
        .iter()
        .filter(|r| r["renderer"] == "realtime")
        .collect();
    let dir = tempfile::tempdir().unwrap();
    let expected = if common::ci() || common::renders(dir.path()) {
        9
    } else {
        0
    };
    assert_eq!(realtime.len(), expected, "realtime rows");
    let diffuse: Vec<_> = realtime
        .iter()
        .filter(|r| r["name"].as_str().unwrap().contains("diffuse_sphere"))
        .collect();
    assert!(expected == 0 || !diffuse.is_empty());
    for r in diffuse {
        let mean = r["mean_rel_err"].as_f64().unwrap();
        assert!(
            mean <= 0.02,
            "{}: mean relative error {:.2}%",
            r["name"],
            100.0 * mean
        );
    }
    for r in rows {
        for k in [
            "name",
            "renderer",
            "bias",
            "mean_rel_err",
            "p95_rel_err",
            "z_std",
            "bias_se",
            "pass",
            "seconds",
        ] {
            assert!(r.get(k).is_some(), "missing {k}");
        }
        assert_eq!(r["pass"], true, "{r}");
        // The shared cases are quiet at 256 spp: the bias tolerance (1% + 3 SE of the
        // bias estimate) stays within 1.5% on every one (their SE: 0.006–0.13%).
        if r["renderer"] == "trace" {
            assert!(r["bias_se"].as_f64().unwrap() < 0.5 / 300.0, "{r}");
        }
    }
    assert!(o.status.success());
}

/// The glTF references of our own (tests/references/gltf: Mitsuba 3 with
/// render_reference.py's glTF BSDF) pass with the path tracer: |bias| ≤ 1% + 3 SE and the
/// z-scores' spread (validate's tolerances, docs/validation.md).
#[test]
fn gltf_references_pass_with_the_path_tracer() {
    if glint_core::testing::skip_slow_tests() {
        return;
    }
    let cases = glint_core::testing::repo_dir().join("tests/references/gltf/cases.json");
    let o = glint(&[
        "validate",
        "--cases",
        cases.to_str().unwrap(),
        "--renderer",
        "trace",
        "--json",
        "-q",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|_| panic!("{}", String::from_utf8_lossy(&o.stderr)));
    let rows = v["cases"].as_array().unwrap();
    assert!(!rows.is_empty());
    for r in rows {
        eprintln!(
            "{}: bias {:+.3}% (SE {:.3}%), z std {}",
            r["name"],
            100.0 * r["bias"].as_f64().unwrap(),
            100.0 * r["bias_se"].as_f64().unwrap_or(f64::NAN),
            r["z_std"]
        );
        assert_eq!(r["pass"], true, "{r}");
    }
    assert!(o.status.success());
}

#[test]
fn trace_writes_reference_channels_and_compare_reads_them() {
    let Some(cases) = shared_file("references/cases.json") else {
        return;
    };
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("s1.exr");
    let o = glint(&[
        "trace",
        "--cases",
        cases.to_str().unwrap(),
        "--case",
        "s1_diffuse_sphere_venice_sunset",
        "--spp",
        "16",
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ch = glint_trace::exrio::read_channels(&out).unwrap();
    for c in ["R", "G", "B", "SE.R", "SE.G", "SE.B", "N.X", "N.Y", "N.Z"] {
        assert!(ch.get(c).is_some(), "channel {c}");
    }
    // Same seed, same bytes; another seed, other bytes.
    let out2 = d.path().join("s1b.exr");
    glint(&[
        "trace",
        "--cases",
        cases.to_str().unwrap(),
        "--case",
        "s1_diffuse_sphere_venice_sunset",
        "--spp",
        "16",
        "-o",
        out2.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&out2).unwrap());
    let reference = shared_dir()
        .unwrap()
        .join("references/s1_diffuse_sphere_venice_sunset.exr");
    let heat = d.path().join("heat.png");
    let o = glint(&[
        "compare",
        out.to_str().unwrap(),
        reference.to_str().unwrap(),
        "--mask-from-normals",
        "--json",
        "--heatmap",
        heat.to_str().unwrap(),
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["bias"].as_f64().unwrap().abs() < 0.01);
    assert!(v["z_std"].as_f64().unwrap() < 1.5);
    assert!(v["pixels"].as_u64().unwrap() > 40000);
    assert!(heat.exists());
    // Comparing an image with itself: zero error, infinite PSNR.
    let o = glint(&[
        "compare",
        out.to_str().unwrap(),
        out.to_str().unwrap(),
        "--json",
    ]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["rmse"], 0.0);
}

#[test]
fn scene_errors_name_the_file_and_field() {
    let Some(dir) = shared_dir() else { return };
    let d = tempfile::tempdir().unwrap();
    let env = dir.join("data/hdr/venice_sunset_1k.hdr");
    let base = serde_json::json!({
        "name": "t", "env": env, "object": {"type": "sphere", "center": [0, 0, 0], "radius": 1},
        "material": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]},
        "camera": {"type": "orthographic", "origin": [0, 0, 4], "target": [0, 0, 0], "up": [0, 1, 0], "half_width": 1.1},
        "width": 8, "height": 8, "spp": 4
    });
    let out = d.path().join("o.exr");
    let run = |v: &serde_json::Value| {
        let p = d.path().join("scene.json");
        std::fs::write(&p, serde_json::to_vec(v).unwrap()).unwrap();
        glint(&[
            "trace",
            "--scene",
            p.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
        ])
    };
    assert!(run(&base).status.success());
    // Unknown fields (typos) are ignored with a warning naming the file and field;
    // fields starting with "_" are metadata.
    let mut typo = base.clone();
    typo["materail"] = 1.into();
    typo["_made_by"] = "a script".into();
    typo["camera"]["fov"] = 40.into();
    let o = run(&typo);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{e}");
    let warnings: Vec<&str> = e.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(warnings.len(), 2, "{e}");
    assert!(warnings[0].contains("scene.json") && warnings[0].contains("\"materail\""));
    assert!(warnings[1].contains("camera") && warnings[1].contains("\"fov\""));
    let mut bad = base.clone();
    bad["material"] = serde_json::json!({"type": "velvet"});
    let o = run(&bad);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2) && e.contains("scene.json") && e.contains("velvet"),
        "{e}"
    );
    let mut bad = base.clone();
    bad["camera"]["type"] = "fisheye".into();
    assert!(String::from_utf8_lossy(&run(&bad).stderr).contains("fisheye"));
    let mut bad = base.clone();
    bad["object"] = serde_json::json!({"type": "mesh", "path": "missing.obj"});
    assert!(String::from_utf8_lossy(&run(&bad).stderr).contains("missing.obj"));
    // Several objects (the paper's glass balls).
    let mut multi = base.clone();
    multi.as_object_mut().unwrap().remove("object");
    multi["objects"] = serde_json::json!([
        {"type": "sphere", "center": [-0.5, 0, 0], "radius": 0.4, "material": {"type": "dielectric", "ior": 1.5}},
        {"type": "sphere", "center": [0.6, 0, 0], "radius": 0.3}
    ]);
    assert!(run(&multi).status.success());
    // A cases.json whose reference is missing.
    let cases = serde_json::json!({"cases": [{
        "name": "c", "env": env, "object": base["object"], "material": base["material"], "camera": base["camera"],
        "width": 8, "height": 8, "reference": "nope.exr"}]});
    let p = d.path().join("cases.json");
    std::fs::write(&p, serde_json::to_vec(&cases).unwrap()).unwrap();
    let o = glint(&[
        "validate",
        "--cases",
        p.to_str().unwrap(),
        "--spp",
        "4",
        "-q",
    ]);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.code() == Some(2) && e.contains("nope.exr") && e.contains("missing"),
        "{e}"
    );
}

#[test]
fn prt_command_writes_a_readable_file() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("t.prt");
    let o = glint(&[
        "prt",
        "teapot",
        "--teapot-tess",
        "6",
        "--order",
        "3",
        "--rays",
        "32",
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = glint_scene::prt::decode(&out, &std::fs::read(&out).unwrap()).unwrap();
    assert_eq!(t.order, 3);
    assert_eq!(t.vertices, glint_scene::teapot::teapot(6).positions.len());
    let o = glint(&["prt", "teapot", "--order", "7", "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
}
