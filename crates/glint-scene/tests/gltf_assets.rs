//! glTF assets: materials, textures, cameras and the node hierarchy as the loader reads
//! them, and the bad inputs of the glTF materials issue, each refused in one line naming
//! the file and the glTF path.

use glint_core::brdf::Material;
use glint_scene::gltf_asset::{load_gltf_asset, GltfContent};
use glint_scene::material::AlphaMode;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// Standard base64 of `bytes` (for data URIs).
fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// CRC-32 (ISO 3309, as PNG uses it), bit by bit.
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// A PNG of `w`×`h` RGBA texels from `f(i, j)`.
fn png(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_fn(w, h, |i, j| image::Rgba(f(i, j)));
    let mut out = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
        .unwrap();
    out
}

/// A unit quad in the XY plane facing +Z (positions, normals, TEXCOORD_0, u16 indices)
/// with one material using a base-colour texture, as glTF JSON with data URIs.
fn quad_gltf() -> Value {
    let mut bin = Vec::new();
    for p in [
        [-1.0f32, -1.0, 0.0],
        [1.0, -1.0, 0.0],
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
    ] {
        for c in p {
            bin.extend(c.to_le_bytes());
        }
    }
    for _ in 0..4 {
        for c in [0.0f32, 0.0, 1.0] {
            bin.extend(c.to_le_bytes());
        }
    }
    for uv in [[0.0f32, 1.0], [1.0, 1.0], [1.0, 0.0], [0.0, 0.0]] {
        for c in uv {
            bin.extend(c.to_le_bytes());
        }
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend(i.to_le_bytes());
    }
    let tex = png(2, 2, |i, j| {
        if (i + j) % 2 == 0 {
            [255, 0, 0, 255]
        } else {
            [0, 0, 255, 255]
        }
    });
    json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"mesh": 0, "translation": [0.0, 2.0, 0.0]},
            {"camera": 0, "translation": [0.0, 0.0, 5.0]}
        ],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
            "indices": 3,
            "material": 0
        }]}],
        "materials": [{
            "name": "checker",
            "pbrMetallicRoughness": {
                "baseColorTexture": {"index": 0},
                "metallicFactor": 0.25,
                "roughnessFactor": 0.5
            },
            "alphaMode": "MASK",
            "alphaCutoff": 0.3,
            "doubleSided": true
        }],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9728, "wrapS": 33071}],
        "images": [{"uri": format!("data:image/png;base64,{}", base64(&tex))}],
        "buffers": [{"byteLength": bin.len(), "uri": format!("data:application/octet-stream;base64,{}", base64(&bin))}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 48},
            {"buffer": 0, "byteOffset": 48, "byteLength": 48},
            {"buffer": 0, "byteOffset": 96, "byteLength": 32},
            {"buffer": 0, "byteOffset": 128, "byteLength": 12}
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1.0, -1.0, 0.0], "max": [1.0, 1.0, 0.0]},
            {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}
        ]
    })
}

fn write(dir: &Path, name: &str, v: &Value) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_vec_pretty(v).unwrap()).unwrap();
    p
}

#[test]
fn a_textured_quad_keeps_its_material_texture_sampler_and_camera() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "quad.gltf", &quad_gltf());
    let asset = load_gltf_asset(&p, GltfContent::Everything).unwrap();
    assert_eq!(asset.parts.len(), 1);
    let part = &asset.parts[0];
    let m = &part.material;
    assert_eq!(m.name, "checker");
    assert_eq!(m.alpha_mode, AlphaMode::Mask { cutoff: 0.3 });
    assert!(m.double_sided);
    let tex = &m.base_color_texture.as_ref().unwrap().texture;
    assert_eq!((tex.width, tex.height), (2, 2));
    assert!(tex.sampler.mag_nearest);
    assert_eq!(tex.sampler.wrap_u, glint_scene::texture::Wrap::Clamp);
    // The node's translation moves the quad up by 2.
    assert_eq!(part.mesh.positions[0], [-1.0, 1.0, 0.0]);
    assert_eq!(part.mesh.uv0.len(), 4);
    // Texel (0, 0) is red, (1, 0) blue: the upper-left quarter of the texture.
    let s = m.at(&[[0.25, 0.25], [0.0; 2]], [1.0; 4]);
    let Material::Gltf {
        base_color,
        metallic,
        roughness,
    } = s.bsdf
    else {
        panic!("a glTF BRDF")
    };
    assert_eq!(base_color, [1.0, 0.0, 0.0]);
    assert_eq!((metallic, roughness), (0.25, 0.5));
    let s = m.at(&[[0.75, 0.25], [0.0; 2]], [1.0; 4]);
    assert!(matches!(
        s.bsdf,
        Material::Gltf {
            base_color: [0.0, 0.0, 1.0],
            ..
        }
    ));
    // The camera at z = 5 looks down −Z with yfov 0.8 rad; at 2:1 the horizontal field
    // is 2·atan(2·tan 0.4).
    assert_eq!(asset.cameras.len(), 1);
    let cam = asset.cameras[0].camera(200, 100);
    assert!((cam.origin - glam::DVec3::new(0.0, 0.0, 5.0)).length() < 1e-9);
    assert!((cam.forward + glam::DVec3::Z).length() < 1e-9);
    let glint_scene::Projection::Perspective { fov_deg } = cam.kind else {
        panic!("perspective")
    };
    // (yfov is stored as f32.)
    let want = (2.0 * (2.0 * 0.4f64.tan()).atan()).to_degrees();
    assert!((fov_deg - want).abs() < 1e-5, "{fov_deg} vs {want}");
}

