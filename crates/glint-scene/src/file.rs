//! Scene input: one case of a cases.json ([`load_case`]) or a scene file of the same shape
//! ([`load_scene_file`]); the schema, every field with its type, unit and default, is in
//! docs/scene-format.md. Paths are relative to the JSON file. Errors name the file and the
//! field.

use crate::camera::{Camera, Projection};
use crate::gltf_asset::{is_gltf, load_gltf_asset, GltfContent, GltfPart};
use crate::ground::Ground;
use crate::mesh::{load_mesh, Sphere};
use crate::scene::{Environment, Object, Scene, Shape};
use crate::{Error, Result};
use glam::DVec3;
use glint_core::brdf::{Material, Scattering};
use glint_core::envmap::LatLongRows;
use serde_json::Value;
use std::path::Path;
use std::sync::Arc;

fn field<'a>(v: &'a Value, key: &str, ctx: &str) -> Result<&'a Value> {
    v.get(key)
        .ok_or_else(|| Error::Invalid(format!("{ctx}: missing field \"{key}\"")))
}

fn num(v: &Value, key: &str, ctx: &str) -> Result<f64> {
    field(v, key, ctx)?
        .as_f64()
        .ok_or_else(|| Error::Invalid(format!("{ctx}: field \"{key}\" must be a number")))
}

/// Largest `spp` a scene file may ask for by default (`--max-spp` raises it;
/// [`glint_core::limits`]).
pub const MAX_SPP: u32 = glint_core::limits::Limits::DEFAULT.max_spp as u32;
/// Largest `max_depth` a scene file may ask for.
pub const MAX_DEPTH: u32 = 1024;

/// An optional whole-number field in 1..=max (default when absent).
fn count(v: &Value, key: &str, default: u32, max: u32, ctx: &str) -> Result<u32> {
    match v.get(key) {
        None => Ok(default),
        Some(x) => x
            .as_u64()
            .filter(|n| (1..=max as u64).contains(n))
            .map(|n| n as u32)
            .ok_or_else(|| {
                Error::Invalid(format!(
                    "{ctx}: field \"{key}\" must be a whole number in 1..={max}, not {x}"
                ))
            }),
    }
}

fn vec3(v: &Value, key: &str, ctx: &str) -> Result<DVec3> {
    let a = field(v, key, ctx)?
        .as_array()
        .filter(|a| a.len() == 3)
        .ok_or_else(|| Error::Invalid(format!("{ctx}: field \"{key}\" must be [x, y, z]")))?;
    let c: Vec<f64> = a.iter().filter_map(|x| x.as_f64()).collect();
    if c.len() != 3 || c.iter().any(|x| !x.is_finite()) {
        return Err(Error::Invalid(format!(
            "{ctx}: field \"{key}\" must hold 3 finite numbers"
        )));
    }
    Ok(DVec3::new(c[0], c[1], c[2]))
}

/// What a case's objects bring: the objects, and from glTF meshes that keep their
/// materials the files' punctual lights and warnings (extensions glint does not read).
#[derive(Default)]
struct Parsed {
    objects: Vec<Object>,
    lights: Vec<crate::light::PunctualLight>,
    warnings: Vec<String>,
}

/// The objects of one entry of `"object"`/`"objects"`: a sphere, or a mesh file. A glTF
/// mesh without its own `"material"` keeps the file's materials (one object per material)
/// and brings its lights; with one, or any other mesh or sphere, takes `material` (the
/// object's, else the case's).
fn parse_object(
    o: &Value,
    material: Option<&Value>,
    base: &Path,
    ctx: &str,
    into: &mut Parsed,
) -> Result<()> {
    let own = o.get("material");
    let material_of = || -> Result<Material> {
        let (m, mctx) = match own {
            Some(m) => (m, format!("{ctx}.material")),
            None => (
                material
                    .ok_or_else(|| Error::Invalid(format!("{ctx}: missing field \"material\"")))?,
                format!("{ctx}.material"),
            ),
        };
        Material::from_json(m, &mctx)
    };
    let ty = field(o, "type", ctx)?.as_str().unwrap_or("");
    match ty {
        "sphere" => {
            let radius = num(o, "radius", ctx)?;
            if !(radius > 0.0 && radius.is_finite()) {
                return Err(Error::Invalid(format!(
                    "{ctx}: sphere radius must be positive"
                )));
            }
            let shape = Shape::Sphere(Sphere {
                center: vec3(o, "center", ctx)?.to_array(),
                radius,
            });
            into.objects.push(Object::new(shape, material_of()?));
            Ok(())
        }
        "mesh" => {
            let p = field(o, "path", ctx)?
                .as_str()
                .ok_or_else(|| Error::Invalid(format!("{ctx}: \"path\" must be a string")))?;
            let path = base.join(p);
            if is_gltf(&path) && own.is_none() {
                let asset = load_gltf_asset(&path, GltfContent::Everything)
                    .map_err(|e| Error::Invalid(format!("{ctx}.path: {e}")))?;
                into.objects
                    .extend(asset.parts.into_iter().map(GltfPart::into_object));
                into.lights.extend(asset.lights);
                into.warnings.extend(asset.warnings);
                return Ok(());
            }
            let mesh = load_mesh(&path).map_err(|e| Error::Invalid(format!("{ctx}.path: {e}")))?;
            let shape = Shape::Mesh {
                mesh: Arc::new(mesh),
            };
            into.objects.push(Object::new(shape, material_of()?));
            Ok(())
        }
        other => Err(Error::Invalid(format!(
            "{ctx}: unknown object type '{other}' (sphere, mesh)"
        ))),
    }
}

