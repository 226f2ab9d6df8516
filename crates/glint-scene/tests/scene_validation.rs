//! Scene files are validated before anything renders: each bad value below is a one-line
//! error naming the file and the field (docs/scene-format.md, "Errors"), never a black
//! image or a panic.

use serde_json::{json, Value};
use std::path::PathBuf;

fn bundled_map() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/venice_sunset_1k.hdr")
        .to_string_lossy()
        .into_owned()
}

/// A valid scene: one diffuse sphere, a perspective camera.
fn good() -> Value {
    json!({
        "name": "t",
        "env": bundled_map(),
        "width": 32, "height": 24,
        "camera": {"type": "perspective", "fov_deg": 40.0,
                   "origin": [0.0, 0.0, 4.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0]},
        "object": {"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0},
        "material": {"type": "diffuse", "albedo": [0.8, 0.8, 0.8]}
    })
}

fn load(v: &Value) -> Result<glint_scene::Scene, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.json");
    std::fs::write(&path, serde_json::to_vec(v).unwrap()).unwrap();
    glint_scene::file::load_scene_file(&path).map_err(|e| e.to_string())
}

fn with(edit: impl Fn(&mut Value)) -> Value {
    let mut v = good();
    edit(&mut v);
    v
}

#[test]
fn the_valid_scene_loads() {
    let s = load(&good()).unwrap();
    assert_eq!(s.objects.len(), 1);
}

#[test]
fn bad_scenes_are_one_line_errors_naming_file_and_field() {
    let degenerate = {
        let dir = tempfile::tempdir().unwrap().keep();
        let p = dir.join("flat.obj");
        std::fs::write(&p, "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n").unwrap();
        p
    };
    let cases: Vec<(&str, Value, &str)> = vec![
        (
            "origin = target",
            with(|v| v["camera"]["target"] = json!([0.0, 0.0, 4.0])),
            "\"target\" equals \"origin\"",
        ),
        (
            "up parallel",
            with(|v| v["camera"]["up"] = json!([0.0, 0.0, 1.0])),
            "\"up\" is zero or parallel",
        ),
        (
            "up zero",
            with(|v| v["camera"]["up"] = json!([0.0, 0.0, 0.0])),
            "\"up\" is zero or parallel",
        ),
        (
            "fov 180",
            with(|v| v["camera"]["fov_deg"] = json!(180.0)),
            "\"fov_deg\" = 180",
        ),
        (
            "fov 0",
            with(|v| v["camera"]["fov_deg"] = json!(0.0)),
            "\"fov_deg\" = 0",
        ),
        (
            "fov negative",
            with(|v| v["camera"]["fov_deg"] = json!(-10.0)),
            "\"fov_deg\"",
        ),
        (
            "ortho half width 0",
            with(|v| {
                v["camera"] = json!({"type": "orthographic", "half_width": 0.0,
            "origin": [0.0, 0.0, 4.0], "target": [0.0, 0.0, 0.0], "up": [0.0, 1.0, 0.0]})
            }),
            "\"half_width\"",
        ),
        (
            "width 0",
            with(|v| v["width"] = json!(0)),
            "width and height",
        ),
        (
            "height huge",
            with(|v| v["height"] = json!(1e9)),
            "width and height",
        ),
        (
            "radius 0",
            with(|v| v["object"]["radius"] = json!(0.0)),
            "radius must be positive",
        ),
        (
            "centre not 3 numbers",
            with(|v| v["object"]["center"] = json!([0.0, "a", 0.0])),
            "\"center\"",
        ),
        (
            "ior below 1",
            with(|v| v["material"] = json!({"type": "dielectric", "ior": 0.9})),
            "ior",
        ),
        (
            "ks above 1",
            with(
                |v| v["material"] = json!({"type": "paper", "kd": [0.5, 0.5, 0.5], "ks": 2.0, "m": 0.2, "f0": [0.04, 0.04, 0.04]}),
            ),
            "ks",
        ),
        ("spp 0", with(|v| v["spp"] = json!(0)), "\"spp\""),
        (
            "spp huge",
            with(|v| v["spp"] = json!(1u64 << 40)),
            "\"spp\"",
        ),
        (
            "max_depth fractional",
            with(|v| v["max_depth"] = json!(2.5)),
            "\"max_depth\"",
        ),
        (
            "degenerate mesh",
            with(|v| v["object"] = json!({"type": "mesh", "path": degenerate.to_string_lossy()})),
            "degenerate",
        ),
        (
            "unknown camera",
            with(|v| v["camera"]["type"] = json!("fisheye")),
            "unknown camera type",
        ),
    ];
    for (what, scene, needle) in cases {
        let err = load(&scene).map(|_| ()).expect_err(what);
        assert!(err.contains(needle), "{what}: {err}");
        assert!(err.contains("scene.json"), "{what}: names the file: {err}");
        assert!(!err.contains('\n'), "{what}: one line: {err}");
    }
}