#[test]
fn a_primitive_without_material_gets_the_default_and_unread_extensions_warn() {
    let dir = tempfile::tempdir().unwrap();
    let mut v = quad_gltf();
    v["meshes"][0]["primitives"][0]
        .as_object_mut()
        .unwrap()
        .remove("material");
    v["extensionsUsed"] = json!(["KHR_materials_sheen", "KHR_materials_emissive_strength"]);
    let p = write(dir.path(), "plain.gltf", &v);
    let asset = load_gltf_asset(&p, GltfContent::Everything).unwrap();
    let m = &asset.parts[0].material;
    assert_eq!(m.index, None);
    assert!(matches!(
        m.factors(),
        Material::Gltf {
            base_color: [1.0, 1.0, 1.0],
            metallic: 1.0,
            roughness: 1.0
        }
    ));
    assert_eq!(asset.warnings.len(), 1);
    assert!(
        asset.warnings[0].contains("KHR_materials_sheen")
            && !asset.warnings[0].contains("emissive_strength"),
        "{:?}",
        asset.warnings
    );
}

#[test]
fn normal_mapped_primitives_without_tangents_get_mikktspace_tangents() {
    let dir = tempfile::tempdir().unwrap();
    let mut v = quad_gltf();
    v["materials"][0]["normalTexture"] = json!({"index": 0, "scale": 0.5});
    let p = write(dir.path(), "normal.gltf", &v);
    let asset = load_gltf_asset(&p, GltfContent::Everything).unwrap();
    let mesh = &asset.parts[0].mesh;
    assert_eq!(mesh.tangents.len(), mesh.positions.len());
    // u grows along +X, v (down the image) along −Y: T = +X, and B = w·(N × T) = w·(+Y)
    // points up the image (+Y, against ∂p/∂v), where a glTF normal map's +Y points, so
    // w = +1 (MikkTSpace's own sign, for v up, negated).
    for t in &mesh.tangents {
        assert!(
            (t[0] - 1.0).abs() < 1e-5 && t[1].abs() < 1e-5 && t[2].abs() < 1e-5,
            "{t:?}"
        );
        assert_eq!(t[3], 1.0);
    }
    assert_eq!(asset.parts[0].material.normal_scale, 0.5);
}

/// Loads `v` as `name` and returns the error's text.
fn refused(name: &str, v: &Value) -> String {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), name, v);
    let e = load_gltf_asset(&p, GltfContent::Everything)
        .expect_err("refused")
        .to_string();
    assert!(e.contains(name), "names the file: {e}");
    assert!(!e.contains('\n'), "one line: {e}");
    e
}

/// An edit of the quad's JSON.
type Edit = Box<dyn Fn(&mut Value)>;