/// A case's `"object"` (with its `"material"`) or `"objects"` (each with its own or the
/// case's `"material"`); glTF meshes without a `"material"` of their own keep the file's.
fn parse_objects(c: &Value, base: &Path, ctx: &str) -> Result<Parsed> {
    let mut parsed = Parsed::default();
    match (c.get("object"), c.get("objects")) {
        (Some(o), _) => parse_object(
            o,
            c.get("material"),
            base,
            &format!("{ctx}.object"),
            &mut parsed,
        )?,
        (None, Some(Value::Array(list))) => {
            for (i, o) in list.iter().enumerate() {
                parse_object(
                    o,
                    c.get("material"),
                    base,
                    &format!("{ctx}.objects[{i}]"),
                    &mut parsed,
                )?;
            }
        }
        _ => {
            return Err(Error::Invalid(format!(
                "{ctx}: needs \"object\" or \"objects\""
            )))
        }
    }
    Ok(parsed)
}

/// A case's camera: `"camera"` (type, origin, target, up, and the type's field of view)
/// and the image's `"width"` and `"height"` (within the image-side limit).
fn parse_camera(c: &Value, ctx: &str) -> Result<Camera> {
    let cam = field(c, "camera", ctx)?;
    let cctx = format!("{ctx}.camera");
    let width = num(c, "width", ctx)? as usize;
    let height = num(c, "height", ctx)? as usize;
    let max_side = glint_core::limits::current().max_image_side as usize;
    if width == 0 || height == 0 || width > max_side || height > max_side {
        return Err(Error::Invalid(format!(
            "{ctx}: width and height must be in 1..={max_side} ({} raises it)",
            glint_core::limits::name("max_image_side")
        )));
    }
    let kind = match field(cam, "type", &cctx)?.as_str().unwrap_or("") {
        "orthographic" => Projection::Orthographic {
            half_width: num(cam, "half_width", &cctx)?,
        },
        "perspective" => Projection::Perspective {
            fov_deg: num(cam, "fov_deg", &cctx)?,
        },
        other => {
            return Err(Error::Invalid(format!(
                "{cctx}: unknown camera type '{other}' (orthographic, perspective)"
            )))
        }
    };
    Camera::checked_look_at(
        vec3(cam, "origin", &cctx)?,
        vec3(cam, "target", &cctx)?,
        vec3(cam, "up", &cctx)?,
        kind,
        width,
        height,
    )
    .map_err(|e| Error::Invalid(format!("{cctx}: {e}")))
}

/// Builds a scene from a case object; `file` is the JSON's path (for relative paths and
/// messages).
pub fn scene_from_value(c: &Value, file: &Path) -> Result<Scene> {
    let base = file.parent().unwrap_or(Path::new("."));
    let name = c
        .get("name")
        .and_then(|n| n.as_str())
        .unwrap_or("scene")
        .to_string();
    let ctx = format!("{}: case {name}", file.display());
    let env_rel = field(c, "env", &ctx)?
        .as_str()
        .ok_or_else(|| Error::Invalid(format!("{ctx}: \"env\" must be a path")))?;
    let env_path = base.join(env_rel);
    let rows = match c.get("env_latlong_rows").and_then(|v| v.as_str()) {
        None => LatLongRows::Centre,
        Some(s) => LatLongRows::parse(s).ok_or_else(|| {
            Error::Invalid(format!(
                "{ctx}: env_latlong_rows must be \"centre\" or \"poles\", not '{s}'"
            ))
        })?,
    };
    let rot = c
        .get("env_rotation_deg")
        .and_then(|v| v.as_f64())
        .unwrap_or(0.0);
    let environment = Environment::load(&env_path, rows, rot)?;
    let Parsed {
        objects,
        lights,
        warnings: asset_warnings,
    } = parse_objects(c, base, &ctx)?;
    let camera = parse_camera(c, &ctx)?;
    let max_depth = count(c, "max_depth", 16, MAX_DEPTH, &ctx)?;
    let max_spp = glint_core::limits::current().max_spp.min(u32::MAX as u64) as u32;
    let spp = count(c, "spp", 64, max_spp, &ctx)?;
    let reference = c
        .get("reference")
        .and_then(|v| v.as_str())
        .map(|r| base.join(r));
    let scattering = match c.get("scattering") {
        None if reference.is_some() => Scattering::Single,
        None => Scattering::Multiple,
        Some(v) => v.as_str().and_then(Scattering::parse).ok_or_else(|| {
            Error::Invalid(format!(
                "{ctx}: scattering must be \"single\" or \"multiple\", not {v}"
            ))
        })?,
    };
    let mut scene = Scene {
        name,
        environment,
        objects,
        camera,
        max_depth,
        spp,
        reference,
        scattering,
        ground: None,
        warnings: unknown_fields(c, &ctx)
            .into_iter()
            .chain(asset_warnings)
            .collect(),
        lights,
    };
    if let Some(v) = c.get("ground") {
        if let Some(g) = Ground::from_value(v, &scene.objects, &ctx)? {
            scene.set_ground(g)?;
        }
    }
    Ok(scene)
}