/// Fuzzing regressions (fuzz/, docs/robustness.md): each input once crashed or exhausted
/// memory and must now be a clean error.
#[test]
fn fuzz_crashers_are_clean_errors() {
    let dir = tempfile::tempdir().unwrap();
    // (file name, bytes, what the one-line error must say). glTF crashers of the fuzz
    // runs (docs/robustness.md), each once a crash of the gltf crate.
    let refused: [(&str, &[u8], &str); 5] = [
        // A 17-byte GLB whose header declares 4 GB (the crate allocated it; 2026-12-15).
        (
            "oom.glb",
            &[
                0x67, 0x6c, 0x54, 0x46, 0x02, 0x00, 0x00, 0x00, 0x31, 0x65, 0x00, 0xfe, 0xff, 0x31,
                0x34, 0x31, 0xc2,
            ],
            "declares",
        ),
        // A declared length of 0, below the header's own 12 bytes, and a 3.9 GB JSON
        // chunk: the crate allocated 2³² − 12 bytes.
        (
            "zero.glb",
            include_bytes!("data/glb_length_zero.glb"),
            "declares",
        ),
        // POSITION names accessor 1 of 1: the crate's validation indexed unchecked.
        (
            "position.glb",
            include_bytes!("data/glb_position_out_of_range.glb"),
            "POSITION",
        ),
        // The same with no accessor list and invalid UTF-8 in a key the crate ignores
        // (a strict JSON parse of the check had let it through).
        (
            "utf8.glb",
            include_bytes!("data/glb_invalid_utf8_no_accessors.glb"),
            "POSITION",
        ),
        // An indices accessor of floats: the crate's reader hit `unreachable!`.
        (
            "indices.glb",
            include_bytes!("data/glb_float_indices.glb"),
            "indices",
        ),
    ];
    for (name, bytes, fault) in refused {
        let glb = dir.path().join(name);
        std::fs::write(&glb, bytes).unwrap();
        let err = glint_scene::mesh::load_mesh(&glb).unwrap_err().to_string();
        assert!(err.contains(fault) && err.contains(name), "{err}");
    }
    // A NORMAL accessor shorter than POSITION gave a mesh with fewer normals than
    // positions; such normals now count as missing and are computed.
    let glb = dir.path().join("normals.glb");
    std::fs::write(&glb, include_bytes!("data/glb_short_normals.glb")).unwrap();
    if let Ok(m) = glint_scene::mesh::load_mesh(&glb) {
        assert_eq!(m.positions.len(), m.normals.len());
    }
    // A well-formed GLB (the fuzz seed: a quad with normals and u16 indices) still loads.
    let glb = dir.path().join("quad.glb");
    std::fs::write(&glb, include_bytes!("../../../fuzz/seeds/gltf/quad.glb")).unwrap();
    let m = glint_scene::mesh::load_mesh(&glb).unwrap();
    assert_eq!((m.positions.len(), m.indices.len()), (4, 2));
}

#[test]
fn ground_entries_make_a_grid_under_the_objects_or_name_the_bad_field() {
    let s = load(&with(|v| v["ground"] = json!(true))).unwrap();
    let g = s.ground.expect("a ground");
    assert_eq!(s.objects.len(), 2, "the ground is the last object");
    assert!(
        (g.height + 1.0).abs() < 1e-12,
        "under the unit sphere at the origin"
    );
    let glint_scene::Shape::Mesh { mesh } = &s.objects[1].shape else {
        panic!("the ground is a mesh")
    };
    let n = glint_scene::ground::GROUND_GRID;
    assert_eq!(mesh.positions.len(), (n + 1) * (n + 1));
    assert_eq!(mesh.indices.len(), 2 * n * n);
    // Every triangle faces +Y (counter-clockwise seen from above).
    for t in &mesh.indices {
        let [a, b, c] = t.map(|i| glam::Vec3::from(mesh.positions[i as usize]));
        assert!((b - a).cross(c - a).y > 0.0);
    }
    let s = load(&with(|v| {
        v["ground"] = json!({"height": -2.0, "size": 4.0, "albedo": 0.3})
    }))
    .unwrap();
    assert_eq!(s.ground.unwrap().albedo, [0.3; 3]);
    assert!(load(&with(|v| v["ground"] = json!(false)))
        .unwrap()
        .ground
        .is_none());
    for (bad, field) in [
        (json!({"albedo": 2.0}), "albedo"),
        (json!({"size": -1.0}), "size"),
        (json!({"albedo": "grey"}), "albedo"),
        (json!(3), "ground"),
    ] {
        let e = load(&with(|v| v["ground"] = bad.clone())).unwrap_err();
        assert!(e.contains(field) && e.contains("scene.json"), "{e}");
    }
}

/// `scattering`: `multiple` by default, `single` for a case that names a reference (the
/// references are Mitsuba's, single scattering), what the field says otherwise, and a
/// one-line error naming the field for anything else; a request's `scattering` replaces
/// the scene's.
#[test]
fn scattering_defaults_follow_the_reference_and_bad_values_are_errors() {
    use glint_core::brdf::Scattering;
    assert_eq!(load(&good()).unwrap().scattering, Scattering::Multiple);
    let with_reference = with(|v| v["reference"] = json!("ref.exr"));
    assert_eq!(
        load(&with_reference).unwrap().scattering,
        Scattering::Single
    );
    let explicit = with(|v| {
        v["reference"] = json!("ref.exr");
        v["scattering"] = json!("multiple");
    });
    assert_eq!(load(&explicit).unwrap().scattering, Scattering::Multiple);
    let bad = load(&with(|v| v["scattering"] = json!("double"))).unwrap_err();
    assert!(bad.contains("scattering") && !bad.contains('\n'), "{bad}");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.json");
    std::fs::write(&path, serde_json::to_vec(&with_reference).unwrap()).unwrap();
    let mut request =
        glint_scene::SceneRequest::new(glint_scene::SceneSource::SceneFile(path.clone()));
    request.scattering = Some(Scattering::Multiple);
    assert_eq!(
        glint_scene::load(&request).unwrap().scattering,
        Scattering::Multiple
    );
}