#[test]
fn bad_assets_are_refused_naming_the_file_and_the_gltf_path() {
    let uri = |bytes: &[u8]| format!("data:image/png;base64,{}", base64(bytes));
    let mut good_png = png(4, 4, |_, _| [9, 9, 9, 255]);
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "truncated.gltf",
            Box::new({
                good_png.truncate(45);
                let u = uri(&good_png);
                move |v: &mut Value| v["images"][0]["uri"] = json!(u.clone())
            }),
            "materials[0].pbrMetallicRoughness.baseColorTexture",
        ),
        (
            "magic.gltf",
            Box::new(move |v: &mut Value| v["images"][0]["uri"] = json!(uri(b"GIF89a not a png"))),
            "magic",
        ),
        (
            "notbase64.gltf",
            Box::new(|v: &mut Value| v["images"][0]["uri"] = json!("data:image/png;base64,@@@@")),
            "not valid base64",
        ),
        (
            "missing.gltf",
            Box::new(|v: &mut Value| v["images"][0]["uri"] = json!("no-such-file.png")),
            "no-such-file.png",
        ),
        (
            "image_index.gltf",
            Box::new(|v: &mut Value| v["textures"][0]["source"] = json!(7)),
            "textures[0].source",
        ),
        (
            "material_index.gltf",
            Box::new(|v: &mut Value| v["meshes"][0]["primitives"][0]["material"] = json!(3)),
            "material",
        ),
        (
            "tangent.gltf",
            Box::new(|v: &mut Value| {
                v["meshes"][0]["primitives"][0]["attributes"]["TANGENT"] = json!(2)
            }),
            "attributes.TANGENT",
        ),
        (
            "yfov.gltf",
            Box::new(|v: &mut Value| v["cameras"][0]["perspective"]["yfov"] = json!(3.5)),
            "cameras[0].perspective.yfov",
        ),
        (
            "aspect.gltf",
            Box::new(|v: &mut Value| v["cameras"][0]["perspective"]["aspectRatio"] = json!(0.0)),
            "cameras[0].perspective.aspectRatio",
        ),
        (
            "required.gltf",
            Box::new(|v: &mut Value| {
                v["extensionsUsed"] = json!(["KHR_draco_mesh_compression"]);
                v["extensionsRequired"] = json!(["KHR_draco_mesh_compression"]);
            }),
            "KHR_draco_mesh_compression",
        ),
        (
            "factor.gltf",
            Box::new(|v: &mut Value| {
                v["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = json!(1.5)
            }),
            "materials[0].pbrMetallicRoughness.metallicFactor",
        ),
        (
            "texcoord.gltf",
            Box::new(|v: &mut Value| {
                v["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = json!(4)
            }),
            "texCoord",
        ),
    ];
    for (name, edit, fault) in cases {
        let mut v = quad_gltf();
        edit(&mut v);
        let e = refused(name, &v);
        assert!(e.contains(fault), "{name}: '{e}' does not name {fault}");
    }
}

#[test]
fn a_texture_beyond_the_limits_is_refused_before_decoding() {
    // A PNG header declaring 40000×40000 texels (beyond the 32768 per side default).
    let mut v = quad_gltf();
    let mut big = png(1, 1, |_, _| [0; 4]);
    big[16..20].copy_from_slice(&40000u32.to_be_bytes());
    big[20..24].copy_from_slice(&40000u32.to_be_bytes());
    // The IHDR chunk's CRC-32 over its type and data (bytes 12..29), so that only the size
    // is wrong.
    let crc = crc32(&big[12..29]);
    big[29..33].copy_from_slice(&crc.to_be_bytes());
    v["images"][0]["uri"] = json!(format!("data:image/png;base64,{}", base64(&big)));
    let e = refused("huge.gltf", &v);
    assert!(e.contains("40000"), "{e}");
}

#[test]
fn the_flight_helmet_has_six_materials_with_their_textures() {
    let Some(p) = glint_core::testing::shared_file("data/gltf/FlightHelmet/FlightHelmet.gltf")
    else {
        return;
    };
    let asset = load_gltf_asset(&p, GltfContent::Everything).unwrap();
    let names: Vec<&str> = asset
        .parts
        .iter()
        .map(|p| p.material.name.as_str())
        .collect();
    assert_eq!(asset.parts.len(), 6, "{names:?}");
    for want in [
        "HoseMat",
        "RubberWoodMat",
        "GlassPlasticMat",
        "MetalPartsMat",
        "LeatherPartsMat",
        "LensesMat",
    ] {
        assert!(names.contains(&want), "{names:?}");
    }
    for part in &asset.parts {
        let m = &part.material;
        assert!(
            m.base_color_texture.is_some() && m.normal_texture.is_some(),
            "{}",
            m.name
        );
        assert_eq!(
            part.mesh.tangents.len(),
            part.mesh.positions.len(),
            "{}",
            m.name
        );
        assert_eq!(part.mesh.uv0.len(), part.mesh.positions.len(), "{}", m.name);
        assert_eq!(
            m.alpha_mode == AlphaMode::Blend,
            m.name == "LensesMat",
            "{}",
            m.name
        );
    }
}