/// The fields a case may have: what `scene_from_value` reads, and the metadata the
/// shared references carry; any field whose name starts with `_` is metadata too
/// (docs/scene-format.md).
const CASE_FIELDS: &[&str] = &[
    "name",
    "env",
    "env_latlong_rows",
    "env_rotation_deg",
    "object",
    "objects",
    "material",
    "camera",
    "width",
    "height",
    "max_depth",
    "spp",
    "reference",
    "scattering",
    "ground",
    "channels",
    "render_seconds",
    "note",
    "description",
];
const OBJECT_FIELDS: &[&str] = &["type", "center", "radius", "path", "material"];
const CAMERA_FIELDS: &[&str] = &["type", "origin", "target", "up", "fov_deg", "half_width"];
const MATERIAL_FIELDS: &[&str] = &["type", "albedo", "m", "f0", "kd", "ks", "ior", "model"];
const GROUND_FIELDS: &[&str] = &["height", "size", "albedo"];

/// One warning per field of the case `c` that glint does not read (a typo such as
/// "materail" would otherwise be ignored silently).
fn unknown_fields(c: &Value, ctx: &str) -> Vec<String> {
    let mut out = vec![];
    let mut check = |v: &Value, known: &[&str], at: &str| {
        if let Some(map) = v.as_object() {
            for k in map.keys() {
                if !known.contains(&k.as_str()) && !k.starts_with('_') {
                    out.push(format!(
                        "{ctx}{at}: unknown field \"{k}\" (ignored; known: {})",
                        known.join(", ")
                    ));
                }
            }
        }
    };
    check(c, CASE_FIELDS, "");
    check(&c["camera"], CAMERA_FIELDS, ".camera");
    check(&c["material"], MATERIAL_FIELDS, ".material");
    check(&c["object"], OBJECT_FIELDS, ".object");
    check(&c["ground"], GROUND_FIELDS, ".ground");
    for (i, o) in c["objects"].as_array().into_iter().flatten().enumerate() {
        check(o, OBJECT_FIELDS, &format!(".objects[{i}]"));
        check(
            &o["material"],
            MATERIAL_FIELDS,
            &format!(".objects[{i}].material"),
        );
    }
    out
}

fn read_json(path: &Path) -> Result<Value> {
    let bytes = glint_core::files::read(path).map_err(|e| Error::io(path, e))?;
    serde_json::from_slice(&bytes).map_err(|e| Error::decode(path, format!("invalid JSON: {e}")))
}

/// The names of the cases in a cases.json.
pub fn case_names(cases: &Path) -> Result<Vec<String>> {
    let v = read_json(cases)?;
    let list = v
        .get("cases")
        .and_then(|c| c.as_array())
        .ok_or_else(|| Error::decode(cases, "no \"cases\" array"))?;
    Ok(list
        .iter()
        .filter_map(|c| c.get("name").and_then(|n| n.as_str()).map(String::from))
        .collect())
}

/// Loads case `name` of `cases`.
pub fn load_case(cases: &Path, name: &str) -> Result<Scene> {
    let v = read_json(cases)?;
    let list = v
        .get("cases")
        .and_then(|c| c.as_array())
        .ok_or_else(|| Error::decode(cases, "no \"cases\" array"))?;
    let c = list
        .iter()
        .find(|c| c.get("name").and_then(|n| n.as_str()) == Some(name))
        .ok_or_else(|| Error::Invalid(format!("{}: no case named '{name}'", cases.display())))?;
    scene_from_value(c, cases)
}

/// Loads a scene file (one case object at the top level).
pub fn load_scene_file(path: &Path) -> Result<Scene> {
    scene_from_value(&read_json(path)?, path)
}