#[test]
fn punctual_lights_are_placed_by_their_nodes_and_bad_ones_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut v = quad_gltf();
    v["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    v["extensions"] = json!({"KHR_lights_punctual": {"lights": [
        {"type": "spot", "color": [1.0, 0.5, 0.25], "intensity": 8.0, "range": 20.0,
         "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}},
        {"type": "directional", "intensity": 3.0}
    ]}});
    // A spot 3 above the origin looking down (rotated −90° about X: −Z becomes −Y).
    let h = std::f64::consts::FRAC_1_SQRT_2;
    v["nodes"].as_array_mut().unwrap().extend([
        json!({"translation": [0.0, 3.0, 0.0], "rotation": [-h, 0.0, 0.0, h],
               "extensions": {"KHR_lights_punctual": {"light": 0}}}),
        json!({"extensions": {"KHR_lights_punctual": {"light": 1}}}),
    ]);
    v["scenes"][0]["nodes"] = json!([0, 1, 2, 3]);
    let p = write(dir.path(), "lights.gltf", &v);
    let asset = load_gltf_asset(&p, GltfContent::Everything).unwrap();
    assert!(asset.warnings.is_empty(), "{:?}", asset.warnings);
    assert_eq!(asset.lights.len(), 2);
    let spot = &asset.lights[0];
    assert_eq!(spot.intensity, [8.0, 4.0, 2.0]);
    assert_eq!(spot.range, Some(20.0));
    assert!((spot.position - glam::DVec3::new(0.0, 3.0, 0.0)).length() < 1e-6);
    assert!(
        (spot.direction + glam::DVec3::Y).length() < 1e-6,
        "{:?}",
        spot.direction
    );
    let sun = asset.lights[1].distant_light().unwrap();
    // Irradiance at normal incidence: radiance × π sin²σ = 3.
    let e = sun.radiance[0] * std::f64::consts::PI * sun.angular_radius.sin().powi(2);
    assert!(
        (e - 3.0).abs() < 1e-9 && sun.direction == [0.0, 0.0, 1.0],
        "{sun:?}"
    );
    // A node naming a light that is not there, and a cone wider than a hemisphere.
    let mut bad = v.clone();
    bad["nodes"][3]["extensions"]["KHR_lights_punctual"]["light"] = json!(5);
    let e = refused("light_index.gltf", &bad);
    assert!(
        e.contains("nodes[3].extensions.KHR_lights_punctual.light"),
        "{e}"
    );
    let mut bad = v;
    bad["extensions"]["KHR_lights_punctual"]["lights"][0]["spot"]["outerConeAngle"] = json!(2.0);
    let e = refused("cone.gltf", &bad);
    assert!(e.contains("lights[0].spot"), "{e}");
}

#[test]
fn scene_files_keep_a_gltf_meshs_materials_unless_the_object_gives_one() {
    let dir = tempfile::tempdir().unwrap();
    // The quad with a point light and an extension glint does not read: the scene file
    // takes the light and the warning with the materials.
    let mut quad = quad_gltf();
    quad["extensionsUsed"] = json!(["KHR_lights_punctual", "KHR_materials_sheen"]);
    quad["extensions"] =
        json!({"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 5.0}]}});
    quad["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!({"translation": [0.0, 4.0, 1.0], "extensions": {"KHR_lights_punctual": {"light": 0}}}));
    quad["scenes"][0]["nodes"] = json!([0, 1, 2]);
    write(dir.path(), "quad.gltf", &quad);
    let env = glint_core::testing::repo_dir().join("assets/venice_sunset_1k.hdr");
    let case = |object: Value| {
        json!({
            "name": "q",
            "env": env.display().to_string(),
            "object": object,
            "material": {"type": "diffuse", "albedo": 0.5},
            "camera": {"type": "orthographic", "origin": [0, 2, 5], "target": [0, 2, 0], "up": [0, 1, 0], "half_width": 2},
            "width": 8,
            "height": 8
        })
    };
    let p = write(
        dir.path(),
        "keeps.json",
        &case(json!({"type": "mesh", "path": "quad.gltf"})),
    );
    let s = glint_scene::file::load_scene_file(&p).unwrap();
    assert_eq!(s.objects.len(), 1);
    assert_eq!(s.objects[0].gltf.as_ref().unwrap().name, "checker");
    assert!(matches!(s.objects[0].material, Material::Gltf { .. }));
    assert_eq!(s.lights.len(), 1);
    assert!((s.lights[0].position - glam::DVec3::new(0.0, 4.0, 1.0)).length() < 1e-9);
    assert!(
        s.warnings.iter().any(|w| w.contains("KHR_materials_sheen")),
        "{:?}",
        s.warnings
    );
    let p = write(
        dir.path(),
        "overrides.json",
        &case(
            json!({"type": "mesh", "path": "quad.gltf", "material": {"type": "diffuse", "albedo": 0.2}}),
        ),
    );
    let s = glint_scene::file::load_scene_file(&p).unwrap();
    assert!(s.objects[0].gltf.is_none());
    assert_eq!(
        s.objects[0].material,
        Material::Diffuse { albedo: [0.2; 3] }
    );
}
